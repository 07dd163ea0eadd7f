//! `dem run`: one scene (or the resume of a shear flow from its checkpoint) into its output folder, and its
//! summary printed.

use anyhow::{Context, Result, bail};
use dem_batch::{collision_run, general_run, shear_run};
use dem_files::checkpoint::{CheckpointFile, Resumable, RunOptions};
use dem_files::laws::ShearStart;
use dem_files::{DEFAULT_SCENE, SceneFile, parse, read};
use dem_output::{OutputFolder, Reuse, SnapshotFormat};
use std::path::Path;

/// Continues the shear flow of the checkpoint file `checkpoint` in its own folder (the folder of the run
/// that wrote it), with the options that run was started with: an option given again must agree.
pub fn resume(checkpoint: &Path, out: Option<&Path>, given: OptionFlags, force: bool) -> Result<()> {
    let text = std::fs::read_to_string(checkpoint).with_context(|| format!("cannot read {}", checkpoint.display()))?;
    let origin = checkpoint.display().to_string();
    let CheckpointFile::ShearFlow(Resumable { options, .. }) =
        dem_files::checkpoint::parse::<serde::de::IgnoredAny>(&text, &origin)?;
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
    if let Some(format) = given.snapshot_format.filter(|&f| f != options.snapshot_format) {
        bail!(
            "the run of {origin} was started with `--snapshot-format {}`, not {format}: resume it with the same, or \
             leave the option out",
            options.snapshot_format
        );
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
    let text = shear_run::run_shear(start, folder, options)?;
    print!("{text}");
    println!("results in {}", folder.display());
    Ok(output.complete()?)
}

/// `--snapshot-every` and `--checkpoint-every` as given on the command line (`None`: not given).
#[derive(Clone, Copy, Debug, Default)]
pub struct OptionFlags {
    /// `--snapshot-every`.
    pub snapshot_every: Option<usize>,
    /// `--snapshot-format`.
    pub snapshot_format: Option<SnapshotFormat>,
    /// `--checkpoint-every`.
    pub checkpoint_every: Option<usize>,
}

/// Runs `scene` (or the embedded default) and writes its results under `out`; a shear flow writes
/// `checkpoint.ron` every `checkpoint_every` samples (0: never).
pub fn run(scene: Option<&Path>, out: &Path, flags: OptionFlags, force: bool) -> Result<()> {
    let options = RunOptions {
        snapshot_every: flags.snapshot_every.unwrap_or(10),
        checkpoint_every: flags.checkpoint_every.unwrap_or(0),
        snapshot_format: flags.snapshot_format.unwrap_or_default(),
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
    let plan = dem_files::plan(&file, &text, &origin)?;
    eprintln!("{plan}");
    let output = OutputFolder::open(out, "run", &origin, &text, Reuse::Fresh, force)?;
    let text = match file {
        SceneFile::TwoRodCollision(scene) => {
            collision_run::run_collision(&scene, out, options.snapshot_every, options.snapshot_format)?
        }
        SceneFile::ShearFlow(scene) => shear_run::run_shear(ShearStart::Scene(&scene), out, options)?,
        SceneFile::Scene(scene) => {
            general_run::run_in(&scene, &origin, out, options.snapshot_every, options.snapshot_format, true)?.1
        }
        SceneFile::Sweep(_) => unreachable!("refused above"),
    };
    print!("{text}");
    println!("results in {}", out.display());
    Ok(output.complete()?)
}
