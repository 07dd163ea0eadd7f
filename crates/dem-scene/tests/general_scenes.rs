//! General scenes end to end (small enough for CI): rods poured into a box come to rest carrying their
//! weight on the walls, inside the box, with the energy books closed; a turning drum drags its bed up the
//! rising side; placements from a lattice and a file, and their refusals.

use dem_bond::PotyondyCundall;
use dem_contact::hertz_mindlin;
use dem_core::{ContactMaterial, Vec3};
use dem_geometry::WallMotion;
use dem_scene::{
    Boundaries, GeneralResult, GeneralScene, Measurement, ParticleKind, Placement, WallShapeSpec, WallSpec, run_general,
};
use dem_shear::{BondLawChoice, RodGeometry, RodModel};
use std::path::Path;

fn plane(point: Vec3, normal: Vec3) -> WallSpec {
    WallSpec { shape: WallShapeSpec::Plane { point, normal }, motion: WallMotion::Fixed, material: None }
}

fn scene(particles: Vec<ParticleKind>, walls: Vec<WallSpec>, gravity: Vec3, duration: f64) -> GeneralScene {
    GeneralScene {
        particles,
        contact: ContactMaterial::new(1e8, 0.3, 0.5, 0.3).unwrap(),
        contact_law: None,
        bond_law: BondLawChoice::PotyondyCundall,
        boundaries: Boundaries::Open,
        walls,
        gravity,
        seed: 3,
        time_step: Default::default(),
        allow_unstable_time_step: false,
        impact_speed: None,
        duration,
        sample_interval: 2e-3,
        stop_when_at_rest: None,
        measurements: Vec::new(),
        max_estimated_hours: 24.0,
    }
}

fn run(scene: &GeneralScene) -> GeneralResult {
    run_general(scene, Path::new("."), &hertz_mindlin, &PotyondyCundall, f64::INFINITY, &mut |_, _, _| {}).unwrap()
}

const ROD: RodGeometry = RodGeometry { spheres: 3, sphere_diameter: 1e-3, density: 2500.0 };

#[test]
fn rods_poured_into_a_box_rest_on_its_walls_with_their_weight() {
    let box_walls = vec![
        plane(Vec3::zeros(), Vec3::z()),
        plane(Vec3::zeros(), Vec3::x()),
        plane(Vec3::new(0.01, 0.0, 0.0), -Vec3::x()),
        plane(Vec3::zeros(), Vec3::y()),
        plane(Vec3::new(0.0, 0.01, 0.0), -Vec3::y()),
    ];
    let kind = ParticleKind {
        rod: ROD,
        model: RodModel::Rigid,
        placement: Placement::Random { count: 30, min: Vec3::new(0.0, 0.0, 0.001), max: Vec3::new(0.01, 0.01, 0.012) },
        velocity: Vec3::zeros(),
        bond_strength: None,
    };
    let g = Vec3::new(0.0, 0.0, -9.81);
    let mut pour = scene(vec![kind], box_walls, g, 0.6);
    pour.stop_when_at_rest = Some(1e-4);
    pour.measurements =
        vec![Measurement::PackingFraction { min: Vec3::new(0.0, 0.0, 0.0), max: Vec3::new(0.01, 0.01, 0.002) }];
    // The box the spheres' centres reached at any sample.
    let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
    let result = run_general(&pour, Path::new("."), &hertz_mindlin, &PotyondyCundall, f64::INFINITY, &mut |s, _, _| {
        for x in &s.position {
            (lo, hi) = (lo.inf(x), hi.sup(x));
        }
    })
    .unwrap();
    assert!(result.at_rest, "not at rest after {} s", result.samples.last().unwrap().time);
    let last = result.samples.last().unwrap();
    // At rest the walls carry the weight: the forces on them sum to m g. What is left is the bed's
    // acceleration, bounded by its kinetic energy (1e-4 of the peak): 1 % covers it.
    let weight = 90.0 * 2500.0 * std::f64::consts::PI / 6.0 * 1e-9 * g;
    let on_walls: Vec3 = last.wall_forces.iter().sum();
    assert!((on_walls - weight).norm() < 1e-2 * weight.norm(), "walls carry {on_walls:?}, weight {weight:?}");
    // Nothing left the box: a centre stays at least a radius minus the largest overlap (a few µm) inside.
    let radius = 0.5e-3;
    assert!(
        lo.iter().all(|c| *c > 0.9 * radius) && hi.x < 0.01 - 0.9 * radius && hi.y < 0.01 - 0.9 * radius,
        "{lo:?} {hi:?}"
    );
    // The books close: E_kin + E_contact + W_dissipated + U_gravity is conserved; the contact dampers'
    // work is booked as P dt per step, first order in dt over a violent pour: 3 % of the energy released.
    let released = result.samples[0].gravity_potential - last.gravity_potential;
    let drift = (last.total() - result.samples[0].total()).abs();
    assert!(drift < 0.03 * released, "energy drift {drift:e} J of {released:e} J released");
    let phi = result.measured[0].1.mean;
    assert!(phi > 0.1 && phi < 0.64, "packing fraction {phi} in the lowest 2 mm");
}

