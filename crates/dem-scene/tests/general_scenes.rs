//! General scenes end to end (small enough for CI): rods poured into a box come to rest carrying their
//! weight on the walls, inside the box, with the energy books closed; a turning drum drags its bed up the
//! rising side; placements from a lattice and a file, and their refusals.

use dem_bond::PotyondyCundall;
use dem_contact::hertz_mindlin;
use dem_core::{ContactMaterial, Vec3};
use dem_geometry::WallMotion;
use dem_scene::{
    AxisBoundary, Boundaries, GeneralResult, GeneralScene, Measurement, ParticleKind, Placement, WallShapeSpec,
    WallSpec, run_general,
};
use dem_scene::{BondLawChoice, RodGeometry, RodModel};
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
        replicas: 1,
    }
}

fn run(scene: &GeneralScene) -> GeneralResult {
    run_general(scene, Path::new("."), &hertz_mindlin, &PotyondyCundall, f64::INFINITY, &mut |_, _, _| {}).unwrap()
}

const ROD: RodGeometry = RodGeometry { spheres: 3, sphere_diameter: 1e-3, density: 2500.0 };

/// `count` spheres of 1 mm placed at random in `[min, max]`, at rest.
fn smooth_spheres(count: usize, min: Vec3, max: Vec3) -> ParticleKind {
    ParticleKind {
        rod: RodGeometry { spheres: 1, sphere_diameter: 1e-3, density: 2500.0 },
        model: RodModel::Rigid,
        placement: Placement::Random { count, min, max },
        velocity: Vec3::zeros(),
        bond_strength: None,
    }
}

/// Frictionless contacts of the sheared tests (beta_c 0.0307: a restitution of about 0.9 with Hertz).
fn smooth_contact() -> ContactMaterial {
    ContactMaterial::new(1e8, 0.3, 0.0, 0.0307).unwrap()
}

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
    // The books close: E_kin + E_contact + W_dissipated + U_gravity is conserved to the integrator's second
    // order (the contacts' dissipative forces are booked over the kicks; `energy_books.rs` measures the
    // order): 4e-4 of the energy released over the first 0.1 s at `Auto`; 1e-3 over the whole pour.
    let released = result.samples[0].gravity_potential - last.gravity_potential;
    let drift = (last.total() - result.samples[0].total()).abs();
    assert!(drift < 1e-3 * released, "energy drift {drift:e} J of {released:e} J released");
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
fn a_lees_edwards_scene_keeps_its_linear_mean_flow_and_refuses_walls_its_images_cross() {
    // 300 frictionless spheres sheared at 100 1/s in a 10 mm Lees-Edwards box from the linear profile: the
    // images keep driving the profile, so after 10 strains the mean flow's slope, sum v_x (y - L/2) /
    // sum (y - L/2)^2 over the spheres, is still gamma_dot. Its scatter is that of the fluctuations
    // (~0.3 m/s) over sqrt(N) spheres spread over L/sqrt(12): ~6 1/s, so 25 1/s is four of it.
    let lengths = Vec3::repeat(0.01);
    let spheres = smooth_spheres(300, Vec3::zeros(), lengths);
    let mut sheared = scene(vec![spheres], Vec::new(), Vec3::zeros(), 0.1);
    sheared.contact = smooth_contact();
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
    // A wall the sliding images would cross is refused, at that wall; one they leave unchanged (a plane
    // normal to z: the images slide in x and repeat in y and z) contradicts nothing but the periodic z.
    let across =
        GeneralScene { walls: vec![plane(Vec3::zeros(), Vec3::z()), plane(Vec3::zeros(), Vec3::y())], ..sheared };
    let error = across.validate().unwrap_err();
    assert_eq!(error.field(), "walls.0.shape", "{error}");
    assert!(error.to_string().contains("the z axis is periodic"), "{error}");
}

