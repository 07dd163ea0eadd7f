//! A rigid clump alone: the free-rotor splitting keeps its energy and angular momentum.

use crate::support::{DENSITY, RADIUS, contact_material, relative, simulation, single_threaded};
use dem_contact::frictionless_hertz;
use dem_core::{Bodies, BodyKind, Spheres, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::{Bonds, World};

/// An asymmetric clump (an L in the xy plane with one sphere out of it: three distinct principal moments)
/// spinning rigidly with angular velocity `w` about its centre of mass.
fn spinning_clump(w: Vec3) -> World<OpenSpace> {
    let cells = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 1.0]];
    let (mut spheres, mut bodies) = (Spheres::with_capacity(cells.len()), Bodies::default());
    let body = bodies.push(cells.len(), BodyKind::Rigid);
    for c in cells {
        spheres.push(Vec3::from(c) * (2.0 * RADIUS), RADIUS, DENSITY, body);
    }
    let world = World::new(spheres, bodies, OpenSpace);
    let centre = world.body_centre(0);
    let mut world = world;
    for k in 0..world.spheres.len() {
        let r = world.spheres.position[k] - centre;
        world.spheres.velocity[k] = w.cross(&r);
        world.spheres.angular_velocity[k] = w;
    }
    world
}

/// Runs the clump of [`spinning_clump`] for `steps` steps of `angle` rad each; returns the largest relative
/// deviations of its kinetic energy and angular momentum, and how far `w` turned from its start.
fn free_rotation(angle: f64, steps: u64) -> (f64, f64, f64) {
    // A generic axis: not near any principal axis, so the body tumbles (L fixed, w wandering).
    let w = Vec3::new(1.0, 2.0, 3.0).normalize() * 100.0;
    let world = spinning_clump(w);
    let mut sim = simulation(world, frictionless_hertz(&contact_material(0.0)), Bonds::new(), angle / w.norm());
    let clump = &sim.clumps.list[0];
    let (energy_0, momentum_0) = (clump.kinetic_energy(), clump.angular_momentum);
    let ledger_0 = sim.energy().kinetic();
    assert!(relative(ledger_0, energy_0) < 1e-12, "the spheres are placed on the clump: {ledger_0} vs {energy_0}");
    let (mut worst_energy, mut worst_momentum, mut w_turn) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..steps / 100 {
        sim.run(100).unwrap();
        let clump = &sim.clumps.list[0];
        worst_energy = worst_energy.max(relative(clump.kinetic_energy(), energy_0));
        worst_energy = worst_energy.max(relative(sim.energy().kinetic(), energy_0));
        worst_momentum = worst_momentum.max((clump.angular_momentum - momentum_0).norm() / momentum_0.norm());
        w_turn = w_turn.max(clump.angular_velocity().angle(&w));
    }
    (worst_energy, worst_momentum, w_turn)
}

#[test]
fn torque_free_asymmetric_clump_keeps_kinetic_energy_and_angular_momentum() {
    let (energy, momentum, w_turn) = single_threaded(|| free_rotation(0.005, 100_000));
    let (energy_coarse, _, _) = single_threaded(|| free_rotation(0.01, 20_000));
    println!(
        "|dE|/E {energy:.3e} (double step, fifth of the steps: {energy_coarse:.3e}), |dL|/|L| {momentum:.3e}, w turned {w_turn:.3} rad"
    );
    // The splitting's energy error is bounded (symplectic, no drift over 1e5 steps) and second order,
    // about (w dt)^2 / 100 for this body (principal moments 4.5, 8.0, 10.4 e-12 kg m²): measured 2.6e-7 at
    // 0.005 rad per step, 1.04e-6 at 0.01, 4.2e-6 at 0.02. At 0.005 rad per step the brief's 1e-6 holds with
    // a margin of four; doubling the step must raise the error by about four (3.5 allows for where the
    // extremes fall).
    assert!(energy < 1e-6, "kinetic energy drifted by {energy:e}");
    assert!(energy_coarse / energy > 3.5, "energy error is not second order: {energy_coarse:e} vs {energy:e}");
    // Each sub-rotation keeps |L| exactly and the world-frame L is only re-expressed: round-off only.
    assert!(momentum < 1e-10, "angular momentum drifted by {momentum:e}");
    // The motion is not trivial: w tumbles away from its start (else the test proves little).
    assert!(w_turn > 0.1, "w turned by only {w_turn} rad");
}

/// A rigid body of one sphere is a sphere: it is integrated as one, not as a clump, and moves exactly as the
/// same sphere in a flexible body does.
#[test]
fn a_one_sphere_rigid_body_moves_as_a_sphere() {
    let run = |kind| {
        let (mut spheres, mut bodies) = (Spheres::with_capacity(2), Bodies::default());
        for (k, x) in [0.0, 1.9 * RADIUS].into_iter().enumerate() {
            let body = bodies.push(1, kind);
            spheres.push(Vec3::new(x, 0.1 * RADIUS * k as f64, 0.0), RADIUS, DENSITY, body);
        }
        spheres.velocity[0] = Vec3::new(0.3, 0.0, 0.01);
        spheres.angular_velocity[1] = Vec3::new(0.0, 0.0, 40.0);
        let world = World::new(spheres, bodies, OpenSpace);
        let mut sim = simulation(world, frictionless_hertz(&contact_material(0.0)), Bonds::new(), 1e-7);
        sim.run(2000).unwrap();
        (sim.clumps.list.len(), sim.world.spheres.position.clone(), sim.world.spheres.velocity.clone())
    };
    let (clumps, rigid_x, rigid_v) = run(BodyKind::Rigid);
    let (_, flexible_x, flexible_v) = run(BodyKind::Flexible);
    assert_eq!(clumps, 0);
    assert_eq!((rigid_x, rigid_v), (flexible_x, flexible_v));
}
