//! The Lees–Edwards driver: moves the images of a sheared box ([`dem_geometry::ShearedBox`], or a
//! [`dem_geometry::AxisBox`] sliding across y) so that the box shears at `gamma_dot`.
//!
//! `s(t) = gamma_dot L_y t mod L_x`, velocity jump `U = gamma_dot L_y`. It runs as the stepper's hook
//! before the drift, with the time the step ends at, so that spheres re-entering during the drift and every
//! pair of the step see the same, current, shift.

use dem_geometry::SlidingImages;
use dem_integrate::StepHook;

/// Simple shear at a fixed rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeesEdwards {
    /// Shear rate `gamma_dot`, 1/s.
    pub shear_rate: f64,
}

impl LeesEdwards {
    /// Sets shift and jump velocity of `space` for time `time`.
    pub fn apply(&self, space: &mut impl SlidingImages, time: f64) {
        let jump_velocity = self.shear_rate * space.height();
        space.set_jump_velocity(jump_velocity);
        space.set_shift(jump_velocity * time);
    }
}

impl<S: SlidingImages> StepHook<S> for LeesEdwards {
    fn advance_space(&mut self, space: &mut S, time: f64) {
        self.apply(space, time);
    }

    /// The images move before the drift only.
    fn moves_spheres(&self) -> bool {
        false
    }
}
