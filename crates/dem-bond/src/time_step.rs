//! Stable time step of velocity Verlet for bonded chains, with the bond dampers seen at the half step
//! (docs/physics.md §4). This is the one formula: the engine's advisor (`dem-integrate`) calls [`mode_limits`].
//!
//! **The criterion.** Velocity Verlet with the damping force taken from the lagged (half-step) velocity is,
//! for a linear system of mass `M`, stiffness `K` and damping `C` (all symmetric, `K`, `C` >= 0),
//! `u_(n+1) - 2 u_n + u_(n-1) = -dt^2 M^-1 K u_n - dt M^-1 C (u_n - u_(n-1))`. With
//! `v = (u_(n+1) - u_n)/dt` it keeps `E = v^T (M - dt C/2 - dt^2 K/4) v + (u_n + u_(n+1))^T K (u_n + u_(n+1))/4`
//! non-increasing (its change over a step is `-dt/2 (v + v_old)^T C (v + v_old)`), so it is stable exactly
//! while `dt^2 K + 2 dt C < 4 M` (as quadratic forms): when that fails an eigenvalue of the step has left the
//! unit circle through `-1`. For one oscillator (`K/M = omega^2`, `C/M = 2 zeta omega`) this is
//! `omega dt < 2 (sqrt(1 + zeta^2) - zeta)`.
//!
//! **The chain.** A straight chain of spheres of mass `m` and inertia `J` joined by identical bonds
//! decouples into axial, twisting and two shear–bending branches, and each into Bloch waves `e^(i q n)`;
//! the condition is met for the chain if it is met for every wavenumber `q`. A free chain of `N` spheres
//! lacks one bond of a ring of `N` (whose modes are Bloch waves), so its `dt^2 K + 2 dt C` is below the
//! ring's and its limit at least the infinite chain's: the limits here are lower bounds, tight for long
//! chains (a free 10-sphere rod is stable up to a few per cent above them, `dem stability`).
//!
//! - axial: `K(q) = 4 K_n S^2`, `C(q) = 4 c_n S^2` with `S = sin(q/2)`; the worst wave is `q = pi`,
//!   `omega^2 = 4 K_n/m`, `zeta = c_n omega/(2 K_n)` (`sqrt(2) beta_b` for equal spheres);
//! - twisting: likewise with `K_tor`, `c_tor`, `J`;
//! - shear–bending, where the transverse displacement `y` and the rotation `theta` couple through the lever
//!   arm `l/2` (`l = l_b`): in the real basis `(i y, theta)`, with `C = cos(q/2)` and `x = S^2`,
//!   `K(q) = [[4 K_t x, 2 l K_t sqrt(x (1 - x))], [2 l K_t sqrt(x (1 - x)), K_t l^2 (1 - x) + 4 K_ben x]]`
//!   against `diag(m, J)`, and `C(q)` is the same with the dampers `c_t`, `c_ben`. The limit is the largest
//!   `dt` with `lambda_max(dt^2 K~ + 2 dt C~) < 4` for every `x` in `[0, 1]` (`~`: mass-normalised,
//!   `M^-1/2 . M^-1/2`). The left side grows with `dt`, so `dt` is found by bisection, the maximum over `x`
//!   on a grid refined by golden section. The two dampers have different ratios `c/K` (the shear one's is
//!   `beta_b sqrt(2 m/K_t)`, the bending one's `beta_b sqrt(2 J/K_ben)`), so the branch's modes are not
//!   those of the undamped chain and no single damping ratio describes them; this criterion needs none.
//!
//! Undamped, the shear–bending branch's top is in closed form, [`bending_branch_omega_squared`].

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

/// Largest stable `dt` of one oscillator of stiffness per inertia `omega^2` whose damper has the lagged
/// velocity: `2 (sqrt(1 + zeta^2) - zeta) / omega`, `zeta = damping_rate / (2 omega)` (`damping_rate = c/m`).
/// Above `zeta = 1` it is evaluated as `2 / (omega (sqrt(1 + zeta^2) + zeta))`, the same number without
/// the cancellation that made it 0 at `zeta ~ 1e8` (a bond damping of 1e9 then gave a step of 0 s).
fn oscillator_limit(omega_squared: f64, damping_rate: f64) -> f64 {
    let omega = omega_squared.sqrt();
    let zeta = 0.5 * damping_rate / omega;
    if zeta <= 1.0 {
        2.0 * ((1.0 + zeta * zeta).sqrt() - zeta) / omega
    } else {
        2.0 / (omega * ((1.0 + zeta * zeta).sqrt() + zeta))
    }
}

