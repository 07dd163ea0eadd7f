//! Output files, written atomically: to a temporary name beside the target, then renamed, so a reader
//! never sees half a file and an interrupted run leaves no truncated result. The temporary name is unique to
//! the process and the write (`.NAME.PID.N.tmp`, created exclusively), so two writers of one file never share
//! it; and an output folder is locked by the run that writes it ([`OutputLock`]).
//!
//! An output folder belongs to one run at a time ([`OutputFolder`]): `OUT/manifest.ron` names the command
//! and input that wrote it, every file it wrote, and whether it completed. A folder holding another run's
//! results is refused unless `--force` (which removes what that run wrote, and nothing else); a folder
//! holding files dem did not write is refused; temporaries left by a killed run are removed. The parts of
//! one run (the shards of a sweep, its SLURM scripts) may share a folder: each keeps its own manifest,
//! `OUT/manifest.PART.ron`, and lock, and a folder whose parts are of another input is refused.

use crate::error::{OutputError, Result};
use crate::lock::{OutputLock, is_lock, running};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

/// Writes of this process so far: the `N` of the temporary names.
static WRITES: AtomicU64 = AtomicU64::new(0);

/// Writes `path` atomically with `write`.
pub fn write_atomically(path: &Path, write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent).map_err(OutputError::io("create", parent))?;
    }
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("output");
    let serial = WRITES.fetch_add(1, Ordering::Relaxed);
    let temporary = path.with_file_name(format!(".{name}.{}.{serial}.tmp", std::process::id()));
    let written = (|| -> Result<()> {
        let file = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)
            .map_err(OutputError::io("create", &temporary))?;
        let mut out = BufWriter::new(file);
        write(&mut out).and_then(|()| out.flush()).map_err(OutputError::io("write", &temporary))?;
        out.get_ref().sync_all().map_err(OutputError::io("write", &temporary))?;
        drop(out);
        fs::rename(&temporary, path).map_err(|source| OutputError::Rename {
            from: temporary.clone(),
            to: path.to_path_buf(),
            source,
        })
    })();
    if written.is_err() {
        // Leave nothing behind that could pass for a result.
        let _ = fs::remove_file(&temporary);
    }
    written?;
    note_written(path)
}

/// The manifest of this process's output folder while one is open: the folder, the manifest's file name,
/// and what it holds.
static ACTIVE: Mutex<Option<(PathBuf, String, Manifest)>> = Mutex::new(None);

/// The name of the manifest file.
pub const MANIFEST: &str = "manifest.ron";

/// The manifest file of `part` of a run (`manifest.PART.ron`), or of a whole run (`manifest.ron`).
pub fn manifest_name(part: Option<&str>) -> String {
    part.map_or_else(|| MANIFEST.to_string(), |part| format!("manifest.{part}.ron"))
}

/// Every manifest in `folder` (the whole run's and the parts'), with its file name, in name order.
pub fn manifests(folder: &Path) -> Result<Vec<(String, Manifest)>> {
    let mut found = Vec::new();
    for name in entries(folder)? {
        if !(name.starts_with("manifest.") && name.ends_with(".ron")) {
            continue;
        }
        let path = folder.join(&name);
        let text = fs::read_to_string(&path).map_err(OutputError::io("read", &path))?;
        let manifest = ron::from_str(&text)
            .map_err(|source| OutputError::Damaged { path: path.clone(), source: Box::new(source) })?;
        found.push((name, manifest));
    }
    Ok(found)
}

/// What `OUT/manifest.ron` holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The command (`run`, `sweep`, …).
    pub command: String,
    /// The input file (or `embedded`).
    pub input: String,
    /// FNV-1a digest of the input's text.
    pub input_digest: String,
    /// The top-level files and folders written.
    pub files: BTreeSet<String>,
    /// Whether the run finished and wrote all its results.
    pub complete: bool,
}

fn write_manifest(folder: &Path, name: &str, manifest: &Manifest) -> Result<()> {
    let text = ron::ser::to_string_pretty(manifest, Default::default())?;
    write_plain(&folder.join(name), text.as_bytes())
}

/// Writes `path` atomically without noting it in the manifest (the manifest itself).
fn write_plain(path: &Path, bytes: &[u8]) -> Result<()> {
    let temporary =
        path.with_file_name(format!(".manifest.{}.{}.tmp", std::process::id(), WRITES.fetch_add(1, Ordering::Relaxed)));
    fs::write(&temporary, bytes).map_err(OutputError::io("write", &temporary))?;
    fs::rename(&temporary, path).map_err(OutputError::io("write", path))
}

/// Notes `path` in the open manifest (rewritten at once when its top-level name is new, so that a killed
/// run's manifest still lists what it wrote).
fn note_written(path: &Path) -> Result<()> {
    let mut active = ACTIVE.lock().unwrap_or_else(|e| e.into_inner());
    let Some((folder, manifest_name, manifest)) = active.as_mut() else { return Ok(()) };
    let Ok(inside) = path.strip_prefix(&*folder) else { return Ok(()) };
    let Some(top) = inside.components().next() else { return Ok(()) };
    let name = top.as_os_str().to_string_lossy().into_owned();
    if manifest.files.insert(name) {
        write_manifest(folder, manifest_name, manifest)?;
    }
    Ok(())
}

