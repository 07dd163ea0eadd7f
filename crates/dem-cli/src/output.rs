//! Output files, written atomically: to a temporary name beside the target, then renamed, so a reader
//! never sees half a file and an interrupted run leaves no truncated result. The temporary name is unique to
//! the process and the write (`.NAME.PID.N.tmp`, created exclusively), so two writers of one file never share
//! it; and an output folder is locked by the run that writes it ([`OutputLock`]).

use anyhow::{Context, Result, bail};
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Writes of this process so far: the `N` of the temporary names.
static WRITES: AtomicU64 = AtomicU64::new(0);

/// Writes `path` atomically with `write`.
pub fn write_atomically(path: &Path, write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<()> {
    if let Some(parent) = path.parent() {
        fs::create_dir_all(parent).with_context(|| format!("cannot create {}", parent.display()))?;
    }
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("output");
    let serial = WRITES.fetch_add(1, Ordering::Relaxed);
    let temporary = path.with_file_name(format!(".{name}.{}.{serial}.tmp", std::process::id()));
    let written = (|| -> Result<()> {
        let file = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temporary)
            .with_context(|| format!("cannot create {}", temporary.display()))?;
        let mut out = BufWriter::new(file);
        write(&mut out).and_then(|()| out.flush()).with_context(|| format!("cannot write {}", temporary.display()))?;
        out.get_ref().sync_all().with_context(|| format!("cannot write {}", temporary.display()))?;
        drop(out);
        fs::rename(&temporary, path)
            .with_context(|| format!("cannot rename {} to {}", temporary.display(), path.display()))
    })();
    if written.is_err() {
        // Leave nothing behind that could pass for a result.
        let _ = fs::remove_file(&temporary);
    }
    written
}

/// A run's claim on its output folder: `DIR/.dem.lock`, created exclusively and holding the process id,
/// removed when the run ends (dropped). A second run into the same folder is refused while the first is
/// alive; a lock left by a killed run (its process gone) is taken over.
#[derive(Debug)]
pub struct OutputLock {
    path: PathBuf,
}

impl OutputLock {
    /// Locks `folder` (creating it) for this process.
    pub fn acquire(folder: &Path) -> Result<Self> {
        fs::create_dir_all(folder).with_context(|| format!("cannot create {}", folder.display()))?;
        let path = folder.join(".dem.lock");
        for _ in 0..2 {
            match fs::OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut file) => {
                    write!(file, "{}", std::process::id())
                        .with_context(|| format!("cannot write {}", path.display()))?;
                    return Ok(Self { path });
                }
                Err(error) if error.kind() == std::io::ErrorKind::AlreadyExists => {
                    let holder = fs::read_to_string(&path).unwrap_or_default();
                    let alive = holder.trim().parse::<u32>().is_ok_and(|pid| pid == std::process::id() || running(pid));
                    if alive {
                        bail!(
                            "{} is being written by another run (process {}); choose another --out, or wait for it",
                            folder.display(),
                            holder.trim()
                        );
                    }
                    // The run that held it is gone (killed): take it over.
                    let _ = fs::remove_file(&path);
                }
                Err(error) => return Err(error).with_context(|| format!("cannot create {}", path.display())),
            }
        }
        bail!("cannot lock {}: another run keeps taking it", folder.display())
    }
}

/// Whether process `pid` runs (Linux: it has a `/proc` entry that is not a zombie's). Elsewhere a lock
/// file is taken to be held while it exists.
fn running(pid: u32) -> bool {
    if !Path::new("/proc/self").exists() {
        return true;
    }
    match fs::read_to_string(format!("/proc/{pid}/stat")) {
        // `pid (name) state ...`: the state follows the last parenthesis.
        Ok(stat) => stat.rsplit(')').next().and_then(|rest| rest.split_whitespace().next()).is_some_and(|s| s != "Z"),
        Err(_) => false,
    }
}

impl Drop for OutputLock {
    fn drop(&mut self) {
        let _ = fs::remove_file(&self.path);
    }
}

/// Writes a CSV file of `header` and `rows` atomically. Every value must be finite: a NaN is never
/// written as a result.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) -> Result<()> {
    if let Some((r, c)) =
        rows.iter().enumerate().find_map(|(r, row)| row.iter().position(|v| !v.is_finite()).map(|c| (r, c)))
    {
        anyhow::bail!("refusing to write {}: row {r}, column `{}` is not finite", path.display(), header[c]);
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

    #[test]
    fn a_locked_folder_is_refused_until_its_run_ends_and_a_dead_run_lock_is_taken_over() {
        let folder = std::env::temp_dir().join(format!("dem-lock-test-{}", std::process::id()));
        let _ = fs::remove_dir_all(&folder);
        fs::create_dir_all(&folder).unwrap();
        // A lock held by a live process other than this one (process 1 is always alive) is refused.
        fs::write(folder.join(".dem.lock"), "1").unwrap();
        let error = OutputLock::acquire(&folder).unwrap_err().to_string();
        assert!(error.contains("being written by another run (process 1)"), "{error}");
        // A lock whose process is gone is taken over, and released when dropped.
        fs::write(folder.join(".dem.lock"), "4294967295").unwrap();
        let lock = OutputLock::acquire(&folder).unwrap();
        assert_eq!(fs::read_to_string(folder.join(".dem.lock")).unwrap(), std::process::id().to_string());
        drop(lock);
        assert!(!folder.join(".dem.lock").exists());
        fs::remove_dir_all(&folder).unwrap();
    }
}
