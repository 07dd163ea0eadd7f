//! A simulation decomposed over parts (MPI ranks, or threads in a test): each part steps the bodies it owns
//! and the ghosts around them, and the parts together give the one-part run's bits.
//!
//! One step of a part: the first half kick and drift of its own spheres and clumps ([`Simulation`]'s own);
//! then, in one wait, the ghosts' positions, velocities and spins sent by their owners (ghosts are never
//! integrated) and a gather of three numbers from every part: how far its own spheres have moved since the
//! last refresh, whether its drift was finite, and whether its last step's status has anything to tell (the
//! first non-finite own sphere, the lowest global index winning as on one part; any other failure; the
//! energy sums on the guard's steps), in which case every status is gathered next; then, if the drift could
//! have used up the margin, the parts are refreshed (and the ghosts just received dropped), else the ghosts
//! written; then the loads and the second half kick. A run of `n` steps waits `n + 1` times (the last for
//! its last step's status) and more only on the guard's steps. The refresh comes before the loads: two
//! spheres of different parts, neither the other's ghost, may touch in the very step whose drift uses up the
//! margin.
//! The drift measures the own spheres' displacements since the list's build as it moves them, the exchange
//! the followers' as it writes them, so no pass over the spheres is spent on the list's skin; the
//! displacements since the refresh are bounded from the drift's and what was measured at the list's last
//! build ([`RefreshWatch`]), measured in a pass only when the bound comes near the margin (with clumps,
//! which their own pass moves, the list and the refresh rule measure in passes of their own). When they
//! could have used up the margin, the parts are refreshed (the Verlet list's rule with the margin as its
//! skin, `dem_geometry::verlet`: the two largest displacements apart from the mean shear, whose own drift is
//! along x, an axis never cut, and changes no pair's distance much within the ghost range): cut again from a
//! census of their spheres (rebalanced by sphere count), each part's own bodies, at the drift's positions,
//! sent to the parts that need them (`migrate`: work and memory of one part, not of the whole).
//!
//! What is sampled is summed part by part ([`Distributed::sum`], exact sums, one gather); when the whole is
//! read ([`Distributed::whole`]: a snapshot, a checkpoint), each part hands its own state to all
//! ([`PartState`]) and each assembles the whole; the parts go on as they were.
//!
//! Energies and the ledger are exact sums ([`dem_core::ExactSum`]): each part books its own spheres, rods and
//! the pairs whose first sphere it owns, and the parts' sums add to the whole's bits.

use super::cut::{Cut, DomainError};
use super::migrate::migrate;
use super::part_state::{PartState, assemble};
use super::part_sum::PartSum;
use super::refresh_watch::RefreshWatch;
use super::split::{PartMap, split};
use super::status::{DRIFT_FINITE, REPORT_VALUES, Status, TELLING, step_error};
use super::transport::Transport;
use crate::checkpoint::Checkpoint;
use crate::contacts::ContactRecord;
use crate::error::StepError;
use crate::hooks::StepHook;
use crate::phases::{PhaseClock, PhaseTimes};
use crate::stepper::{Drifted, Simulation};
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::Vec3;
use dem_geometry::{GeometryError, SkinProbe, Space};
use std::time::{Duration, Instant};

/// Values per ghost sphere in an exchange: position, velocity, spin.
const GHOST_VALUES: usize = 9;

/// How far two spheres may close in between two refreshes of the parts (the skin of the ghost range): one
/// largest radius.
fn ghost_margin(spheres: &dem_core::Spheres) -> f64 {
    spheres.max_radius()
}

/// The ghost range of a decomposed run of `world`: a contact's reach (two largest radii) and the margin.
pub fn ghost_range<S: Space>(world: &crate::world::World<S>) -> f64 {
    2.0 * world.spheres.max_radius() + ghost_margin(&world.spheres)
}

/// The cut a decomposed run of `world` on `parts` ranks starts from, or why it cannot start (a domain
/// too thin: [`DomainError::TooThin`] names the most ranks it allows). What `dem run --slurm` checks before
/// it writes a job.
pub fn initial_cut<S: Space>(world: &crate::world::World<S>, parts: usize) -> Result<Cut, DomainError> {
    Cut::balanced(world, parts, ghost_range(world))
}

