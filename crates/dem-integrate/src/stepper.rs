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
use crate::clump::{Clumps, is_clump};
use crate::contacts::{ContactRecord, Contacts, SelfContact};
use crate::damper_work::{DamperWork, book_contact_dampers};
use crate::energy::LedgerSums;
use crate::energy::{EnergyLedger, rod_energy};
use crate::error::StepError;
use crate::guard::Guard;
use crate::hooks::{NoHook, StepHook};
use crate::phases::{Phase, PhaseClock, PhaseTimes};
use crate::rotation::turn;
use crate::walls::{WallLoad, WallSet};
use crate::world::World;
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::{BodyKind, ExactSum, Vec3};
use dem_geometry::{Space, Wall};
use rayon::prelude::*;

/// Spheres per parallel task in the kicks and drifts: below this, splitting costs more than it saves.
const PARALLEL_GRAIN: usize = 1024;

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
    /// Per-chunk results of a kick pass: whether all was finite (scratch, so a step allocates nothing).
    pub(crate) partials: Vec<bool>,
    /// Scratch of a kick pass with bond dampers: each sphere's damper work over the kick, J, then the exact
    /// sums of chunks of bodies.
    pub(crate) damper_work: DamperWork,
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
    /// time after the drift. Walls are not part of a checkpoint: attach them again to a resumed simulation
    /// (the loads it resumes with already include them; the tangential history of wall contacts starts
    /// afresh, so a resumed run with frictional walls is not bit-identical to the uninterrupted one).
    pub fn with_walls<L: ContactLaw + Clone + 'static>(mut self, mut walls: WallSet<L>) -> Self {
        walls.place(self.world.time);
        self.contacts.walls.groups.push(Box::new(walls));
        self
    }

    /// Every wall, in the order attached, with what it received in the last force evaluation (the force on
    /// it, the torque about its reference point, its contacts' energies and the power it delivers).
    pub fn walls(&self) -> impl Iterator<Item = (&Wall, &WallLoad)> {
        self.contacts.walls.groups.iter().flat_map(|group| group.walls().iter().zip(group.loads()))
    }

    /// Work done on the spheres by moving walls since the start, J (booked as `P dt` per step).
    pub fn wall_work(&self) -> f64 {
        self.contacts.walls.work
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
        let (global_kinetic, local_kinetic) = self.kinetic_sums();
        self.ledger.rounded(global_kinetic.value(), local_kinetic.value())
    }

    /// The global and local kinetic energies (Eqs. 14–15) of the bodies whose spheres are owned, as exact sums
    /// over bodies.
    pub(crate) fn kinetic_sums(&self) -> (ExactSum, ExactSum) {
        let s = &self.world.spheres;
        let (mut global_kinetic, mut local_kinetic) = (ExactSum::new(), ExactSum::new());
        for body in self.world.bodies.list.iter().filter(|b| self.owned[b.first]) {
            let energy = rod_energy(s, body, &self.world.space);
            global_kinetic.add(energy.global_kinetic);
            local_kinetic.add(energy.local_kinetic);
        }
        (global_kinetic, local_kinetic)
    }

    /// Advances the world by `steps` steps; stops at the first error.
    pub fn run(&mut self, steps: u64) -> Result<(), StepError> {
        (0..steps).try_for_each(|_| self.step())
    }

    /// Evaluates the loads at the present state (done once before the first step).
    pub fn prepare(&mut self) -> Result<(), StepError> {
        if !self.forces_ready {
            let mut times = PhaseTimes::default();
            self.contacts.walls.place(self.world.time);
            self.compute_forces(&mut PhaseClock::start(&mut times))?;
            self.clumps.gather(&self.world);
            // The first step's first kick (the others are booked with the step before them).
            self.book_contact_dampers(0.5 * self.time_step);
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
        let outcome = self.timed_step(&mut clock);
        times.steps += 1;
        self.phase_times = times;
        outcome
    }

    fn timed_step(&mut self, clock: &mut PhaseClock<'_>) -> Result<(), StepError> {
        let drifted_finite = self.drift_half(clock);
        self.force_half(clock, drifted_finite)
    }

    /// The first part of a step: the space moved to the new time, the first half kick and the drift (of
    /// spheres and clumps), the clock advanced, the walls placed and the hook's `before_forces`. Returns
    /// whether every sphere moved is finite. A decomposed domain refreshes its ghosts after it.
    pub(crate) fn drift_half(&mut self, clock: &mut PhaseClock<'_>) -> bool {
        let dt = self.time_step;
        self.hook.advance_space(&mut self.world.space, self.world.time + dt);
        let drifted_finite = self.kick_pass(0.5 * dt, Some(dt));
        clock.charge(Phase::Integration);
        let orientations = self.tracks_orientations();
        let drifted_finite = self.clumps.first_half(&mut self.world, 0.5 * dt, dt, orientations) && drifted_finite;
        clock.charge(Phase::Clumps);
        self.world.time += dt;
        self.world.step += 1;
        self.contacts.walls.place(self.world.time);
        self.hook.before_forces(&mut self.world);
        clock.charge(Phase::Integration);
        drifted_finite
    }

    /// The rest of a step after [`Simulation::drift_half`]: the loads at the new positions, the second half
    /// kick, the ledger and the blow-up guard.
    pub(crate) fn force_half(&mut self, clock: &mut PhaseClock<'_>, drifted_finite: bool) -> Result<(), StepError> {
        let dt = self.time_step;
        let contact_work = self.compute_forces(clock)?;
        let kicked_finite = self.kick_pass(0.5 * dt, None);
        clock.charge(Phase::Integration);
        let clumps_finite = self.clumps.second_half(&mut self.world, 0.5 * dt);
        clock.charge(Phase::Clumps);
        self.ledger.dissipated_contact.merge(&contact_work);
        self.book_contact_dampers(dt);
        clock.charge(Phase::Integration);
        self.contacts.walls.work += self.contacts.walls.power * dt;
        let checked = self.check(drifted_finite && kicked_finite && clumps_finite);
        clock.charge(Phase::Integration);
        checked
    }

    /// One pass over the spheres integrated alone: a half kick `v += F/m h`, `w += T/J h`, then, when
    /// `drift` is `Some(dt)`, the drift `x += v dt` (wrapped into the cell) and `q <- exp(w dt) q` (when
    /// orientations are tracked). Clumps are kicked and drifted apart ([`Clumps`]). One parallel region does
    /// all of it: on a small scene each region costs a wake-up of the thread pool.
    ///
    /// With bond dampers the pass first books their work over the kick: `v_new = v_old + F h/m`, so the mean
    /// velocity over the kick is `v_old + F h/(2 m)`. A damper across a sheared boundary sees `v_j - J`, so
    /// its work is the spheres' share plus `F_d . J`. The work is summed per body ([`DamperWork`]: the
    /// same bits for any thread or rank count). Returns whether every sphere it moved is finite.
    fn kick_pass(&mut self, h: f64, drift: Option<f64>) -> bool {
        let damped = self.bonds.damped();
        let track_orientations = self.tracks_orientations();
        let (inverse_mass, inverse_inertia) = (&self.inverse_mass, &self.inverse_inertia);
        let dampers = self.bonds.damper_loads();
        let space = &self.world.space;
        let s = &mut self.world.spheres;
        let (force, torque) = (&s.force, &s.torque);
        // Written only with dampers; sized once (8 bytes per sphere).
        let sphere_work = &mut self.damper_work.per_sphere;
        if sphere_work.len() != s.len() {
            sphere_work.resize(s.len(), 0.0);
        }
        s.velocity
            .par_chunks_mut(PARALLEL_GRAIN)
            .zip(s.angular_velocity.par_chunks_mut(PARALLEL_GRAIN))
            .zip(s.position.par_chunks_mut(PARALLEL_GRAIN).zip(s.orientation.par_chunks_mut(PARALLEL_GRAIN)))
            .zip(sphere_work.par_chunks_mut(PARALLEL_GRAIN))
            .enumerate()
            .map(|(chunk, (((velocities, angular_velocities), (positions, orientations)), work))| {
                let n = velocities.len();
                let range = chunk * PARALLEL_GRAIN..chunk * PARALLEL_GRAIN + n;
                let (force, torque) = (&force[range.clone()], &torque[range.clone()]);
                let (inverse_mass, inverse_inertia) = (&inverse_mass[range.clone()], &inverse_inertia[range.clone()]);
                let (damper_force, damper_torque) =
                    if damped { (&dampers.force[range.clone()], &dampers.torque[range]) } else { (&[][..], &[][..]) };
                let mut all_finite = true;
                for k in 0..n {
                    if inverse_mass[k] == 0.0 {
                        if damped {
                            work[k] = 0.0;
                        }
                        continue;
                    }
                    // The sphere's state in registers: read once, written once.
                    let (mut v, mut w) = (velocities[k], angular_velocities[k]);
                    let dv = force[k] * (h * inverse_mass[k]);
                    let dw = torque[k] * (h * inverse_inertia[k]);
                    if damped {
                        let power = damper_force[k].dot(&(v + dv * 0.5)) + damper_torque[k].dot(&(w + dw * 0.5));
                        work[k] = power * h;
                    }
                    v += dv;
                    w += dw;
                    // Finite in one test without branches: a sum of finite values is finite unless it
                    // overflows, and a false alarm only makes `check` look at every sphere itself. A kick
                    // moves no sphere, so only a drift checks positions.
                    let mut sum = 0.0;
                    if let Some(dt) = drift {
                        let mut x = positions[k] + v * dt;
                        space.wrap(&mut x, &mut v);
                        positions[k] = x;
                        sum = x.x + x.y + x.z;
                        if track_orientations {
                            orientations[k] = turn(&orientations[k], &w, dt);
                        }
                    }
                    sum += (v.x + v.y + v.z) + (w.x + w.y + w.z);
                    velocities[k] = v;
                    angular_velocities[k] = w;
                    all_finite &= sum.is_finite();
                }
                all_finite
            })
            .collect_into_vec(&mut self.partials);
        if damped {
            let mut work = dampers.jump_work.clone();
            work.merge(&self.damper_work.total(&self.world.bodies.list, &self.owned, Some(BodyKind::Flexible)));
            // The dampers' work on the spheres is negative; what they dissipate is its opposite.
            self.ledger.dissipated_bond.merge(&work.negated());
        }
        self.partials.iter().all(|&finite| finite)
    }

    /// Books the contact dampers' work on the spheres over `span` of the velocities now: after a step's
    /// second kick, `span = dt` covers that kick and the next step's first, which apply the same loads (for
    /// velocity Verlet, `F_d . (v_old + v_new)/2 h` summed over the two kicks is `F_d . v dt` with `v`
    /// between them; so for a clump, `F_d . V + T_d . w`, which its spheres' velocities sum to).
    fn book_contact_dampers(&mut self, span: f64) {
        if !self.contacts.dampers.is_active() {
            return;
        }
        let work = book_contact_dampers(&self.contacts.dampers, &self.world.spheres, &self.owned, span);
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
    fn compute_forces(&mut self, clock: &mut PhaseClock<'_>) -> Result<ExactSum, StepError> {
        self.contacts.update(&self.world, &self.bonds)?;
        clock.charge(Phase::Neighbours);
        // The contact sum sets every sphere's load; bonds and body forces add to it.
        let book_dampers = self.contact_law.has_dissipative_forces() || self.contacts.walls.has_dissipative_forces();
        let (mut elastic, mut contact_work) =
            self.contacts.apply(&self.contact_law, &mut self.world, &self.owned, self.time_step, book_dampers);
        if !self.contacts.walls.groups.is_empty() {
            let walls = self.contacts.walls.apply(
                &mut self.world.spheres,
                &self.world.bodies,
                self.time_step,
                &mut self.contacts.dampers,
            );
            elastic.add(walls.elastic_energy);
            contact_work.add(walls.booked_power * self.time_step);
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

    /// The blow-up guard, after a step whose passes found every sphere finite (`all_finite`) or not.
    fn check(&self, all_finite: bool) -> Result<(), StepError> {
        let s = &self.world.spheres;
        let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
        if !all_finite && let Some(sphere) = s.first_non_finite() {
            let quantity = if !finite(&s.position[sphere]) {
                "position"
            } else if !finite(&s.velocity[sphere]) {
                "velocity"
            } else {
                "angular velocity"
            };
            return Err(StepError::NonFinite {
                step: self.world.step,
                time: self.world.time,
                sphere,
                body: s.body[sphere],
                quantity,
            });
        }
        if let (Some(factor), Some(initial)) = (self.guard.energy_growth_factor, self.initial_total)
            && self.world.step.is_multiple_of(self.guard.energy_check_interval.max(1))
            && initial > 0.0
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
