//! The fields a snapshot shows ([`dem_integrate::Fields`]) against what they mean: contact counts, the bond
//! force on the line against the force the step put on the spheres, and the Love–Weber stress of two pressed
//! spheres in closed form.

use crate::support::{RADIUS, bond_material, chain, contact_material, push_rod, rod_world, simulation};
use dem_contact::frictionless_hertz;
use dem_core::{Bodies, BodyKind, Spheres, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::{Bonds, Sample, World};

/// Two single-sphere bodies on the x axis pressed by `overlap`, after one force evaluation.
fn pressed_pair(overlap: f64) -> impl Sample {
    let (mut spheres, mut bodies) = (Spheres::default(), Bodies::default());
    let half = RADIUS - 0.5 * overlap;
    push_rod(&mut spheres, &mut bodies, 1, Vec3::new(-half, 0.0, 0.0), Vec3::x(), Vec3::zeros(), BodyKind::Flexible);
    push_rod(&mut spheres, &mut bodies, 1, Vec3::new(half, 0.0, 0.0), Vec3::x(), Vec3::zeros(), BodyKind::Flexible);
    let world = World::new(spheres, bodies, OpenSpace);
    let bonds = chain(&world, &bond_material(1e8, 0.0));
    let mut sim = simulation(world, frictionless_hertz(&contact_material(0.0)), bonds, 1e-9);
    sim.prepare().unwrap();
    sim
}

#[test]
fn two_pressed_spheres_have_one_contact_each_and_the_love_weber_stress() {
    let overlap = 1e-3 * RADIUS;
    let sim = pressed_pair(overlap);
    let fields = sim.fields();
    assert_eq!(fields.contacts, vec![1, 1]);
    assert!(fields.bond_force.is_empty() && fields.bond_tension.is_empty());
    // Hertz between equal spheres: F = (4/3) E* sqrt(R* delta) delta, R* = r/2, E* = E / (2 (1 - nu^2)).
    let modulus = 1e8 / (2.0 * (1.0 - 0.3 * 0.3));
    let force = 4.0 / 3.0 * modulus * (0.5 * RADIUS * overlap).sqrt() * overlap;
    // P_xx = (r - delta/2) F / V on each, compressive positive; every other component zero. The contact
    // point and the force are computed in another order than here: agreement to a few ulps of P_xx.
    let volume = 4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3);
    let expected = (RADIUS - 0.5 * overlap) * force / volume;
    for stress in &fields.body_stress {
        assert!((stress[(0, 0)] - expected).abs() <= 1e-12 * expected, "{stress} against {expected}");
        for (r, c) in [(0, 1), (0, 2), (1, 0), (1, 1), (1, 2), (2, 0), (2, 1), (2, 2)] {
            assert!(stress[(r, c)].abs() <= 1e-12 * expected, "P[{r}{c}] = {}", stress[(r, c)]);
        }
    }
    // Apart, nothing touches and nothing is stressed.
    let apart = pressed_pair(-1e-3 * RADIUS).fields();
    assert_eq!(apart.contacts, vec![0, 0]);
    assert!(apart.body_stress.iter().all(|s| s.iter().all(|&x| x == 0.0)));
}

#[test]
fn a_bonds_line_force_is_the_force_the_step_put_on_its_spheres() {
    for stretch in [1e-3, -1e-3] {
        // One undamped bond (its dampers would see the velocities the second kick changed), no contact.
        let world = rod_world(2, BodyKind::Flexible, OpenSpace);
        let bonds: Bonds<_> = chain(&world, &bond_material(1e8, 0.0));
        let mut sim = simulation(world, frictionless_hertz(&contact_material(0.0)), bonds, 1e-8);
        sim.world.spheres.position[1].x += stretch * RADIUS;
        sim.prepare().unwrap();
        sim.run(3).unwrap();
        let fields = sim.fields();
        assert_eq!(sim.bond_pairs().as_ref(), &[(0, 1)]);
        assert_eq!(fields.contacts, vec![0, 0], "bonded neighbours are not contacts");
        let on_first = sim.world.spheres.force[0];
        // The same law on the same positions with the same stored loads: the same bits.
        assert_eq!(fields.bond_force[0], on_first);
        // Stretched, the bond pulls its first sphere toward +x (tension > 0); compressed, it pushes.
        assert_eq!(fields.bond_tension[0].signum(), stretch.signum(), "{fields:?}");
        assert!((fields.bond_tension[0] - on_first.x).abs() <= 1e-12 * on_first.x.abs());
        // A bond is internal: the rod's mean stress from its contacts is zero.
        assert!(fields.body_stress[0].iter().all(|&x| x == 0.0));
    }
}
