//! `dem`: runs RON scenes of the engine from the command line.
//!
//! - `dem run [SCENE.ron] [--out DIR] [--checkpoint-every K]`: one scene (no argument: the embedded two-rod
//!   collision); `dem run --resume OUT/checkpoint.ron --out OUT` continues an interrupted shear flow or general scene;
//!   `--slurm --nodes N --ntasks-per-node K` writes (and `--submit`s) it as one SLURM job on MPI ranks;
//! - `dem sweep SWEEP.ron --out DIR`: a sweep over any fields of a scene (the paper's figures, speed against
//!   accuracy, validations), its cases in parallel, with CSV and charts; `--shard K/N` runs
//!   a part of it, `dem sweep merge SWEEP.ron DIR… --out OUT` merges the parts, `--plan` lists the cases and
//!   their cost, `--slurm` writes (and `--submit`s) a SLURM job array of shards and its merge;
//! - `dem stability --out DIR`: the stability map of a free vibrating rod;
//! - `dem bench`: throughput in sphere-steps per second on named scenes.

mod bench;
mod ranks;
mod run;
mod sweep;

use clap::{Parser, Subcommand};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "dem", version, about = "DEM engine for granular flows of flexible rod-like particles")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// `dem run SCENE --slurm`: the scene as one SLURM job on MPI ranks.
#[derive(clap::Args)]
struct RunSlurmArgs {
    /// Write `OUT/run.sbatch`: the scene as one SLURM job of `--nodes` x `--ntasks-per-node` MPI ranks, after
    /// every check the run makes (the domain cut into a grid of that many boxes included); the run then
    /// writes into OUT.
    #[arg(long, requires = "scene", conflicts_with_all = ["resume", "force"])]
    slurm: bool,
    /// Nodes of the job.
    #[arg(long, default_value_t = 1, requires = "slurm")]
    nodes: usize,
    /// MPI ranks per node.
    #[arg(long, default_value_t = 1, requires = "slurm")]
    ntasks_per_node: usize,
    /// CPUs (threads) of each rank.
    #[arg(long, default_value_t = 1, requires = "slurm")]
    cpus_per_task: usize,
    /// Time limit, [D-]HH:MM:SS (default: three times the plan's estimate over the job's cores, +10 min).
    #[arg(long, requires = "slurm")]
    time: Option<String>,
    /// Memory per node (e.g. 4G; default: the cluster's).
    #[arg(long, requires = "slurm")]
    mem: Option<String>,
    /// SLURM partition (default: the cluster's).
    #[arg(long, requires = "slurm")]
    partition: Option<String>,
    /// How the job starts its ranks: `srun` (`srun --mpi=pmix`: SLURM's PMIx plugin, which Open MPI 4 and
    /// later start from) or `mpirun` inside the allocation.
    #[arg(long, value_enum, default_value_t = Launch::Srun, requires = "slurm")]
    launcher: Launch,
    /// Submit the job with `sbatch`.
    #[arg(long, requires = "slurm")]
    submit: bool,
}

