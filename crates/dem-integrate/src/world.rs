//! The state a simulation advances: spheres, bodies, the space, the clock and body forces.
//!
//! The caller owns it (the stepper holds it in the open, as `simulation.world`), builds it with the scene
//! builders of `dem-scene` or by hand, and reads it for analysis at any time.

use dem_core::{Bodies, Body, Spheres, Vec3};
use dem_geometry::Space;
use serde::{Deserialize, Serialize};

/// Everything that moves, and where it lives. Serde, for checkpoints.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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

    /// Velocity of the centre of mass of body `b`, `sum m_s v_s^img / m_p`, with each sphere's velocity taken
    /// in the y-image of the body's first sphere (see [`velocity_in_body_image`]): the velocity of the
    /// point [`World::body_centre`] returns, even for a rod straddling the sliding boundary of a sheared box.
    pub fn body_velocity(&self, b: usize) -> Vec3 {
        body_velocity(&self.space, &self.spheres, &self.bodies.list[b])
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

/// Velocity of sphere `s` of `body` seen in the y-image of the body's anchor (its first sphere, about which
/// [`Body::centre_of_mass`] unwraps positions): `v_s - k_s U e_x`, with `k_s` the image index of
/// `minimum_image(x_s, x_anchor)`. In spaces without a velocity jump this is `v_s`.
pub fn velocity_in_body_image<S: Space>(space: &S, spheres: &Spheres, body: &Body, s: usize) -> Vec3 {
    let image = space.minimum_image(&spheres.position[s], &spheres.position[body.first]).image;
    spheres.velocity[s] - space.velocity_jump(image)
}

/// Velocity of the centre of mass of `body`, `sum m_s v_s^img / m_p`, image-corrected as in
/// [`velocity_in_body_image`].
pub fn body_velocity<S: Space>(space: &S, spheres: &Spheres, body: &Body) -> Vec3 {
    let momentum: Vec3 =
        body.spheres().map(|s| spheres.mass[s] * velocity_in_body_image(space, spheres, body, s)).sum();
    momentum / body.mass(spheres)
}
