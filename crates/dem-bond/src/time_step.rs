//! Stable time step of an explicit (velocity-Verlet / central-difference) scheme for bonded chains
//! (physics.md §4).
//!
//! A chain of spheres of mass `m` and inertia `J` joined by identical bonds has three branches of modes;
//! each is bounded by its mode at the wavenumber that maximises the frequency:
//!
//! - axial: neighbours in antiphase, `omega^2 = 4 K_n / m`;
//! - twisting: `omega^2 = 4 K_tor / J`;
//! - shear–bending, where transverse displacement `y` and rotation `theta` couple. For a wave
//!   `(y, theta) e^(i k q)` with `S = sin(q/2)`, `C = cos(q/2)`, the stiffness is
//!   `[[4 K_t S^2, i l K_t sin q], [-i l K_t sin q, K_t l^2 C^2 + 4 K_ben S^2]]` against `diag(m, J)`. With
//!   `x = S^2` its trace is `T = alpha + beta x` (`alpha = K_t l^2/J`,
//!   `beta = 4 K_t/m + 4 K_ben/J - alpha`) and its determinant `gamma x^2` (`gamma = 16 K_t K_ben/(m J)`),
//!   so `omega^2(x) = T/2 + sqrt(T^2/4 - gamma x^2)`, concave in `x`: the largest value is at `x = 0`,
//!   `x = 1` or the stationary point `x* = -(alpha beta/2)/(beta^2/4 - gamma)`.
//!
//! Undamped, the central-difference scheme is stable for `omega dt < 2`, so the axial limit is
//! `dt < sqrt(m/K_n)`. With viscous damping of ratio `zeta` evaluated from the lagged velocity the limit
//! becomes `omega dt < 2 (sqrt(1 + zeta^2) - zeta)`. Dampers proportional to the stiffnesses give the
//! antiphase axial mode `zeta = c_n omega / (2 K_n)` (`sqrt(2) beta_b` for equal spheres), likewise for
//! twisting; the shear–bending branch mixes two dampers and is given the larger ratio,
//! `zeta = omega/2 max(c_t/K_t, c_ben/K_ben)`, an upper bound on its modal damping.

use crate::BondProperties;
use serde::{Deserialize, Serialize};

/// Which branch of a chain's vibration sets the time-step limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum BondMode {
    /// Stretching, `omega^2 = 4 K_n/m`.
    Axial,
    /// Coupled shear, bending and rotation of the spheres.
    Bending,
    /// Twisting, `omega^2 = 4 K_tor/J`.
    Twisting,
}

/// Largest stable `dt` for a mode of angular frequency `omega` and damping ratio `zeta`:
/// `2 (sqrt(1 + zeta^2) - zeta) / omega`.
fn damped_limit(omega: f64, zeta: f64) -> f64 {
    2.0 * ((1.0 + zeta * zeta).sqrt() - zeta) / omega
}

/// Highest squared frequency of the shear–bending branch, `max_x omega^2(x)` over `x = sin^2(q/2) in [0, 1]`.
fn bending_branch_omega_squared(properties: &BondProperties, mass: f64, inertia: f64) -> f64 {
    let k_t = properties.shear_stiffness;
    let k_ben = properties.bending_stiffness;
    let l = properties.rest_length;
    let alpha = k_t * l * l / inertia;
    let beta = 4.0 * k_t / mass + 4.0 * k_ben / inertia - alpha;
    let gamma = 16.0 * k_t * k_ben / (mass * inertia);
    let omega_squared = |x: f64| {
        let trace = alpha + beta * x;
        0.5 * trace + (0.25 * trace * trace - gamma * x * x).max(0.0).sqrt()
    };
    let stationary = -(0.5 * alpha * beta) / (0.25 * beta * beta - gamma);
    let mut largest = omega_squared(0.0).max(omega_squared(1.0));
    if (0.0..=1.0).contains(&stationary) {
        largest = largest.max(omega_squared(stationary));
    }
    largest
}

/// Critical time step of a chain of spheres like `i` (`mass_i`, `inertia_i`) joined by bonds like this one,
/// and the mode that sets it; the engine takes the minimum over bonds and both of their spheres.
pub fn critical_time_step(properties: &BondProperties, mass_i: f64, inertia_i: f64) -> (f64, BondMode) {
    let axial_omega = (4.0 * properties.normal_stiffness / mass_i).sqrt();
    let axial_zeta = properties.normal_damping * axial_omega / (2.0 * properties.normal_stiffness);
    let twist_omega = (4.0 * properties.twist_stiffness / inertia_i).sqrt();
    let twist_zeta = properties.twist_damping * twist_omega / (2.0 * properties.twist_stiffness);
    let bending_omega = bending_branch_omega_squared(properties, mass_i, inertia_i).sqrt();
    let damping_per_stiffness = (properties.shear_damping / properties.shear_stiffness)
        .max(properties.bending_damping / properties.bending_stiffness);
    let bending_zeta = 0.5 * bending_omega * damping_per_stiffness;
    [
        (damped_limit(axial_omega, axial_zeta), BondMode::Axial),
        (damped_limit(bending_omega, bending_zeta), BondMode::Bending),
        (damped_limit(twist_omega, twist_zeta), BondMode::Twisting),
    ]
    .into_iter()
    .fold((f64::INFINITY, BondMode::Axial), |best, candidate| if candidate.0 < best.0 { candidate } else { best })
}
