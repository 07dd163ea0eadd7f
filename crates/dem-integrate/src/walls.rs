//! Walls in the step: every sphere against every wall of a [`WallSet`], through the set's contact law, with
//! the wall as a body of infinite mass whose surface moves by its prescribed motion.
//!
//! For sphere `i` (centre `x`, radius `r`, velocity `v`, spin `w`, body mass `m_b`) touching wall `W`
//! ([`Wall::contact`]: overlap `delta`, normal `n` from the wall, contact point `c`, equivalent radius `R_e`)
//! the law sees the [`ContactGeometry`] of a pair whose other side is the wall: `R* = R_e`, `m* = m_b`
//! (the reduced mass with an infinite mass), branch vectors `b_i = c - x` and `b_W = c - p_W` (`p_W` the
//! wall's reference point, the origin of its pose now), relative velocity `v + w x b_i - u_W(c)` with
//! `u_W` the wall's surface velocity, relative spin `w - w_W`, mean spin `(w + w_W)/2`. The law's force
//! `F` acts on the sphere; the wall receives `-F` at `c`, so its torque about `p_W` is the law's
//! `b_W x (-F) - C`. A moving wall does work on the spheres at the rate `F . u_W(c) + C . w_W`. The law's
//! dissipative force is added to the sphere's dashpot loads, whose work the stepper books over the kicks;
//! the evaluation books the rest of the loss and that force's work against the surface, `F_d . u_W(c)`.
//!
//! Each wall has its own law value (its own material), all of one type `L`, monomorphised; a scene with
//! laws of several types attaches several sets. Tangential history is kept per (sphere, wall) pair, in a
//! dense sphere-major table, only when `L::KEEPS_HISTORY` (otherwise the table holds `()`s and costs
//! nothing). The spheres are visited in parallel in fixed chunks; each sphere adds its walls' loads in
//! wall order, and the per-wall sums are exact ([`WallLoadSums`]): bit-identical for any thread count and
//! for any cut into parts (a part's ghosts, `owned` false, touch no wall there: their owner books them).
//! What the walls remember goes into a checkpoint ([`WallsCheckpoint`]).

use crate::damper_work::{ContactDampers, DissipativeLoad};
pub use crate::wall_load::WallTotals;
pub use crate::wall_load::{WallLoad, WallLoadSums};
use crate::wall_state::{WallGroupCheckpoint, WallHistory, WallsCheckpoint};
use dem_contact::{ContactGeometry, ContactLaw};
use dem_core::{Bodies, ExactSum, Spheres};
use dem_geometry::Wall;
use rayon::prelude::*;

/// Spheres per chunk of the wall pass (fixed, so that the per-wall sums are the same for any thread count).
const SPHERE_CHUNK: usize = 512;

/// Walls that share a contact-law type, each with its own law value, and what they remember.
#[derive(Clone, Debug)]
pub struct WallSet<L: ContactLaw> {
    walls: Vec<Wall>,
    laws: Vec<L>,
    /// History of pair (sphere `k`, wall `w`) at `k * walls.len() + w`.
    history: Vec<L::History>,
    /// Each wall's sums of the last evaluation, and the same rounded.
    sums: Vec<WallLoadSums>,
    loads: Vec<WallLoad>,
    /// Per-chunk, per-wall sums of the last evaluation (scratch, so that a step allocates nothing).
    partials: Vec<WallLoadSums>,
    /// Body mass of each sphere.
    body_mass: Vec<f64>,
}

impl<L: ContactLaw> Default for WallSet<L> {
    fn default() -> Self {
        Self::new()
    }
}

impl<L: ContactLaw> WallSet<L> {
    /// No walls.
    pub fn new() -> Self {
        Self {
            walls: Vec::new(),
            laws: Vec::new(),
            history: Vec::new(),
            sums: Vec::new(),
            loads: Vec::new(),
            partials: Vec::new(),
            body_mass: Vec::new(),
        }
    }

