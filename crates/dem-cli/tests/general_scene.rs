//! `dem run` on a general scene file: rods poured into a box of planes and a cuboid, with a contact law
//! composed in the file and one wall of its own material, write their energy history, wall forces,
//! measurements, snapshots and summary, and the manifest marks the run complete.

use std::path::Path;
use std::process::Command;

#[test]
fn a_poured_bed_writes_its_energy_walls_measurements_and_snapshots() {
    let scene = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/tiny_pour.ron");
    let out = std::env::temp_dir().join(format!("dem-general-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let output = Command::new(env!("CARGO_BIN_EXE_dem"))
        .arg("run")
        .arg(&scene)
        .args(["--snapshot-every", "5", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    assert!(summary.contains("(stopped: at rest)"), "{summary}");
    assert!(summary.contains("packing fraction: 0."), "{summary}");
    let walls = std::fs::read_to_string(out.join("walls.csv")).unwrap();
    assert_eq!(walls.lines().next().unwrap().split(',').count(), 1 + 5 * 3);
    // The energy books close (the last column, the total, is conserved to the integrator's second order;
    // `crates/dem-scene/tests/energy_books.rs` measures the order): under 0.5 % of the work dissipated.
    let energy = std::fs::read_to_string(out.join("energy.csv")).unwrap();
    let rows: Vec<Vec<f64>> =
        energy.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let (first, last) = (&rows[0], rows.last().unwrap());
    let dissipated = last[4];
    assert!(dissipated > 0.0 && (last[7] - first[7]).abs() < 0.005 * dissipated, "{first:?} -> {last:?}");
    assert!(out.join("measurements.csv").exists() && out.join("snapshots/scene_00000.vtp").exists());
    let series = std::fs::read_to_string(out.join("snapshots/scene.pvd")).unwrap();
    assert!(series.contains("timestep=\"0e0\" group=\"\" part=\"0\" file=\"scene_00000.vtp\""), "{series}");
    assert!(std::fs::read_to_string(out.join("manifest.ron")).unwrap().contains("complete: true"));
    std::fs::remove_dir_all(&out).unwrap();
}
