//! Time stepping of bonded spheres and rigid clumps: the engine's step loop.
//!
//! One step of [`Simulation::step`], top to bottom: the hook moves the space to the new time (a shear cell's
//! images) → half kick and drift (and wrap) → hook → neighbour update → contact forces → bond forces → body
//! forces → half kick → energy ledger and blow-up guard. Walls ([`WallSet`], attached with
//! [`Simulation::with_walls`]) are placed at the new time before the forces and touched after the
//! contacts. Contact forces are computed per pair in parallel and summed per sphere in pair order, wall
//! loads per sphere in wall order, bonds per rod in parallel and in bond order, so the result is
//! bit-for-bit the same for any number of threads.
//!
//! The state is the caller's ([`World`]); the laws are type parameters (no dynamic dispatch per pair).

pub mod bonds;
pub mod checkpoint;
mod chunk;
pub mod clump;
pub mod contacts;
mod damper_work;
pub mod domain;
pub mod energy;
pub mod error;
pub mod fields;
pub mod guard;
pub mod hooks;
mod kick;
mod kick_packed;
#[cfg(test)]
mod kick_tests;
pub mod law_limits;
pub mod phases;
pub mod rotation;
pub mod stepper;
mod tasks;
#[cfg(test)]
mod test_stream;
pub mod timestep;
pub mod wall_load;
pub mod wall_state;
pub mod wall_timestep;
pub mod walls;
pub mod world;

pub use bonds::{Bonds, BondsCheckpoint};
pub use checkpoint::{Checkpoint, CheckpointError, LedgerSums};
pub use clump::{Clump, Clumps};
pub use contacts::{ContactRecord, Contacts, ContactsCheckpoint, SelfContact};
pub use energy::{EnergyLedger, EnergySums, RodEnergy, rod_energy};
pub use error::StepError;
pub use fields::{Fields, GivenSample, Sample};
pub use guard::Guard;
pub use hooks::{NoHook, StepHook};
pub use law_limits::{
    ContactLimits, LawProbe, advise_time_step_for_law, contact_limits, contact_time, impact_speed_for_overlap,
    peak_overlap, probe_law,
};
pub use phases::{Phase, PhaseTimes};
pub use stepper::Simulation;
pub use timestep::{
    ContactMobility, LimitSource, StabilityLimit, TimeStep, TimeStepAdvice, TimeStepError, advise_time_step,
    contact_mobility,
};
pub use wall_state::{WallGroupCheckpoint, WallHistory, WallsCheckpoint};
pub use walls::{WallGroup, WallLoad, WallLoadSums, WallSet};
pub use world::World;
