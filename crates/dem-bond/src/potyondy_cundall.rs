//! The paper's incremental bonded-particle law (Potyondy & Cundall 2004; Guo et al. 2013, Eqs. 1–4, 9–12, 16).
//!
//! Shear force, twisting and bending moments are integrated from the relative motion at the bond centre,
//! `dF_t = K_t v_t dt` (Eq. 2), `dM_n = K_tor w_n dt` (Eq. 3), `dM_t = K_ben w_t dt` (Eq. 4); the normal
//! force is kept total, `F_n = K_n (|d| - l_b)`, the integral of Eq. 1 without drift.
//!
//! The engine hands the law the positions at the end of the step and the velocities over it (velocity
//! Verlet's half-step velocities, `d - d_0 = (v_j - v_i) dt`), so each step is a midpoint rule: the
//! increments are taken in the bond frame half-way through the step and with the half-way lever arm. With
//! `n_0 = d_0/|d_0|` the axis stored last step, `n = d/|d|` the new one and `m = (n_0 + n)/|n_0 + n|`:
//!
//! 1. first half turn: `F_t` and `M_t` are tumbled by the smallest rotation taking `n_0` onto `m`,
//!    `v -> v + k x v + k x (k x v) / (1 + n_0 . m)` with `k = n_0 x m`, and spun about `m` by `phi/2`,
//!    `phi = dt (w_i + w_j)/2 . m`;
//! 2. the increments `K_t P_m v_rel dt`, `K_ben P_m w_rel dt`, `K_tor (w_rel . m) dt` are added
//!    (`P_m = 1 - m m^T`), with `v_rel = (v_j - v_i) - (w_i + w_j) x (d_0 + d)/4`;
//! 3. second half turn: tumbled by the same rotation (it takes `m` onto `n`) and spun about `n` by `phi/2`;
//! 4. what round-off left along `n` is removed, `v -> v - (v . n) n` (the twisting moment is kept as the
//!    scalar `M_n` about the current axis, so it follows the axis without rotation);
//! 5. the dampers `c v` of Eqs. 9–12 are added to the returned loads, not to the stored ones.
//!
//! Why the midpoint: adding the increment in the end-of-step frame, or taking the lever arm at the end of
//! the step while the velocities are those of its middle, errs by a relative `theta = |w| dt` per step.
//! In a tumbling rod the error correlates with the vibration and pumps energy into it: a 6-sphere rod
//! turning at 1000 rad/s about its normal and 300 rad/s about its axis gained 38 % of its energy in 9e4
//! steps at 0.45 of the stable limit, and blew up at 0.9. The midpoint step is time-reversible (run
//! backwards, it undoes itself), and the same rod then keeps its energy to 1e-10 (as the total law does).
//!
//! A rod moved rigidly has `v_rel = 0` and `w_rel = 0` at every bond up to `O(theta^3)` and its stored loads
//! turn with it, so it builds no stress. The two half turns together turn a stored load as a rigid rotation
//! by `theta` about `e` does except for the spin angle: they spin it by `theta e . m = theta c / cos(alpha/2)`
//! (`c = e . n`, `alpha` the tumble angle), the exact twist is `2 atan(tan(theta/2) c)`, and the two differ by
//! `theta^3 c (1 - c^2)/24` per step, a relative error of order `theta^2`.

use crate::bond_centre::{BondCentre, ElasticLoads};
pub use crate::potyondy_cundall_state::PotyondyCundallState;
use crate::{BondKinematics, BondLaw, BondProperties, BondResponse, KinematicsBlock, ResponseBlock};
use dem_core::{Vec3, sin_cos};
use serde::{Deserialize, Serialize};

/// The paper's incremental law; the state holds the loads that are integrated in time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PotyondyCundall;

/// Rotates `v` by the smallest rotation taking unit `from` onto unit `to`, given `k = from x to`,
/// `cos = from . to` and `1/(1 + cos)`: Rodrigues' `v cos + k x v + k (k . v) / (1 + cos)` (with `sin = |k|`,
/// `(1 - cos) k̂ k̂^T = k k^T / (1 + cos)`), one cross product where `k x (k x v)` takes two.
fn tumble(v: Vec3, k: &Vec3, cos: f64, inverse_one_plus_cos: f64) -> Vec3 {
    v * cos + k.cross(&v) + k * (k.dot(&v) * inverse_one_plus_cos)
}

/// Rotates `v`, perpendicular to unit `axis`, about `axis` by the angle with `cos` and `sin`.
fn spin(v: Vec3, axis: &Vec3, cos: f64, sin: f64) -> Vec3 {
    v * cos + axis.cross(&v) * sin
}

