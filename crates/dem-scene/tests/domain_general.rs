//! General scenes decomposed over 2 and 3 parts (threads standing in for MPI ranks) give the one-part run's
//! result bit for bit, through the scene loop a user runs (`run_general` with a transport installed, as
//! `mpirun` installs one): every sample (energies, the gravity potential, the work of a moving wall, the force
//! on every wall, the measurements), and every sphere's state at every sample.
//!
//! The scenes hold what a decomposition must carry: walls the spheres of several parts touch at once, with
//! friction (the tangential history of a sphere–wall pair follows its sphere to another part) and one that
//! moves (its work is summed over the parts); gravity; open axes (the cut follows the spheres, which fall and
//! spread); a periodic axis cut into slabs; flexible damped rods beside rigid clumps. Each runs long enough
//! for refreshes (migrations between parts) on the way.

use dem_bond::PotyondyCundall;
use dem_contact::hertz_mindlin;
use dem_core::{BondMaterial, ContactMaterial, Spheres, Vec3};
use dem_geometry::WallMotion;
use dem_integrate::domain::{InProcess, install};
use dem_scene::{
    AxisBoundary, BondLawChoice, Boundaries, GeneralResult, GeneralScene, Measurement, ParticleKind, Placement,
    RodGeometry, RodModel, WallShapeSpec, WallSpec, run_general,
};
use std::path::Path;
use std::rc::Rc;

pub(crate) const ROD: RodGeometry = RodGeometry { spheres: 3, sphere_diameter: 1e-3, density: 2500.0 };

pub(crate) fn plane(point: Vec3, normal: Vec3, motion: WallMotion) -> WallSpec {
    WallSpec { shape: WallShapeSpec::Plane { point, normal }, motion, material: None }
}

pub(crate) fn kind(model: RodModel, count: usize, min: Vec3, max: Vec3) -> ParticleKind {
    ParticleKind {
        rod: ROD,
        model,
        placement: Placement::Random { count, min, max },
        velocity: Vec3::new(0.0, 0.0, -0.5),
        bond_strength: None,
    }
}

pub(crate) fn flexible() -> RodModel {
    RodModel::Flexible(BondMaterial::new(5e7, 0.3, 0.5).unwrap())
}

fn scene(particles: Vec<ParticleKind>, walls: Vec<WallSpec>, boundaries: Boundaries, duration: f64) -> GeneralScene {
    GeneralScene {
        particles,
        contact: ContactMaterial::new(1e8, 0.3, 0.5, 0.3).unwrap(),
        contact_law: None,
        bond_law: BondLawChoice::PotyondyCundall,
        boundaries,
        walls,
        gravity: Vec3::new(0.0, 0.0, -9.81),
        seed: 5,
        time_step: Default::default(),
        allow_unstable_time_step: false,
        impact_speed: None,
        duration,
        sample_interval: 2e-4,
        stop_when_at_rest: None,
        // Summed part by part at every sample (the angle in two gathers: the mean, then the moment about it).
        measurements: vec![
            Measurement::PackingFraction { min: Vec3::new(-0.004, -0.004, 0.0), max: Vec3::new(0.004, 0.004, 0.004) },
            Measurement::AngleOfRepose { axis: Vec3::new(0.0, 1.0, 0.0), from_time: 0.0 },
        ],
        max_estimated_hours: 24.0,
        replicas: 1,
    }
}

/// The result as text (`{:?}` of an `f64` tells every bit of a finite value apart) and every sphere's
/// position, velocity and spin at every sample, as bits.
fn run(scene: &GeneralScene) -> (String, Vec<u64>, GeneralResult) {
    let mut states = Vec::new();
    let mut observe = |s: &Spheres, _: &dyn dem_integrate::Sample, _: f64| {
        for k in 0..s.len() {
            let vectors = [s.position[k], s.velocity[k], s.angular_velocity[k]];
            states.extend(vectors.iter().flat_map(|v| v.iter().map(|c| c.to_bits())));
        }
    };
    let result =
        run_general(scene, Path::new("."), &hertz_mindlin, &PotyondyCundall, f64::INFINITY, &mut observe).unwrap();
    (format!("{result:?}"), states, result)
}

