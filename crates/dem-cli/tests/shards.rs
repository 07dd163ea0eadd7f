//! Shards of a sweep and their merge: the merged results are those of the sweep run on one machine (byte for
//! byte, the wall-time column aside, and each case's own outputs), a merge refuses a missing case and a folder
//! of another sweep; `--plan` lists the cases of the sweep or of a shard without touching a folder;
//! `--slurm` writes the job scripts and names a missing `sbatch`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use crate::common::scratch;

fn dem(args: &[&dyn AsRef<std::ffi::OsStr>]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_dem"));
    for arg in args {
        command.arg(arg);
    }
    command.output().unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn ok(output: Output) -> Output {
    assert!(output.status.success(), "{}", stderr(&output));
    output
}

/// A small collision sweep whose cases calibrate `beta_c` (so every shard calibrates), 9 cases of unequal
/// cost: bond damping × bond modulus, and rigid rods.
fn sweep(folder: &Path, name: &str, moduli: &str) -> PathBuf {
    let text = format!(
        "Sweep((
    base: {},
    cases: [
        Grid([(\"model.Flexible.damping_ratio\", [0.0, 0.676]), (\"model.Flexible.youngs_modulus\", {moduli})]),
        Zip([(\"model\", [Rigid])]),
    ],
    charts: [(file: \"cor\", y: \"cor\", x: \"model.Flexible.youngs_modulus\", curves: \"model.Flexible.damping_ratio\")],
))
",
        crate::common::collision_base(0.05, true)
    );
    let path = folder.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const MODULI: &str = "[1.0e6, 1.0e7, 1.0e8, 1.0e9]";

/// The files of a collision sweep's results that hold no wall time, compared byte for byte: the chart and
/// each case's own energy history and its chart.
fn assert_same_results(merged: &Path, straight: &Path) {
    assert_eq!(crate::common::results_without_wall_times(merged), crate::common::results_without_wall_times(straight));
    let mut names = vec!["cor.svg".to_string()];
    for k in 0..9 {
        names.push(format!("cases/{k:03}/energy.csv"));
        names.push(format!("cases/{k:03}/energy.svg"));
    }
    for name in names {
        let read = |folder: &Path| std::fs::read(folder.join(&name)).unwrap();
        assert!(
            read(merged) == read(straight),
            "{name} differs between {} and {}",
            merged.display(),
            straight.display()
        );
    }
}

/// The case indices `--plan` lists (lines `  NNN label: …`).
fn listed(output: &Output) -> Vec<usize> {
    let text = String::from_utf8_lossy(&output.stdout);
    text.lines().filter_map(|l| l.strip_prefix("  ")?.get(..3)?.parse().ok()).collect()
}

#[test]
fn merged_shards_give_the_results_of_the_unsharded_sweep() {
    let root = scratch("equal");
    let file = sweep(&root, "sweep.ron", MODULI);
    let straight = root.join("straight");
    ok(dem(&[&"sweep", &file, &"--out", &straight]));
    // Two shards in folders of their own, merged into a third.
    let (one, two, merged) = (root.join("one"), root.join("two"), root.join("merged"));
    ok(dem(&[&"sweep", &file, &"--shard", &"1/2", &"--out", &one]));
    ok(dem(&[&"sweep", &file, &"--shard", &"2/2", &"--out", &two]));
    assert!(!one.join("results.csv").exists(), "a shard writes no results");
    let manifest = std::fs::read_to_string(one.join("manifest.shard-1-of-2.ron")).unwrap();
    assert!(manifest.contains("complete: true"), "{manifest}");
    ok(dem(&[&"sweep", &"merge", &file, &one, &two, &"--out", &merged]));
    assert_same_results(&merged, &straight);
    // Three shards run side by side in one folder, merged into it.
    let shared = root.join("shared");
    let children: Vec<_> = ["1/3", "2/3", "3/3"]
        .iter()
        .map(|k| {
            Command::new(env!("CARGO_BIN_EXE_dem"))
                .args(["sweep".as_ref(), file.as_os_str(), "--shard".as_ref(), k.as_ref(), "--out".as_ref()])
                .arg(&shared)
                .output()
        })
        .collect();
    for child in children {
        ok(child.unwrap());
    }
    ok(dem(&[&"sweep", &"merge", &file, &shared, &"--out", &shared]));
    assert_same_results(&shared, &straight);
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn a_merge_refuses_a_missing_case_and_a_foreign_folder() {
    let root = scratch("refusals");
    let file = sweep(&root, "sweep.ron", MODULI);
    let one = root.join("one");
    ok(dem(&[&"sweep", &file, &"--shard", &"1/2", &"--out", &one]));
    // The second shard's cases are missing: named, with their indices.
    let missing = listed(&ok(dem(&[&"sweep", &file, &"--plan", &"--shard", &"2/2"])));
    let output = dem(&[&"sweep", &"merge", &file, &one, &"--out", &root.join("merged")]);
    let error = stderr(&output);
    assert!(!output.status.success(), "{error}");
    assert!(error.contains(&format!("{} of the 9 cases of", missing.len())), "{error}");
    assert!(error.contains(&format!("case {:03} (model.", missing[0])), "{error}");
    assert!(!root.join("merged").exists(), "a refused merge wrote {}", root.join("merged").display());
    // A folder of another sweep (other moduli) is refused by its manifest's digest.
    let other_file = sweep(&root, "other.ron", "[1.0e6, 1.0e7, 1.0e8, 2.0e9]");
    let other = root.join("other");
    ok(dem(&[&"sweep", &other_file, &"--shard", &"1/1", &"--out", &other]));
    let error = stderr(&dem(&[&"sweep", &"merge", &file, &one, &other, &"--out", &root.join("merged")]));
    assert!(error.contains("it is not a folder of this sweep"), "{error}");
    assert!(error.contains(&format!("{} holds the results of `dem sweep --shard 1/1", other.display())), "{error}");
    // A kept case of another sweep under this sweep's manifest is refused by its label (case 003 is
    // beta_b = 0, E_b = 1e9 Pa here, 2e9 Pa there).
    let k = 3;
    let foreign = other.join("cases").join(format!("{k:03}.ron"));
    std::fs::copy(&foreign, one.join("cases").join(format!("{k:03}.ron"))).unwrap();
    let error = stderr(&dem(&[&"sweep", &"merge", &file, &one, &"--out", &root.join("merged")]));
    assert!(error.contains("the folder holds cases of another sweep"), "{error}");
    assert!(error.contains("youngs_modulus = 2.0e9"), "the foreign case's label is shown: {error}");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn the_plan_lists_every_case_once_over_the_shards_and_touches_no_folder() {
    let root = scratch("plan");
    let file = sweep(&root, "sweep.ron", MODULI);
    let out = root.join("never");
    let all = ok(dem(&[&"sweep", &file, &"--plan", &"--out", &out]));
    let text = String::from_utf8_lossy(&all.stdout).into_owned();
    assert!(text.starts_with(&format!("{}: 9 cases\n", file.display())), "{text}");
    assert!(text.contains("  008 model = Rigid: dt "), "{text}");
    assert!(text.lines().last().unwrap().starts_with("in all: 12 spheres, "), "{text}");
    assert_eq!(listed(&all), (0..9).collect::<Vec<_>>());
    let mut shards: Vec<usize> = Vec::new();
    for k in ["1/3", "2/3", "3/3"] {
        let part = ok(dem(&[&"sweep", &file, &"--plan", &"--shard", &k]));
        let text = String::from_utf8_lossy(&part.stdout).into_owned();
        assert!(text.contains(&format!("shard {k}, in all: ")), "{text}");
        shards.extend(listed(&part));
    }
    shards.sort_unstable();
    assert_eq!(shards, (0..9).collect::<Vec<_>>(), "every case in exactly one shard");
    assert!(!out.exists(), "--plan created {}", out.display());
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn slurm_scripts_run_the_shards_and_the_merge_and_a_missing_sbatch_is_named() {
    let root = scratch("slurm");
    let file = sweep(&root, "sweep.ron", MODULI);
    let out = root.join("out");
    let args: [&dyn AsRef<std::ffi::OsStr>; 13] = [
        &"sweep",
        &file,
        &"--slurm",
        &"--out",
        &out,
        &"--shards",
        &"2",
        &"--time",
        &"00:30:00",
        &"--mem",
        &"1G",
        &"--cpus-per-task",
        &"2",
    ];
    ok(dem(&args));
    let array = std::fs::read_to_string(out.join("sweep.sbatch")).unwrap();
    for line in
        ["#SBATCH --array=1-2\n", "#SBATCH --time=00:30:00\n", "#SBATCH --mem=1G\n", "#SBATCH --cpus-per-task=2\n"]
    {
        assert!(array.contains(line), "{line:?} missing from:\n{array}");
    }
    assert!(array.contains(" --shard \"${SLURM_ARRAY_TASK_ID}/2\" --out "), "{array}");
    let merge = std::fs::read_to_string(out.join("merge.sbatch")).unwrap();
    assert!(merge.contains(" sweep merge "), "{merge}");
    // The shards go into the folder that holds the scripts; the merge into it too.
    ok(dem(&[&"sweep", &file, &"--shard", &"1/2", &"--out", &out]));
    ok(dem(&[&"sweep", &file, &"--shard", &"2/2", &"--out", &out]));
    ok(dem(&[&"sweep", &"merge", &file, &out, &"--out", &out]));
    assert!(out.join("results.csv").exists());
    // `--submit` without SLURM: a clear error, and nothing submitted.
    let output = crate::common::submit_without_slurm(&["sweep".as_ref(), file.as_os_str()], &root);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("cannot submit: `sbatch` is not on PATH"), "{}", stderr(&output));
    std::fs::remove_dir_all(&root).unwrap();
}