    /// The set with one more wall, touched through `law`.
    pub fn with(mut self, wall: Wall, law: L) -> Self {
        self.push(wall, law);
        self
    }

    /// Adds a wall, touched through `law`.
    pub fn push(&mut self, wall: Wall, law: L) {
        self.walls.push(wall);
        self.laws.push(law);
        self.sums.push(WallLoadSums::default());
        self.loads.push(WallLoad::default());
        self.history.clear();
    }

    /// The walls, in the order they were added.
    pub fn walls(&self) -> &[Wall] {
        &self.walls
    }

    /// Each wall's law.
    pub fn laws(&self) -> &[L] {
        &self.laws
    }

    /// What each wall received in the last evaluation.
    pub fn loads(&self) -> &[WallLoad] {
        &self.loads
    }

    /// Number of walls.
    pub fn len(&self) -> usize {
        self.walls.len()
    }

    /// Whether there are no walls.
    pub fn is_empty(&self) -> bool {
        self.walls.is_empty()
    }

    /// Places every wall where its motion has it at `time`.
    pub fn place(&mut self, time: f64) {
        self.walls.iter_mut().for_each(|wall| wall.place(time));
    }

    /// Each wall's exact sums of the last evaluation.
    pub fn sums(&self) -> &[WallLoadSums] {
        &self.sums
    }

