//! Checkpoints: everything a [`Simulation`] needs to continue bit-identically, as serde data.
//!
//! A checkpoint is taken between steps, when the loads of the present state are already evaluated: it
//! keeps the world (loads included), the bonds with their law states and their dampers' last loads, the
//! touching pairs with the contact law's history, the clumps, the time step, the guard and its initial
//! total, the ledger's running sums and what the walls remember ([`WallsCheckpoint`]). The laws, the
//! walls and the hook are code, not data: the caller supplies them again to [`Simulation::from_checkpoint`]
//! (and [`Simulation::with_walls`]). The Verlet list is not kept; it is rebuilt at resume,
//! which changes no force (see [`crate::Contacts`]), so `N` steps straight and `N/2` steps, a checkpoint
//! and `N/2` more give the same state bit for bit.

use crate::bonds::{Bonds, BondsCheckpoint};
use crate::clump::{Clumps, is_clump};
use crate::contacts::{Contacts, ContactsCheckpoint};
pub use crate::energy::LedgerSums;
use crate::error::StepError;
use crate::guard::Guard;
use crate::hooks::StepHook;
use crate::stepper::{Simulation, integrated_alone, inverse_masses};
pub use crate::wall_state::WallsCheckpoint;
use crate::world::World;
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::BodyKind;
use dem_geometry::Space;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A simulation between two steps, as data: space `S`, contact history `H`, bond state `B`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint<S, H, B> {
    /// Spheres (with the loads of the last evaluation), bodies, space, clock, gravity.
    pub world: World<S>,
    /// Bonds, their states and their dampers' last loads.
    pub bonds: BondsCheckpoint<B>,
    /// Skin, self-contact rule, touching pairs and their history.
    pub contacts: ContactsCheckpoint<H>,
    /// The rigid clumps.
    pub clumps: Clumps,
    /// Time step, s.
    pub time_step: f64,
    /// The blow-up guard.
    pub guard: Guard,
    /// Total energy at the first evaluation (the guard's reference), J.
    pub initial_total: Option<f64>,
    /// Whether the loads of the present state have been evaluated (false only before the first step).
    pub loads_ready: bool,
    /// The energy ledger's sums.
    pub ledger: LedgerSums,
    /// What the walls remember and received last (left out of a checkpoint without walls).
    #[serde(default, skip_serializing_if = "WallsCheckpoint::is_empty")]
    pub walls: WallsCheckpoint,
}

/// Why a checkpoint cannot be resumed.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum CheckpointError {
    /// Its parts do not fit together (edited or from another build).
    #[error("inconsistent checkpoint: {0}")]
    Inconsistent(String),
    /// The neighbour list cannot be rebuilt.
    #[error(transparent)]
    Step(#[from] StepError),
}

impl<S: Space, H, B> Checkpoint<S, H, B> {
    /// Checks that the parts fit together: array lengths and sphere indices.
    fn check(&self) -> Result<(), CheckpointError> {
        let fail = |what: String| Err(CheckpointError::Inconsistent(what));
        let s = &self.world.spheres;
        let n = s.len();
        let lengths = [
            ("velocity", s.velocity.len()),
            ("angular_velocity", s.angular_velocity.len()),
            ("orientation", s.orientation.len()),
            ("radius", s.radius.len()),
            ("mass", s.mass.len()),
            ("inertia", s.inertia.len()),
            ("force", s.force.len()),
            ("torque", s.torque.len()),
            ("body", s.body.len()),
        ];
        if let Some((name, len)) = lengths.iter().find(|(_, len)| *len != n) {
            return fail(format!("spheres.{name} has {len} entries for {n} spheres"));
        }
        let mut next = 0;
        for (b, body) in self.world.bodies.list.iter().enumerate() {
            let contiguous = body.first == next && body.count > 0 && next + body.count <= n;
            if !contiguous || s.body[body.spheres()].iter().any(|&k| k as usize != b) {
                return fail(format!("body {b} is not the next contiguous range of its spheres"));
            }
            next += body.count;
        }
        if next != n {
            return fail(format!("the bodies cover {next} of {n} spheres"));
        }
        let bonds = &self.bonds;
        let m = bonds.pairs.len();
        if bonds.properties.len() != m || bonds.states.len() != m || bonds.broken.len() != m {
            return fail(format!("bonds: {m} pairs but other lists of another length"));
        }
        let in_range = |&(i, j): &(u32, u32)| (i as usize) < n && (j as usize) < n && i != j;
        if !bonds.pairs.iter().all(in_range) {
            return fail("bonds: a pair names a sphere that does not exist".into());
        }
        let dampers = bonds.damper_force.len();
        if !(dampers == 0 || dampers == n) || bonds.damper_torque.len() != dampers {
            return fail(format!("bonds: damper loads for {dampers} of {n} spheres"));
        }
        let contacts = &self.contacts;
        if contacts.pairs.len() != contacts.history.len() {
            return fail("contacts: as many histories as pairs are needed".into());
        }
        if !contacts.pairs.iter().all(in_range) || !contacts.pairs.windows(2).all(|w| w[0] < w[1]) {
            return fail("contacts: pairs must be existing spheres in ascending order".into());
        }
        let rigid = self.world.bodies.list.iter().filter(|b| is_clump(b)).count();
        if self.clumps.list.len() != rigid {
            return fail(format!("{} clumps for {rigid} rigid bodies of more than one sphere", self.clumps.list.len()));
        }
        for clump in &self.clumps.list {
            let body = self.world.bodies.list.get(clump.body);
            if body.is_none_or(|b| b.kind != BodyKind::Rigid || b.count != clump.sphere_count()) {
                return fail(format!("the clump of body {} does not match it", clump.body));
            }
        }
        self.walls.check(n).map_err(CheckpointError::Inconsistent)?;
        if !(self.time_step.is_finite() && self.time_step > 0.0) {
            return fail(format!("time step {} is not a finite number > 0", self.time_step));
        }
        self.check_values()
    }

