//! Body forces and the Lees–Edwards boundary, one sphere at a time.

use crate::support::{DENSITY, RADIUS, contact_material, simulation, single_threaded};
use dem_contact::frictionless_hertz;
use dem_core::{Bodies, BodyKind, Spheres, Vec3};
use dem_geometry::{OpenSpace, ShearedBox, Space};
use dem_integrate::{Bonds, World};

fn one_sphere<S: Space>(position: Vec3, velocity: Vec3, space: S) -> World<S> {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(1), Bodies::default());
    let body = bodies.push(1, BodyKind::Flexible);
    let s = spheres.push(position, RADIUS, DENSITY, body);
    spheres.velocity[s] = velocity;
    World::new(spheres, bodies, space)
}

#[test]
fn free_fall_follows_half_g_t_squared_to_round_off() {
    let g = Vec3::new(0.0, -9.81, 0.0);
    let mut world = one_sphere(Vec3::zeros(), Vec3::zeros(), OpenSpace);
    world.gravity = Some(g);
    let dt = 1e-5;
    let mut sim = simulation(world, frictionless_hertz(&contact_material(0.0)), Bonds::new(), dt);
    for n in 1..=2000u32 {
        single_threaded(|| sim.step()).unwrap();
        let t = f64::from(n) * dt;
        let (x, v) = (sim.world.spheres.position[0], sim.world.spheres.velocity[0]);
        // Velocity Verlet is exact for a constant force: only round-off of n additions, ~n eps relative.
        assert!((x - 0.5 * g * t * t).norm() <= 1e-12 * (0.5 * g.norm() * t * t), "step {n}: x = {x:?}");
        assert!((v - g * t).norm() <= 1e-12 * g.norm() * t, "step {n}: v = {v:?}");
    }
}

#[test]
fn sphere_crossing_the_top_of_a_sheared_box_keeps_its_velocity_relative_to_the_mean_flow() {
    let edge = 1e-2;
    let jump = 1.0;
    let mut space = ShearedBox::new(Vec3::new(edge, edge, edge)).unwrap();
    space.set_shift(3e-3);
    space.set_jump_velocity(jump);
    // Mean flow u(y) = U (y / L_y - 1/2): its jump across the box is U, as the images'.
    let mean_flow = |y: f64| jump * (y / edge - 0.5);
    let rising = 0.5;
    let start = Vec3::new(5e-3, edge - 1e-4, 5e-3);
    let peculiar = 0.1;
    let world = one_sphere(start, Vec3::new(mean_flow(start.y) + peculiar, rising, 0.0), space);
    let dt = 1e-5;
    let mut sim = simulation(world, frictionless_hertz(&contact_material(0.0)), Bonds::new(), dt);
    let mut crossed = false;
    for _ in 0..100 {
        let (x_0, v_0) = (sim.world.spheres.position[0], sim.world.spheres.velocity[0]);
        single_threaded(|| sim.step()).unwrap();
        let (x_1, v_1) = (sim.world.spheres.position[0], sim.world.spheres.velocity[0]);
        if x_1.y < x_0.y {
            crossed = true;
            // Through the top: v_x -= U, x -= s (the shift), y -= L_y.
            assert!((v_1.x - (v_0.x - jump)).abs() < 1e-15, "v_x {} -> {}", v_0.x, v_1.x);
            let expected_x = x_0.x + v_0.x * dt - 3e-3;
            assert!((x_1.x - expected_x.rem_euclid(edge)).abs() < 1e-15, "x {} -> {}", x_0.x, x_1.x);
        }
        // Relative to the local mean flow the sphere keeps moving as before; over a step that flow changes
        // by U v_y dt / L_y as the sphere rises (1e-15: round-off of quantities ~1).
        let relative_0 = v_0.x - mean_flow(x_0.y);
        let relative_1 = v_1.x - mean_flow(x_1.y);
        let drift = jump * rising * dt / edge;
        assert!((relative_1 - (relative_0 - drift)).abs() < 1e-12, "relative {relative_0} -> {relative_1}");
    }
    assert!(crossed, "the sphere never crossed the top");
}
