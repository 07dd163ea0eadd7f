//! Shear-flow commands: one Lees–Edwards run (`dem run` on a `ShearFlow` scene) and the Fig. 5 sweep
//! (`dem sweep` on a `ShearSweep`, or a shard of it): stress time series and steady averages as CSV with
//! charts.

use crate::cases::{Outcomes, Provenance, run_cases};
use crate::chart::{Chart, Curve, SeriesLabelPosition, draw};
use crate::checkpoint::{CheckpointFile, CheckpointProgress, CheckpointWriter, Resumable, RunOptions};
use crate::laws::{ShearStart, shear, shear_scene};
use crate::output::{write_atomically, write_csv};
use crate::plan::shear_cases;
use crate::scene::ShearSweep;
use crate::shard::Part;
use crate::snapshots::Snapshots;
use anyhow::Result;
use dem_geometry::ShearedBox;
use dem_integrate::World;
use dem_shear::{Estimate, RodModel, ShearCellResult, ShearCellScene};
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

fn summary(result: &ShearCellResult, wall: f64) -> String {
    let a = &result.averages;
    let w = &result.work_balance;
    format!(
        "rods: {} in a {:.2} x {:.2} x {:.2} mm box\ntime step: {:e} s (stable limit {:e} s), {} steps\n\
         tau* = -P_xy / (rho d_v^2 gamma_dot^2) = {} (kinetic {}, collisional {})\n\
         -P_yx* = {} (symmetry check), per-sphere virial tau* = {}\n\
         P_xx* = {}, P_yy* = {}, P_zz* = {}\n\
         work balance over the averaging window: work {:.4e} ± {:.1e} J = dissipated {:.4e} J + energy change {:.4e} J\n\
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
    )
}

/// Runs one shear flow from `start` and writes `stress.csv`, `stress.svg`, `summary.txt` and VTK snapshots
/// (every `snapshot_every`-th sample) under `out`, and `checkpoint.ron` every `checkpoint_every` samples.
/// A resumed run goes on with the options it was started with (kept in its checkpoint) and writes what the
/// uninterrupted run writes (the wall time of `summary.txt` aside: it counts this process only).
pub fn run_shear(start: ShearStart<'_>, out: &Path, options: RunOptions) -> Result<()> {
    let (total_strain, shear_rate, samples_done) = match start {
        ShearStart::Scene(scene) => (scene.total_strain, scene.shear_rate, 0),
        ShearStart::Checkpoint { text, origin } => {
            let CheckpointFile::ShearFlow(Resumable { checkpoint: progress, .. }) =
                crate::checkpoint::parse::<CheckpointProgress>(text, origin)?;
            (progress.scene.total_strain, progress.scene.shear_rate, progress.samples.len())
        }
    };
    let progress = bar((total_strain * 100.0).ceil() as u64, "{bar:40} strain {msg}, ETA {eta}");
    let mut snapshots = Snapshots::new(out.join("snapshots"), "shear", options.snapshot_every).after(samples_done);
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
    let text = summary(&result, wall);
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    print!("{text}");
    println!("results in {}", out.display());
    Ok(())
}

/// Runs the Fig. 5 grid (and rigid rods) in parallel, each case kept under `out/cases/` as it finishes;
/// writes `shear_sweep.csv` and `fig5_shear_stress.svg`. With `part`, runs that shard's cases only.
pub fn sweep_shear(sweep: &ShearSweep, out: &Path, part: Option<&Part>) -> Result<()> {
    let start = Instant::now();
    let cases = shear_cases(sweep)?;
    let run = |scene: &ShearCellScene| shear_scene(scene, &mut |_, _| {});
    if let Some(part) = part {
        return part.report(&run_cases(out, &cases, &part.cases, run), out);
    }
    let all: Vec<usize> = (0..cases.len()).collect();
    let outcomes = run_cases(out, &cases, &all, run);
    shear_results(sweep, &cases, &outcomes, out, &Provenance::Run(start))
}

/// Writes `shear_sweep.csv`, `fig5_shear_stress.svg` and `summary.txt` from the outcomes of every case (run
/// here, or merged), then fails naming the failed cases if any.
pub fn shear_results(
    sweep: &ShearSweep,
    cases: &[(String, ShearCellScene)],
    outcomes: &Outcomes<ShearCellResult>,
    out: &Path,
    provenance: &Provenance,
) -> Result<()> {
    let mut rows = Vec::new();
    let mut rigid = None;
    for ((_, scene), (_, outcome)) in cases.iter().zip(&outcomes.cases) {
        let Ok((r, wall)) = outcome else { continue };
        let a = r.averages;
        let RodModel::Flexible(bond) = scene.model else {
            rigid = Some(a.shear_stress);
            continue;
        };
        rows.push(vec![
            bond.youngs_modulus,
            bond.damping_ratio,
            a.shear_stress.mean,
            a.shear_stress.error,
            a.shear_stress_kinetic.mean,
            a.shear_stress_collisional.mean,
            a.normal_stress[1].mean,
            *wall,
        ]);
    }
    if rows.is_empty() {
        return outcomes.failures();
    }
    let header = [
        "bond_youngs_modulus_pa",
        "bond_damping_ratio",
        "tau_star",
        "tau_star_error",
        "tau_star_kinetic",
        "tau_star_collisional",
        "p_yy_star",
        "wall_s",
    ];
    write_csv(&out.join("shear_sweep.csv"), &header, &rows)?;
    let curves = sweep
        .bond_damping_ratios
        .iter()
        .map(|&b| Curve {
            label: format!("beta_b = {b}"),
            points: rows.iter().filter(|r| r[1] == b).map(|r| (r[0], r[2])).collect(),
            errors: Some(rows.iter().filter(|r| r[1] == b).map(|r| r[3]).collect()),
        })
        .collect();
    draw(
        &out.join("fig5_shear_stress.svg"),
        &Chart {
            title: "Shear stress of flexible rods vs bond Young's modulus (solid fraction 0.1)",
            x_label: "bond Young's modulus E_b (Pa)",
            y_label: "tau* = tau / (rho_p d_v^2 gamma_dot^2)",
            log_x: true,
            log_y: false,
            curves,
            legend: SeriesLabelPosition::LowerRight,
            reference: rigid.map(|rigid| (format!("rigid rods (clumps): {}", estimate(&rigid)), rigid.mean)),
        },
    )?;
    let text = format!(
        "rigid rods tau* = {}\n{}",
        rigid.map_or("(failed)".to_string(), |rigid| estimate(&rigid)),
        provenance.summary(outcomes, 1)
    );
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    print!("{text}");
    println!("results in {}", out.display());
    outcomes.failures()
}
