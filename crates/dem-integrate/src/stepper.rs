//! The step loop: velocity Verlet (kick–drift–kick) over flexible spheres and rigid clumps, generic over
//! the contact law `C`, the bond law `B`, the space `S` and a hook `H`.
//!
//! ```text
//! hook.advance_space(t + dt)             (a shear cell moves its images to the new time)
//! v += F/m dt/2,  w += T/J dt/2          clumps: V += F/M dt/2, L += T dt/2
//! x += v dt,  q <- exp(w dt) q, wrap     clumps: X += V dt, free rotor, spheres placed
//! t += dt;  walls placed at t;  hook.before_forces
//! F, T <- contacts + walls + bonds + m g (damping sees the half-step velocities)
//! v += F/m dt/2,  w += T/J dt/2          clumps likewise
//! ```
//!
//! Each half step is one parallel pass over the spheres (kick and drift together, the finiteness check
//! folded in), and orientations are integrated only when a law reads them ([`Simulation::tracks_orientations`]).
//! Within [`Simulation::run`] a step's second half kick is left to the next step's first pass, which applies
//! both kicks and the drift (`kick.rs`): the same operations in the same order, so the same bits as single
//! steps. The neighbour list's skin is measured in the drift where nothing else moves spheres before the forces.
//!
//! The bond dampers' work is booked in every kick as the kinetic energy their part of the load changes
//! there, `F_d . (v_old + v_new)/2 h + T_d . (w_old + w_new)/2 h` per sphere, so that `E_kin + E_pot +
//! W_dissipated` is kept to the same second order as an undamped run's `E_kin + E_pot`. (Booking `P dt`,
//! the dampers' power at the half-step velocity, missed the kicks' work by a relative `zeta omega dt`.)
//! The contacts' dissipative forces (dashpots, and the tangential force, a history of the motion rather
//! than a potential's gradient) are booked likewise (`damper_work.rs`): once per step, after the
//! second kick, for that kick and the next step's first, which apply the same loads; what the contact
//! springs store more or less is booked at each evaluation. So the contacts' books close to the same second
//! order, walls included (a damper against a moving wall adds its work against the wall's surface
//! velocity). Bonds to a sphere of a rigid clump are still booked as `P dt`. Wall contacts are booked with
//! the contacts (their elastic energy in `contact_elastic`, their dissipation in `dissipated_contact`); the
//! work moving walls do on the spheres, `P dt`, is kept apart ([`Simulation::wall_work`]), since the
//! ledger's total then grows by exactly that much.

use crate::bonds::Bonds;
use crate::chunk::{ChunkLoads, ChunkOutcome, ChunkState, Drift, Pass};
use crate::clump::{Clumps, is_clump};
use crate::contacts::{ContactRecord, Contacts, SelfContact};
use crate::damper_work::{DamperWork, PendingKick, book_contact_dampers};
use crate::energy::{EnergyLedger, EnergySums, LedgerSums, rod_energy};
use crate::error::StepError;
use crate::guard::Guard;
use crate::hooks::{NoHook, StepHook};
use crate::kick::kick_chunk;
use crate::kick_packed::skin_top;
use crate::phases::{Phase, PhaseClock, PhaseTimes};
use crate::walls::{WallLoad, WallLoadSums, WallSet};
use crate::world::World;
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::{BodyKind, ExactSum, Spheres, Vec3};
use dem_geometry::{SkinProbe, Space, Wall};
use rayon::prelude::*;

/// Spheres per parallel task in the kicks and drifts: below this, splitting costs more than it saves.
const PARALLEL_GRAIN: usize = 1024;

/// What the first part of a step leaves for the rest: whether every sphere moved is finite, and, if the
/// drift measured them, the two largest squared displacements since the neighbour list's build
/// (`skin_top`, [`SkinProbe`]). On a part of a decomposed domain (a list that watches only some spheres)
/// the drift measures only the own spheres, and the part adds its ghosts' as it moves them.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Drifted {
    pub(crate) finite: bool,
    pub(crate) skin_top: Option<(f64, f64)>,
}

