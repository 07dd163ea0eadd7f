//! A `ShearFlow` scene run to its folder: one Lees–Edwards run (or its resume), its stress time series and
//! steady averages as CSV with a chart and a summary (also each case of a shear-flow sweep's own outputs).

use crate::error::Result;
use dem_files::checkpoint::{CheckpointFile, CheckpointProgress, CheckpointWriter, Resumable, RunOptions};
use dem_files::laws::{ShearStart, shear};
use dem_geometry::ShearedBox;
use dem_integrate::World;
use dem_output::{Chart, Curve, SeriesLabelPosition, Snapshots, draw, write_atomically, write_csv};
use dem_scene::ShearCellResult;
use dem_shear::Estimate;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;
use std::time::Instant;

fn bar(length: u64, template: &str) -> ProgressBar {
    let progress = ProgressBar::new(length);
    progress.set_style(ProgressStyle::with_template(template).expect("a valid template"));
    progress
}

fn estimate(e: &Estimate) -> String {
    format!("{:.4} ± {:.4}", e.mean, e.error)
}

/// The lines on the error bars: each one's effective samples, the estimator, and warnings where an error has
/// not converged or the window's halves differ.
fn error_lines(result: &ShearCellResult) -> String {
    let a = &result.averages;
    let named = [
        ("tau*", a.shear_stress),
        ("kinetic", a.shear_stress_kinetic),
        ("collisional", a.shear_stress_collisional),
        ("-P_yx*", a.shear_stress_yx),
        ("virial", a.virial_shear_stress),
        ("P_xx*", a.normal_stress[0]),
        ("P_yy*", a.normal_stress[1]),
        ("P_zz*", a.normal_stress[2]),
    ];
    let counts: Vec<String> = named.iter().map(|(n, e)| format!("{n} {:.0}", e.effective_samples)).collect();
    let mut text = format!(
        "effective independent samples: {}
{}
",
        counts.join(", "),
        dem_shear::statistics::ESTIMATOR
    );
    let unconverged: Vec<&str> = named.iter().filter(|(_, e)| !e.converged).map(|(n, _)| *n).collect();
    if !unconverged.is_empty() {
        text += &format!(
            "warning: the error of {} has not converged: the averaging window is too short for the series' \
             correlation time, and the error is likely too small (average over more strain, or run replicas)\n",
            unconverged.join(", ")
        );
    }
    let st = &result.steadiness;
    for (name, halves) in [("tau*", st.shear_stress), ("kinetic tau*", st.shear_stress_kinetic)] {
        let z = halves.difference_in_sigmas();
        text += &format!(
            "{name} over the halves of the averaging window: {} then {} ({z:+.1} sigma)\n",
            estimate(&halves.first),
            estimate(&halves.second)
        );
        if halves.drifts() {
            text += &format!(
                "warning: {name} differs between the halves of the averaging window by more than {} sigma: the \
                 start-up may not be over (the most effective samples come from strain {:.3} on)\n",
                dem_shear::stationarity::DRIFT_SIGMAS,
                st.most_samples_start_strain
            );
        }
    }
    text
}

fn summary(result: &ShearCellResult, wall: f64) -> String {
    let a = &result.averages;
    let w = &result.work_balance;
    let broken = match result.broken_bonds {
        0 => String::new(),
        n => format!("bonds broken: {n}\n"),
    };
    broken
        + &format!(
            "rods: {} in a {:.2} x {:.2} x {:.2} mm box\ntime step: {:e} s (stable limit {:e} s), {} steps\n\
         tau* = -P_xy / (rho d_v^2 gamma_dot^2) = {} (kinetic {}, collisional {})\n\
         -P_yx* = {} (symmetry check), per-sphere virial tau* = {}\n\
         P_xx* = {}, P_yy* = {}, P_zz* = {}\n\
         work balance over the averaging window: work {:.4e} ± {:.1e} J = dissipated {:.4e} J + energy change {:.4e} J\n\
         {}\
         wall time: {wall:.1} s\n",
            result.rods,
            result.box_lengths.x * 1e3,
            result.box_lengths.y * 1e3,
            result.box_lengths.z * 1e3,
            result.time_step,
            result.stable_time_step,
            result.steps,
            estimate(&a.shear_stress),
            estimate(&a.shear_stress_kinetic),
            estimate(&a.shear_stress_collisional),
            estimate(&a.shear_stress_yx),
            estimate(&a.virial_shear_stress),
            estimate(&a.normal_stress[0]),
            estimate(&a.normal_stress[1]),
            estimate(&a.normal_stress[2]),
            w.work.mean,
            w.work.error,
            w.dissipated,
            w.energy_change,
            error_lines(result),
        )
}