/// FNV-1a, 64 bits, as 16 hex digits.
pub fn digest(bytes: &[u8]) -> String {
    let hash = bytes.iter().fold(0xcbf2_9ce4_8422_2325_u64, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3));
    format!("{hash:016x}")
}

/// How a run may use a folder that already holds results.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Reuse {
    /// Only an empty folder, or with `--force` one of dem's (its old results removed).
    Fresh,
    /// The folder of the same command and input goes on (a sweep run again).
    Continue,
    /// The folder of a run goes on from its checkpoint (whatever its input: the checkpoint holds the scene).
    Resume,
    /// A part of a run (`shard-1-of-4`, `slurm`) that shares the folder with the other parts of the same
    /// input: it has its own manifest and lock, and goes on from its earlier run (never `--force`d).
    Share(String),
}

/// A run's output folder: locked, checked, and its manifest kept.
#[derive(Debug)]
pub struct OutputFolder {
    _lock: OutputLock,
}

impl OutputFolder {
    /// Opens `folder` for `command` on `input` (whose text is `input_text`): locks it (or its part), removes
    /// temporaries of killed runs, and refuses it if it holds other results (unless `force`) or files dem did
    /// not write. The manifests of the parts of the same input (shards of the sweep, a run's job script) are
    /// kept, and their files with them (unless `force`); a resumed run keeps every part.
    pub fn open(
        folder: &Path,
        command: &str,
        input: &str,
        input_text: &str,
        reuse: Reuse,
        force: bool,
    ) -> Result<Self> {
        let part = match &reuse {
            Reuse::Share(part) => Some(part.as_str()),
            _ => None,
        };
        let lock = OutputLock::acquire(folder, part)?;
        // A part leaves the others' temporaries alone: on a cluster they may be written by a live process of
        // another node, whose id means nothing here. (Left by a killed part, they are ignored, being hidden,
        // and removed by the next whole-folder run: the merge.)
        if part.is_none() {
            remove_stale_temporaries(folder);
        }
        let name = manifest_name(part);
        // The names before the manifests: a part declares a file in its manifest before it creates it, so
        // every name seen here is declared in the manifests read next.
        let names = entries(folder)?;
        let (mut old, mut others) = (None, Vec::new());
        for (file, manifest) in manifests(folder)? {
            if file == name { old = Some(manifest) } else { others.push((file, manifest)) }
        }
        let known = |n: &String| {
            *n == name
                || old.as_ref().is_some_and(|m: &Manifest| m.files.contains(n))
                || others.iter().any(|(file, m)| file == n || m.files.contains(n))
        };
        let unknown: Vec<&String> = names.iter().filter(|n| !known(n)).collect();
        if !unknown.is_empty() {
            let shown: Vec<&str> = unknown.iter().take(5).map(|n| n.as_str()).collect();
            return Err(OutputError::Refused(format!(
                "{} holds files that no dem run recorded ({}{}); choose an empty or new --out",
                folder.display(),
                shown.join(", "),
                if unknown.len() > 5 { ", …" } else { "" }
            )));
        }
        let digest = digest(input_text.as_bytes());
        let shared = matches!(reuse, Reuse::Continue | Reuse::Share(_));
        let hint = if part.is_some() {
            "choose another --out"
        } else {
            "use --force to replace them, or choose another --out"
        };
        let refuse = |old: &Manifest, file: Option<&str>| -> Result<()> {
            Err(OutputError::Refused(format!(
                "{} holds the {} results of `dem {} {}`{}; {hint}",
                folder.display(),
                if old.complete { "complete" } else { "unfinished" },
                old.command,
                old.input,
                file.map(|f| format!(" ({f})")).unwrap_or_default()
            )))
        };
        // Another part's files are kept when they belong with this run: the parts of the same input (a
        // sweep's shards, a run's SLURM job script) for a shared folder or a whole run, and every part for a
        // resumed run (its checkpoint holds the input).
        let keeps = |other: &Manifest| {
            !force && (((shared || part.is_none()) && other.input_digest == digest) || reuse == Reuse::Resume)
        };
        for (file, other) in &others {
            if keeps(other) {
                continue;
            }
            if part.is_some() || !force {
                refuse(other, Some(file))?;
            }
            remove(folder, other.files.iter().chain([file]))?;
        }
        let same = old.as_ref().is_some_and(|m| m.command == command && m.input_digest == digest);
        let mut manifest = Manifest {
            command: command.into(),
            input: input.into(),
            input_digest: digest,
            files: BTreeSet::new(),
            complete: false,
        };
        match old {
            Some(old) if shared && same && !force => manifest.files = old.files,
            Some(old) if reuse == Reuse::Resume && old.command == command => {
                manifest = Manifest { complete: false, ..old }
            }
            None if reuse == Reuse::Resume => {
                return Err(OutputError::Refused(format!(
                    "{} has no manifest.ron: a checkpoint resumes in the folder of the run that wrote it",
                    folder.display()
                )));
            }
            Some(old) if !old.files.is_empty() || old.complete => {
                if part.is_some() || !force {
                    refuse(&old, part.map(|_| name.as_str()))?;
                }
                remove(folder, old.files.iter())?;
            }
            _ => {}
        }
        write_manifest(folder, &name, &manifest)
            .map_err(|e| OutputError::Unwritable { folder: folder.to_path_buf(), source: Box::new(e) })?;
        *ACTIVE.lock().unwrap_or_else(|e| e.into_inner()) = Some((folder.to_path_buf(), name, manifest));
        Ok(Self { _lock: lock })
    }

