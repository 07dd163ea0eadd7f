//! `Simulation::run(n)` leaves each step's second half kick to the next step's first pass and measures the
//! neighbour list's skin in the drift: it must give the state, ledger, list builds and errors of `n` calls of
//! `step()`, to the bit, in every case the fused pass handles apart (several chunks of spheres, bond and
//! contact dampers, rigid clumps beside flexible rods, a hook that moves spheres, a value that is not finite,
//! and a finiteness test's false alarm).

use crate::support::{Random, bond_material, chain, push_rod, shake};
use dem_bond::PotyondyCundall;
use dem_contact::{HertzMindlin, hertz_mindlin};
use dem_core::{Bodies, BodyKind, ContactMaterial, Quat, Spheres, Vec3};
use dem_geometry::PeriodicBox;
use dem_integrate::{Guard, Simulation, StepError, StepHook, World};

/// 400 rods of 6 spheres (2400 spheres: three chunks of the passes) in a periodic box, shaken at 1 m/s so that
/// they collide within tens of steps; every `rigid_every`-th rod rigid (0: none). With `lone`, one rod's
/// place holds a single sphere instead, the last sphere, which touches nothing for a hundred steps.
fn rods(rigid_every: usize, lone: bool) -> World<PeriodicBox> {
    let pitch = 1.05e-3;
    let (mut spheres, mut bodies) = (Spheres::with_capacity(2400), Bodies::default());
    let mut rod = 0;
    for a in 0..2 {
        for b in 0..10 {
            for c in 0..20 {
                let centre = Vec3::new((a as f64 + 0.5) * 7e-3, (b as f64 + 0.5) * pitch, (c as f64 + 0.5) * pitch);
                if lone && (a, b, c) == (1, 5, 10) {
                    continue;
                }
                let kind = if rigid_every > 0 && rod % rigid_every == 0 { BodyKind::Rigid } else { BodyKind::Flexible };
                push_rod(&mut spheres, &mut bodies, 6, centre, Vec3::x(), Vec3::zeros(), kind);
                rod += 1;
            }
        }
    }
    if lone {
        let centre = Vec3::new(1.5 * 7e-3, 5.5 * pitch, 10.5 * pitch);
        push_rod(&mut spheres, &mut bodies, 1, centre, Vec3::x(), Vec3::zeros(), BodyKind::Flexible);
    }
    let space = PeriodicBox::new(Vec3::new(14e-3, 10.0 * pitch, 20.0 * pitch)).unwrap();
    let mut world = World::new(spheres, bodies, space);
    shake(&mut world, 1.0, &mut Random::new(11));
    world
}

/// Does nothing but say that it may move spheres (so the list measures its skin itself), or, from step
/// `poison_at`, writes `poison` into sphere `sphere`'s velocity before the forces.
#[derive(Clone, Copy)]
struct Meddler {
    poison_at: u64,
    sphere: usize,
    poison: Vec3,
}

impl StepHook<PeriodicBox> for Meddler {
    fn before_forces(&mut self, world: &mut World<PeriodicBox>) {
        if world.step == self.poison_at {
            world.spheres.velocity[self.sphere] = self.poison;
        }
    }
}

const NO_POISON: Meddler = Meddler { poison_at: u64::MAX, sphere: 0, poison: Vec3::new(0.0, 0.0, 0.0) };

type Sim<H> = Simulation<PeriodicBox, HertzMindlin, PotyondyCundall, H>;

/// The scene with frictional, damped contacts and damped bonds, at a third of the bonds' stable step.
fn simulation<H: StepHook<PeriodicBox>>(world: World<PeriodicBox>, hook: H) -> Sim<H> {
    let bonds = chain(&world, &bond_material(1e8, 0.3));
    let contact = ContactMaterial::new(1e8, 0.3, 0.5, 0.1).unwrap();
    let dt = bonds.time_step_advice(&world, Some(&contact), 2.0).recommended;
    Simulation::with_hook(world, hertz_mindlin(&contact), PotyondyCundall, bonds, dt, hook).with_guard(Guard::default())
}

/// Everything a step leaves that a later step or an output reads, as bits (a blown-up run holds NaNs, which
/// `==` on floats would call different from themselves).
#[derive(Debug, PartialEq)]
struct Outcome {
    position: Vec<u64>,
    velocity: Vec<u64>,
    angular_velocity: Vec<u64>,
    orientation: Vec<u64>,
    energy: Vec<u64>,
    builds: usize,
    touching: usize,
    error: Option<String>,
}

fn outcome<H: StepHook<PeriodicBox>>(sim: &Sim<H>, result: Result<(), StepError>) -> Outcome {
    let s = &sim.world.spheres;
    let bits = |values: &[Vec3]| values.iter().flat_map(|v| v.iter().map(|c| c.to_bits())).collect();
    Outcome {
        position: bits(&s.position),
        velocity: bits(&s.velocity),
        angular_velocity: bits(&s.angular_velocity),
        orientation: s.orientation.iter().flat_map(|q: &Quat| q.coords.iter().map(|c| c.to_bits())).collect(),
        energy: sim.energy().terms().iter().map(|e| e.to_bits()).collect(),
        builds: sim.contacts().list().builds(),
        touching: sim.touching().count(),
        error: result.err().map(|e| format!("{e:?}")),
    }
}

