//! Bit-for-bit the same result for any number of threads.

use crate::support::{Random, advice, bond_material, chain, contact_material, shake, simulation};
use dem_contact::frictionless_hertz;
use dem_core::{Bodies, BodyKind, Spheres, Vec3};
use dem_geometry::PeriodicBox;
use dem_integrate::World;

/// 20 flexible 6-sphere rods along x in a 4 x 5 array 0.05 mm apart in a periodic box, shaken at 1 m/s
/// (so that they collide within tens of steps), run for 300 steps; returns the final state and the
/// number of steps with touching pairs.
fn run_rods() -> (Vec<Vec3>, Vec<Vec3>, Vec<Vec3>, usize) {
    let pitch = 1.05e-3;
    let (mut spheres, mut bodies) = (Spheres::with_capacity(120), Bodies::default());
    for a in 0..4 {
        for b in 0..5 {
            let centre = Vec3::new(3.5e-3, (a as f64 + 0.5) * pitch, (b as f64 + 0.5) * pitch);
            crate::support::push_rod(
                &mut spheres,
                &mut bodies,
                6,
                centre,
                Vec3::x(),
                Vec3::zeros(),
                BodyKind::Flexible,
            );
        }
    }
    let space = PeriodicBox::new(Vec3::new(7e-3, 4.0 * pitch, 5.0 * pitch)).unwrap();
    let mut world = World::new(spheres, bodies, space);
    shake(&mut world, 1.0, &mut Random::new(3));
    let bonds = chain(&world, &bond_material(1e8, 0.3));
    let material = contact_material(0.1);
    let dt = advice(&world, &bonds, Some(&material), 2.0).recommended;
    let mut sim = simulation(world, frictionless_hertz(&material), bonds, dt);
    let mut touching_steps = 0;
    for _ in 0..300 {
        sim.step().unwrap();
        touching_steps += usize::from(sim.touching().next().is_some());
    }
    let s = sim.world.spheres;
    (s.position, s.velocity, s.angular_velocity, touching_steps)
}

#[test]
fn rods_with_contacts_and_bonds_evolve_bit_identically_on_1_2_and_3_threads() {
    let runs: Vec<_> = [1, 2, 3]
        .into_iter()
        .map(|threads| rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap().install(run_rods))
        .collect();
    // The scene does exercise contacts.
    assert!(runs[0].3 > 100, "only {} steps with contacts", runs[0].3);
    for (k, run) in runs.iter().enumerate().skip(1) {
        // Bit for bit: no tolerance at all.
        assert!(run.0 == runs[0].0, "positions differ on {} threads", k + 1);
        assert!(run.1 == runs[0].1, "velocities differ on {} threads", k + 1);
        assert!(run.2 == runs[0].2, "angular velocities differ on {} threads", k + 1);
    }
}
