//! Stability at the advisor's limit: bounded below it, caught by the guard above the true limit.

mod support;

use dem_contact::frictionless_hertz;
use dem_core::{BodyKind, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::StepError;
use support::{Random, advice, bond_material, chain, contact_material, rod_world, shake, simulation, single_threaded};

/// A free 6-sphere rod (E_b = 1e8 Pa, damping `beta_b`) shaken at random (every mode excited), run for
/// `steps` at `fraction` of the advisor's stable limit. Returns the run's outcome and the advisor's limit.
fn run_at(beta_b: f64, fraction: f64, steps: u64) -> (Result<(), StepError>, f64) {
    let mut world = rod_world(6, BodyKind::Flexible, OpenSpace);
    shake(&mut world, 0.01, &mut Random::new(11));
    // No mean spin: a tumbling rod gains energy slowly through the incremental law's rotation of its
    // stored loads (x1.9 over 9e4 steps at 0.9 of the limit, x1.12 at 0.45: O(dt^2), not an instability),
    // which would trip the guard of a 1e5-step run without saying anything about the stable step.
    let mean_spin = world.spheres.angular_velocity.iter().sum::<Vec3>() / world.spheres.len() as f64;
    world.spheres.angular_velocity.iter_mut().for_each(|w| *w -= mean_spin);
    let bonds = chain(&world, &bond_material(1e8, beta_b));
    let limit = advice(&world, &bonds, None, 1.0).stable.limit;
    let mut sim = simulation(world, frictionless_hertz(&contact_material(0.0)), bonds, fraction * limit);
    let outcome = sim.run(steps);
    if outcome.is_ok() {
        let s = &sim.world.spheres;
        assert!(s.first_non_finite().is_none(), "Ok with a non-finite state at {fraction} of the limit");
    }
    (outcome, limit)
}

/// The largest stable fraction of the advisor's limit, by bisection to 0.1 %, over `steps` steps.
fn measured_stable_fraction(beta_b: f64, steps: u64) -> f64 {
    let (mut stable, mut unstable) = (0.5, 4.0);
    while unstable - stable > 1e-3 * stable {
        let middle = 0.5 * (stable + unstable);
        if run_at(beta_b, middle, steps).0.is_ok() { stable = middle } else { unstable = middle }
    }
    stable
}

#[test]
fn advisor_limit_is_conservative_for_undamped_and_damped_bonds() {
    for beta_b in [0.0, 0.676] {
        let fraction = single_threaded(|| measured_stable_fraction(beta_b, 20_000));
        println!(
            "beta_b = {beta_b}: stable up to {fraction:.4} x the advisor's limit {:.4e} s",
            run_at(beta_b, 1.0, 1).1
        );
        // Conservative (>= 1), and not wastefully so (< 2). The Gershgorin bound on the shear–bending
        // frequency costs 1.25 undamped; bounding zeta by (c/K)_max omega / 2 costs 1.59 at beta_b = 0.676
        // (before that bound the advisor said 1.10 x the true limit there: 0.908 was the stable fraction).
        assert!((1.0..2.0).contains(&fraction), "stable up to {fraction} x the advisor's limit");
    }
}

#[test]
fn free_rod_just_under_the_advisor_limit_stays_bounded_for_1e5_steps() {
    for beta_b in [0.0, 0.676] {
        for fraction in [0.9, 0.99] {
            let (outcome, _) = single_threaded(|| run_at(beta_b, fraction, 100_000));
            // The default guard stops at twice the initial energy: bounded means it never fired.
            assert!(outcome.is_ok(), "beta_b = {beta_b}, {fraction} x limit: {}", outcome.unwrap_err());
        }
    }
}

#[test]
fn run_above_the_true_limit_is_stopped_by_the_guard_never_ok_with_nans() {
    // 1.2 x the measured true limit (1.252 and 1.594 x the advisor's, see above). At 1.2 x the advisor's
    // limit the undamped rod is still stable (it is below 1.25): the advisor is the conservative side.
    for beta_b in [0.0, 0.676] {
        let true_fraction = single_threaded(|| measured_stable_fraction(beta_b, 20_000));
        let (outcome, _) = single_threaded(|| run_at(beta_b, 1.2 * true_fraction, 100_000));
        match outcome {
            Err(StepError::EnergyGrowth { step, energy, bound, .. }) => {
                println!("beta_b = {beta_b}: energy {energy:e} > {bound:e} at step {step}");
                // Caught while the state is finite and long before the 1e5 steps are over.
                assert!(energy.is_finite() && step < 10_000, "caught late: step {step}, energy {energy}");
            }
            Err(StepError::NonFinite { step, .. }) => println!("beta_b = {beta_b}: non-finite at step {step}"),
            other => panic!("beta_b = {beta_b}: an unstable run ended with {other:?}"),
        }
    }
}
