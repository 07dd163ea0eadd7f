//! Linear (Hooke) normal contact: `F_n = k delta`, `U_n = k delta^2 / 2`, tangent stiffness `K_n = k`.
//!
//! With the viscous damping `2 zeta sqrt(m* k) v` the impact is a damped oscillator half-period:
//! `t_c = pi / (omega_0 sqrt(1 - zeta^2))`, `COR = exp(-pi zeta / sqrt(1 - zeta^2))`, `omega_0 = sqrt(k/m*)`.

use crate::model::{NormalLaw, NormalResponse};
use serde::{Deserialize, Serialize};

/// Linear spring normal law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Hooke {
    /// Normal spring stiffness `k`, N/m.
    pub stiffness: f64,
}

impl NormalLaw for Hooke {
    #[inline]
    fn evaluate(&self, overlap: f64, _effective_radius: f64) -> NormalResponse {
        NormalResponse {
            force: self.stiffness * overlap,
            stiffness: self.stiffness,
            elastic_energy: 0.5 * self.stiffness * overlap * overlap,
        }
    }
}

/// Restitution of a linear spring–dashpot impact of damping ratio `zeta < 1`,
/// `exp(-pi zeta / sqrt(1 - zeta^2))`.
pub fn linear_restitution(damping_ratio: f64) -> f64 {
    (-std::f64::consts::PI * damping_ratio / (1.0 - damping_ratio * damping_ratio).sqrt()).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_linear_restitution_matches_the_reference_values() {
        // docs/physics.md §2 quotes 4 decimals.
        assert!((linear_restitution(0.1) - 0.7292).abs() < 0.5e-4);
        assert!((linear_restitution(0.3) - 0.3723).abs() < 0.5e-4);
    }
}
