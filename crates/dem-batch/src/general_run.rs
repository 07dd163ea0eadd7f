//! A general scene run to its folder (`Scene((…))`): the energy history with gravity and wall work
//! (`energy.csv`, `energy.svg`), the force on every wall (`walls.csv`), the measurements over time
//! (`measurements.csv`, `measurements.svg`) and summarised (`summary.txt`), a picture of the last state
//! (`scene.svg`) and VTK snapshots.

use crate::error::Result;
use dem_files::checkpoint::{CheckpointKind, CheckpointWriter, GeneralProgress, Resumable, RunOptions};
use dem_files::folder_of;
use dem_files::laws::{GeneralStart, general_watched};
use dem_output::{Chart, Curve, SeriesLabelPosition, SnapshotFormat, Snapshots, draw, write_atomically, write_csv};
use dem_scene::{GeneralResult, GeneralScene, SphereWatch, SpheresUnwatched};
use std::path::Path;
use std::time::Instant;

/// A general scene (or the resume of one) on an MPI rank other than 0: the same steps and collectives as
/// rank 0 (which writes everything), nothing observed or written here.
pub fn compute_only(start: Start<'_>) -> Result<()> {
    let none = CheckpointWriter { path: Default::default(), options: RunOptions::default() };
    run_watched(start, &mut SpheresUnwatched, &none)?;
    Ok(())
}

/// Where a general run starts: its scene read from `origin` (its files are read relative to it), or a
/// checkpoint's text read from `origin`.
#[derive(Clone, Copy)]
pub enum Start<'a> {
    /// From time 0.
    Scene { scene: &'a GeneralScene, origin: &'a str },
    /// From a checkpoint of `dem run --checkpoint-every`.
    Checkpoint { text: &'a str, origin: &'a str },
}

/// Runs a general scene from `start` with the laws it asks for; `watch` sees every sample, `checkpoints`
/// gets every `checkpoints.options.checkpoint_every`-th.
fn run_watched(start: Start<'_>, watch: &mut dyn SphereWatch, checkpoints: &CheckpointWriter) -> Result<GeneralResult> {
    match start {
        Start::Scene { scene, origin } => {
            // Absolute, so that a checkpoint's resume finds the walls' files from wherever it is started.
            let folder = folder_of(origin);
            let folder = std::fs::canonicalize(folder).unwrap_or_else(|_| folder.to_path_buf());
            Ok(general_watched(GeneralStart::Scene { scene, folder: &folder }, watch, checkpoints)?)
        }
        Start::Checkpoint { text, origin } => {
            Ok(general_watched(GeneralStart::Checkpoint { text, origin }, watch, checkpoints)?)
        }
    }
}

/// What a general run shows as it goes: a progress line every tenth of the run (with `log`), a snapshot
/// where one is due (the samples it asks the whole for), and the last state seen, for the picture.
struct GeneralWatch {
    snapshots: Snapshots,
    start: Instant,
    duration: f64,
    log: bool,
    next_tenth: usize,
    last: Option<(dem_core::Spheres, f64)>,
}

impl SphereWatch for GeneralWatch {
    fn wants_whole(&self) -> bool {
        self.snapshots.due()
    }

    fn observe(&mut self, time: f64, whole: Option<(&dem_core::Spheres, &dyn dem_integrate::Sample)>) {
        match whole {
            Some((spheres, sample)) => {
                self.snapshots.observe_sample(spheres, sample, time);
                self.last = Some((spheres.clone(), time));
            }
            None => self.snapshots.pass(),
        }
        let duration = self.duration;
        if self.log && time >= 0.1 * self.next_tenth as f64 * duration && self.next_tenth < 10 {
            let elapsed = self.start.elapsed().as_secs_f64();
            eprintln!("t = {time:.4} of {duration} s, {elapsed:.1} s so far");
            self.next_tenth = (10.0 * time / duration).floor() as usize + 1;
        }
    }
}