#[test]
fn a_turning_drum_drags_its_bed_up_the_rising_side() {
    // Counter-clockwise about +z with gravity along -y: the drum's bottom moves toward +x, and friction
    // carries the bed up the +x side, so the bed's centre of mass sits at x > 0 and its surface tilts.
    let omega = Vec3::new(0.0, 0.0, 10.0);
    let turning = WallMotion::Rotating { centre: Vec3::zeros(), angular_velocity: omega };
    let walls = vec![
        WallSpec {
            shape: WallShapeSpec::Drum { centre: Vec3::zeros(), axis: Vec3::z(), radius: 0.006, half_length: 0.0015 },
            motion: turning,
            material: None,
        },
        WallSpec { motion: turning, ..plane(Vec3::new(0.0, 0.0, -0.0015), Vec3::z()) },
        WallSpec { motion: turning, ..plane(Vec3::new(0.0, 0.0, 0.0015), -Vec3::z()) },
    ];
    let spheres = ParticleKind {
        rod: RodGeometry { spheres: 1, sphere_diameter: 1e-3, density: 2500.0 },
        model: RodModel::Rigid,
        placement: Placement::Lattice {
            origin: Vec3::new(-0.003, -0.004, 0.0),
            spacing: Vec3::new(1.2e-3, 1.2e-3, 1.0),
            counts: (6, 3, 1),
            axis: Vec3::x(),
        },
        velocity: Vec3::zeros(),
        bond_strength: None,
    };
    let mut drum = scene(vec![spheres], walls, Vec3::new(0.0, -9.81, 0.0), 0.5);
    drum.measurements = vec![Measurement::AngleOfRepose { axis: Vec3::z(), from_time: 0.25 }];
    let result = run(&drum);
    let angle = result.measured[0].1.mean;
    assert!(angle > 5.0 && angle < 60.0, "angle of repose {angle} degrees");
    assert_eq!(result.spheres, 18);
}

