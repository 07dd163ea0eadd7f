//! Simple shear flow of rods in a Lees–Edwards cell: image-correct kinematics across the sliding boundary,
//! the random builder, and the stress of steady shear (sign, symmetry, work balance, the paper's trend).
//!
//! The flows are small (55 rods in a cube of 2 rod lengths) and coarse in time (`dt = 2e-6 s`, about 20
//! steps per contact at 1 m/s and 0.8–0.95 of the stable limit), so each costs seconds; each is run once
//! and shared by the tests that read it.

use dem_bond::PotyondyCundall;
use dem_contact::frictionless_hertz;
use dem_core::{Bodies, BodyKind, BondMaterial, ContactMaterial, Spheres, Vec3};
use dem_geometry::{ShearedBox, Space};
use dem_integrate::{Bonds, Clump, Simulation, TimeStep, World, rod_energy};
use dem_scene::{
    BoxEdges, RodGeometry, RodModel, ShearCellResult, ShearCellScene, build_shear_cell, push_rod, run_shear_cell,
};
use dem_shear::{LeesEdwards, ShearFrame, rod_stress};
use std::sync::OnceLock;

const ROD: RodGeometry = RodGeometry { spheres: 6, sphere_diameter: 1e-3, density: 2500.0 };
const SHEAR_RATE: f64 = 100.0;

fn scene(model: RodModel, total_strain: f64, averaging_start_strain: f64) -> ShearCellScene {
    ShearCellScene {
        rod: ROD,
        model,
        bond_law: Default::default(),
        // beta_c calibrated for rigid-rod COR 0.95 (README, two-rod collision study).
        contact: ContactMaterial::new(1e8, 0.3, 0.0, 0.010650).unwrap(),
        contact_law: None,
        calibrate_cor: None,
        bond_strength: None,
        solid_fraction: 0.1,
        box_edges: BoxEdges::RodLengths(2.0, 2.0, 2.0),
        shear_rate: SHEAR_RATE,
        seed: 1,
        time_step: TimeStep::Fixed(2e-6),
        allow_unstable_time_step: false,
        total_strain,
        averaging_start_strain,
        sample_interval_strain: 0.01,
        averaging_blocks: 10,
        replicas: 1,
        max_estimated_hours: dem_scene::budget::DEFAULT_MAX_HOURS,
    }
}

fn run(scene: &ShearCellScene) -> ShearCellResult {
    let started = std::time::Instant::now();
    let result = run_shear_cell(scene, &frictionless_hertz, &PotyondyCundall, &mut |_, _| {}).unwrap();
    let a = &result.averages;
    println!(
        "{:?}: {} rods, {} steps in {:.1?}; tau* = {:.4} ± {:.4} (kinetic {:.4}, collisional {:.4}), \
         -P_yx* = {:.4} ± {:.4}, virial {:.4} ± {:.4}, P_ii* = {:.4} {:.4} {:.4}; {:?}",
        scene.model,
        result.rods,
        result.steps,
        started.elapsed(),
        a.shear_stress.mean,
        a.shear_stress.error,
        a.shear_stress_kinetic.mean,
        a.shear_stress_collisional.mean,
        a.shear_stress_yx.mean,
        a.shear_stress_yx.error,
        a.virial_shear_stress.mean,
        a.virial_shear_stress.error,
        a.normal_stress[0].mean,
        a.normal_stress[1].mean,
        a.normal_stress[2].mean,
        result.work_balance,
    );
    result
}

/// The two flows, run once, side by side on two threads, and shared by the tests.
/// - Rigid rods (COR 0.95) heat up slowly: the fluctuation energy levels off after a strain of about 15.
/// - Soft, damped bonds (E_b = 1e7 Pa = E_c / 10, beta_b = 0.676) lose more per collision: steady by 8.
fn flows() -> &'static (ShearCellResult, ShearCellResult) {
    static RESULTS: OnceLock<(ShearCellResult, ShearCellResult)> = OnceLock::new();
    RESULTS.get_or_init(|| {
        let bonds = BondMaterial::new(1e7, 0.3, 0.676).unwrap();
        std::thread::scope(|scope| {
            let rigid = scope.spawn(|| run(&scene(RodModel::Rigid, 25.0, 15.0)));
            let flexible = run(&scene(RodModel::Flexible(bonds), 20.0, 10.0));
            (rigid.join().unwrap(), flexible)
        })
    })
}

fn rigid() -> &'static ShearCellResult {
    &flows().0
}

fn flexible() -> &'static ShearCellResult {
    &flows().1
}

