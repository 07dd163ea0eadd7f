//! Two-rod collision: stiff flexible rods restitute like rigid clumps.

use crate::support::{RADIUS, advice, bond_material, chain, contact_material, simulation, single_threaded};
use dem_contact::frictionless_hertz;
use dem_core::{Bodies, BodyKind, Spheres, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::{Bonds, World};

/// Rod A (axis y) moving at 1 m/s along x onto rod B (axis z) at rest, centres on the x axis, 6 spheres
/// each, contact E = 1e8, nu = 0.3, beta_c = 0.02; `youngs_modulus` `None` makes both rigid clumps.
/// Returns the coefficient of restitution of the centres of mass, measured after separation.
fn restitution(youngs_modulus: Option<f64>) -> f64 {
    let kind = if youngs_modulus.is_some() { BodyKind::Flexible } else { BodyKind::Rigid };
    let (mut spheres, mut bodies) = (Spheres::with_capacity(12), Bodies::default());
    // The four middle spheres touch at x separation sqrt(d^2 - 2 (d/2)^2) = d / sqrt(2).
    let first_touch = 2.0 * RADIUS / 2f64.sqrt();
    crate::support::push_rod(&mut spheres, &mut bodies, 6, Vec3::zeros(), Vec3::y(), Vec3::x(), kind);
    crate::support::push_rod(
        &mut spheres,
        &mut bodies,
        6,
        Vec3::x() * (first_touch + 1e-5),
        Vec3::z(),
        Vec3::zeros(),
        kind,
    );
    let world = World::new(spheres, bodies, OpenSpace);
    let bonds = match youngs_modulus {
        Some(e) => chain(&world, &bond_material(e, 0.0)),
        None => Bonds::new(),
    };
    let material = contact_material(0.02);
    let dt = advice(&world, &bonds, Some(&material), 1.0).recommended;
    let mut sim = simulation(world, frictionless_hertz(&material), bonds, dt);
    let approach = |sim: &dem_integrate::Simulation<_, _, _>| {
        (sim.world.bodies.list[0].velocity(&sim.world.spheres) - sim.world.bodies.list[1].velocity(&sim.world.spheres))
            .x
    };
    let before = approach(&sim);
    // Run well past the contact (~1e-4 s), then require 2e-4 s without any contact.
    let (mut touched, mut apart_for) = (false, 0.0);
    let mut time = 0.0;
    while !(touched && apart_for > 2e-4) {
        sim.step().unwrap();
        time += dt;
        if sim.touching().next().is_some() {
            touched = true;
            apart_for = 0.0;
        } else {
            apart_for += dt;
        }
        assert!(time < 5e-3, "the rods never separated");
    }
    -approach(&sim) / before
}

#[test]
fn flexible_rods_restitute_like_rigid_clumps_as_bonds_stiffen() {
    let rigid = single_threaded(|| restitution(None));
    let flexible: Vec<f64> =
        [1e8, 1e9, 1e10, 1e11].into_iter().map(|e| single_threaded(|| restitution(Some(e)))).collect();
    println!("COR rigid {rigid:.4}; flexible E_b = 1e8..1e11: {flexible:.4?}");
    let gaps: Vec<f64> = flexible.iter().map(|c| (c - rigid).abs()).collect();
    // Monotone convergence over the stiff end of the sweep.
    assert!(gaps[3] < gaps[2] && gaps[2] < gaps[1], "no convergence: gaps {gaps:.4?}");
    // The brief's bound at E_b = 1e11 (1000 x the contact modulus).
    assert!(gaps[3] < 0.01, "COR {} at E_b = 1e11 vs {rigid} rigid", flexible[3]);
}
