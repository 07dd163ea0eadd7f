//! The stability map (`dem stability`): where velocity Verlet fails for a free vibrating bonded rod,
//! measured, against theory.
//!
//! A rod of 10 spheres (d = 1 mm, rho = 2500, E_b = 1e8 Pa, xi = 0.3) is set vibrating with random
//! sphere velocities of zero mean, and run for a fixed number of steps at `dt = f sqrt(m_s / K_n)`. A run
//! is unstable when the blow-up guard stops it: a non-finite state, or a total energy (dissipated work
//! included) grown beyond 1e3 times the initial one (see `trial`). For each bond damping ratio `beta_b` the
//! stable fraction is found by
//! bisection, for two excitations:
//!
//! - axial: velocities along the rod only, which excites only the axial modes. Theory (docs/physics.md §4):
//!   the highest axial mode of a free chain of `N` spheres has `omega^2 = 4 K_n / m_s cos^2(pi / 2N)` and,
//!   the bond dashpots being proportional to the springs, `zeta = sqrt(2) beta_b cos(pi / 2N)`; with the
//!   damping seen at the half step the scheme is stable for `omega dt < 2 (sqrt(1 + zeta^2) - zeta)`, i.e.
//!   `f < (sqrt(1 + zeta^2) - zeta) / cos(pi / 2N)` (docs/physics.md's long-chain form drops the cosine);
//! - general: random 3-D velocities and spins, which excite the shear–bending branch too; it is compared
//!   with the engine's time-step advisor (`dem_bond::mode_limits`: the exact discrete stability of the
//!   infinite chain, damped shear–bending branch included), whose limit must lie below the measured one.
//!   The free rod's limit is at least the infinite chain's; measured, it is 1.012 times it undamped (the
//!   axial mode of 10 spheres, `1/cos(pi/20)`) and 1.000–1.004 times it with damping, where the branch of
//!   the spheres turning against the bonds' shear sets it.

use crate::{RodGeometry, push_rod};
use dem_bond::PotyondyCundall;
use dem_contact::frictionless_hertz;
use dem_core::{Bodies, BodyKind, BondMaterial, ContactMaterial, Spheres, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::{Bonds, Guard, Simulation, World};
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

/// The rod of the map.
pub const ROD: RodGeometry = RodGeometry { spheres: 10, sphere_diameter: 1e-3, density: 2500.0 };
const BOND_MODULUS: f64 = 1e8;
/// Steps per trial: an unstable mode grows by a factor of at least ~1.01 per step just above the limit
/// found to 1 %, so 2e4 steps amplify it far beyond the guard's factor of 2.
const STEPS: u64 = 20_000;

/// How the rod is set vibrating.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Excitation {
    /// Velocities along the rod only: the axial modes.
    Axial,
    /// Random 3-D velocities and spins: every branch.
    General,
}

/// A free rod of 10 spheres set vibrating (zero mean velocity), its bonds, and its axial time `sqrt(m_s/K_n)`.
pub fn vibrating_rod(excitation: Excitation, damping_ratio: f64) -> (World<OpenSpace>, Bonds<PotyondyCundall>, f64) {
    let mut spheres = Spheres::default();
    let mut bodies = Bodies::default();
    push_rod(&mut spheres, &mut bodies, &ROD, BodyKind::Flexible, Vec3::zeros(), Vec3::x(), Vec3::zeros());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut random = || 2.0 * rng.random::<f64>() - 1.0;
    for i in 0..spheres.len() {
        spheres.velocity[i] = match excitation {
            Excitation::Axial => Vec3::new(random(), 0.0, 0.0),
            Excitation::General => Vec3::new(random(), random(), random()),
        } * 0.01;
        if excitation == Excitation::General {
            spheres.angular_velocity[i] = Vec3::new(random(), random(), random()) * 20.0;
        }
    }
    let mean = spheres.velocity.iter().sum::<Vec3>() / spheres.len() as f64;
    spheres.velocity.iter_mut().for_each(|v| *v -= mean);
    let world = World::new(spheres, bodies, OpenSpace);
    let material = BondMaterial::new(BOND_MODULUS, 0.3, damping_ratio).expect("a valid bond");
    let bonds = Bonds::chain_flexible_bodies(&PotyondyCundall, &world, &material);
    let axial_time = (world.spheres.mass[0] / bonds.properties[0].normal_stiffness).sqrt();
    (world, bonds, axial_time)
}

