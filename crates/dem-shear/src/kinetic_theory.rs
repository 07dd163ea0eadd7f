//! Kinetic theory of smooth inelastic spheres in simple shear (Lun, Savage, Jeffrey & Chepurniy 1984,
//! J. Fluid Mech. 140, 223–256): the steady granular temperature, shear stress and pressure of a uniform
//! shear flow at solid fraction `nu` with restitution `e`, in the units of the shear cell
//! (`rho_p d^2 gamma_dot^2` for stresses, `d^2 gamma_dot^2` for the temperature).
//!
//! With `eta = (1 + e)/2` and the radial distribution at contact `g0` (Carnahan–Starling,
//! `g0 = (2 - nu) / (2 (1 - nu)^3)`), the constitutive functions are
//!
//! - pressure `p = rho_p f1 T`, `f1 = nu (1 + 4 eta nu g0)`;
//! - shear viscosity `mu = rho_p d sqrt(T) f2`,
//!   `f2 = 5 sqrt(pi)/96 [ (1 + 8/5 eta nu g0)(1 + 8/5 eta (3 eta - 2) nu g0) / (eta (2 - eta) g0)
//!   + 768/(25 pi) eta nu^2 g0 ]`;
//! - collisional dissipation `Gamma = rho_p f5 T^(3/2) / d`, `f5 = 48/sqrt(pi) eta (1 - eta) nu^2 g0`.
//!
//! In steady simple shear the work of the shear stress is dissipated, `mu gamma_dot^2 = Gamma`, so
//! `T* = f2 / f5`, `tau* = f2^(3/2) / f5^(1/2)` and `p* = f1 f2 / f5`. For `e = 1` the shear viscosity
//! reduces to Enskog's dense-gas value (to its first Sonine approximation), which the tests check.

use std::f64::consts::PI;

/// What the theory predicts for a steady simple shear flow.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimpleShearTheory {
    /// Granular temperature `T / (d^2 gamma_dot^2)` (`T` is a third of the mean squared fluctuation velocity).
    pub temperature: f64,
    /// Shear stress `tau / (rho_p d^2 gamma_dot^2)`.
    pub shear_stress: f64,
    /// Pressure `p / (rho_p d^2 gamma_dot^2)`.
    pub pressure: f64,
}

/// The radial distribution function at contact of hard spheres at solid fraction `nu` (Carnahan–Starling).
pub fn radial_distribution(nu: f64) -> f64 {
    (2.0 - nu) / (2.0 * (1.0 - nu).powi(3))
}

/// `f1`, `f2`, `f5` of Lun et al. (1984) at solid fraction `nu` and restitution `e`.
pub fn lun_functions(nu: f64, e: f64) -> (f64, f64, f64) {
    let eta = 0.5 * (1.0 + e);
    let g0 = radial_distribution(nu);
    let f1 = nu * (1.0 + 4.0 * eta * nu * g0);
    let f2 = 5.0 * PI.sqrt() / 96.0
        * ((1.0 + 1.6 * eta * nu * g0) * (1.0 + 1.6 * eta * (3.0 * eta - 2.0) * nu * g0) / (eta * (2.0 - eta) * g0)
            + 768.0 / (25.0 * PI) * eta * nu * nu * g0);
    let f5 = 48.0 / PI.sqrt() * eta * (1.0 - eta) * nu * nu * g0;
    (f1, f2, f5)
}

