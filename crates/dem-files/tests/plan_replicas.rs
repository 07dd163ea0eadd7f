//! A scene's plan counts its replicas: `replicas: 3` costs three runs (steps and wall time; memory at worst,
//! all three at once), says so, and a sweep's case with replicas is planned the same way.

use dem_files::plan;
use std::path::Path;

fn tiny_shear() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tiny_shear.ron")).unwrap()
}

fn with_replicas(text: &str, replicas: usize) -> String {
    text.replace("averaging_blocks: 2,", &format!("averaging_blocks: 2,\n    replicas: {replicas},"))
}

fn planned(text: &str) -> dem_files::FilePlan {
    let file = dem_files::parse(text, "scene.ron").unwrap();
    plan(&file, text, "scene.ron").unwrap()
}

#[test]
fn a_shear_flow_with_replicas_costs_that_many_runs() {
    let one = planned(&tiny_shear());
    let three = planned(&with_replicas(&tiny_shear(), 3));
    let (Ok(one), Ok(three)) = (&one.cases[0].1, &three.cases[0].1) else { panic!("both plan") };
    // The same scene planned twice: the same numbers, so the ratios are exact up to the rounding of `* 3`.
    assert_eq!(three.replicas, 3);
    assert_eq!(three.cost.seconds, 3.0 * one.cost.seconds);
    assert_eq!(three.cost.steps, 3.0 * one.cost.steps);
    assert_eq!(three.cost.memory_bytes, 3.0 * one.cost.memory_bytes);
    assert_eq!(three.time_step, one.time_step);
    let text = three.to_string();
    assert!(text.contains("for 3 replicas"), "{text}");
    assert!(!one.to_string().contains("replicas"), "{one}");
}

#[test]
fn a_sweep_case_with_replicas_is_planned_with_them() {
    let base = with_replicas(&tiny_shear(), 2);
    let base = base.trim().strip_suffix(',').unwrap_or(base.trim());
    let sweep = format!("Sweep((base: {base}, cases: [Zip([(\"replicas\", [1, 4])])]))");
    let plan = planned(&sweep);
    let seconds = plan.seconds();
    assert_eq!(seconds.len(), 2);
    assert_eq!(seconds[1], 4.0 * seconds[0], "{plan}");
    assert!(plan.to_string().contains("for 4 replicas"), "{plan}");
}
