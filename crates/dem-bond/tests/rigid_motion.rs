//! A bonded pair moved rigidly — translated and spun about random axes at random rates for thousands of
//! steps — carries no load if it started unstressed, and carries its initial loads turned with it if it
//! started prestressed. Each law alone.

use crate::common::{CASES, Pair, Velocities, bonded_pair, deforming_velocities, deviation, unit_vector};
use dem_bond::{BondLaw, BondResponse, PotyondyCundall, TotalRotation};
use dem_core::{Quat, Vec3};
use proptest::prelude::*;

const STEPS: usize = 2000;
const PRESTRESS_STEPS: usize = 50;

/// Round-off bound in units of `K_n l_b`: each of `STEPS` evaluations adds a few `eps` times the per-step
/// motion (`|V| dt <= l_b`, rotation <= 0.01 rad); `2000 * 1e-15` is `2e-12`, and 1e-11 leaves a factor 5.
const ROUND_OFF: f64 = 1e-11;

#[derive(Clone, Copy, Debug)]
struct RigidMotion {
    /// Translation per step, in units of `l_b`.
    velocity: Vec3,
    axis: Vec3,
    turn_per_step: f64,
}

fn rigid_motion() -> impl Strategy<Value = RigidMotion> {
    (unit_vector(), 0.0..1.0f64, unit_vector(), 0.0..0.01f64).prop_map(|(direction, speed, axis, turn)| RigidMotion {
        velocity: direction * speed,
        axis,
        turn_per_step: turn,
    })
}

/// Runs `PRESTRESS_STEPS` steps of `deformation` (if any), then `STEPS` of rigid motion (`dt = 1`, the law
/// does not care about units), and returns the largest deviations of force and moments from the initial
/// loads turned rigidly, in units of the initial loads (`|F_0|`, `|M_0| + l_b |F_0|`) or, unstressed, of
/// `K_n l_b`, `K_n l_b^2`; plus the reference scales.
fn carried_rigidly<L: BondLaw>(
    law: L,
    mut pair: Pair,
    deformation: Option<Velocities>,
    motion: RigidMotion,
) -> (f64, f64, f64) {
    let dt = 1.0;
    let props = pair.properties;
    let mut state = law.new_state(&props, &pair.kinematics(&Velocities::zero(), dt));
    let mut initial: BondResponse = law.evaluate(&props, &pair.kinematics(&Velocities::zero(), 0.0), &mut state);
    if let Some(deformation) = deformation {
        for _ in 0..PRESTRESS_STEPS {
            pair.drift(&deformation, dt);
            initial = law.evaluate(&props, &pair.kinematics(&deformation, dt), &mut state);
        }
    }
    let length = props.rest_length;
    let force_scale = if deformation.is_some() { initial.force_on_i.norm() } else { pair.force_scale() };
    let moment_scale = if deformation.is_some() {
        initial.moment_on_i.norm().max(initial.moment_on_j.norm()) + length * initial.force_on_i.norm()
    } else {
        pair.force_scale() * length
    };
    let centre = 0.5 * (pair.position_i + pair.position_j) + Vec3::new(0.3, -0.2, 0.1) * length;
    let (arm_i, arm_j) = (pair.position_i - centre, pair.position_j - centre);
    let (q_i, q_j) = (pair.orientation_i, pair.orientation_j);
    let spin = motion.axis * motion.turn_per_step / dt;
    let translation = motion.velocity * (length / dt);
    let (mut force_error, mut moment_error) = (0.0f64, 0.0f64);
    let (mut previous_i, mut previous_j) = (arm_i, arm_j);
    for k in 1..=STEPS {
        let t = k as f64 * dt;
        let rotation = Quat::from_scaled_axis(spin * t);
        let (turned_i, turned_j) = (rotation * arm_i, rotation * arm_j);
        pair.position_i = centre + translation * t + turned_i;
        pair.position_j = centre + translation * t + turned_j;
        pair.orientation_i = rotation * q_i;
        pair.orientation_j = rotation * q_j;
        // The engine's kinematics: the velocities over the step (`x_k - x_(k-1) = v dt`, the half-step
        // velocities of velocity Verlet) and the angular velocity with `q_k = exp(w dt) q_(k-1)`.
        let velocities = Velocities {
            velocity_i: translation + (turned_i - previous_i) / dt,
            velocity_j: translation + (turned_j - previous_j) / dt,
            angular_velocity_i: spin,
            angular_velocity_j: spin,
        };
        (previous_i, previous_j) = (turned_i, turned_j);
        let response = law.evaluate(&props, &pair.kinematics(&velocities, dt), &mut state);
        force_error = force_error.max(deviation(&response.force_on_i, &(rotation * initial.force_on_i), force_scale));
        moment_error = moment_error
            .max(deviation(&response.moment_on_i, &(rotation * initial.moment_on_i), moment_scale))
            .max(deviation(&response.moment_on_j, &(rotation * initial.moment_on_j), moment_scale));
    }
    (force_error, moment_error, pair.force_scale() / force_scale)
}

