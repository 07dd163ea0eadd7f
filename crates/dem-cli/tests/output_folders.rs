//! What `dem` does with its output folder and its command line, as a user meets it: a folder holding
//! another run's results is refused unless `--force` (which removes them), a folder holding files dem did
//! not write is refused even then, an unwritable `--out` is refused before any work with its cause,
//! temporaries of a killed run are cleaned, a resume keeps its options, and `dem check` checks every file.

use std::path::Path;
use std::process::{Command, Output};

use crate::common::scratch;

fn dem(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dem")).args(args).output().unwrap()
}

fn tiny_shear() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tiny_shear.ron").display().to_string()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn a_folder_with_another_runs_results_is_refused_unless_forced_and_then_holds_only_the_new_run() {
    let root = scratch("reuse");
    let out = root.join("out");
    let o = out.to_str().unwrap();
    assert!(dem(&["run", "--out", o, "--snapshot-every", "1"]).status.success());
    assert!(out.join("energy.csv").exists());
    let refused = dem(&["run", &tiny_shear(), "--out", o]);
    assert!(!refused.status.success());
    assert!(stderr(&refused).contains("holds the complete results of `dem run embedded"), "{}", stderr(&refused));
    let forced = dem(&["run", &tiny_shear(), "--out", o, "--snapshot-every", "0", "--force"]);
    assert!(forced.status.success(), "{}", stderr(&forced));
    // The collision's files are gone; only the shear flow's remain.
    let mut names: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    assert_eq!(names, ["manifest.ron", "stress.csv", "stress.svg", "summary.txt"]);
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_folder_with_files_dem_did_not_write_is_refused_even_with_force() {
    let root = scratch("foreign");
    std::fs::write(root.join("notes.txt"), "mine").unwrap();
    let output = dem(&["run", "--out", root.to_str().unwrap(), "--force"]);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("holds files that no dem run recorded (notes.txt)"), "{}", stderr(&output));
    assert_eq!(std::fs::read_to_string(root.join("notes.txt")).unwrap(), "mine");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn an_unwritable_output_folder_is_refused_before_any_work_with_its_cause() {
    let root = scratch("unwritable");
    // A folder below a plain file cannot be made (as root, permission bits would not stop the writes).
    std::fs::write(root.join("file"), "").unwrap();
    let out = root.join("file/out");
    let output = dem(&["run", &tiny_shear(), "--out", out.to_str().unwrap(), "--checkpoint-every", "1"]);
    let message = stderr(&output);
    assert!(!output.status.success());
    assert!(message.contains("cannot create") && message.contains("Not a directory"), "{message}");
    // Refused before the run: the plan was printed, but no strain progress or result.
    assert!(!message.contains("tau*"), "{message}");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn temporaries_left_by_a_killed_run_are_removed_by_the_next() {
    let root = scratch("temporaries");
    let out = root.join("out");
    let o = out.to_str().unwrap();
    assert!(dem(&["run", &tiny_shear(), "--out", o, "--checkpoint-every", "3"]).status.success());
    // What a kill between creating and renaming a temporary leaves: an empty `.NAME.PID.N.tmp` of a process
    // that is gone (pid 4294967295 never exists).
    let stale = out.join(".stress.csv.4294967295.7.tmp");
    std::fs::write(&stale, "").unwrap();
    let manifest = std::fs::read_to_string(out.join("manifest.ron")).unwrap();
    std::fs::write(out.join("manifest.ron"), manifest.replace("complete: true", "complete: false")).unwrap();
    let resumed = dem(&["run", "--resume", out.join("checkpoint.ron").to_str().unwrap()]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert!(!stale.exists(), "the stale temporary is still there");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_resume_keeps_the_options_of_its_run_and_refuses_others() {
    let root = scratch("options");
    let out = root.join("out");
    let o = out.to_str().unwrap();
    assert!(
        dem(&["run", &tiny_shear(), "--out", o, "--checkpoint-every", "3", "--snapshot-every", "2"]).status.success()
    );
    let checkpoint = out.join("checkpoint.ron");
    let c = checkpoint.to_str().unwrap();
    let other = dem(&["run", "--resume", c, "--snapshot-every", "5"]);
    assert!(!other.status.success());
    assert!(stderr(&other).contains("was started with `--snapshot-every 2`"), "{}", stderr(&other));
    let elsewhere = dem(&["run", "--resume", c, "--out", root.join("elsewhere").to_str().unwrap()]);
    assert!(!elsewhere.status.success());
    assert!(stderr(&elsewhere).contains("resumes in the folder of its checkpoint"), "{}", stderr(&elsewhere));
    // The same options, given or not, are accepted.
    let manifest = std::fs::read_to_string(out.join("manifest.ron")).unwrap();
    std::fs::write(out.join("manifest.ron"), manifest.replace("complete: true", "complete: false")).unwrap();
    let same = dem(&["run", "--resume", c, "--snapshot-every", "2"]);
    assert!(same.status.success(), "{}", stderr(&same));
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_checkpoint_given_as_a_scene_is_named_as_one() {
    let root = scratch("checkpoint-as-scene");
    let out = root.join("out");
    assert!(dem(&["run", &tiny_shear(), "--out", out.to_str().unwrap(), "--checkpoint-every", "3"]).status.success());
    let checkpoint = out.join("checkpoint.ron");
    let output = dem(&["run", checkpoint.to_str().unwrap(), "--out", root.join("again").to_str().unwrap()]);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("is a checkpoint, not a scene file: continue it with `dem run --resume"));
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn check_checks_every_file_and_wants_at_least_one() {
    let root = scratch("check");
    let bad = root.join("bad.ron");
    std::fs::write(&bad, "TwoRodCollision((rod: (spheres: 0,").unwrap();
    let configs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs");
    let good = configs.join("two_rod_collision.ron");
    let output = dem(&["check", bad.to_str().unwrap(), good.to_str().unwrap()]);
    assert!(!output.status.success());
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(stdout.contains("ok: ") && stdout.contains("two_rod_collision.ron"), "{stdout}");
    assert!(stdout.contains("estimated cost"), "{stdout}");
    assert!(stderr(&output).contains("1 of 2 files failed the check"), "{}", stderr(&output));
    let none = dem(&["check"]);
    assert!(!none.status.success());
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn an_error_and_its_cause_are_printed_once() {
    let root = scratch("once");
    // A shear flow that blows up: a time step far above its stable limit, allowed on purpose.
    let text = std::fs::read_to_string(tiny_shear())
        .unwrap()
        .replace("seed: 1,", "seed: 1,\n    time_step: Fraction(50.0),\n    allow_unstable_time_step: true,");
    let scene = root.join("unstable.ron");
    std::fs::write(&scene, text).unwrap();
    let output = dem(&["run", scene.to_str().unwrap(), "--out", root.join("out").to_str().unwrap()]);
    let message = stderr(&output);
    assert!(!output.status.success(), "{message}");
    let error = message.lines().find(|l| l.starts_with("error: ")).expect("an error line");
    // `StepError` says "has blown up"; before, its wrapper repeated the whole message after its own.
    assert_eq!(error.matches("blown up").count() + error.matches("energy grew").count(), 1, "{error}");
    std::fs::remove_dir_all(&root).unwrap();
}
