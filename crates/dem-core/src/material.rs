//! Materials of spheres, contacts and bonds, validated on construction.
//!
//! A material that reaches the physics is always valid: positive moduli and densities, Poisson ratio in
//! `(-1, 0.5)`, non-negative damping ratios and friction. The error names the field, the value and what
//! is allowed, so the CLI can point at the line of the scene file.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A material value outside its physical range.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("`{field}` is {value}, but it must be {allowed}")]
pub struct MaterialError {
    /// The name of the offending field, as written in scene files.
    pub field: &'static str,
    /// The value given.
    pub value: f64,
    /// What would be valid, in words.
    pub allowed: &'static str,
}

fn positive(field: &'static str, value: f64) -> Result<(), MaterialError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(MaterialError { field, value, allowed: "a finite number > 0" })
    }
}

fn non_negative(field: &'static str, value: f64) -> Result<(), MaterialError> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(MaterialError { field, value, allowed: "a finite number >= 0" })
    }
}

fn poisson(field: &'static str, value: f64) -> Result<(), MaterialError> {
    if value.is_finite() && value > -1.0 && value < 0.5 {
        Ok(())
    } else {
        Err(MaterialError { field, value, allowed: "in (-1, 0.5)" })
    }
}

/// The solid the spheres are made of.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereMaterial {
    /// Density `rho_p`, kg/m³.
    pub density: f64,
}

impl SphereMaterial {
    /// A validated sphere material.
    pub fn new(density: f64) -> Result<Self, MaterialError> {
        let material = Self { density };
        material.validate()?;
        Ok(material)
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), MaterialError> {
        positive("density", self.density)
    }
}

/// Elastic and dissipative properties of the surface that spheres of different bodies touch with.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactMaterial {
    /// Young's modulus `E_c`, Pa.
    pub youngs_modulus: f64,
    /// Poisson ratio `nu_c`, in (-1, 0.5).
    pub poisson_ratio: f64,
    /// Coulomb friction coefficient `mu` (0: frictionless, no tangential history is kept).
    pub friction: f64,
    /// Contact damping ratio `beta_c` of Eqs. 7–8.
    pub damping_ratio: f64,
}

impl ContactMaterial {
    /// A validated contact material.
    pub fn new(
        youngs_modulus: f64,
        poisson_ratio: f64,
        friction: f64,
        damping_ratio: f64,
    ) -> Result<Self, MaterialError> {
        let material = Self { youngs_modulus, poisson_ratio, friction, damping_ratio };
        material.validate()?;
        Ok(material)
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), MaterialError> {
        positive("youngs_modulus", self.youngs_modulus)?;
        poisson("poisson_ratio", self.poisson_ratio)?;
        non_negative("friction", self.friction)?;
        non_negative("damping_ratio", self.damping_ratio)
    }

    /// Shear modulus `G = E / (2 (1 + nu))`, Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Effective modulus of a pair, `1/E* = (1-nu_i^2)/E_i + (1-nu_j^2)/E_j`.
    pub fn effective_modulus(&self, other: &Self) -> f64 {
        1.0 / ((1.0 - self.poisson_ratio.powi(2)) / self.youngs_modulus
            + (1.0 - other.poisson_ratio.powi(2)) / other.youngs_modulus)
    }

    /// Effective shear modulus of a pair, `1/G* = (2-nu_i)/G_i + (2-nu_j)/G_j`.
    pub fn effective_shear_modulus(&self, other: &Self) -> f64 {
        1.0 / ((2.0 - self.poisson_ratio) / self.shear_modulus() + (2.0 - other.poisson_ratio) / other.shear_modulus())
    }
}

/// Properties of the elastic bonds that join neighbouring spheres of one rod (paper Eqs. 1–4, 9–12).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BondMaterial {
    /// Bond Young's modulus `E_b`, Pa.
    pub youngs_modulus: f64,
    /// Bond Poisson ratio `xi`, in (-1, 0.5); `G_b = E_b / (2 (1 + xi))`.
    pub poisson_ratio: f64,
    /// Bond damping ratio `beta_b` of Eqs. 9–12.
    pub damping_ratio: f64,
}

