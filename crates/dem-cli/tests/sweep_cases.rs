//! Sweep cases are isolated and kept: one failing case is reported with its label while the others'
//! results are written (the command exits non-zero), and a sweep interrupted by SIGINT or SIGKILL keeps every finished
//! case on disk and, run again into its folder, ends with the results of an uninterrupted sweep.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common::scratch;

fn dem() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_dem"));
    command.stdout(Stdio::null()).stderr(Stdio::piped());
    command
}

/// A small collision sweep (bond damping × bond modulus) with rigid rods' `beta_c` given (no calibration).
fn sweep(folder: &Path, max_time: f64, moduli: &str, ratios: &str) -> PathBuf {
    let text = format!(
        "Sweep((
    base: {},
    cases: [Grid([(\"model.Flexible.damping_ratio\", {ratios}), (\"model.Flexible.youngs_modulus\", {moduli})])],
    charts: [(file: \"cor\", y: \"cor\", x: \"model.Flexible.youngs_modulus\", curves: \"model.Flexible.damping_ratio\")],
))
",
        crate::common::collision_base(max_time, false)
    );
    let path = folder.join("sweep.ron");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_failing_case_is_reported_and_the_others_are_written() {
    let root = scratch("failing");
    // Within 10 ms the rods of E_b = 1e4 Pa have not parted (they meet 5-7 times): those two cases fail at
    // run time, the E_b = 1e8 Pa cases finish.
    let file = sweep(&root, 0.01, "[1.0e4, 1.0e8]", "[0.0, 0.676]");
    let out = root.join("out");
    let output = dem().arg("sweep").arg(&file).arg("--out").arg(&out).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "a sweep with failed cases exited 0:\n{stderr}");
    assert!(stderr.contains("2 of 4 cases failed"), "{stderr}");
    for b in ["0.0", "0.676"] {
        let label = format!("model.Flexible.damping_ratio = {b}, model.Flexible.youngs_modulus = 1.0e4");
        assert!(stderr.contains(&format!("{label}: the rods had not separated")), "{stderr}");
    }
    // Every case has its row, with its axis values; the failed ones without outputs.
    let rows = crate::common::results_without_wall_times(&out);
    assert_eq!(rows.len(), 5, "{rows:?}");
    assert!(rows[1].starts_with("000,0.0,1.0e4,,") && rows[1].ends_with(",failed"), "{rows:?}");
    assert!(rows[2].starts_with("001,0.0,1.0e8,") && rows[2].ends_with(",done"), "{rows:?}");
    assert!(rows[4].starts_with("003,0.676,1.0e8,") && rows[4].ends_with(",done"), "{rows:?}");
    assert!(out.join("cases/003/energy.csv").exists() && out.join("cor.svg").exists());
    let manifest = std::fs::read_to_string(out.join("manifest.ron")).unwrap();
    assert!(manifest.contains("complete: false"), "a sweep with failed cases is not complete:\n{manifest}");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_sweep_interrupted_by_sigint_and_sigkill_keeps_its_finished_cases_and_goes_on_from_them() {
    let root = scratch("interrupted");
    // 40 cases (about 2 s): the interruption comes after the third is kept, long before the last.
    let moduli = "[1.0e6, 2.0e6, 5.0e6, 1.0e7, 2.0e7, 5.0e7, 1.0e8, 2.0e8, 5.0e8, 1.0e9]";
    let file = sweep(&root, 0.05, moduli, "[0.0, 0.3, 0.676, 1.0]");
    let straight = root.join("straight");
    let status = dem().arg("sweep").arg(&file).arg("--out").arg(&straight).status().unwrap();
    assert!(status.success());

    let out = root.join("out");
    let cases = out.join("cases");
    // Kept cases: `NNN.ron` (a temporary of an interrupted write, `.NNN.ron.PID.N.tmp`, is not one).
    let count = || {
        let kept = |e: &std::fs::DirEntry| {
            let name = e.file_name().to_string_lossy().into_owned();
            name.ends_with(".ron") && !name.starts_with('.')
        };
        std::fs::read_dir(&cases).map_or(0, |d| d.filter_map(Result::ok).filter(kept).count())
    };
    // Interrupted twice: by SIGINT after 3 kept cases, then (run again) by SIGKILL after 3 more.
    for (signal, wanted) in [("-INT", 3), ("-KILL", 6)] {
        let mut child = dem().arg("sweep").arg(&file).arg("--out").arg(&out).spawn().unwrap();
        let start = Instant::now();
        while count() < wanted && start.elapsed() < Duration::from_secs(60) && child.try_wait().unwrap().is_none() {
            std::thread::sleep(Duration::from_millis(5));
        }
        assert!(child.try_wait().unwrap().is_none(), "the sweep finished before it could be interrupted");
        let pid = child.id().to_string();
        assert!(Command::new("kill").args([signal, &pid]).status().unwrap().success());
        let status = child.wait().unwrap();
        assert!(!status.success(), "the sweep interrupted by {signal} exited 0");
    }
    let kept = count();
    assert!((6..41).contains(&kept), "{kept} cases on disk after the interruptions");
    // Every kept case is whole: the next run reads each back instead of running it.
    let output = dem().arg("sweep").arg(&file).arg("--out").arg(&out).output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    let reused = stderr.matches("kept from an earlier run").count();
    assert_eq!(reused, kept, "{kept} cases were kept, {reused} reused:\n{stderr}");
    assert_eq!(crate::common::results_without_wall_times(&out), crate::common::results_without_wall_times(&straight));
    for k in 0..40 {
        let history = |folder: &Path| std::fs::read(folder.join(format!("cases/{k:03}/energy.csv"))).unwrap();
        assert_eq!(history(&out), history(&straight), "case {k:03}");
    }
    std::fs::remove_dir_all(&root).unwrap();
}