/// Runs a general scene read from `origin` (its files are read relative to it) and writes its results
/// under `out`, a snapshot every `snapshot_every` samples in `format` (progress lines on stderr with `log`):
/// the result and the summary written.
pub fn run_in(
    scene: &GeneralScene,
    origin: &str,
    out: &Path,
    snapshot_every: usize,
    format: SnapshotFormat,
    log: bool,
) -> Result<(GeneralResult, String)> {
    let options = RunOptions { snapshot_every, checkpoint_every: 0, snapshot_format: format };
    run_from(Start::Scene { scene, origin }, out, options, log)
}

/// Runs a general scene from `start` and writes its results under `out` with `options` (snapshots, and
/// `checkpoint.ron` every `options.checkpoint_every` samples after the first); progress lines on stderr with
/// `log`. A resumed run goes on with the options it was started with (the caller takes them from its
/// checkpoint) and writes what the uninterrupted run writes (the wall time of `summary.txt` aside: it counts
/// this process only). Returns the result and the summary written.
pub fn run_from(start: Start<'_>, out: &Path, options: RunOptions, log: bool) -> Result<(GeneralResult, String)> {
    let (scene, samples_done) = match start {
        Start::Scene { scene, .. } => (scene.clone(), 0),
        Start::Checkpoint { text, origin } => {
            let Resumable { checkpoint: GeneralProgress { scene, samples }, .. } =
                dem_files::checkpoint::parse_kind(text, origin, CheckpointKind::Scene)?;
            (scene, samples.len())
        }
    };
    let scene = &scene;
    let snapshots = Snapshots::new(out.join("snapshots"), "scene", options.snapshot_every)
        .format(options.snapshot_format)
        .after(samples_done);
    let checkpoints = CheckpointWriter { path: out.join("checkpoint.ron"), options };
    let start_time = Instant::now();
    let mut watch =
        GeneralWatch { snapshots, start: start_time, duration: scene.duration, log, next_tenth: 1, last: None };
    let result = run_watched(start, &mut watch, &checkpoints)?;
    let wall = start_time.elapsed().as_secs_f64();
    watch.snapshots.finish()?;
    write_outputs(scene, &result, out)?;
    if let Some((spheres, time)) = &watch.last {
        dem_output::scene_picture::write(&out.join("scene.svg"), scene, spheres, *time)?;
    }
    let mut text = format!(
        "spheres: {}, bodies: {}\ntime step: {:e} s (stable limit {:e} s), {} steps{}\n",
        result.spheres,
        result.bodies,
        result.time_step,
        result.stable_time_step,
        result.steps,
        if result.at_rest { " (stopped: at rest)" } else { "" }
    );
    let driven = scene.boundaries.shear().is_some();
    if driven {
        text += "energy balance: not closed (the Lees-Edwards images do work on the spheres that is not booked)\n";
    } else if let (Some(first), Some(last)) = (result.samples.first(), result.samples.last()) {
        // Relative to the energy the run turned over: a drum's total starts near zero (gravity's zero at its
        // axis) while the walls put in and the contacts dissipate far more.
        let turned_over = [
            first.total().abs(),
            last.kinetic,
            last.dissipated,
            last.wall_work.abs(),
            (last.gravity_potential - first.gravity_potential).abs(),
        ]
        .into_iter()
        .fold(f64::MIN_POSITIVE, f64::max);
        let drift = (last.total() - first.total()) / turned_over;
        text += &format!(
            "energy balance (kinetic + bond + contact + dissipated + gravity - wall work): drift {drift:.2e} of the \
             energy turned over ({turned_over:.3e} J: the largest of the initial total, the dissipation, the walls' \
             work, the change of gravity's potential)\n"
        );
    }
    for (name, estimate) in &result.measured {
        if estimate.effective_samples.is_finite() {
            let n_eff = estimate.effective_samples;
            text += &format!("{name}: {:.4} ± {:.4} (n_eff {n_eff:.0})\n", estimate.mean, estimate.error);
        } else {
            text += &format!("{name}: {:.4}\n", estimate.mean);
        }
    }
    if result.measured.iter().any(|(_, e)| e.effective_samples.is_finite()) {
        text += &format!("{}\n", dem_shear::statistics::ESTIMATOR);
    }
    let unconverged: Vec<&str> =
        result.measured.iter().filter(|(_, e)| !e.converged).map(|(name, _)| name.as_str()).collect();
    if !unconverged.is_empty() {
        text += &format!(
            "warning: the error of {} has not converged: the series is too short for its correlation time, and \
             the error is likely too small (measure over a longer time, or run replicas)\n",
            unconverged.join(", ")
        );
    }
    text += &format!("wall time: {wall:.2} s\n");
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    Ok((result, text))
}