/// Counters of a decomposed run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DomainStats {
    /// Refreshes so far (migrations and rebalancing).
    pub refreshes: u64,
    /// Spheres this part owns now.
    pub own_spheres: usize,
    /// Ghost spheres it holds now.
    pub ghost_spheres: usize,
    /// The largest part's own spheres over the mean (1 = balanced).
    pub imbalance: f64,
    /// The grid of parts: each axis cut (0 x, 1 y, 2 z) with its parts, most parts first.
    pub grid: Vec<(usize, usize)>,
    /// Bytes this part sent in ghost exchanges so far.
    pub halo_bytes: u64,
    /// Bytes this part sent in the status gathers and refreshes so far (its own share, once per other part).
    pub gather_bytes: u64,
    /// Messages this part sent so far: one per other part with a non-empty ghost list in each exchange, and
    /// one per other part in each gather (status or refresh).
    pub messages: u64,
    /// Wall time in the ghost exchanges with the step's report (the one wait of a step after its drift: a
    /// part that finished its last step first waits here for the slowest).
    pub exchange_time: Duration,
    /// Wall time in the gathers of the steps' statuses (at the end of a run, and on the guard's steps).
    pub gather_time: Duration,
    /// Wall time in the refreshes (the census, the bodies sent, the part built again).
    pub refresh_time: Duration,
    /// Times the whole was assembled (to be read), and the wall time it took.
    pub assemblies: u64,
    pub assembly_time: Duration,
    /// Neighbour-list builds of this part's earlier cuts (see [`Distributed::list_builds`]).
    pub list_builds: usize,
}

impl DomainStats {
    /// The counters since `earlier` (times and totals; the sizes and imbalance are today's).
    pub fn since(&self, earlier: &DomainStats) -> DomainStats {
        DomainStats {
            refreshes: self.refreshes - earlier.refreshes,
            halo_bytes: self.halo_bytes - earlier.halo_bytes,
            gather_bytes: self.gather_bytes - earlier.gather_bytes,
            messages: self.messages - earlier.messages,
            exchange_time: self.exchange_time - earlier.exchange_time,
            gather_time: self.gather_time - earlier.gather_time,
            refresh_time: self.refresh_time - earlier.refresh_time,
            assemblies: self.assemblies - earlier.assemblies,
            assembly_time: self.assembly_time - earlier.assembly_time,
            list_builds: self.list_builds - earlier.list_builds,
            ..self.clone()
        }
    }
}

/// One part of a decomposed simulation (see the module header).
pub struct Distributed<'t, S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>, T: Transport + ?Sized> {
    transport: &'t T,
    contact_law: C,
    bond_law: B,
    hook: H,
    track_orientations: Option<bool>,
    guard: crate::guard::Guard,
    /// The whole when it was last assembled (its constant data, radii, masses, bond constants and body
    /// ranges, are what an assembly writes the parts' states onto).
    whole: Checkpoint<S, C::History, B::State>,
    /// The walls (shapes, motions, laws), attached again to every cut and to the whole's view.
    walls: crate::walls::WallSets,
    part: Simulation<S, C, B, H>,
    map: PartMap,
    /// The ghost range beyond contact: how far two spheres may close in between refreshes, m.
    margin: f64,
    /// The own spheres' displacements since the last refresh.
    watch: RefreshWatch,
    /// The ghost exchange's messages to each part, and from each part (sized at install: fixed between
    /// refreshes), and every part's report (scratch kept across steps, so a step allocates nothing).
    outgoing: Vec<Vec<f64>>,
    incoming: Vec<Vec<f64>>,
    reports: Vec<f64>,
    /// The last step's status, its step and time, until the next gather.
    pending: Option<(Status, u64, f64)>,
    parts: usize,
    view: Option<Simulation<S, C, B, H>>,
    stats: DomainStats,
    phase_times: PhaseTimes,
}

