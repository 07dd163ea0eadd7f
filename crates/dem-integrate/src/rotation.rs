//! Orientation updates: a sphere turned by its angular velocity, and the free rigid rotor split into
//! rotations about principal axes (the symmetric splitting of Dullweber, Leimkuhler & McLachlan 1997,
//! also known as NO_SQUISH's free-rotation step).
//!
//! The splitting `R_1(h/2) R_2(h/2) R_3(h) R_2(h/2) R_1(h/2)`, each `R_k(t)` the exact flow of the
//! Hamiltonian `L_k^2 / (2 I_k)` (a rotation about principal axis `k` by `t L_k / I_k`), is symplectic and
//! time-reversible and keeps `|L|` exactly: energy errors stay bounded instead of drifting.

use dem_core::{Quat, Vec3, sin_cos};
use nalgebra::Quaternion;

/// The unit quaternion of the rotation vector `v` (angle `|v|` about `v/|v|`),
/// `(cos(|v|/2), sin(|v|/2) v/|v|)`. Per-step rotations are tiny, so below `|v| = 1e-3` both parts come from
/// series in `|v|^2` (no square root, no library call): `cos(t/2) = 1 - t^2/8 + t^4/384`,
/// `sin(t/2)/t = 1/2 - t^2/48 + t^4/3840`, truncated below `t^6/46080 < 3e-23`, far under round-off.
pub fn rotation_quaternion(v: &Vec3) -> Quat {
    let t2 = v.norm_squared();
    if t2 < 1e-6 {
        let scalar = 1.0 - t2 * (1.0 / 8.0) * (1.0 - t2 * (1.0 / 48.0));
        let vector_scale = 0.5 - t2 * (1.0 / 48.0) * (1.0 - t2 * (1.0 / 80.0));
        Quat::new_unchecked(Quaternion::from_parts(scalar, v * vector_scale))
    } else {
        Quat::from_scaled_axis(*v)
    }
}

/// Turns `orientation` by angular velocity `w` (world frame) for time `dt`: `q <- exp(w dt) q`, brought back
/// to unit length by one Newton step, `q (3 - |q|^2)/2`: the product of two unit quaternions is off unit
/// length by round-off only (~1e-16), and the step squares that error, so no square root or division is
/// needed.
pub fn turn(orientation: &Quat, angular_velocity: &Vec3, dt: f64) -> Quat {
    let mut turned = rotation_quaternion(&(angular_velocity * dt)) * orientation;
    turned.renormalize_fast();
    turned
}

/// One free-rotor step of length `h` for a body whose principal frame is `orientation` (principal → world)
/// with principal moments `inertia` and body-frame angular momentum `momentum`. Both are updated.
/// [`free_rotor_lanes`] of one lane.
pub fn free_rotor_step(orientation: &mut Quat, momentum: &mut Vec3, inertia: &Vec3, h: f64) {
    free_rotor_lanes(
        std::array::from_mut(orientation),
        std::array::from_mut(momentum),
        std::array::from_ref(inertia),
        h,
    );
}

/// The sub-rotations of the splitting: principal axis and fraction of the step.
pub(crate) const SPLITTING: [(usize, f64); 5] = [(0, 0.5), (1, 0.5), (2, 1.0), (1, 0.5), (0, 0.5)];

