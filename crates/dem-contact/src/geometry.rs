//! Contact geometry: everything a law needs about one touching pair, computed once per pair and step.
//!
//! With `d = x_i - x_j` (minimum image) the overlap is `delta = r_i + r_j - |d|`, the unit normal
//! `n = d/|d|` points from `j` to `i`, and the contact point sits midway through the overlap:
//! `c = x_i - n (r_i - delta/2) = x_j + n (r_j - delta/2)`. The relative velocity is that of `i`'s material
//! point at `c` minus `j`'s: `v_rel = (v_i + w_i x b_i) - (v_j + w_j x b_j)`, with `b = c - x` the branch vectors.

use dem_core::Vec3;
use serde::{Deserialize, Serialize};

/// Computed once per touching pair by the engine, in the frame of sphere `i`; `j` is the other sphere.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactGeometry {
    /// Overlap `delta = r_i + r_j - |d|` (> 0 when touching), m.
    pub overlap: f64,
    /// Unit vector from `j` to `i`: `d/|d|` with `d = x_i - x_j`.
    pub normal: Vec3,
    /// Contact point minus centre of `i`, `-n (r_i - delta/2)`, m.
    pub branch_i: Vec3,
    /// Contact point minus centre of `j`, `+n (r_j - delta/2)`, m.
    pub branch_j: Vec3,
    /// Effective radius `R* = r_i r_j / (r_i + r_j)`, m.
    pub effective_radius: f64,
    /// Reduced mass `m*` of the two *bodies* (rods) the spheres belong to, kg.
    pub effective_mass: f64,
    /// Velocity of `i`'s material point at the contact point minus `j`'s, m/s.
    pub relative_velocity: Vec3,
    /// Relative angular velocity `w_i - w_j`, rad/s.
    pub relative_angular_velocity: Vec3,
    /// Mean angular velocity `(w_i + w_j)/2`, rad/s: its component along `n` spins the contact frame.
    pub mean_angular_velocity: Vec3,
    /// Time step `dt`, s.
    pub time_step: f64,
}

impl ContactGeometry {
    /// The geometry of spheres `i` and `j` with centre difference `d = x_i - x_j`, or `None` if they do not
    /// overlap (or their centres coincide, which leaves the normal undefined).
    #[expect(clippy::too_many_arguments, reason = "the state of two spheres plus the pair's mass and step")]
    pub fn new(
        d: Vec3,
        radius_i: f64,
        radius_j: f64,
        effective_mass: f64,
        velocity_i: Vec3,
        angular_velocity_i: Vec3,
        velocity_j: Vec3,
        angular_velocity_j: Vec3,
        time_step: f64,
    ) -> Option<Self> {
        let distance = d.norm();
        let overlap = radius_i + radius_j - distance;
        if overlap <= 0.0 || distance <= 0.0 {
            return None;
        }
        let normal = d / distance;
        let branch_i = -normal * (radius_i - 0.5 * overlap);
        let branch_j = normal * (radius_j - 0.5 * overlap);
        let relative_velocity =
            (velocity_i + angular_velocity_i.cross(&branch_i)) - (velocity_j + angular_velocity_j.cross(&branch_j));
        Some(Self {
            overlap,
            normal,
            branch_i,
            branch_j,
            effective_radius: radius_i * radius_j / (radius_i + radius_j),
            effective_mass,
            relative_velocity,
            relative_angular_velocity: angular_velocity_i - angular_velocity_j,
            mean_angular_velocity: 0.5 * (angular_velocity_i + angular_velocity_j),
            time_step,
        })
    }

    /// Normal relative speed `v_n = v_rel . n`, m/s: negative while the spheres approach.
    pub fn normal_velocity(&self) -> f64 {
        self.relative_velocity.dot(&self.normal)
    }

    /// Tangential relative velocity `v_t = v_rel - (v_rel . n) n` at the contact point, m/s.
    pub fn tangential_velocity(&self) -> Vec3 {
        self.relative_velocity - self.normal * self.normal_velocity()
    }

    /// The same contact seen from `j`: normal, relative velocities and branch vectors swap or change sign.
    pub fn swapped(&self) -> Self {
        Self {
            normal: -self.normal,
            branch_i: self.branch_j,
            branch_j: self.branch_i,
            relative_velocity: -self.relative_velocity,
            relative_angular_velocity: -self.relative_angular_velocity,
            ..*self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branch_vectors_meet_at_one_contact_point() {
        let (x_i, x_j) = (Vec3::new(1.0e-3, 0.2e-3, 0.0), Vec3::new(0.1e-3, 0.0, 0.0));
        let zero = Vec3::zeros();
        let g = ContactGeometry::new(x_i - x_j, 0.5e-3, 0.45e-3, 1.0, zero, zero, zero, zero, 1e-7).unwrap();
        // Both branch vectors must reach the same point: exact up to rounding of millimetre sums.
        let gap = (x_i + g.branch_i - (x_j + g.branch_j)).norm();
        assert!(gap < 1e-18, "contact points differ by {gap} m");
        assert!((g.normal.norm() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn rolling_without_slip_has_no_tangential_velocity() {
        // Sphere i rolls on a fixed sphere j of equal size: v_i = w_i x (-b_i) gives v_rel = 0 at c.
        let r = 0.5e-3;
        let d = Vec3::new(0.0, 2.0 * r - 1e-6, 0.0);
        let w_i = Vec3::new(0.0, 0.0, 10.0);
        let zero = Vec3::zeros();
        let probe = ContactGeometry::new(d, r, r, 1.0, zero, zero, zero, zero, 1e-7).unwrap();
        let v_i = -w_i.cross(&probe.branch_i);
        let g = ContactGeometry::new(d, r, r, 1.0, v_i, w_i, zero, zero, 1e-7).unwrap();
        assert!(g.relative_velocity.norm() < 1e-15, "{}", g.relative_velocity);
        assert!(g.normal_velocity().abs() < 1e-15);
    }

    #[test]
    fn separated_or_coincident_spheres_have_no_geometry() {
        let zero = Vec3::zeros();
        let apart = Vec3::new(1.0e-3 + 1e-12, 0.0, 0.0);
        assert!(ContactGeometry::new(apart, 0.5e-3, 0.5e-3, 1.0, zero, zero, zero, zero, 1e-7).is_none());
        assert!(ContactGeometry::new(zero, 0.5e-3, 0.5e-3, 1.0, zero, zero, zero, zero, 1e-7).is_none());
    }

    #[test]
    fn approaching_spheres_have_negative_normal_velocity() {
        let zero = Vec3::zeros();
        let d = Vec3::new(0.99e-3, 0.0, 0.0);
        let v_i = Vec3::new(-1.0, 0.3, 0.0);
        let g = ContactGeometry::new(d, 0.5e-3, 0.5e-3, 1.0, v_i, zero, zero, zero, 1e-7).unwrap();
        assert_eq!(g.normal_velocity(), -1.0);
        assert_eq!(g.tangential_velocity(), Vec3::new(0.0, 0.3, 0.0));
    }
}
