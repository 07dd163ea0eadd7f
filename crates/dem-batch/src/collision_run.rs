//! A two-rod collision run to its folder: the energy history as CSV and a chart (Fig. 2), the summary, and
//! snapshots (also each case of a collision sweep's own outputs).

use crate::error::Result;
use dem_files::laws::collide;
use dem_output::{Chart, Curve, SeriesLabelPosition, SnapshotFormat, Snapshots, draw, write_atomically, write_csv};
use dem_scene::{CollisionResult, CollisionScene, EnergySample};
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
pub fn energy_chart(path: &Path, title: &str, series: &[EnergySample]) -> dem_output::Result<()> {
    let curve = |label: &str, f: fn(&EnergySample) -> f64| Curve {
        label: label.to_string(),
        points: series.iter().map(|e| (e.time * 1e3, f(e))).collect(),
        errors: None,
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
    let broken = match result.broken_bonds {
        0 => String::new(),
        n => format!("bonds broken: {n}\n"),
    };
    broken
        + &format!(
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

/// Writes a collision's `energy.csv`, `energy.svg` and `summary.txt` under `out`; returns the summary.
/// The chart is titled `title`.
pub fn write_collision(out: &Path, result: &CollisionResult, wall: f64, title: &str) -> Result<String> {
    write_csv(&out.join("energy.csv"), &ENERGY_HEADER, &energy_rows(&result.series))?;
    energy_chart(&out.join("energy.svg"), title, &result.series)?;
    let text = summary(result, wall);
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    Ok(text)
}

/// Runs `scene` and writes its results under `out` (`energy.csv`, `energy.svg`, `summary.txt`, a snapshot
/// every `snapshot_every` samples in `format`); returns the summary.
pub fn run_collision(
    scene: &CollisionScene,
    out: &Path,
    snapshot_every: usize,
    format: SnapshotFormat,
) -> Result<String> {
    let mut snapshots = Snapshots::new(out.join("snapshots"), "collision", snapshot_every).format(format);
    let start = Instant::now();
    let result = collide(scene, &mut |world, sample| snapshots.observe(world, sample))?;
    let wall = start.elapsed().as_secs_f64();
    snapshots.finish()?;
    write_collision(out, &result, wall, "Two-rod collision: energy history")
}