fn on_parts(scene: &GeneralScene, parts: usize) -> Vec<(String, Vec<u64>, GeneralResult)> {
    std::thread::scope(|scope| {
        let handles: Vec<_> = InProcess::parts(parts)
            .into_iter()
            .map(|transport| {
                scope.spawn(move || {
                    install(Rc::new(transport));
                    run(scene)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

fn compare(scene: &GeneralScene, what: &str) {
    compare_on(scene, what, &[2, 3]);
}

/// [`compare`] on each count of `parts`.
fn compare_on(scene: &GeneralScene, what: &str, part_counts: &[usize]) {
    let one = run(scene);
    // The scene must exercise what the comparison is about: every wall pushed on at a fifth of the samples
    // at least (the sums at the samples are what is compared; the rods reach some walls late).
    let samples = &one.2.samples;
    for wall in 0..scene.walls.len() {
        let pushed = samples.iter().filter(|s| s.wall_forces[wall].norm() > 0.0).count();
        assert!(5 * pushed >= samples.len(), "{what}: wall {wall} pushed on at {pushed} of {} samples", samples.len());
    }
    let moving = scene.walls.iter().any(|w| w.motion != WallMotion::Fixed);
    assert_eq!(samples.last().unwrap().wall_work != 0.0, moving, "{what}: the walls' work");
    for &parts in part_counts {
        for (rank, many) in on_parts(scene, parts).iter().enumerate() {
            assert!(many.1 == one.1, "{what}, {parts} parts, rank {rank}: a sphere's state differs at a sample");
            assert!(many.0 == one.0, "{what}, {parts} parts, rank {rank}: the result differs:\n{}\n{}", many.0, one.0);
        }
    }
}

#[test]
fn rods_poured_on_a_moving_frictional_floor_between_walls_match_one_part_bit_for_bit() {
    // Open on every axis: 20 rigid and 20 flexible rods fall onto a floor sliding at 5 cm/s (its friction
    // drags the bed, and it does work on it) while the two side walls close in on them at 20 cm/s each,
    // pistons; the longest extent (z, 13 mm, the height the rods start over, against the walls'
    // 8 mm) is cut, and cut again as they fall. Eight parts start as a grid of 4 x 2 across z and x (less
    // boundary than eight slabs), planned afresh at each refresh as the rods fall and the walls close in:
    // 4 x 2 across z and y, then across y and z (seen in this test's run).
    let (min, max) = (Vec3::new(0.0, 0.0, 0.0006), Vec3::new(0.008, 0.008, 0.014));
    let walls = vec![
        plane(Vec3::zeros(), Vec3::z(), WallMotion::Translating { velocity: Vec3::new(0.05, 0.0, 0.0) }),
        plane(Vec3::zeros(), Vec3::x(), WallMotion::Translating { velocity: Vec3::new(0.2, 0.0, 0.0) }),
        plane(Vec3::new(0.008, 0.0, 0.0), -Vec3::x(), WallMotion::Translating { velocity: Vec3::new(-0.2, 0.0, 0.0) }),
    ];
    let particles = vec![kind(RodModel::Rigid, 20, min, max), kind(flexible(), 20, min, max)];
    let pour = scene(particles, walls, Boundaries::Open, 0.01);
    compare_on(&pour, "poured mixture", &[2, 3, 8]);
}

#[test]
fn a_bed_on_a_floor_cut_across_its_periodic_axis_matches_one_part_bit_for_bit() {
    // Periodic along x (24 mm, the longest edge, so the cut runs across it and through its faces), open z
    // above a frictional floor: flexible rods settle into a bed whose contacts, and those with the floor,
    // cross the slabs' faces and the periodic one.
    let boundaries =
        Boundaries::Axes { x: AxisBoundary::Periodic(0.024), y: AxisBoundary::Periodic(0.006), z: AxisBoundary::Open };
    let (min, max) = (Vec3::new(0.0, 0.0, 0.0006), Vec3::new(0.024, 0.006, 0.006));
    let floor = vec![plane(Vec3::zeros(), Vec3::z(), WallMotion::Fixed)];
    let bed = scene(vec![kind(flexible(), 40, min, max)], floor, boundaries, 0.01);
    compare(&bed, "periodic bed");
}
