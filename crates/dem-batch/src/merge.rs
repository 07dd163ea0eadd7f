//! `dem sweep merge SWEEP.ron DIR… --out OUT`: the results of a sweep from the cases its shards kept in one
//! or more folders: the same CSV and charts as the sweep run on one machine (the wall times aside).
//!
//! Every folder must be of this sweep (each manifest's input digest is the sweep file's) and every case must
//! be kept in one of them under its label; otherwise the merge is refused, naming the folder or the missing
//! cases, before it writes anything. Each case's own outputs (`cases/NNN/`) are copied into `OUT`.

use crate::cases::{Outcomes, Provenance, case_path, read_case};
use crate::error::{BatchError, Result};
use crate::sweep_results::case_folder;
use dem_files::{SceneFile, parse, read};
use dem_output::{OutputError, OutputFolder, Reuse, digest, manifests, write_atomically};
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};

/// Merges the cases of the sweep in `path` kept in `folders` and writes its results under `out`.
pub fn merge(path: &Path, folders: &[PathBuf], out: &Path) -> Result<()> {
    let (text, origin) = read(path)?;
    let file = parse(&text, &origin)?;
    if !file.is_sweep() {
        return Err(BatchError::Refused(format!(
            "{origin} holds a single scene, not a sweep: there is nothing to merge"
        )));
    }
    let input_digest = digest(text.as_bytes());
    for folder in folders {
        check_folder(folder, &input_digest, &origin)?;
    }
    let provenance = Provenance::Merged(folders.len());
    // A case that cannot run (its values do not make a runnable scene) is kept nowhere: it is a failure.
    let plan = dem_files::plan(&file, &text, &origin)?;
    let SceneFile::Sweep(sweep) = file else { unreachable!("refused above") };
    let cases: Vec<(String, Option<String>)> = plan.cases.into_iter().map(|(label, p)| (label, p.err())).collect();
    let outcomes = gather(folders, &cases, &origin)?;
    let output = OutputFolder::open(out, "sweep merge", &origin, &text, Reuse::Continue, false)?;
    output.declare(&["cases"])?;
    copy_case_folders(folders, cases.len(), out)?;
    crate::sweep_results::results(&sweep, &outcomes, out, &provenance)?;
    Ok(output.complete()?)
}

/// Copies each case's own outputs (`cases/NNN/`) from the first of `folders` that holds its record into
/// `out`, with the record, so that the merged folder holds what an unsharded run writes (a folder that is
/// `out` itself is left as it is).
fn copy_case_folders(folders: &[PathBuf], cases: usize, out: &Path) -> Result<()> {
    let same = |folder: &Path| match (std::fs::canonicalize(folder), std::fs::canonicalize(out)) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    for k in 0..cases {
        let Some(folder) = folders.iter().find(|f| case_path(f, k).exists()) else { continue };
        if same(folder) {
            continue;
        }
        let from = case_folder(folder, k);
        let to = case_folder(out, k);
        std::fs::create_dir_all(&to).map_err(OutputError::io("create", &to))?;
        if let Ok(entries) = std::fs::read_dir(&from) {
            for entry in entries {
                let entry = entry.map_err(OutputError::io("read", &from))?;
                if entry.file_type().is_ok_and(|t| t.is_file()) {
                    let bytes = std::fs::read(entry.path()).map_err(OutputError::io("read", entry.path()))?;
                    write_atomically(&to.join(entry.file_name()), |o| o.write_all(&bytes))?;
                }
            }
        }
        let record = std::fs::read(case_path(folder, k)).map_err(|source| BatchError::ReadCase { index: k, source })?;
        write_atomically(&case_path(out, k), |o| o.write_all(&record))?;
    }
    Ok(())
}

/// Refuses `folder` unless it is an output folder of the sweep whose text has `input_digest`.
fn check_folder(folder: &Path, input_digest: &str, origin: &str) -> Result<()> {
    let found = manifests(folder).map_err(|source| BatchError::Merge { folder: folder.to_path_buf(), source })?;
    if found.is_empty() {
        return Err(BatchError::Refused(format!(
            "{} holds no manifest: it is not the output folder of `dem sweep {origin} --shard K/N`",
            folder.display()
        )));
    }
    for (name, manifest) in found {
        if manifest.input_digest != input_digest {
            return Err(BatchError::Refused(format!(
                "{} holds the results of `dem {} {}` (its {name} has input digest {}, {origin} has {input_digest}): \
                 it is not a folder of this sweep",
                folder.display(),
                manifest.command,
                manifest.input,
                manifest.input_digest
            )));
        }
    }
    Ok(())
}

/// Every case of `cases` (label, and why it cannot run if it cannot) as kept in the first of `folders` that
/// holds it, a case that cannot run as its failure: refused if a kept case has another label than the
/// sweep's (a case of another sweep) or if cases that can run are in none of the folders (named).
fn gather<T: DeserializeOwned>(
    folders: &[PathBuf],
    cases: &[(String, Option<String>)],
    origin: &str,
) -> Result<Outcomes<T>> {
    let mut found = Vec::new();
    let mut missing = Vec::new();
    for (k, (label, refused)) in cases.iter().enumerate() {
        if let Some(why) = refused {
            found.push((label.clone(), Err(BatchError::CannotRun(why.clone()))));
            continue;
        }
        let mut record = None;
        for folder in folders {
            if let Some(kept) = read_case::<T>(folder, k)? {
                if kept.label != *label {
                    return Err(BatchError::Refused(format!(
                        "{} holds the case `{}`, but case {k:03} of {origin} is `{label}`: the folder holds cases of \
                         another sweep",
                        case_path(folder, k).display(),
                        kept.label
                    )));
                }
                record = Some(kept);
                break;
            }
        }
        match record {
            Some(kept) => found.push((label.clone(), Ok((kept.result, kept.wall_seconds)))),
            None => missing.push(format!("{k:03} ({label})")),
        }
    }
    if !missing.is_empty() {
        let shown: Vec<String> = folders.iter().map(|f| f.display().to_string()).collect();
        return Err(BatchError::Refused(format!(
            "{} of the {} cases of {origin} are in none of {}: case {}{}; run the shards that hold them (`dem sweep \
             {origin} --plan --shard K/N` lists a shard's cases)",
            missing.len(),
            cases.len(),
            shown.join(", "),
            missing.iter().take(5).cloned().collect::<Vec<_>>().join(", case "),
            if missing.len() > 5 { ", …" } else { "" }
        )));
    }
    Ok(Outcomes { cases: found })
}
