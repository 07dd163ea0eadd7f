//! Contacts between spheres: the Verlet list of candidates, the law's history per candidate (carried over
//! rebuilds), and the per-step evaluation (parallel per pair, summed per sphere in pair order). The
//! contacts with walls ([`crate::walls`]) are held here too, so that they go wherever the contacts go.

use crate::bonds::Bonds;
use crate::damper_work::{ContactDampers, DissipativeLoad};
use crate::error::StepError;
use crate::kick_packed::skin_top;
use crate::walls::WallSets;
use crate::world::World;
use dem_bond::BondLaw;
use dem_contact::{ContactGeometry, ContactLaw};
use dem_core::{BodyKind, ExactAccumulator, ExactSum, Vec3};
use dem_geometry::{SkinProbe, Space, VerletList};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Whether spheres of the same flexible body may touch each other.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SelfContact {
    /// Only spheres of different bodies touch (the paper's model).
    #[default]
    Exclude,
    /// Spheres of one flexible body touch too, unless an intact bond joins them (so a broken bond's
    /// spheres interact by contact).
    Unbonded,
}

/// One touching pair in the last force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactRecord {
    /// First sphere.
    pub i: u32,
    /// Second sphere.
    pub j: u32,
    /// Minimum-image centre difference `x_i - x_j`, m.
    pub displacement: Vec3,
    /// Force on `i` (the force on `j` is its negative), N.
    pub force: Vec3,
    /// Torque on `i` about its centre, N m.
    pub torque_i: Vec3,
    /// Torque on `j` about its centre, N m.
    pub torque_j: Vec3,
    /// Elastic energy stored in the contact, J.
    pub elastic_energy: f64,
    /// Power dissipated in the contact, W, as the law reported it (its dashpots' at the half-step velocities).
    pub dissipation_power: f64,
    /// The part of the dissipation booked at the evaluation, W: all of it for a law without dampers; with
    /// them, the springs' loss and the dampers' work against the velocity jump of a sheared image, since
    /// the dampers' work on the spheres is booked over the kicks ([`ContactDampers`]).
    booked_power: f64,
    touching: bool,
}

/// The dashpot part of one touching pair's loads (written only for a law with dampers).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct DamperRecord {
    force: Vec3,
    torque_i: Vec3,
    torque_j: Vec3,
}

impl ContactRecord {
    /// The same record for spheres numbered `i` and `j`.
    pub(crate) fn relabelled(&self, i: u32, j: u32) -> ContactRecord {
        ContactRecord { i, j, ..*self }
    }
}

/// The contacts' part of a [`crate::Checkpoint`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactsCheckpoint<H> {
    /// Verlet skin, m.
    pub skin: f64,
    /// Whether spheres of one flexible body touch.
    pub self_contact: SelfContact,
    /// Touching pairs `(i, j)`, `i < j`, ascending (empty for a law without history).
    pub pairs: Vec<(u32, u32)>,
    /// The law's history of each of `pairs`.
    pub history: Vec<H>,
}

/// The candidate pairs and what the law remembers about them.
#[derive(Clone, Debug)]
pub struct Contacts<C: ContactLaw> {
    list: VerletList,
    history: Vec<C::History>,
    records: Vec<ContactRecord>,
    /// The dashpot loads of `records` (written for touching pairs, and only with dampers).
    damper_records: Vec<DamperRecord>,
    /// The dashpot loads summed per sphere (empty without dampers).
    pub(crate) dampers: ContactDampers,
    old_pairs: Vec<(u32, u32)>,
    old_history: Vec<C::History>,
    /// Body mass of each sphere (for the contact's effective body mass).
    body_mass: Vec<f64>,
    self_contact: SelfContact,
    /// The pairs of each sphere, ascending (compressed rows: sphere `k`'s are
    /// `sphere_pairs[sphere_rows[k]..sphere_rows[k + 1]]`), each as `2 p + side`, `side` 0 when the sphere is
    /// the pair's `i`: the per-sphere sum of [`Contacts::apply`] walks them in pair order.
    sphere_rows: Vec<u32>,
    sphere_pairs: Vec<u32>,
    /// Per-chunk energy sums of the last evaluation (scratch, kept to allocate nothing per step).
    partials: Vec<(ExactSum, ExactSum)>,
    /// The walls the spheres touch (none unless attached with [`crate::Simulation::with_walls`]); their
    /// shapes and laws are not part of a checkpoint (a resumed simulation gets them again from its scene),
    /// what they remember is.
    pub(crate) walls: WallSets,
    /// The spheres whose displacement decides a rebuild of the list (empty: all): a part of a decomposed
    /// domain watches its own spheres and the ghosts that follow their owners, not the rest of a ghost rod,
    /// which stays where the cut found it and is out of reach of every own sphere until the next cut.
    ///
    /// There a pair is listed only if one of its spheres is own (the simulation's `owned`, handed to
    /// [`Contacts::update`]) and both are watched. The loads on a ghost are never used, and a ghost that does
    /// not follow its owner is not where its owner is (it stays where the cut found it, while an own sphere
    /// drifts with the mean shear), so it must touch no own sphere. A part's first build (at the cut) lists
    /// no such pair anyway: a ghost that does not follow is farther than the ghost range, which exceeds the
    /// list's.
    pub(crate) watched: Vec<bool>,
    /// The touching pairs and history of the checkpoint this was resumed from, until the next evaluation
    /// (which alone knows which pairs touch): a checkpoint taken before it keeps them.
    resumed: Option<ContactsCheckpoint<C::History>>,
}

