//! A shear flow with `replicas: R`: the scene run from `R` independent seeds
//! ([`dem_scene::replicas::replica_seed`]) in parallel ([`crate::replica_set`]), each into `OUT/replicas/NN/` (what `dem run` writes
//! for one run, without snapshots or checkpoints), then `OUT/replicas.csv` (a row per replica: its seed and
//! every output with its error and `n_eff`) and `OUT/summary.txt`: each replica, and per output the ensemble
//! mean ± its standard error, the replicas' spread and `chi^2/dof` against their own errors
//! ([`dem_shear::Ensemble`]).

use crate::error::Result;
use crate::replica_set::{self, EnsembleLine, run_each, summary_ensembles, summary_head};
use dem_files::laws::shear_scene;
use dem_output::write_atomically;
use dem_scene::{ShearCellResult, ShearCellScene};
use dem_shear::{Ensemble, Estimate, ShearAverages};
use std::path::Path;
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

/// Runs the `scene.replicas` replicas of `scene` in parallel, writing each into its folder and the ensemble
/// into `out`; `report` hears of each replica that finishes. Returns the summary and the replicas.
pub fn run_shear_replicas(
    scene: &ShearCellScene,
    out: &Path,
    report: &(dyn Fn(String) + Sync),
) -> Result<(String, ShearReplicas)> {
    let start = Instant::now();
    let runs = run_each(scene.replicas, out, report, |r, folder| {
        let replica = scene.replica(r);
        let began = Instant::now();
        let result = shear_scene(&replica, &mut |_, _| {})?;
        crate::shear_files::write_shear(folder, &result, began.elapsed().as_secs_f64())?;
        Ok((replica.seed, result))
    })?;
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
    let columns: Vec<String> = OUTPUTS.iter().map(|(name, _, _)| name.to_string()).collect();
    let rows: Vec<(u64, Vec<Estimate>)> = replicas
        .runs
        .iter()
        .map(|(seed, result)| (*seed, OUTPUTS.iter().map(|(_, _, of)| of(&result.averages)).collect()))
        .collect();
    replica_set::write_table(out, &columns, &rows)
}

fn summary(replicas: &ShearReplicas, wall: f64) -> String {
    let count = replicas.runs.len();
    let mut text = summary_head(count);
    for (r, (seed, result)) in replicas.runs.iter().enumerate() {
        let a = &result.averages;
        let flag = if OUTPUTS.iter().any(|(_, _, of)| !of(a).converged) { " [errors not converged]" } else { "" };
        text += &format!(
            "  {r:02} (seed {seed}): tau* = {}, kinetic {}{flag}\n",
            a.shear_stress.describe(4),
            a.shear_stress_kinetic.describe(4)
        );
    }
    let lines: Vec<EnsembleLine> = OUTPUTS
        .iter()
        .zip(&replicas.ensembles)
        .map(|((_, label, _), ensemble)| EnsembleLine { label, ensemble, has_error_bars: true })
        .collect();
    text + &summary_ensembles(count, "", &lines, wall)
}
