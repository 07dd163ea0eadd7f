//! The bad-input corpus (`tests/bad_inputs/`, written by its `generate.py`): every file is refused by
//! `dem check` and by `dem run` / `dem sweep` / `dem run --resume`, with a message naming the file, the line
//! and column where the file has them, and what is wrong; and no refused run leaves a file that passes as a
//! result (no `summary.txt`, no manifest marked complete).

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::common::scratch;

fn dem() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dem"))
}

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/bad_inputs")
}

/// Runs `command`, which must fail; returns its standard error.
fn refused(command: &mut Command, what: &str) -> String {
    let output = command.output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(!output.status.success(), "{what} was accepted:\n{stderr}");
    stderr
}

/// No file under `folder` passes as a complete result.
fn nothing_complete(folder: &Path, what: &str) {
    if !folder.exists() {
        return;
    }
    assert!(!folder.join("summary.txt").exists(), "{what} left a summary.txt");
    if let Ok(manifest) = std::fs::read_to_string(folder.join("manifest.ron")) {
        assert!(manifest.contains("complete: false"), "{what} left a manifest marked complete:\n{manifest}");
    }
}

/// `message` names `file`, its line and column if `located`, and `expect`.
fn names(message: &str, file: &Path, expect: &str, located: bool, what: &str) {
    let shown = file.display().to_string();
    assert!(message.contains(&shown), "{what}: the message does not name the file:\n{message}");
    assert!(message.contains(expect), "{what}: the message does not name `{expect}`:\n{message}");
    if located {
        let after = &message[message.find(&shown).unwrap() + shown.len()..];
        let mut parts = after.splitn(4, ':');
        let (_, line, column) = (parts.next(), parts.next(), parts.next());
        let numeric = |s: Option<&str>| s.is_some_and(|s| !s.is_empty() && s.chars().all(|c| c.is_ascii_digit()));
        assert!(numeric(line) && numeric(column), "{what}: no line and column after the file name:\n{message}");
    }
}

#[test]
fn every_bad_scene_and_sweep_is_refused_by_check_and_run_with_its_place_and_field() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(corpus())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .filter(|p| !p.file_name().unwrap().to_string_lossy().starts_with("checkpoint_"))
        .collect();
    files.sort();
    assert!(files.len() >= 60, "the corpus holds {} scene files", files.len());
    let out = scratch("scenes");
    for (k, file) in files.iter().enumerate() {
        let text = std::fs::read_to_string(file).unwrap();
        let expect = text.lines().find_map(|l| l.strip_prefix("// expect: ")).expect("an expect line").to_string();
        let located = text.lines().any(|l| l == "// located");
        let name = file.file_name().unwrap().to_string_lossy().into_owned();
        let checked = refused(dem().arg("check").arg(file), &format!("dem check {name}"));
        names(&checked, file, &expect, located, &format!("dem check {name}"));
        let folder = out.join(format!("{k}"));
        let sweep = text.contains("Sweep((");
        let mut run = dem();
        run.arg(if sweep { "sweep" } else { "run" }).arg(file).arg("--out").arg(&folder);
        let ran = refused(&mut run, &format!("dem run {name}"));
        names(&ran, file, &expect, located, &format!("dem run {name}"));
        nothing_complete(&folder, &name);
    }
    std::fs::remove_dir_all(&out).unwrap();
}

#[test]
fn every_bad_checkpoint_is_refused_by_check_and_resume_and_leaves_no_result() {
    let expectations = std::fs::read_to_string(corpus().join("checkpoint_expectations.txt")).unwrap();
    let cases: Vec<(&str, &str)> =
        expectations.lines().filter(|l| !l.starts_with('#')).filter_map(|l| l.split_once(": ")).collect();
    assert!(cases.len() >= 10, "{} checkpoint cases", cases.len());
    let out = scratch("checkpoints");
    // A real run to resume in: its checkpoint is replaced by each bad one, its results removed, and its
    // manifest marked unfinished, as a run killed after its last checkpoint leaves them.
    let base = out.join("base");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tiny_shear.ron");
    let status = dem()
        .args(["run", "--checkpoint-every", "3", "--snapshot-every", "0", "--out"])
        .arg(&base)
        .arg(&scene)
        .output()
        .unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    for (name, expect) in cases {
        let folder = out.join(name.trim_end_matches(".ron"));
        std::fs::create_dir_all(&folder).unwrap();
        let manifest = std::fs::read_to_string(base.join("manifest.ron")).unwrap();
        std::fs::write(folder.join("manifest.ron"), manifest.replace("complete: true", "complete: false")).unwrap();
        let checkpoint = folder.join("checkpoint.ron");
        std::fs::copy(corpus().join(name), &checkpoint).unwrap();
        let checked = refused(dem().arg("check").arg(&checkpoint), &format!("dem check {name}"));
        names(&checked, &checkpoint, expect, false, &format!("dem check {name}"));
        let resumed = refused(dem().arg("run").arg("--resume").arg(&checkpoint), &format!("dem run --resume {name}"));
        names(&resumed, &checkpoint, expect, false, &format!("dem run --resume {name}"));
        nothing_complete(&folder, name);
    }
    std::fs::remove_dir_all(&out).unwrap();
}
