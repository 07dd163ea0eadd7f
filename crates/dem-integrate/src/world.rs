//! The state a simulation advances: spheres, bodies, the space, the clock and body forces.
//!
//! The caller owns it (the stepper holds it in the open, as `simulation.world`), builds it with the scene
//! builders of `dem-shear` or by hand, and reads it for analysis at any time.

use dem_core::{Bodies, Spheres, Vec3};
use dem_geometry::Space;

/// Everything that moves, and where it lives.
#[derive(Clone, Debug)]
pub struct World<S> {
    /// Sphere state (structure of arrays).
    pub spheres: Spheres,
    /// Bodies: contiguous ranges of spheres, flexible or rigid.
    pub bodies: Bodies,
    /// The space: open, periodic or sheared.
    pub space: S,
    /// Simulated time, s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// Uniform body-force acceleration `g` (Eq. 5), m/s²; `None` costs nothing.
    pub gravity: Option<Vec3>,
}

impl<S: Space> World<S> {
    /// A world at time zero without gravity.
    pub fn new(spheres: Spheres, bodies: Bodies, space: S) -> Self {
        Self { spheres, bodies, space, time: 0.0, step: 0, gravity: None }
    }

    /// Centre of mass of body `b`, unwrapped with the space's minimum image.
    pub fn body_centre(&self, b: usize) -> Vec3 {
        self.bodies.list[b].centre_of_mass(&self.spheres, |x, y| self.space.displacement(x, y))
    }

    /// Mass of each sphere's body, indexed by sphere.
    pub fn body_mass_of_spheres(&self) -> Vec<f64> {
        let mut masses = vec![0.0; self.spheres.len()];
        for body in &self.bodies.list {
            let mass = body.mass(&self.spheres);
            masses[body.spheres()].fill(mass);
        }
        masses
    }
}
