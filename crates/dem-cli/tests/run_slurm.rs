//! `dem run SCENE --slurm`: the job script is written into the output folder, the run it starts writes its
//! results beside it (the job's folder is the run's), a job of several ranks from a binary without MPI is
//! refused, and `--submit` without SLURM names the missing `sbatch`.

use crate::common::scratch;
use std::path::Path;
use std::process::{Command, Output};

fn dem(args: &[&std::ffi::OsStr]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dem")).args(args).output().unwrap()
}

fn tiny_shear() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tiny_shear.ron")
}

#[test]
fn the_job_script_runs_the_scene_into_its_own_folder() {
    let root = scratch("job");
    let out = root.join("out");
    let scene = tiny_shear();
    let output = dem(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--slurm".as_ref(),
        "--cpus-per-task".as_ref(),
        "2".as_ref(),
        "--checkpoint-every".as_ref(),
        "5".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let script = std::fs::read_to_string(out.join("run.sbatch")).unwrap();
    assert!(script.contains("#SBATCH --ntasks-per-node=1\n#SBATCH --cpus-per-task=2\n"), "{script}");
    let launch = script.lines().last().unwrap();
    assert!(launch.starts_with("exec srun --mpi=pmix '") && launch.ends_with(" --checkpoint-every 5"), "{launch}");
    // What the job runs (here without srun: one rank), into the folder that holds the script.
    let output = dem(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--out".as_ref(),
        out.as_os_str(),
        "--checkpoint-every".as_ref(),
        "5".as_ref(),
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(out.join("stress.csv").exists() && out.join("checkpoint.ron").exists());
    assert!(out.join("run.sbatch").exists(), "the run removed the job script");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_job_of_several_ranks_needs_mpi_and_submit_needs_sbatch() {
    let root = scratch("refusals");
    let scene = tiny_shear();
    let out = root.join("ranks");
    let output = dem(&[
        "run".as_ref(),
        scene.as_os_str(),
        "--slurm".as_ref(),
        "--ntasks-per-node".as_ref(),
        "2".as_ref(),
        "--out".as_ref(),
        out.as_os_str(),
    ]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    if cfg!(feature = "mpi") {
        assert!(output.status.success(), "{stderr}");
    } else {
        assert!(!output.status.success() && stderr.contains("built without MPI"), "{stderr}");
        assert!(!out.exists());
    }
    let output = crate::common::submit_without_slurm(&["run".as_ref(), scene.as_os_str()], &root);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success() && stderr.contains("cannot submit: `sbatch` is not on PATH"), "{stderr}");
    let output = dem(&["run".as_ref(), "--slurm".as_ref(), "--out".as_ref(), root.join("x").as_os_str()]);
    assert!(!output.status.success(), "--slurm without a scene file ran");
    std::fs::remove_dir_all(&root).unwrap();
}
