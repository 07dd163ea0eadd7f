//! The paper's contact damping (Eqs. 7–8): `F_d = -beta_c sqrt(2 m_p K) v` per direction.
//!
//! For unequal bodies `2 m_p -> 4 m*` (`m*` the reduced mass of the two *bodies*), which for equal bodies
//! (`m* = m_p/2`) is the paper's form and makes `beta_c` the damping ratio of the pair:
//! `eta = beta_c sqrt(4 m* K) = 2 beta_c sqrt(m* K)`. `K` is the *tangent* stiffness of the spring the
//! dashpot sits beside: `2 E* a` normally (Hertz), `8 G* a` tangentially (Mindlin). With `K = 2 E* a` the
//! Hertz impact's restitution does not depend on the impact speed.

use crate::model::DampingLaw;
use serde::{Deserialize, Serialize};

/// Viscous damping `eta = beta_c sqrt(4 m* K)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ViscousDamping {
    /// Damping ratio `beta_c` of the pair (0: undamped).
    pub damping_ratio: f64,
}

impl DampingLaw for ViscousDamping {
    #[inline]
    fn coefficient(&self, effective_mass: f64, stiffness: f64) -> f64 {
        self.damping_ratio * (4.0 * effective_mass * stiffness).sqrt()
    }

    fn damps(&self) -> bool {
        self.damping_ratio > 0.0
    }
}
