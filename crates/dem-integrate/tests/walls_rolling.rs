//! Rolling on walls: small oscillations of a sphere rolling at the bottom of a fixed cylinder, and the
//! rolling acceleration down an inclined plane.

use crate::support::{RADIUS, one_sphere, simulation, single_threaded};
use approx::assert_relative_eq;
use dem_contact::hertz_mindlin;
use dem_core::{ContactMaterial, Vec3};
use dem_geometry::{OpenSpace, Wall};
use dem_integrate::{Bonds, Guard, WallSet};

const G: f64 = 9.81;

/// E = 1e8 Pa, nu = 0.3, friction 0.8, damping ratio 0.3.
fn rough() -> ContactMaterial {
    ContactMaterial::new(1e8, 0.3, 0.8, 0.3).unwrap()
}

#[test]
fn a_sphere_rolling_in_a_cylinder_oscillates_with_the_period_of_rolling() {
    let drum_radius = 1e-2;
    let reach = drum_radius - RADIUS;
    let amplitude: f64 = 0.05;
    // Released at rest at angle theta_0 from the bottom of a drum about z, gravity along -y.
    let centre = Vec3::new(amplitude.sin(), -amplitude.cos(), 0.0) * reach;
    let mut world = one_sphere(centre, Vec3::zeros(), OpenSpace);
    world.gravity = Some(Vec3::new(0.0, -G, 0.0));
    let law = hertz_mindlin(&rough());
    let drum = Wall::drum(Vec3::zeros(), Vec3::z(), drum_radius, 5e-3).unwrap();
    let dt = 5e-6;
    let mut sim =
        simulation(world, law, Bonds::new(), dt).with_walls(WallSet::new().with(drum, law)).with_guard(Guard::driven());
    // Upward zero crossings of the angle, linearly interpolated.
    let angle = |x: &Vec3| x.x.atan2(-x.y);
    let mut crossings = Vec::new();
    let mut previous = angle(&centre);
    single_threaded(|| {
        for n in 1..=150_000_u32 {
            sim.step().unwrap();
            let now = angle(&sim.world.spheres.position[0]);
            if previous < 0.0 && now >= 0.0 {
                crossings.push((f64::from(n) - now / (now - previous)) * dt);
            }
            previous = now;
        }
    });
    assert!(crossings.len() >= 3, "{crossings:?}");
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    // Rolling without slip: T = 2 pi sqrt(7 (R - r) / (5 g)), with the finite-amplitude factor
    // 1 + theta_0^2/16 (1.6e-4). Left over: the overlap (4e-8 m of 9.5e-3 m) and the contact's compliance
    // (omega_pendulum / omega_contact)^2 ~ 1e-7, and the interpolated crossings, (omega dt)^2 ~ 2e-8.
    let expected = 2.0 * std::f64::consts::PI * (7.0 * reach / (5.0 * G)).sqrt() * (1.0 + amplitude * amplitude / 16.0);
    assert_relative_eq!(measured, expected, max_relative = 1e-4);
    // A frictionless sphere would slide with 2 pi sqrt((R - r)/g), 15 % shorter: the friction is doing it.
}

#[test]
fn a_sphere_rolls_down_an_incline_at_five_sevenths_of_g_sin_theta() {
    let slope: f64 = 0.3;
    // The plane through the origin with normal (−sin, 0, cos): gravity's component along it is g sin.
    let normal = Vec3::new(-slope.sin(), 0.0, slope.cos());
    let mut world = one_sphere(normal * (RADIUS - 4e-8), Vec3::zeros(), OpenSpace);
    world.gravity = Some(Vec3::new(0.0, 0.0, -G));
    let law = hertz_mindlin(&rough());
    let plane = Wall::plane(Vec3::zeros(), normal).unwrap();
    let dt = 2e-6;
    let mut sim = simulation(world, law, Bonds::new(), dt)
        .with_walls(WallSet::new().with(plane, law))
        .with_guard(Guard::driven());
    let down = -Vec3::new(slope.cos(), 0.0, slope.sin());
    let speed = |sim: &dem_integrate::Simulation<_, _, _>| sim.world.spheres.velocity[0].dot(&down);
    single_threaded(|| sim.run(5_000)).unwrap();
    let (t0, v0) = (sim.world.time, speed(&sim));
    single_threaded(|| sim.run(20_000)).unwrap();
    let acceleration = (speed(&sim) - v0) / (sim.world.time - t0);
    // tan(0.3) = 0.31 < 7/2 mu: it rolls without slipping, a = g sin / (1 + J/(m r'^2)), 5/7 g sin for
    // r' = r. The sphere rolls on its contact point, r' = r - delta/2 from its centre, with delta the
    // Hertz overlap under m g cos: that lowers a by 2.2e-5, which is resolved here. After the contact's
    // start-up (5000 steps, many damped contact periods) the acceleration is uniform, and the sticking
    // spring's residual oscillation is damped far below 1e-6 of g.
    let material = rough();
    let mass = sim.world.spheres.mass[0];
    let overlap =
        (mass * G * slope.cos() / (4.0 / 3.0 * material.effective_modulus(&material) * RADIUS.sqrt())).powf(2.0 / 3.0);
    let lever = RADIUS - 0.5 * overlap;
    let expected = G * slope.sin() / (1.0 + 0.4 * (RADIUS / lever).powi(2));
    assert_relative_eq!(acceleration, expected, max_relative = 1e-6);
    assert!((acceleration / (5.0 / 7.0 * G * slope.sin()) - 1.0).abs() > 1e-5, "the lever arm is resolved");
}
