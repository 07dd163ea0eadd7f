//! Per-bond constants of the bonded-particle model (paper Eqs. 1–4 and 9–12), computed once per bond.
//!
//! A cylinder of radius `r_b` and length `l_b` joins the two sphere centres:
//! `A = pi r_b^2`, `I = pi r_b^4 / 4`, `I_p = pi r_b^4 / 2`, and
//! `K_n = E_b A / l_b`, `K_t = G_b A / l_b`, `K_tor = G_b I_p / l_b`, `K_ben = E_b I / l_b`.
//! Damping (Eqs. 9–12) `c = beta_b sqrt(2 m_s K)` for translation and `beta_b sqrt(2 J_s K)` for
//! rotation, generalised to unequal spheres by `2 m_s -> 4 m*`, `2 J_s -> 4 J*` so that `beta_b` stays
//! the damping ratio of the two-sphere oscillator.

use crate::breakage::BondStrength;
use dem_core::{BondMaterial, reduced, sphere_inertia, sphere_mass};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Per-bond constants, computed once when the bond is made.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondProperties {
    /// Bond radius `r_b = min(r_i, r_j)` (`= r_s` for equal spheres), m.
    pub radius: f64,
    /// Rest length `l_b`, the centre distance when the bond was made (`2 r_s` for touching spheres), m.
    pub rest_length: f64,
    /// Cross-section `A = pi r_b^2`, m².
    pub area: f64,
    /// Second moment of area `I = pi r_b^4 / 4`, m⁴.
    pub moment_of_area: f64,
    /// Polar moment of area `I_p = pi r_b^4 / 2`, m⁴.
    pub polar_moment_of_area: f64,
    /// `K_n = E_b A / l_b` (Eq. 1), N/m.
    pub normal_stiffness: f64,
    /// `K_t = G_b A / l_b` (Eq. 2), N/m.
    pub shear_stiffness: f64,
    /// `K_tor = G_b I_p / l_b` (Eq. 3), N m/rad.
    pub twist_stiffness: f64,
    /// `K_ben = E_b I / l_b` (Eq. 4), N m/rad.
    pub bending_stiffness: f64,
    /// `c_n = beta_b sqrt(4 m* K_n)` (Eq. 9), N s/m.
    pub normal_damping: f64,
    /// `c_t = beta_b sqrt(4 m* K_t)` (Eq. 10), N s/m.
    pub shear_damping: f64,
    /// `c_tor = beta_b sqrt(4 J* K_tor)` (Eq. 11), N m s/rad.
    pub twist_damping: f64,
    /// `c_ben = beta_b sqrt(4 J* K_ben)` (Eq. 12), N m s/rad.
    pub bending_damping: f64,
    /// Strength for breakage; `None` (the default) keeps the bond forever.
    pub strength: Option<BondStrength>,
}