/// Runs one shear flow from `start` (a scene with `replicas`: [`crate::replica_run`]) and writes `stress.csv`, `stress.svg`, `summary.txt` and VTK snapshots
/// (every `snapshot_every`-th sample) under `out`, and `checkpoint.ron` every `checkpoint_every` samples.
/// A resumed run goes on with the options it was started with (kept in its checkpoint) and writes what the
/// uninterrupted run writes (the wall time of `summary.txt` aside: it counts this process only). Returns the
/// summary.
pub fn run_shear(start: ShearStart<'_>, out: &Path, options: RunOptions) -> Result<String> {
    if let ShearStart::Scene(scene) = start
        && scene.replicas > 1
    {
        if options.checkpoint_every > 0 {
            return Err(crate::BatchError::Refused(
                "`--checkpoint-every` is for one run: a scene with `replicas` runs its replicas without \
                 checkpoints (run a replica alone, with its seed, to checkpoint it)"
                    .into(),
            ));
        }
        let report = |line: String| eprintln!("{line}");
        return Ok(crate::replica_run::run_shear_replicas(scene, out, &report)?.0);
    }
    let (total_strain, shear_rate, samples_done) = match start {
        ShearStart::Scene(scene) => (scene.total_strain, scene.shear_rate, 0),
        ShearStart::Checkpoint { text, origin } => {
            let CheckpointFile::ShearFlow(Resumable { checkpoint: progress, .. }) =
                dem_files::checkpoint::parse::<CheckpointProgress>(text, origin)?;
            (progress.scene.total_strain, progress.scene.shear_rate, progress.samples.len())
        }
    };
    let progress = bar((total_strain * 100.0).ceil() as u64, "{bar:40} strain {msg}, ETA {eta}");
    let mut snapshots = Snapshots::new(out.join("snapshots"), "shear", options.snapshot_every)
        .format(options.snapshot_format)
        .after(samples_done);
    let checkpoints = CheckpointWriter { path: out.join("checkpoint.ron"), options };
    let start_time = Instant::now();
    // Not on a terminal (a batch job's log): a plain line every tenth of the run, with the time to go.
    let plain_log = progress.is_hidden();
    let mut next_tenth = 1;
    let observe = &mut |world: &World<ShearedBox>, bonds: &[(u32, u32)]| {
        let strain = world.time * shear_rate;
        progress.set_position((strain * 100.0) as u64);
        progress.set_message(format!("{strain:.2}"));
        if plain_log && strain >= 0.1 * next_tenth as f64 * total_strain && next_tenth < 10 {
            let elapsed = start_time.elapsed().as_secs_f64();
            let done = strain / total_strain;
            let left = elapsed * (1.0 - done) / done.max(1e-9);
            eprintln!(
                "strain {strain:.3} of {total_strain} ({:.0} %), {elapsed:.1} s so far, ~{left:.1} s to go",
                100.0 * done
            );
            next_tenth = (10.0 * done).floor() as usize + 1;
        }
        snapshots.observe(world, bonds);
    };
    let result = shear(start, observe, &checkpoints)?;
    progress.finish_and_clear();
    snapshots.finish()?;
    let wall = start_time.elapsed().as_secs_f64();
    write_shear(out, &result, wall)
}

/// Writes a shear flow's `stress.csv`, `stress.svg` and `summary.txt` under `out`; returns the summary.
pub fn write_shear(out: &Path, result: &ShearCellResult, wall: f64) -> Result<String> {
    let scale = result.stress_scale;
    let rows: Vec<Vec<f64>> = result
        .samples
        .iter()
        .map(|s| {
            let (kinetic, collisional) = (s.stress.kinetic / scale, s.stress.collisional / scale);
            let total = kinetic + collisional;
            vec![
                s.strain,
                -total[(0, 1)],
                -kinetic[(0, 1)],
                -collisional[(0, 1)],
                total[(0, 0)],
                total[(1, 1)],
                total[(2, 2)],
                s.contacts as f64,
            ]
        })
        .collect();
    let header = [
        "strain",
        "tau_star",
        "tau_star_kinetic",
        "tau_star_collisional",
        "p_xx_star",
        "p_yy_star",
        "p_zz_star",
        "contacts",
    ];
    write_csv(&out.join("stress.csv"), &header, &rows)?;
    let curve = |label: &str, column: usize| Curve {
        label: label.to_string(),
        points: rows.iter().map(|r| (r[0], r[column])).collect(),
        errors: None,
    };
    draw(
        &out.join("stress.svg"),
        &Chart {
            title: &format!("Shear flow: tau* = {}", estimate(&result.averages.shear_stress)),
            x_label: "strain gamma_dot t",
            y_label: "stress / (rho_p d_v^2 gamma_dot^2)",
            log_x: false,
            log_y: false,
            curves: vec![curve("tau* (total)", 1), curve("kinetic", 2), curve("collisional", 3), curve("P_yy*", 5)],
            legend: SeriesLabelPosition::UpperRight,
            reference: None,
        },
    )?;
    let text = summary(result, wall);
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    Ok(text)
}