fn write_outputs(scene: &GeneralScene, result: &GeneralResult, out: &Path) -> dem_output::Result<()> {
    let header = [
        "time_s",
        "kinetic_j",
        "bond_potential_j",
        "contact_elastic_j",
        "dissipated_j",
        "gravity_potential_j",
        "wall_work_j",
        "total_j",
    ];
    let rows: Vec<Vec<f64>> = result
        .samples
        .iter()
        .map(|s| {
            vec![
                s.time,
                s.kinetic,
                s.bond_potential,
                s.contact_elastic,
                s.dissipated,
                s.gravity_potential,
                s.wall_work,
                s.total(),
            ]
        })
        .collect();
    write_csv(&out.join("energy.csv"), &header, &rows)?;
    let curve = |label: &str, column: usize| Curve::of_column(label, &rows, column);
    draw(
        &out.join("energy.svg"),
        &Chart {
            title: "Energy history (gravity and wall work included: the total is conserved)",
            x_label: "time (s)",
            y_label: "energy (J)",
            log_x: false,
            log_y: false,
            curves: vec![
                curve("kinetic", 1),
                curve("bond potential", 2),
                curve("contact elastic", 3),
                curve("dissipated", 4),
                curve("total", 7),
            ],
            legend: SeriesLabelPosition::MiddleRight,
            reference: None,
        },
    )?;
    if !scene.walls.is_empty() {
        let mut header: Vec<String> = vec!["time_s".into()];
        for w in 0..scene.walls.len() {
            header.extend(["x", "y", "z"].map(|a| format!("wall{w}_force_{a}_n")));
        }
        let rows: Vec<Vec<f64>> = result
            .samples
            .iter()
            .map(|s| std::iter::once(s.time).chain(s.wall_forces.iter().flat_map(|f| [f.x, f.y, f.z])).collect())
            .collect();
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        write_csv(&out.join("walls.csv"), &header, &rows)?;
    }
    if !scene.measurements.is_empty() {
        let mut header: Vec<String> = vec!["time_s".into()];
        header.extend(result.measured.iter().map(|(name, _)| name.replace(' ', "_").replace(['(', ')'], "")));
        // A measurement that cannot be made yet (an empty box, too few spheres) is left out of the rows.
        let rows: Vec<Vec<f64>> = result
            .samples
            .iter()
            .filter(|s| s.measurements.iter().all(|m| m.is_finite()))
            .map(|s| std::iter::once(s.time).chain(s.measurements.iter().copied()).collect())
            .collect();
        let header: Vec<&str> = header.iter().map(String::as_str).collect();
        write_csv(&out.join("measurements.csv"), &header, &rows)?;
        // The chart: each measurement's main columns (a stress's pressure and shear stress, not its parts).
        let main = |name: &str| !(name.contains("kinetic") || name.contains("collisional") || name.starts_with("P_"));
        let curves = result
            .measured
            .iter()
            .enumerate()
            .filter(|(_, (name, _))| main(name))
            .map(|(k, (name, _))| Curve {
                label: name.clone(),
                points: rows.iter().map(|r| (r[0], r[k + 1])).collect(),
                errors: None,
            })
            .collect();
        draw(
            &out.join("measurements.svg"),
            &Chart {
                title: "Measurements",
                x_label: "time (s)",
                y_label: "value (units in the legend)",
                log_x: false,
                log_y: false,
                curves,
                legend: SeriesLabelPosition::LowerRight,
                reference: None,
            },
        )?;
    }
    Ok(())
}
