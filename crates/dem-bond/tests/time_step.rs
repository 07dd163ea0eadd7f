//! The critical time step (docs/physics.md §4): the closed forms, and a chain integrated just below the limit
//! stays bounded while just above it blows up.

use dem_bond::verlet_chain::Chain;
use dem_bond::{BondMode, BondProperties, PotyondyCundall, critical_time_step};
use dem_core::{BondMaterial, Vec3, sphere_inertia, sphere_mass};

const RADIUS: f64 = 0.5e-3;
const DENSITY: f64 = 2500.0;

fn limit(poisson_ratio: f64, damping_ratio: f64) -> (f64, BondMode, f64) {
    let material = BondMaterial::new(1e8, poisson_ratio, damping_ratio).unwrap();
    let p = BondProperties::touching_equal_spheres(&material, RADIUS, DENSITY);
    let mass = sphere_mass(DENSITY, RADIUS);
    let (dt, mode) = critical_time_step(&p, mass, sphere_inertia(mass, RADIUS));
    (dt, mode, (mass / p.normal_stiffness).sqrt())
}

#[test]
fn the_undamped_reference_rod_is_limited_by_its_axial_mode() {
    let (dt, mode, unit) = limit(0.3, 0.0);
    assert_eq!(mode, BondMode::Axial);
    assert!((dt / unit - 1.0).abs() < 1e-14, "dt = {} sqrt(m/K_n)", dt / unit);
}

#[test]
fn bond_damping_shortens_the_limit_below_the_axial_estimate() {
    // beta_b = 0.676. The antiphase axial mode has zeta = sqrt(2) 0.676 = 0.956 and alone would allow
    // sqrt(1 + zeta^2) - zeta = 0.4275 sqrt(m/K_n) (docs/physics.md: "about 0.43"). The top of the
    // shear-bending branch, the spheres turning together against the bonds' shear (omega^2 ~ K_t l_b^2/J),
    // is damped harder, zeta = c_t omega/(2 K_t) = 1.5, and sets a lower limit; the integration test below
    // shows the chain is indeed unstable just above it.
    let (dt, mode, unit) = limit(0.3, 0.676);
    assert_eq!(mode, BondMode::Bending);
    let zeta = 2f64.sqrt() * 0.676;
    let axial = (1.0 + zeta * zeta).sqrt() - zeta;
    assert!((axial - 0.4275).abs() < 1e-4);
    assert!(dt / unit < axial, "dt = {} sqrt(m/K_n)", dt / unit);
}

/// Largest energy over 3000 steps of a free 40-sphere chain started with small pseudo-random velocities
/// in every direction, relative to the initial energy.
fn energy_growth(poisson_ratio: f64, damping_ratio: f64, time_step_factor: f64) -> f64 {
    let material = BondMaterial::new(1e8, poisson_ratio, damping_ratio).unwrap();
    let mut chain = Chain::straight(PotyondyCundall, &material, 40, RADIUS, DENSITY, Vec3::x());
    let (dt, _) = critical_time_step(&chain.bonds[0].properties, chain.mass[0], chain.inertia[0]);
    let pseudo_random = |k: usize, c: usize| ((k * 7 + c * 13) as f64 * 12.9898).sin();
    for k in 0..40 {
        chain.velocity[k] = Vec3::new(pseudo_random(k, 0), pseudo_random(k, 1), pseudo_random(k, 2)) * 1e-6;
        chain.angular_velocity[k] =
            Vec3::new(pseudo_random(k, 3), pseudo_random(k, 4), pseudo_random(k, 5)) * (1e-6 / RADIUS);
    }
    let initial = chain.kinetic_energy();
    let mut largest = 0.0f64;
    for _ in 0..3000 {
        chain.step(time_step_factor * dt);
        largest = largest.max(chain.total_energy() / initial);
    }
    largest
}

#[test]
fn a_chain_just_below_the_limit_is_stable_and_just_above_it_is_not() {
    // xi = 0.3: axial limit undamped; xi = -0.5 (G = E): the shear-bending branch sets it; beta_b = 0.676:
    // the damped shear-bending branch.
    assert_eq!(limit(-0.5, 0.0).1, BondMode::Bending);
    for (poisson_ratio, damping_ratio) in [(0.3, 0.0), (-0.5, 0.0), (0.3, 0.676)] {
        // Below: for velocity Verlet a mode conserves p^2/2 + omega^2 q^2/2 (1 - (omega dt)^2/4), so the
        // energy measured from an unstrained start is at most 1/(1 - 0.98^2) = 25.3 times the initial.
        let below = energy_growth(poisson_ratio, damping_ratio, 0.98);
        assert!(
            below < 25.3,
            "xi = {poisson_ratio}, beta = {damping_ratio}: energy grew {below} times at 0.98 dt_crit"
        );
        // Above: the highest mode grows geometrically; 3000 steps take it far past 1e6.
        let above = energy_growth(poisson_ratio, damping_ratio, 1.1);
        assert!(
            above > 1e6,
            "xi = {poisson_ratio}, beta = {damping_ratio}: energy grew only {above} times at 1.1 dt_crit"
        );
    }
}
