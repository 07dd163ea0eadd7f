//! A shear flow with `replicas`: replica 0 is the scene itself, bit for bit; the others run from the seeds
//! of the documented rule; the ensemble is their mean, standard error, spread and chi-square; a sweep's
//! case with replicas puts them in `results.csv`.

use crate::common::column;
use dem_files::{SceneFile, parse};
use dem_scene::replicas::replica_seed;

/// A small cell of rigid rods (55 clumps, 2 rod lengths) sheared to a strain of 0.6: seconds per run.
fn scene_text(replicas: usize) -> String {
    format!(
        "ShearFlow((
            rod: (spheres: 6, sphere_diameter: 1.0e-3, density: 2500.0),
            model: Rigid,
            contact: (youngs_modulus: 1.0e8, poisson_ratio: 0.3, friction: 0.0, damping_ratio: 0.010650),
            solid_fraction: 0.1,
            box_edges: RodLengths(2.0, 2.0, 2.0),
            shear_rate: 100.0,
            seed: 1,
            time_step: Fixed(2.0e-6),
            total_strain: 0.6,
            averaging_start_strain: 0.2,
            sample_interval_strain: 0.01,
            averaging_blocks: 4,
            replicas: {replicas},
        ))"
    )
}

fn folder(name: &str) -> std::path::PathBuf {
    crate::common::folder("replicas", name)
}

#[test]
fn replicas_run_from_derived_seeds_and_replica_zero_is_the_scene() {
    let SceneFile::ShearFlow(scene) = parse(&scene_text(3), "replicas.ron").unwrap() else { panic!("a shear flow") };
    let out = folder("three");
    let (summary, replicas) = dem_batch::replica_run::run_shear_replicas(&scene, &out, &|_| {}).unwrap();
    let table = std::fs::read_to_string(out.join("replicas.csv")).unwrap();
    let seeds: Vec<u64> = (0..3).map(|r| replica_seed(1, r)).collect();
    assert_eq!(column(&table, "seed"), seeds.iter().map(u64::to_string).collect::<Vec<_>>());
    // Replica 0 writes what the scene alone writes, byte for byte (the wall time in summary.txt aside).
    let SceneFile::ShearFlow(alone) = parse(&scene_text(1), "alone.ron").unwrap() else { panic!("a shear flow") };
    let single = folder("single");
    dem_batch::shear_run::run_shear(
        dem_files::laws::ShearStart::Scene(&alone),
        &single,
        dem_files::checkpoint::RunOptions { snapshot_every: 0, ..Default::default() },
    )
    .unwrap();
    let stress = |dir: &std::path::Path| std::fs::read(dir.join("stress.csv")).unwrap();
    assert_eq!(stress(&dem_batch::replica_set::replica_folder(&out, 0)), stress(&single));
    assert_ne!(stress(&dem_batch::replica_set::replica_folder(&out, 1)), stress(&single), "another seed");
    // The ensemble of tau* is the replicas' mean, with the standard error of their spread.
    let taus: Vec<f64> = replicas.runs.iter().map(|(_, r)| r.averages.shear_stress.mean).collect();
    let mean = taus.iter().sum::<f64>() / 3.0;
    let spread = (taus.iter().map(|t| (t - mean).powi(2)).sum::<f64>() / 2.0).sqrt();
    let tau = &replicas.ensembles[0];
    // Sums of three numbers in another order: equal to a few ulps.
    assert!((tau.mean - mean).abs() <= 1e-14 * mean.abs() && (tau.spread - spread).abs() <= 1e-12 * spread);
    assert!((tau.error - spread / 3f64.sqrt()).abs() <= 1e-12 * spread);
    assert!(summary.contains("ensemble of 3") && summary.contains("chi2/dof"), "{summary}");
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&single);
}

#[test]
fn a_sweep_case_with_replicas_reports_the_ensemble_in_its_results() {
    let text = format!("Sweep((base: {}, cases: [Zip([(\"shear_rate\", [100.0])])]))", scene_text(2));
    let file = parse(&text, "sweep.ron").unwrap();
    let planned = dem_files::plan(&file, &text, "sweep.ron").unwrap();
    let refused: Vec<Option<String>> = planned.cases.iter().map(|(_, p)| p.as_ref().err().cloned()).collect();
    let SceneFile::Sweep(sweep) = file else { panic!("a sweep") };
    let out = folder("sweep");
    dem_batch::sweep_results::run(&sweep, &refused, &out, None).unwrap();
    let results = std::fs::read_to_string(out.join("results.csv")).unwrap();
    assert_eq!(column(&results, "replicas"), ["2e0"]);
    for name in ["tau_star", "tau_star_error", "tau_star_spread", "tau_star_chi2_dof"] {
        let value: f64 = column(&results, name)[0].parse().unwrap();
        assert!(value.is_finite(), "{name} = {value}");
    }
    let spread: f64 = column(&results, "tau_star_spread")[0].parse().unwrap();
    let error: f64 = column(&results, "tau_star_error")[0].parse().unwrap();
    // Two replicas: the standard error is the spread over sqrt(2).
    assert!((error - spread / 2f64.sqrt()).abs() <= 1e-12 * spread, "{error} against {spread}");
    assert!(out.join("cases/000/replicas/01/stress.csv").exists());
    let _ = std::fs::remove_dir_all(&out);
}