/// A 12 mm cube sheared at 100 1/s with its images shifted by 3 mm, and one rod along `axis` centred 1 mm
/// below the top face: two of its six spheres re-enter at the bottom, 1.2 m/s slower in x.
fn straddling_rod(axis: Vec3, kind: BodyKind) -> World<ShearedBox> {
    let mut space = ShearedBox::new(Vec3::repeat(12e-3)).unwrap();
    LeesEdwards { shear_rate: SHEAR_RATE }.apply(&mut space, 3e-3 / (SHEAR_RATE * 12e-3));
    let frame = ShearFrame::of_box(&space, SHEAR_RATE);
    let centre = Vec3::new(6e-3, 11e-3, 6e-3);
    let (mut spheres, mut bodies) = (Spheres::default(), Bodies::default());
    push_rod(&mut spheres, &mut bodies, &ROD, kind, centre, axis, frame.mean_flow(&centre));
    for k in 0..spheres.len() {
        space.wrap(&mut spheres.position[k], &mut spheres.velocity[k]);
    }
    World::new(spheres, bodies, space)
}

#[test]
fn a_rod_straddling_the_sliding_boundary_moves_with_the_mean_flow_at_its_centre() {
    // Axis +y: the anchor (first sphere) stays in the primary cell, and so does the centre (6, 11, 6) mm
    // with u_x = 0.5 m/s. Axis -y: the anchor is a wrapped sphere, and the centre and its velocity are those
    // of the image below: (6 - 3, 11 - 12, 6) mm, u_x = 0.5 - 1.2 = -0.7 m/s, again on the profile.
    for (axis, expected_centre) in
        [(Vec3::y(), Vec3::new(6e-3, 11e-3, 6e-3)), (-Vec3::y(), Vec3::new(3e-3, -1e-3, 6e-3))]
    {
        let world = straddling_rod(axis, BodyKind::Flexible);
        let frame = ShearFrame::of_box(&world.space, SHEAR_RATE);
        let jumped = world.spheres.velocity.iter().filter(|v| v.x < 0.0).count();
        assert_eq!(jumped, 2, "two spheres re-enter at the bottom with the jump");
        let centre = world.body_centre(0);
        // Round-off of sums of six terms of order 1e-2 m and 1 m/s.
        assert!((centre - expected_centre).norm() < 1e-15, "{centre:?}");
        let velocity = world.body_velocity(0);
        assert!((velocity - frame.mean_flow(&centre)).norm() < 1e-14, "{velocity:?} at {centre:?}");
        let naive = world.bodies.list[0].velocity(&world.spheres);
        assert!((naive - velocity).norm() > 0.3, "without the image correction the jump leaks in: {naive:?}");
        let energy = rod_energy(&world.spheres, &world.bodies.list[0], &world.space);
        // Zero but for round-off: (1e-16 m/s)^2 times the rod's mass of 8e-6 kg.
        assert!(energy.local_kinetic < 1e-35, "{energy:?}");
        let rigid = straddling_rod(axis, BodyKind::Rigid);
        let clump = Clump::from_body(&rigid, 0);
        assert!((clump.velocity - frame.mean_flow(&clump.centre)).norm() < 1e-14, "{clump:?}");
        // Round-off: m_p r (1e-16 m/s) ~ 1e-24; the jump would give m_s r U ~ 3e-9 kg m^2/s.
        assert!(clump.angular_momentum.norm() < 1e-20, "{clump:?}");
        let simulation = Simulation::with_hook(
            rigid,
            frictionless_hertz(&ContactMaterial::new(1e8, 0.3, 0.0, 0.0).unwrap()),
            PotyondyCundall,
            Bonds::new(),
            1e-7,
            LeesEdwards { shear_rate: SHEAR_RATE },
        );
        assert!(simulation.energy().local_kinetic < 1e-35);
        let stress = rod_stress(&simulation, &frame);
        assert!(stress.kinetic.norm() < 1e-20, "a rod on the mean flow carries no kinetic stress: {stress:?}");
    }
}