/// A simulation: the caller's world, the laws, the bonds, and the stepper's own bookkeeping.
pub struct Simulation<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S> = NoHook> {
    /// The state (spheres, bodies, space, clock).
    pub world: World<S>,
    /// The contact law between spheres of different bodies.
    pub contact_law: C,
    /// The bond law.
    pub bond_law: B,
    /// The bonds and their state.
    pub bonds: Bonds<B>,
    /// The rigid bodies.
    pub clumps: Clumps,
    /// The hook called every step.
    pub hook: H,
    /// When to stop as blown up.
    pub guard: Guard,
    pub(crate) contacts: Contacts<C>,
    pub(crate) time_step: f64,
    pub(crate) integrated_alone: Vec<bool>,
    /// `1/m` and `1/J` of each sphere integrated alone, 0 for a clump's (derived at construction).
    pub(crate) inverse_mass: Vec<f64>,
    pub(crate) inverse_inertia: Vec<f64>,
    /// Orientations integrated or not, by the caller's choice (`None`: as the laws need).
    pub(crate) track_orientations: Option<bool>,
    /// The ledger: energies of the last evaluation and work dissipated so far, exact sums (so that they do
    /// not depend on how the spheres are split between threads or ranks).
    pub(crate) ledger: LedgerSums,
    /// Whether each sphere's energies are booked here (all `true` but in a part of a decomposed domain, whose
    /// ghosts another part books).
    pub(crate) owned: Vec<bool>,
    pub(crate) forces_ready: bool,
    pub(crate) initial_total: Option<f64>,
    pub(crate) phase_times: PhaseTimes,
    /// Per-chunk results of a kick pass: whether all was finite, and with a drift that measures the skin the
    /// two largest squared displacements since the list's build (scratch, so a step allocates nothing).
    pub(crate) partials: Vec<ChunkOutcome>,
    /// Scratch of a kick pass with bond dampers: each sphere's damper work over the kick, J, then the exact
    /// sums of chunks of bodies.
    pub(crate) damper_work: DamperWork,
    /// Whether the spheres' second half kick of the last step is still to be applied (only between the steps
    /// of one [`Simulation::run`]: never when a call returns).
    pub(crate) kick_pending: bool,
}

/// `1/m` and `1/J` of the spheres integrated alone (`alone`), 0 for the others: the kicks multiply by them.
pub(crate) fn inverse_masses<S>(world: &World<S>, alone: &[bool]) -> (Vec<f64>, Vec<f64>) {
    let s = &world.spheres;
    let inverse = |values: &[f64]| values.iter().zip(alone).map(|(m, &a)| if a { 1.0 / m } else { 0.0 }).collect();
    (inverse(&s.mass), inverse(&s.inertia))
}

/// Which spheres the stepper integrates on their own (all but those of rigid clumps).
pub(crate) fn integrated_alone<S>(world: &World<S>) -> Vec<bool> {
    let mut alone = vec![true; world.spheres.len()];
    for body in world.bodies.list.iter().filter(|b| is_clump(b)) {
        alone[body.spheres()].fill(false);
    }
    alone
}

impl<S: Space, C: ContactLaw, B: BondLaw> Simulation<S, C, B, NoHook> {
    /// A simulation without hooks. Rigid bodies become clumps; their spheres are placed rigidly.
    pub fn new(world: World<S>, contact_law: C, bond_law: B, bonds: Bonds<B>, time_step: f64) -> Self {
        Self::with_hook(world, contact_law, bond_law, bonds, time_step, NoHook)
    }
}

