//! Extension without editing the stepper: a hook runs at fixed points of every step.

use crate::world::World;

/// Called by [`crate::Simulation::step`]. The Lees–Edwards driver of `dem-shear` is one.
pub trait StepHook<S>: Send {
    /// After the drift, before forces: the world's time is already the new time. A shear cell sets its
    /// image shift here; a researcher may move walls, add loads, …
    fn before_forces(&mut self, _world: &mut World<S>) {}
}

/// The hook that does nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoHook;

impl<S> StepHook<S> for NoHook {}
