//! Every shipped config loads, validates and plans: what `dem check configs/*.ron` does.

use dem_files::{DEFAULT_SCENE, load, load_planned, parse};
use std::path::Path;

#[test]
fn every_config_file_loads_and_validates() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs");
    let mut count = 0;
    for entry in std::fs::read_dir(folder).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            load(&path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
            count += 1;
        }
    }
    assert!(count >= 2, "found {count} configs");
    parse(DEFAULT_SCENE, "embedded").unwrap();
}

#[test]
fn every_config_file_passes_dem_check() {
    // `dem check` is load + plan: the placements, the advisor, every sweep case's plan, the cost.
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs");
    for entry in std::fs::read_dir(folder).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            let (_, plan) = load_planned(&path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
            if let Some((case, Err(error))) = plan.cases.iter().find(|(_, p)| p.is_err()) {
                panic!("{}: case {case}: {error}", path.display());
            }
        }
    }
}