impl<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>> Simulation<S, C, B, H> {
    /// A simulation with a hook.
    pub fn with_hook(
        mut world: World<S>,
        contact_law: C,
        bond_law: B,
        bonds: Bonds<B>,
        time_step: f64,
        hook: H,
    ) -> Self {
        let clumps = Clumps::from_world(&mut world);
        let n = world.spheres.len();
        let integrated_alone = integrated_alone(&world);
        let (inverse_mass, inverse_inertia) = inverse_masses(&world, &integrated_alone);
        let skin = 0.1 * world.spheres.max_radius();
        Self {
            world,
            contact_law,
            bond_law,
            bonds,
            clumps,
            hook,
            guard: Guard::default(),
            contacts: Contacts::new(skin, SelfContact::Exclude),
            time_step,
            integrated_alone,
            inverse_mass,
            inverse_inertia,
            track_orientations: None,
            ledger: LedgerSums::default(),
            owned: vec![true; n],
            forces_ready: false,
            initial_total: None,
            phase_times: PhaseTimes::default(),
            partials: Vec::new(),
            damper_work: DamperWork::default(),
            kick_pending: false,
        }
    }

    /// Sets the Verlet skin (m) and whether spheres of one flexible body may touch.
    pub fn with_contacts(mut self, skin: f64, self_contact: SelfContact) -> Self {
        let walls = std::mem::take(&mut self.contacts.walls);
        self.contacts = Contacts::new(skin, self_contact);
        self.contacts.walls = walls;
        self.forces_ready = false;
        self
    }

