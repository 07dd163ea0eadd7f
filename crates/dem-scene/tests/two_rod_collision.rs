//! The two-rod collision study: the paper's trends, energy conservation, symmetry, calibration.

use dem_bond::PotyondyCundall;
use dem_contact::frictionless_hertz;
use dem_core::{BondMaterial, ContactMaterial};
use dem_scene::{CollisionResult, CollisionScene, RodGeometry, RodModel, calibrate_contact_damping, run_collision};

fn scene(model: RodModel, contact_damping: f64) -> CollisionScene {
    CollisionScene {
        rod: RodGeometry { spheres: 6, sphere_diameter: 1e-3, density: 2500.0 },
        model,
        bond_law: Default::default(),
        contact: ContactMaterial::new(1e8, 0.3, 0.0, contact_damping).unwrap(),
        contact_law: None,
        calibrate_rigid_cor: None,
        bond_strength: None,
        impact_speed: 1.0,
        gap: 0.05e-3,
        time_step: Default::default(),
        allow_unstable_time_step: false,
        separation_distance: 0.5e-3,
        max_time: 0.05,
        sample_interval: 1e-5,
        max_estimated_hours: 24.0,
    }
}

fn flexible(youngs_modulus: f64, damping_ratio: f64) -> RodModel {
    RodModel::Flexible(BondMaterial::new(youngs_modulus, 0.3, damping_ratio).unwrap())
}

fn collide(scene: &CollisionScene) -> CollisionResult {
    run_collision(scene, &frictionless_hertz, &PotyondyCundall, &mut |_, _| {}).unwrap()
}

/// beta_c calibrated once for rigid rods, as in the paper (COR 0.95).
fn calibrated_damping() -> f64 {
    let calibration =
        calibrate_contact_damping(&scene(RodModel::Rigid, 0.0), 0.95, &frictionless_hertz, &PotyondyCundall).unwrap();
    // Brent's method stops within 1e-6 in beta_c: the COR is then within ~1e-4 of the target.
    assert!((calibration.restitution - 0.95).abs() < 1e-3, "{calibration:?}");
    calibration.damping_ratio
}

#[test]
fn cor_rises_toward_the_rigid_value_as_bonds_stiffen() {
    let beta_c = calibrated_damping();
    let rigid = collide(&scene(RodModel::Rigid, beta_c)).cor;
    // With strong bond damping every collision is a single episode, and the trend is clean.
    let cors: Vec<f64> = [1e8, 1e9, 1e10].iter().map(|&e| collide(&scene(flexible(e, 0.676), beta_c)).cor).collect();
    assert!(cors[0] < cors[1] && cors[1] < cors[2], "{cors:?}");
    // At E_b = 100 E_c the rod barely bends during the ~0.1 ms contact: within 0.5 % of the rigid COR.
    assert!((cors[2] - rigid).abs() < 0.005 * rigid, "{cors:?} vs rigid {rigid}");
    assert!(cors[0] < rigid - 0.1, "a bond as soft as the contact must lose much: {cors:?}");
}

#[test]
fn cor_falls_as_bond_damping_grows() {
    let beta_c = calibrated_damping();
    for youngs_modulus in [1e8, 1e9] {
        let cors: Vec<f64> =
            [0.0, 0.3, 0.676, 1.0].iter().map(|&b| collide(&scene(flexible(youngs_modulus, b), beta_c)).cor).collect();
        assert!(cors.windows(2).all(|w| w[1] < w[0]), "E_b = {youngs_modulus:e}: {cors:?}");
    }
}

#[test]
fn an_undamped_flexible_collision_conserves_total_energy() {
    let result = collide(&scene(flexible(1e8, 0.0), 0.0));
    let worst = result
        .series
        .iter()
        .map(|e| (e.global_kinetic + e.local_kinetic + e.bond_potential + e.contact_elastic + e.dissipated - 1.0).abs())
        .fold(0.0, f64::max);
    // Velocity Verlet at the advisor's step (t_c / 50): energy error O((omega dt)^2) ~ 1e-3 at the stiffest
    // moment of the contact, and it returns when the rods part.
    assert!(worst < 2e-3, "worst relative energy error {worst:e}");
    let last = result.series.last().unwrap();
    assert!(last.dissipated.abs() < 1e-12, "nothing can dissipate: {}", last.dissipated);
    // Energy went into vibration: the global kinetic energy after the collision is below 1.
    assert!(last.global_kinetic < 0.99 && last.local_kinetic + last.bond_potential > 0.01);
}

#[test]
fn the_symmetric_set_up_leaves_the_centres_of_mass_on_the_line_of_motion() {
    for model in [RodModel::Rigid, flexible(1e7, 0.0), flexible(1e9, 0.3)] {
        let result = collide(&scene(model, 0.02));
        // Four symmetric contacts: sideways forces cancel to round-off (1e-16 of the forces).
        assert!(result.max_sideways_velocity < 1e-9, "{model:?}: {:e}", result.max_sideways_velocity);
    }
}

#[test]
fn damped_energy_history_ends_with_the_vibration_damped_out() {
    let mut scene = scene(flexible(1e8, 0.676), calibrated_damping());
    scene.separation_distance = 3e-3;
    let result = collide(&scene);
    let last = result.series.last().unwrap();
    // Everything is accounted for: kinetic + potential + dissipated = 1 within the integrator's error.
    let total = last.global_kinetic + last.local_kinetic + last.bond_potential + last.contact_elastic + last.dissipated;
    assert!((total - 1.0).abs() < 2e-3, "total {total}");
    // After the collision the global kinetic energy is (1 + e^2)/2 of the initial for equal rods.
    let expected_global = 0.5 * (1.0 + result.cor * result.cor);
    assert!((last.global_kinetic - expected_global).abs() < 1e-3, "{} vs {expected_global}", last.global_kinetic);
}
