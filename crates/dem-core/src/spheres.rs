//! Sphere state as a structure of arrays: the data every step reads and writes.
//!
//! Each field is one contiguous array indexed by sphere, so a pass over positions touches only
//! positions. Spheres of one body are stored contiguously (see [`crate::Bodies`]).

use crate::{Quat, Vec3, sphere_inertia, sphere_mass};
use serde::{Deserialize, Serialize};

/// All spheres of a scene. Every array has the same length, [`Spheres::len`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Spheres {
    /// Centre position `x`, m.
    pub position: Vec<Vec3>,
    /// Translational velocity `v`, m/s.
    pub velocity: Vec<Vec3>,
    /// Angular velocity `w`, rad/s.
    pub angular_velocity: Vec<Vec3>,
    /// Orientation `q` (body frame to world frame).
    pub orientation: Vec<Quat>,
    /// Radius `r`, m.
    pub radius: Vec<f64>,
    /// Mass `m_s = rho 4/3 pi r^3`, kg.
    pub mass: Vec<f64>,
    /// Moment of inertia `J_s = 2/5 m_s r^2`, kg m².
    pub inertia: Vec<f64>,
    /// Force accumulated in the current step, N.
    pub force: Vec<Vec3>,
    /// Torque accumulated in the current step, N m.
    pub torque: Vec<Vec3>,
    /// Index of the body (rod) the sphere belongs to.
    pub body: Vec<u32>,
}

impl Spheres {
    /// An empty store with room for `capacity` spheres.
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            position: Vec::with_capacity(capacity),
            velocity: Vec::with_capacity(capacity),
            angular_velocity: Vec::with_capacity(capacity),
            orientation: Vec::with_capacity(capacity),
            radius: Vec::with_capacity(capacity),
            mass: Vec::with_capacity(capacity),
            inertia: Vec::with_capacity(capacity),
            force: Vec::with_capacity(capacity),
            torque: Vec::with_capacity(capacity),
            body: Vec::with_capacity(capacity),
        }
    }

    /// Number of spheres.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// True when there are no spheres.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// Appends a solid sphere of `radius` and `density` at rest, and returns its index.
    pub fn push(&mut self, position: Vec3, radius: f64, density: f64, body: u32) -> usize {
        let mass = sphere_mass(density, radius);
        self.position.push(position);
        self.velocity.push(Vec3::zeros());
        self.angular_velocity.push(Vec3::zeros());
        self.orientation.push(Quat::identity());
        self.radius.push(radius);
        self.mass.push(mass);
        self.inertia.push(sphere_inertia(mass, radius));
        self.force.push(Vec3::zeros());
        self.torque.push(Vec3::zeros());
        self.body.push(body);
        self.len() - 1
    }

    /// Sets every force and torque to zero, ready for a new step.
    pub fn clear_loads(&mut self) {
        self.force.fill(Vec3::zeros());
        self.torque.fill(Vec3::zeros());
    }

    /// Largest radius present (0 for no spheres).
    pub fn max_radius(&self) -> f64 {
        self.radius.iter().copied().fold(0.0, f64::max)
    }

    /// Translational plus rotational kinetic energy of all spheres, J.
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|i| {
                0.5 * self.mass[i] * self.velocity[i].norm_squared()
                    + 0.5 * self.inertia[i] * self.angular_velocity[i].norm_squared()
            })
            .sum()
    }

    /// Whether sphere `i`'s position, velocity and angular velocity are all finite.
    pub fn is_finite(&self, i: usize) -> bool {
        let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
        finite(&self.position[i]) && finite(&self.velocity[i]) && finite(&self.angular_velocity[i])
    }

    /// The index of the first sphere with a non-finite position, velocity or angular velocity.
    pub fn first_non_finite(&self) -> Option<usize> {
        (0..self.len()).find(|&i| !self.is_finite(i))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_pushed_sphere_has_solid_sphere_mass_and_inertia() {
        let mut spheres = Spheres::default();
        let i = spheres.push(Vec3::new(1.0, 2.0, 3.0), 0.5e-3, 2500.0, 7);
        let mass = 2500.0 * 4.0 / 3.0 * std::f64::consts::PI * 0.5e-3_f64.powi(3);
        assert_eq!(i, 0);
        assert_relative_eq!(spheres.mass[0], mass, max_relative = 1e-15);
        assert_relative_eq!(spheres.inertia[0], 0.4 * mass * 0.25e-6, max_relative = 1e-15);
        assert_eq!(spheres.body[0], 7);
        assert_eq!(spheres.first_non_finite(), None);
        spheres.velocity[0].x = f64::NAN;
        assert_eq!(spheres.first_non_finite(), Some(0));
    }
}