#[test]
fn the_builder_places_the_reference_cell_without_overlaps_on_the_linear_profile() {
    // docs/physics.md §8: a 24 mm cube (4 rod lengths) at phi = 0.1 holds 0.1 * 24^3 / (6 pi/6) = 440 rods.
    let reference =
        ShearCellScene { box_edges: BoxEdges::RodLengths(4.0, 4.0, 4.0), ..scene(RodModel::Rigid, 1.0, 0.5) };
    let started = std::time::Instant::now();
    let world = build_shear_cell(&reference).unwrap();
    println!("built {} rods in {:.1?}", world.bodies.len(), started.elapsed());
    assert_eq!(world.bodies.len(), 440);
    let lengths = world.space.lengths();
    let solid = world.bodies.len() as f64 * ROD.volume() / (lengths.x * lengths.y * lengths.z);
    assert!((solid - 0.1).abs() < 0.5 * ROD.volume() / lengths.product(), "rounding to whole rods: {solid}");
    let s = &world.spheres;
    for i in 0..s.len() {
        let p = s.position[i];
        assert!((0..3).all(|k| p[k] >= 0.0 && p[k] < lengths[k]), "sphere {i} outside the cell: {p:?}");
        for j in i + 1..s.len() {
            if s.body[i] != s.body[j] {
                let distance = world.space.displacement(&s.position[i], &s.position[j]).norm();
                assert!(distance >= ROD.sphere_diameter, "spheres {i} and {j} overlap: {distance:e} m");
            }
        }
    }
    let frame = ShearFrame::of_box(&world.space, SHEAR_RATE);
    for b in 0..world.bodies.len() {
        let error = (world.body_velocity(b) - frame.mean_flow(&world.body_centre(b))).norm();
        assert!(error < 1e-14, "rod {b} is off the linear profile by {error:e} m/s");
    }
}

#[test]
fn invalid_scenes_are_refused_with_the_field_named() {
    let base = scene(RodModel::Rigid, 1.0, 0.5);
    let message = |scene: ShearCellScene| scene.validate().unwrap_err().to_string();
    assert_eq!(
        message(ShearCellScene { solid_fraction: 0.5, ..base.clone() }),
        "`solid_fraction` is 0.5, but it must be in (0, 0.3] (random sequential addition of rods)"
    );
    assert_eq!(
        message(ShearCellScene { box_edges: BoxEdges::Metres(24e-3, 9e-3, 24e-3), ..base.clone() }),
        "`box_edges.y` is 0.009, but it must be at least 2 rod lengths (1.2e-2 m); docs/physics.md §8 asks for 4"
    );
    assert_eq!(
        message(ShearCellScene { averaging_start_strain: 1.0, ..base.clone() }),
        "`averaging_start_strain` is 1, but it must be in [0, total_strain)"
    );
    assert_eq!(
        message(ShearCellScene { replicas: 0, ..base.clone() }),
        "`replicas` is 0, but it must be from 1 (the scene alone) to 1000"
    );
    assert!(message(ShearCellScene { shear_rate: -1.0, ..base }).starts_with("`shear_rate` is -1"));
}

#[test]
fn steady_shear_of_rigid_rods_gives_a_positive_shear_stress() {
    let a = &rigid().averages;
    // Measured: tau* = 0.13 ± 0.03 (10 blocks of one strain each); three error bars from zero.
    assert!(a.shear_stress.mean > 3.0 * a.shear_stress.error, "{:?}", a.shear_stress);
    assert!(a.shear_stress_kinetic.mean > 0.0 && a.shear_stress_collisional.mean > 0.0, "{a:?}");
    // Compressive normal stresses are positive (measured P_ii* = 0.58 each, errors about 0.03).
    assert!(a.normal_stress.iter().all(|p| p.mean > 5.0 * p.error), "{:?}", a.normal_stress);
}

/// `P_xy = P_yx` on average: the mean torque on the rods vanishes in steady shear.
fn assert_symmetric(result: &ShearCellResult) {
    let a = &result.averages;
    let (xy, yx) = (a.shear_stress, a.shear_stress_yx);
    // The two estimates are strongly correlated (same samples), so their difference is smaller than either
    // error; three combined error bars is a lenient bound that a sign or branch-vector error would break.
    let bound = 3.0 * (xy.error.powi(2) + yx.error.powi(2)).sqrt();
    assert!((xy.mean - yx.mean).abs() < bound, "-P_xy* = {xy:?}, -P_yx* = {yx:?}");
}

#[test]
fn the_stress_tensor_is_symmetric_on_average() {
    assert_symmetric(rigid());
    assert_symmetric(flexible());
}

/// Work done by the shear = energy gained + work dissipated by the dampers (docs/physics.md §6).
fn assert_work_balance(result: &ShearCellResult) {
    let w = &result.work_balance;
    let spent = w.dissipated + w.energy_change;
    // The ledger's dissipation is exact; the work is a mean of sampled stresses, with its block error.
    // The energy change is a few per cent of the work (a fluctuating level, not a trend). Three error bars.
    assert!((w.work.mean - spent).abs() < 3.0 * w.work.error, "{w:?}");
    assert!(w.work.error < 0.2 * w.work.mean, "the statistics must make this a real check: {w:?}");
}

