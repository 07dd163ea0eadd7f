//! `dem run`: one scene (or the resume of a shear flow or a general scene from its checkpoint) into its output
//! folder, and its summary printed.

use crate::ranks::Ranks;
use anyhow::{Context, Result, bail};
use dem_batch::general_run::Start;
use dem_batch::{collision_run, general_replicas, general_run, shear_run};
use dem_files::checkpoint::{CheckpointKind, CheckpointWriter, Resumable, RunOptions};
use dem_files::laws::ShearStart;
use dem_files::{DEFAULT_SCENE, SceneFile, parse, read};
use dem_output::{OutputFolder, Reuse, SnapshotFormat};
use std::path::Path;

/// Continues the shear flow or general scene of the checkpoint file `checkpoint` in its own folder (the
/// folder of the run that wrote it), with the options that run was started with: an option given again must
/// agree.
///
/// On several MPI ranks the run is decomposed over them (a checkpoint resumes on any number of ranks); rank
/// 0 writes, the others compute only.
pub fn resume(checkpoint: &Path, out: Option<&Path>, given: OptionFlags, force: bool, ranks: &Ranks) -> Result<()> {
    let text = std::fs::read_to_string(checkpoint).with_context(|| format!("cannot read {}", checkpoint.display()))?;
    let origin = checkpoint.display().to_string();
    let kind = dem_files::checkpoint::kind_of(&text, &origin)?;
    if ranks.rank() > 0 {
        return match kind {
            CheckpointKind::ShearFlow => compute_only(ShearStart::Checkpoint { text: &text, origin: &origin }),
            CheckpointKind::Scene => {
                Ok(dem_batch::general_run::compute_only(Start::Checkpoint { text: &text, origin: &origin })?)
            }
        };
    }
    let Resumable { options, .. } = dem_files::checkpoint::parse_kind::<serde::de::IgnoredAny>(&text, &origin, kind)?;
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
    let text = match kind {
        CheckpointKind::ShearFlow => {
            shear_run::run_shear(ShearStart::Checkpoint { text: &text, origin: &origin }, folder, options)?
        }
        CheckpointKind::Scene => {
            general_run::run_from(Start::Checkpoint { text: &text, origin: &origin }, folder, options, true)?.1
        }
    };
    print!("{text}");
    println!("results in {}", folder.display());
    Ok(output.complete()?)
}

/// A shear flow on a rank other than 0: the same steps and collectives as rank 0, nothing written.
fn compute_only(start: ShearStart<'_>) -> Result<()> {
    let none = CheckpointWriter { path: Default::default(), options: RunOptions::default() };
    dem_files::laws::shear_watched(start, &mut dem_scene::Unwatched, &none)?;
    Ok(())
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

/// Runs `scene` (or the embedded default) and writes its results under `out`; a shear flow or a general
/// scene writes `checkpoint.ron` every `checkpoint_every` samples (0: never).
///
/// On several MPI ranks a shear flow or a general scene is decomposed over them: rank 0 checks, plans and
/// writes, the others compute only. A two-rod collision runs on rank 0 alone.
pub fn run(scene: Option<&Path>, out: &Path, flags: OptionFlags, force: bool, ranks: &Ranks) -> Result<()> {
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
    if ranks.count() > 1 {
        let replicas = match &file {
            SceneFile::ShearFlow(scene) => scene.replicas,
            SceneFile::Scene(scene) => scene.replicas,
            _ => 1,
        };
        if replicas > 1 {
            bail!(
                "{origin}: replicas run side by side on one rank each; run them without mpirun (or a sweep of seeds)"
            );
        }
        match &file {
            SceneFile::ShearFlow(scene) if ranks.rank() > 0 => return compute_only(ShearStart::Scene(scene)),
            SceneFile::ShearFlow(_) => eprintln!(
                "the shear flow runs on {} MPI ranks, {} thread(s) each",
                ranks.count(),
                rayon::current_num_threads()
            ),
            SceneFile::TwoRodCollision(_) if ranks.rank() > 0 => return Ok(()),
            SceneFile::TwoRodCollision(_) => {
                eprintln!("a two-rod collision runs on rank 0 alone (two rods: nothing to decompose)")
            }
            SceneFile::Scene(scene) if ranks.rank() > 0 => {
                return Ok(dem_batch::general_run::compute_only(Start::Scene { scene, origin: &origin })?);
            }
            SceneFile::Scene(_) => eprintln!(
                "the scene runs on {} MPI ranks, {} thread(s) each",
                ranks.count(),
                rayon::current_num_threads()
            ),
            SceneFile::Sweep(_) => bail!("{origin} holds a sweep: run it with `dem sweep {origin}` (without mpirun)"),
        }
    }
    if file.is_sweep() {
        bail!("{origin} holds a sweep: run it with `dem sweep {origin}`");
    }
    if matches!(file, SceneFile::TwoRodCollision(_)) && options.checkpoint_every > 0 {
        bail!(
            "`--checkpoint-every` is for shear flows and general scenes; a two-rod collision takes seconds and is run \
             again"
        );
    }
    if let SceneFile::Scene(scene) = &file
        && scene.replicas > 1
        && options.checkpoint_every > 0
    {
        bail!(
            "`--checkpoint-every` is for one run: a scene with `replicas` runs its replicas without checkpoints (run \
             a replica alone, with its seed, to checkpoint it)"
        );
    }
    let plan = dem_files::plan(&file, &text, &origin)?;
    eprintln!("{plan}");
    let output = OutputFolder::open(out, "run", &origin, &text, Reuse::Fresh, force)?;
    let text = match file {
        SceneFile::TwoRodCollision(scene) => {
            collision_run::run_collision(&scene, out, options.snapshot_every, options.snapshot_format)?
        }
        SceneFile::ShearFlow(scene) => shear_run::run_shear(ShearStart::Scene(&scene), out, options)?,
        SceneFile::Scene(scene) if scene.replicas > 1 => {
            let report = |line: String| eprintln!("{line}");
            general_replicas::run_general_replicas(&scene, &origin, out, options.snapshot_format, &report)?.0
        }
        SceneFile::Scene(scene) => {
            general_run::run_from(Start::Scene { scene: &scene, origin: &origin }, out, options, true)?.1
        }
        SceneFile::Sweep(_) => unreachable!("refused above"),
    };
    print!("{text}");
    println!("results in {}", out.display());
    Ok(output.complete()?)
}