    /// Adds every wall's loads to the spheres' forces and torques (`bodies` give each sphere's body mass)
    /// of the spheres marked `owned`, and their dashpot loads to `dampers` (each sphere's force and moment)
    /// when given; returns the sums over the walls.
    pub fn apply(
        &mut self,
        spheres: &mut Spheres,
        bodies: &Bodies,
        owned: &[bool],
        time_step: f64,
        dampers: Option<&mut Vec<Vec<DissipativeLoad>>>,
    ) -> WallTotals {
        let (n, count) = (spheres.len(), self.walls.len());
        if count == 0 || n == 0 {
            return WallTotals::default();
        }
        if self.body_mass.len() != n {
            self.body_mass = vec![0.0; n];
            for body in &bodies.list {
                let mass = body.mass(spheres);
                self.body_mass[body.spheres()].fill(mass);
            }
        }
        if self.history.len() != n * count {
            self.history.clear();
            self.history.resize(n * count, L::History::default());
        }
        let chunks = n.div_ceil(SPHERE_CHUNK);
        self.partials.resize(chunks * count, WallLoadSums::default());
        let (walls, laws, body_mass) = (&self.walls, &self.laws, &self.body_mass);
        let s = spheres;
        let (position, velocity, angular_velocity, radius) = (&s.position, &s.velocity, &s.angular_velocity, &s.radius);
        // Only a law with dissipative forces adds to the dampers' loads.
        let mut dampers = dampers.filter(|_| laws.iter().any(|law| law.has_dissipative_forces()));
        if let Some(lists) = &mut dampers {
            lists.resize_with(chunks, Vec::new);
        }
        let chunk_loads = |chunk: usize,
                           forces: &mut [dem_core::Vec3],
                           torques: &mut [dem_core::Vec3],
                           history: &mut [L::History],
                           sums: &mut [WallLoadSums],
                           mut dissipative: Option<&mut Vec<DissipativeLoad>>| {
            sums.iter_mut().for_each(WallLoadSums::clear);
            if let Some(list) = &mut dissipative {
                list.clear();
            }
            for (offset, (force, torque)) in forces.iter_mut().zip(torques.iter_mut()).enumerate() {
                let k = chunk * SPHERE_CHUNK + offset;
                if !owned[k] {
                    continue;
                }
                let pairs = history[offset * count..(offset + 1) * count].iter_mut();
                for (((wall, law), pair_history), sum) in walls.iter().zip(laws).zip(pairs).zip(sums.iter_mut()) {
                    let Some(contact) = wall.contact(&position[k], radius[k]) else {
                        *pair_history = L::History::default();
                        continue;
                    };
                    let surface_velocity = wall.surface_velocity(&contact.contact_point);
                    let wall_spin = wall.angular_velocity();
                    let branch_i = contact.contact_point - position[k];
                    let geometry = ContactGeometry {
                        overlap: contact.overlap,
                        normal: contact.normal,
                        branch_i,
                        branch_j: contact.contact_point - wall.pose().position,
                        effective_radius: contact.effective_radius,
                        effective_mass: body_mass[k],
                        relative_velocity: velocity[k] + angular_velocity[k].cross(&branch_i) - surface_velocity,
                        relative_angular_velocity: angular_velocity[k] - wall_spin,
                        mean_angular_velocity: 0.5 * (angular_velocity[k] + wall_spin),
                        time_step,
                    };
                    let response = law.evaluate(&geometry, pair_history);
                    *force += response.force;
                    *torque += response.torque_i(&geometry);
                    // With the dampers' work on the sphere booked over the kicks, the evaluation books the
                    // rest: `P + F_d . v_rel` (the springs' loss) plus `F_d . u_W`, the damper's work
                    // against the wall's surface, which the sphere's velocity does not show.
                    let booked_power = if let Some(list) = &mut dissipative {
                        list.push(DissipativeLoad {
                            sphere: k as u32,
                            force: response.dissipative_force,
                            torque: branch_i.cross(&response.dissipative_force),
                        });
                        response.dissipation_power
                            + response.dissipative_force.dot(&(geometry.relative_velocity + surface_velocity))
                    } else {
                        response.dissipation_power
                    };
                    let share = WallLoad {
                        force: -response.force,
                        torque: response.torque_j(&geometry),
                        elastic_energy: response.elastic_energy,
                        dissipation_power: response.dissipation_power,
                        booked_power,
                        power: response.force.dot(&surface_velocity) + response.couple.dot(&wall_spin),
                        touching: 1,
                    };
                    sum.add(&share, time_step);
                }
            }
        };
        let passes = s
            .force
            .par_chunks_mut(SPHERE_CHUNK)
            .zip(s.torque.par_chunks_mut(SPHERE_CHUNK))
            .zip(self.history.par_chunks_mut(SPHERE_CHUNK * count))
            .zip(self.partials.par_chunks_mut(count))
            .enumerate();
        match dampers {
            Some(lists) => {
                passes.zip(lists.par_iter_mut()).for_each(|((chunk, (((forces, torques), history), sums)), list)| {
                    chunk_loads(chunk, forces, torques, history, sums, Some(list))
                })
            }
            None => passes.for_each(|(chunk, (((forces, torques), history), sums))| {
                chunk_loads(chunk, forces, torques, history, sums, None)
            }),
        }
        let mut total = WallTotals::default();
        for (w, (sums, load)) in self.sums.iter_mut().zip(self.loads.iter_mut()).enumerate() {
            sums.clear();
            for chunk in 0..chunks {
                let partial = &self.partials[chunk * count + w];
                if !partial.is_empty() {
                    sums.merge(partial);
                }
            }
            *load = sums.rounded();
            total.add(sums);
        }
        total
    }

    /// What the set remembers and received last, as data: histories other than the default one, of the
    /// spheres marked `owned`.
    pub fn checkpoint(&self, owned: &[bool]) -> WallGroupCheckpoint {
        let count = self.walls.len();
        let mut history = Vec::new();
        if L::KEEPS_HISTORY && count > 0 {
            let untouched = postcard::to_stdvec(&L::History::default()).expect("a history serialises");
            for (k, pairs) in self.history.chunks_exact(count).enumerate().filter(|(k, _)| owned[*k]) {
                for (wall, h) in pairs.iter().enumerate() {
                    let bytes = postcard::to_stdvec(h).expect("a history serialises");
                    if bytes != untouched {
                        history.push(WallHistory { sphere: k as u32, wall: wall as u32, history: bytes });
                    }
                }
            }
        }
        WallGroupCheckpoint { loads: self.sums.clone(), history }
    }