/// `--launcher`.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
enum Launch {
    Srun,
    Mpirun,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scene; without a file, the embedded two-rod collision.
    Run {
        /// Scene file (RON).
        #[arg(conflicts_with = "resume")]
        scene: Option<PathBuf>,
        /// Continue a shear flow or a general scene from its checkpoint file (`OUT/checkpoint.ron`), with the
        /// options it was started with (on any number of MPI ranks).
        #[arg(long)]
        resume: Option<PathBuf>,
        /// Write `OUT/checkpoint.ron` every this many samples of a shear flow or a general scene (0, the
        /// default: none; a resumed run keeps the value it was started with).
        #[arg(long)]
        checkpoint_every: Option<usize>,
        /// Output folder (default `out/run`; a resumed run writes into the folder of its checkpoint).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write a VTK snapshot every this many samples (0: none; default 10; a resumed run keeps the value it
        /// was started with).
        #[arg(long)]
        snapshot_every: Option<usize>,
        /// Snapshot files: `vtp` (VTK XML PolyData, binary, listed with their times in `NAME.pvd`: one time
        /// series in ParaView; the default) or `vtk` (legacy ASCII); a resumed run keeps the format it was
        /// started with.
        #[arg(long, value_name = "vtp|vtk")]
        snapshot_format: Option<dem_output::SnapshotFormat>,
        /// Replace the results of an earlier run in the output folder.
        #[arg(long)]
        force: bool,
        #[command(flatten)]
        slurm: RunSlurmArgs,
    },
    /// Run a sweep of scenes in parallel and chart the results (or a shard of it, its plan, its SLURM jobs).
    #[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
    Sweep {
        #[command(subcommand)]
        merge: Option<SweepCommand>,
        /// Sweep file (RON).
        #[arg(required = true)]
        sweep: Option<PathBuf>,
        /// Output folder (a sweep run again into its folder goes on from the cases already finished).
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
        /// Replace the results of another run in the output folder (of this sweep too: start it afresh).
        #[arg(long, conflicts_with_all = ["shard", "plan", "slurm"])]
        force: bool,
        /// Run only the K-th of N cost-balanced parts of the cases (1 <= K <= N), keeping them in
        /// `OUT/cases/` for `dem sweep merge`; shards may share one folder.
        #[arg(long, value_name = "K/N", conflicts_with = "slurm")]
        shard: Option<dem_batch::Shard>,
        /// Print the cases (of the shard, with `--shard`), each one's estimated cost and the total; run
        /// nothing and touch no folder.
        #[arg(long, conflicts_with = "slurm")]
        plan: bool,
        /// Write `OUT/sweep.sbatch` (a SLURM job array, task K runs `--shard K/N`) and `OUT/merge.sbatch`.
        #[arg(long)]
        slurm: bool,
        /// Tasks (shards) of the SLURM job array.
        #[arg(long, default_value_t = 4, requires = "slurm")]
        shards: usize,
        /// Time limit of each task, [D-]HH:MM:SS (default: three times the largest shard's estimate, +10 min).
        #[arg(long, requires = "slurm")]
        time: Option<String>,
        /// CPUs (threads) of each task.
        #[arg(long, default_value_t = 1, requires = "slurm")]
        cpus_per_task: usize,
        /// Memory of each task (e.g. 4G; default: the cluster's).
        #[arg(long, requires = "slurm")]
        mem: Option<String>,
        /// SLURM partition (default: the cluster's).
        #[arg(long, requires = "slurm")]
        partition: Option<String>,
        /// Submit the job array with `sbatch`, and the merge to run once every task has succeeded.
        #[arg(long, requires = "slurm")]
        submit: bool,
    },
    /// Load, validate and plan scene or sweep files without running them: every check `dem run` makes
    /// before its first step, and what each file will compute and cost.
    Check {
        /// Files to check (each is checked; the exit status is non-zero if any fails).
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Stability map: the measured stable step of a free vibrating rod versus bond damping, against theory.
    Stability {
        /// Output folder.
        #[arg(long, default_value = "out/stability")]
        out: PathBuf,
        /// Replace the results of an earlier run in the output folder.
        #[arg(long)]
        force: bool,
    },
    /// Measure throughput (sphere-steps per second) on the benchmark scenes, per thread count; under
    /// `mpirun`, decomposed over the ranks (threads per rank), with each rank's phases and traffic.
    Bench {
        /// Shear-flow scene files (default: the shipped `configs/bench_shear_*.ron`).
        files: Vec<PathBuf>,
        /// Timed steps per run.
        #[arg(long, default_value_t = 5000)]
        steps: u64,
        /// Untimed warm-up steps before.
        #[arg(long, default_value_t = 200)]
        warmup: u64,
        /// Thread counts, comma-separated.
        #[arg(long, value_delimiter = ',', default_values_t = [1, 2])]
        threads: Vec<usize>,
        /// Scale each scene's volume (and so its number of spheres) by this factor.
        #[arg(long, default_value_t = 1.0)]
        scale: f64,
    },
}

#[derive(Subcommand)]
enum SweepCommand {
    /// Merge the cases that shards of a sweep kept in one or more folders into the sweep's results (the CSV
    /// and charts of the sweep run on one machine).
    Merge {
        /// Sweep file (RON) the shards ran.
        sweep: PathBuf,
        /// Output folders of the shards.
        #[arg(required = true)]
        folders: Vec<PathBuf>,
        /// Where the results go (may be a shards' folder).
        #[arg(long)]
        out: PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if matches!(cli.command, Command::Run { .. }) {
        // A run's loop is on this thread (MPI, where there is MPI, is called from it): made a worker of the
        // global pool (`RAYON_NUM_THREADS` threads, this one included), its parallel passes start here
        // instead of waking the pool and waiting for it at every pass of every step.
        if let Err(error) = rayon::ThreadPoolBuilder::new().use_current_thread().build_global() {
            eprintln!("error: the thread pool could not be started: {error}");
            return ExitCode::FAILURE;
        }
    }
    let ranks = match ranks::Ranks::start() {
        Ok(ranks) => ranks,
        Err(error) => {
            eprintln!("error: {}", message(&error));
            return ExitCode::FAILURE;
        }
    };
    if ranks.count() > 1 && !matches!(cli.command, Command::Run { .. } | Command::Bench { .. }) {
        if ranks.rank() == 0 {
            eprintln!(
                "error: only `dem run` and `dem bench` run on several MPI ranks; run the other commands without mpirun"
            );
        }
        return ExitCode::FAILURE;
    }
    // Each command checks its input first, then owns its output folder while it writes it (locked, with a
    // manifest; see `output.rs`).
    let outcome = match cli.command {
        Command::Run {
            resume: Some(checkpoint),
            out,
            snapshot_every,
            snapshot_format,
            checkpoint_every,
            force,
            ..
        } => {
            let flags = run::OptionFlags { snapshot_every, snapshot_format, checkpoint_every };
            run::resume(&checkpoint, out.as_deref(), flags, force, &ranks)
        }
        Command::Run {
            scene: Some(scene),
            slurm: slurm @ RunSlurmArgs { slurm: true, .. },
            out,
            snapshot_every,
            snapshot_format,
            checkpoint_every,
            ..
        } => {
            let mut run_flags = Vec::new();
            for (flag, value) in [("--checkpoint-every", checkpoint_every), ("--snapshot-every", snapshot_every)] {
                if let Some(value) = value {
                    run_flags.extend([flag.to_string(), value.to_string()]);
                }
            }
            if let Some(format) = snapshot_format {
                run_flags.extend(["--snapshot-format".to_string(), format.extension().to_string()]);
            }
            let options = dem_batch::slurm_run::RunSlurmOptions {
                nodes: slurm.nodes,
                ntasks_per_node: slurm.ntasks_per_node,
                cpus_per_task: slurm.cpus_per_task,
                time: slurm.time,
                mem: slurm.mem,
                partition: slurm.partition,
                launcher: match slurm.launcher {
                    Launch::Srun => dem_batch::slurm_run::Launcher::Srun,
                    Launch::Mpirun => dem_batch::slurm_run::Launcher::Mpirun,
                },
                run_flags,
                built_with_mpi: cfg!(feature = "mpi"),
                submit: slurm.submit,
            };
            let out = out.unwrap_or_else(|| PathBuf::from("out/run"));
            dem_batch::slurm_run::run_slurm(&scene, &out, &options).map_err(anyhow::Error::from)
        }
        Command::Run { scene, resume: None, out, snapshot_every, snapshot_format, checkpoint_every, force, .. } => {
            let flags = run::OptionFlags { snapshot_every, snapshot_format, checkpoint_every };
            run::run(scene.as_deref(), &out.unwrap_or_else(|| PathBuf::from("out/run")), flags, force, &ranks)
        }
        Command::Sweep { merge: Some(SweepCommand::Merge { sweep, folders, out }), .. } => {
            dem_batch::merge::merge(&sweep, &folders, &out).map_err(anyhow::Error::from)
        }
        Command::Sweep { sweep: None, .. } => unreachable!("clap requires the sweep file"),
        Command::Sweep { sweep: Some(file), plan: true, shard, .. } => sweep_plan(&file, shard),
        Command::Sweep {
            sweep: Some(file),
            slurm: true,
            out,
            shards,
            time,
            cpus_per_task,
            mem,
            partition,
            submit,
            ..
        } => {
            let options = dem_batch::slurm::SlurmOptions { shards, time, cpus_per_task, mem, partition, submit };
            dem_batch::slurm::slurm(&file, &out, &options).map_err(anyhow::Error::from)
        }
        Command::Sweep { sweep: Some(file), out, force, shard, .. } => sweep::sweep(&file, &out, force, shard),
        Command::Check { files } => check(&files),
        Command::Bench { files, steps, warmup, threads, scale } => {
            bench::bench(&bench::BenchOptions { files, steps, warmup, threads, scale })
        }
        Command::Stability { out, force } => builtin(&out, "stability", force, |out| {
            print!("{}", dem_batch::stability_run::stability(out)?);
            println!("results in {}", out.display());
            Ok(())
        }),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            if ranks.count() > 1 {
                eprintln!("error (rank {} of {}): {}", ranks.rank(), ranks.count(), message(&error));
            } else {
                eprintln!("error: {}", message(&error));
            }
            ranks.abort_others(1);
            ExitCode::FAILURE
        }
    }
}

/// A built-in study into `out`.
fn builtin(out: &Path, command: &str, force: bool, study: fn(&Path) -> anyhow::Result<()>) -> anyhow::Result<()> {
    let folder = dem_output::OutputFolder::open(out, command, "built-in", "", dem_output::Reuse::Fresh, force)?;
    study(out)?;
    Ok(folder.complete()?)
}

/// `dem sweep FILE --plan`: the cases (of `shard`), their estimated costs and the total.
fn sweep_plan(file: &Path, shard: Option<dem_batch::Shard>) -> anyhow::Result<()> {
    let (text, origin) = dem_files::read(file)?;
    let parsed = dem_files::parse(&text, &origin)?;
    if !parsed.is_sweep() {
        anyhow::bail!("{origin} holds a single scene, not a sweep: `dem check {origin}` shows its plan");
    }
    let plan = dem_files::plan(&parsed, &text, &origin)?;
    println!("{}", dem_batch::shard::listing(&plan, &origin, shard));
    Ok(())
}

/// `dem check`: every file, each reported; an error if any fails.
fn check(files: &[PathBuf]) -> anyhow::Result<()> {
    let mut failed = 0;
    for file in files {
        let checked = dem_files::read(file).and_then(|(text, origin)| {
            if dem_files::checkpoint::is_checkpoint(&text) {
                dem_files::laws::check_checkpoint(&text, &origin)
                    .map(|()| "a checkpoint that can be resumed".to_string())
            } else {
                // Each case that cannot run is named with its file, line and column.
                dem_files::load_planned(file).and_then(|(_, plan)| plan.runnable().map(|()| plan.to_string()))
            }
        });
        match checked {
            Ok(plan) => println!("ok: {}\n{plan}", file.display()),
            Err(error) => {
                eprintln!("error: {}", dem_output::message(&error));
                failed += 1;
            }
        }
    }
    if failed > 0 {
        anyhow::bail!("{failed} of {} files failed the check", files.len());
    }
    Ok(())
}

/// An error and its causes, `a: b: c`, each cause left out when the message before already says it.
fn message(error: &anyhow::Error) -> String {
    dem_output::message(error.as_ref())
}
