//! `dem run --slurm` as a library: the job script of one scene on MPI ranks is written only after the
//! checks the run makes and the decomposition's (the domain cut into that many slabs, a scene kind that
//! runs on ranks, a binary with MPI), and names the resources, the launcher and the run's options.

use dem_batch::slurm_run::{Launcher, RunSlurmOptions, run_slurm};
use std::path::{Path, PathBuf};

fn folder(name: &str) -> PathBuf {
    crate::common::folder("slurm-run", name)
}

/// The MPI check's shear flow of flexible rods: a cell 6 rod lengths (36 mm) tall.
fn shear_rods() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/mpi/shear_rods.ron")
}

fn options(nodes: usize, ntasks_per_node: usize) -> RunSlurmOptions {
    RunSlurmOptions {
        nodes,
        ntasks_per_node,
        cpus_per_task: 2,
        time: None,
        mem: Some("2G".into()),
        partition: None,
        launcher: Launcher::Srun,
        run_flags: vec!["--checkpoint-every".into(), "4".into()],
        built_with_mpi: true,
        submit: false,
    }
}

#[test]
fn the_job_script_names_the_ranks_the_launcher_and_the_run() {
    let out = folder("script");
    run_slurm(&shear_rods(), &out, &options(2, 3)).unwrap();
    let script = std::fs::read_to_string(out.join("run.sbatch")).unwrap();
    for line in [
        "#SBATCH --nodes=2\n",
        "#SBATCH --ntasks-per-node=3\n",
        "#SBATCH --cpus-per-task=2\n",
        "#SBATCH --mem=2G\n",
        "export RAYON_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n",
    ] {
        assert!(script.contains(line), "{line:?} missing from:\n{script}");
    }
    let launch = script.lines().last().unwrap();
    assert!(launch.starts_with("exec srun --mpi=pmix '"), "{launch}");
    assert!(launch.contains("shear_rods.ron' --out '"), "{launch}");
    assert!(launch.ends_with(" --checkpoint-every 4"), "{launch}");
    // The default time: the plan's estimate tripled over 12 cores, and ten minutes: at least 0:10:00.
    let time = script.lines().find_map(|l| l.strip_prefix("#SBATCH --time=")).unwrap();
    let parts: Vec<u64> = time.split(':').map(|p| p.parse().unwrap()).collect();
    assert!(parts.len() == 3 && parts[0] * 3600 + parts[1] * 60 + parts[2] >= 600, "{time}");
    assert!(out.join("logs").is_dir());
    let mpirun = RunSlurmOptions { launcher: Launcher::Mpirun, ..options(1, 2) };
    let out = folder("mpirun");
    run_slurm(&shear_rods(), &out, &mpirun).unwrap();
    let script = std::fs::read_to_string(out.join("run.sbatch")).unwrap();
    assert!(script.lines().last().unwrap().starts_with("exec mpirun '"), "{script}");
}

#[test]
fn a_job_the_scene_cannot_run_on_is_refused_before_anything_is_written() {
    // 36 mm across y and 12 mm across z, a ghost range of 1.5 mm (three radii): a grid of at most 24 x 8.
    let out = folder("thin");
    let error = run_slurm(&shear_rods(), &out.join("job"), &options(1, 193)).unwrap_err().to_string();
    assert!(error.contains("on 193 ranks") && error.contains("run on at most 192 ranks"), "{error}");
    assert!(error.contains("fit at most 24 across y (3.600e-2 m) and 8 across z (1.200e-2 m)"), "{error}");
    assert!(!out.join("job").exists(), "a refused job wrote {}", out.join("job").display());
    let without_mpi = RunSlurmOptions { built_with_mpi: false, ..options(1, 2) };
    let error = run_slurm(&shear_rods(), &out.join("job"), &without_mpi).unwrap_err().to_string();
    assert!(error.contains("built without MPI"), "{error}");
    // One rank needs no MPI.
    run_slurm(&shear_rods(), &out.join("alone"), &RunSlurmOptions { built_with_mpi: false, ..options(1, 1) }).unwrap();
    let pour = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tiny_pour.ron");
    // A general scene (walls, gravity, open axes) runs on ranks too, eight of them as a grid; its rods span
    // at most 8 mm on each axis, which a grid of 128 boxes as thick as the ghost range (1.5 mm) does not fit.
    run_slurm(&pour, &out.join("pour"), &options(1, 2)).unwrap();
    run_slurm(&pour, &out.join("pour8"), &options(2, 4)).unwrap();
    let error = run_slurm(&pour, &out.join("job"), &options(2, 64)).unwrap_err().to_string();
    assert!(error.contains("on 128 ranks") && error.contains("run on at most"), "{error}");
    let error =
        run_slurm(&shear_rods(), &out.join("job"), &RunSlurmOptions { time: Some("1h".into()), ..options(1, 2) })
            .unwrap_err()
            .to_string();
    assert!(error.contains("--time \"1h\" is not a value SLURM takes"), "{error}");
    assert!(!out.join("job").exists());
}
