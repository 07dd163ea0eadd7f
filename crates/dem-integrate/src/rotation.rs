//! Orientation updates: a sphere turned by its angular velocity, and the free rigid rotor split into
//! rotations about principal axes (the symmetric splitting of Dullweber, Leimkuhler & McLachlan 1997,
//! also known as NO_SQUISH's free-rotation step).
//!
//! The splitting `R_1(h/2) R_2(h/2) R_3(h) R_2(h/2) R_1(h/2)`, each `R_k(t)` the exact flow of the
//! Hamiltonian `L_k^2 / (2 I_k)` (a rotation about principal axis `k` by `t L_k / I_k`), is symplectic and
//! time-reversible and keeps `|L|` exactly: energy errors stay bounded instead of drifting.

use dem_core::{Quat, Vec3};
use nalgebra::Unit;

/// Turns `orientation` by angular velocity `w` (world frame) for time `dt`: `q <- exp(w dt) q`, normalised.
pub fn turn(orientation: &Quat, angular_velocity: &Vec3, dt: f64) -> Quat {
    let mut turned = Quat::from_scaled_axis(angular_velocity * dt) * orientation;
    turned.renormalize();
    turned
}

/// One free-rotor step of length `h` for a body whose principal frame is `orientation` (principal → world)
/// with principal moments `inertia` and body-frame angular momentum `momentum`. Both are updated.
pub fn free_rotor_step(orientation: &mut Quat, momentum: &mut Vec3, inertia: &Vec3, h: f64) {
    for (axis, fraction) in [(0, 0.5), (1, 0.5), (2, 1.0), (1, 0.5), (0, 0.5)] {
        let angle = fraction * h * momentum[axis] / inertia[axis];
        let principal_axis = Unit::new_unchecked(Vec3::ith(axis, 1.0));
        let rotation = Quat::from_axis_angle(&principal_axis, angle);
        // The body turns by +angle about the axis, so its momentum seen in the body frame turns back.
        *momentum = rotation.inverse_transform_vector(momentum);
        *orientation *= rotation;
    }
    orientation.renormalize();
}
