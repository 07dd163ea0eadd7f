//! Energy of a single bond: elastic (a load–unload cycle returns the work), dampers only dissipate, and the
//! stored energy is Eq. 16 of the deformation. Each law alone.

use crate::common::{CASES, Pair, Velocities, bonded_pair, deforming_velocities};
use dem_bond::{BondLaw, BondResponse, PotyondyCundall, TotalRotation};
use dem_core::Vec3;
use proptest::prelude::*;

const STEPS: usize = 500;

/// Power the spheres receive from the bond: `F_i . v_i + M_i . w_i - F_i . v_j + M_j . w_j`.
fn power_on_spheres(response: &BondResponse, v: &Velocities) -> f64 {
    response.force_on_i.dot(&(v.velocity_i - v.velocity_j))
        + response.moment_on_i.dot(&v.angular_velocity_i)
        + response.moment_on_j.dot(&v.angular_velocity_j)
}

/// Loads the bond along `velocities` for `STEPS` steps and unloads it along the reverse path; returns the
/// work put in and the work taken out (trapezoidal rule on each step), and the largest load left at the end
/// relative to the largest load reached.
fn load_unload<L: BondLaw>(law: L, mut pair: Pair, velocities: Velocities) -> (f64, f64, f64) {
    let props = pair.properties;
    let reverse = Velocities {
        velocity_i: -velocities.velocity_i,
        velocity_j: -velocities.velocity_j,
        angular_velocity_i: -velocities.angular_velocity_i,
        angular_velocity_j: -velocities.angular_velocity_j,
    };
    let mut state = law.new_state(&props, &pair.kinematics(&Velocities::zero(), 1.0));
    let mut previous = law.evaluate(&props, &pair.kinematics(&Velocities::zero(), 0.0), &mut state);
    let (mut work_in, mut work_out, mut largest) = (0.0, 0.0, 0.0f64);
    for leg in [velocities, reverse] {
        let mut work = 0.0;
        for _ in 0..STEPS {
            pair.drift(&leg, 1.0);
            let response = law.evaluate(&props, &pair.kinematics(&leg, 1.0), &mut state);
            work -= 0.5 * (power_on_spheres(&previous, &leg) + power_on_spheres(&response, &leg));
            largest = largest.max(response.force_on_i.norm());
            previous = response;
        }
        if work_in == 0.0 { work_in = work } else { work_out = -work }
    }
    (work_in, work_out, previous.force_on_i.norm() / largest)
}

/// A relative motion, common motion included, of 1e-6 strain per step: 5e-4 at the turning point.
fn undamped_pair_and_motion() -> impl Strategy<Value = (Pair, Velocities)> {
    bonded_pair(false).prop_flat_map(|pair| {
        let length = pair.properties.rest_length;
        (Just(pair), deforming_velocities(length * 1e-3, 1e-6, 1e-3))
    })
}

/// Tolerance of the incremental law's cycle, relative to the work put in and to the largest load. The law is
/// elastic, but discrete: going out, a step's increment is added in the bond frame of the step's end;
/// coming back it is removed in the frame of the step's start, one step's common rotation `theta` away.
/// The loads left are therefore at most `theta F_max` (sum of the increments times `theta`), and the work
/// mismatch at most `theta F_max u_max / 2 = theta W_in`; the path's strain per step (1e-6, twice) adds
/// its own first-order term. The scheme is first order in `theta` (1e-3 here, 1e-5 in a shear cell).
fn incremental_cycle_tolerance(velocities: &Velocities) -> f64 {
    velocities.angular_velocity_i.norm() + 2e-6
}

/// The total law's loads are a function of the configuration, and the two legs visit the same points up to
/// the round-off of the drift, `eps |x|` per step with `|x|` up to 6 `l_b`: over 1000 steps, relative to the
/// deformation amplitude 5e-4 `l_b`, at most `1000 * 1.1e-16 * 6 / 5e-4 = 1.3e-9`. Typical cases show 1e-12;
/// 1e-8 bounds the worst.
const TOTAL_CYCLE_TOLERANCE: f64 = 1e-8;

fn damping_dissipates<L: BondLaw>(law: L, mut pair: Pair, velocities: Velocities) -> Result<(), TestCaseError> {
    let damped = pair.properties;
    let undamped = dem_bond::BondProperties {
        normal_damping: 0.0,
        shear_damping: 0.0,
        twist_damping: 0.0,
        bending_damping: 0.0,
        ..damped
    };
    let mut state = law.new_state(&damped, &pair.kinematics(&Velocities::zero(), 1.0));
    for _ in 0..50 {
        pair.drift(&velocities, 1.0);
        let kinematics = pair.kinematics(&velocities, 1.0);
        let mut elastic_state = state.clone();
        let with = law.evaluate(&damped, &kinematics, &mut state);
        let without = law.evaluate(&undamped, &kinematics, &mut elastic_state);
        // Dampers are not stored: the states stay identical.
        prop_assert_eq!(format!("{state:?}"), format!("{elastic_state:?}"));
        prop_assert_eq!(without.dampers.dissipation_power, 0.0);
        prop_assert!(with.dampers.dissipation_power >= 0.0);
        let damper = BondResponse {
            force_on_i: with.force_on_i - without.force_on_i,
            moment_on_i: with.moment_on_i - without.moment_on_i,
            moment_on_j: with.moment_on_j - without.moment_on_j,
            ..with
        };
        // The dampers' power on the spheres is the dissipation, with the opposite sign. The damper loads
        // come from subtracting two responses, which costs a few eps of the elastic loads: the tolerance is
        // 1e-9 of the dissipation plus 1e-13 of the elastic power scale.
        let power = power_on_spheres(&damper, &velocities);
        let elastic_scale = without.force_on_i.norm() * (velocities.velocity_j - velocities.velocity_i).norm()
            + without.moment_on_i.norm() * velocities.angular_velocity_i.norm()
            + without.moment_on_j.norm() * velocities.angular_velocity_j.norm();
        let tolerance = 1e-9 * with.dampers.dissipation_power + 1e-13 * elastic_scale;
        prop_assert!(
            (power + with.dampers.dissipation_power).abs() <= tolerance,
            "{power:e} vs {:e}, elastic {elastic_scale:e}",
            with.dampers.dissipation_power
        );
    }
    Ok(())
}

