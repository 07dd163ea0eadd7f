//! Walls are rebuilt from the scene, not stored: a checkpoint of a run with frictionless walls, resumed
//! with the same walls attached again, continues bit-identically.

use crate::support::{contact_material, one_sphere, simulation, single_threaded};
use dem_bond::PotyondyCundall;
use dem_contact::frictionless_hertz;
use dem_core::Vec3;
use dem_geometry::{OpenSpace, Wall, WallMotion};
use dem_integrate::{Bonds, Guard, NoHook, Simulation, WallSet};

fn walls() -> WallSet<dem_contact::FrictionlessHertz> {
    let law = frictionless_hertz(&contact_material(0.2));
    // A floor rising at 5 cm/s and a drum turning about z: their poses at the resumed time follow from it.
    let floor = Wall::plane(Vec3::new(0.0, 0.0, -1e-3), Vec3::z())
        .unwrap()
        .with_motion(WallMotion::Translating { velocity: Vec3::new(0.0, 0.0, 0.05) });
    let drum = Wall::drum(Vec3::zeros(), Vec3::z(), 1.5e-3, 5e-3)
        .unwrap()
        .with_motion(WallMotion::Rotating { centre: Vec3::zeros(), angular_velocity: Vec3::z() * 40.0 });
    WallSet::new().with(floor, law).with(drum, law)
}

#[test]
fn a_run_with_walls_resumes_bit_identically_when_the_walls_are_attached_again() {
    let mut world = one_sphere(Vec3::new(4e-4, 0.0, 0.0), Vec3::new(0.3, 0.2, -0.4), OpenSpace);
    world.gravity = Some(Vec3::new(0.0, 0.0, -9.81));
    let law = frictionless_hertz(&contact_material(0.2));
    let start = |world| simulation(world, law, Bonds::new(), 1e-6).with_walls(walls()).with_guard(Guard::driven());
    let mut straight = start(world.clone());
    // Steps with a wall contact before and after the checkpoint at step 10 000.
    let mut touching_steps = [0, 0];
    single_threaded(|| {
        for n in 0..20_000 {
            straight.step().unwrap();
            touching_steps[n / 10_000] += usize::from(straight.walls().any(|(_, load)| load.touching > 0));
        }
    });
    assert!(touching_steps.iter().all(|&n| n > 50), "steps touching the walls: {touching_steps:?}");
    let mut first = start(world);
    single_threaded(|| first.run(10_000)).unwrap();
    let checkpoint = first.checkpoint();
    let mut resumed: Simulation<_, _, PotyondyCundall, NoHook> =
        Simulation::from_checkpoint(checkpoint, law, PotyondyCundall, NoHook).unwrap().with_walls(walls());
    single_threaded(|| resumed.run(10_000)).unwrap();
    let (a, b) = (&straight.world.spheres, &resumed.world.spheres);
    // Bit for bit: no tolerance at all.
    assert!(a.position == b.position && a.velocity == b.velocity, "{:?} against {:?}", a.position, b.position);
    assert!(straight.walls().zip(resumed.walls()).all(|((_, p), (_, q))| p == q));
}