#[test]
fn lattice_and_file_placements_are_built_and_overlaps_refused() {
    let folder = std::env::temp_dir().join(format!("dem-scene-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(folder.join("rods.csv"), "x,y,z,ax,ay,az\n0,0,0,1,0,0\n0,0.002,0,0,0,1\n").unwrap();
    let kind = |placement| ParticleKind {
        rod: ROD,
        model: RodModel::Rigid,
        placement,
        velocity: Vec3::zeros(),
        bond_strength: None,
    };
    let from_file = scene(vec![kind(Placement::File("rods.csv".into()))], vec![], Vec3::zeros(), 1e-2);
    let result =
        run_general(&from_file, &folder, &hertz_mindlin, &PotyondyCundall, f64::INFINITY, &mut |_, _, _| {}).unwrap();
    assert_eq!((result.bodies, result.spheres), (2, 6));
    let tight =
        Placement::Lattice { origin: Vec3::zeros(), spacing: Vec3::repeat(2e-3), counts: (2, 1, 1), axis: Vec3::x() };
    let error = run_general(
        &scene(vec![kind(tight)], vec![], Vec3::zeros(), 1e-2),
        &folder,
        &hertz_mindlin,
        &PotyondyCundall,
        f64::INFINITY,
        &mut |_, _, _| {},
    )
    .unwrap_err();
    assert!(error.to_string().contains("rods 0 and 1 overlap"), "{error}");
    std::fs::write(folder.join("bad.csv"), "0,0,0,1,0\n").unwrap();
    let bad = scene(vec![kind(Placement::File("bad.csv".into()))], vec![], Vec3::zeros(), 1e-2);
    let error =
        run_general(&bad, &folder, &hertz_mindlin, &PotyondyCundall, f64::INFINITY, &mut |_, _, _| {}).unwrap_err();
    assert!(error.to_string().contains("bad.csv:1:"), "{error}");
    std::fs::remove_dir_all(&folder).unwrap();
}

#[test]
fn a_lees_edwards_scene_keeps_its_linear_mean_flow_and_refuses_walls() {
    // 300 frictionless spheres sheared at 100 1/s in a 10 mm Lees-Edwards box from the linear profile: the
    // images keep driving the profile, so after 10 strains the mean flow's slope, sum v_x (y - L/2) /
    // sum (y - L/2)^2 over the spheres, is still gamma_dot. Its scatter is that of the fluctuations
    // (~0.3 m/s) over sqrt(N) spheres spread over L/sqrt(12): ~6 1/s, so 25 1/s is four of it.
    let lengths = Vec3::repeat(0.01);
    let spheres = ParticleKind {
        rod: RodGeometry { spheres: 1, sphere_diameter: 1e-3, density: 2500.0 },
        model: RodModel::Rigid,
        placement: Placement::Random { count: 300, min: Vec3::zeros(), max: lengths },
        velocity: Vec3::zeros(),
        bond_strength: None,
    };
    let mut sheared = scene(vec![spheres], Vec::new(), Vec3::zeros(), 0.1);
    sheared.contact = ContactMaterial::new(1e8, 0.3, 0.0, 0.0307).unwrap();
    sheared.boundaries = Boundaries::LeesEdwards { lengths, shear_rate: 100.0 };
    let slope = |s: &dem_core::Spheres| {
        let (mut vy, mut yy) = (0.0, 0.0);
        for (x, v) in s.position.iter().zip(&s.velocity) {
            let y = x.y - 0.5 * lengths.y;
            vy += v.x * y;
            yy += y * y;
        }
        vy / yy
    };
    let mut slopes = Vec::new();
    run_general(&sheared, Path::new("."), &hertz_mindlin, &PotyondyCundall, f64::INFINITY, &mut |s, _, _| {
        slopes.push(slope(s))
    })
    .unwrap();
    assert!((slopes[0] - 100.0).abs() < 1e-9, "the rods start on the profile: {}", slopes[0]);
    let last = *slopes.last().unwrap();
    assert!((last - 100.0).abs() < 25.0, "mean-flow slope {last} 1/s after 10 strains");
    let with_wall = GeneralScene { walls: vec![plane(Vec3::zeros(), Vec3::z())], ..sheared };
    let error = with_wall.validate().unwrap_err();
    assert_eq!(error.field(), "walls", "{error}");
}

#[test]
fn a_bond_strength_applies_to_the_bonds_of_its_own_kind_only() {
    // Two flexible kinds on lattices, the second with a strength: only the second kind's bonds may break.
    let flexible = RodModel::Flexible(dem_core::BondMaterial::new(1e8, 0.3, 0.1).unwrap());
    let lattice = |z: f64| Placement::Lattice {
        origin: Vec3::new(0.0, 0.0, z),
        spacing: Vec3::new(5e-3, 5e-3, 1.0),
        counts: (2, 1, 1),
        axis: Vec3::x(),
    };
    let strength = dem_bond::BondStrength { tensile: 1e6, compressive: 1e7, shear: 1e6 };
    let kind = |z, bond_strength| ParticleKind {
        rod: ROD,
        model: flexible,
        placement: lattice(z),
        velocity: Vec3::zeros(),
        bond_strength,
    };
    let two = scene(vec![kind(0.0, None), kind(0.01, Some(strength))], Vec::new(), Vec3::zeros(), 0.01);
    let (simulation, _, _) = dem_scene::general_simulation(
        &two,
        Path::new("."),
        (dem_geometry::OpenSpace, dem_integrate::NoHook),
        &hertz_mindlin,
        &PotyondyCundall,
        f64::INFINITY,
    )
    .unwrap();
    // Two rods of 3 spheres per kind: 4 bonds each, added kind by kind.
    let strengths: Vec<_> = simulation.bonds.properties.iter().map(|p| p.strength).collect();
    assert_eq!(strengths, [None, None, None, None, Some(strength), Some(strength), Some(strength), Some(strength)]);
}
