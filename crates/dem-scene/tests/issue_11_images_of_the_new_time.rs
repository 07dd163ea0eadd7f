//! Regression (issue 11): a sphere re-entering through the sliding face of a Lees–Edwards cell must be placed
//! by the images of the time the step ends at. The driver used to move the images after the drift, so every
//! re-entering sphere landed `U dt` off its neighbours along x (`U = gamma_dot L_y`): a rod crossing the face
//! had its bond tilted by `U dt / l_b` at each crossing.

use dem_bond::PotyondyCundall;
use dem_contact::frictionless_hertz;
use dem_core::{Bodies, BodyKind, BondMaterial, ContactMaterial, Spheres, Vec3};
use dem_geometry::{ShearedBox, Space};
use dem_integrate::{Bonds, Simulation, World};
use dem_scene::{RodGeometry, push_rod};
use dem_shear::LeesEdwards;

#[test]
fn a_rod_crossing_the_sliding_face_keeps_its_bond_unstressed() {
    let rod = RodGeometry { spheres: 2, sphere_diameter: 1e-3, density: 2500.0 };
    let lengths = Vec3::new(12e-3, 12e-3, 12e-3);
    let shear = LeesEdwards { shear_rate: 100.0 };
    let mut space = ShearedBox::new(lengths).unwrap();
    shear.apply(&mut space, 0.0);
    // A rod along y just below the top face, translating rigidly upward across it (both spheres alike).
    let (mut spheres, mut bodies) = (Spheres::default(), Bodies::default());
    let velocity = Vec3::new(0.3, 2.0, 0.0);
    push_rod(&mut spheres, &mut bodies, &rod, BodyKind::Flexible, Vec3::new(6e-3, 11.2e-3, 6e-3), Vec3::y(), velocity);
    let world = World::new(spheres, bodies, space);
    let bond_vector =
        |world: &World<ShearedBox>| world.space.displacement(&world.spheres.position[1], &world.spheres.position[0]);
    let before = bond_vector(&world);
    let material = BondMaterial::new(1e8, 0.3, 0.0).unwrap();
    let bonds = Bonds::chain_flexible_bodies(&PotyondyCundall, &world, &material);
    let contact = frictionless_hertz(&ContactMaterial::new(1e8, 0.3, 0.0, 0.0).unwrap());
    let dt = 1e-7;
    let mut simulation = Simulation::with_hook(world, contact, PotyondyCundall, bonds, dt, shear);
    // 8000 steps (1.6 mm) carry both spheres (0.3 and 1.3 mm below the face) through it.
    simulation.run(8000).unwrap();
    let s = &simulation.world.spheres;
    assert!(s.position.iter().all(|x| x.y < 2e-3), "both spheres re-entered at the bottom: {:?}", s.position);
    // A rigid translation keeps the bond vector to the round-off of 1e-2 m coordinates (~1e-18 m per step).
    // Placed by the old images, the first sphere to cross lands U dt = 1.2 m/s × 1e-7 s = 1.2e-7 m off along
    // x; the bond pulls it back and rings, and 8000 steps later the vector is still ~5e-12 m off.
    let change = (bond_vector(&simulation.world) - before).norm();
    assert!(change < 1e-13, "the bond vector changed by {change:e} m across the face");
    for v in &s.velocity {
        assert!((v - Vec3::new(velocity.x - 1.2, velocity.y, 0.0)).norm() < 1e-9, "velocity {v:?}");
    }
}
