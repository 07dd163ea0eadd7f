//! `dem sweep merge SWEEP.ron DIR… --out OUT`: the results of a sweep from the cases its shards kept in one
//! or more folders: the same CSV and charts as the sweep run on one machine (the wall times aside).
//!
//! Every folder must be of this sweep (each manifest's input digest is the sweep file's), every case must be
//! kept in one of them under its label, and the collision sweep's shards must agree on `beta_c`; otherwise
//! the merge is refused, naming the folder or the missing cases, before it writes anything.

use crate::calibration::Calibration;
use crate::cases::{Outcomes, Provenance, case_path, read_case};
use crate::output::{OutputFolder, Reuse, digest, manifests};
use crate::plan::shear_cases;
use crate::scene::{SceneFile, parse, read};
use anyhow::{Context, Result, bail};
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};

/// Merges the cases of the sweep in `path` kept in `folders` and writes its results under `out`.
pub fn merge(path: &Path, folders: &[PathBuf], out: &Path) -> Result<()> {
    let (text, origin) = read(path)?;
    let file = parse(&text, &origin)?;
    if let SceneFile::TwoRodCollision(_) | SceneFile::ShearFlow(_) | SceneFile::Scene(_) = file {
        bail!("{origin} holds a single scene, not a sweep: there is nothing to merge");
    }
    let input_digest = digest(text.as_bytes());
    for folder in folders {
        check_folder(folder, &input_digest, &origin)?;
    }
    let provenance = Provenance::Merged(folders.len());
    match file {
        SceneFile::CollisionSweep(sweep) => {
            let calibration = Calibration::gather(folders)?;
            let cases = calibration.cases(&sweep)?;
            let outcomes = gather(folders, &cases, &origin)?;
            let output = OutputFolder::open(out, "sweep merge", &origin, &text, Reuse::Continue, false)?;
            crate::sweep::collision_results(&sweep, &calibration, &cases, &outcomes, out, &provenance)?;
            output.complete()
        }
        SceneFile::ShearSweep(sweep) => {
            let cases = shear_cases(&sweep)?;
            let outcomes = gather(folders, &cases, &origin)?;
            let output = OutputFolder::open(out, "sweep merge", &origin, &text, Reuse::Continue, false)?;
            crate::shear::shear_results(&sweep, &cases, &outcomes, out, &provenance)?;
            output.complete()
        }
        SceneFile::TwoRodCollision(_) | SceneFile::ShearFlow(_) | SceneFile::Scene(_) => unreachable!("refused above"),
    }
}

/// Refuses `folder` unless it is an output folder of the sweep whose text has `input_digest`.
fn check_folder(folder: &Path, input_digest: &str, origin: &str) -> Result<()> {
    let found = manifests(folder).with_context(|| format!("cannot merge {}", folder.display()))?;
    if found.is_empty() {
        bail!(
            "{} holds no manifest: it is not the output folder of `dem sweep {origin} --shard K/N`",
            folder.display()
        );
    }
    for (name, manifest) in found {
        if manifest.input_digest != input_digest {
            bail!(
                "{} holds the results of `dem {} {}` (its {name} has input digest {}, {origin} has {input_digest}): \
                 it is not a folder of this sweep",
                folder.display(),
                manifest.command,
                manifest.input,
                manifest.input_digest
            );
        }
    }
    Ok(())
}

/// Every case of `cases` as kept in the first of `folders` that holds it: refused if a kept case has another
/// label than the sweep's (a case of another sweep) or if cases are in none of the folders (named).
fn gather<I, T: DeserializeOwned>(folders: &[PathBuf], cases: &[(String, I)], origin: &str) -> Result<Outcomes<T>> {
    let mut found = Vec::new();
    let mut missing = Vec::new();
    for (k, (label, _)) in cases.iter().enumerate() {
        let mut record = None;
        for folder in folders {
            if let Some(kept) = read_case::<T>(folder, k)? {
                if kept.label != *label {
                    bail!(
                        "{} holds the case `{}`, but case {k:03} of {origin} is `{label}`: the folder holds cases of \
                         another sweep",
                        case_path(folder, k).display(),
                        kept.label
                    );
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
        bail!(
            "{} of the {} cases of {origin} are in none of {}: case {}{}; run the shards that hold them (`dem sweep \
             {origin} --plan --shard K/N` lists a shard's cases)",
            missing.len(),
            cases.len(),
            shown.join(", "),
            missing.iter().take(5).cloned().collect::<Vec<_>>().join(", case "),
            if missing.len() > 5 { ", …" } else { "" }
        );
    }
    Ok(Outcomes { cases: found })
}
