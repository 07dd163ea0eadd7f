//! Sweep cases are isolated and kept: one failing case is reported with its label while the others'
//! results are written (the command exits non-zero), and a sweep interrupted by SIGINT keeps every finished
//! case on disk and, run again into its folder, ends with the results of an uninterrupted sweep.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::scratch;

fn dem() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_dem"));
    command.stdout(Stdio::null()).stderr(Stdio::piped());
    command
}

/// A small collision sweep with rigid rods' `beta_c` given (no calibration).
fn sweep(folder: &Path, max_time: f64, moduli: &str, ratios: &str) -> PathBuf {
    let text = format!(
        "CollisionSweep((
    base: (
        rod: (spheres: 6, sphere_diameter: 1.0e-3, density: 2500.0),
        model: Rigid,
        contact: (youngs_modulus: 1.0e8, poisson_ratio: 0.3, friction: 0.0, damping_ratio: 0.0106),
        impact_speed: 1.0,
        gap: 0.05e-3,
        separation_distance: 3.0e-3,
        max_time: {max_time},
    ),
    bond_poisson_ratio: 0.3,
    bond_youngs_moduli: {moduli},
    bond_damping_ratios: {ratios},
    energy_history_youngs_modulus: 1.0e8,
    energy_history_damping_ratios: [0.676],
))
"
    );
    let path = folder.join("sweep.ron");
    std::fs::write(&path, text).unwrap();
    path
}

/// `cor_sweep.csv` without its wall-time column.
fn results(folder: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(folder.join("cor_sweep.csv")).unwrap();
    text.lines().map(|l| l.rsplit_once(',').unwrap().0.to_string()).collect()
}

#[test]
fn a_failing_case_is_reported_and_the_others_are_written() {
    let root = scratch("failing");
    // Within 10 ms the rods of E_b = 1e4 Pa have not parted (they meet 5-7 times): those two cases fail,
    // the E_b = 1e8 Pa cases and the energy history finish.
    let file = sweep(&root, 0.01, "[1.0e4, 1.0e8]", "[0.0, 0.676]");
    let out = root.join("out");
    let output = dem().arg("sweep").arg(&file).arg("--out").arg(&out).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "a sweep with failed cases exited 0:\n{stderr}");
    assert!(stderr.contains("2 of 5 cases failed"), "{stderr}");
    assert!(stderr.contains("E_b = 1e4 Pa, beta_b = 0: the rods had not separated"), "{stderr}");
    assert!(stderr.contains("E_b = 1e4 Pa, beta_b = 0.676: the rods had not separated"), "{stderr}");
    let rows = results(&out);
    assert_eq!(rows.len(), 3, "header and the two E_b = 1e8 Pa cases: {rows:?}");
    assert!(rows[1].starts_with("1e8,0e0,") && rows[2].starts_with("1e8,6.76e-1,"), "{rows:?}");
    assert!(out.join("energy_beta_b_0.676.csv").exists());
    let manifest = std::fs::read_to_string(out.join("manifest.ron")).unwrap();
    assert!(manifest.contains("complete: false"), "a sweep with failed cases is not complete:\n{manifest}");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_sweep_interrupted_by_sigint_keeps_its_finished_cases_and_goes_on_from_them() {
    let root = scratch("interrupted");
    // 40 cases (about 2 s): the interruption comes after the third is kept, long before the last.
    let moduli = "[1.0e6, 2.0e6, 5.0e6, 1.0e7, 2.0e7, 5.0e7, 1.0e8, 2.0e8, 5.0e8, 1.0e9]";
    let file = sweep(&root, 0.05, moduli, "[0.0, 0.3, 0.676, 1.0]");
    let straight = root.join("straight");
    let status = dem().arg("sweep").arg(&file).arg("--out").arg(&straight).status().unwrap();
    assert!(status.success());

    let out = root.join("out");
    let mut child = dem().arg("sweep").arg(&file).arg("--out").arg(&out).spawn().unwrap();
    let cases = out.join("cases");
    let start = Instant::now();
    // Kept cases: `NNN.ron` (a temporary of an interrupted write, `.NNN.ron.PID.N.tmp`, is not one).
    let count = || {
        let kept = |e: &std::fs::DirEntry| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.ends_with(".ron") && !name.starts_with('.')
        };
        std::fs::read_dir(&cases).map_or(0, |d| d.filter_map(Result::ok).filter(kept).count())
    };
    while count() < 3 && start.elapsed() < Duration::from_secs(60) && child.try_wait().unwrap().is_none() {
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(child.try_wait().unwrap().is_none(), "the sweep finished before it could be interrupted");
    let pid = child.id().to_string();
    assert!(Command::new("kill").args(["-INT", &pid]).status().unwrap().success());
    let status = child.wait().unwrap();
    assert!(!status.success(), "the interrupted sweep exited 0");
    let kept = count();
    assert!((3..41).contains(&kept), "{kept} cases on disk after the interruption");
    // Every kept case is whole: the next run reads each back instead of running it.
    let output = dem().arg("sweep").arg(&file).arg("--out").arg(&out).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    let reused = stderr.matches("kept from an earlier run").count();
    assert_eq!(reused, kept, "{kept} cases were kept, {reused} reused:\n{stderr}");
    assert_eq!(results(&out), results(&straight));
    let history = |folder: &Path| std::fs::read(folder.join("energy_beta_b_0.676.csv")).unwrap();
    assert_eq!(history(&out), history(&straight));
    std::fs::remove_dir_all(&root).unwrap();
}
