//! Walls are rebuilt from the scene, what they remember is stored: a checkpoint of a run with walls, resumed
//! with the same walls attached again, continues bit-identically, frictional walls (their contacts'
//! tangential history) and the work of moving walls included.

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

/// A sphere sliding on a frictional floor (pressed on it by gravity, the floor moving under it) into a
/// turning drum. Frictional walls remember each touching sphere's tangential spring: the checkpoint keeps it (and the
/// work the moving walls have done), so the resumed run is the straight one bit for bit; the same resume
/// with the walls' state dropped is not, which shows the history is what carries it.
#[test]
fn frictional_walls_resume_bit_identically_with_their_history_and_work() {
    let material = dem_core::ContactMaterial::new(1e8, 0.3, 0.5, 0.2).unwrap();
    let law = dem_contact::hertz_mindlin(&material);
    let floor = Wall::plane(Vec3::new(0.0, 0.0, -1e-3), Vec3::z())
        .unwrap()
        .with_motion(WallMotion::Translating { velocity: Vec3::new(0.02, 0.0, 0.0) });
    let drum = Wall::drum(Vec3::zeros(), Vec3::z(), 1.5e-3, 5e-3)
        .unwrap()
        .with_motion(WallMotion::Rotating { centre: Vec3::zeros(), angular_velocity: Vec3::z() * 40.0 });
    let walls = || WallSet::new().with(floor.clone(), law).with(drum.clone(), law);
    let mut world = one_sphere(Vec3::new(4e-4, 0.0, -5e-4 - 1e-7), Vec3::new(0.3, 0.2, 0.0), OpenSpace);
    world.gravity = Some(Vec3::new(0.0, 0.0, -9.81));
    let start = |world| simulation(world, law, Bonds::new(), 1e-6).with_walls(walls()).with_guard(Guard::driven());
    let mut straight = start(world.clone());
    single_threaded(|| straight.run(20_000)).unwrap();
    let mut first = start(world);
    single_threaded(|| first.run(10_000)).unwrap();
    let checkpoint = first.checkpoint();
    assert!(
        !checkpoint.walls.groups[0].history.is_empty(),
        "the sphere touches a wall at the checkpoint: {:?}",
        first.walls().map(|(_, l)| l.touching).collect::<Vec<_>>()
    );
    let text = ron::to_string(&checkpoint).unwrap();
    let read: dem_integrate::Checkpoint<OpenSpace, dem_contact::MindlinHistory, _> = ron::from_str(&text).unwrap();
    let resume = |checkpoint| {
        let mut resumed: Simulation<_, _, PotyondyCundall, NoHook> =
            Simulation::from_checkpoint(checkpoint, law, PotyondyCundall, NoHook).unwrap().with_walls(walls());
        single_threaded(|| resumed.run(10_000)).unwrap();
        resumed
    };
    let resumed = resume(read);
    let (a, b) = (&straight.world.spheres, &resumed.world.spheres);
    // Bit for bit: no tolerance at all.
    assert!(a.position == b.position && a.velocity == b.velocity, "{:?} against {:?}", a.position, b.position);
    assert_eq!(straight.wall_work().to_bits(), resumed.wall_work().to_bits());
    assert!(straight.wall_work() != 0.0);
    assert!(straight.walls().zip(resumed.walls()).all(|((_, p), (_, q))| p == q));
    let mut forgetful = checkpoint;
    forgetful.walls = Default::default();
    let forgot = resume(forgetful);
    assert!(forgot.world.spheres.velocity != a.velocity, "without the history the resumed run should differ");
}
