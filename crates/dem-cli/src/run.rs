//! `dem run`: one scene, its energy history as CSV and a chart, its summary, and VTK snapshots.

use crate::chart::{Chart, Curve, SeriesLabelPosition, draw};
use crate::checkpoint::{CheckpointFile, Resumable, RunOptions};
use crate::laws::ShearStart;
use crate::output::{OutputFolder, Reuse};
use crate::output::{write_atomically, write_csv};
use crate::scene::{DEFAULT_SCENE, SceneFile, parse, read};
use crate::snapshots::Snapshots;
use anyhow::{Context, Result, bail};
use dem_scene::{CollisionResult, EnergySample};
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

/// Continues the shear flow of the checkpoint file `checkpoint` in its own folder (the folder of the run
/// that wrote it), with the options that run was started with: an option given again must agree.
pub fn resume(checkpoint: &Path, out: Option<&Path>, given: OptionFlags, force: bool) -> Result<()> {
    let text = std::fs::read_to_string(checkpoint).with_context(|| format!("cannot read {}", checkpoint.display()))?;
    let origin = checkpoint.display().to_string();
    let CheckpointFile::ShearFlow(Resumable { options, .. }) =
        crate::checkpoint::parse::<serde::de::IgnoredAny>(&text, &origin)?;
    for (flag, given, kept) in [
        ("--snapshot-every", given.snapshot_every, options.snapshot_every),
        ("--checkpoint-every", given.checkpoint_every, options.checkpoint_every),
    ] {
        if given.is_some_and(|g| g != kept) {
            bail!(
                "the run of {origin} was started with `{flag} {kept}`: resume it with the same, or leave the option out"
            );
        }
    }
    let folder = checkpoint.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    if let Some(out) = out
        && std::fs::canonicalize(out).ok() != std::fs::canonicalize(folder).ok()
    {
        bail!(
            "a run resumes in the folder of its checkpoint ({}), which holds its earlier results; leave --out out              or give that folder",
            folder.display()
        );
    }
    let output = OutputFolder::open(folder, "run", "(resumed)", "", Reuse::Resume, force)?;
    let start = ShearStart::Checkpoint { text: &text, origin: &origin };
    crate::shear::run_shear(start, folder, options)?;
    output.complete()
}

/// `--snapshot-every` and `--checkpoint-every` as given on the command line (`None`: not given).
#[derive(Clone, Copy, Debug, Default)]
pub struct OptionFlags {
    /// `--snapshot-every`.
    pub snapshot_every: Option<usize>,
    /// `--checkpoint-every`.
    pub checkpoint_every: Option<usize>,
}

/// Runs `scene` (or the embedded default) and writes its results under `out`; a shear flow writes
/// `checkpoint.ron` every `checkpoint_every` samples (0: never).
pub fn run(scene: Option<&Path>, out: &Path, flags: OptionFlags, force: bool) -> Result<()> {
    let options = RunOptions {
        snapshot_every: flags.snapshot_every.unwrap_or(10),
        checkpoint_every: flags.checkpoint_every.unwrap_or(0),
    };
    let (text, origin) = match scene {
        Some(path) => read(path)?,
        None => (DEFAULT_SCENE.to_string(), "embedded configs/two_rod_collision.ron".to_string()),
    };
    let file = parse(&text, &origin)?;
    if file.is_sweep() {
        bail!("{origin} holds a sweep: run it with `dem sweep {origin}`");
    }
    if matches!(file, SceneFile::TwoRodCollision(_) | SceneFile::Scene(_)) && options.checkpoint_every > 0 {
        bail!("`--checkpoint-every` is for shear flows; a two-rod collision takes seconds and is run again");
    }
    let plan = crate::plan::plan(&file, &text, &origin)?;
    eprintln!("{plan}");
    let output = OutputFolder::open(out, "run", &origin, &text, Reuse::Fresh, force)?;
    let scene = match file {
        SceneFile::TwoRodCollision(scene) => scene,
        SceneFile::ShearFlow(scene) => {
            crate::shear::run_shear(ShearStart::Scene(&scene), out, options)?;
            return output.complete();
        }
        SceneFile::Scene(scene) => {
            crate::general::run(&scene, &origin, out, options.snapshot_every)?;
            return output.complete();
        }
        SceneFile::Sweep(_) => unreachable!("refused above"),
    };
    let snapshot_every = options.snapshot_every;
    let mut snapshots = Snapshots::new(out.join("snapshots"), "collision", snapshot_every);
    let start = Instant::now();
    let result = crate::laws::collide(&scene, &mut |world, bonds| snapshots.observe(world, bonds))?;
    let wall = start.elapsed().as_secs_f64();
    snapshots.finish()?;
    let text = write_collision(out, &result, wall, "Two-rod collision: energy history")?;
    print!("{text}");
    println!("results in {}", out.display());
    output.complete()
}
