//! What the CLI's test files share: a fresh scratch folder per test, and for the sweep tests a base
//! collision and a sweep's results without their wall times. (Each test file uses some of these.)
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// An empty folder `dem-TESTFILE-PID-name` under the temporary directory (removed first if left over),
/// `TESTFILE` the caller's file: the test files share one binary, and their tests run side by side.
#[track_caller]
pub fn scratch(name: &str) -> PathBuf {
    let caller = Path::new(std::panic::Location::caller().file());
    let file = caller.file_stem().map_or("test".into(), |stem| stem.to_string_lossy());
    let folder = std::env::temp_dir().join(format!("dem-{file}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&folder);
    std::fs::create_dir_all(&folder).unwrap();
    folder
}

/// Two flexible rods colliding, `beta_c` calibrated to rigid rods' COR 0.95 or (`calibrate: false`) given
/// as 0.0106, the rods given `max_time` to part.
pub fn collision_base(max_time: f64, calibrate: bool) -> String {
    let (damping, calibration) =
        if calibrate { ("0.0", "\n        calibrate_rigid_cor: Some(0.95),") } else { ("0.0106", "") };
    format!(
        "TwoRodCollision((
        rod: (spheres: 6, sphere_diameter: 1.0e-3, density: 2500.0),
        model: Flexible((youngs_modulus: 1.0e8, poisson_ratio: 0.3, damping_ratio: 0.0)),
        contact: (youngs_modulus: 1.0e8, poisson_ratio: 0.3, friction: 0.0, damping_ratio: {damping}),{calibration}
        impact_speed: 1.0,
        gap: 0.05e-3,
        separation_distance: 3.0e-3,
        max_time: {max_time},
    ))"
    )
}

/// A sweep's `results.csv` in `folder`, each line without its wall-time cell (the last but one).
pub fn results_without_wall_times(folder: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(folder.join("results.csv")).unwrap();
    text.lines()
        .map(|l| {
            let mut cells: Vec<&str> = l.split(',').collect();
            cells.remove(cells.len() - 2);
            cells.join(",")
        })
        .collect()
}

/// `dem ARGS --slurm --submit --out ROOT/submit` on a machine without SLURM (an empty `PATH`, made in
/// `ROOT/no-slurm`): its output.
pub fn submit_without_slurm(args: &[&std::ffi::OsStr], root: &Path) -> std::process::Output {
    let empty = root.join("no-slurm");
    std::fs::create_dir_all(&empty).unwrap();
    std::process::Command::new(env!("CARGO_BIN_EXE_dem"))
        .args(args)
        .args(["--slurm", "--submit", "--out"])
        .arg(root.join("submit"))
        .env("PATH", &empty)
        .output()
        .unwrap()
}