impl BondMaterial {
    /// A validated bond material.
    pub fn new(youngs_modulus: f64, poisson_ratio: f64, damping_ratio: f64) -> Result<Self, MaterialError> {
        let material = Self { youngs_modulus, poisson_ratio, damping_ratio };
        material.validate()?;
        Ok(material)
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), MaterialError> {
        positive("youngs_modulus", self.youngs_modulus)?;
        poisson("poisson_ratio", self.poisson_ratio)?;
        non_negative("damping_ratio", self.damping_ratio)
    }

    /// Bond shear modulus `G_b = E_b / (2 (1 + xi))`, Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn invalid_modulus() -> impl Strategy<Value = f64> {
        prop_oneof![Just(0.0), Just(f64::NAN), Just(f64::INFINITY), -1e12..=0.0]
    }

    fn invalid_poisson() -> impl Strategy<Value = f64> {
        prop_oneof![Just(-1.0), Just(0.5), Just(f64::NAN), 0.5..10.0, -10.0..=-1.0]
    }

    fn invalid_ratio() -> impl Strategy<Value = f64> {
        prop_oneof![Just(f64::NAN), Just(f64::NEG_INFINITY), -10.0..-1e-300]
    }

    proptest! {
        #[test]
        fn valid_values_are_accepted(e in 1e-3..1e12, nu in -0.999..0.499, mu in 0.0..2.0, beta in 0.0..5.0) {
            prop_assert!(ContactMaterial::new(e, nu, mu, beta).is_ok());
            prop_assert!(BondMaterial::new(e, nu, beta).is_ok());
            prop_assert!(SphereMaterial::new(e).is_ok());
        }

        #[test]
        fn a_non_positive_or_non_finite_modulus_is_rejected_by_name(e in invalid_modulus()) {
            let error = ContactMaterial::new(e, 0.3, 0.0, 0.0).unwrap_err();
            prop_assert_eq!(error.field, "youngs_modulus");
            let error = BondMaterial::new(e, 0.3, 0.0).unwrap_err();
            prop_assert_eq!(error.field, "youngs_modulus");
            let error = SphereMaterial::new(e).unwrap_err();
            prop_assert_eq!(error.field, "density");
        }

        #[test]
        fn a_poisson_ratio_outside_minus_one_to_half_is_rejected(nu in invalid_poisson()) {
            let error = ContactMaterial::new(1e8, nu, 0.0, 0.0).unwrap_err();
            prop_assert_eq!(error.field, "poisson_ratio");
            prop_assert_eq!(error.allowed, "in (-1, 0.5)");
            prop_assert_eq!(BondMaterial::new(1e8, nu, 0.0).unwrap_err().field, "poisson_ratio");
        }

        #[test]
        fn negative_damping_and_friction_are_rejected(x in invalid_ratio()) {
            prop_assert_eq!(ContactMaterial::new(1e8, 0.3, x, 0.0).unwrap_err().field, "friction");
            prop_assert_eq!(ContactMaterial::new(1e8, 0.3, 0.0, x).unwrap_err().field, "damping_ratio");
            prop_assert_eq!(BondMaterial::new(1e8, 0.3, x).unwrap_err().field, "damping_ratio");
        }
    }

    #[test]
    fn the_error_message_says_field_value_and_range() {
        let error = ContactMaterial::new(1e8, 0.7, 0.0, 0.0).unwrap_err();
        assert_eq!(error.to_string(), "`poisson_ratio` is 0.7, but it must be in (-1, 0.5)");
    }

    #[test]
    fn effective_moduli_of_equal_materials_match_the_closed_forms() {
        let m = ContactMaterial::new(1e8, 0.3, 0.0, 0.0).unwrap();
        // E* = E / (2 (1 - nu^2)), G* = G / (2 (2 - nu)).
        let e_star = 1e8 / (2.0 * (1.0 - 0.09));
        let g_star = m.shear_modulus() / (2.0 * 1.7);
        assert!((m.effective_modulus(&m) / e_star - 1.0).abs() < 1e-14);
        assert!((m.effective_shear_modulus(&m) / g_star - 1.0).abs() < 1e-14);
    }
}