/// `steps` calls of `step()`, stopping at the first error.
fn stepped<H: StepHook<PeriodicBox>>(mut sim: Sim<H>, steps: u64) -> Outcome {
    let result = (0..steps).try_for_each(|_| sim.step());
    outcome(&sim, result)
}

/// The same steps in runs of `batches` steps each (the last one shorter), stopping at the first error.
fn batched<H: StepHook<PeriodicBox>>(mut sim: Sim<H>, steps: u64, batch: u64) -> Outcome {
    let mut result = Ok(());
    let mut done = 0;
    while done < steps && result.is_ok() {
        let n = batch.min(steps - done);
        result = sim.run(n);
        done += n;
    }
    outcome(&sim, result)
}

#[test]
fn a_run_of_n_steps_is_n_single_steps_to_the_bit() {
    let reference = stepped(simulation(rods(0, false), dem_integrate::NoHook), 400);
    // The scene does exercise contacts, their history and list rebuilds.
    assert!(
        reference.touching > 0 && reference.builds > 1,
        "{} touching, {} builds",
        reference.touching,
        reference.builds
    );
    assert!(reference.error.is_none(), "{:?}", reference.error);
    for batch in [400, 97, 2] {
        let run = batched(simulation(rods(0, false), dem_integrate::NoHook), 400, batch);
        assert!(run == reference, "runs of {batch} steps differ from single steps");
    }
}

#[test]
fn the_skin_measured_in_the_drift_rebuilds_the_list_when_the_list_would() {
    // A hook that may move spheres makes the list measure its skin itself, in a pass of its own.
    let measured_by_list = stepped(simulation(rods(0, false), NO_POISON), 400);
    let measured_in_drift = batched(simulation(rods(0, false), dem_integrate::NoHook), 400, 400);
    assert!(measured_by_list.builds > 1);
    assert!(measured_in_drift == measured_by_list, "the drift's skin changed the run");
}

#[test]
fn rigid_clumps_beside_flexible_rods_run_the_same_in_batches() {
    let reference = stepped(simulation(rods(4, false), dem_integrate::NoHook), 300);
    assert!(reference.touching > 0 && reference.error.is_none());
    let run = batched(simulation(rods(4, false), dem_integrate::NoHook), 300, 300);
    assert!(run == reference, "clumps: a run differs from single steps");
}

#[test]
fn a_velocity_that_is_not_finite_stops_a_run_at_the_step_that_made_it() {
    // Written after the drift of step 120, so that only the second kick of that step carries it: a run
    // finds it in the next step's fused pass and must report step 120, the sphere and the quantity.
    let poison = Meddler { poison_at: 120, sphere: 1500, poison: Vec3::new(f64::NAN, 0.0, 0.0) };
    let reference = stepped(simulation(rods(0, false), poison), 300);
    let error = reference.error.as_deref().expect("the poisoned step fails");
    // (The first sphere named may be a bonded neighbour, whose damper saw the NaN in the same step.)
    assert!(error.contains("step: 120,") && error.contains("\"velocity\""), "{error}");
    let run = batched(simulation(rods(0, false), poison), 300, 300);
    assert_eq!(run.error, reference.error);
}

#[test]
fn a_false_alarm_of_the_finiteness_test_changes_nothing_in_a_run() {
    // Two finite components whose sum overflows, written after the drift of step 51 (not one the energy is
    // checked at): the one-test check of that step's second kick flags the chunk, the guard finds every value
    // finite, and the step goes on; a run must finish the stopped chunk in the next pass as the steps would.
    // (The sphere then jumps 1e300 m a step, and its bonds may blow up a few steps later: the runs must agree
    // on that too.) The sphere is a lone one that touches nothing yet, so no load of step 51 sees its
    // velocity. Only the sphere-by-sphere kick, that of a chunk with a clump's spheres, tests a sum: every
    // fourth rod is rigid, so every chunk has some.
    let huge = 0.75 * f64::MAX;
    let world = rods(4, true);
    let alarm = Meddler { poison_at: 51, sphere: world.spheres.len() - 1, poison: Vec3::new(huge, huge, 0.0) };
    let reference = stepped(simulation(world.clone(), alarm), 54);
    if let Some(error) = &reference.error {
        assert!(!error.contains("step: 51,"), "the false alarm was taken for an error: {error}");
    }
    let run = batched(simulation(world, alarm), 54, 54);
    assert!(run == reference, "a false alarm changed a run");
}

#[test]
fn huge_finite_values_are_finite_to_the_packed_kick() {
    // The same huge velocity in a chunk of flexible rods only, kicked in packed loops, whose test of
    // finiteness looks at each value's exponent: no alarm, no error at step 51 or 52, and the run reports
    // the steps' error (its bonds blow up in step 53). After an error a run's spheres may be a step apart
    // from the steps' (the failing chunk stops, the others have drifted on), so only the errors are compared.
    let huge = 0.75 * f64::MAX;
    let world = rods(0, true);
    let alarm = Meddler { poison_at: 51, sphere: world.spheres.len() - 1, poison: Vec3::new(huge, huge, 0.0) };
    let reference = stepped(simulation(world.clone(), alarm), 54);
    if let Some(error) = &reference.error {
        assert!(
            !error.contains("step: 51,") && !error.contains("step: 52,"),
            "huge values taken for an error: {error}"
        );
    }
    let run = batched(simulation(world, alarm), 54, 54);
    assert_eq!(run.error, reference.error);
    if reference.error.is_none() {
        assert!(run == reference, "a run differs from single steps");
    }
}
