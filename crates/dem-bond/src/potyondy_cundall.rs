//! The paper's incremental bonded-particle law (Potyondy & Cundall 2004; Guo et al. 2013, Eqs. 1–4, 9–12, 16).
//!
//! Shear force, twisting and bending moments are integrated from the relative motion at the bond centre,
//! `dF_t = K_t v_t dt` (Eq. 2), `dM_n = K_tor w_n dt` (Eq. 3), `dM_t = K_ben w_t dt` (Eq. 4); the normal
//! force is kept total, `F_n = K_n (|d| - l_b)`, the integral of Eq. 1 without drift.
//!
//! Each step, in this order (`n_0` the axis stored last step, `n = d/|d|` the new one):
//!
//! 1. tumbling: `F_t` and `M_t` are rotated by the smallest rotation taking `n_0` onto `n`,
//!    `v -> v + k x v + k x (k x v) / (1 + n_0 . n)` with `k = n_0 x n`;
//! 2. spin: both are rotated about `n` by `phi = dt (w_i + w_j)/2 . n`;
//! 3. what round-off left along `n` is removed, `v -> v - (v . n) n` (the twisting moment is kept as the
//!    scalar `M_n` about the current axis, so it follows the axis without rotation);
//! 4. the increments `K v dt` are added;
//! 5. the dampers `c v` of Eqs. 9–12 are added to the returned loads, not to the stored ones.
//!
//! A rod moved rigidly has `v_rel = 0` and `w_rel = 0` at every bond and its stored loads turn with it, so it
//! builds no stress. Steps 1–2 reproduce a rigid rotation by `theta` about `e` exactly except for the spin
//! angle: the exact twist about `n` is `2 atan(tan(theta/2) c)`, `c = e . n`, which exceeds `theta c` by
//! `theta^3 c (1 - c^2)/12` per step, a relative error of order `theta^2` with `theta = |w| dt`.

use crate::bond_centre::{BondCentre, ElasticLoads};
use crate::{BondKinematics, BondLaw, BondProperties, BondResponse};
use dem_core::Vec3;
use serde::{Deserialize, Serialize};

/// The paper's incremental law; the state holds the loads that are integrated in time.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PotyondyCundall;

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn the_series_spin_angle_matches_the_library_to_round_off() {
        // Truncation is below 1e-19 for |phi| < 0.1; the comparison allows 2 ulp of round-off.
        for k in -1000..=1000 {
            let phi = k as f64 * 1e-4 * 0.9999;
            let (sin, cos) = sin_cos(phi);
            assert!((sin - phi.sin()).abs() <= 2.0 * f64::EPSILON * phi.abs(), "sin {phi}");
            assert!((cos - phi.cos()).abs() <= 2.0 * f64::EPSILON, "cos {phi}");
            assert_eq!(sin_cos(-phi), (-sin, cos));
        }
    }
}

/// What a Potyondy–Cundall bond remembers between steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PotyondyCundallState {
    /// Bond axis `n_0` of the last evaluation, from `i` to `j`.
    pub axis: Vec3,
    /// Stored shear force `F_t` on `i`, perpendicular to `axis`, N.
    pub shear_force: Vec3,
    /// Stored twisting moment `M_n` on `i` about `axis`, N m.
    pub twist_moment: f64,
    /// Stored bending moment `M_t` on `i`, perpendicular to `axis`, N m.
    pub bending_moment: Vec3,
    /// The bond has broken.
    pub broken: bool,
}

/// Rotates `v` by the smallest rotation taking unit `from` onto unit `to`, given `k = from x to` and
/// `cos = from . to`: `v + k x v + k x (k x v) / (1 + cos)` (Rodrigues with `sin = |k|`).
fn tumble(v: Vec3, k: &Vec3, cos: f64) -> Vec3 {
    let kv = k.cross(&v);
    v + kv + k.cross(&kv) * (1.0 / (1.0 + cos))
}

/// Rotates `v`, perpendicular to unit `axis`, about `axis` by the angle with `cos` and `sin`.
fn spin(v: Vec3, axis: &Vec3, cos: f64, sin: f64) -> Vec3 {
    v * cos + axis.cross(&v) * sin
}

/// `(sin phi, cos phi)`. Spin angles per step are small, so below 0.1 rad Taylor series to `phi^11` and
/// `phi^12` (truncation below 1e-19, under round-off) replace the library call, which costs more than the
/// rest of the law; both are exactly odd and even in `phi`, keeping the `(i, j) -> (j, i)` symmetry.
fn sin_cos(phi: f64) -> (f64, f64) {
    if phi.abs() < 0.1 {
        let p2 = phi * phi;
        // Horner forms of 1 - p2/(2 3) (1 - p2/(4 5) (...)) and 1 - p2/(1 2) (1 - p2/(3 4) (...)).
        let sin_factor = [110.0, 72.0, 42.0, 20.0, 6.0].iter().fold(1.0, |acc, d| 1.0 - p2 * (1.0 / d) * acc);
        let cos = [132.0, 90.0, 56.0, 30.0, 12.0, 2.0].iter().fold(1.0, |acc, d| 1.0 - p2 * (1.0 / d) * acc);
        (phi * sin_factor, cos)
    } else {
        phi.sin_cos()
    }
}

/// Removes the component of `v` along unit `axis`.
fn perpendicular(v: Vec3, axis: &Vec3) -> Vec3 {
    v - axis * v.dot(axis)
}

impl BondLaw for PotyondyCundall {
    type State = PotyondyCundallState;

    fn new_state(&self, _properties: &BondProperties, kinematics: &BondKinematics) -> Self::State {
        PotyondyCundallState {
            axis: kinematics.displacement.normalize(),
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

        // 1. Tumbling: the smallest rotation taking the old axis onto the new.
        let k = state.axis.cross(&n);
        let cos = state.axis.dot(&n);
        let mut shear_force = tumble(state.shear_force, &k, cos);
        let mut bending_moment = tumble(state.bending_moment, &k, cos);

        // 2. Spin about the new axis by dt (w_i + w_j)/2 . n.
        let spin_angle = dt * 0.5 * (kinematics.angular_velocity_i + kinematics.angular_velocity_j).dot(&n);
        let (sin, cos) = sin_cos(spin_angle);
        shear_force = spin(shear_force, &n, cos, sin);
        bending_moment = spin(bending_moment, &n, cos, sin);

        // 3. Keep the stored vectors in the cross-section plane.
        shear_force = perpendicular(shear_force, &n);
        bending_moment = perpendicular(bending_moment, &n);

        // 4. Increments of Eqs. 2–4; Eq. 1 kept total.
        shear_force += centre.shear_velocity * (properties.shear_stiffness * dt);
        bending_moment += centre.bending_rate * (properties.bending_stiffness * dt);
        let twist_moment = state.twist_moment + properties.twist_stiffness * centre.twist_rate * dt;
        let normal_force = properties.normal_stiffness * (centre.length - properties.rest_length);

        *state = PotyondyCundallState { axis: n, shear_force, twist_moment, bending_moment, broken: false };
        let loads = ElasticLoads { normal_force, shear_force, twist_moment, bending_moment };
        if loads.failure(properties).is_some() {
            state.broken = true;
            return BondResponse::BROKEN;
        }
        // 5. Dampers, applied at the bond centre.
        loads.response(properties, &centre)
    }
}