/// Spheres per chunk of the per-sphere sum of contact loads (a fixed size, so that the energy sums are
/// the same for any number of threads).
const SPHERE_CHUNK: usize = 1024;

/// The spheres per task of the skin check's own pass.
const SKIN_GRAIN: usize = 4096;

impl<C: ContactLaw> Contacts<C> {
    /// Contacts with a Verlet skin, m.
    pub fn new(skin: f64, self_contact: SelfContact) -> Self {
        Self {
            list: VerletList::new(skin),
            history: Vec::new(),
            records: Vec::new(),
            damper_records: Vec::new(),
            dampers: ContactDampers::default(),
            old_pairs: Vec::new(),
            old_history: Vec::new(),
            body_mass: Vec::new(),
            self_contact,
            sphere_rows: Vec::new(),
            sphere_pairs: Vec::new(),
            partials: Vec::new(),
            walls: WallSets::default(),
            watched: Vec::new(),
            resumed: None,
        }
    }

    /// The neighbour list.
    pub fn list(&self) -> &VerletList {
        &self.list
    }

    /// The pairs that touched in the last evaluation.
    pub fn touching(&self) -> impl Iterator<Item = &ContactRecord> {
        self.records.iter().filter(|r| r.touching)
    }

    /// Number of pairs touching in the last evaluation.
    pub fn touching_count(&self) -> usize {
        self.records.iter().filter(|r| r.touching).count()
    }

    /// The records of the touching pairs of the last evaluation.
    pub(crate) fn touching_records(&self) -> Vec<ContactRecord> {
        self.records.iter().filter(|r| r.touching).copied().collect()
    }

    /// Sets the records of the last evaluation to `records` (touching pairs), e.g. those a decomposed
    /// domain's parts evaluated, each in its pair's slot of the neighbour list (which holds every touching
    /// pair); every other slot is not touching. Returns false if a record's pair is not in the list.
    pub(crate) fn install_records(&mut self, records: &[ContactRecord]) -> bool {
        self.records.fill(ContactRecord::default());
        let pairs = self.list.pairs();
        for record in records {
            match pairs.binary_search(&(record.i, record.j)) {
                Ok(slot) => self.records[slot] = ContactRecord { touching: true, ..*record },
                Err(_) => return false,
            }
        }
        true
    }

    /// Rebuilds the list if needed, carrying each surviving pair's history over. `skin_used` is the skin
    /// the spheres have used since the build if the pass that moved them measured it (a [`SkinProbe`] of
    /// the same positions and space); otherwise the list measures it here.
    pub(crate) fn update<S: Space, B: BondLaw>(
        &mut self,
        world: &World<S>,
        bonds: &Bonds<B>,
        owned: &[bool],
        skin_used: Option<f64>,
    ) -> Result<(), StepError> {
        if self.body_mass.len() != world.spheres.len() {
            self.body_mass = world.body_mass_of_spheres();
        }
        let needs_rebuild = match skin_used {
            Some(used) => used >= self.list.skin(),
            None => self.skin_used(world) >= self.list.skin(),
        };
        if !needs_rebuild {
            return Ok(());
        }
        if C::KEEPS_HISTORY {
            // Keep the old pairs and their history only when the list is about to change.
            self.old_pairs.clear();
            self.old_pairs.extend_from_slice(self.list.pairs());
            std::mem::swap(&mut self.old_history, &mut self.history);
        }
        self.rebuild(world, bonds, owned)
    }

