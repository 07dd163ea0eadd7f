//! A sphere bouncing off a wall with the restitution its law gives: the linear spring–dashpot's closed
//! form for Hooke, and the speed independence of the paper's damping with Hertz.

use crate::support::{RADIUS, contact_material, one_sphere, simulation, single_threaded};
use dem_contact::{ContactModel, Hertz, Hooke, NoTangential, ViscousDamping, linear_restitution};
use dem_core::Vec3;
use dem_geometry::{OpenSpace, Wall};
use dem_integrate::{Bonds, WallSet};

/// The normal restitution of a sphere thrown at `speed` (and 0.3 of it along the wall) onto the plane
/// x = 0 through `law`, with `steps_per_contact` steps of the contact time `contact_time`.
fn restitution<L: dem_contact::ContactLaw + Clone + 'static>(
    law: L,
    speed: f64,
    contact_time: f64,
    steps_per_contact: f64,
) -> f64 {
    let world = one_sphere(Vec3::new(RADIUS + 1e-7, 0.0, 0.0), Vec3::new(-speed, 0.3 * speed, 0.0), OpenSpace);
    let dt = contact_time / steps_per_contact;
    let wall = Wall::plane(Vec3::zeros(), Vec3::x()).unwrap();
    let mut sim = simulation(world, law.clone(), Bonds::new(), dt).with_walls(WallSet::new().with(wall, law));
    let mut touched = false;
    single_threaded(|| {
        for _ in 0..(20.0 * steps_per_contact) as usize {
            sim.step().unwrap();
            let touching = sim.walls().next().unwrap().1.touching > 0;
            touched |= touching;
            if touched && !touching {
                break;
            }
        }
    });
    assert!(touched);
    let v = sim.world.spheres.velocity[0];
    // Frictionless: the tangential velocity is untouched.
    assert_eq!(v.y, 0.3 * speed);
    v.x / speed
}

#[test]
fn a_linear_spring_dashpot_wall_returns_the_closed_form_restitution() {
    let mass = one_sphere(Vec3::zeros(), Vec3::zeros(), OpenSpace).spheres.mass[0];
    let stiffness = 2e3;
    for zeta in [0.1, 0.3] {
        let law = ContactModel {
            normal: Hooke { stiffness },
            damping: ViscousDamping { damping_ratio: zeta },
            tangential: NoTangential,
        };
        // On a wall m* = m, so eta = zeta sqrt(4 m k) is the damping ratio zeta of the sphere's oscillator.
        let omega = (stiffness / mass).sqrt();
        let contact_time = std::f64::consts::PI / (omega * (1.0 - zeta * zeta).sqrt());
        let measured = restitution(law, 1.0, contact_time, 5000.0);
        // The dashpot force jumps by eta v at entry and exit, mid-step: each costs at most eta v dt/m =
        // 2 zeta omega dt v, so |error| <= 4 zeta omega dt = 2.5e-4 (zeta = 0.1), 7.9e-4 (0.3) of v.
        let bound = 4.0 * zeta * omega * contact_time / 5000.0;
        let expected = linear_restitution(zeta);
        assert!((measured - expected).abs() <= bound, "zeta {zeta}: {measured} against {expected} (bound {bound})");
    }
}

#[test]
fn the_papers_damping_gives_a_hertz_wall_bounce_a_restitution_independent_of_speed() {
    let material = contact_material(0.1);
    let law = ContactModel {
        normal: Hertz::between(&material, &material),
        damping: ViscousDamping { damping_ratio: 0.1 },
        tangential: NoTangential,
    };
    let mass = one_sphere(Vec3::zeros(), Vec3::zeros(), OpenSpace).spheres.mass[0];
    let e = material.effective_modulus(&material);
    let [slow, fast] = [0.1, 3.0].map(|speed| {
        let contact_time = dem_contact::hertz_contact_time(mass, RADIUS, e, speed);
        restitution(law, speed, contact_time, 5000.0)
    });
    // With K = 2 E* a the restitution is a function of beta alone (docs/physics.md §2); the two discretisations
    // differ by the step error, O(zeta omega dt) = 1e-4 at 5000 steps per contact.
    assert!((slow - fast).abs() < 2e-4, "{slow} at 0.1 m/s, {fast} at 3 m/s");
    assert!(slow > 0.5 && slow < 0.95, "{slow}");
}
