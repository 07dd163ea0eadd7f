//! A shear flow killed (SIGKILL) at pseudo-random moments, 24 times, and resumed after each kill, and a
//! general scene (a pour onto a mesh floor between moving walls) killed 8 times: no kill leaves a truncated or
//! mixed file (every file present is whole: CSVs with full rows, charts closed, checkpoints that verify and
//! resume), and the run ends with the same bytes as an uninterrupted one (`summary.txt` aside, whose wall
//! time counts the last process only).

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

use crate::common::scratch;

fn dem() -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_dem"));
    command.stdout(Stdio::null()).stderr(Stdio::piped());
    command
}

/// The shear flow: the small test one, run long enough (strain 30, about a second) to be killed in the
/// middle of its work.
fn shear_scene(folder: &Path) -> PathBuf {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tiny_shear.ron");
    let text = std::fs::read_to_string(base).unwrap().replace("total_strain: 1.0", "total_strain: 30.0");
    let path = folder.join("scene.ron");
    std::fs::write(&path, text).unwrap();
    path
}

/// The general scene: the MPI check's pour (rigid and flexible rods onto a mesh floor, read from its own
/// folder, between two closing walls), sampled four times as often (it cannot run longer: the walls meet).
fn pour_scene(folder: &Path) -> PathBuf {
    let scenes = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/mpi/scenes");
    let text = std::fs::read_to_string(scenes.join("pour_mixture.ron")).unwrap();
    let text = text.replace("sample_interval: 5.0e-4,", "sample_interval: 1.25e-4,");
    std::fs::copy(scenes.join("floor.obj"), folder.join("floor.obj")).unwrap();
    let path = folder.join("pour.ron");
    std::fs::write(&path, text).unwrap();
    path
}

const OPTIONS: [&str; 4] = ["--checkpoint-every", "5", "--snapshot-every", "4"];

/// Every file under `folder` is whole.
fn all_whole(folder: &Path, after: usize) {
    for entry in std::fs::read_dir(folder).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let what = format!("after kill {after}: {name}");
        if path.is_dir() {
            all_whole(&path, after);
            continue;
        }
        if name.ends_with(".tmp") {
            // A temporary of the killed process: never a result (removed by the next run).
            continue;
        }
        if name.ends_with(".vtp") {
            // Binary arrays: whole when it opens as VTK XML and closes its root element.
            let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{what}: {e}"));
            assert!(bytes.starts_with(b"<?xml") && bytes.ends_with(b"</VTKFile>\n"), "{what} is cut");
            continue;
        }
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{what}: {e}"));
        assert!(!text.is_empty() && !text.contains('\0'), "{what} is empty or holds NUL bytes");
        if name.ends_with(".csv") {
            let widths: Vec<usize> = text.lines().map(|l| l.split(',').count()).collect();
            assert!(text.ends_with('\n') && widths.iter().all(|w| *w == widths[0]), "{what} is cut");
        } else if name.ends_with(".svg") {
            assert!(text.trim_end().ends_with("</svg>"), "{what} is cut");
        } else if name.ends_with(".pvd") {
            assert!(text.ends_with("</VTKFile>\n"), "{what} is cut");
        } else if name == "checkpoint.ron" {
            let check = dem().arg("check").arg(&path).output().unwrap();
            assert!(check.status.success(), "{what}: {}", String::from_utf8_lossy(&check.stderr));
        } else if name == "manifest.ron" {
            assert!(text.trim_end().ends_with(')'), "{what} is cut");
        }
    }
}

/// The files of a finished run, `summary.txt` aside, with their bytes.
fn results(folder: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = Vec::new();
    let mut stack = vec![folder.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.file_name().is_some_and(|n| n != "summary.txt" && n != "manifest.ron") {
                let name = path.strip_prefix(folder).unwrap().display().to_string();
                files.push((name, std::fs::read(&path).unwrap()));
            }
        }
    }
    files.sort();
    files
}

#[test]
fn a_run_killed_24_times_and_resumed_ends_with_the_uninterrupted_bytes() {
    let root = scratch("root");
    let scene = shear_scene(&root);
    killed_and_resumed(&root, &scene, 24);
}

#[test]
fn a_general_scene_killed_8_times_and_resumed_ends_with_the_uninterrupted_bytes() {
    let root = scratch("pour");
    let scene = pour_scene(&root);
    killed_and_resumed(&root, &scene, 8);
}

/// `scene` run straight, then killed `kills` times and resumed after each, in folders under `root`.
fn killed_and_resumed(root: &Path, scene: &Path, kills_wanted: usize) {
    let straight = root.join("straight");
    let started = std::time::Instant::now();
    let status = dem().arg("run").arg(scene).args(OPTIONS).arg("--out").arg(&straight).status().unwrap();
    assert!(status.success());

    let killed = root.join("killed");
    // A fixed pseudo-random sequence of kill delays, 3-60 % of the straight run's time (so kills land before
    // the first checkpoint, between checkpoints, during writes and near the end).
    let straight_time = started.elapsed().as_secs_f64();
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next_delay = || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        let fraction = 0.03 + 0.57 * ((state >> 33) % 1000) as f64 / 1000.0;
        Duration::from_secs_f64(straight_time * fraction)
    };
    let (mut kills, mut resumes) = (0, 0);
    let mut finished = false;
    let mut attempts = 0;
    while !finished {
        attempts += 1;
        assert!(attempts < 200, "the run never finished");
        let checkpoint = killed.join("checkpoint.ron");
        let mut command = dem();
        if checkpoint.exists() {
            command.arg("run").arg("--resume").arg(&checkpoint);
            resumes += 1;
        } else {
            // Killed before its first checkpoint: start again over its unfinished files.
            command.arg("run").arg(scene).args(OPTIONS).arg("--out").arg(&killed).arg("--force");
        }
        let mut child = command.spawn().unwrap();
        if kills < kills_wanted {
            std::thread::sleep(next_delay());
            if child.try_wait().unwrap().is_none() {
                child.kill().unwrap();
                child.wait().unwrap();
                kills += 1;
                all_whole(&killed, kills);
                continue;
            }
        }
        let output = child.wait_with_output().unwrap();
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        finished = kills >= kills_wanted;
        if !finished {
            // It finished before the kill: start over so that all 24 kills land in a run.
            std::fs::remove_dir_all(&killed).unwrap();
        }
    }
    assert_eq!(kills, kills_wanted);
    // Most runs after a kill go on from a checkpoint (a kill before the first one starts over).
    assert!(2 * resumes >= kills, "{resumes} resumes after {kills} kills");
    let (expected, found) = (results(&straight), results(&killed));
    let names = |files: &[(String, Vec<u8>)]| files.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&found), names(&expected), "not the same files");
    for ((name, a), (_, b)) in expected.iter().zip(&found) {
        assert!(a == b, "{name} differs from the uninterrupted run's");
    }
    let manifest = std::fs::read_to_string(killed.join("manifest.ron")).unwrap();
    assert!(manifest.contains("complete: true"), "{manifest}");
    std::fs::remove_dir_all(root).unwrap();
}
