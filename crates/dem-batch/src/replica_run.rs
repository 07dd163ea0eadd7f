//! A shear flow with `replicas: R`: the scene run from `R` independent seeds
//! ([`dem_scene::replicas::replica_seed`]) in parallel, each into `OUT/replicas/NN/` (what `dem run` writes
//! for one run, without snapshots or checkpoints), then `OUT/replicas.csv` (a row per replica: its seed and
//! every output with its error and `n_eff`) and `OUT/summary.txt`: each replica, and per output the ensemble
//! mean ± its standard error, the replicas' spread and `chi^2/dof` against their own errors
//! ([`dem_shear::Ensemble`]).

use crate::error::Result;
use dem_files::laws::shear_scene;
use dem_output::write_atomically;
use dem_scene::{ShearCellResult, ShearCellScene};
use dem_shear::{Ensemble, Estimate, ShearAverages};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One of a shear flow's averages, read from them.
pub type Output = (&'static str, &'static str, fn(&ShearAverages) -> Estimate);

/// The ensemble outputs: the name in `results.csv`, the name in summaries, and the estimate.
pub const OUTPUTS: [Output; 7] = [
    ("tau_star", "tau*", |a| a.shear_stress),
    ("tau_star_kinetic", "kinetic tau*", |a| a.shear_stress_kinetic),
    ("tau_star_collisional", "collisional tau*", |a| a.shear_stress_collisional),
    ("p_xx_star", "P_xx*", |a| a.normal_stress[0]),
    ("p_yy_star", "P_yy*", |a| a.normal_stress[1]),
    ("p_zz_star", "P_zz*", |a| a.normal_stress[2]),
    ("pressure_star", "pressure*", |a| a.pressure),
];

/// The replicas of a shear flow and their ensembles.
pub struct ShearReplicas {
    /// Each replica's seed and result, in replica order.
    pub runs: Vec<(u64, ShearCellResult)>,
    /// Per output of [`OUTPUTS`], in its order: the ensemble over the replicas.
    pub ensembles: Vec<Ensemble>,
}

/// The folder of replica `r`'s own outputs.
pub fn replica_folder(out: &Path, r: usize) -> PathBuf {
    out.join("replicas").join(format!("{r:02}"))
}

/// Runs the `scene.replicas` replicas of `scene` in parallel, writing each into its folder and the ensemble
/// into `out`; `report` hears of each replica that finishes. Returns the summary and the replicas.
pub fn run_shear_replicas(
    scene: &ShearCellScene,
    out: &Path,
    report: &(dyn Fn(String) + Sync),
) -> Result<(String, ShearReplicas)> {
    let start = Instant::now();
    let runs = (0..scene.replicas)
        .into_par_iter()
        .map(|r| {
            let replica = scene.replica(r);
            let folder = replica_folder(out, r);
            std::fs::create_dir_all(&folder).map_err(dem_output::OutputError::io("create", &folder))?;
            let began = Instant::now();
            let result = shear_scene(&replica, &mut |_, _| {})?;
            crate::shear_files::write_shear(&folder, &result, began.elapsed().as_secs_f64())?;
            report(format!(
                "replica {r:02} (seed {}) finished in {:.1} s",
                replica.seed,
                began.elapsed().as_secs_f64()
            ));
            Ok((replica.seed, result))
        })
        .collect::<Result<Vec<_>>>()?;
    let ensembles = OUTPUTS
        .iter()
        .map(|(_, _, of)| Ensemble::of(&runs.iter().map(|(_, r)| of(&r.averages)).collect::<Vec<_>>()))
        .collect();
    let replicas = ShearReplicas { runs, ensembles };
    write_table(out, &replicas)?;
    let text = summary(&replicas, start.elapsed().as_secs_f64());
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    Ok((text, replicas))
}

fn write_table(out: &Path, replicas: &ShearReplicas) -> Result<()> {
    // Written by hand: a seed is a 64-bit integer, which a float column would round.
    let mut csv = String::from("replica,seed");
    for (name, _, _) in OUTPUTS {
        csv += &format!(",{name},{name}_error,{name}_n_eff");
    }
    csv.push('\n');
    for (r, (seed, result)) in replicas.runs.iter().enumerate() {
        csv += &format!("{r},{seed}");
        for (_, _, of) in OUTPUTS {
            let e = of(&result.averages);
            csv += &format!(",{:e},{:e},{:e}", e.mean, e.error, e.effective_samples);
        }
        csv.push('\n');
    }
    Ok(write_atomically(&out.join("replicas.csv"), |o| o.write_all(csv.as_bytes()))?)
}

/// `chi^2/dof` with the band a correct error bar gives it, `1 ± sqrt(2 / dof)`.
pub(crate) fn chi_square_text(e: &Ensemble) -> String {
    let dof = e.replicas as f64 - 1.0;
    format!("chi2/dof {:.2} (1 ± {:.2} expected)", e.chi_square_per_dof, (2.0 / dof).sqrt())
}

fn summary(replicas: &ShearReplicas, wall: f64) -> String {
    let count = replicas.runs.len();
    let mut text = format!(
        "replicas: {count} runs of the scene from independent seeds (replica 0: the scene's seed; replica r: the \
         r-th SplitMix64 output from it), each in replicas/NN/\n"
    );
    for (r, (seed, result)) in replicas.runs.iter().enumerate() {
        let a = &result.averages;
        let flag = if OUTPUTS.iter().any(|(_, _, of)| !of(a).converged) { " [errors not converged]" } else { "" };
        text += &format!(
            "  {r:02} (seed {seed}): tau* = {}, kinetic {}{flag}\n",
            a.shear_stress.describe(4),
            a.shear_stress_kinetic.describe(4)
        );
    }
    text += &format!(
        "ensemble of {count} (mean ± its standard error; spread: one replica's standard deviation; chi2/dof: the \
         replicas' scatter against their own error bars):\n"
    );
    for ((_, label, _), e) in OUTPUTS.iter().zip(&replicas.ensembles) {
        text +=
            &format!("  {label} = {:.4} ± {:.4}, spread {:.4}, {}\n", e.mean, e.error, e.spread, chi_square_text(e));
    }
    for ((_, label, _), e) in OUTPUTS.iter().zip(&replicas.ensembles) {
        if e.errors_too_small() {
            text += &format!(
                "warning: the replicas of {label} scatter more than their own error bars allow ({}, above the 99 % \
                 point of chi-square): one run's error bar of {label} cannot be trusted; quote the ensemble's\n",
                chi_square_text(e)
            );
        }
    }
    text += &format!("{}\n", dem_shear::statistics::ESTIMATOR);
    text += &format!("wall time: {wall:.1} s\n");
    text
}