    /// Takes back the state of [`WallSet::checkpoint`] for `spheres` spheres, or says why it does not fit.
    pub fn restore(&mut self, state: &WallGroupCheckpoint, spheres: usize) -> Result<(), String> {
        let count = self.walls.len();
        if state.loads.len() != count {
            return Err(format!("a set of {count} walls cannot take the state of {}", state.loads.len()));
        }
        self.sums = state.loads.clone();
        self.loads = self.sums.iter().map(WallLoadSums::rounded).collect();
        self.body_mass.clear();
        self.history.clear();
        self.history.resize(spheres * count, L::History::default());
        for h in &state.history {
            let (k, w) = (h.sphere as usize, h.wall as usize);
            if k >= spheres || w >= count {
                return Err(format!("a history of sphere {k} and wall {w} ({spheres} spheres, {count} walls)"));
            }
            self.history[k * count + w] = postcard::from_bytes(&h.history)
                .map_err(|e| format!("the history of sphere {k} and wall {w} cannot be read: {e}"))?;
        }
        Ok(())
    }
}

/// A set of walls as the stepper holds it: one dynamic call per set and step (never per pair), so that a
/// simulation can hold sets of different law types without a type parameter per set.
pub trait WallGroup: Send + Sync {
    /// Places the walls at `time`.
    fn place(&mut self, time: f64);
    /// Adds the walls' loads to the spheres, and their dashpot loads to `dampers` when given (as
    /// [`WallSet::apply`]); returns their sums.
    fn apply(
        &mut self,
        spheres: &mut Spheres,
        bodies: &Bodies,
        owned: &[bool],
        time_step: f64,
        dampers: Option<&mut Vec<Vec<DissipativeLoad>>>,
    ) -> WallTotals;
    /// What the set remembers and received last ([`WallSet::checkpoint`]).
    fn checkpoint(&self, owned: &[bool]) -> WallGroupCheckpoint;
    /// Takes back such a state ([`WallSet::restore`]).
    fn restore(&mut self, state: &WallGroupCheckpoint, spheres: usize) -> Result<(), String>;
    /// Whether any wall's law has dampers.
    fn has_dissipative_forces(&self) -> bool;
    /// The walls.
    fn walls(&self) -> &[Wall];
    /// Their loads in the last evaluation.
    fn loads(&self) -> &[WallLoad];
    /// Their loads' exact sums in the last evaluation (a part of a decomposed domain: its own spheres').
    fn sums(&self) -> &[WallLoadSums];
    /// A copy, boxed.
    fn boxed_clone(&self) -> Box<dyn WallGroup>;
}

impl<L: ContactLaw + Clone + 'static> WallGroup for WallSet<L> {
    fn place(&mut self, time: f64) {
        WallSet::place(self, time);
    }

    fn apply(
        &mut self,
        spheres: &mut Spheres,
        bodies: &Bodies,
        owned: &[bool],
        time_step: f64,
        dampers: Option<&mut Vec<Vec<DissipativeLoad>>>,
    ) -> WallTotals {
        WallSet::apply(self, spheres, bodies, owned, time_step, dampers)
    }

    fn checkpoint(&self, owned: &[bool]) -> WallGroupCheckpoint {
        WallSet::checkpoint(self, owned)
    }

    fn restore(&mut self, state: &WallGroupCheckpoint, spheres: usize) -> Result<(), String> {
        WallSet::restore(self, state, spheres)
    }

    fn has_dissipative_forces(&self) -> bool {
        self.laws.iter().any(|law| law.has_dissipative_forces())
    }

    fn walls(&self) -> &[Wall] {
        &self.walls
    }

    fn loads(&self) -> &[WallLoad] {
        &self.loads
    }

    fn sums(&self) -> &[WallLoadSums] {
        WallSet::sums(self)
    }

    fn boxed_clone(&self) -> Box<dyn WallGroup> {
        Box::new(self.clone())
    }
}