/// After loading an unstressed bond from rest with sphere `i` still and `j` moving by `u` and turning by
/// `phi` (straight paths), Eq. 16 of the linear deformation — `delta_n = u . n`,
/// `delta_t = P_n (u - phi x d/2)`, `theta_n = phi . n`, `theta_t = P_n phi` — is the stored energy.
/// Tolerance: the deformation `eps = |u|/l_b + |phi|` is at most 2e-4 (100 steps of up to 1e-6 in each);
/// the exact measures differ from the linear ones at relative order `eps`, so the energy to `4 eps` (a
/// square of sums of two components).
fn stored_energy_is_eq_16<L: BondLaw>(law: L, mut pair: Pair, relative: Velocities) -> Result<(), TestCaseError> {
    let props = pair.properties;
    let velocities = Velocities {
        velocity_i: Vec3::zeros(),
        angular_velocity_i: Vec3::zeros(),
        velocity_j: relative.velocity_j - relative.velocity_i,
        angular_velocity_j: relative.angular_velocity_j - relative.angular_velocity_i,
    };
    let d = pair.position_j - pair.position_i;
    let n = d.normalize();
    let mut state = law.new_state(&props, &pair.kinematics(&Velocities::zero(), 1.0));
    let mut response = law.evaluate(&props, &pair.kinematics(&Velocities::zero(), 0.0), &mut state);
    let steps = 100;
    for _ in 0..steps {
        pair.drift(&velocities, 1.0);
        response = law.evaluate(&props, &pair.kinematics(&velocities, 1.0), &mut state);
    }
    let u = velocities.velocity_j * steps as f64;
    let phi = velocities.angular_velocity_j * steps as f64;
    let shear = u - phi.cross(&(d * 0.5));
    let across = |v: Vec3| v - n * v.dot(&n);
    let expected = 0.5
        * (props.normal_stiffness * u.dot(&n).powi(2)
            + props.shear_stiffness * across(shear).norm_squared()
            + props.twist_stiffness * phi.dot(&n).powi(2)
            + props.bending_stiffness * across(phi).norm_squared());
    let eps = u.norm() / props.rest_length + phi.norm();
    prop_assert!(eps <= 2.0e-4 * 1.0001);
    let error = (response.potential_energy - expected).abs() / expected;
    prop_assert!(error <= 4.0 * eps, "energy {:e} vs Eq. 16 {expected:e}: {error:e}", response.potential_energy);
    Ok(())
}

fn deforming_pair(strain_per_step: f64) -> impl Strategy<Value = (Pair, Velocities)> {
    bonded_pair(true).prop_flat_map(move |pair| {
        let length = pair.properties.rest_length;
        (Just(pair), deforming_velocities(length, strain_per_step, 1e-3))
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    #[test]
    fn an_undamped_load_unload_cycle_returns_the_work_put_in_incremental((pair, v) in undamped_pair_and_motion()) {
        let tolerance = incremental_cycle_tolerance(&v);
        let (work_in, work_out, left) = load_unload(PotyondyCundall, pair, v);
        prop_assert!(work_in > 0.0);
        prop_assert!((work_out - work_in).abs() <= tolerance * work_in, "in {work_in:e}, out {work_out:e}");
        prop_assert!(left <= tolerance, "load left {left:e}, tolerance {tolerance:e}");
    }

    #[test]
    fn an_undamped_load_unload_cycle_returns_the_work_put_in_total((pair, v) in undamped_pair_and_motion()) {
        let (work_in, work_out, left) = load_unload(TotalRotation, pair, v);
        prop_assert!(work_in > 0.0);
        prop_assert!((work_out - work_in).abs() <= TOTAL_CYCLE_TOLERANCE * work_in, "in {work_in:e}, out {work_out:e}");
        prop_assert!(left <= TOTAL_CYCLE_TOLERANCE, "load left {left:e}");
    }

    #[test]
    fn damping_only_dissipates_and_is_not_stored_incremental((pair, v) in deforming_pair(1e-4)) {
        damping_dissipates(PotyondyCundall, pair, v)?;
    }

    #[test]
    fn damping_only_dissipates_and_is_not_stored_total((pair, v) in deforming_pair(1e-4)) {
        damping_dissipates(TotalRotation, pair, v)?;
    }

    #[test]
    fn stored_energy_is_eq_16_of_the_deformation_incremental((pair, v) in deforming_pair(1e-6)) {
        stored_energy_is_eq_16(PotyondyCundall, pair, v)?;
    }

    #[test]
    fn stored_energy_is_eq_16_of_the_deformation_total((pair, v) in deforming_pair(1e-6)) {
        stored_energy_is_eq_16(TotalRotation, pair, v)?;
    }
}
