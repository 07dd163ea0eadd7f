//! Bond breakage (Potyondy & Cundall 2004): the largest stresses in the bond cylinder against strengths.
//!
//! With the tensile normal force `F_n > 0` (stretching), the bending moment `M_t`, the shear force
//! `F_t` and the twisting moment `M_n` carried by a cylinder of radius `r_b`:
//!
//! - largest tensile stress `sigma_t = F_n/A + |M_t| r_b / I`,
//! - largest compressive stress `sigma_c = -F_n/A + |M_t| r_b / I`,
//! - largest shear stress `tau = |F_t|/A + |M_n| r_b / I_p`.
//!
//! For a stretched bond `sigma_t` is the issue's `|F_n|/A + |M_t| r_b/I`; for a compressed one `sigma_c`
//! is. Both are checked, each against its own strength, so a compressed bond bent far enough still fails
//! in tension on its convex side. Breakage is off unless [`crate::BondProperties::strength`] is set.

use crate::BondProperties;
use serde::{Deserialize, Serialize};

/// Strengths of the bond material, Pa.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondStrength {
    /// Largest tensile stress the bond bears, Pa.
    pub tensile: f64,
    /// Largest compressive stress the bond bears, Pa.
    pub compressive: f64,
    /// Largest shear stress the bond bears, Pa.
    pub shear: f64,
}

/// Why a bond broke.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum BondFailure {
    /// `F_n/A + |M_t| r_b/I` exceeded the tensile strength.
    Tension,
    /// `-F_n/A + |M_t| r_b/I` exceeded the compressive strength.
    Compression,
    /// `|F_t|/A + |M_n| r_b/I_p` exceeded the shear strength.
    Shear,
}

impl BondStrength {
    /// `Err((name, value))` for the first strength that is not a finite number > 0.
    pub fn validate(&self) -> Result<(), (&'static str, f64)> {
        for (name, value) in [("tensile", self.tensile), ("compressive", self.compressive), ("shear", self.shear)] {
            if !(value.is_finite() && value > 0.0) {
                return Err((name, value));
            }
        }
        Ok(())
    }

    /// The failure, if any, of a bond of `properties` carrying elastic loads `normal_force` (`F_n`,
    /// positive in tension), `shear_force` (`|F_t|`), `twist_moment` (`|M_n|`), `bending_moment` (`|M_t|`).
    pub fn failure(
        &self,
        properties: &BondProperties,
        normal_force: f64,
        shear_force: f64,
        twist_moment: f64,
        bending_moment: f64,
    ) -> Option<BondFailure> {
        let bending_stress = bending_moment * properties.radius / properties.moment_of_area;
        let axial_stress = normal_force / properties.area;
        let shear_stress =
            shear_force / properties.area + twist_moment * properties.radius / properties.polar_moment_of_area;
        if axial_stress + bending_stress > self.tensile {
            Some(BondFailure::Tension)
        } else if -axial_stress + bending_stress > self.compressive {
            Some(BondFailure::Compression)
        } else if shear_stress > self.shear {
            Some(BondFailure::Shear)
        } else {
            None
        }
    }
}
