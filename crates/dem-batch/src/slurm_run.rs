//! `dem run SCENE.ron --slurm --nodes N --ntasks-per-node K --out DIR`: one scene as one SLURM job on
//! `N x K` MPI ranks (`C` threads each), into `DIR`. `DIR/run.sbatch` is written (and printed) after every
//! check the run itself makes before its first step, and the decomposition's: the scene kind runs on that
//! many ranks, its domain can be cut into a grid of that many boxes, and the binary was built with MPI.
//! `--submit` submits it with `sbatch`. The job's log goes to `DIR/logs/run.log`; the run writes its results into `DIR`
//! beside the script (the folder's part `slurm` is kept, as the same scene's).
//!
//! The default `--time` is three times the plan's estimate scaled from this machine's 2 cores to the job's
//! `N K C` cores, and ten minutes.

use crate::error::{BatchError, Result};
use crate::slurm::{checked, job_folder, limits, quote, sbatch};
use dem_files::{SceneFile, parse, read};
use dem_output::{OutputError, write_atomically};
use std::path::Path;

/// How the job starts its ranks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Launcher {
    /// `srun --mpi=pmix` (the cluster's own launcher, with the PMIx plugin Open MPI 4 and later start from).
    Srun,
    /// `mpirun` inside the allocation (Open MPI reads the allocation from SLURM).
    Mpirun,
}

/// The resources and options of `dem run --slurm`.
pub struct RunSlurmOptions {
    /// `--nodes`.
    pub nodes: usize,
    /// `--ntasks-per-node`: MPI ranks per node.
    pub ntasks_per_node: usize,
    /// `--cpus-per-task`: the threads of each rank.
    pub cpus_per_task: usize,
    /// `--time` (default: from the plan, see the module's header).
    pub time: Option<String>,
    /// `--mem` per node (default: the cluster's).
    pub mem: Option<String>,
    /// `--partition` (default: the cluster's).
    pub partition: Option<String>,
    /// How the ranks are started.
    pub launcher: Launcher,
    /// The options the run itself is given (`--checkpoint-every 5`, …), passed on as they are.
    pub run_flags: Vec<String>,
    /// Whether this `dem` was built with MPI (a job of several ranks needs it).
    pub built_with_mpi: bool,
    /// Submit with `sbatch`.
    pub submit: bool,
}

/// Checks that the scene in `path` runs on `ranks` ranks, before anything is written: its kind, its
/// replicas, the binary, and the cut of its domain.
fn check_ranks(file: &SceneFile, origin: &str, ranks: usize, built_with_mpi: bool) -> Result<()> {
    if ranks == 0 {
        return Err(BatchError::Refused("--nodes and --ntasks-per-node must be at least 1".to_string()));
    }
    if ranks == 1 {
        return Ok(());
    }
    if !built_with_mpi {
        return Err(BatchError::Refused(format!(
            "this dem was built without MPI: a job of {ranks} ranks would run {ranks} copies of the scene; build it \
             with `cargo build --release -p dem-cli --features mpi`, or ask for --nodes 1 --ntasks-per-node 1"
        )));
    }
    let refused = |why: String| Err(BatchError::Refused(format!("{origin}: {why}; ask for --ntasks-per-node 1")));
    match file {
        SceneFile::ShearFlow(scene) if scene.replicas > 1 => {
            refused("replicas run side by side on one rank each, not on several ranks".to_string())
        }
        SceneFile::ShearFlow(scene) => {
            let world =
                dem_scene::build_shear_cell(scene).map_err(|e| BatchError::Refused(format!("{origin}: {e}")))?;
            dem_integrate::domain::initial_cut(&world, ranks)
                .map(|_| ())
                .map_err(|e| BatchError::Refused(format!("{origin} on {ranks} ranks: {e}")))
        }
        SceneFile::TwoRodCollision(_) => refused("a two-rod collision runs on one rank (nothing to decompose)".into()),
        SceneFile::Scene(scene) if scene.replicas > 1 => {
            refused("replicas run side by side on one rank each, not on several ranks".to_string())
        }
        SceneFile::Scene(scene) => dem_scene::run::check_general_ranks(scene, dem_files::folder_of(origin), ranks)
            .map_err(|e| BatchError::Refused(format!("{origin} on {ranks} ranks: {e}"))),
        SceneFile::Sweep(_) => unreachable!("refused before"),
    }
}

