//! A `ShearFlow` scene run to its folder: one Lees–Edwards run (or its resume), its stress time series and
//! steady averages as CSV with a chart and a summary (also each case of a shear-flow sweep's own outputs).

use crate::error::Result;
use dem_files::checkpoint::{CheckpointKind, CheckpointProgress, CheckpointWriter, Resumable, RunOptions};
use dem_files::laws::{ShearStart, shear_watched};
use dem_geometry::ShearedBox;
use dem_integrate::{Sample, World};
use dem_output::Snapshots;
use dem_scene::Watch;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::Path;
use std::time::Instant;

fn bar(length: u64, template: &str) -> ProgressBar {
    let progress = ProgressBar::new(length);
    progress.set_style(ProgressStyle::with_template(template).expect("a valid template"));
    progress
}

/// What a shear run shows as it goes: progress (a bar, or a plain line every tenth in a batch log) at every
/// sample, and a snapshot where one is due (the only samples it asks the whole for).
struct ShearWatch {
    progress: ProgressBar,
    snapshots: Snapshots,
    start_time: Instant,
    plain_log: bool,
    next_tenth: usize,
    total_strain: f64,
    shear_rate: f64,
}

impl Watch<ShearedBox> for ShearWatch {
    fn wants_whole(&self) -> bool {
        self.snapshots.due()
    }

    fn observe(&mut self, time: f64, whole: Option<(&World<ShearedBox>, &dyn Sample)>) {
        let (strain, total_strain) = (time * self.shear_rate, self.total_strain);
        self.progress.set_position((strain * 100.0) as u64);
        self.progress.set_message(format!("{strain:.2}"));
        if self.plain_log && strain >= 0.1 * self.next_tenth as f64 * total_strain && self.next_tenth < 10 {
            let elapsed = self.start_time.elapsed().as_secs_f64();
            let done = strain / total_strain;
            // A resumed run may start a rounding past its last strain: never a negative time to go.
            let left = elapsed * (1.0 - done) / done.max(1e-9);
            let left = if left > 0.0 { left } else { 0.0 };
            eprintln!(
                "strain {strain:.3} of {total_strain} ({:.0} %), {elapsed:.1} s so far, ~{left:.1} s to go",
                100.0 * done
            );
            self.next_tenth = (10.0 * done).floor() as usize + 1;
        }
        match whole {
            Some((world, sample)) => self.snapshots.observe(world, sample),
            None => self.snapshots.pass(),
        }
    }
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
            let Resumable { checkpoint: progress, .. } =
                dem_files::checkpoint::parse_kind::<CheckpointProgress>(text, origin, CheckpointKind::ShearFlow)?;
            (progress.scene.total_strain, progress.scene.shear_rate, progress.samples.len())
        }
    };
    let progress = bar((total_strain * 100.0).ceil() as u64, "{bar:40} strain {msg}, ETA {eta}");
    let snapshots = Snapshots::new(out.join("snapshots"), "shear", options.snapshot_every)
        .format(options.snapshot_format)
        .after(samples_done);
    let checkpoints = CheckpointWriter { path: out.join("checkpoint.ron"), options };
    let start_time = Instant::now();
    // Not on a terminal (a batch job's log): a plain line every tenth of the run, with the time to go.
    let plain_log = progress.is_hidden();
    let mut watch = ShearWatch { progress, snapshots, start_time, plain_log, next_tenth: 1, total_strain, shear_rate };
    let result = shear_watched(start, &mut watch, &checkpoints)?;
    watch.progress.finish_and_clear();
    watch.snapshots.finish()?;
    let wall = start_time.elapsed().as_secs_f64();
    crate::shear_files::write_shear(out, &result, wall)
}