#[test]
fn a_layer_sheared_between_walls_keeps_its_mean_flow_and_stays_between_them() {
    // Lees-Edwards images across y, periodic x, open z closed by two planes: 200 frictionless spheres at 100
    // 1/s. The walls do not slide, so they drag the layer near them; away from them (the middle 6 mm of
    // the 10 mm gap) the images keep the slope gamma_dot. Scatter as in the test above with 2/3 of the
    // spheres: ~8 1/s; the walls' drag over the few diameters next to them lowers the slope a little;
    // 30 1/s is a bound on both. Nothing passes a wall.
    let lengths = Vec3::repeat(0.01);
    let spheres = smooth_spheres(200, Vec3::new(0.0, 0.0, 0.0006), Vec3::new(0.01, 0.01, 0.0094));
    let walls = vec![plane(Vec3::zeros(), Vec3::z()), plane(Vec3::new(0.0, 0.0, 0.01), -Vec3::z())];
    let mut layer = scene(vec![spheres], walls, Vec3::zeros(), 0.05);
    layer.contact = smooth_contact();
    layer.boundaries = Boundaries::Axes {
        x: AxisBoundary::Periodic(lengths.x),
        y: AxisBoundary::LeesEdwards { length: lengths.y, shear_rate: 100.0 },
        z: AxisBoundary::Open,
    };
    let (mut slopes, mut lowest, mut highest) = (Vec::new(), f64::INFINITY, f64::NEG_INFINITY);
    run_general(&layer, Path::new("."), &hertz_mindlin, &PotyondyCundall, f64::INFINITY, &mut |s, _, _| {
        let (mut vy, mut yy) = (0.0, 0.0);
        for (x, v) in s.position.iter().zip(&s.velocity) {
            (lowest, highest) = (lowest.min(x.z), highest.max(x.z));
            assert!((0.0..0.01).contains(&x.x) && (0.0..0.01).contains(&x.y), "{x:?} left the periodic axes");
            if (0.002..0.008).contains(&x.z) {
                let y = x.y - 0.5 * lengths.y;
                (vy, yy) = (vy + v.x * y, yy + y * y);
            }
        }
        slopes.push(vy / yy);
    })
    .unwrap();
    assert!((slopes[0] - 100.0).abs() < 1e-9, "the spheres start on the profile: {}", slopes[0]);
    let last = *slopes.last().unwrap();
    assert!((last - 100.0).abs() < 30.0, "mean-flow slope {last} 1/s after 5 strains");
    // A centre stays at least a radius minus the largest overlap (µm) from each wall.
    assert!(lowest > 0.9 * 0.5e-3 && highest < 0.01 - 0.9 * 0.5e-3, "{lowest} {highest}");
}

#[test]
fn a_bed_periodic_across_its_base_carries_its_weight_and_wraps() {
    // Periodic x and y, open z above a base plane: 30 rods settle into a bed with no side walls. At rest
    // (kinetic energy below 1e-6 of its peak) the base carries the weight: what is left is the bed's residual
    // vibration (measured 3e-7 of the weight; at 1e-4 of the peak it was 1 %), so 1e-3. The centres never leave [0, L) along x and
    // y, and some rods lie across a periodic face (a bed of 30 rods 3 mm long over 10 mm cannot avoid it).
    let kind = ParticleKind {
        rod: ROD,
        model: RodModel::Rigid,
        placement: Placement::Random { count: 30, min: Vec3::new(0.0, 0.0, 0.001), max: Vec3::new(0.01, 0.01, 0.012) },
        velocity: Vec3::zeros(),
        bond_strength: None,
    };
    let g = Vec3::new(0.0, 0.0, -9.81);
    let mut bed = scene(vec![kind], vec![plane(Vec3::zeros(), Vec3::z())], g, 0.6);
    bed.boundaries =
        Boundaries::Axes { x: AxisBoundary::Periodic(0.01), y: AxisBoundary::Periodic(0.01), z: AxisBoundary::Open };
    bed.stop_when_at_rest = Some(1e-6);
    let layer =
        |z0: f64| Measurement::PackingFraction { min: Vec3::new(0.0, 0.0, z0), max: Vec3::new(0.01, 0.01, z0 + 0.001) };
    bed.measurements = vec![layer(0.0), layer(0.001)];
    let mut across = 0;
    let result = run_general(&bed, Path::new("."), &hertz_mindlin, &PotyondyCundall, f64::INFINITY, &mut |s, _, _| {
        for (k, x) in s.position.iter().enumerate() {
            assert!((0.0..0.01).contains(&x.x) && (0.0..0.01).contains(&x.y), "sphere {k} at {x:?}");
        }
        // Neighbours of one rod more than half the box apart straddle a periodic face.
        across = (0..s.len() - 1)
            .filter(|&k| s.body[k] == s.body[k + 1] && (s.position[k] - s.position[k + 1]).xy().norm() > 0.005)
            .count();
    })
    .unwrap();
    assert!(result.at_rest, "not at rest after {} s", result.samples.last().unwrap().time);
    let weight = 90.0 * 2500.0 * std::f64::consts::PI / 6.0 * 1e-9 * g;
    let on_base = result.samples.last().unwrap().wall_forces[0];
    assert!((on_base - weight).norm() < 1e-3 * weight.norm(), "the base carries {on_base:?}, weight {weight:?}");
    assert!(across > 0, "no rod lies across a periodic face");
    // Two measurements of a kind report under names of their own.
    let names: Vec<&str> = result.measured.iter().map(|(name, _)| name.as_str()).collect();
    assert_eq!(names, ["packing fraction", "packing fraction 2"]);
    // Walls the periodic images would not leave alone are refused at the wall: a side plane, a box that
    // does not cover the periodic axes, a base box sliding along x; a base box covering them may stand.
    let with = |walls: Vec<WallSpec>| GeneralScene { walls, ..bed.clone() };
    let side = with(vec![plane(Vec3::zeros(), Vec3::z()), plane(Vec3::zeros(), Vec3::x())]).validate().unwrap_err();
    assert_eq!(side.field(), "walls.1.shape", "{side}");
    let slab = |half: f64, motion| WallSpec {
        shape: WallShapeSpec::Cuboid {
            centre: Vec3::new(0.005, 0.005, -0.001),
            half_extents: Vec3::new(half, half, 0.001),
        },
        motion,
        material: None,
    };
    let short = with(vec![slab(0.004, WallMotion::Fixed)]).validate().unwrap_err();
    assert_eq!(short.field(), "walls.0.shape", "{short}");
    let sliding = WallMotion::Translating { velocity: Vec3::new(0.1, 0.0, 0.0) };
    let moving = with(vec![slab(0.006, sliding)]).validate().unwrap_err();
    assert_eq!(moving.field(), "walls.0.motion", "{moving}");
    with(vec![slab(0.006, WallMotion::Fixed)]).validate().unwrap();
    let base_sliding = WallSpec { motion: sliding, ..plane(Vec3::zeros(), Vec3::z()) };
    with(vec![base_sliding]).validate().unwrap();
}

