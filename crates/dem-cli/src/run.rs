//! `dem run`: one scene, its energy history as CSV and a chart, its summary, and VTK snapshots.

use crate::chart::{Chart, Curve, SeriesLabelPosition, draw};
use crate::laws::ShearStart;
use crate::output::{write_atomically, write_csv};
use crate::scene::{DEFAULT_SCENE, SceneFile, load, parse};
use crate::snapshots::Snapshots;
use anyhow::{Context, Result, bail};
use dem_shear::{CollisionResult, EnergySample};
use std::path::Path;
use std::time::Instant;

/// Column names of an energy history, each energy divided by the initial total.
pub const ENERGY_HEADER: [&str; 7] =
    ["time_s", "global_kinetic", "local_kinetic", "bond_potential", "contact_elastic", "dissipated", "total"];

/// The rows of an energy history.
pub fn energy_rows(series: &[EnergySample]) -> Vec<Vec<f64>> {
    series
        .iter()
        .map(|e| {
            let total = e.global_kinetic + e.local_kinetic + e.bond_potential + e.contact_elastic + e.dissipated;
            vec![e.time, e.global_kinetic, e.local_kinetic, e.bond_potential, e.contact_elastic, e.dissipated, total]
        })
        .collect()
}

/// The Fig. 2 chart of an energy history.
pub fn energy_chart(path: &Path, title: &str, series: &[EnergySample]) -> Result<()> {
    let curve = |label: &str, f: fn(&EnergySample) -> f64| Curve {
        label: label.to_string(),
        points: series.iter().map(|e| (e.time * 1e3, f(e))).collect(),
    };
    draw(
        path,
        &Chart {
            title,
            x_label: "time (ms)",
            y_label: "energy / initial total energy",
            log_x: false,
            log_y: false,
            curves: vec![
                curve("global kinetic (Eq. 14)", |e| e.global_kinetic),
                curve("local kinetic (Eq. 15)", |e| e.local_kinetic),
                curve("bond potential (Eq. 16)", |e| e.bond_potential),
                curve("contact elastic", |e| e.contact_elastic),
                curve("dissipated", |e| e.dissipated),
            ],
            legend: SeriesLabelPosition::MiddleRight,
            reference: None,
        },
    )
}

fn summary(result: &CollisionResult, wall_seconds: f64) -> String {
    format!(
        "COR (after the last contact episode): {:.5}\nCOR at the end of the first episode: {:.5}\ncontact episodes: {}\n\
         contact damping ratio beta_c: {:.6}\ntime step: {:e} s (stable limit {:e} s)\nsteps: {}\nwall time: {:.3} s\n",
        result.cor,
        result.cor_first_episode,
        result.episodes,
        result.contact_damping_ratio,
        result.time_step,
        result.stable_time_step,
        result.steps,
        wall_seconds
    )
}

/// Continues the shear flow of the checkpoint file `checkpoint`, writing under `out` what the uninterrupted
/// run writes.
pub fn resume(checkpoint: &Path, out: &Path, snapshot_every: usize, checkpoint_every: usize) -> Result<()> {
    let text = std::fs::read_to_string(checkpoint).with_context(|| format!("cannot read {}", checkpoint.display()))?;
    let origin = checkpoint.display().to_string();
    let start = ShearStart::Checkpoint { text: &text, origin: &origin };
    crate::shear::run_shear(start, out, snapshot_every, checkpoint_every)
}

/// Runs `scene` (or the embedded default) and writes its results under `out`; a shear flow writes
/// `checkpoint.ron` every `checkpoint_every` samples (0: never).
pub fn run(scene: Option<&Path>, out: &Path, snapshot_every: usize, checkpoint_every: usize) -> Result<()> {
    let file = match scene {
        Some(path) => load(path)?,
        None => parse(DEFAULT_SCENE, "embedded configs/two_rod_collision.ron")?,
    };
    let scene = match file {
        SceneFile::TwoRodCollision(scene) => scene,
        SceneFile::ShearFlow(scene) => {
            return crate::shear::run_shear(ShearStart::Scene(&scene), out, snapshot_every, checkpoint_every);
        }
        SceneFile::CollisionSweep(_) | SceneFile::ShearSweep(_) => {
            bail!("this file holds a sweep: run it with `dem sweep`")
        }
    };
    if checkpoint_every > 0 {
        bail!("`--checkpoint-every` is for shear flows; a two-rod collision takes seconds and is run again");
    }
    let mut snapshots = Snapshots::new(out.join("snapshots"), "collision", snapshot_every);
    let start = Instant::now();
    let result = crate::laws::collide(&scene, &mut |world, bonds| snapshots.observe(world, bonds))?;
    let wall = start.elapsed().as_secs_f64();
    snapshots.finish()?;
    write_csv(&out.join("energy.csv"), &ENERGY_HEADER, &energy_rows(&result.series))?;
    energy_chart(&out.join("energy.svg"), "Two-rod collision: energy history", &result.series)?;
    let text = summary(&result, wall);
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    print!("{text}");
    println!("results in {}", out.display());
    Ok(())
}
