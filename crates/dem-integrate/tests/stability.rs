//! Stability at the advisor's limit: bounded below it, caught by the guard above the true limit.

use crate::support::{
    Random, advice, bond_material, chain, contact_material, relative, rod_world, shake, simulation, single_threaded,
};
use dem_contact::frictionless_hertz;
use dem_core::{BodyKind, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::{Guard, StepError};

/// A free 6-sphere rod (E_b = 1e8 Pa, damping `beta_b`) shaken at random (every mode excited), run for
/// `steps` at `fraction` of the advisor's stable limit. Returns the run's outcome and the advisor's limit.
fn run_at(beta_b: f64, fraction: f64, steps: u64) -> (Result<(), StepError>, f64) {
    run_guarded(beta_b, fraction, steps, 2.0)
}

/// [`run_at`] with the guard at `growth` times the initial energy.
fn run_guarded(beta_b: f64, fraction: f64, steps: u64, growth: f64) -> (Result<(), StepError>, f64) {
    let mut world = rod_world(6, BodyKind::Flexible, OpenSpace);
    shake(&mut world, 0.01, &mut Random::new(11));
    // No mean spin: the scene of the fractions measured below. (Spinning no longer matters: the incremental
    // law once pumped energy into a tumbling rod, x1.9 over 9e4 steps at 0.9 of the limit; see
    // `freely_tumbling_vibrating_rod_keeps_its_energy_over_1e5_steps`.)
    let mean_spin = world.spheres.angular_velocity.iter().sum::<Vec3>() / world.spheres.len() as f64;
    world.spheres.angular_velocity.iter_mut().for_each(|w| *w -= mean_spin);
    let bonds = chain(&world, &bond_material(1e8, beta_b));
    let limit = advice(&world, &bonds, None, 1.0).stable.limit;
    // A guard at twice the initial energy (stricter than the default ten): "bounded" below means the total
    // never doubled.
    let guard = Guard { energy_growth_factor: Some(growth), energy_check_interval: 50 };
    let mut sim =
        simulation(world, frictionless_hertz(&contact_material(0.0)), bonds, fraction * limit).with_guard(guard);
    let outcome = sim.run(steps);
    if outcome.is_ok() {
        let s = &sim.world.spheres;
        assert!(s.first_non_finite().is_none(), "Ok with a non-finite state at {fraction} of the limit");
    }
    (outcome, limit)
}

/// The largest stable fraction of the advisor's limit, by bisection to 0.1 %, over `steps` steps. The
/// guard is at 1e3 here, as in `dem stability`: within a few per mille of the limit a stable run's measured
/// energy swings by more than the factor 2 of [`run_at`] (1/(1 - (omega dt/2)^2) for its top mode), and an
/// unstable one grows by e^20 or more over the run.
fn measured_stable_fraction(beta_b: f64, steps: u64) -> f64 {
    let (mut stable, mut unstable) = (0.5, 4.0);
    while unstable - stable > 1e-3 * stable {
        let middle = 0.5 * (stable + unstable);
        if run_guarded(beta_b, middle, steps, 1e3).0.is_ok() { stable = middle } else { unstable = middle }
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
        // Conservative (>= 1), and within the brief's 10 % (< 1.1). The advisor's limit is the infinite
        // chain's, which a free chain's is at least (dem_bond::time_step): undamped the 6-sphere rod's
        // highest axial mode allows up to 1/cos(pi/12) = 1.035 (measured 1.020); damped (measured 1.010 at
        // beta_b = 0.676), the shear–bending branch sets both to
        // within a per mille. (The former Gershgorin bound cost 1.25 undamped, its damping-ratio bound 1.59
        // at beta_b = 0.676.)
        assert!((1.0..1.1).contains(&fraction), "stable up to {fraction} x the advisor's limit");
    }
}

#[test]
fn free_rod_just_under_the_advisor_limit_stays_bounded_for_1e5_steps() {
    for beta_b in [0.0, 0.676] {
        for fraction in [0.9, 0.99] {
            let (outcome, _) = single_threaded(|| run_at(beta_b, fraction, 100_000));
            // The guard of `run_at` stops at twice the initial energy: bounded means it never fired.
            assert!(outcome.is_ok(), "beta_b = {beta_b}, {fraction} x limit: {}", outcome.unwrap_err());
        }
    }
}

#[test]
fn run_above_the_true_limit_is_stopped_by_the_guard_never_ok_with_nans() {
    // 1.2 x the measured true limit (1.020 and 1.010 x the advisor's, see above).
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

/// A free 6-sphere undamped rod (E_b = 1e8 Pa) tumbling end over end at 1000 rad/s about z and spinning at
/// 300 rad/s about its axis, set vibrating by a shake of 1 mm/s, run for `steps` at
/// `dt = fraction sqrt(m_s / K_n)`. Returns the largest relative deviation of the total energy, the change of
/// its mean from the first to the last tenth of the run, relative to the vibration energy (the shake's kinetic
/// energy), and the angle the rod turned, rad.
fn tumbling_rod(fraction: f64, steps: u64) -> (f64, f64, f64) {
    let mut world = rod_world(6, BodyKind::Flexible, OpenSpace);
    shake(&mut world, 1e-2, &mut Random::new(11));
    let spin = Vec3::new(300.0, 0.0, 1000.0);
    let s = &mut world.spheres;
    let mean_spin = s.angular_velocity.iter().sum::<Vec3>() / s.len() as f64;
    s.angular_velocity.iter_mut().for_each(|w| *w -= mean_spin);
    let vibration_energy: f64 = (0..s.len())
        .map(|k| {
            0.5 * s.mass[k] * s.velocity[k].norm_squared() + 0.5 * s.inertia[k] * s.angular_velocity[k].norm_squared()
        })
        .sum();
    for k in 0..s.len() {
        s.angular_velocity[k] += spin;
        s.velocity[k] += spin.cross(&s.position[k]);
    }
    let bonds = chain(&world, &bond_material(1e8, 0.0));
    let dt = fraction * (world.spheres.mass[0] / bonds.properties[0].normal_stiffness).sqrt();
    let mut sim = simulation(world, frictionless_hertz(&contact_material(0.0)), bonds, dt);
    sim.prepare().unwrap();
    let total_0 = sim.energy().total();
    let window = steps / 10;
    let (mut worst, mut first, mut last) = (0.0f64, 0.0, 0.0);
    for k in 0..steps {
        sim.step().unwrap();
        let total = sim.energy().total();
        worst = worst.max(relative(total, total_0));
        if k < window {
            first += total / window as f64;
        } else if k >= steps - window {
            last += total / window as f64;
        }
    }
    (worst, (last - first).abs() / vibration_energy, spin.norm() * dt * steps as f64)
}

#[test]
fn freely_tumbling_vibrating_rod_keeps_its_energy_over_1e5_steps() {
    let (worst, drift, turned) = single_threaded(|| tumbling_rod(0.2, 100_000));
    println!(
        "tumbling rod at 0.2 sqrt(m/K_n): |dE|/E {worst:.3e}, drift {drift:.3e} of the vibration energy, turned {turned:.1} rad"
    );
    // The rod really tumbles: 13 turns, theta = |w| dt = 8.5e-4 rad per step.
    assert!(turned > 50.0, "turned only {turned} rad");
    // docs/physics.md: within 1e-4 over 1e5 steps at 0.2 sqrt(m_s/K_n). Measured 6.4e-7 (the Verlet fluctuation
    // of the vibration, a small share of the rotation's energy); the law that added its increments in the
    // end-of-step frame with the end-of-step lever arm moved it by 1.4e-3 here.
    assert!(worst < 1e-4, "total moved by {worst:e}");
    // No drift of the mean, in units of the vibration energy (which the law's error feeds): measured 1.1e-6,
    // the remainder of the fluctuation averaged over a tenth of the run; the old law gained 28 times the
    // vibration energy. 1e-4 leaves a factor 90 and fails any secular gain that shows within 1e5 steps.
    assert!(drift < 1e-4, "the mean energy drifted by {drift:e} of the vibration energy");
}