/// Truncation of the incremental law's midpoint step under a rigid turn by `theta` about `e`, in units of
/// `K_n l_b` (force) and `K_n l_b^2` (moment). Per step the spheres move by `(R - 1) d` and the law removes
/// the turn `theta e x (d_0 + d)/2`; the difference is `(2 sin(theta/2) - theta cos(theta/2))` times a vector
/// of length `|e x d| <= l_b`, at most `theta^3/12 l_b`. It is fixed in the bond frame, so it adds up over
/// the steps: at most `STEPS theta^3/12` times `K_t <= K_n` (`K_t/K_n = 1/(2 (1 + xi))`, `xi >= -0.5`), and
/// half of that in moment (lever arm `l_b/2`). A first-order scheme (increments in the end-of-step frame or
/// with the end-of-step lever arm) errs by `theta^2` per step and fails this bound. The total law has no
/// such term.
fn midpoint_bound(motion: &RigidMotion) -> f64 {
    STEPS as f64 * motion.turn_per_step.powi(3) / 12.0
}

/// Tolerance for a prestressed bond, in units of its loads. The incremental law's spin step turns the
/// stored loads by `theta e . m = theta c / cos(alpha/2) = theta c (1 + theta^2 (1 - c^2)/8 + ...)` (`m` the
/// mid-step axis, `alpha` the tumble angle, `c = e . n`) where a rigid turn by `theta` about `e` twists them
/// by `2 atan(tan(theta/2) c) = theta c + theta^3 c (1 - c^2)/12 + ...` (and `c (1 - c^2) <= 0.385`): at most
/// `theta^3/62` per step, bounded here by `STEPS theta^3/24`. The total law has no such term.
fn spin_step_bound(motion: &RigidMotion) -> f64 {
    STEPS as f64 * motion.turn_per_step.powi(3) / 24.0
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(CASES))]

    #[test]
    fn an_unstressed_pair_moved_rigidly_builds_no_load_incremental(pair in bonded_pair(false), motion in rigid_motion()) {
        let (force, moment, _) = carried_rigidly(PotyondyCundall, pair, None, motion);
        let tolerance = midpoint_bound(&motion) + ROUND_OFF;
        prop_assert!(force < tolerance && moment < tolerance, "force {force:e}, moment {moment:e}, tol {tolerance:e}");
    }

    #[test]
    fn an_unstressed_pair_moved_rigidly_builds_no_load_total(pair in bonded_pair(false), motion in rigid_motion()) {
        let (force, moment, _) = carried_rigidly(TotalRotation, pair, None, motion);
        prop_assert!(force < ROUND_OFF && moment < ROUND_OFF, "force {force:e}, moment {moment:e}");
    }

    #[test]
    fn a_prestressed_pair_moved_rigidly_keeps_its_loads_in_the_bond_frame_incremental(
        pair in bonded_pair(false),
        deformation in deforming_velocities(1.0e-3, 1.0e-5, 0.01),
        motion in rigid_motion(),
    ) {
        let deformation = scaled(deformation, pair.properties.rest_length);
        let (force, moment, scale) = carried_rigidly(PotyondyCundall, pair, Some(deformation), motion);
        let tolerance = spin_step_bound(&motion) + (midpoint_bound(&motion) + ROUND_OFF) * scale;
        prop_assert!(force < tolerance && moment < tolerance, "force {force:e}, moment {moment:e}, tol {tolerance:e}");
    }

    #[test]
    fn a_prestressed_pair_moved_rigidly_keeps_its_loads_in_the_bond_frame_total(
        pair in bonded_pair(false),
        deformation in deforming_velocities(1.0e-3, 1.0e-5, 0.01),
        motion in rigid_motion(),
    ) {
        let deformation = scaled(deformation, pair.properties.rest_length);
        let (force, moment, scale) = carried_rigidly(TotalRotation, pair, Some(deformation), motion);
        let tolerance = ROUND_OFF * scale;
        prop_assert!(force < tolerance && moment < tolerance, "force {force:e}, moment {moment:e}, tol {tolerance:e}");
    }
}

/// The strategy's velocities are for a bond of length 1e-3 m; rescale them to this pair's `l_b`.
fn scaled(v: Velocities, length: f64) -> Velocities {
    let factor = length / 1.0e-3;
    Velocities { velocity_i: v.velocity_i * factor, velocity_j: v.velocity_j * factor, ..v }
}