/// The steady simple shear flow of smooth spheres at solid fraction `nu` in (0, 0.5) with restitution
/// `e` in (0, 1) (`None` outside: elastic spheres heat without bound).
pub fn lun_simple_shear(nu: f64, e: f64) -> Option<SimpleShearTheory> {
    if !(nu > 0.0 && nu < 0.5 && e > 0.0 && e < 1.0) {
        return None;
    }
    let (f1, f2, f5) = lun_functions(nu, e);
    let temperature = f2 / f5;
    Some(SimpleShearTheory { temperature, shear_stress: f2 * temperature.sqrt(), pressure: f1 * temperature })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elastic_viscosity_is_enskogs_dense_gas_viscosity() {
        // Enskog (Chapman & Cowling 1970, eq. 16.41): mu / mu_0 = 1/g0 + 3.2 nu + 12.18 nu^2 g0 with
        // mu_0 = 5 sqrt(pi)/96 rho_p d sqrt(T); Lun's first-Sonine coefficient 2.56 + 768/(25 pi) = 12.34
        // replaces 12.18 (1.3 % of that term). Checked at nu = 0.1: the difference is that term's.
        let nu = 0.1;
        let g0 = radial_distribution(nu);
        let (_, f2, _) = lun_functions(nu, 1.0);
        let mu_0 = 5.0 * PI.sqrt() / 96.0;
        let enskog = 1.0 / g0 + 3.2 * nu + 12.18 * nu * nu * g0;
        let lun = 1.0 / g0 + 3.2 * nu + (2.56 + 768.0 / (25.0 * PI)) * nu * nu * g0;
        assert!((f2 / mu_0 - lun).abs() < 1e-12 * lun, "{} vs {lun}", f2 / mu_0);
        assert!((lun - enskog).abs() < 0.2 * nu * nu * g0, "{lun} vs {enskog}");
    }

    #[test]
    fn the_dilute_limit_is_the_dilute_gas() {
        // nu -> 0: g0 -> 1, f2 -> 5 sqrt(pi)/96 / (eta (2 - eta)), f5 -> 48/sqrt(pi) eta (1-eta) nu^2:
        // T* = f2/f5 grows as 1/nu^2 and tau* = f2^1.5/f5^0.5 as 1/nu.
        let e = 0.9;
        let (a, b) = (lun_simple_shear(1e-4, e).unwrap(), lun_simple_shear(2e-4, e).unwrap());
        assert!((a.temperature / b.temperature - 4.0).abs() < 1e-3, "{a:?} {b:?}");
        assert!((a.shear_stress / b.shear_stress - 2.0).abs() < 1e-3, "{a:?} {b:?}");
    }

    #[test]
    fn the_energy_balance_holds_and_stresses_fall_with_restitution() {
        // mu gamma_dot^2 = Gamma in the units used: tau* = f5 T*^1.5 (both sides of the balance).
        for (nu, e) in [(0.05, 0.8), (0.1, 0.9), (0.2, 0.95)] {
            let t = lun_simple_shear(nu, e).unwrap();
            let (_, _, f5) = lun_functions(nu, e);
            assert!((t.shear_stress - f5 * t.temperature.powf(1.5)).abs() < 1e-12 * t.shear_stress);
        }
        let (lo, hi) = (lun_simple_shear(0.1, 0.8).unwrap(), lun_simple_shear(0.1, 0.95).unwrap());
        assert!(hi.shear_stress > lo.shear_stress && hi.pressure > lo.pressure);
        assert!(lun_simple_shear(0.1, 1.0).is_none() && lun_simple_shear(0.0, 0.9).is_none());
    }

    #[test]
    fn a_hand_computed_point() {
        // nu = 0.1, e = 0.9, computed apart from this code (Python, the formulas of the header):
        // g0 = 1.9/(2 0.9^3) = 1.303155, f2 = 0.1105854, f5 = 0.01676316, T* = 6.596929, tau* = 0.2840329,
        // p* = 0.9863721. Agreement to 1e-6 relative: the printed digits.
        let t = lun_simple_shear(0.1, 0.9).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() < 1e-6 * b;
        assert!(close(radial_distribution(0.1), 1.303155), "{}", radial_distribution(0.1));
        assert!(close(t.temperature, 6.596929) && close(t.shear_stress, 0.2840329), "{t:?}");
        assert!(close(t.pressure, 0.9863721), "{t:?}");
    }
}