/// Removes the component of `v` along unit `axis`.
fn perpendicular(v: Vec3, axis: &Vec3) -> Vec3 {
    v - axis * v.dot(axis)
}

impl BondLaw for PotyondyCundall {
    type State = PotyondyCundallState;
    /// Incremental: it follows the bond axis and the spins, never the orientations.
    const USES_ORIENTATION: bool = false;

    fn new_state(&self, _properties: &BondProperties, kinematics: &BondKinematics) -> Self::State {
        PotyondyCundallState {
            displacement: kinematics.displacement,
            axis: BondCentre::new(kinematics).axis,
            shear_force: Vec3::zeros(),
            twist_moment: 0.0,
            bending_moment: Vec3::zeros(),
            broken: false,
        }
    }

    fn evaluate(
        &self,
        properties: &BondProperties,
        kinematics: &BondKinematics,
        state: &mut Self::State,
    ) -> BondResponse {
        if state.broken {
            return BondResponse::BROKEN;
        }
        let centre = BondCentre::new(kinematics);
        let n = centre.axis;
        let dt = kinematics.time_step;

        // 1. First half of the turn: half the tumble, onto the mid-step axis m, and half the spin about it.
        let previous_axis = state.axis;
        let mid_axis = (previous_axis + n).normalize();
        let half_tumble = previous_axis.cross(&mid_axis);
        let half_tumble_cos = previous_axis.dot(&mid_axis);
        let inverse = 1.0 / (1.0 + half_tumble_cos);
        let half_spin_angle =
            dt * 0.25 * (kinematics.angular_velocity_i + kinematics.angular_velocity_j).dot(&mid_axis);
        let (sin, cos) = sin_cos(half_spin_angle);
        let mut shear_force =
            spin(tumble(state.shear_force, &half_tumble, half_tumble_cos, inverse), &mid_axis, cos, sin);
        let mut bending_moment =
            spin(tumble(state.bending_moment, &half_tumble, half_tumble_cos, inverse), &mid_axis, cos, sin);

        // 2. Increments of Eqs. 2–4 in the mid-step frame, the spin term with the mid-step lever arm.
        let mid_half_displacement = (state.displacement + kinematics.displacement) * 0.25;
        let relative_velocity = (kinematics.velocity_j - kinematics.velocity_i)
            - (kinematics.angular_velocity_i + kinematics.angular_velocity_j).cross(&mid_half_displacement);
        let relative_spin = kinematics.angular_velocity_j - kinematics.angular_velocity_i;
        shear_force += perpendicular(relative_velocity, &mid_axis) * (properties.shear_stiffness * dt);
        bending_moment += perpendicular(relative_spin, &mid_axis) * (properties.bending_stiffness * dt);
        let twist_moment = state.twist_moment + properties.twist_stiffness * relative_spin.dot(&mid_axis) * dt;

        // 3. Second half of the turn, onto the new axis (the two halves of the arc are the same rotation).
        shear_force = spin(tumble(shear_force, &half_tumble, half_tumble_cos, inverse), &n, cos, sin);
        bending_moment = spin(tumble(bending_moment, &half_tumble, half_tumble_cos, inverse), &n, cos, sin);

        // 4. Keep the stored vectors in the cross-section plane; Eq. 1 kept total.
        shear_force = perpendicular(shear_force, &n);
        bending_moment = perpendicular(bending_moment, &n);
        let normal_force = properties.normal_stiffness * (centre.length - properties.rest_length);

        *state = PotyondyCundallState {
            displacement: kinematics.displacement,
            axis: n,
            shear_force,
            twist_moment,
            bending_moment,
            broken: false,
        };
        let loads = ElasticLoads { normal_force, shear_force, twist_moment, bending_moment };
        if loads.failure(properties).is_some() {
            state.broken = true;
            return BondResponse::BROKEN;
        }
        // 5. Dampers, applied at the bond centre.
        loads.response(properties, &centre)
    }

    /// Four bonds at a time in SIMD lanes, each with the bits of [`PotyondyCundall::evaluate`]
    /// ([`crate::potyondy_cundall_lanes`]).
    fn evaluate_block(
        &self,
        properties: &[BondProperties],
        kinematics: &KinematicsBlock,
        states: &mut [Self::State],
        skip: &[bool],
        responses: &mut ResponseBlock,
    ) {
        let one = |p: &BondProperties, k: &BondKinematics, s: &mut Self::State| self.evaluate(p, k, s);
        crate::potyondy_cundall_lanes::evaluate_block(&one, properties, kinematics, states, skip, responses);
    }
}
