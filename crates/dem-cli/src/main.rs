//! `dem`: runs RON scenes of the engine from the command line.
//!
//! - `dem run [SCENE.ron] [--out DIR] [--checkpoint-every K]`: one scene (no argument: the embedded two-rod
//!   collision); `dem run --resume OUT/checkpoint.ron --out OUT` continues an interrupted shear flow;
//! - `dem sweep SWEEP.ron --out DIR`: a grid of scenes in parallel, with CSV and charts;
//! - `dem stability --out DIR`: the stability map of a free vibrating rod;
//! - `dem accuracy --out DIR`: COR error versus cost, and stiff bonds versus rigid clumps;
//! - `dem bench`: throughput in sphere-steps per second on named scenes.

mod accuracy;
mod bench;
mod chart;
mod checkpoint;
mod laws;
mod output;
mod run;
mod scene;
mod shear;
mod snapshots;
mod stability;
mod sweep;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "dem", version, about = "DEM engine for granular flows of flexible rod-like particles")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one scene; without a file, the embedded two-rod collision.
    Run {
        /// Scene file (RON).
        #[arg(conflicts_with = "resume")]
        scene: Option<PathBuf>,
        /// Continue a shear flow from its checkpoint file (`OUT/checkpoint.ron`), with the options it
        /// was started with.
        #[arg(long)]
        resume: Option<PathBuf>,
        /// Write `OUT/checkpoint.ron` every this many samples of a shear flow (0: none).
        #[arg(long, default_value_t = 0)]
        checkpoint_every: usize,
        /// Output folder.
        #[arg(long, default_value = "out/run")]
        out: PathBuf,
        /// Write a VTK snapshot every this many energy samples (0: none).
        #[arg(long, default_value_t = 10)]
        snapshot_every: usize,
    },
    /// Run a sweep of scenes in parallel and chart the results.
    Sweep {
        /// Sweep file (RON).
        sweep: PathBuf,
        /// Output folder.
        #[arg(long, default_value = "out/sweep")]
        out: PathBuf,
    },
    /// Load and validate scene or sweep files without running them.
    Check {
        /// Files to check.
        files: Vec<PathBuf>,
    },
    /// Stability map: the measured stable step of a free vibrating rod versus bond damping, against theory.
    Stability {
        /// Output folder.
        #[arg(long, default_value = "out/stability")]
        out: PathBuf,
    },
    /// Speed against accuracy: COR error versus cost over time steps, and stiff bonds versus rigid clumps.
    Accuracy {
        /// Output folder.
        #[arg(long, default_value = "out/accuracy")]
        out: PathBuf,
    },
    /// Measure throughput (sphere-steps per second) on the benchmark scenes, per thread count.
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

fn main() -> ExitCode {
    let cli = Cli::parse();
    // A run owns its output folder while it writes it (two runs into one folder used to mix their files).
    let out = match &cli.command {
        Command::Run { out, .. }
        | Command::Sweep { out, .. }
        | Command::Stability { out }
        | Command::Accuracy { out } => Some(out.clone()),
        Command::Check { .. } | Command::Bench { .. } => None,
    };
    let _lock = match out.as_deref().map(output::OutputLock::acquire).transpose() {
        Ok(lock) => lock,
        Err(error) => {
            eprintln!("error: {error:#}");
            return ExitCode::FAILURE;
        }
    };
    let outcome = match cli.command {
        Command::Run { resume: Some(checkpoint), out, snapshot_every, checkpoint_every, .. } => {
            run::resume(&checkpoint, &out, snapshot_every, checkpoint_every)
        }
        Command::Run { scene, resume: None, out, snapshot_every, checkpoint_every } => {
            run::run(scene.as_deref(), &out, snapshot_every, checkpoint_every)
        }
        Command::Sweep { sweep, out } => sweep::sweep(&sweep, &out),
        Command::Check { files } => {
            files.iter().try_for_each(|f| scene::load(f).map(|_| println!("ok: {}", f.display())))
        }
        Command::Bench { files, steps, warmup, threads, scale } => {
            bench::bench(&bench::BenchOptions { files, steps, warmup, threads, scale })
        }
        Command::Stability { out } => stability::stability(&out),
        Command::Accuracy { out } => accuracy::accuracy(&out),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}
