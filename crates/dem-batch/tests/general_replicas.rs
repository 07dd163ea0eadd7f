//! A general scene with `replicas`: replica 0 is the scene itself, bit for bit; the others run from the
//! seeds of the documented rule; each measurement's ensemble is the replicas' mean, standard error and
//! spread, with chi-square only for a block average; a sweep's case with replicas puts them in `results.csv`.

use crate::common::column;
use dem_files::{SceneFile, parse};
use dem_scene::replicas::replica_seed;

/// Spheres in a small drum turning at 10 rad/s for 0.3 s: a block-averaged angle of repose from 0.1 s and
/// a packing fraction (its last value). Seconds per run.
fn scene_text(replicas: usize) -> String {
    format!(
        "Scene((
            particles: [(
                rod: (spheres: 1, sphere_diameter: 1.0e-3, density: 2500.0),
                model: Rigid,
                placement: Random(count: 20, min: (-0.004, -0.004, -0.002), max: (0.004, 0.004, 0.002)),
            )],
            contact: (youngs_modulus: 1.0e8, poisson_ratio: 0.3, friction: 0.5, damping_ratio: 0.3),
            walls: [
                (
                    shape: Drum(centre: (0.0, 0.0, 0.0), axis: (0.0, 0.0, 1.0), radius: 0.006, half_length: 0.0025),
                    motion: Rotating(centre: (0.0, 0.0, 0.0), angular_velocity: (0.0, 0.0, 10.0)),
                ),
                (shape: Plane(point: (0.0, 0.0, -0.0025), normal: (0.0, 0.0, 1.0))),
                (shape: Plane(point: (0.0, 0.0, 0.0025), normal: (0.0, 0.0, -1.0))),
            ],
            gravity: (0.0, -9.81, 0.0),
            seed: 1,
            duration: 0.3,
            sample_interval: 0.002,
            measurements: [
                AngleOfRepose(axis: (0.0, 0.0, 1.0), from_time: 0.1),
                PackingFraction(min: (-0.006, -0.006, -0.0025), max: (0.006, 0.0, 0.0025)),
            ],
            replicas: {replicas},
        ))"
    )
}

fn folder(name: &str) -> std::path::PathBuf {
    crate::common::folder("general-replicas", name)
}

#[test]
fn general_replicas_run_from_derived_seeds_and_replica_zero_is_the_scene() {
    let SceneFile::Scene(scene) = parse(&scene_text(3), "replicas.ron").unwrap() else { panic!("a scene") };
    let out = folder("three");
    let (summary, replicas) =
        dem_batch::general_replicas::run_general_replicas(&scene, "replicas.ron", &out, Default::default(), &|_| {})
            .unwrap();
    let table = std::fs::read_to_string(out.join("replicas.csv")).unwrap();
    let seeds: Vec<u64> = (0..3).map(|r| replica_seed(1, r)).collect();
    assert_eq!(column(&table, "seed"), seeds.iter().map(u64::to_string).collect::<Vec<_>>());
    // Replica 0 writes what the scene alone writes, byte for byte.
    let SceneFile::Scene(alone) = parse(&scene_text(1), "alone.ron").unwrap() else { panic!("a scene") };
    let single = folder("single");
    dem_batch::general_run::run_in(&alone, "alone.ron", &single, 0, Default::default(), false).unwrap();
    let energy = |dir: &std::path::Path| std::fs::read(dir.join("energy.csv")).unwrap();
    assert_eq!(energy(&dem_batch::replica_set::replica_folder(&out, 0)), energy(&single));
    assert_ne!(energy(&dem_batch::replica_set::replica_folder(&out, 1)), energy(&single), "another seed");
    // Each measurement's ensemble: the replicas' mean, with the standard error of their spread.
    for (m, (name, ensemble)) in replicas.ensembles.iter().enumerate() {
        let values: Vec<f64> = replicas.runs.iter().map(|(_, r)| r.measured[m].1.mean).collect();
        let mean = values.iter().sum::<f64>() / 3.0;
        let spread = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
        // Sums of three numbers in another order: equal to a few ulps.
        assert!((ensemble.mean - mean).abs() <= 1e-14 * mean.abs(), "{name}: {} against {mean}", ensemble.mean);
        assert!((ensemble.error - spread / 3f64.sqrt()).abs() <= 1e-12 * spread, "{name}");
    }
    // The angle of repose is a block average (chi-square against its error bars); the packing fraction a last
    // value (no error bar, so no chi-square, and no warning about it).
    let lines: Vec<&str> =
        summary.lines().filter(|l| l.starts_with("  ") && l.contains(" = ") && l.contains("spread")).collect();
    assert_eq!(lines.len(), 2, "{summary}");
    assert!(lines[0].contains("chi2/dof") && !lines[1].contains("chi2/dof"), "{summary}");
    assert!(!summary.contains("warning: the replicas of packing"), "{summary}");
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&single);
}

#[test]
fn a_sweep_case_of_a_general_scene_with_replicas_reports_the_ensemble() {
    let text = format!("Sweep((base: {}, cases: [Zip([(\"seed\", [7])])]))", scene_text(2));
    let file = parse(&text, "sweep.ron").unwrap();
    let planned = dem_files::plan(&file, &text, "sweep.ron").unwrap();
    let refused: Vec<Option<String>> = planned.cases.iter().map(|(_, p)| p.as_ref().err().cloned()).collect();
    let SceneFile::Sweep(sweep) = file else { panic!("a sweep") };
    let out = folder("sweep");
    dem_batch::sweep_results::run(&sweep, &refused, &out, None).unwrap();
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(column(&results, "replicas"), ["2e0"]);
    let header = results.lines().next().unwrap();
    let spread_name = header.split(',').find(|h| h.ends_with("_spread")).expect("a spread column").to_string();
    let name = spread_name.trim_end_matches("_spread").to_string();
    let spread: f64 = column(&results, &spread_name)[0].parse().unwrap();
    let error: f64 = column(&results, &format!("{name}_error"))[0].parse().unwrap();
    // Two replicas: the standard error is the spread over sqrt(2).
    assert!((error - spread / 2f64.sqrt()).abs() <= 1e-12 * spread, "{error} against {spread}");
    assert!(out.join("cases/000/replicas/01/energy.csv").exists());
    let _ = std::fs::remove_dir_all(&out);
}
