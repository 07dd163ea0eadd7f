//! Bodies (rods): contiguous ranges of spheres, with their total mass, centre of mass and inertia.
//!
//! A body is either flexible (its spheres move alone, joined by bonds) or rigid (a clump: its spheres
//! move as one rigid body). Positions may live in a periodic space, so every method that combines
//! positions takes the space's minimum-image displacement `d(a, b) = a - b` as an argument.

use crate::{Mat3, Spheres, Vec3};
use serde::{Deserialize, Serialize};
use std::ops::Range;

/// How a body's spheres move.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum BodyKind {
    /// Spheres integrated one by one; neighbours are held together by bonds.
    Flexible,
    /// One rigid body (clump): the limit of infinitely stiff bonds.
    Rigid,
}

/// A contiguous range of spheres that forms one particle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Index of the first sphere.
    pub first: usize,
    /// Number of spheres.
    pub count: usize,
    /// Flexible or rigid.
    pub kind: BodyKind,
    /// The whole body's mass where only some of its spheres are held here (a ghost on a part of a decomposed
    /// domain holds only those that can touch the part's own), kg; `None`: the sum of its spheres' (not written
    /// then, so that a scene's files do not change).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<f64>,
}

impl Body {
    /// The sphere indices of this body.
    pub fn spheres(&self) -> Range<usize> {
        self.first..self.first + self.count
    }

    /// Total mass `m_p = sum m_s`, kg (or the whole body's, where only some of its spheres are held).
    pub fn mass(&self, spheres: &Spheres) -> f64 {
        self.mass.unwrap_or_else(|| spheres.mass[self.spheres()].iter().sum())
    }

    /// Centre of mass `X = sum m_s x_s / m_p`, the spheres unwrapped about the first one with the
    /// space's minimum-image displacement `displacement(a, b) = a - b` (of the spheres held: a ghost holding
    /// only some of its body's has no centre here).
    pub fn centre_of_mass(&self, spheres: &Spheres, displacement: impl Fn(&Vec3, &Vec3) -> Vec3) -> Vec3 {
        let anchor = spheres.position[self.first];
        let mut weighted = Vec3::zeros();
        let mut mass = 0.0;
        for s in self.spheres() {
            weighted += spheres.mass[s] * displacement(&spheres.position[s], &anchor);
            mass += spheres.mass[s];
        }
        anchor + weighted / mass
    }

    /// Velocity of the centre of mass `v_O = sum m_s v_s / m_p`, m/s.
    pub fn velocity(&self, spheres: &Spheres) -> Vec3 {
        let momentum: Vec3 = self.spheres().map(|s| spheres.mass[s] * spheres.velocity[s]).sum();
        momentum / self.mass(spheres)
    }

    /// Inertia tensor about the centre of mass, `sum [J_s 1 + m_s (|r|^2 1 - r r^T)]`, with `r` the
    /// sphere's branch vector from the centre of mass.
    pub fn inertia_tensor(&self, spheres: &Spheres, displacement: impl Fn(&Vec3, &Vec3) -> Vec3) -> Mat3 {
        let centre = self.centre_of_mass(spheres, &displacement);
        self.spheres().fold(Mat3::zeros(), |tensor, s| {
            let branch_vector = displacement(&spheres.position[s], &centre);
            tensor
                + Mat3::identity() * spheres.inertia[s]
                + (Mat3::identity() * branch_vector.norm_squared() - branch_vector * branch_vector.transpose())
                    * spheres.mass[s]
        })
    }
}

/// All bodies of a scene, in sphere order: body `b` owns spheres `bodies[b].spheres()`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Bodies {
    /// The bodies, ordered by their first sphere.
    pub list: Vec<Body>,
}

impl Bodies {
    /// Number of bodies.
    pub fn len(&self) -> usize {
        self.list.len()
    }

    /// True when there are no bodies.
    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Appends a body that owns the next `count` spheres after the previous body and returns its index.
    pub fn push(&mut self, count: usize, kind: BodyKind) -> u32 {
        let first = self.list.last().map_or(0, |b| b.first + b.count);
        self.list.push(Body { first, count, kind, mass: None });
        (self.list.len() - 1) as u32
    }

    /// True when some body is a rigid clump.
    pub fn any_rigid(&self) -> bool {
        self.list.iter().any(|b| b.kind == BodyKind::Rigid)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn rod(n: usize, radius: f64) -> (Spheres, Bodies) {
        let mut spheres = Spheres::default();
        let mut bodies = Bodies::default();
        let b = bodies.push(n, BodyKind::Rigid);
        for k in 0..n {
            spheres.push(Vec3::new(2.0 * radius * k as f64, 0.0, 0.0), radius, 1000.0, b);
        }
        (spheres, bodies)
    }

    #[test]
    fn a_straight_rod_has_its_centre_in_the_middle_and_the_parallel_axis_inertia() {
        let (spheres, bodies) = rod(4, 1.0);
        let body = &bodies.list[0];
        let plain = |a: &Vec3, b: &Vec3| a - b;
        let centre = body.centre_of_mass(&spheres, plain);
        assert_relative_eq!(centre, Vec3::new(3.0, 0.0, 0.0), epsilon = 1e-12);
        let tensor = body.inertia_tensor(&spheres, plain);
        let m = spheres.mass[0];
        let j = spheres.inertia[0];
        // Offsets ±1, ±3 along x: transverse inertia 4 J + m (1 + 1 + 9 + 9), axial 4 J.
        assert_relative_eq!(tensor[(0, 0)], 4.0 * j, max_relative = 1e-12);
        assert_relative_eq!(tensor[(1, 1)], 4.0 * j + 20.0 * m, max_relative = 1e-12);
        assert_relative_eq!(tensor[(2, 2)], 4.0 * j + 20.0 * m, max_relative = 1e-12);
        assert!(tensor[(0, 1)].abs() < 1e-12 * tensor[(1, 1)]);
    }

    #[test]
    fn the_centre_of_mass_is_found_across_a_periodic_wrap() {
        let (mut spheres, bodies) = rod(2, 1.0);
        let length = 10.0;
        // The second sphere sits wrapped to the far side of a periodic box of length 10.
        spheres.position[0] = Vec3::new(9.5, 0.0, 0.0);
        spheres.position[1] = Vec3::new(1.5, 0.0, 0.0);
        let periodic = |a: &Vec3, b: &Vec3| {
            let mut d = a - b;
            d.x -= length * (d.x / length).round();
            d
        };
        let centre = bodies.list[0].centre_of_mass(&spheres, periodic);
        assert_relative_eq!(centre.x, 10.5, epsilon = 1e-12);
    }
}