impl<'t, S, C, B, H, T> Distributed<'t, S, C, B, H, T>
where
    S: Space + Clone,
    C: ContactLaw + Clone,
    B: BondLaw + Clone,
    H: StepHook<S> + Clone,
    T: Transport + ?Sized,
{
    /// Decomposes `simulation` (the same on every part: each builds the whole scene) over the transport's
    /// parts, walls and all (each part's own spheres touch them; the walls' sums are exact, so the parts'
    /// add up to the whole's). Its loads are evaluated first if they were not. Refused: a domain too thin
    /// for the parts.
    pub fn new(mut simulation: Simulation<S, C, B, H>, transport: &'t T) -> Result<Self, DomainError> {
        simulation.prepare().map_err(|e| DomainError::Message { rank: transport.rank(), reason: e.to_string() })?;
        let margin = ghost_margin(&simulation.world.spheres);
        // Replaced by the cut's own.
        let watch = RefreshWatch::new(&simulation.world.space, &[], 0.0);
        let mut distributed = Self {
            transport,
            contact_law: simulation.contact_law.clone(),
            bond_law: simulation.bond_law.clone(),
            hook: simulation.hook.clone(),
            track_orientations: Some(simulation.tracks_orientations()),
            guard: simulation.guard,
            whole: simulation.checkpoint(),
            walls: simulation.contacts.walls.clone(),
            part: simulation,
            map: PartMap::default(),
            margin,
            watch,
            outgoing: vec![Vec::new(); transport.parts()],
            incoming: Vec::new(),
            reports: vec![0.0; REPORT_VALUES * transport.parts()],
            pending: None,
            parts: transport.parts(),
            view: None,
            stats: DomainStats::default(),
            phase_times: PhaseTimes::default(),
        };
        distributed.cut()?;
        Ok(distributed)
    }

    /// The ghost range: twice the largest radius (the farthest two touching centres are) plus the margin.
    fn reach(&self) -> f64 {
        // `ghost_range`, with the margin the run started with.
        2.0 * self.whole.world.spheres.max_radius() + self.margin
    }

    /// Cuts this part out of `self.whole` afresh.
    fn cut(&mut self) -> Result<(), DomainError> {
        let cut = Cut::balanced(&self.whole.world, self.parts, self.reach())?;
        let (part, map) = split(&self.whole, &cut, self.transport.rank());
        self.install(part, map)
    }

    /// Makes `part` (with its `map`) this part's simulation.
    fn install(&mut self, part: Checkpoint<S, C::History, B::State>, map: PartMap) -> Result<(), DomainError> {
        let mut simulation =
            Simulation::from_checkpoint(part, self.contact_law.clone(), self.bond_law.clone(), self.hook.clone())
                .map_err(|e| DomainError::Message { rank: self.transport.rank(), reason: e.to_string() })?;
        simulation.track_orientations = self.track_orientations;
        simulation.owned = map.owned.clone();
        // The list is rebuilt when an own sphere or a ghost that follows its owner has used up the skin.
        let mut watched = map.owned.clone();
        map.receives.iter().flatten().for_each(|&k| watched[k as usize] = true);
        simulation.contacts.watched = watched;
        self.attach_walls(&mut simulation)?;
        // Ghosts are not integrated: the kicks skip spheres of zero inverse mass.
        for (k, _) in map.owned.iter().enumerate().filter(|(_, own)| !**own) {
            simulation.inverse_mass[k] = 0.0;
            simulation.inverse_inertia[k] = 0.0;
        }
        self.watch = RefreshWatch::new(&simulation.world.space, &simulation.world.spheres.position, self.reach());
        // The list the part was built with, if any (then at the refresh's own positions).
        self.watch.note_build(&simulation.world.space, simulation.contacts().list(), &simulation.owned);
        let own = map.own_per_part[self.transport.rank()];
        let total: usize = map.own_per_part.iter().sum();
        let mean = total as f64 / self.parts as f64;
        self.stats.own_spheres = own;
        self.stats.grid = map.grid.clone();
        self.stats.ghost_spheres = map.owned.len() - own;
        self.stats.imbalance = map.own_per_part.iter().copied().max().unwrap_or(0) as f64 / mean.max(1.0);
        self.stats.list_builds += self.part.contacts().list().builds();
        self.incoming = map.receives.iter().map(|list| vec![0.0; GHOST_VALUES * list.len()]).collect();
        self.part = simulation;
        self.map = map;
        Ok(())
    }

    /// Attaches the walls to `simulation`, cut or whole, each set with its state from the checkpoint the
    /// simulation was made from.
    fn attach_walls(&self, simulation: &mut Simulation<S, C, B, H>) -> Result<(), DomainError> {
        let (time, spheres) = (simulation.world.time, simulation.world.spheres.len());
        for group in &self.walls.groups {
            simulation
                .contacts
                .walls
                .attach(group.boxed_clone(), time, spheres)
                .map_err(|reason| DomainError::Message { rank: self.transport.rank(), reason })?;
        }
        Ok(())
    }

    /// Counters of the run so far.
    pub fn stats(&self) -> DomainStats {
        self.stats.clone()
    }

    /// This part's own simulation (own bodies and ghosts, local indices).
    pub fn part(&self) -> &Simulation<S, C, B, H> {
        &self.part
    }

    /// The time step, s.
    pub fn time_step(&self) -> f64 {
        self.part.time_step()
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.part.world.step
    }

    /// Wall time per phase of this part's steps (the exchanges, gathers and refreshes apart: [`DomainStats`]).
    pub fn phase_times(&self) -> &PhaseTimes {
        &self.phase_times
    }

    /// Starts the phase breakdown afresh (after a warm-up, say); the counters of [`Distributed::stats`] go on.
    pub fn reset_phase_times(&mut self) {
        self.phase_times = PhaseTimes::default();
    }

    /// Neighbour-list builds of this part so far, over all its cuts.
    pub fn list_builds(&self) -> usize {
        self.stats.list_builds + self.part.contacts().list().builds()
    }

    /// Advances by `steps` steps; stops at the first error (collective: every part calls it with the same
    /// `steps`). Each step's status is gathered with the next step's displacements, so a run of `n` steps
    /// has `n + 1` gathers: one after each drift, one at the end for the last step's status.
    pub fn run(&mut self, steps: u64) -> Result<(), StepError> {
        let ran = (0..steps).try_for_each(|_| self.advance()).and_then(|()| self.settle());
        if ran.is_err() {
            self.pending = None;
        }
        ran
    }

    /// One step of every part (collective: every part calls it): [`Distributed::run`] of one.
    pub fn step(&mut self) -> Result<(), StepError> {
        self.run(1)
    }

    /// One step but the gather of its status, which is left to the next step's gather (or
    /// [`Distributed::settle`]'s): the drift; one gather of every part's displacements since the refresh
    /// (and the last step's status); the parts refreshed if the drift could have used up the margin, else
    /// the ghosts' exchange; then the loads and the second half kick.
    fn advance(&mut self) -> Result<(), StepError> {
        self.view = None;
        let mut times = self.phase_times;
        let mut clock = PhaseClock::start(&mut times);
        // The drift measures the own spheres' displacements, the exchange the followers' as it moves them:
        // the list's skin is the two merged (without the drift's measure, the list measures it itself).
        let drifted = self.part.drift_half(&mut clock);
        let (step, time) = (self.part.world.step, self.part.world.time);
        let moved = self.moved_since_refresh(drifted.as_ref().ok().and_then(|drifted| drifted.skin_top));
        // A drift that is not finite, or a hook after it that left a position so, is the step's error, found
        // after the loads as on one part: it must not start a refresh (the census would fail on one part, not
        // on all).
        let drift_finite =
            drifted.as_ref().is_ok_and(|drifted| drifted.finite) && moved.0.is_finite() && moved.1.is_finite();
        let last = self.pending.take();
        let telling = last.as_ref().is_some_and(|(status, _, _)| !status.is_clean());
        let flags = if drift_finite { DRIFT_FINITE } else { 0 } | if telling { TELLING } else { 0 };
        self.pack_ghosts();
        let exchange = Instant::now();
        let report = [moved.0, moved.1, f64::from(flags)];
        self.transport.exchange_reporting(&self.outgoing, &mut self.incoming, &report, &mut self.reports);
        self.stats.exchange_time += exchange.elapsed();
        let flags = |r: &[f64]| r[2] as u8;
        let reports = || self.reports.chunks_exact(REPORT_VALUES);
        let telling = reports().any(|r| flags(r) & TELLING != 0);
        let all_finite = reports().all(|r| flags(r) & DRIFT_FINITE != 0);
        let moved = reports().fold((0.0, 0.0), |top, r| SkinProbe::merge(top, (r[0], r[1])));
        self.count_gather(8 * REPORT_VALUES);
        if telling {
            // Every part has a last step when one has (they step together).
            let (status, last_step, last_time) = last.expect("a status of the last step");
            self.gather_statuses(&status, last_step, last_time)?;
        }
        let refresh = all_finite && self.watch.used(&self.part.world.space, moved) >= self.margin;
        let drifted = if refresh {
            // Before the loads: a pair of spheres of two parts, neither the other's ghost, may touch once the
            // margin is used up. The new parts' lists are built at the drift's positions; the ghosts just
            // received are dropped (the refresh sends each part its new ghosts from their owners).
            self.refresh().map_err(|e| StepError::Rank {
                step,
                rank: self.transport.rank(),
                message: e.to_string(),
            })?;
            drifted.map(|drifted| Drifted { skin_top: None, ..drifted })
        } else {
            let followers = self.unpack_ghosts();
            drifted.map(|d| Drifted { skin_top: d.skin_top.map(|own| SkinProbe::merge(own, followers)), ..d })
        };
        clock.restart();
        let outcome = drifted.and_then(|drifted| self.part.force_half(&mut clock, drifted, false));
        // A build of the list in this step, in the space it was made in.
        let (part, watch) = (&self.part, &mut self.watch);
        watch.note_build(&part.world.space, part.contacts().list(), part.owned());
        times.steps += 1;
        self.phase_times = times;
        let mut status = Status::default();
        match outcome {
            Ok(()) => {}
            Err(StepError::NonFinite { .. }) => status.non_finite = self.first_non_finite_own(),
            // The part's first in its own order, which is the global one: the lowest over the parts is the
            // one-part run's.
            Err(StepError::Geometry { source: GeometryError::NonFinitePosition { sphere }, .. }) => {
                status.non_finite_position = Some(self.map.sphere[sphere])
            }
            Err(other) => status.failed = Some(other.to_string()),
        }
        let check_energy = self.guard.energy_growth_factor.is_some()
            && step.is_multiple_of(self.guard.energy_check_interval.max(1))
            && self.whole.initial_total.is_some_and(|e| e > 0.0);
        if check_energy {
            status.energy = Some(self.part.energy_sums());
        }
        self.pending = Some((status, step, time));
        Ok(())
    }

    /// Gathers the last step's status, if it has not been (collective): a flag from every part, then every
    /// status if one has something to tell.
    fn settle(&mut self) -> Result<(), StepError> {
        let Some((status, step, time)) = self.pending.take() else {
            return Ok(());
        };
        let gather = Instant::now();
        let flags = if status.is_clean() { 0 } else { TELLING };
        let reports = &mut self.reports[..self.parts];
        self.transport.exchange_reporting(&[], &mut [], &[f64::from(flags)], reports);
        let telling = reports.iter().any(|&r| r as u8 & TELLING != 0);
        self.count_gather(8);
        self.stats.gather_time += gather.elapsed();
        if telling {
            self.gather_statuses(&status, step, time)?;
        }
        Ok(())
    }

    /// Bounds on the two largest squared displacements of own spheres since the last refresh: from
    /// `own_top`, theirs since the list's build (the drift's measure), unless that bound alone would call for
    /// a refresh or there is none (the list was built in this cut's first step, or the drift did not
    /// measure: clumps); then measured exactly, in a pass of its own.
    fn moved_since_refresh(&self, own_top: Option<(f64, f64)>) -> (f64, f64) {
        let (space, positions) = (&self.part.world.space, &self.part.world.spheres.position);
        let list = self.part.contacts().list();
        match own_top.and_then(|top| self.watch.bound(space, list, top)) {
            Some(bound) if self.watch.used(space, bound) < self.margin => bound,
            _ => self.watch.measure(space, positions, self.part.owned()),
        }
    }

    /// The first own sphere (lowest global index) with a non-finite position, velocity or spin.
    fn first_non_finite_own(&self) -> Option<(u32, u8)> {
        let s = &self.part.world.spheres;
        let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
        (0..s.len()).filter(|&k| self.map.owned[k]).find_map(|k| {
            let quantity = if !finite(&s.position[k]) {
                0
            } else if !finite(&s.velocity[k]) {
                1
            } else if !finite(&s.angular_velocity[k]) {
                2
            } else {
                return None;
            };
            Some((self.map.sphere[k], quantity))
        })
    }

    /// Every part's status of step `step` (at `time`), gathered to all, and the error they report, if any.
    fn gather_statuses(&mut self, status: &Status, step: u64, time: f64) -> Result<(), StepError> {
        let gather = Instant::now();
        let bytes = postcard::to_stdvec(status).expect("a status serialises");
        self.count_gather(bytes.len());
        let all = self.transport.all_gather(&bytes);
        self.stats.gather_time += gather.elapsed();
        let statuses = all
            .iter()
            .enumerate()
            .map(|(rank, b)| {
                postcard::from_bytes(b).map_err(|e| StepError::Rank {
                    step,
                    rank,
                    message: format!("unreadable status: {e}"),
                })
            })
            .collect::<Result<Vec<Status>, _>>()?;
        let bodies = &self.whole.world.spheres.body;
        step_error(&statuses, step, time, bodies, &self.guard, self.whole.initial_total)
    }

    /// Books a gather of `bytes` of this part's to every other part.
    fn count_gather(&mut self, bytes: usize) {
        let others = self.parts as u64 - 1;
        self.stats.gather_bytes += bytes as u64 * others;
        self.stats.messages += others;
    }

    /// The position, velocity and spin of each own sphere some other part holds as a ghost, for each part. A
    /// ghost's orientation is not sent: only bonds read orientations, and a ghost has none here.
    fn pack_ghosts(&mut self) {
        let s = &self.part.world.spheres;
        for (list, buffer) in self.map.sends.iter().zip(&mut self.outgoing) {
            buffer.clear();
            for &k in list {
                let k = k as usize;
                buffer.extend_from_slice(s.position[k].as_slice());
                buffer.extend_from_slice(s.velocity[k].as_slice());
                buffer.extend_from_slice(s.angular_velocity[k].as_slice());
            }
        }
        self.stats.halo_bytes += self.outgoing.iter().map(|b| 8 * b.len() as u64).sum::<u64>();
        self.stats.messages += self.outgoing.iter().filter(|b| !b.is_empty()).count() as u64;
    }

    /// Overwrites the position, velocity and spin of every ghost within reach with its owner's, received from
    /// each part. Returns the two largest squared displacements of the ghosts moved since the list's build
    /// (zero without a list).
    fn unpack_ghosts(&mut self) -> (f64, f64) {
        let n = self.part.world.spheres.len();
        let (space, probe) = (&self.part.world.space, self.part.contacts.list().skin_probe(&self.part.world.space, n));
        let mut top = (0.0, 0.0);
        let s = &mut self.part.world.spheres;
        for (list, buffer) in self.map.receives.iter().zip(&self.incoming) {
            for (&k, v) in list.iter().zip(buffer.chunks_exact(GHOST_VALUES)) {
                let k = k as usize;
                s.position[k] = Vec3::new(v[0], v[1], v[2]);
                s.velocity[k] = Vec3::new(v[3], v[4], v[5]);
                s.angular_velocity[k] = Vec3::new(v[6], v[7], v[8]);
                if let Some(probe) = &probe {
                    top = SkinProbe::insert(top, probe.displacement_squared(space, k, &s.position[k]));
                }
            }
        }
        top
    }

    /// The parts cut again and the bodies moved to their new parts (collective; see `migrate`).
    fn refresh(&mut self) -> Result<(), DomainError> {
        let start = Instant::now();
        let part = self.part.checkpoint();
        let migrated = migrate(&part, &self.map, self.reach(), self.transport)?;
        self.stats.gather_bytes += migrated.bytes;
        self.stats.messages += migrated.messages;
        self.install(migrated.part, migrated.map)?;
        self.stats.refreshes += 1;
        self.stats.refresh_time += start.elapsed();
        Ok(())
    }

    /// Every part hands its own state to all, and each assembles the whole into `self.whole`. Returns the
    /// touching records of the whole.
    fn assemble_whole(&mut self) -> Result<Vec<ContactRecord>, DomainError> {
        let start = Instant::now();
        let part = self.part.checkpoint();
        let records = self.part.contacts.touching_records();
        let state = PartState::of(&part, &self.map, &records);
        let bytes = postcard::to_stdvec(&state).expect("a part's state serialises");
        self.count_gather(bytes.len());
        let states = self
            .transport
            .all_gather(&bytes)
            .iter()
            .enumerate()
            .map(|(rank, b)| postcard::from_bytes(b).map_err(|e| DomainError::Message { rank, reason: e.to_string() }))
            .collect::<Result<Vec<PartState<C::History, B::State>>, _>>()?;
        let world = &self.part.world;
        let (whole, records) = assemble(&self.whole, &states, world.time, world.step, world.space.clone());
        self.whole = whole;
        self.stats.assemblies += 1;
        self.stats.assembly_time += start.elapsed();
        Ok(records)
    }

    /// The whole simulation now, the same on every part (collective: every part calls it at the same step).
    /// Built afresh after every step; reading it twice between steps costs nothing.
    pub fn whole(&mut self) -> Result<&Simulation<S, C, B, H>, StepError> {
        if self.view.is_none() {
            let step = self.part.world.step;
            let fail = |rank: usize, message: String| StepError::Rank { step, rank, message };
            let records = self.assemble_whole().map_err(|e| fail(self.transport.rank(), e.to_string()))?;
            let mut view = Simulation::from_checkpoint(
                self.whole.clone(),
                self.contact_law.clone(),
                self.bond_law.clone(),
                self.hook.clone(),
            )
            .map_err(|e| fail(self.transport.rank(), e.to_string()))?;
            view.track_orientations = self.track_orientations;
            self.attach_walls(&mut view).map_err(|e| fail(self.transport.rank(), e.to_string()))?;
            if !view.contacts.install_records(&records) {
                return Err(fail(self.transport.rank(), "a touching pair is missing from the whole's list".into()));
            }
            self.view = Some(view);
        }
        Ok(self.view.as_ref().expect("just built"))
    }

    /// `of` each part's simulation, merged over the parts in rank order (collective: one gather); the same
    /// on every part, and, for a [`PartSum`] of exact sums, the same bits as `of` the whole.
    pub fn sum<R: PartSum>(&mut self, of: impl FnOnce(&Simulation<S, C, B, H>) -> R) -> Result<R, StepError> {
        let step = self.part.world.step;
        let mine = of(&self.part);
        let bytes = postcard::to_stdvec(&mine).expect("a part's sum serialises");
        self.count_gather(bytes.len());
        let gather = Instant::now();
        let all = self.transport.all_gather(&bytes);
        self.stats.gather_time += gather.elapsed();
        let mut sum: Option<R> = None;
        for (rank, bytes) in all.iter().enumerate() {
            let part: R = postcard::from_bytes(bytes).map_err(|e| StepError::Rank {
                step,
                rank,
                message: format!("unreadable sum: {e}"),
            })?;
            match &mut sum {
                None => sum = Some(part),
                Some(sum) => sum.merge(&part),
            }
        }
        Ok(sum.unwrap_or(mine))
    }

    /// The whole as a checkpoint (collective), to resume on any number of parts.
    pub fn checkpoint(&mut self) -> Result<Checkpoint<S, C::History, B::State>, StepError> {
        self.whole()?;
        Ok(self.whole.clone())
    }
}
