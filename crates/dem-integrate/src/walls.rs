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
//! wall order, and the per-wall sums are reduced in chunk order: bit-identical for any thread count.

use crate::damper_work::{ContactDampers, DissipativeLoad};
use dem_contact::{ContactGeometry, ContactLaw};
use dem_core::{Bodies, Spheres, Vec3};
use dem_geometry::Wall;
use rayon::prelude::*;

/// Spheres per chunk of the wall pass (fixed, so that the per-wall sums are the same for any thread count).
const SPHERE_CHUNK: usize = 512;

/// What one wall received in the last force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallLoad {
    /// Total force on the wall (the negative of the sum of its loads on the spheres), N.
    pub force: Vec3,
    /// Total torque on the wall about its reference point (the origin of its pose now), N m.
    pub torque: Vec3,
    /// Elastic energy stored in its contacts, J.
    pub elastic_energy: f64,
    /// Power dissipated in its contacts, W.
    pub dissipation_power: f64,
    /// The part of it booked at the evaluation, W: all of it, or, when the dampers' work on the spheres is
    /// booked over the kicks, the rest and their work against the wall's surface velocity, `F_d . u_W`.
    pub booked_power: f64,
    /// Rate at which it does work on the spheres (0 for a fixed wall), W.
    pub power: f64,
    /// Number of spheres touching it.
    pub touching: u32,
}

impl WallLoad {
    fn add(&mut self, other: &WallLoad) {
        self.force += other.force;
        self.torque += other.torque;
        self.elastic_energy += other.elastic_energy;
        self.dissipation_power += other.dissipation_power;
        self.booked_power += other.booked_power;
        self.power += other.power;
        self.touching += other.touching;
    }
}

/// Walls that share a contact-law type, each with its own law value, and what they remember.
#[derive(Clone, Debug)]
pub struct WallSet<L: ContactLaw> {
    walls: Vec<Wall>,
    laws: Vec<L>,
    /// History of pair (sphere `k`, wall `w`) at `k * walls.len() + w`.
    history: Vec<L::History>,
    loads: Vec<WallLoad>,
    /// Per-chunk, per-wall sums of the last evaluation (scratch, so that a step allocates nothing).
    partials: Vec<WallLoad>,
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

    /// Adds every wall's loads to the spheres' forces and torques (`bodies` give each sphere's body mass),
    /// and their dashpot loads to `dampers` (each sphere's force and moment) when given; returns the sums
    /// over the walls.
    pub fn apply(
        &mut self,
        spheres: &mut Spheres,
        bodies: &Bodies,
        time_step: f64,
        dampers: Option<&mut Vec<Vec<DissipativeLoad>>>,
    ) -> WallLoad {
        let (n, count) = (spheres.len(), self.walls.len());
        if count == 0 || n == 0 {
            return WallLoad::default();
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
        self.partials.resize(chunks * count, WallLoad::default());
        let (walls, laws, body_mass) = (&self.walls, &self.laws, &self.body_mass);
        let s = spheres;
        let (position, velocity, angular_velocity, radius) = (&s.position, &s.velocity, &s.angular_velocity, &s.radius);
        // Only a law with dissipative forces adds to the dampers' loads.
        let mut dampers = dampers.filter(|_| laws.iter().any(|law| law.has_dissipative_forces()));
        if let Some(lists) = &mut dampers {
            lists.resize_with(chunks, Vec::new);
        }
        let chunk_loads = |chunk: usize,
                           forces: &mut [Vec3],
                           torques: &mut [Vec3],
                           history: &mut [L::History],
                           sums: &mut [WallLoad],
                           mut dissipative: Option<&mut Vec<DissipativeLoad>>| {
            sums.fill(WallLoad::default());
            if let Some(list) = &mut dissipative {
                list.clear();
            }
            for (offset, (force, torque)) in forces.iter_mut().zip(torques.iter_mut()).enumerate() {
                let k = chunk * SPHERE_CHUNK + offset;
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
                    sum.add(&WallLoad {
                        force: -response.force,
                        torque: response.torque_j(&geometry),
                        elastic_energy: response.elastic_energy,
                        dissipation_power: response.dissipation_power,
                        booked_power,
                        power: response.force.dot(&surface_velocity) + response.couple.dot(&wall_spin),
                        touching: 1,
                    });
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
        let mut total = WallLoad::default();
        for (w, load) in self.loads.iter_mut().enumerate() {
            *load = WallLoad::default();
            for chunk in 0..chunks {
                load.add(&self.partials[chunk * count + w]);
            }
            total.add(load);
        }
        total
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
        time_step: f64,
        dampers: Option<&mut Vec<Vec<DissipativeLoad>>>,
    ) -> WallLoad;
    /// Whether any wall's law has dampers.
    fn has_dissipative_forces(&self) -> bool;
    /// The walls.
    fn walls(&self) -> &[Wall];
    /// Their loads in the last evaluation.
    fn loads(&self) -> &[WallLoad];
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
        time_step: f64,
        dampers: Option<&mut Vec<Vec<DissipativeLoad>>>,
    ) -> WallLoad {
        WallSet::apply(self, spheres, bodies, time_step, dampers)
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

    fn boxed_clone(&self) -> Box<dyn WallGroup> {
        Box::new(self.clone())
    }
}

/// Every wall set of a simulation, and the work the moving walls have done on the spheres. Empty, it
/// costs nothing: no pass over the spheres.
#[derive(Default)]
pub(crate) struct WallSets {
    pub groups: Vec<Box<dyn WallGroup>>,
    /// Work done on the spheres by the walls so far, J.
    pub work: f64,
    /// The rate of that work in the last evaluation, W.
    pub power: f64,
}

impl Clone for WallSets {
    fn clone(&self) -> Self {
        Self { groups: self.groups.iter().map(|g| g.boxed_clone()).collect(), work: self.work, power: self.power }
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

    /// Adds every set's loads to the spheres (their dashpot loads to `dampers`, when active); returns the
    /// sums and keeps the power of the walls' work.
    pub fn apply(
        &mut self,
        spheres: &mut Spheres,
        bodies: &Bodies,
        time_step: f64,
        dampers: &mut ContactDampers,
    ) -> WallLoad {
        let mut total = WallLoad::default();
        let active = dampers.is_active();
        dampers.walls.resize_with(if active { self.groups.len() } else { 0 }, Vec::new);
        for (g, group) in self.groups.iter_mut().enumerate() {
            let lists = if active { Some(&mut dampers.walls[g]) } else { None };
            total.add(&group.apply(spheres, bodies, time_step, lists));
        }
        self.power = total.power;
        total
    }
}
