//! Sweeps over any field (`Sweep((…))`): each case is the scene its values make (the same numbers as that
//! scene run alone), and paths and values are refused at their line and column before any work. Shards,
//! merges and kept cases: `shards.rs`; failing and interrupted cases: `sweep_cases.rs`.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use crate::common::scratch;

fn dem(args: &[&dyn AsRef<std::ffi::OsStr>]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_dem"));
    command.stdout(Stdio::piped()).stderr(Stdio::piped());
    for a in args {
        command.arg(a);
    }
    command.output().unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).to_string()
}

/// The base collision of the tests: rigid rods' `beta_c` given (no calibration), `max_time` as asked.
fn base(max_time: f64) -> String {
    crate::common::collision_base(max_time, false)
}

fn write(folder: &Path, name: &str, text: &str) -> PathBuf {
    let path = folder.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A sweep of `base(max_time)` over bond damping × bond modulus, with rigid rods and a chart.
fn sweep(folder: &Path, max_time: f64, moduli: &str) -> PathBuf {
    let text = format!(
        "// a comment\nSweep((\n    base: {},\n    cases: [\n        Grid([\n            (\"model.Flexible.damping_ratio\", [0.0, 0.676]),\n            \
         (\"model.Flexible.youngs_modulus\", {moduli}),\n        ]),\n        Zip([(\"model\", [Rigid])]),\n    ],\n    charts: [(file: \"cor\", y: \"cor\", \
         x: \"model.Flexible.youngs_modulus\", curves: \"model.Flexible.damping_ratio\", log_x: true)],\n))\n",
        base(max_time)
    );
    write(folder, "sweep.ron", &text)
}

/// The column `name` of `results.csv` as numbers (blank cells as `None`).
fn column(folder: &Path, name: &str) -> Vec<Option<f64>> {
    let text = std::fs::read_to_string(folder.join("results.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no {name} in {header:?}"));
    lines.map(|l| l.split(',').nth(at).unwrap().parse().ok()).collect()
}

#[test]
fn each_case_is_the_scene_its_values_make() {
    let root = scratch("same-scene");
    let file = sweep(&root, 0.05, "[1.0e7, 1.0e9]");
    let out = root.join("sweep");
    let output = dem(&[&"sweep", &file, &"--out", &out]);
    assert!(output.status.success(), "{}", stderr(&output));
    // Case 003 (beta_b = 0.676, E_b = 1e9 Pa) and case 004 (rigid rods), written by hand and run alone,
    // give the same energy history and COR to the last bit: the sweep builds exactly these scenes.
    let by_hand = [
        (
            3,
            base(0.05).replace(
                "youngs_modulus: 1.0e8, poisson_ratio: 0.3, damping_ratio: 0.0)",
                "youngs_modulus: 1.0e9, poisson_ratio: 0.3, damping_ratio: 0.676)",
            ),
        ),
        (
            4,
            base(0.05).replace(
                "model: Flexible((youngs_modulus: 1.0e8, poisson_ratio: 0.3, damping_ratio: 0.0))",
                "model: Rigid",
            ),
        ),
    ];
    for (k, scene) in by_hand {
        assert_ne!(scene, base(0.05), "the replacement took place");
        let file = write(&root, "alone.ron", &scene);
        let alone = root.join(format!("alone-{k}"));
        let output = dem(&[&"run", &file, &"--out", &alone, &"--snapshot-every", &"0"]);
        assert!(output.status.success(), "{}", stderr(&output));
        let energy = |folder: &Path| std::fs::read(folder.join("energy.csv")).unwrap();
        assert_eq!(energy(&alone), energy(&out.join(format!("cases/{k:03}"))), "case {k:03}");
        let summary = std::fs::read_to_string(alone.join("summary.txt")).unwrap();
        let cor: f64 = summary.lines().next().unwrap().rsplit(' ').next().unwrap().parse().unwrap();
        assert!((column(&out, "cor")[k].unwrap() - cor).abs() < 5e-6, "summary rounds to 5 decimals");
    }
    // The rigid rods set no bond value: blank in their row, and they are the chart's reference line.
    assert_eq!(column(&out, "model.Flexible.youngs_modulus")[4], None);
    let svg = std::fs::read_to_string(out.join("cor.svg")).unwrap();
    assert!(svg.contains("model = Rigid"), "the rigid rods are the reference line");
    assert!(svg.contains("model.Flexible.damping_ratio = 0.676"), "one curve per damping ratio");
}

#[test]
fn paths_and_values_are_refused_at_their_line_and_column_before_any_work() {
    let root = scratch("refused");
    let good = std::fs::read_to_string(sweep(&root, 0.05, "[1.0e7]")).unwrap();
    let line_of = |text: &str, needle: &str| text.lines().position(|l| l.contains(needle)).unwrap() + 1;
    let cases = [
        // A misspelt last field: the scene's parser names the fields there are.
        ("model.Flexible.youngs_modulos", "youngs_modulos", "Unexpected field named `youngs_modulos`"),
        // A path through a variant the base does not hold.
        ("model.Flexble.youngs_modulus", "Flexble", "has no `Flexble`"),
        // A path through a field the base does not write.
        ("rods.spheres", "rods.spheres", "has no field `rods`"),
    ];
    for (path, needle, message) in cases {
        let text = good.replace("model.Flexible.youngs_modulus\", [", &format!("{path}\", ["));
        let file = write(&root, "bad.ron", &text);
        let output = dem(&[&"sweep", &file, &"--out", &root.join("out")]);
        let error = stderr(&output);
        assert!(!output.status.success());
        let line = line_of(&text, needle);
        assert!(error.contains(&format!("bad.ron:{line}:")), "{path}: {error}");
        assert!(error.contains(message), "{path}: {error}");
        assert!(!root.join("out").exists(), "{path}: nothing is written for a refused sweep");
    }
    // A value of the wrong type, and one out of range: at the value.
    for (value, message) in [("\"stiff\"", "Expected float"), ("-1.0e7", "youngs_modulus")] {
        let text = good.replace("[1.0e7]", &format!("[1.0e8, {value}]"));
        let file = write(&root, "bad.ron", &text);
        let error = stderr(&dem(&[&"check", &file]));
        let line = line_of(&text, value);
        let column = text.lines().nth(line - 1).unwrap().find(value).unwrap() + 1;
        assert!(error.contains(&format!("bad.ron:{line}:{column}: ")), "{value}: {error}");
        assert!(error.contains(message), "{value}: {error}");
    }
    // A Zip of unequal lengths, a chart of an axis no block sets, an output there is not.
    let zip = good.replace("Zip([(\"model\", [Rigid])])", "Zip([(\"model\", [Rigid]), (\"gap\", [1e-5, 2e-5])])");
    let chart_x = good.replace("x: \"model.Flexible.youngs_modulus\"", "x: \"gap\"");
    let chart_y = good.replace("y: \"cor\"", "y: \"restitution\"");
    for (text, message) in [
        (zip, "`gap` lists 2 values and `model` 1"),
        (chart_x, "`x` is `gap`, which no block sets"),
        (chart_y, "`y` is `restitution`, which is not an output"),
    ] {
        let file = write(&root, "bad.ron", &text);
        let error = stderr(&dem(&[&"check", &file]));
        assert!(error.contains("bad.ron:") && error.contains(message), "{error}");
    }
}

#[test]
fn an_accuracy_chart_draws_the_error_against_a_reference_case_over_cost_with_its_pareto_front() {
    let root = scratch("accuracy");
    let text = format!(
        "Sweep((\n    base: {},\n    cases: [\n        Zip([(\"model\", [Rigid]), (\"time_step\", [Fixed(1.0e-7)])]),\n        Grid([(\"model\", \
         [Rigid]), (\"sample_interval\", [1.0e-4]), (\"time_step\", [Fraction(0.9), Fraction(0.3), Fraction(0.1)])]),\n    ],\n    charts: [(file: \"cost\", \
         y: \"cor\", error_against: 0, x: \"wall_s\", curves: \"model\", pareto: true, log_x: true, log_y: true)],\n))\n",
        base(0.05)
    );
    let file = write(&root, "accuracy.ron", &text);
    let out = root.join("out");
    let output = dem(&[&"sweep", &file, &"--out", &out]);
    assert!(output.status.success(), "{}", stderr(&output));
    let svg = std::fs::read_to_string(out.join("cost.svg")).unwrap();
    assert!(svg.contains("Pareto front"), "the front is drawn");
    assert!(svg.contains("|cor - cor[case 000]| / |cor[case 000]|"), "the y axis says what is drawn");
    // The coarser the step, the larger the error against the converged case: the error is a property of the
    // step (the wall times only place the points).
    let cor = column(&out, "cor");
    let error = |k: usize| (cor[k].unwrap() - cor[0].unwrap()).abs();
    assert!(error(1) > error(2) && error(2) > error(3), "{cor:?}");
    // A reference that is not a case is refused at its position.
    let bad = text.replace("error_against: 0", "error_against: 9");
    let file = write(&root, "bad.ron", &bad);
    let message = stderr(&dem(&[&"check", &file]));
    assert!(message.contains("`error_against` lists case indices, 0 to 3, but has `9`"), "{message}");
}

#[test]
fn a_general_scene_named_as_a_file_is_swept_through_a_variant_and_its_measurements_are_outputs() {
    let root = scratch("general");
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tiny_pour.ron");
    // The base is a file; the path goes through the one-value variant `Mindlin(0.5)` to its friction.
    let text = format!(
        "Sweep((\n    base: {:?},\n    cases: [Zip([(\"contact_law.tangential.Mindlin\", [0.2, 0.5])])],\n    charts: [(file: \
         \"packing\", y: \"packing_fraction\", x: \"contact_law.tangential.Mindlin\")],\n))\n",
        scene.display().to_string()
    );
    let file = write(&root, "pour_sweep.ron", &text);
    let out = root.join("out");
    let output = dem(&[&"sweep", &file, &"--out", &out]);
    assert!(output.status.success(), "{}", stderr(&output));
    let friction = column(&out, "contact_law.tangential.Mindlin");
    let packing = column(&out, "packing_fraction");
    assert_eq!(friction, [Some(0.2), Some(0.5)]);
    assert!(packing.iter().all(|p| p.is_some_and(|p| p > 0.0 && p < 0.75)), "{packing:?}");
    assert!(out.join("cases/001/walls.csv").exists() && out.join("packing.svg").exists());
    // The case with the base's own value is the base run alone: the same packing, to the last bit.
    let alone = root.join("alone");
    let output = dem(&[&"run", &scene, &"--out", &alone, &"--snapshot-every", &"0"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let measured = |folder: &Path| std::fs::read(folder.join("measurements.csv")).unwrap();
    assert_eq!(measured(&alone), measured(&out.join("cases/001")));
}

#[test]
fn a_combination_that_makes_no_scene_fails_alone_and_the_other_cases_run() {
    // Rigid rods are valid, a bond strength is valid, rigid rods with a bond strength are not (they have no
    // bonds): a grid cannot leave that case out, so it is that case's failure, not the sweep's.
    let root = scratch("combination");
    let text = format!(
        "Sweep((\n    base: {},\n    cases: [Grid([\n        (\"model\", [Flexible((youngs_modulus: 1.0e8, poisson_ratio: 0.3, \
         damping_ratio: 0.0)), Rigid]),\n        (\"bond_strength\", [None, Some((tensile: 1.0e9, compressive: 1.0e9, shear: \
         1.0e9))]),\n    ])],\n))\n",
        base(0.05)
    );
    let file = write(&root, "combination.ron", &text);
    let block_line = text.lines().position(|l| l.contains("Grid([")).unwrap() + 1;
    // `dem check` refuses the file, naming the case and its block's position.
    let output = dem(&[&"check", &file]);
    let error = stderr(&output);
    assert!(!output.status.success());
    assert!(error.contains("1 of 4 cases cannot run"), "{error}");
    assert!(error.contains(&format!("combination.ron:{block_line}:")), "{error}");
    assert!(error.contains("case 003 (model = Rigid, bond_strength = Some("), "{error}");
    assert!(error.contains("rigid rods have no bonds to break"), "{error}");
    // `dem sweep` runs the three others, writes their results and fails at the end naming the fourth.
    let out = root.join("out");
    let output = dem(&[&"sweep", &file, &"--out", &out]);
    let error = stderr(&output);
    assert!(!output.status.success(), "{error}");
    assert!(error.contains("1 of 4 cases failed"), "{error}");
    let status: Vec<String> = crate::common::results_without_wall_times(&out)
        .iter()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().to_string())
        .collect();
    assert_eq!(status, ["done", "done", "done", "failed"]);
}

#[test]
fn a_case_whose_plan_fails_is_reported_and_the_others_run() {
    // A fixed step of 1e-6 s is stable for bonds of 1e6 Pa (limit 1.7e-5 s) and not for 1e10 Pa (4.1e-7 s):
    // the stiff case is refused by its plan before any work, reported with its values, the soft one runs.
    let root = scratch("plan-fails");
    let text = format!(
        "Sweep((\n    base: {},\n    cases: [Zip([(\"time_step\", [Fixed(1.0e-6), Fixed(1.0e-6)]), \
         (\"model.Flexible.youngs_modulus\", [1.0e6, 1.0e10])])],\n))\n",
        base(0.05)
    );
    let file = write(&root, "steps.ron", &text);
    let out = root.join("out");
    let output = dem(&[&"sweep", &file, &"--out", &out]);
    let error = stderr(&output);
    assert!(!output.status.success(), "{error}");
    assert!(error.contains("1 of 2 cases cannot run"), "{error}");
    assert!(
        error.contains("model.Flexible.youngs_modulus = 1.0e10): time step 1e-6 s is above the stable limit"),
        "{error}"
    );
    assert!(column(&out, "cor")[0].is_some() && column(&out, "cor")[1].is_none());
    assert!(!out.join("cases/001.ron").exists(), "the refused case was not run");
}