/// Every wall set of a simulation, and the work the moving walls have done on the spheres. Empty, it
/// costs nothing: no pass over the spheres.
#[derive(Default)]
pub(crate) struct WallSets {
    pub groups: Vec<Box<dyn WallGroup>>,
    /// Work done on the spheres by the walls so far, J (each contact's `P dt`, summed exactly).
    pub work: ExactSum,
    /// The walls' work over the step of the last evaluation, J, booked by [`WallSets::book_work`].
    pub step_work: ExactSum,
    /// The state of a checkpoint this simulation resumed, for the sets attached again.
    pub resumed: WallsCheckpoint,
}

impl Clone for WallSets {
    fn clone(&self) -> Self {
        Self {
            groups: self.groups.iter().map(|g| g.boxed_clone()).collect(),
            work: self.work.clone(),
            step_work: self.step_work.clone(),
            resumed: self.resumed.clone(),
        }
    }
}

impl std::fmt::Debug for WallSets {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let walls: Vec<&Wall> = self.groups.iter().flat_map(|g| g.walls()).collect();
        f.debug_struct("WallSets").field("walls", &walls).field("work", &self.work).finish()
    }
}

impl WallSets {
    /// Places every wall at `time`.
    pub fn place(&mut self, time: f64) {
        self.groups.iter_mut().for_each(|g| g.place(time));
    }

    /// Whether any set's law has dampers.
    pub fn has_dissipative_forces(&self) -> bool {
        self.groups.iter().any(|g| g.has_dissipative_forces())
    }

    /// Attaches one more set (placed at `time`), with its state from the checkpoint resumed, if any, for
    /// `spheres` spheres.
    pub fn attach(&mut self, mut group: Box<dyn WallGroup>, time: f64, spheres: usize) -> Result<(), String> {
        group.place(time);
        if let Some(state) = self.resumed.groups.get(self.groups.len()) {
            group.restore(state, spheres).map_err(|e| format!("wall set {}: {e}", self.groups.len()))?;
        }
        self.groups.push(group);
        Ok(())
    }

    /// The walls' state, as data (the histories of the spheres marked `owned`). Sets not attached again
    /// since a resume keep their resumed state.
    pub fn checkpoint(&self, owned: &[bool]) -> WallsCheckpoint {
        let mut groups: Vec<WallGroupCheckpoint> = self.groups.iter().map(|g| g.checkpoint(owned)).collect();
        groups.extend(self.resumed.groups.iter().skip(self.groups.len()).cloned());
        WallsCheckpoint { work: self.work.clone(), groups }
    }

    /// Adds every set's loads to the spheres marked `owned` (their dashpot loads to `dampers`, when active);
    /// returns the sums, and keeps the walls' work over the step for [`WallSets::book_work`].
    pub fn apply(
        &mut self,
        spheres: &mut Spheres,
        bodies: &Bodies,
        owned: &[bool],
        time_step: f64,
        dampers: &mut ContactDampers,
    ) -> WallTotals {
        let mut total = WallTotals::default();
        let active = dampers.is_active();
        dampers.walls.resize_with(if active { self.groups.len() } else { 0 }, Vec::new);
        for (g, group) in self.groups.iter_mut().enumerate() {
            let lists = if active { Some(&mut dampers.walls[g]) } else { None };
            total.merge(&group.apply(spheres, bodies, owned, time_step, lists));
        }
        self.step_work = total.work.clone();
        total
    }

    /// Adds the work of the last evaluation's step to the work so far (once per step: not for the first
    /// evaluation, before any step).
    pub fn book_work(&mut self) {
        if !self.groups.is_empty() {
            self.work.merge(&self.step_work);
        }
    }
}