    /// Records `names` (top-level files and folders) in the manifest before they are written: the other
    /// parts sharing the folder then know them from the moment they exist.
    pub fn declare(&self, names: &[&str]) -> Result<()> {
        let mut active = ACTIVE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((folder, manifest_name, manifest)) = active.as_mut() {
            manifest.files.extend(names.iter().map(|n| n.to_string()));
            write_manifest(folder, manifest_name, manifest)?;
        }
        Ok(())
    }

    /// Marks the run complete in the manifest.
    pub fn complete(self) -> Result<()> {
        let mut active = ACTIVE.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((folder, manifest_name, manifest)) = active.as_mut() {
            manifest.complete = true;
            write_manifest(folder, manifest_name, manifest)?;
        }
        *active = None;
        Ok(())
    }
}

/// Removes `names` (files or folders) from `folder`; a name already gone is no error.
fn remove<'a>(folder: &Path, names: impl Iterator<Item = &'a String>) -> Result<()> {
    for name in names {
        let path = folder.join(name);
        let removed = if path.is_dir() { fs::remove_dir_all(&path) } else { fs::remove_file(&path) };
        removed
            .or_else(|e| if e.kind() == std::io::ErrorKind::NotFound { Ok(()) } else { Err(e) })
            .map_err(OutputError::io("remove", &path))?;
    }
    Ok(())
}

/// The names in `folder` but the lock and temporaries.
fn entries(folder: &Path) -> Result<Vec<String>> {
    let mut names = Vec::new();
    for entry in fs::read_dir(folder).map_err(OutputError::io("read", folder))? {
        let name = entry?.file_name().to_string_lossy().into_owned();
        if !is_lock(&name) && !name.ends_with(".tmp") {
            names.push(name);
        }
    }
    names.sort();
    Ok(names)
}

/// Removes `.NAME.PID.N.tmp` files (anywhere under `folder`) whose process is gone: a kill between the
/// creation and the rename of a temporary left them.
fn remove_stale_temporaries(folder: &Path) {
    let Ok(list) = fs::read_dir(folder) else { return };
    for entry in list.flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if path.is_dir() {
            remove_stale_temporaries(&path);
            continue;
        }
        let Some(stem) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".tmp")) else { continue };
        let pid = stem.rsplit('.').nth(1).and_then(|p| p.parse::<u32>().ok());
        if pid.is_some_and(|pid| pid != std::process::id() && !running(pid)) {
            let _ = fs::remove_file(&path);
        }
    }
}

/// Writes a CSV file of `header` and `rows` atomically. Every value must be finite: a NaN is never
/// written as a result.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) -> Result<()> {
    if let Some((r, c)) =
        rows.iter().enumerate().find_map(|(r, row)| row.iter().position(|v| !v.is_finite()).map(|c| (r, c)))
    {
        return Err(OutputError::NotFinite { path: path.to_path_buf(), row: r, column: header[c].to_string() });
    }
    write_atomically(path, |out| {
        writeln!(out, "{}", header.join(","))?;
        for row in rows {
            let line: Vec<String> = row.iter().map(|v| format!("{v:e}")).collect();
            writeln!(out, "{}", line.join(","))?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn concurrent_writers_of_one_file_never_mix_it() {
        // Eight writers, each writing its own 200 kB content to the same file 20 times: every write must
        // succeed, and the file must always be one writer's content, whole. A shared temporary name (the
        // former `NAME.tmp`) made writers truncate and rename each other's files.
        let folder = std::env::temp_dir().join(format!("dem-output-test-{}", std::process::id()));
        let path = folder.join("energy.csv");
        let contents: Vec<String> = (0..8).map(|w| format!("{w}").repeat(200_000)).collect();
        std::thread::scope(|scope| {
            for content in &contents {
                let path = &path;
                scope.spawn(move || {
                    for _ in 0..20 {
                        write_atomically(path, |out| out.write_all(content.as_bytes())).unwrap();
                    }
                });
            }
        });
        let last = fs::read_to_string(&path).unwrap();
        assert!(contents.contains(&last), "the file mixes writers ({} bytes)", last.len());
        let leftovers: Vec<_> =
            fs::read_dir(&folder).unwrap().filter_map(|e| e.ok()).filter(|e| e.file_name() != "energy.csv").collect();
        assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
        fs::remove_dir_all(&folder).unwrap();
    }
}