/// Highest squared frequency of the undamped shear–bending branch, `max_x omega^2(x)` over
/// `x = sin^2(q/2) in [0, 1]`. With `alpha = K_t l^2/J`, `beta = 4 K_t/m + 4 K_ben/J - alpha` and
/// `gamma = 16 K_t K_ben/(m J)` the trace of `M^-1 K(q)` is `T = alpha + beta x` and its determinant
/// `gamma x^2`, so `omega^2(x) = T/2 + sqrt(T^2/4 - gamma x^2)`, concave in `x`: the largest value is at
/// `x = 0`, `x = 1` or the stationary point `x* = -(alpha beta/2)/(beta^2/4 - gamma)`.
pub fn bending_branch_omega_squared(properties: &BondProperties, mass: f64, inertia: f64) -> f64 {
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

/// The mass-normalised shear–bending matrix `M^-1/2 (a K(x) + b C(x)) M^-1/2` of the Bloch wave
/// `x = sin^2(q/2)`, as its entries `(m11, m12, m22)`.
fn bending_branch_matrix(properties: &BondProperties, mass: f64, inertia: f64, a: f64, b: f64, x: f64) -> [f64; 3] {
    let p = properties;
    let l = p.rest_length;
    let shear = a * p.shear_stiffness + b * p.shear_damping;
    let bending = a * p.bending_stiffness + b * p.bending_damping;
    let coupling = 2.0 * l * shear * (x * (1.0 - x)).max(0.0).sqrt();
    [
        4.0 * shear * x / mass,
        coupling / (mass * inertia).sqrt(),
        (shear * l * l * (1.0 - x) + 4.0 * bending * x) / inertia,
    ]
}

/// Largest eigenvalue of the symmetric 2x2 matrix `[[m11, m12], [m12, m22]]`.
fn largest_eigenvalue([m11, m12, m22]: [f64; 3]) -> f64 {
    let half_trace = 0.5 * (m11 + m22);
    let half_difference = 0.5 * (m11 - m22);
    half_trace + (half_difference * half_difference + m12 * m12).sqrt()
}

/// Grid intervals in `x` for the maximum over the Bloch waves (then refined by golden section).
const WAVE_GRID: usize = 128;

/// `max_x lambda_max(dt^2 K~(x) + 2 dt C~(x))` over the shear–bending branch.
fn bending_branch_growth(properties: &BondProperties, mass: f64, inertia: f64, dt: f64) -> f64 {
    let f = |x: f64| largest_eigenvalue(bending_branch_matrix(properties, mass, inertia, dt * dt, 2.0 * dt, x));
    let (mut best_x, mut best) = (0.0, f(0.0));
    for k in 1..=WAVE_GRID {
        let x = k as f64 / WAVE_GRID as f64;
        let value = f(x);
        if value > best {
            (best_x, best) = (x, value);
        }
    }
    // Golden section on the grid cell either side of the best point (the function is smooth in x).
    let step = 1.0 / WAVE_GRID as f64;
    let (mut low, mut high) = ((best_x - step).max(0.0), (best_x + step).min(1.0));
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..40 {
        let inner_low = high - ratio * (high - low);
        let inner_high = low + ratio * (high - low);
        if f(inner_low) > f(inner_high) { high = inner_high } else { low = inner_low }
    }
    best.max(f(0.5 * (low + high)))
}

/// Largest stable `dt` of the shear–bending branch: the `dt` at which
/// `max_x lambda_max(dt^2 K~ + 2 dt C~)` reaches 4, by bisection between 0 and the undamped limit.
fn bending_branch_limit(properties: &BondProperties, mass: f64, inertia: f64) -> f64 {
    let undamped = 2.0 / bending_branch_omega_squared(properties, mass, inertia).sqrt();
    if properties.shear_damping == 0.0 && properties.bending_damping == 0.0 {
        return undamped;
    }
    let (mut stable, mut unstable) = (0.0, undamped);
    // 50 halvings: the bracket shrinks to 1e-15 of the undamped limit, round-off level.
    for _ in 0..50 {
        let middle = 0.5 * (stable + unstable);
        if bending_branch_growth(properties, mass, inertia, middle) < 4.0 { stable = middle } else { unstable = middle }
    }
    stable
}

/// The largest stable step of each branch of a chain of spheres like `i` (`mass_i`, `inertia_i`) joined
/// by bonds like this one: axial, shear–bending, twisting.
pub fn mode_limits(properties: &BondProperties, mass_i: f64, inertia_i: f64) -> [(f64, BondMode); 3] {
    let p = properties;
    [
        (oscillator_limit(4.0 * p.normal_stiffness / mass_i, 4.0 * p.normal_damping / mass_i), BondMode::Axial),
        (bending_branch_limit(p, mass_i, inertia_i), BondMode::Bending),
        (oscillator_limit(4.0 * p.twist_stiffness / inertia_i, 4.0 * p.twist_damping / inertia_i), BondMode::Twisting),
    ]
}

/// Critical time step of a chain of spheres like `i` (`mass_i`, `inertia_i`) joined by bonds like this one,
/// and the mode that sets it: the smallest of [`mode_limits`]; the engine takes the minimum over bonds and
/// the lighter of their two spheres.
pub fn critical_time_step(properties: &BondProperties, mass_i: f64, inertia_i: f64) -> (f64, BondMode) {
    mode_limits(properties, mass_i, inertia_i)
        .into_iter()
        .fold((f64::INFINITY, BondMode::Axial), |best, candidate| if candidate.0 < best.0 { candidate } else { best })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_heavily_damped_oscillator_keeps_a_positive_limit() {
        // 2 (sqrt(1 + z^2) - z) = 2 / (sqrt(1 + z^2) + z) -> 1/z for large z: with omega = 1, c/m = 2 z.
        for zeta in [2.0, 1e4, 1e8, 1e12] {
            let limit = oscillator_limit(1.0, 2.0 * zeta);
            let exact = 2.0 / ((1.0 + zeta * zeta).sqrt() + zeta);
            // Both forms agree to rounding where the subtraction is still exact enough.
            assert!(limit > 0.0 && (limit / exact - 1.0).abs() < 1e-15, "zeta {zeta}: {limit} vs {exact}");
        }
        // The two forms meet at zeta = 1 to rounding (no jump in the limit).
        let below = oscillator_limit(1.0, 2.0);
        let above = 2.0 / ((2f64).sqrt() + 1.0);
        assert!((below / above - 1.0).abs() < 1e-15);
    }
    use dem_core::{BondMaterial, sphere_inertia, sphere_mass};

    fn bond(damping_ratio: f64) -> (BondProperties, f64, f64) {
        let material = BondMaterial::new(1e8, 0.3, damping_ratio).unwrap();
        let (radius, density) = (0.5e-3, 2500.0);
        let mass = sphere_mass(density, radius);
        (BondProperties::touching_equal_spheres(&material, radius, density), mass, sphere_inertia(mass, radius))
    }

    /// Undamped, the bisection's limit is `2 / omega_max` of the closed form (it returns it directly), and
    /// the growth function there equals 4 at the top of the branch: the grid and golden section find the
    /// maximum to round-off (1e-9 relative leaves room for the golden section's 40 steps on a flat top).
    #[test]
    fn the_wave_maximum_matches_the_closed_form_undamped() {
        let (p, m, j) = bond(0.0);
        let dt = bending_branch_limit(&p, m, j);
        assert_eq!(dt, 2.0 / bending_branch_omega_squared(&p, m, j).sqrt());
        let growth = bending_branch_growth(&p, m, j, dt);
        assert!((growth / 4.0 - 1.0).abs() < 1e-9, "growth {growth} at the undamped limit");
    }

    /// One oscillator: the quadratic-form criterion `omega^2 dt^2 + 4 zeta omega dt < 4` is the closed form.
    #[test]
    fn the_axial_limit_is_the_damped_oscillator_limit() {
        let (p, m, _) = bond(0.676);
        let (dt, _) = mode_limits(&p, m, 1.0)[0];
        let omega_squared = 4.0 * p.normal_stiffness / m;
        let damping_rate = 4.0 * p.normal_damping / m;
        // Round-off of a few operations.
        assert!((omega_squared * dt * dt + 2.0 * damping_rate * dt - 4.0).abs() < 1e-12);
    }
}
