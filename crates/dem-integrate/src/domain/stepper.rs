//! What a scene's run loop steps: a [`Simulation`] on one part, or a [`Distributed`] part of one, behind one
//! trait, so that the loops (shear flows, general scenes) are written once, with what they sample summed part
//! by part ([`PartSum`]) or read from the whole; and the transport a front end
//! installs for the runs of this thread (`mpirun` of a binary built with MPI).

use super::distributed::Distributed;
use super::part_sum::PartSum;
use super::transport::Transport;
use crate::error::StepError;
use crate::hooks::StepHook;
use crate::stepper::Simulation;
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_geometry::Space;
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::rc::Rc;

/// Steps a simulation, and shows the whole of it.
pub trait Stepper<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>> {
    /// One step (collective on a decomposed domain).
    fn step(&mut self) -> Result<(), StepError>;
    /// `steps` steps, as many calls of [`Stepper::step`] (collective on a decomposed domain).
    fn run(&mut self, steps: u64) -> Result<(), StepError>;
    /// Steps taken.
    fn steps(&self) -> u64;
    /// The whole simulation now (collective on a decomposed domain).
    fn whole(&mut self) -> Result<&Simulation<S, C, B, H>, StepError>;
    /// `of` the simulation, or of each part merged over the parts, the same on every part (collective on a
    /// decomposed domain): a sample without the whole.
    fn sum<R: PartSum>(&mut self, of: impl FnOnce(&Simulation<S, C, B, H>) -> R) -> Result<R, StepError>;
    /// Whether `wanted` holds on any part (collective on a decomposed domain): every part then reads the
    /// whole if one asks for it.
    fn any(&mut self, wanted: bool) -> Result<bool, StepError>;
}

impl<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>> Stepper<S, C, B, H> for Simulation<S, C, B, H> {
    fn step(&mut self) -> Result<(), StepError> {
        Simulation::step(self)
    }

    fn run(&mut self, steps: u64) -> Result<(), StepError> {
        Simulation::run(self, steps)
    }

    fn steps(&self) -> u64 {
        self.world.step
    }

    fn whole(&mut self) -> Result<&Simulation<S, C, B, H>, StepError> {
        Ok(self)
    }

    fn sum<R: PartSum>(&mut self, of: impl FnOnce(&Simulation<S, C, B, H>) -> R) -> Result<R, StepError> {
        Ok(of(self))
    }

    fn any(&mut self, wanted: bool) -> Result<bool, StepError> {
        Ok(wanted)
    }
}

impl<S, C, B, H, T> Stepper<S, C, B, H> for Distributed<'_, S, C, B, H, T>
where
    S: Space + Clone,
    C: ContactLaw + Clone,
    B: BondLaw + Clone,
    H: StepHook<S> + Clone,
    T: Transport + ?Sized,
{
    fn step(&mut self) -> Result<(), StepError> {
        Distributed::step(self)
    }

    fn run(&mut self, steps: u64) -> Result<(), StepError> {
        Distributed::run(self, steps)
    }

    fn steps(&self) -> u64 {
        Distributed::steps(self)
    }

    fn whole(&mut self) -> Result<&Simulation<S, C, B, H>, StepError> {
        Distributed::whole(self)
    }

    fn sum<R: PartSum>(&mut self, of: impl FnOnce(&Simulation<S, C, B, H>) -> R) -> Result<R, StepError> {
        Distributed::sum(self, of)
    }

    fn any(&mut self, wanted: bool) -> Result<bool, StepError> {
        Distributed::sum(self, |_| AnyPart(wanted)).map(|any| any.0)
    }
}

/// Whether any part wants something.
#[derive(Serialize, Deserialize)]
struct AnyPart(bool);

impl PartSum for AnyPart {
    fn merge(&mut self, other: &Self) {
        self.0 |= other.0;
    }
}

thread_local! {
    static INSTALLED: RefCell<Option<Rc<dyn Transport>>> = const { RefCell::new(None) };
}

/// Installs `transport` for the runs of this thread: a scene run loop that finds one with more than one part
/// decomposes its simulation over them.
pub fn install(transport: Rc<dyn Transport>) {
    INSTALLED.with(|t| *t.borrow_mut() = Some(transport));
}

/// The transport installed for this thread, if it has more than one part.
pub fn installed() -> Option<Rc<dyn Transport>> {
    INSTALLED.with(|t| t.borrow().clone()).filter(|t| t.parts() > 1)
}