    /// Adds a set of walls, each touched through its own law (one type `L` per set; attach several sets for
    /// laws of several types). The walls are placed at the world's time at once and at every step's new
    /// time after the drift. The walls' shapes, motions and laws are not part of a checkpoint, what they
    /// remember is: attach them again to a resumed simulation, in the order they were attached, and each
    /// set takes back its loads, its contacts' tangential history and the work done (bit for bit).
    ///
    /// Panics if the checkpoint resumed holds a state that does not fit this set (another number of walls,
    /// or a history another law wrote); [`Simulation::try_with_walls`] says so instead.
    pub fn with_walls<L: ContactLaw + Clone + 'static>(self, walls: WallSet<L>) -> Self {
        self.try_with_walls(walls).unwrap_or_else(|e| panic!("{e}"))
    }

    /// [`Simulation::with_walls`], or why the resumed checkpoint's state does not fit the set.
    pub fn try_with_walls<L: ContactLaw + Clone + 'static>(
        mut self,
        walls: WallSet<L>,
    ) -> Result<Self, crate::CheckpointError> {
        let (time, spheres) = (self.world.time, self.world.spheres.len());
        self.contacts.walls.attach(Box::new(walls), time, spheres).map_err(crate::CheckpointError::Inconsistent)?;
        Ok(self)
    }

    /// Every wall, in the order attached, with what it received in the last force evaluation (the force on
    /// it, the torque about its reference point, its contacts' energies and the power it delivers).
    pub fn walls(&self) -> impl Iterator<Item = (&Wall, &WallLoad)> {
        self.contacts.walls.groups.iter().flat_map(|group| group.walls().iter().zip(group.loads()))
    }

    /// Work done on the spheres by moving walls since the start, J (booked as `P dt` per contact and step,
    /// summed exactly).
    pub fn wall_work(&self) -> f64 {
        self.contacts.walls.work.value()
    }

    /// The exact sums behind [`Simulation::walls`]'s loads, wall by wall in the same order, and behind
    /// [`Simulation::wall_work`]: on a part of a decomposed domain, its own spheres' share.
    pub fn wall_sums(&self) -> (impl Iterator<Item = &WallLoadSums>, &ExactSum) {
        let loads = self.contacts.walls.groups.iter().flat_map(|group| group.sums().iter());
        (loads, &self.contacts.walls.work)
    }

    /// Sets the blow-up guard.
    pub fn with_guard(mut self, guard: Guard) -> Self {
        self.guard = guard;
        self
    }

    /// Checks, before any step, that every periodic edge of the space holds twice the pair search range
    /// (the largest contact distance plus the Verlet skin), so that each pair has one nearest image: the
    /// check the first neighbour build makes, for a plan to make up front.
    pub fn check_space(&self) -> Result<(), dem_geometry::GeometryError> {
        self.world.space.check_cutoff(self.contacts.search_range(&self.world.spheres.radius))
    }

    /// The time step, s.
    pub fn time_step(&self) -> f64 {
        self.time_step
    }

    /// Wall time per phase of the steps since the start or the last [`Simulation::reset_phase_times`].
    pub fn phase_times(&self) -> &PhaseTimes {
        &self.phase_times
    }

    /// Starts the phase breakdown afresh (after a warm-up, say).
    pub fn reset_phase_times(&mut self) {
        self.phase_times = PhaseTimes::default();
    }

    /// The contacts of the last force evaluation.
    pub fn contacts(&self) -> &Contacts<C> {
        &self.contacts
    }

    /// The touching pairs of the last force evaluation.
    pub fn touching(&self) -> impl Iterator<Item = &ContactRecord> {
        self.contacts.touching()
    }

    /// The energy ledger now (each part an exact sum, rounded once).
    pub fn energy(&self) -> EnergyLedger {
        self.energy_sums().rounded()
    }

    /// The ledger's sums and the global and local kinetic energies (Eqs. 14–15) of the bodies whose spheres
    /// are owned, as exact sums over bodies: on a part of a decomposed domain its share of the whole's.
    pub fn energy_sums(&self) -> EnergySums {
        let s = &self.world.spheres;
        let (mut global_kinetic, mut local_kinetic) = (ExactSum::new(), ExactSum::new());
        for body in self.world.bodies.list.iter().filter(|b| self.owned[b.first]) {
            let energy = rod_energy(s, body, &self.world.space);
            global_kinetic.add(energy.global_kinetic);
            local_kinetic.add(energy.local_kinetic);
        }
        EnergySums { ledger: self.ledger.clone(), global_kinetic, local_kinetic }
    }

    /// Which spheres this simulation owns (all, unless it is a part of a decomposed domain, whose ghosts it
    /// holds beside its own), by index.
    pub fn owned(&self) -> &[bool] {
        &self.owned
    }

    /// Advances the world by `steps` steps; stops at the first error. The same state, ledger and error as
    /// `steps` calls of [`Simulation::step`], to the bit, in fewer passes over the spheres: within the run each
    /// step's second half kick is left to the next step's first pass, but where the guard
    /// looks at the energy, a step's values are not finite, or the run ends. After an error the world is not
    /// meant to be stepped on: where the next step's pass found the last step's kick not finite, the chunks it
    /// had already kicked and drifted are a step ahead of the rest.
    pub fn run(&mut self, steps: u64) -> Result<(), StepError> {
        self.prepare()?;
        let mut times = self.phase_times;
        let mut clock = PhaseClock::start(&mut times);
        let (mut outcome, mut taken) = (Ok(()), 0);
        while taken < steps && outcome.is_ok() {
            taken += 1;
            outcome = self.timed_step(&mut clock, taken < steps);
        }
        times.steps += taken;
        self.phase_times = times;
        outcome
    }

    /// Evaluates the loads at the present state (done once before the first step).
    pub fn prepare(&mut self) -> Result<(), StepError> {
        if !self.forces_ready {
            let mut times = PhaseTimes::default();
            self.contacts.walls.place(self.world.time);
            self.compute_forces(&mut PhaseClock::start(&mut times), None)?;
            self.clumps.gather(&self.world);
            // The first step's first kick (the others are booked with the step before them).
            self.book_contact_dampers(0.5 * self.time_step, false);
            self.forces_ready = true;
            self.initial_total = Some(self.energy().total());
        }
        Ok(())
    }

    /// One velocity-Verlet step.
    pub fn step(&mut self) -> Result<(), StepError> {
        self.prepare()?;
        let mut times = self.phase_times;
        let mut clock = PhaseClock::start(&mut times);
        let outcome = self.timed_step(&mut clock, false);
        times.steps += 1;
        self.phase_times = times;
        outcome
    }

    /// One step; with `may_defer`, its second half kick may be left to the next step's first pass
    /// ([`Simulation::kick_pending`]).
    fn timed_step(&mut self, clock: &mut PhaseClock<'_>, may_defer: bool) -> Result<(), StepError> {
        let drifted = self.drift_half(clock)?;
        self.force_half(clock, drifted, may_defer)
    }

    /// The first part of a step: the space moved to the new time, the first half kick and the drift (of
    /// spheres and clumps), the clock advanced, the walls placed and the hook's `before_forces`. A
    /// decomposed domain refreshes its ghosts after it (and so drops the skin the drift measured).
    pub(crate) fn drift_half(&mut self, clock: &mut PhaseClock<'_>) -> Result<Drifted, StepError> {
        let dt = self.time_step;
        self.hook.advance_space(&mut self.world.space, self.world.time + dt);
        // Only spheres integrated alone are moved by the pass: with clumps, or a hook that moves spheres
        // after it, the list measures its skin itself.
        let measure_skin = self.clumps.list.is_empty() && !self.hook.moves_spheres();
        let pass = if self.kick_pending { Pass::Fused } else { Pass::KickDrift };
        self.kick_pending = false;
        let (finite, skin_top) = self.kick_pass(0.5 * dt, pass, measure_skin)?;
        clock.charge(Phase::Integration);
        let orientations = self.tracks_orientations();
        let finite = self.clumps.first_half(&mut self.world, 0.5 * dt, dt, orientations) && finite;
        clock.charge(Phase::Clumps);
        self.world.time += dt;
        self.world.step += 1;
        self.contacts.walls.place(self.world.time);
        self.hook.before_forces(&mut self.world);
        clock.charge(Phase::Integration);
        Ok(Drifted { finite, skin_top })
    }

    /// The rest of a step after [`Simulation::drift_half`]: the loads at the new positions, the second half
    /// kick, the ledger and the blow-up guard. With `may_defer`, the spheres' second half kick is left to the
    /// next step's first pass where this step's guard would not look at it (the drift and the clumps all
    /// finite, no energy check now): everything else about the step is done here as if it had been applied.
    pub(crate) fn force_half(
        &mut self,
        clock: &mut PhaseClock<'_>,
        drifted: Drifted,
        may_defer: bool,
    ) -> Result<(), StepError> {
        let dt = self.time_step;
        let drifted_finite = drifted.finite;
        // The space and the spheres are where the drift measured them (only then does it measure).
        let skin_used = drifted.skin_top.and_then(|top| {
            let probe = self.contacts.list().skin_probe(&self.world.space, self.world.spheres.len());
            probe.map(|probe| probe.skin_used(top))
        });
        let contact_work = self.compute_forces(clock, skin_used)?;
        // The clumps' kick first: it moves other spheres than the spheres' kick, so the order changes no bit.
        let clumps_finite = self.clumps.second_half(&mut self.world, 0.5 * dt);
        clock.charge(Phase::Clumps);
        let defer = may_defer && drifted_finite && clumps_finite && !self.checks_energy_now();
        let kicked_finite = defer || self.kick_pass(0.5 * dt, Pass::Kick, false)?.0;
        clock.charge(Phase::Integration);
        self.ledger.dissipated_contact.merge(&contact_work);
        self.book_contact_dampers(dt, defer);
        clock.charge(Phase::Integration);
        self.contacts.walls.book_work();
        let checked = self.check(drifted_finite && kicked_finite && clumps_finite);
        self.kick_pending = defer;
        clock.charge(Phase::Integration);
        checked
    }

    /// One pass over the spheres integrated alone ([`Pass`]): a half kick `v += F/m h`, `w += T/J h`, with a
    /// drift also `x += v dt` (wrapped into the cell) and `q <- exp(w dt) q` (when orientations are tracked);
    /// fused, the last step's second half kick first. Clumps are kicked and drifted apart ([`Clumps`]). One
    /// parallel region does all of it: on a small scene each region costs a wake-up of the thread pool.
    ///
    /// With bond dampers the pass books their work over each kick: `v_new = v_old + F h/m`, so the mean
    /// velocity over the kick is `v_old + F h/(2 m)`. A damper across a sheared boundary sees `v_j - J`, so
    /// its work is the spheres' share plus `F_d . J`. The work is summed per body ([`DamperWork`]: the
    /// same bits for any thread or rank count).
    ///
    /// With `measure_skin`, a drift also measures each sphere's displacement since the neighbour list's
    /// build ([`dem_geometry::SkinProbe`]: the numbers the list's own check computes), in a loop over each
    /// chunk while it is in cache, which saves that check a pass over the spheres; only valid if nothing
    /// else moves a sphere before the forces. On a part of a decomposed domain (a list watching only some
    /// spheres) a drift measures the own spheres only. Returns whether every sphere it moved is finite, and
    /// the two largest squared displacements if it measured them; a fused pass that finds the last step's
    /// kick not finite returns that step's error, as the step would have.
    fn kick_pass(&mut self, h: f64, pass: Pass, measure_skin: bool) -> Result<(bool, Option<(f64, f64)>), StepError> {
        let damped = self.bonds.damped();
        let dt = self.time_step;
        let (inverse_mass, inverse_inertia) = (&self.inverse_mass, &self.inverse_inertia);
        let dampers = self.bonds.damper_loads();
        let drift = Drift { dt, space: &self.world.space, turn_orientations: self.tracks_orientations() };
        let s = &mut self.world.spheres;
        let n = s.len();
        let drifts = measure_skin && pass != Pass::Kick;
        let probe = if drifts { self.contacts.list().skin_probe(drift.space, n) } else { None };
        let (owned, own_only) = (&self.owned, !self.contacts.watched.is_empty());
        let (force, torque) = (&s.force, &s.torque);
        // Written only with dampers; sized once (8 bytes per sphere, twice for a fused pass's two kicks).
        let (sphere_work, synced_work) = self.damper_work.scratch(n);
        let loads_of = |range: std::ops::Range<usize>| ChunkLoads {
            force: &force[range.clone()],
            torque: &torque[range.clone()],
            inverse_mass: &inverse_mass[range.clone()],
            inverse_inertia: &inverse_inertia[range.clone()],
            damper_force: if damped { &dampers.force[range.clone()] } else { &[] },
            damper_torque: if damped { &dampers.torque[range] } else { &[] },
        };
        let chunk_of = |chunk: usize, len: usize| chunk * PARALLEL_GRAIN..chunk * PARALLEL_GRAIN + len;
        let measure = |range: std::ops::Range<usize>, positions: &[Vec3]| match &probe {
            Some(probe) => skin_top(probe, drift.space, range.start, positions, own_only.then_some(&owned[..])),
            None => (0.0, 0.0),
        };
        s.velocity
            .par_chunks_mut(PARALLEL_GRAIN)
            .zip(s.angular_velocity.par_chunks_mut(PARALLEL_GRAIN))
            .zip(s.position.par_chunks_mut(PARALLEL_GRAIN).zip(s.orientation.par_chunks_mut(PARALLEL_GRAIN)))
            .zip(sphere_work.par_chunks_mut(PARALLEL_GRAIN).zip(synced_work.par_chunks_mut(PARALLEL_GRAIN)))
            .enumerate()
            .map(|(chunk, (((velocities, angular_velocities), (positions, orientations)), (work, synced)))| {
                let range = chunk_of(chunk, velocities.len());
                let loads = loads_of(range.clone());
                let mut state = ChunkState { velocities, angular_velocities, positions, orientations };
                if pass == Pass::Fused && !kick_chunk::<S>(&mut state, &loads, synced, h, None) {
                    return ChunkOutcome { stopped: true, ..ChunkOutcome::default() };
                }
                let finite = kick_chunk(&mut state, &loads, work, h, (pass != Pass::Kick).then_some(&drift));
                // The skin in a loop of its own over the chunk's positions, still in cache: in the loop of
                // the kick it cost more than a pass of its own over all spheres.
                let top = measure(range, state.positions);
                ChunkOutcome { finite, top, stopped: false }
            })
            .collect_into_vec(&mut self.partials);
        if self.partials.iter().any(|outcome| outcome.stopped) {
            // The last step's second kick left a value that is not finite, or its test a false alarm: find it
            // as that step's guard would have, among the spheres still at the end of that step (the stopped
            // chunks' and the clumps'; every other chunk's kick was finite), else finish the stopped chunks.
            let stopped = |k: usize| self.partials[k / PARALLEL_GRAIN].stopped || inverse_mass[k] == 0.0;
            if let Some(sphere) = (0..n).find(|&k| stopped(k) && !s.is_finite(k)) {
                return Err(non_finite_error(s, sphere, self.world.step, self.world.time));
            }
            for chunk in 0..self.partials.len() {
                if self.partials[chunk].stopped {
                    let range = chunk_of(chunk, PARALLEL_GRAIN.min(n - chunk * PARALLEL_GRAIN));
                    let loads = loads_of(range.clone());
                    let mut state = ChunkState {
                        velocities: &mut s.velocity[range.clone()],
                        angular_velocities: &mut s.angular_velocity[range.clone()],
                        positions: &mut s.position[range.clone()],
                        orientations: &mut s.orientation[range.clone()],
                    };
                    let work = &mut sphere_work[range.clone()];
                    let finite = kick_chunk(&mut state, &loads, work, h, Some(&drift));
                    let top = measure(range, state.positions);
                    self.partials[chunk] = ChunkOutcome { finite, top, stopped: false };
                }
            }
        }
        if damped {
            let fused = pass == Pass::Fused;
            let mut work =
                self.damper_work.total(fused, &self.world.bodies.list, &self.owned, Some(BodyKind::Flexible));
            // The work across sheared boundaries, once per kick.
            work.merge(&dampers.jump_work);
            if fused {
                work.merge(&dampers.jump_work);
            }
            // The dampers' work on the spheres is negative; what they dissipate is its opposite.
            self.ledger.dissipated_bond.merge(&work.negated());
        }
        let finite = self.partials.iter().all(|outcome| outcome.finite);
        let skin_top =
            probe.map(|_| self.partials.iter().fold((0.0, 0.0), |top, outcome| SkinProbe::merge(top, outcome.top)));
        Ok((finite, skin_top))
    }

    /// Books the contact dampers' work on the spheres over `span` of the velocities now: after a step's
    /// second kick, `span = dt` covers that kick and the next step's first, which apply the same loads (for
    /// velocity Verlet, `F_d . (v_old + v_new)/2 h` summed over the two kicks is `F_d . v dt` with `v`
    /// between them; so for a clump, `F_d . V + T_d . w`, which its spheres' velocities sum to).
    /// With `kick_pending`, the spheres' second half kick is still to be applied: the velocities after it are
    /// computed here as the kick computes them.
    fn book_contact_dampers(&mut self, span: f64, kick_pending: bool) {
        if !self.contacts.dampers.is_active() {
            return;
        }
        let pending = kick_pending.then_some(PendingKick {
            h: 0.5 * self.time_step,
            inverse_mass: &self.inverse_mass,
            inverse_inertia: &self.inverse_inertia,
        });
        let work = book_contact_dampers(&self.contacts.dampers, &self.world.spheres, &self.owned, span, pending);
        // The dampers' work on the spheres is negative; what they dissipate is its opposite.
        self.ledger.dissipated_contact.merge(&work.negated());
    }

    /// Whether the spheres' orientations are integrated: only when the bond law reads them (contacts
    /// never do), or when the caller asked ([`Simulation::with_orientations`]). Otherwise they keep the
    /// values they had, at no cost.
    pub fn tracks_orientations(&self) -> bool {
        self.track_orientations.unwrap_or(B::USES_ORIENTATION && !self.bonds.is_empty())
    }

    /// Integrates the spheres' orientations (`true`) or not (`false`) whatever the laws need. The choice is
    /// not part of a checkpoint: set it again on a resumed simulation.
    pub fn with_orientations(mut self, track: bool) -> Self {
        self.track_orientations = Some(track);
        self
    }

    /// Loads at the present state; books the work of the dampers of bonds to clump spheres over the step
    /// (the work of the other bonds' dampers is booked in the kicks) and returns the work dissipated in
    /// contacts over the step.
    fn compute_forces(&mut self, clock: &mut PhaseClock<'_>, skin_used: Option<f64>) -> Result<ExactSum, StepError> {
        self.contacts.update(&self.world, &self.bonds, &self.owned, skin_used)?;
        clock.charge(Phase::Neighbours);
        // The contact sum sets every sphere's load; bonds and body forces add to it.
        let book_dampers = self.contact_law.has_dissipative_forces() || self.contacts.walls.has_dissipative_forces();
        let (mut elastic, mut contact_work) =
            self.contacts.apply(&self.contact_law, &mut self.world, &self.owned, self.time_step, book_dampers);
        if !self.contacts.walls.groups.is_empty() {
            let walls = self.contacts.walls.apply(
                &mut self.world.spheres,
                &self.world.bodies,
                &self.owned,
                self.time_step,
                &mut self.contacts.dampers,
            );
            elastic.merge(&walls.elastic_energy);
            contact_work.merge(&walls.booked_work);
        }
        clock.charge(Phase::Contacts);
        let bond_totals = if self.bonds.is_empty() {
            Default::default()
        } else {
            self.bonds.apply(&self.bond_law, &mut self.world, &self.integrated_alone, &self.owned, self.time_step)
        };
        clock.charge(Phase::Bonds);
        if let Some(g) = self.world.gravity {
            let s = &mut self.world.spheres;
            s.force.par_iter_mut().zip(s.mass.par_iter()).with_min_len(PARALLEL_GRAIN).for_each(|(f, m)| *f += g * *m);
            clock.charge(Phase::Integration);
        }
        self.ledger.contact_elastic = elastic;
        self.ledger.bond_potential = bond_totals.potential_energy;
        self.ledger.dissipated_bond.merge(&bond_totals.clump_damper_work);
        Ok(contact_work)
    }

    /// Whether the guard checks the total energy at the end of this step (which then cannot leave its second
    /// kick to the next step's pass).
    fn checks_energy_now(&self) -> bool {
        self.guard.energy_growth_factor.is_some()
            && self.initial_total.is_some_and(|initial| initial > 0.0)
            && self.world.step.is_multiple_of(self.guard.energy_check_interval.max(1))
    }

    /// The blow-up guard, after a step whose passes found every sphere finite (`all_finite`) or not.
    fn check(&self, all_finite: bool) -> Result<(), StepError> {
        let s = &self.world.spheres;
        if !all_finite && let Some(sphere) = s.first_non_finite() {
            return Err(non_finite_error(s, sphere, self.world.step, self.world.time));
        }
        if let (Some(factor), Some(initial)) = (self.guard.energy_growth_factor, self.initial_total)
            && self.checks_energy_now()
        {
            let energy = self.energy().total();
            let bound = factor * initial;
            if energy.is_nan() || energy > bound {
                return Err(StepError::EnergyGrowth {
                    step: self.world.step,
                    time: self.world.time,
                    energy,
                    bound,
                    initial,
                });
            }
        }
        Ok(())
    }
}

/// The guard's error for `sphere`, the first that is not finite, at `step` and `time`: the first of its
/// position, velocity and angular velocity that is not.
fn non_finite_error(s: &Spheres, sphere: usize, step: u64, time: f64) -> StepError {
    let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
    let quantity = if !finite(&s.position[sphere]) {
        "position"
    } else if !finite(&s.velocity[sphere]) {
        "velocity"
    } else {
        "angular velocity"
    };
    StepError::NonFinite { step, time, sphere, body: s.body[sphere], quantity }
}
