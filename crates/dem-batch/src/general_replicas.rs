//! A general scene with `replicas: R`: the scene run from `R` independent seeds
//! ([`dem_scene::replicas::replica_seed`]) in parallel, each into `OUT/replicas/NN/` (what `dem run` writes
//! for one run, without snapshots), then `OUT/replicas.csv` (a row per replica: its seed and every
//! measurement with its error and `n_eff`) and `OUT/summary.txt`: each replica, and per measurement the
//! ensemble mean ± its standard error `s / sqrt(R)`, the replicas' spread `s` and, for a measurement with an
//! error bar (a block average), `chi^2/dof` of the replicas against their own errors ([`dem_shear::Ensemble`]).

use crate::error::Result;
use crate::general_run::run_in;
use crate::replica_run::{chi_square_text, replica_folder};
use dem_output::{SnapshotFormat, write_atomically};
use dem_scene::{GeneralResult, GeneralScene};
use dem_shear::Ensemble;
use rayon::prelude::*;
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
    let runs = (0..scene.replicas)
        .into_par_iter()
        .map(|r| {
            let replica = scene.replica(r);
            let folder = replica_folder(out, r);
            std::fs::create_dir_all(&folder).map_err(dem_output::OutputError::io("create", &folder))?;
            let began = Instant::now();
            let (result, _) = run_in(&replica, origin, &folder, 0, format, false)?;
            report(format!(
                "replica {r:02} (seed {}) finished in {:.1} s",
                replica.seed,
                began.elapsed().as_secs_f64()
            ));
            Ok((replica.seed, result))
        })
        .collect::<Result<Vec<_>>>()?;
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
    // Written by hand: a seed is a 64-bit integer, which a float column would round.
    let mut csv = String::from("replica,seed");
    for (name, _) in &replicas.ensembles {
        let column = name.replace([' ', ','], "_");
        csv += &format!(",{column},{column}_error,{column}_n_eff");
    }
    csv.push('\n');
    for (r, (seed, result)) in replicas.runs.iter().enumerate() {
        csv += &format!("{r},{seed}");
        for (_, e) in &result.measured {
            csv += &format!(",{:e},{:e},{:e}", e.mean, e.error, e.effective_samples);
        }
        csv.push('\n');
    }
    Ok(write_atomically(&out.join("replicas.csv"), |o| o.write_all(csv.as_bytes()))?)
}

fn summary(replicas: &GeneralReplicas, wall: f64) -> String {
    let count = replicas.runs.len();
    let mut text = format!(
        "replicas: {count} runs of the scene from independent seeds (replica 0: the scene's seed; replica r: the \
         r-th SplitMix64 output from it), each in replicas/NN/\n"
    );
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
    text += &format!(
        "ensemble of {count} (mean ± its standard error; spread: one replica's standard deviation; chi2/dof: the \
         replicas' scatter against their own error bars, for block averages):\n"
    );
    for (m, (name, e)) in replicas.ensembles.iter().enumerate() {
        let chi = if has_error_bars(replicas, m) { format!(", {}", chi_square_text(e)) } else { String::new() };
        text += &format!("  {name} = {:.4} ± {:.4}, spread {:.4}{chi}\n", e.mean, e.error, e.spread);
    }
    for (m, (name, e)) in replicas.ensembles.iter().enumerate() {
        if has_error_bars(replicas, m) && e.errors_too_small() {
            text += &format!(
                "warning: the replicas of {name} scatter more than their own error bars allow ({}, above the 99 % \
                 point of chi-square): one run's error bar of {name} cannot be trusted; quote the ensemble's\n",
                chi_square_text(e)
            );
        }
    }
    text += &format!("{}\n", dem_shear::statistics::ESTIMATOR);
    text += &format!("wall time: {wall:.1} s\n");
    text
}
