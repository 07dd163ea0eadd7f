//! A sphere resting on a wall under gravity: the Hertz static overlap, and a mesh floor that is the plane.

use crate::support::{RADIUS, contact_material, one_sphere, simulation, single_threaded};
use approx::assert_relative_eq;
use dem_contact::{ContactGeometry, frictionless_hertz};
use dem_core::Vec3;
use dem_geometry::{OpenSpace, TriangleMesh, Wall, WallPose};
use dem_integrate::{Bonds, Guard, WallSet};

const G: f64 = 9.81;

/// A sphere released at rest just touching `floor` (the plane z = 0 or a mesh of it), damping ratio 0.3,
/// run for `steps` of `dt`.
fn settle(floor: Wall, steps: u64, dt: f64) -> (Vec3, f64, f64, f64) {
    let mut world = one_sphere(Vec3::new(1e-4, -2e-4, RADIUS), Vec3::zeros(), OpenSpace);
    world.gravity = Some(Vec3::new(0.0, 0.0, -G));
    let law = frictionless_hertz(&contact_material(0.3));
    let mut sim = simulation(world, law, Bonds::new(), dt)
        .with_walls(WallSet::new().with(floor, law))
        .with_guard(Guard::driven());
    single_threaded(|| sim.run(steps)).unwrap();
    let (_, load) = sim.walls().next().unwrap();
    (sim.world.spheres.position[0], load.force.z, sim.energy().contact_elastic, sim.world.spheres.mass[0])
}

#[test]
fn a_sphere_resting_on_a_plane_sinks_to_the_hertz_static_overlap() {
    let material = contact_material(0.3);
    let effective_modulus = material.effective_modulus(&material);
    let mass = crate::support::one_sphere(Vec3::zeros(), Vec3::zeros(), OpenSpace).spheres.mass[0];
    // delta = (m g / (4/3 E* sqrt(R)))^(2/3), R the sphere's radius on a flat wall.
    let overlap = (mass * G / (4.0 / 3.0 * effective_modulus * RADIUS.sqrt())).powf(2.0 / 3.0);
    // omega^2 = K/m = 3/2 g/delta; 100 steps per period, 60 periods: the damped oscillation (zeta = 0.3)
    // decays by exp(-0.3 2 pi 60) = 1e-49, so only rounding is left.
    let period = 2.0 * std::f64::consts::PI / (1.5 * G / overlap).sqrt();
    let (position, wall_force, elastic, m) =
        settle(Wall::plane(Vec3::zeros(), Vec3::z()).unwrap(), 6000, period / 100.0);
    // Equilibrium F(delta) = m g holds exactly at rest: rounding of the height (5e-4 m, ulp 1e-19 m) is
    // 3e-12 of delta.
    assert_relative_eq!(RADIUS - position.z, overlap, max_relative = 1e-10);
    // The wall carries the sphere's weight (Newton's third law), and stores U = 2/5 F delta.
    assert_relative_eq!(wall_force, -m * G, max_relative = 1e-10);
    assert_relative_eq!(elastic, 0.4 * m * G * overlap, max_relative = 1e-9);
    // No tangential load: the sphere does not drift sideways at all.
    assert_eq!((position.x, position.y), (1e-4, -2e-4));
}

#[test]
fn a_sphere_on_a_square_of_two_triangles_feels_the_plane() {
    let square = TriangleMesh::read(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../dem-geometry/tests/data/square.obj"),
    )
    .unwrap();
    let mesh = Wall::mesh(&square, WallPose::at(Vec3::zeros())).unwrap();
    let plane = Wall::plane(Vec3::zeros(), Vec3::z()).unwrap();
    let (on_mesh, mesh_force, _, _) = settle(mesh, 1500, 2e-6);
    let (on_plane, plane_force, _, _) = settle(plane, 1500, 2e-6);
    // The two queries agree to rounding of the height (ulp 1e-19 m), and so do the forces.
    assert!((on_mesh - on_plane).norm() < 1e-17, "{on_mesh:?} against {on_plane:?}");
    assert_relative_eq!(mesh_force, plane_force, max_relative = 1e-9);
}

#[test]
fn the_wall_contact_geometry_is_that_of_a_sphere_of_infinite_radius_and_mass() {
    // A wall is the limit of a sphere of infinite radius and mass (R* = r R/(r + R) -> r, m* -> m): a
    // sphere of radius R = 1e3 m just under the floor, given m* = m, has R* = r (1 - 5e-7), and its
    // overlap, a difference of lengths of 1e3 m (ulp 1.1e-13 m), is off by 1.1e-7 of delta = 1e-6 m.
    // F ~ sqrt(R*) delta^(3/2) (and the dashpot ~ R*^(1/4) delta^(1/4)): they agree to 2.5e-7 + 1.7e-7.
    let law = frictionless_hertz(&contact_material(0.3));
    let world = one_sphere(Vec3::new(0.0, 0.0, RADIUS - 1e-6), Vec3::new(0.2, 0.0, -0.5), OpenSpace);
    let mut sim = simulation(world, law, Bonds::new(), 1e-7)
        .with_walls(WallSet::new().with(Wall::plane(Vec3::zeros(), Vec3::z()).unwrap(), law));
    sim.prepare().unwrap();
    let wall_force = sim.world.spheres.force[0];
    let s = &sim.world.spheres;
    let big = 1e3;
    let d = s.position[0] - Vec3::new(0.0, 0.0, -big);
    let zero = Vec3::zeros();
    let geometry = ContactGeometry::new(d, RADIUS, big, s.mass[0], s.velocity[0], zero, zero, zero, 1e-7).unwrap();
    let sphere_force = dem_contact::ContactLaw::evaluate(&law, &geometry, &mut ());
    assert_relative_eq!(wall_force, sphere_force.force, max_relative = 5e-7);
}

#[test]
fn a_rigid_rod_lying_on_a_floor_rests_on_it_with_its_whole_weight() {
    // A rigid rod of 6 spheres along x, released just touching the floor: a clump receives its spheres'
    // wall loads like any other.
    let mut world = crate::support::rod_world(6, dem_core::BodyKind::Rigid, OpenSpace);
    for x in &mut world.spheres.position {
        x.z = RADIUS;
    }
    world.gravity = Some(Vec3::new(0.0, 0.0, -G));
    let weight = world.spheres.mass.iter().sum::<f64>() * G;
    let law = frictionless_hertz(&contact_material(0.3));
    let floor = Wall::plane(Vec3::zeros(), Vec3::z()).unwrap();
    let mut sim = simulation(world, law, Bonds::new(), 1e-6)
        .with_walls(WallSet::new().with(floor, law))
        .with_guard(Guard::driven());
    single_threaded(|| sim.run(20_000)).unwrap();
    let (_, load) = sim.walls().next().unwrap();
    assert_eq!(load.touching, 6);
    // Damped to rest (zeta = 0.3 over ~60 contact periods): the floor carries the weight to rounding,
    // each sphere a sixth of it (a rod lying level has no reason to tip).
    assert_relative_eq!(load.force.z, -weight, max_relative = 1e-9);
    let heights: Vec<f64> = sim.world.spheres.position.iter().map(|x| x.z).collect();
    let spread = heights.iter().fold(0.0_f64, |most, z| most.max((z - heights[0]).abs()));
    assert!(spread < 1e-15, "the rod tilts: {heights:?}");
}
