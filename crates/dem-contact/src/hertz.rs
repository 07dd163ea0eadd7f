//! Hertz normal contact: `F_n = 4/3 E* sqrt(R*) delta^(3/2)` (Thornton & Yin 1991; paper ref. \[3\]).
//!
//! Contact radius `a = sqrt(R* delta)`; the tangent stiffness `K_n = dF_n/d delta = 2 E* a` is what the
//! paper's damping (Eqs. 7–8) uses; stored energy `U_n = 8/15 E* sqrt(R*) delta^(5/2)`.
//! Closed forms for an undamped head-on impact at speed `v0` (bodies of reduced mass `m*`):
//! `delta_max = (15 m* v0^2 / (16 E* sqrt(R*)))^(2/5)` and `t_c = 2.9433 delta_max / v0`
//! `= 2.868 (m*^2 / (R* E*^2 v0))^(1/5)`.

use crate::model::{NormalLaw, NormalResponse};
use dem_core::ContactMaterial;
use serde::{Deserialize, Serialize};

/// Hertz normal law for two elastic spheres.
///
/// ```
/// use dem_contact::{Hertz, NormalLaw};
/// // E* = 3/4 Pa, R* = 1 m, delta = 1 m: F = 4/3 * 3/4 = 1 N, K = 2 * 3/4 = 1.5 N/m, U = 2/5 J.
/// let response = Hertz { effective_modulus: 0.75 }.evaluate(1.0, 1.0);
/// assert_eq!((response.force, response.stiffness, response.elastic_energy), (1.0, 1.5, 0.4));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hertz {
    /// Effective Young's modulus `E*` of the pair, Pa.
    pub effective_modulus: f64,
}

impl Hertz {
    /// Hertz law between spheres of materials `a` and `b`: `1/E* = (1-nu_a^2)/E_a + (1-nu_b^2)/E_b`.
    pub fn between(a: &ContactMaterial, b: &ContactMaterial) -> Self {
        Self { effective_modulus: a.effective_modulus(b) }
    }
}

impl NormalLaw for Hertz {
    #[inline]
    fn evaluate(&self, overlap: f64, effective_radius: f64) -> NormalResponse {
        let contact_radius = (effective_radius * overlap).sqrt();
        let force = 4.0 / 3.0 * self.effective_modulus * contact_radius * overlap;
        NormalResponse {
            force,
            stiffness: 2.0 * self.effective_modulus * contact_radius,
            elastic_energy: 0.4 * force * overlap,
        }
    }
}

/// `t_c / (delta_max / v0) = 2 int_0^1 dx / sqrt(1 - x^(5/2)) = (4/5) B(2/5, 1/2)`.
const CONTACT_TIME_PER_PEAK_OVERLAP: f64 = 2.943_275_184_324_705;

/// Peak overlap of an undamped Hertz impact, `delta_max = (15 m* v0^2 / (16 E* sqrt(R*)))^(2/5)`, m.
pub fn hertz_peak_overlap(
    effective_mass: f64,
    effective_radius: f64,
    effective_modulus: f64,
    impact_speed: f64,
) -> f64 {
    (15.0 * effective_mass * impact_speed * impact_speed / (16.0 * effective_modulus * effective_radius.sqrt()))
        .powf(0.4)
}

/// Duration of an undamped Hertz impact, `t_c = 2.9433 delta_max / v0 = 2.868 (m*^2/(R* E*^2 v0))^(1/5)`, s.
pub fn hertz_contact_time(
    effective_mass: f64,
    effective_radius: f64,
    effective_modulus: f64,
    impact_speed: f64,
) -> f64 {
    CONTACT_TIME_PER_PEAK_OVERLAP
        * hertz_peak_overlap(effective_mass, effective_radius, effective_modulus, impact_speed)
        / impact_speed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_reference_impact_has_the_tabulated_peak_overlap_and_contact_time() {
        // docs/physics.md §2: d = 1 mm, rho = 2500, E = 1e8, nu = 0.3, v0 = 1 m/s.
        let radius = 0.5e-3;
        let mass = dem_core::sphere_mass(2500.0, radius);
        let material = ContactMaterial::new(1e8, 0.3, 0.0, 0.0).unwrap();
        let (m, r, e) = (dem_core::reduced(mass, mass), 0.5 * radius, material.effective_modulus(&material));
        // The reference quotes 5 and 4 significant figures: half a unit in the last place.
        assert!((hertz_peak_overlap(m, r, e, 1.0) / 1.3791e-5 - 1.0).abs() < 0.5e-4 / 1.3791);
        assert!((hertz_contact_time(m, r, e, 1.0) / 4.059e-5 - 1.0).abs() < 0.5e-3 / 4.059);
    }

    #[test]
    fn the_two_forms_of_the_contact_time_agree() {
        let (m, r, e, v): (f64, f64, f64, f64) = (3.0e-6, 2.0e-4, 7.0e7, 2.5);
        let short_form = 2.868 * (m * m / (r * e * e * v)).powf(0.2);
        // 2.868 is the rounded constant: agreement to its 4 figures.
        assert!((hertz_contact_time(m, r, e, v) / short_form - 1.0).abs() < 2e-4);
    }
}
