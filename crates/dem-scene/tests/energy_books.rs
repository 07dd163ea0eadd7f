//! The energy books of general scenes close: `E_kin + E_bond + E_contact + W_dissipated + U_gravity - W_walls`
//! keeps its initial value to the integrator's second order in `dt`, with friction, contact and bond
//! dampers, Thornton–Yin micro-slip and moving walls — on a settling box of rigid rods, one of flexible
//! rods, and a turning drum.

use dem_bond::PotyondyCundall;
use dem_contact::{hertz_mindlin, hertz_thornton_yin};
use dem_core::{ContactMaterial, Vec3};
use dem_geometry::WallMotion;
use dem_integrate::timestep::TimeStep;
use dem_scene::{
    BondLawChoice, Boundaries, GeneralResult, GeneralScene, ParticleKind, Placement, RodGeometry, RodModel,
    WallShapeSpec, WallSpec, run_general,
};
use std::path::Path;

fn plane(point: Vec3, normal: Vec3) -> WallSpec {
    WallSpec { shape: WallShapeSpec::Plane { point, normal }, motion: WallMotion::Fixed, material: None }
}

fn rods(model: RodModel, count: usize, min: Vec3, max: Vec3) -> ParticleKind {
    ParticleKind {
        rod: RodGeometry { spheres: 3, sphere_diameter: 1e-3, density: 2500.0 },
        model,
        placement: Placement::Random { count, min, max },
        velocity: Vec3::zeros(),
        bond_strength: None,
    }
}

/// A pour of `kind` into a 10 mm box (friction 0.5 and damping ratio 0.3 on every contact) for 0.1 s.
fn pour(kind: ParticleKind) -> GeneralScene {
    GeneralScene {
        particles: vec![kind],
        contact: ContactMaterial::new(1e8, 0.3, 0.5, 0.3).unwrap(),
        contact_law: None,
        bond_law: BondLawChoice::PotyondyCundall,
        boundaries: Boundaries::Open,
        walls: vec![
            plane(Vec3::zeros(), Vec3::z()),
            plane(Vec3::zeros(), Vec3::x()),
            plane(Vec3::new(0.01, 0.0, 0.0), -Vec3::x()),
            plane(Vec3::zeros(), Vec3::y()),
            plane(Vec3::new(0.0, 0.01, 0.0), -Vec3::y()),
        ],
        gravity: Vec3::new(0.0, 0.0, -9.81),
        seed: 3,
        time_step: TimeStep::Auto,
        allow_unstable_time_step: false,
        impact_speed: None,
        duration: 0.1,
        sample_interval: 2e-3,
        stop_when_at_rest: None,
        measurements: Vec::new(),
        max_estimated_hours: 24.0,
        replicas: 1,
    }
}

/// Spheres and rods in a drum of 6 mm turning at 10 rad/s about z (gravity along -y), end plates turning too.
fn drum() -> GeneralScene {
    let turning = WallMotion::Rotating { centre: Vec3::zeros(), angular_velocity: Vec3::new(0.0, 0.0, 10.0) };
    let mut scene =
        pour(rods(RodModel::Rigid, 8, Vec3::new(-0.0035, -0.0035, -0.0025), Vec3::new(0.0035, 0.0035, 0.0025)));
    scene.walls = vec![
        WallSpec {
            shape: WallShapeSpec::Drum { centre: Vec3::zeros(), axis: Vec3::z(), radius: 0.006, half_length: 0.003 },
            motion: turning,
            material: None,
        },
        WallSpec { motion: turning, ..plane(Vec3::new(0.0, 0.0, -0.003), Vec3::z()) },
        WallSpec { motion: turning, ..plane(Vec3::new(0.0, 0.0, 0.003), -Vec3::z()) },
    ];
    scene.gravity = Vec3::new(0.0, -9.81, 0.0);
    scene.duration = 0.15;
    scene
}

/// The drift of the books over the run, relative to the energy the run turned over (the largest of the
/// dissipation, the walls' work and the fall in gravity's potential), and the dissipation's share of it.
fn drift(result: &GeneralResult) -> (f64, f64) {
    let (first, last) = (&result.samples[0], result.samples.last().unwrap());
    let turned_over = [last.dissipated, last.wall_work.abs(), (first.gravity_potential - last.gravity_potential).abs()]
        .into_iter()
        .fold(f64::MIN_POSITIVE, f64::max);
    ((last.total() - first.total()).abs() / turned_over, last.dissipated / turned_over)
}

/// The drift at the scene's `Auto` step and at half of it.
fn drifts<C: dem_contact::ContactLaw + Clone + 'static>(
    scene: &GeneralScene,
    law: &impl Fn(&ContactMaterial) -> C,
) -> ((f64, f64), (f64, f64)) {
    let run = |scene: &GeneralScene| {
        run_general(scene, Path::new("."), law, &PotyondyCundall, f64::INFINITY, &mut |_, _, _| {}).unwrap()
    };
    let coarse = run(scene);
    let mut fine = scene.clone();
    fine.time_step = TimeStep::Fixed(0.5 * coarse.time_step);
    (drift(&coarse), drift(&run(&fine)))
}

/// The books close to second order in `dt`: the drift at `Auto` is below 1e-3 of the energy turned over
/// (2-6e-4 measured; friction 0.5, damping ratio 0.3), and halving the step divides it by more than 3 (4 for
/// a second-order error; a first-order one, as booking the dissipative forces' power `P dt` at the half-step
/// velocities gave, 1.2e-2 here, divides it by 2).
fn assert_second_order(name: &str, ((coarse, dissipated), (fine, _)): ((f64, f64), (f64, f64))) {
    eprintln!(
        "{name}: drift {coarse:e} at Auto, {fine:e} at Auto/2, dissipated {dissipated} of the energy turned over"
    );
    assert!(dissipated > 0.5, "{name}: too little dissipated ({dissipated}) for a test of its books");
    assert!(coarse < 1e-3, "{name}: drift {coarse:e} of the energy turned over at Auto");
    assert!(coarse / fine > 3.0, "{name}: not second order: {coarse:e} at Auto, {fine:e} at Auto/2");
}

fn rigid_pour() -> GeneralScene {
    pour(rods(RodModel::Rigid, 30, Vec3::new(0.0, 0.0, 0.001), Vec3::new(0.01, 0.01, 0.012)))
}

#[test]
fn a_settling_box_of_rigid_rods_closes_its_books_to_second_order() {
    assert_second_order("rigid rods, Mindlin", drifts(&rigid_pour(), &hertz_mindlin));
}

#[test]
fn thornton_yin_micro_slip_is_booked_and_the_books_close_to_second_order() {
    assert_second_order("rigid rods, Thornton-Yin", drifts(&rigid_pour(), &hertz_thornton_yin));
}

#[test]
fn flexible_rods_settling_with_bond_and_contact_dampers_close_their_books_to_second_order() {
    let bonds = dem_core::BondMaterial::new(1e7, 0.3, 0.5).unwrap();
    let scene = pour(rods(RodModel::Flexible(bonds), 20, Vec3::new(0.0, 0.0, 0.001), Vec3::new(0.01, 0.01, 0.012)));
    assert_second_order("flexible rods, Mindlin", drifts(&scene, &hertz_mindlin));
}

#[test]
fn a_turning_drum_closes_its_books_with_the_walls_work_to_second_order() {
    assert_second_order("drum, Mindlin", drifts(&drum(), &hertz_mindlin));
}
