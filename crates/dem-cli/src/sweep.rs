//! `dem sweep`: the cases of a sweep file run in parallel, each kept in `OUT/cases/` as it finishes, then
//! written as `results.csv` with charts; or one shard of the cases (`--shard K/N`), kept for a merge.

use anyhow::{Result, bail};
use dem_batch::{Part, Shard};
use dem_files::{SceneFile, parse, read};
use dem_output::{OutputFolder, Reuse};
use std::path::Path;

/// Runs the sweep in `path` and writes results under `out` (a sweep run again into its folder goes on from
/// the cases already finished; `force` replaces another run's results). With `shard`, runs that part of the
/// cases only and keeps them in `out/cases/` (its manifest `out/manifest.shard-K-of-N.ron`), for a merge.
pub fn sweep(path: &Path, out: &Path, force: bool, shard: Option<Shard>) -> Result<()> {
    let (text, origin) = read(path)?;
    let SceneFile::Sweep(sweep) = parse(&text, &origin)? else {
        bail!("{origin} holds a single scene: run it with `dem run {origin}`");
    };
    let file = SceneFile::Sweep(sweep);
    let plan = dem_files::plan(&file, &text, &origin)?;
    eprintln!("{plan}");
    // A sweep none of whose cases can run is refused before any work.
    if plan.refused().count() == plan.cases.len() {
        plan.runnable()?;
    }
    let refused: Vec<Option<String>> = plan.cases.iter().map(|(_, p)| p.as_ref().err().cloned()).collect();
    if let n @ 1.. = plan.refused().count() {
        eprintln!("{n} of {} cases cannot run: they are reported as failed with the others' results", plan.cases.len());
    }
    let SceneFile::Sweep(sweep) = file else { unreachable!("a sweep") };
    let part = shard.map(|shard| Part::of(shard, &plan));
    let output = match &part {
        None => OutputFolder::open(out, "sweep", &origin, &text, Reuse::Continue, force)?,
        Some(part) => {
            eprintln!("shard {}: {} of {} cases", part.shard, part.cases.len(), plan.cases.len());
            let command = format!("sweep --shard {}", part.shard);
            let output = OutputFolder::open(out, &command, &origin, &text, Reuse::Share(part.shard.name()), false)?;
            output.declare(&["cases"])?;
            output
        }
    };
    dem_batch::sweep_results::run(&sweep, &refused, out, part.as_ref())?;
    Ok(output.complete()?)
}