/// [`free_rotor_step`] for `N` bodies at once (lane `l`: `orientations[l]`, `momenta[l]`, `inertia[l]`).
/// Each lane gets exactly the operations of a step of its own, so the bits do not depend on `N` or on the
/// other lanes; the lanes only interleave. One body's five sub-rotations are a chain, each waiting for the
/// momentum the last one turned; lanes of independent bodies fill that wait.
///
/// Each sub-rotation is about a principal axis `k` by `a = t L_k / I_k`: the quaternion is multiplied by
/// `(cos(a/2), sin(a/2) e_k)`, written out for an axis quaternion (8 products, not 16), and the body-frame
/// momentum turns back by `a` in the plane of the other two axes, with `cos a = c^2 - s^2`, `sin a = 2 s c`.
pub fn free_rotor_lanes<const N: usize>(
    orientations: &mut [Quat; N],
    momenta: &mut [Vec3; N],
    inertia: &[Vec3; N],
    h: f64,
) {
    let mut q = orientations.each_ref().map(|o| *o.quaternion());
    // Off the chain of dependent sub-steps: the three divisions at once, then products only.
    let rate = inertia.map(|i| Vec3::new(h / i.x, h / i.y, h / i.z));
    for (axis, fraction) in SPLITTING {
        let (a, b) = ((axis + 1) % 3, (axis + 2) % 3);
        for l in 0..N {
            let momentum = &mut momenta[l];
            let angle = fraction * rate[l][axis] * momentum[axis];
            let (s, c) = sin_cos(0.5 * angle);
            // The body turns by +angle about the axis, so its momentum seen in the body frame turns back.
            let (cos, sin) = (c * c - s * s, 2.0 * s * c);
            let (m_a, m_b) = (momentum[a], momentum[b]);
            momentum[a] = cos * m_a + sin * m_b;
            momentum[b] = cos * m_b - sin * m_a;
            // q <- q (c, s e_k): w' = c w - s v_k, v'_k = c v_k + s w, v'_a = c v_a + s v_b, v'_b = c v_b - s v_a.
            let q = &mut q[l];
            let (w, v) = (q.w, q.imag());
            q.w = c * w - s * v[axis];
            q.coords[axis] = c * v[axis] + s * w;
            q.coords[a] = c * v[a] + s * v[b];
            q.coords[b] = c * v[b] - s * v[a];
        }
    }
    for (orientation, q) in orientations.iter_mut().zip(q) {
        *orientation = Quat::new_unchecked(q);
        orientation.renormalize_fast();
    }
}

#[cfg(test)]
mod tests {
    use super::{free_rotor_lanes, free_rotor_step};
    use dem_core::{Quat, Vec3};
    use proptest::prelude::*;

    fn body() -> impl Strategy<Value = (Quat, Vec3, Vec3)> {
        let unit = || -1.0..1.0f64;
        ((unit(), unit(), unit()), (unit(), unit(), unit()), (1e-3..1.0f64, 1e-3..1.0f64, 1e-3..1.0f64)).prop_map(
            |((a, b, c), (l, m, n), (i, j, k))| {
                (Quat::from_scaled_axis(Vec3::new(a, b, c) * 3.0), Vec3::new(l, m, n), Vec3::new(i, j, k))
            },
        )
    }

    proptest! {
        /// Interleaving changes no bit: each lane of a group turns exactly as that body alone. The momenta
        /// and steps cover every branch of `sin_cos` (angles from 0 up to about 500 rad per sub-step).
        #[test]
        fn a_lane_turns_as_its_body_alone(
            bodies in proptest::array::uniform4(body()),
            h in prop_oneof![1e-7..1e-5f64, 1e-3..1e-1f64, 1.0..500.0f64],
        ) {
            let mut orientations = bodies.map(|b| b.0);
            let mut momenta = bodies.map(|b| b.1);
            let inertia = bodies.map(|b| b.2);
            free_rotor_lanes(&mut orientations, &mut momenta, &inertia, h);
            for (l, (mut orientation, mut momentum, inertia)) in bodies.into_iter().enumerate() {
                free_rotor_step(&mut orientation, &mut momentum, &inertia, h);
                let bits = |q: Quat| q.coords.map(f64::to_bits);
                prop_assert_eq!(bits(orientation), bits(orientations[l]), "lane {}", l);
                prop_assert_eq!(momentum.map(f64::to_bits), momenta[l].map(f64::to_bits), "lane {}", l);
            }
        }
    }
}
