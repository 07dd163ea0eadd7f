//! Whole-scene check through the facade: two undamped rigid rods (clumps) bounce elastically.

use dem::bond::PotyondyCundall;
use dem::contact::frictionless_hertz;
use dem::core::ContactMaterial;
use dem::scene::{CollisionScene, RodGeometry, RodModel, run_collision};

#[test]
fn undamped_rigid_rods_bounce_with_unit_restitution() {
    let scene = CollisionScene {
        rod: RodGeometry { spheres: 6, sphere_diameter: 1e-3, density: 2500.0 },
        model: RodModel::Rigid,
        bond_law: Default::default(),
        contact: ContactMaterial::new(1e8, 0.3, 0.0, 0.0).unwrap(),
        contact_law: None,
        calibrate_rigid_cor: None,
        bond_strength: None,
        impact_speed: 1.0,
        gap: 0.05e-3,
        time_step: Default::default(),
        allow_unstable_time_step: false,
        separation_distance: 0.2e-3,
        max_time: 0.01,
        sample_interval: 1e-5,
        max_estimated_hours: 24.0,
    };
    let result = run_collision(&scene, &frictionless_hertz, &PotyondyCundall, &mut |_, _| {}).unwrap();
    // No damper, no friction, no vibration in a clump: all kinetic energy returns. Velocity Verlet at 50 or
    // more steps per contact leaves an O((ω dt)^2) ~ 1e-4 error in the rebound speed.
    assert!((result.cor - 1.0).abs() < 1e-3, "COR {}", result.cor);
    assert_eq!(result.episodes, 1);
    let last = result.series.last().unwrap();
    assert!((last.global_kinetic + last.local_kinetic - 1.0).abs() < 1e-3, "{last:?}");
}
