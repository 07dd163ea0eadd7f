//! A general scene with `replicas: R`: the scene run from `R` independent seeds
//! ([`dem_scene::replicas::replica_seed`]) in parallel ([`crate::replica_set`]), each into `OUT/replicas/NN/` (what `dem run` writes
//! for one run, without snapshots), then `OUT/replicas.csv` (a row per replica: its seed and every
//! measurement with its error and `n_eff`) and `OUT/summary.txt`: each replica, and per measurement the
//! ensemble mean ± its standard error `s / sqrt(R)`, the replicas' spread `s` and, for a measurement with an
//! error bar (a block average), `chi^2/dof` of the replicas against their own errors ([`dem_shear::Ensemble`]).

use crate::error::Result;
use crate::general_run::run_in;
use crate::replica_set::{self, EnsembleLine, run_each, summary_ensembles, summary_head};
use dem_output::{SnapshotFormat, write_atomically};
use dem_scene::{GeneralResult, GeneralScene};
use dem_shear::{Ensemble, Estimate};
use std::path::Path;
use std::time::Instant;

/// The replicas of a general scene and their ensembles.
pub struct GeneralReplicas {
    /// Each replica's seed and result, in replica order.
    pub runs: Vec<(u64, GeneralResult)>,
    /// Per measurement, in the scene's order: its name and the ensemble over the replicas.
    pub ensembles: Vec<(String, Ensemble)>,
}

/// Runs the `scene.replicas` replicas of `scene` (read from `origin`) in parallel, each into its folder, and
/// the ensemble into `out`; `report` hears of each replica that finishes. Returns the summary and the
/// replicas.
pub fn run_general_replicas(
    scene: &GeneralScene,
    origin: &str,
    out: &Path,
    format: SnapshotFormat,
    report: &(dyn Fn(String) + Sync),
) -> Result<(String, GeneralReplicas)> {
    let start = Instant::now();
    let runs = run_each(scene.replicas, out, report, |r, folder| {
        let replica = scene.replica(r);
        let (result, _) = run_in(&replica, origin, folder, 0, format, false)?;
        Ok((replica.seed, result))
    })?;
    let names: Vec<String> = runs[0].1.measured.iter().map(|(name, _)| name.clone()).collect();
    let ensembles = names
        .iter()
        .enumerate()
        .map(|(m, name)| (name.clone(), Ensemble::of(&runs.iter().map(|(_, r)| r.measured[m].1).collect::<Vec<_>>())))
        .collect();
    let replicas = GeneralReplicas { runs, ensembles };
    write_table(out, &replicas)?;
    let text = summary(&replicas, start.elapsed().as_secs_f64());
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    Ok((text, replicas))
}

/// Whether every replica's estimate of measurement `m` has an error bar (a block average; a last value,
/// such as a packing fraction at rest, has none, and `chi^2` means nothing for it).
fn has_error_bars(replicas: &GeneralReplicas, m: usize) -> bool {
    replicas.runs.iter().all(|(_, r)| r.measured[m].1.error > 0.0 && r.measured[m].1.effective_samples.is_finite())
}

fn write_table(out: &Path, replicas: &GeneralReplicas) -> Result<()> {
    let columns: Vec<String> = replicas.ensembles.iter().map(|(name, _)| name.replace([' ', ','], "_")).collect();
    let rows: Vec<(u64, Vec<Estimate>)> =
        replicas.runs.iter().map(|(seed, result)| (*seed, result.measured.iter().map(|(_, e)| *e).collect())).collect();
    replica_set::write_table(out, &columns, &rows)
}

fn summary(replicas: &GeneralReplicas, wall: f64) -> String {
    let count = replicas.runs.len();
    let mut text = summary_head(count);
    for (r, (seed, result)) in replicas.runs.iter().enumerate() {
        let values: Vec<String> = result
            .measured
            .iter()
            .map(|(name, e)| {
                if e.effective_samples.is_finite() {
                    format!("{name} = {}", e.describe(4))
                } else {
                    format!("{name} = {:.4}", e.mean)
                }
            })
            .collect();
        text += &format!("  {r:02} (seed {seed}): {}\n", values.join(", "));
    }
    let lines: Vec<EnsembleLine> = replicas
        .ensembles
        .iter()
        .enumerate()
        .map(|(m, (label, ensemble))| EnsembleLine { label, ensemble, has_error_bars: has_error_bars(replicas, m) })
        .collect();
    text + &summary_ensembles(count, ", for block averages", &lines, wall)
}
