//! A checkpoint resumes a run bit for bit: `N` steps straight equal `N/2` steps, a checkpoint written as
//! RON text and read back, and `N/2` more — with tangential contact history, damped bonds, a sliding
//! Lees–Edwards boundary and rigid clumps. The Verlet list is not stored; resuming rebuilds it at another
//! step than the straight run does, which must not change a single bit.

use crate::support::{RADIUS, bond_material, chain, push_rod};
use dem_bond::PotyondyCundall;
use dem_contact::{HertzMindlin, hertz_mindlin};
use dem_core::{Bodies, BodyKind, ContactMaterial, Spheres, Vec3};
use dem_geometry::{OpenSpace, ShearedBox, Space};
use dem_integrate::checkpoint::CheckpointError;
use dem_integrate::{Bonds, Checkpoint, Simulation, StepHook, World};
use serde::Serialize;
use serde::de::DeserializeOwned;

/// Simple shear of the box's images: shift `s = U t`, velocity jump `U` (what `dem-shear`'s Lees–Edwards
/// driver does, written here because this crate cannot depend on it).
#[derive(Clone, Copy, Debug)]
struct SlidingImages {
    jump_velocity: f64,
}

impl StepHook<ShearedBox> for SlidingImages {
    fn before_forces(&mut self, world: &mut World<ShearedBox>) {
        world.space.set_jump_velocity(self.jump_velocity);
        world.space.set_shift(self.jump_velocity * world.time);
    }
}

/// Contact with friction 0.5 (Mindlin keeps a tangential displacement per contact) and damping.
fn frictional_contact() -> HertzMindlin {
    hertz_mindlin(&ContactMaterial::new(1e8, 0.3, 0.5, 0.1).unwrap())
}

const MM: f64 = 1e-3;

/// Four flexible rods of 5 spheres in a 6 mm sheared box, each pair of rods starting 1 µm in overlap and
/// moving into and across each other, spinning: one pair inside the box, one across its sliding y faces.
fn sheared_world() -> World<ShearedBox> {
    let lengths = Vec3::new(6.0, 6.0, 6.0) * MM;
    let (mut spheres, mut bodies) = (Spheres::with_capacity(20), Bodies::default());
    let gap = 2.0 * RADIUS - 1e-6;
    let rods = [
        (Vec3::new(1.5, 3.0, 3.0), Vec3::y(), Vec3::new(0.3, 0.0, 0.2)),
        (Vec3::new(1.5 * MM + gap, 3.0 * MM, 3.0 * MM) / MM, Vec3::z(), Vec3::new(-0.3, 0.1, 0.0)),
        (Vec3::new(3.0, 5.5, 1.5), Vec3::x(), Vec3::new(0.0, 0.2, -0.1)),
        (Vec3::new(3.0 * MM, 5.5 * MM + gap - lengths.y, 1.5 * MM) / MM, Vec3::z(), Vec3::new(0.1, -0.2, 0.0)),
    ];
    for (centre, axis, velocity) in rods {
        push_rod(&mut spheres, &mut bodies, 5, centre * MM, axis, velocity, BodyKind::Flexible);
    }
    for (k, w) in spheres.angular_velocity.iter_mut().enumerate() {
        *w = Vec3::new(300.0, -200.0, 100.0) * (k as f64 - 9.5);
    }
    let mut space = ShearedBox::new(lengths).unwrap();
    space.set_jump_velocity(0.6);
    for k in 0..spheres.len() {
        space.wrap(&mut spheres.position[k], &mut spheres.velocity[k]);
    }
    World::new(spheres, bodies, space)
}

/// The checkpoint as RON text and back: what `dem run --resume` reads.
fn through_ron<S, H, B>(checkpoint: &Checkpoint<S, H, B>) -> Checkpoint<S, H, B>
where
    Checkpoint<S, H, B>: Serialize + DeserializeOwned,
{
    let text = ron::ser::to_string_pretty(checkpoint, ron::ser::PrettyConfig::default()).unwrap();
    ron::from_str(&text).unwrap()
}

/// Everything that moves must be the same bit for bit.
fn assert_same_state<S: Space + PartialEq + std::fmt::Debug, H: StepHook<S>>(
    straight: &Simulation<S, HertzMindlin, PotyondyCundall, H>,
    resumed: &Simulation<S, HertzMindlin, PotyondyCundall, H>,
) {
    let (a, b) = (&straight.world, &resumed.world);
    assert_eq!((a.step, a.time), (b.step, b.time));
    assert_eq!(a.space, b.space);
    assert_eq!(a.spheres.position, b.spheres.position);
    assert_eq!(a.spheres.velocity, b.spheres.velocity);
    assert_eq!(a.spheres.angular_velocity, b.spheres.angular_velocity);
    assert_eq!(a.spheres.orientation, b.spheres.orientation);
    assert_eq!(a.spheres.force, b.spheres.force);
    assert_eq!(a.spheres.torque, b.spheres.torque);
    assert_eq!(straight.energy(), resumed.energy());
    assert_eq!(straight.bonds.states, resumed.bonds.states);
    assert_eq!(straight.clumps, resumed.clumps);
    let touching = |s: &Simulation<S, HertzMindlin, PotyondyCundall, H>| {
        s.touching().map(|r| (r.i, r.j, r.force, r.torque_i, r.torque_j)).collect::<Vec<_>>()
    };
    assert_eq!(touching(straight), touching(resumed));
}

