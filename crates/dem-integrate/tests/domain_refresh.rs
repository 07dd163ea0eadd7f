//! The parts of a decomposed domain are refreshed before a step's loads can miss a pair: two spheres of
//! different parts, just out of each other's ghost range, close in fast enough that the step whose drift
//! uses up the margin is also the step they first touch. The one-part run feels that contact in that step;
//! so must the parts. And a step's status, gathered with the next step's report, stops a decomposed run with
//! the one-part run's error: a sphere blown up in step 5, an energy grown past the guard's bound.

use crate::support::{RADIUS, bond_material, chain, contact_material, push_rod};
use dem_bond::PotyondyCundall;
use dem_contact::frictionless_hertz;
use dem_core::{Bodies, BodyKind, Spheres, Vec3};
use dem_geometry::PeriodicBox;
use dem_integrate::domain::{Distributed, InProcess, ghost_range};
use dem_integrate::{Guard, NoHook, Simulation, StepError, StepHook, World};

const STEPS: u64 = 90;
const DT: f64 = 1e-6;

/// Six single spheres on a line along z in a periodic 10 x 10 x 40 mm box (cut across z into two slabs of
/// three): `a` at z = 19 mm owned by the lower part and `b` above it in the upper one, their gap 1 µm more
/// than the ghost range `2 r + margin = 3 r` (so that neither is the other's ghost), closing at 7 m/s: each
/// drift moves each of them 3.5 µm, so the margin (`r` = 500 µm, used by the sum of the two largest
/// displacements) is used up in step 72 (504 µm), when the gap to contact (`1501 - 1000` µm) is also closed
/// (by 504 µm: an overlap of 3 µm); in step 71 neither has happened.
fn world() -> World<PeriodicBox> {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(6), Bodies::default());
    let reach = 3.0 * RADIUS;
    let (a, b) = (19e-3, 19e-3 + reach + 1e-6);
    for (z, vz) in [(4e-3, 0.0), (9e-3, 0.0), (a, 3.5), (b, -3.5), (30e-3, 0.0), (35e-3, 0.0)] {
        let centre = Vec3::new(5e-3, 5e-3, z);
        push_rod(&mut spheres, &mut bodies, 1, centre, Vec3::x(), Vec3::new(0.0, 0.0, vz), BodyKind::Flexible);
    }
    World::new(spheres, bodies, PeriodicBox::new(Vec3::new(10e-3, 10e-3, 40e-3)).unwrap())
}

fn velocities_after(steps: u64, parts: usize) -> Vec<Vec3> {
    run(steps, parts, Guard::default(), NoHook).unwrap()
}

/// After step 5's drift, the spin (or, with `true`, the position) of the sphere at z = 30 mm (sphere 4, the
/// upper part's) is made NaN.
#[derive(Clone)]
struct BlowUp(bool);

impl StepHook<PeriodicBox> for BlowUp {
    fn before_forces(&mut self, world: &mut World<PeriodicBox>) {
        let s = &mut world.spheres;
        if world.step == 5
            && let Some(k) = (0..s.len()).find(|&k| s.position[k].z == 30e-3)
        {
            if self.0 {
                s.position[k].x = f64::NAN;
            } else {
                s.angular_velocity[k].x = f64::NAN;
            }
        }
    }

    fn moves_spheres(&self) -> bool {
        self.0
    }
}

/// The velocities after `steps` steps on `parts` parts of the scene with `guard` and `hook`, or the error
/// that stopped it (the same on every part).
fn run<H: StepHook<PeriodicBox> + Clone + Send + Sync>(
    steps: u64,
    parts: usize,
    guard: Guard,
    hook: H,
) -> Result<Vec<Vec3>, StepError> {
    let make = || {
        let world = world();
        let bonds = chain(&world, &bond_material(1e8, 0.3));
        let contact_law = frictionless_hertz(&contact_material(0.1));
        Simulation::with_hook(world, contact_law, PotyondyCundall, bonds, DT, hook.clone()).with_guard(guard)
    };
    if parts == 1 {
        let mut one = make();
        one.run(steps)?;
        return Ok(one.world.spheres.velocity.clone());
    }
    let mut results: Vec<Result<Vec<Vec3>, StepError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = InProcess::parts(parts)
            .into_iter()
            .map(|transport| {
                let make = &make;
                scope.spawn(move || {
                    let mut part = Distributed::new(make(), &transport).unwrap();
                    part.run(steps)?;
                    let stats = part.stats();
                    // The scene does what it is for: the pair is cut apart, and a refresh brings it together.
                    assert!(stats.refreshes >= 1 && stats.ghost_spheres <= 1, "{stats:?}");
                    Ok(part.whole().unwrap().world.spheres.velocity.clone())
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(results.iter().all(|r| r == &results[0]), "the parts end differently: {results:?}");
    results.swap_remove(0)
}

#[test]
fn the_scene_is_what_it_says() {
    assert_eq!(ghost_range(&world()), 3.0 * RADIUS, "the ghost range the scene was laid out for");
    // The pair touches first in step 72 (the one-part run): before it, nobody has felt a force.
    let before = velocities_after(71, 1);
    assert!(before.iter().zip(&world().spheres.velocity).all(|(a, b)| a == b), "a contact before step 72");
    let after = velocities_after(72, 1);
    assert!(after[2].z < 3.5 && after[3].z > -3.5, "no contact in step 72: {:?} {:?}", after[2], after[3]);
}

#[test]
fn a_pair_that_closes_in_the_step_that_uses_up_the_margin_is_not_missed() {
    let one = velocities_after(STEPS, 1);
    let two = velocities_after(STEPS, 2);
    for (k, (a, b)) in one.iter().zip(&two).enumerate() {
        // Bit for bit: the parts must compute the same contacts in the same steps.
        assert!(a == b, "sphere {k}: {a:?} on one part, {b:?} on two");
    }
}

#[test]
fn a_sphere_blown_up_on_one_part_stops_the_parts_with_the_one_part_error() {
    // A spin is found by the step's guard, a position by the neighbour search first, with the sphere's
    // global index on every part (a part's own index, 1 on the upper part of two, named another sphere).
    let one = run(STEPS, 1, Guard::default(), BlowUp(false)).unwrap_err();
    assert!(matches!(one, StepError::NonFinite { step: 5, sphere: 4, .. }), "{one}");
    let position = run(STEPS, 1, Guard::default(), BlowUp(true)).unwrap_err();
    let search = dem_geometry::GeometryError::NonFinitePosition { sphere: 4 };
    assert_eq!(position, StepError::Geometry { step: 5, source: search });
    for parts in [2, 3] {
        assert_eq!(run(STEPS, parts, Guard::default(), BlowUp(false)).unwrap_err(), one, "{parts} parts");
        assert_eq!(run(STEPS, parts, Guard::default(), BlowUp(true)).unwrap_err(), position, "{parts} parts");
    }
}

#[test]
fn an_energy_past_the_guards_bound_stops_the_parts_at_the_one_part_step() {
    // A bound below the energy the spheres start with: the guard stops the run at its first check.
    let guard = Guard { energy_growth_factor: Some(0.5), energy_check_interval: 10 };
    let one = run(STEPS, 1, guard, NoHook).unwrap_err();
    assert!(matches!(one, StepError::EnergyGrowth { step: 10, .. }), "{one}");
    for parts in [2, 3] {
        assert_eq!(run(STEPS, parts, guard, NoHook).unwrap_err(), one, "{parts} parts");
    }
}