    /// The skin the spheres have used since the list's build (infinite without a valid build), measured in a
    /// pass of its own ([`VerletList::skin_used_of`]'s numbers, the displacements in packed loops:
    /// [`skin_top`]), over the watched spheres only where some are.
    fn skin_used<S: Space>(&self, world: &World<S>) -> f64 {
        let positions = &world.spheres.position;
        let Some(probe) = self.list.skin_probe(&world.space, positions.len()) else {
            return f64::INFINITY;
        };
        let watched = (!self.watched.is_empty()).then_some(&self.watched[..]);
        let top = positions
            .par_chunks(SKIN_GRAIN)
            .enumerate()
            .map(|(chunk, positions)| skin_top(&probe, &world.space, chunk * SKIN_GRAIN, positions, watched))
            .reduce(|| (0.0, 0.0), SkinProbe::merge);
        probe.skin_used(top)
    }

    /// The pair search range of the neighbour list for spheres of `radii`, m.
    pub(crate) fn search_range(&self, radii: &[f64]) -> f64 {
        self.list.range(radii)
    }

    /// Builds the list from scratch and carries the history of `old_pairs` (sorted) to the new slots.
    /// With `watched` (a part of a decomposed domain), only pairs of an `owned` sphere and two watched ones.
    fn rebuild<S: Space, B: BondLaw>(
        &mut self,
        world: &World<S>,
        bonds: &Bonds<B>,
        owned: &[bool],
    ) -> Result<(), StepError> {
        let spheres = &world.spheres;
        let self_contact = self.self_contact;
        let watched = &self.watched;
        let may_touch = |i: usize, j: usize| {
            if !watched.is_empty() && !((owned[i] || owned[j]) && watched[i] && watched[j]) {
                return false;
            }
            let (bi, bj) = (spheres.body[i], spheres.body[j]);
            if bi != bj {
                return true;
            }
            self_contact == SelfContact::Unbonded
                && world.bodies.list[bi as usize].kind == BodyKind::Flexible
                && !bonds.joins(i, j)
        };
        self.list
            .build(&world.space, &spheres.position, &spheres.radius, may_touch)
            .map_err(|source| StepError::Geometry { step: world.step, source })?;
        let pairs = self.list.pairs();
        let n = spheres.len();
        self.sphere_rows.clear();
        self.sphere_rows.resize(n + 1, 0);
        for &(i, j) in pairs {
            self.sphere_rows[i as usize + 1] += 1;
            self.sphere_rows[j as usize + 1] += 1;
        }
        for k in 0..n {
            self.sphere_rows[k + 1] += self.sphere_rows[k];
        }
        self.sphere_pairs.clear();
        self.sphere_pairs.resize(2 * pairs.len(), 0);
        let mut next: Vec<u32> = self.sphere_rows[..n].to_vec();
        for (p, &(i, j)) in pairs.iter().enumerate() {
            for (sphere, side) in [(i as usize, 0), (j as usize, 1)] {
                self.sphere_pairs[next[sphere] as usize] = 2 * p as u32 + side;
                next[sphere] += 1;
            }
        }
        self.records.clear();
        self.records.resize(pairs.len(), ContactRecord::default());
        self.history.clear();
        self.history.resize(pairs.len(), C::History::default());
        if C::KEEPS_HISTORY {
            // Both lists are sorted: a merge carries each surviving pair's history to its new slot.
            let mut old = 0;
            for (new, pair) in pairs.iter().enumerate() {
                while old < self.old_pairs.len() && self.old_pairs[old] < *pair {
                    old += 1;
                }
                if old < self.old_pairs.len() && self.old_pairs[old] == *pair {
                    self.history[new] = self.old_history[old];
                }
            }
        }
        Ok(())
    }

    /// What a checkpoint keeps: the skin, the self-contact rule and, when the law keeps history, the pairs
    /// that touched in the last evaluation with their history (every other pair's history is the default).
    pub(crate) fn checkpoint(&self) -> ContactsCheckpoint<C::History> {
        let (mut pairs, mut history) = (Vec::new(), Vec::new());
        if let Some(resumed) = &self.resumed {
            (pairs, history) = (resumed.pairs.clone(), resumed.history.clone());
        } else if C::KEEPS_HISTORY {
            for ((record, h), pair) in self.records.iter().zip(&self.history).zip(self.list.pairs()) {
                if record.touching {
                    pairs.push(*pair);
                    history.push(*h);
                }
            }
        }
        ContactsCheckpoint { skin: self.list.skin(), self_contact: self.self_contact, pairs, history }
    }