#[test]
fn a_resumed_sheared_run_with_friction_and_damped_bonds_is_bit_identical() {
    let steps = 400;
    let make = || {
        let world = sheared_world();
        let bonds = chain(&world, &bond_material(1e8, 0.3));
        assert!(bonds.damped());
        let hook = SlidingImages { jump_velocity: 0.6 };
        Simulation::with_hook(world, frictional_contact(), PotyondyCundall, bonds, 1e-7, hook)
    };
    let mut straight = make();
    straight.run(steps).unwrap();

    let mut first_half = make();
    first_half.run(steps / 2).unwrap();
    let frictional = first_half.touching().filter(|r| r.force.norm() > 0.0).count();
    assert_eq!(first_half.touching().count(), 2, "both pairs of rods touch at the checkpoint");
    assert!(frictional > 0);
    let list = first_half.contacts().list();
    assert!(
        list.skin_used(&first_half.world.space, &first_half.world.spheres.position) > 0.0,
        "the straight run's list was built before the checkpoint, so the resumed run's list differs from it"
    );
    let checkpoint = through_ron(&first_half.checkpoint());
    assert_eq!(checkpoint.contacts.pairs.len(), 2);
    let hook = SlidingImages { jump_velocity: 0.6 };
    let mut resumed = Simulation::from_checkpoint(checkpoint, frictional_contact(), PotyondyCundall, hook).unwrap();
    resumed.run(steps - steps / 2).unwrap();

    assert!(straight.energy().dissipated_bond > 0.0 && straight.energy().dissipated_contact > 0.0);
    assert_same_state(&straight, &resumed);
}

/// Two rigid rods (clumps) and a flexible one, frictional, colliding obliquely and spinning.
fn clump_world() -> World<OpenSpace> {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(15), Bodies::default());
    let gap = 2.0 * RADIUS - 1e-6;
    push_rod(&mut spheres, &mut bodies, 5, Vec3::zeros(), Vec3::y(), Vec3::new(0.4, 0.0, 0.1), BodyKind::Rigid);
    push_rod(
        &mut spheres,
        &mut bodies,
        5,
        Vec3::new(gap, 0.0, 0.0),
        Vec3::z(),
        Vec3::new(-0.4, 0.2, 0.0),
        BodyKind::Rigid,
    );
    push_rod(
        &mut spheres,
        &mut bodies,
        5,
        Vec3::new(-gap, 0.0, 0.0),
        Vec3::z(),
        Vec3::new(0.4, 0.0, 0.0),
        BodyKind::Flexible,
    );
    let mut world = World::new(spheres, bodies, OpenSpace);
    world.gravity = Some(Vec3::new(0.0, 0.0, -9.81));
    let first = world.bodies.list[2].first;
    world.spheres.angular_velocity[first] = Vec3::new(0.0, 500.0, 0.0);
    world
}

#[test]
fn a_resumed_run_of_rigid_clumps_is_bit_identical() {
    let steps = 400;
    let make = || {
        let world = clump_world();
        let bonds: Bonds<PotyondyCundall> = chain(&world, &bond_material(1e8, 0.3));
        Simulation::new(world, frictional_contact(), PotyondyCundall, bonds, 1e-7)
    };
    let mut straight = make();
    straight.run(steps).unwrap();
    let mut first_half = make();
    first_half.run(steps / 2).unwrap();
    assert!(first_half.touching().count() >= 2, "the rods touch at the checkpoint");
    let checkpoint = through_ron(&first_half.checkpoint());
    assert_eq!(checkpoint.clumps.list.len(), 2);
    let mut resumed =
        Simulation::from_checkpoint(checkpoint, frictional_contact(), PotyondyCundall, dem_integrate::NoHook).unwrap();
    resumed.run(steps - steps / 2).unwrap();
    assert!(straight.clumps.list[0].angular_momentum.norm() > 0.0);
    assert_same_state(&straight, &resumed);
}

#[test]
fn a_checkpoint_whose_parts_do_not_fit_is_refused() {
    let mut simulation = Simulation::new(clump_world(), frictional_contact(), PotyondyCundall, Bonds::new(), 1e-7);
    simulation.run(10).unwrap();
    let mut checkpoint = simulation.checkpoint();
    checkpoint.world.spheres.mass.pop();
    let refused = Simulation::from_checkpoint(checkpoint, frictional_contact(), PotyondyCundall, dem_integrate::NoHook);
    let Err(error) = refused else { panic!("a checkpoint with a mass missing was resumed") };
    assert_eq!(error, CheckpointError::Inconsistent("spheres.mass has 14 entries for 15 spheres".into()));
}