/// Whether the rod survives `STEPS` steps at `dt = fraction sqrt(m_s/K_n)` without tripping the guard.
pub fn trial(excitation: Excitation, damping_ratio: f64, fraction: f64) -> bool {
    let (world, bonds, axial_time) = vibrating_rod(excitation, damping_ratio);
    let contact = ContactMaterial::new(1e8, 0.3, 0.0, 0.0).expect("a valid contact");
    // Near the limit velocity Verlet's measured energy swings by up to 1/(1 - (omega dt/2)^2) without any
    // growth, more than the default bound of 10 within 0.3 % of the limit; an unstable mode grows by e^20 or
    // more over the run.
    let guard = Guard { energy_growth_factor: Some(1e3), energy_check_interval: 50 };
    let mut simulation =
        Simulation::new(world, frictionless_hertz(&contact), PotyondyCundall, bonds, fraction * axial_time)
            .with_guard(guard);
    simulation.run(STEPS).is_ok()
}

/// The highest axial mode's damping ratio and the stable fraction of the chain's axial modes.
pub fn axial_theory(damping_ratio: f64) -> (f64, f64) {
    let cosine = (std::f64::consts::PI / (2.0 * ROD.spheres as f64)).cos();
    let zeta = std::f64::consts::SQRT_2 * damping_ratio * cosine;
    (zeta, ((1.0 + zeta * zeta).sqrt() - zeta) / cosine)
}

/// The largest stable fraction, by bisection to 0.02 % in [0.02, 3] (the advisor is within 0.5 % of it).
pub fn measured_limit(excitation: Excitation, damping_ratio: f64) -> f64 {
    let (mut stable, mut unstable) = (0.02, 3.0);
    while unstable - stable > 2e-4 * stable {
        let middle = 0.5 * (stable + unstable);
        if trial(excitation, damping_ratio, middle) { stable = middle } else { unstable = middle }
    }
    stable
}

/// One bond damping ratio of the map; fractions of `sqrt(m_s/K_n)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityRow {
    /// `beta_b`.
    pub damping_ratio: f64,
    /// The highest axial mode's damping ratio `zeta`.
    pub axial_zeta: f64,
    /// The axial theory's stable fraction.
    pub axial_theory: f64,
    /// Measured, axial excitation.
    pub axial_measured: f64,
    /// The engine's advisor.
    pub advisor: f64,
    /// Measured, general excitation.
    pub general_measured: f64,
}

/// The map at each of `ratios` (in parallel; each row is deterministic).
pub fn stability_map(ratios: &[f64]) -> Vec<StabilityRow> {
    ratios
        .par_iter()
        .map(|&beta| {
            let (axial_zeta, axial_theory) = axial_theory(beta);
            let (world, bonds, axial_time) = vibrating_rod(Excitation::General, beta);
            StabilityRow {
                damping_ratio: beta,
                axial_zeta,
                axial_theory,
                axial_measured: measured_limit(Excitation::Axial, beta),
                advisor: bonds.time_step_advice(&world, None, 1.0).stable.limit / axial_time,
                general_measured: measured_limit(Excitation::General, beta),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The measured axial limit is the theory's: stable 2 % below it, unstable 2 % above, undamped and with
    /// the paper's bond damping (2 % is four bisection tolerances; the e^20 growth margin needs < 0.1 %).
    #[test]
    fn the_axial_stability_limit_is_the_damped_oscillator_limit_of_the_chain() {
        for beta in [0.0, 0.676] {
            let (_, limit) = axial_theory(beta);
            assert!(trial(Excitation::Axial, beta, 0.98 * limit), "beta_b = {beta}: unstable below {limit}");
            assert!(!trial(Excitation::Axial, beta, 1.02 * limit), "beta_b = {beta}: stable above {limit}");
        }
    }

    /// The advisor's limit covers every mode: a generally excited rod is stable at 0.99 of it; and it is
    /// not too careful: the rod is unstable at 1.1 times it (the brief's 10 %; measured 1.000–1.013).
    #[test]
    fn the_advisor_limit_is_stable_for_a_general_vibration_and_within_10_percent_of_the_measured() {
        for beta in [0.0, 0.3, 1.0] {
            let (world, bonds, axial_time) = vibrating_rod(Excitation::General, beta);
            let advisor = bonds.time_step_advice(&world, None, 1.0).stable.limit / axial_time;
            assert!(trial(Excitation::General, beta, 0.99 * advisor), "beta_b = {beta}");
            assert!(!trial(Excitation::General, beta, 1.1 * advisor), "beta_b = {beta}: stable at 1.1 x advisor");
        }
    }
}