    /// Contacts resumed from a checkpoint: the list is built afresh at the world's present positions and
    /// the stored histories are carried to their pairs. The rebuild changes nothing in the forces: they are
    /// sums over the touching pairs in ascending pair order, and every valid list holds all touching pairs.
    /// [`Contacts::touching`] is empty until the next evaluation.
    pub(crate) fn resume<S: Space, B: BondLaw>(
        checkpoint: ContactsCheckpoint<C::History>,
        world: &World<S>,
        bonds: &Bonds<B>,
    ) -> Result<Self, StepError> {
        let mut contacts = Self::new(checkpoint.skin, checkpoint.self_contact);
        contacts.body_mass = world.body_mass_of_spheres();
        if C::KEEPS_HISTORY {
            contacts.old_pairs = checkpoint.pairs.clone();
            contacts.old_history = checkpoint.history.clone();
            contacts.resumed = Some(checkpoint);
        }
        // Nothing watched yet: every pair in range (a part's first build lists no pair a later one would not).
        contacts.rebuild(world, bonds, &[])?;
        Ok(contacts)
    }

    /// Evaluates every candidate pair and sets each sphere's load to the sum over its touching pairs, in
    /// pair order (what a serial pass adding pair after pair would give, bit for bit), and with
    /// `book_dampers` its dashpot loads ([`Contacts::dampers`], zero for a law without). Returns the
    /// contact elastic energy and the dissipation booked at this evaluation (for a law with dampers, all but
    /// the dampers' work on the spheres, which the kicks book from [`Contacts::dampers`]; without, `P dt`),
    /// each an exact sum over the spheres marked `owned` of their pairs' (a pair is booked with its sphere
    /// `i`), so that the totals do not depend on how the spheres are split between threads or ranks.
    /// [`Contacts::update`] must have run.
    pub(crate) fn apply<S: Space>(
        &mut self,
        law: &C,
        world: &mut World<S>,
        owned: &[bool],
        time_step: f64,
        book_dampers: bool,
    ) -> (ExactSum, ExactSum) {
        self.resumed = None;
        let damped = law.has_dissipative_forces();
        if damped {
            self.damper_records.resize(self.records.len(), DamperRecord::default());
        }
        if book_dampers {
            self.dampers.active = true;
            self.dampers.pairs.resize_with(world.spheres.len().div_ceil(SPHERE_CHUNK), Vec::new);
        } else if self.dampers.is_active() {
            self.dampers = ContactDampers::default();
        }
        {
            let spheres = &world.spheres;
            let space = &world.space;
            let body_mass = &self.body_mass;
            // Zipped only with dampers (an empty slice otherwise: `zip` stops at the shorter side).
            let damper_records: &mut [DamperRecord] = if damped { &mut self.damper_records[..] } else { &mut [] };
            let work = |record: &mut ContactRecord, history: &mut C::History, (i, j): (u32, u32)| {
                let (i, j) = (i as usize, j as usize);
                let image = space.minimum_image(&spheres.position[i], &spheres.position[j]);
                let effective_mass = dem_core::reduced(body_mass[i], body_mass[j]);
                let jump = space.velocity_jump(image.image);
                let geometry = ContactGeometry::new(
                    image.displacement,
                    spheres.radius[i],
                    spheres.radius[j],
                    effective_mass,
                    spheres.velocity[i],
                    spheres.angular_velocity[i],
                    spheres.velocity[j] + jump,
                    spheres.angular_velocity[j],
                    time_step,
                );
                let Some(geometry) = geometry else {
                    *history = C::History::default();
                    record.touching = false;
                    return None;
                };
                let response = law.evaluate(&geometry, history);
                // With dampers, their power at these velocities, `-F_d . v_rel`, is taken out: the kicks book
                // the work `F_d` does on the spheres, to which the damper across a sheared image adds
                // `F_d . J` (it sees `v_j + J`).
                let booked_power = if damped {
                    response.dissipation_power + response.dissipative_force.dot(&(geometry.relative_velocity + jump))
                } else {
                    response.dissipation_power
                };
                *record = ContactRecord {
                    i: i as u32,
                    j: j as u32,
                    displacement: image.displacement,
                    force: response.force,
                    torque_i: response.torque_i(&geometry),
                    torque_j: response.torque_j(&geometry),
                    elastic_energy: response.elastic_energy,
                    dissipation_power: response.dissipation_power,
                    booked_power,
                    touching: true,
                };
                Some((geometry, response))
            };
            if damped {
                self.records
                    .par_iter_mut()
                    .zip(self.history.par_iter_mut())
                    .zip(self.list.pairs().par_iter())
                    .zip(damper_records.par_iter_mut())
                    .with_min_len(256)
                    .for_each(|(((record, history), &pair), damper)| {
                        if let Some((geometry, response)) = work(record, history, pair) {
                            let force = response.dissipative_force;
                            *damper = DamperRecord {
                                force,
                                torque_i: geometry.branch_i.cross(&force),
                                torque_j: geometry.branch_j.cross(&(-force)),
                            };
                        }
                    });
            } else {
                self.records
                    .par_iter_mut()
                    .zip(self.history.par_iter_mut())
                    .zip(self.list.pairs().par_iter())
                    .with_min_len(256)
                    .for_each(|((record, history), &pair)| {
                        work(record, history, pair);
                    });
            }
        }
        let (records, rows, entries) = (&self.records, &self.sphere_rows, &self.sphere_pairs);
        let damper_records = &self.damper_records;
        let spheres = &mut world.spheres;
        // One chunk of spheres: their loads, and with `dissipative` (`Some`) the dissipative loads of those
        // that touch something.
        let sum_chunk = |chunk: usize,
                         forces: &mut [Vec3],
                         torques: &mut [Vec3],
                         mut dissipative: Option<&mut Vec<DissipativeLoad>>| {
            let (mut elastic, mut dissipated) = (ExactAccumulator::new(), ExactAccumulator::new());
            if let Some(list) = &mut dissipative {
                list.clear();
            }
            for (offset, (force, torque)) in forces.iter_mut().zip(torques.iter_mut()).enumerate() {
                let k = chunk * SPHERE_CHUNK + offset;
                let (mut f, mut t) = (Vec3::zeros(), Vec3::zeros());
                let (mut f_d, mut t_d) = (Vec3::zeros(), Vec3::zeros());
                let mut touched = false;
                // The energies of the pairs whose `i` this sphere is, in pair order.
                let (mut sphere_elastic, mut sphere_power) = (0.0, 0.0);
                for &entry in &entries[rows[k] as usize..rows[k + 1] as usize] {
                    let p = (entry >> 1) as usize;
                    let record = &records[p];
                    if !record.touching {
                        continue;
                    }
                    touched = true;
                    if entry & 1 == 0 {
                        f += record.force;
                        t += record.torque_i;
                        sphere_elastic += record.elastic_energy;
                        sphere_power += record.booked_power;
                        if damped {
                            f_d += damper_records[p].force;
                            t_d += damper_records[p].torque_i;
                        }
                    } else {
                        f -= record.force;
                        t += record.torque_j;
                        if damped {
                            f_d -= damper_records[p].force;
                            t_d += damper_records[p].torque_j;
                        }
                    }
                }
                *force = f;
                *torque = t;
                if damped
                    && touched
                    && let Some(list) = &mut dissipative
                {
                    list.push(DissipativeLoad { sphere: k as u32, force: f_d, torque: t_d });
                }
                if owned[k] {
                    elastic.add(sphere_elastic);
                    dissipated.add(sphere_power * time_step);
                }
            }
            (elastic.sum(), dissipated.sum())
        };
        let loads = spheres.force.par_chunks_mut(SPHERE_CHUNK).zip(spheres.torque.par_chunks_mut(SPHERE_CHUNK));
        if book_dampers {
            loads
                .zip(self.dampers.pairs.par_iter_mut())
                .enumerate()
                .map(|(chunk, ((forces, torques), list))| sum_chunk(chunk, forces, torques, Some(list)))
                .collect_into_vec(&mut self.partials);
        } else {
            loads
                .enumerate()
                .map(|(chunk, (forces, torques))| sum_chunk(chunk, forces, torques, None))
                .collect_into_vec(&mut self.partials);
        }
        let (mut elastic, mut dissipated) = (ExactSum::new(), ExactSum::new());
        for (e, d) in &self.partials {
            elastic.merge(e);
            dissipated.merge(d);
        }
        (elastic, dissipated)
    }
}