impl BondProperties {
    /// The constants of a bond between spheres `i` and `j` made at centre distance `rest_length`.
    ///
    /// `r_b = min(r_i, r_j)`; reduced mass `m* = m_i m_j / (m_i + m_j)` and inertia `J*` likewise.
    #[expect(
        clippy::too_many_arguments,
        reason = "the two spheres' radii, masses and inertias are what a bond is made of"
    )]
    pub fn new(
        material: &BondMaterial,
        radius_i: f64,
        radius_j: f64,
        rest_length: f64,
        mass_i: f64,
        mass_j: f64,
        inertia_i: f64,
        inertia_j: f64,
    ) -> Self {
        let radius = radius_i.min(radius_j);
        let area = PI * radius.powi(2);
        let moment_of_area = PI * radius.powi(4) / 4.0;
        let polar_moment_of_area = PI * radius.powi(4) / 2.0;
        let youngs_modulus = material.youngs_modulus;
        let shear_modulus = material.shear_modulus();
        let normal_stiffness = youngs_modulus * area / rest_length;
        let shear_stiffness = shear_modulus * area / rest_length;
        let twist_stiffness = shear_modulus * polar_moment_of_area / rest_length;
        let bending_stiffness = youngs_modulus * moment_of_area / rest_length;
        let beta = material.damping_ratio;
        let reduced_mass = reduced(mass_i, mass_j);
        let reduced_inertia = reduced(inertia_i, inertia_j);
        Self {
            radius,
            rest_length,
            area,
            moment_of_area,
            polar_moment_of_area,
            normal_stiffness,
            shear_stiffness,
            twist_stiffness,
            bending_stiffness,
            normal_damping: beta * (4.0 * reduced_mass * normal_stiffness).sqrt(),
            shear_damping: beta * (4.0 * reduced_mass * shear_stiffness).sqrt(),
            twist_damping: beta * (4.0 * reduced_inertia * twist_stiffness).sqrt(),
            bending_damping: beta * (4.0 * reduced_inertia * bending_stiffness).sqrt(),
            strength: None,
        }
    }

    /// The paper's bond between two touching solid spheres of equal `radius` and `density`:
    /// `r_b = r_s`, `l_b = 2 r_s`, `m_s = rho 4/3 pi r_s^3`, `J_s = 2/5 m_s r_s^2`.
    pub fn touching_equal_spheres(material: &BondMaterial, radius: f64, density: f64) -> Self {
        let mass = sphere_mass(density, radius);
        let inertia = sphere_inertia(mass, radius);
        Self::new(material, radius, radius, 2.0 * radius, mass, mass, inertia, inertia)
    }

    /// The same bond with breakage enabled at `strength`.
    pub fn with_strength(self, strength: BondStrength) -> Self {
        Self { strength: Some(strength), ..self }
    }

    /// Stored energy of Eq. 16 from the elastic loads:
    /// `F_n^2/(2 K_n) + |F_t|^2/(2 K_t) + M_n^2/(2 K_tor) + |M_t|^2/(2 K_ben)`, J.
    pub fn potential_energy(&self, normal_force: f64, shear_force_sq: f64, twist_moment: f64, bending_sq: f64) -> f64 {
        0.5 * (normal_force * normal_force / self.normal_stiffness
            + shear_force_sq / self.shear_stiffness
            + twist_moment * twist_moment / self.twist_stiffness
            + bending_sq / self.bending_stiffness)
    }

    /// True when any of the four dampers is on.
    pub fn is_damped(&self) -> bool {
        [self.normal_damping, self.shear_damping, self.twist_damping, self.bending_damping].iter().any(|&c| c != 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn equal_spheres_give_the_papers_stiffnesses_and_damping() {
        let material = BondMaterial::new(1e8, 0.3, 0.5).unwrap();
        let r = 0.5e-3;
        let p = BondProperties::touching_equal_spheres(&material, r, 2500.0);
        let m = sphere_mass(2500.0, r);
        let j = sphere_inertia(m, r);
        let g = 1e8 / 2.6;
        // K_n = E pi r^2 / (2 r) = E pi r / 2, K_ben = E pi r^4 / 4 / (2 r) = E pi r^3 / 8, exact closed forms.
        assert_relative_eq!(p.normal_stiffness, 1e8 * PI * r / 2.0, max_relative = 1e-15);
        assert_relative_eq!(p.shear_stiffness, g * PI * r / 2.0, max_relative = 1e-15);
        assert_relative_eq!(p.twist_stiffness, g * PI * r.powi(3) / 4.0, max_relative = 1e-15);
        assert_relative_eq!(p.bending_stiffness, 1e8 * PI * r.powi(3) / 8.0, max_relative = 1e-15);
        // For equal spheres 4 m* = 2 m_s: the paper's Eqs. 9-12 as written.
        assert_relative_eq!(p.normal_damping, 0.5 * (2.0 * m * p.normal_stiffness).sqrt(), max_relative = 1e-14);
        assert_relative_eq!(p.bending_damping, 0.5 * (2.0 * j * p.bending_stiffness).sqrt(), max_relative = 1e-14);
        assert_eq!(p.strength, None);
    }
}
