//! The Lees–Edwards driver: moves the images of a [`ShearedBox`] so that the box shears at `gamma_dot`.
//!
//! `s(t) = gamma_dot L_y t mod L_x`, velocity jump `U = gamma_dot L_y` (physics.md §5). It runs as the
//! stepper's hook, after the drift and before forces, so every pair of a step sees the same shift.

use dem_geometry::ShearedBox;
use dem_integrate::{StepHook, World};

/// Simple shear at a fixed rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeesEdwards {
    /// Shear rate `gamma_dot`, 1/s.
    pub shear_rate: f64,
}

impl LeesEdwards {
    /// Sets shift and jump velocity of `space` for time `time`.
    pub fn apply(&self, space: &mut ShearedBox, time: f64) {
        let jump_velocity = self.shear_rate * space.lengths().y;
        space.set_jump_velocity(jump_velocity);
        space.set_shift(jump_velocity * time);
    }
}

impl StepHook<ShearedBox> for LeesEdwards {
    fn before_forces(&mut self, world: &mut World<ShearedBox>) {
        self.apply(&mut world.space, world.time);
    }
}