#[test]
fn the_work_of_the_shear_on_rigid_rods_is_dissipated_by_contact_dampers() {
    assert_work_balance(rigid());
}

#[test]
fn the_work_of_the_shear_on_flexible_rods_is_dissipated_by_contact_and_bond_dampers() {
    // A bond straddling the sliding boundary has its spheres in images 1.2 m/s apart: its dampers' work must
    // be booked with the image-corrected relative velocity, or the jump leaks into the dissipated work.
    assert_work_balance(flexible());
}

#[test]
fn the_per_sphere_virial_agrees_with_the_per_rod_stress_for_flexible_rods() {
    let a = &flexible().averages;
    let (rod, sphere) = (a.shear_stress, a.virial_shear_stress);
    let bound = 3.0 * (rod.error.powi(2) + sphere.error.powi(2)).sqrt();
    assert!((rod.mean - sphere.mean).abs() < bound, "per rod {rod:?}, per sphere {sphere:?}");
}

#[test]
fn soft_bonds_lower_the_shear_stress_below_that_of_rigid_rods() {
    // The paper's Fig. 5 trend. Measured tau* = 0.13 ± 0.03 rigid and 0.025 ± 0.002 flexible: the gap
    // is more than three combined error bars.
    let (rigid, flexible) = (rigid().averages.shear_stress, flexible().averages.shear_stress);
    let bound = 3.0 * (rigid.error.powi(2) + flexible.error.powi(2)).sqrt();
    assert!(rigid.mean - flexible.mean > bound, "rigid {rigid:?}, flexible {flexible:?}");
}

#[test]
fn the_shear_flow_study_is_a_general_scene_to_the_last_bit() {
    // The study's cell written as a general scene (the same rods placed by the general generator from the
    // same seed over the periodic box, Lees-Edwards boundaries, the same fixed step and sampling, a `Stress`
    // measurement): every sample's per-rod stress is the study's, bit for bit, over 2 strains. The two are
    // one physics behind two file kinds.
    let flexible = RodModel::Flexible(BondMaterial::new(1e8, 0.3, 0.676).unwrap());
    // 1 µs: below the bonds' limit (1.25 µs), 100 steps per sample.
    let study = ShearCellScene { time_step: TimeStep::Fixed(1e-6), ..scene(flexible, 2.0, 1.0) };
    let result = run(&study);
    let lengths = result.box_lengths;
    let general = dem_scene::GeneralScene {
        particles: vec![dem_scene::ParticleKind {
            rod: ROD,
            model: flexible,
            placement: dem_scene::Placement::Random { count: result.rods, min: Vec3::zeros(), max: lengths },
            velocity: Vec3::zeros(),
            bond_strength: None,
        }],
        contact: study.contact,
        contact_law: None,
        bond_law: Default::default(),
        boundaries: dem_scene::Boundaries::LeesEdwards { lengths, shear_rate: SHEAR_RATE },
        walls: Vec::new(),
        gravity: Vec3::zeros(),
        seed: study.seed,
        time_step: study.time_step,
        allow_unstable_time_step: false,
        impact_speed: None,
        duration: study.total_strain / SHEAR_RATE,
        sample_interval: study.sample_interval_strain / SHEAR_RATE,
        stop_when_at_rest: None,
        measurements: vec![dem_scene::Measurement::Stress { from_time: 0.0 }],
        max_estimated_hours: 1.0,
        replicas: 1,
    };
    let measured = dem_scene::run_general(
        &general,
        std::path::Path::new("."),
        &frictionless_hertz,
        &PotyondyCundall,
        f64::INFINITY,
        &mut |_, _, _| {},
    )
    .unwrap();
    let column = |name: &str| dem_scene::measure::STRESS_COLUMNS.iter().position(|c| *c == name).unwrap();
    assert_eq!(measured.samples.len(), result.samples.len());
    for (general, study) in measured.samples.iter().zip(&result.samples) {
        assert_eq!(general.time, study.time);
        let total = study.stress.total();
        assert_eq!(general.measurements[column("shear stress (Pa)")], -total[(0, 1)], "t = {}", study.time);
        assert_eq!(general.measurements[column("P_yy (Pa)")], total[(1, 1)], "t = {}", study.time);
    }
}