/// `h:mm:ss` of three times `seconds` (the plan's, on this machine's 2 cores) spread over `cores`, and ten
/// minutes.
fn default_time(seconds: f64, cores: usize) -> String {
    let seconds = (3.0 * seconds * 2.0 / cores.max(1) as f64 + 600.0).min(1.0e8).ceil() as u64;
    format!("{}:{:02}:{:02}", seconds / 3600, seconds / 60 % 60, seconds % 60)
}

/// Writes (and with `submit`, submits) the job script of the scene in `path` into `out`.
pub fn run_slurm(path: &Path, out: &Path, options: &RunSlurmOptions) -> Result<()> {
    let (text, origin) = read(path)?;
    let file = parse(&text, &origin)?;
    if file.is_sweep() {
        return Err(BatchError::Refused(format!(
            "{origin} holds a sweep: submit it with `dem sweep {origin} --slurm` (a job array of its shards)"
        )));
    }
    let ranks = options.nodes * options.ntasks_per_node;
    let plan = dem_files::plan(&file, &text, &origin)?;
    check_ranks(&file, &origin, ranks, options.built_with_mpi)?;
    if options.cpus_per_task == 0 {
        return Err(BatchError::Refused("--cpus-per-task 0: a rank needs at least one thread".to_string()));
    }
    let (time, mem, partition) = (options.time.as_deref(), options.mem.as_deref(), options.partition.as_deref());
    let cores = ranks * options.cpus_per_task;
    let limits = limits(time, mem, partition, || default_time(plan.seconds().iter().sum(), cores))?;
    for flag in &options.run_flags {
        checked("a run option", flag, |c| c.is_ascii_alphanumeric() || "-_.".contains(c))?;
    }
    let (output, folder) = job_folder(out, "run --slurm", &origin, &text, &["run.sbatch"])?;
    let scene = std::fs::canonicalize(path).map_err(OutputError::io("find", path))?;
    let dem = std::env::current_exe().map_err(BatchError::Executable)?;
    let (nodes, k, c) = (options.nodes, options.ntasks_per_node, options.cpus_per_task);
    let resources =
        format!("#SBATCH --nodes={nodes}\n#SBATCH --ntasks-per-node={k}\n#SBATCH --cpus-per-task={c}\n{limits}");
    let launch = match options.launcher {
        Launcher::Srun => "srun --mpi=pmix",
        Launcher::Mpirun => "mpirun",
    };
    let flags: String = options.run_flags.iter().map(|f| format!(" {f}")).collect();
    let script = format!(
        "#!/bin/bash\n# `dem run {origin} --slurm`: the scene on {nodes} node(s) x {k} MPI rank(s), {c} thread(s) each, \
         into {dir}.\n#SBATCH --job-name=dem-run\n{resources}#SBATCH --output={dir}/logs/run.log\n\
         set -euo pipefail\nexport RAYON_NUM_THREADS=\"${{SLURM_CPUS_PER_TASK:-1}}\"\n\
         exec {launch} {dem} run {file} --out {folder}{flags}\n",
        dir = folder.display(),
        dem = quote(&dem),
        file = quote(&scene),
        folder = quote(&folder),
    );
    write_atomically(&out.join("run.sbatch"), |o| o.write_all(script.as_bytes()))?;
    let script_path = folder.join("run.sbatch");
    println!("# {}\n{script}", script_path.display());
    if !options.submit {
        println!(
            "submit with:\n  sbatch {}\n(or run `dem run {origin} --slurm --out {} --submit`)",
            script_path.display(),
            out.display()
        );
        return Ok(output.complete()?);
    }
    let job = sbatch(&[script_path.as_os_str()])?;
    println!(
        "submitted the run as job {job} ({ranks} ranks); watch it with `squeue`, its log is {}/logs/run.log",
        folder.display()
    );
    Ok(output.complete()?)
}