#[test]
fn the_stress_of_two_spheres_meeting_across_a_periodic_face_is_hertz_s() {
    // Two spheres of a periodic box approach each other across its x face at 1 m/s each, frictionless and
    // undamped Hertz. At every sample the measured stress must be the closed form of that state:
    // kinetic P_xx = sum m v_x^2 / V, collisional P_xx = r F / V with r the centres' distance across the
    // face and F = 4/3 E* sqrt(R*) delta^(3/2), delta = d - r; every off-diagonal part zero. The measurement
    // and the check read the same state, so they agree to round-off (1e-9 relative).
    let length = 0.01;
    let one = |x: f64, v: f64| ParticleKind {
        rod: RodGeometry { spheres: 1, sphere_diameter: 1e-3, density: 2500.0 },
        model: RodModel::Rigid,
        placement: Placement::Lattice {
            origin: Vec3::new(x, 0.005, 0.005),
            spacing: Vec3::repeat(1.0),
            counts: (1, 1, 1),
            axis: Vec3::x(),
        },
        velocity: Vec3::new(v, 0.0, 0.0),
        bond_strength: None,
    };
    let mut pair = scene(vec![one(0.001, -1.0), one(0.009, 1.0)], Vec::new(), Vec3::zeros(), 8e-4);
    pair.contact = ContactMaterial::new(1e7, 0.3, 0.0, 0.0).unwrap();
    pair.boundaries = Boundaries::Axes {
        x: AxisBoundary::Periodic(length),
        y: AxisBoundary::Periodic(length),
        z: AxisBoundary::Periodic(length),
    };
    pair.sample_interval = 1e-5;
    pair.measurements = vec![Measurement::Stress { from_time: 0.0 }];
    let mut states = Vec::new();
    let result = run_general(&pair, Path::new("."), &hertz_mindlin, &PotyondyCundall, f64::INFINITY, &mut |s, _, _| {
        states.push((s.position.clone(), s.velocity.clone(), s.mass.clone()));
    })
    .unwrap();
    let column = |name: &str| dem_scene::measure::STRESS_COLUMNS.iter().position(|c| *c == name).unwrap();
    let volume = length.powi(3);
    let e_star = 1e7 / (2.0 * (1.0 - 0.09));
    let (diameter, r_star) = (1e-3, 0.25e-3_f64);
    let mut in_contact = 0;
    for (sample, (x, v, m)) in result.samples.iter().zip(&states) {
        let kinetic: f64 = v.iter().zip(m).map(|(v, m)| m * v.x * v.x).sum::<f64>() / volume;
        let gap = x[1].x - x[0].x;
        let distance = (gap - length * (gap / length).round()).abs();
        let overlap = (diameter - distance).max(0.0);
        let collisional = distance * 4.0 / 3.0 * e_star * r_star.sqrt() * overlap.powf(1.5) / volume;
        in_contact += usize::from(overlap > 0.0);
        let measured = |name| sample.measurements[column(name)];
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (a.abs() + b.abs()) + 1e-12;
        assert!(
            close(measured("pressure kinetic (Pa)"), kinetic / 3.0),
            "{} vs {}",
            measured("pressure kinetic (Pa)"),
            kinetic / 3.0
        );
        assert!(
            close(measured("P_xx collisional (Pa)"), collisional),
            "t = {}: {} vs {collisional}",
            sample.time,
            measured("P_xx collisional (Pa)")
        );
        assert!(close(measured("P_xx (Pa)"), kinetic + collisional));
        for name in ["P_yy (Pa)", "P_zz (Pa)", "shear stress (Pa)"] {
            assert!(measured(name).abs() < 1e-9 * (kinetic + collisional), "{name} = {}", measured(name));
        }
    }
    // The pair meets at 0.5 ms for ~0.1 ms: several samples fall inside the contact.
    assert!(in_contact >= 5, "{in_contact} samples in contact");
    assert_eq!(result.measured.len(), dem_scene::measure::STRESS_COLUMNS.len());
    // A stress needs a volume: a box open on any axis is refused.
    let open = GeneralScene {
        boundaries: Boundaries::Axes {
            x: AxisBoundary::Periodic(length),
            y: AxisBoundary::Open,
            z: AxisBoundary::Periodic(length),
        },
        ..pair
    };
    assert_eq!(open.validate().unwrap_err().field(), "measurements.0.Stress");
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