    /// Checks every value as strictly as a scene: radii, masses and inertias finite and `> 0`, the state
    /// finite, the skin finite and `> 0`, and the clock consistent (`time = step dt` to rounding).
    fn check_values(&self) -> Result<(), CheckpointError> {
        let fail = |what: String| Err(CheckpointError::Inconsistent(what));
        let s = &self.world.spheres;
        let positive = |v: &f64| v.is_finite() && *v > 0.0;
        let finite = |v: &dem_core::Vec3| v.iter().all(|c| c.is_finite());
        for (name, values) in [("radius", &s.radius), ("mass", &s.mass), ("inertia", &s.inertia)] {
            if let Some(k) = values.iter().position(|v| !positive(v)) {
                return fail(format!("spheres.{name}[{k}] is {}, but it must be a finite number > 0", values[k]));
            }
        }
        let vectors = [
            ("position", &s.position),
            ("velocity", &s.velocity),
            ("angular_velocity", &s.angular_velocity),
            ("force", &s.force),
            ("torque", &s.torque),
        ];
        for (name, values) in vectors {
            if let Some(k) = values.iter().position(|v| !finite(v)) {
                return fail(format!("spheres.{name}[{k}] is not finite"));
            }
        }
        if let Some(k) = s.orientation.iter().position(|q| !(q.coords.iter().all(|c| c.is_finite()))) {
            return fail(format!("spheres.orientation[{k}] is not finite"));
        }
        if !positive(&self.contacts.skin) {
            return fail(format!("contacts.skin is {}, but it must be a finite number > 0", self.contacts.skin));
        }
        let (time, step) = (self.world.time, self.world.step as f64);
        // The clock is a sum of `step` equal increments: its rounding error is below `step` ulps of `time`.
        let tolerance = (step + 1.0) * f64::EPSILON * time.abs() + 1e-12 * self.time_step;
        if !(time.is_finite() && (time - step * self.time_step).abs() <= tolerance) {
            return fail(format!(
                "time {time:e} s is not step {} x time step {:e} s: the clock was edited",
                self.world.step, self.time_step
            ));
        }
        Ok(())
    }
}

impl<S: Space + Clone, C: ContactLaw, B: BondLaw, H: StepHook<S>> Simulation<S, C, B, H> {
    /// The simulation now, as data (nothing of the hot loop changes; this copies the state).
    pub fn checkpoint(&self) -> Checkpoint<S, C::History, B::State> {
        Checkpoint {
            world: self.world.clone(),
            bonds: self.bonds.checkpoint(),
            contacts: self.contacts.checkpoint(),
            clumps: self.clumps.clone(),
            time_step: self.time_step,
            guard: self.guard,
            initial_total: self.initial_total,
            loads_ready: self.forces_ready,
            ledger: self.ledger.clone(),
            walls: self.contacts.walls.checkpoint(&self.owned),
        }
    }

    /// Resumes a checkpoint with the laws and the hook it was made with (the caller's to supply: a checkpoint
    /// stores data, not code). The next [`Simulation::step`] is the one the checkpointed run would have taken.
    pub fn from_checkpoint(
        checkpoint: Checkpoint<S, C::History, B::State>,
        contact_law: C,
        bond_law: B,
        hook: H,
    ) -> Result<Self, CheckpointError> {
        checkpoint.check()?;
        let bonds = Bonds::resume(checkpoint.bonds);
        let contacts = Contacts::resume(checkpoint.contacts, &checkpoint.world, &bonds)?;
        let integrated_alone = integrated_alone(&checkpoint.world);
        let (inverse_mass, inverse_inertia) = inverse_masses(&checkpoint.world, &integrated_alone);
        let n = checkpoint.world.spheres.len();
        let mut contacts = contacts;
        contacts.walls.work = checkpoint.walls.work.clone();
        contacts.walls.resumed = checkpoint.walls;
        Ok(Self {
            inverse_mass,
            inverse_inertia,
            track_orientations: None,
            integrated_alone,
            world: checkpoint.world,
            contact_law,
            bond_law,
            bonds,
            clumps: checkpoint.clumps,
            hook,
            guard: checkpoint.guard,
            contacts,
            time_step: checkpoint.time_step,
            owned: vec![true; n],
            ledger: checkpoint.ledger,
            forces_ready: checkpoint.loads_ready,
            initial_total: checkpoint.initial_total,
            phase_times: Default::default(),
            partials: Vec::new(),
            damper_work: Default::default(),
            kick_pending: false,
        })
    }
}
