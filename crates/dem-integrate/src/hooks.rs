//! Extension without editing the stepper: a hook runs at fixed points of every step.

use crate::world::World;

/// Called by [`crate::Simulation::step`]. The Lees–Edwards driver of `dem-shear` is one.
pub trait StepHook<S>: Send {
    /// Before the drift of every step, with `time` the time the step ends at: a driver that moves the
    /// space's images (the Lees–Edwards shear cell) sets them here, so that a sphere re-entering through a
    /// sliding face during the drift is placed by the images of the new time. (Setting them after the drift
    /// put every re-entering sphere `U dt` off its neighbours, `U` the images' velocity.)
    fn advance_space(&mut self, _space: &mut S, _time: f64) {}

    /// After the drift, before forces: the world's time is already the new time. A researcher may move
    /// walls, add loads, …
    fn before_forces(&mut self, _world: &mut World<S>) {}

    /// Whether [`StepHook::before_forces`] may move spheres or the space's images (by default it may). A hook
    /// that does neither lets the stepper measure the neighbour list's skin in the drift, as it moves each
    /// sphere, instead of in a pass of its own.
    fn moves_spheres(&self) -> bool {
        true
    }
}

/// The hook that does nothing.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoHook;

impl<S> StepHook<S> for NoHook {
    fn moves_spheres(&self) -> bool {
        false
    }
}
