//! `calibrate_cor` of a shear cell: the contact damping is calibrated so that two of the cell's bodies,
//! rigid, part head-on with the asked restitution; the plan calibrates too, so `dem check` gives the run's
//! time step; the kinetic theory of smooth spheres is offered exactly where it applies.

use dem_bond::PotyondyCundall;
use dem_contact::frictionless_hertz;
use dem_core::ContactMaterial;
use dem_integrate::TimeStep;
use dem_scene::{
    BoxEdges, CollisionScene, ContactLawChoice, DampingChoice, NormalChoice, RodGeometry, RodModel, ShearCellScene,
    TangentialChoice, run_collision, run_shear_cell,
};
use dem_shear::lun_simple_shear;

fn spheres(restitution: f64) -> ShearCellScene {
    ShearCellScene {
        rod: RodGeometry { spheres: 1, sphere_diameter: 1e-3, density: 2500.0 },
        model: RodModel::Rigid,
        bond_law: Default::default(),
        contact: ContactMaterial::new(1e8, 0.3, 0.0, 0.0).unwrap(),
        contact_law: None,
        calibrate_cor: Some(restitution),
        bond_strength: None,
        solid_fraction: 0.1,
        box_edges: BoxEdges::RodLengths(6.0, 6.0, 6.0),
        shear_rate: 100.0,
        seed: 3,
        time_step: TimeStep::Auto,
        allow_unstable_time_step: false,
        total_strain: 0.5,
        averaging_start_strain: 0.1,
        sample_interval_strain: 0.01,
        averaging_blocks: 4,
        replicas: 1,
        max_estimated_hours: dem_scene::budget::DEFAULT_MAX_HOURS,
    }
}

#[test]
fn the_calibrated_damping_gives_the_asked_restitution_and_it_does_not_depend_on_the_impact_speed() {
    for target in [0.8, 0.9, 0.95] {
        let scene = spheres(target);
        let calibrated = scene.calibrated(&frictionless_hertz, &PotyondyCundall).unwrap();
        assert_eq!(calibrated.calibrate_cor, None);
        let collision = scene.calibration_collision().unwrap();
        let with_beta = |speed: f64, time_step: TimeStep| CollisionScene {
            contact: ContactMaterial { damping_ratio: calibrated.contact.damping_ratio, ..collision.contact },
            impact_speed: speed,
            time_step,
            ..collision.clone()
        };
        let cor = |scene: &CollisionScene| {
            run_collision(scene, &frictionless_hertz, &PotyondyCundall, &mut |_, _| {}).unwrap().cor
        };
        // Brent stops within 1e-6 of the root in beta; |dCOR/dbeta| < 4 here, so the COR is within 4e-6 of
        // the target, plus the meter's sampling (below 1e-5 at these steps).
        let at_calibration = cor(&with_beta(collision.impact_speed, TimeStep::Auto));
        assert!((at_calibration - target).abs() < 2e-5, "target {target}: COR {at_calibration}");
        // The paper's damping scales with sqrt(m k_n(overlap)), so Hertz's restitution does not depend on the
        // impact speed: at a step of 1e-8 s (over 2000 per contact, converged: halving it moves the COR by
        // less than 1e-5) the COR at the calibration's speed and at ten times it agree to 2e-5. (At the
        // `Auto` step, t_c/50, the discrete COR differs from the converged one by up to 3e-4, which the
        // calibration absorbs for the step it runs at.)
        let slow = cor(&with_beta(collision.impact_speed, TimeStep::Fixed(1e-8)));
        let fast = cor(&with_beta(10.0 * collision.impact_speed, TimeStep::Fixed(1e-8)));
        assert!((slow - fast).abs() < 2e-5, "target {target}: COR {slow} at one speed, {fast} at ten times it");
    }
}

#[test]
fn the_plan_and_the_run_use_the_calibrated_damping_and_the_same_step() {
    let scene = spheres(0.9);
    let plan = scene.plan(&frictionless_hertz, &PotyondyCundall, f64::INFINITY).unwrap();
    let result = run_shear_cell(&scene, &frictionless_hertz, &PotyondyCundall, &mut |_, _| {}).unwrap();
    let beta = scene.calibrated(&frictionless_hertz, &PotyondyCundall).unwrap().contact.damping_ratio;
    assert_eq!(result.contact_damping_ratio, beta);
    assert!(beta > 0.0 && beta < 0.5, "{beta}");
    assert_eq!(plan.time_step, result.time_step, "dem check shows the step the run takes");
}

#[test]
fn the_kinetic_theory_is_offered_only_for_smooth_spheres_with_a_stated_restitution() {
    let smooth = spheres(0.9);
    assert_eq!(smooth.kinetic_theory(), lun_simple_shear(0.1, 0.9));
    assert!(smooth.kinetic_theory().is_some());
    let restitution_law = ShearCellScene {
        calibrate_cor: None,
        bond_strength: None,
        contact_law: Some(ContactLawChoice {
            normal: NormalChoice::Hertz,
            damping: DampingChoice::Restitution(0.8),
            tangential: TangentialChoice::None,
        }),
        ..smooth.clone()
    };
    assert_eq!(restitution_law.kinetic_theory(), lun_simple_shear(0.1, 0.8));
    let rods = ShearCellScene { rod: RodGeometry { spheres: 2, ..smooth.rod }, ..smooth.clone() };
    let rough = ShearCellScene { contact: ContactMaterial::new(1e8, 0.3, 0.3, 0.0).unwrap(), ..smooth.clone() };
    let unstated = ShearCellScene { calibrate_cor: None, ..smooth.clone() };
    for (what, scene) in [("rods of 2", rods), ("friction", rough), ("no restitution", unstated)] {
        assert_eq!(scene.kinetic_theory(), None, "{what}");
    }
}

#[test]
fn a_calibration_target_outside_zero_one_is_refused_at_its_field() {
    for target in [0.0, 1.0, 1.5, f64::NAN] {
        let error = spheres(target).validate().unwrap_err();
        assert_eq!(error.field().as_deref(), Some("calibrate_cor"), "{target}: {error}");
    }
}
