//! Shared vocabulary of the engine: vector types, sphere and body storage, materials and their errors.
//!
//! Everything above this crate speaks in these types. SI units throughout, `f64`.

pub mod bodies;
pub mod exact_accumulator;
pub mod exact_sum;
pub mod lanes;
pub mod material;
pub mod spheres;

pub use bodies::{Bodies, Body, BodyKind};
pub use exact_accumulator::ExactAccumulator;
pub use exact_sum::ExactSum;
pub use lanes::{LaneVec3, Lanes, lane_sin_cos};
pub use material::{BondMaterial, ContactMaterial, MaterialError, SphereMaterial};
pub use spheres::Spheres;

/// A vector in 3-D space (m, m/s, N, …).
pub type Vec3 = nalgebra::Vector3<f64>;
/// A 3×3 tensor (inertia, stress).
pub type Mat3 = nalgebra::Matrix3<f64>;
/// A unit quaternion: the orientation of a sphere or body.
pub type Quat = nalgebra::UnitQuaternion<f64>;

/// Mass of a solid sphere, `m = rho 4/3 pi r^3`.
pub fn sphere_mass(density: f64, radius: f64) -> f64 {
    density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)
}

/// Moment of inertia of a solid sphere about a diameter, `J = 2/5 m r^2`.
pub fn sphere_inertia(mass: f64, radius: f64) -> f64 {
    0.4 * mass * radius * radius
}

/// Reduced mass `m* = m_i m_j / (m_i + m_j)`.
pub fn reduced(a: f64, b: f64) -> f64 {
    a * b / (a + b)
}

/// `(sin phi, cos phi)`. Rotation angles per step are small, so below 0.1 rad Taylor series to `phi^11` and
/// `phi^12` (truncation below 1e-19, under round-off) replace the library call, which costs more than the
/// rest of a bond law or of a rotation step; both are exactly odd and even in `phi`, keeping the `(i, j) -> (j, i)` symmetry.
pub fn sin_cos(phi: f64) -> (f64, f64) {
    if phi.abs() < 1e-3 {
        // The usual case (spin angles of 1e-5 rad per step): truncation below phi^5/120 < 1e-17 phi.
        let p2 = phi * phi;
        (phi * (1.0 - p2 * (1.0 / 6.0) * (1.0 - p2 * (1.0 / 20.0))), 1.0 - p2 * 0.5 * (1.0 - p2 * (1.0 / 12.0)))
    } else if phi.abs() < 0.1 {
        let p2 = phi * phi;
        // Horner forms of 1 - p2/(2 3) (1 - p2/(4 5) (...)) and 1 - p2/(1 2) (1 - p2/(3 4) (...)).
        let sin_factor = [110.0, 72.0, 42.0, 20.0, 6.0].iter().fold(1.0, |acc, d| 1.0 - p2 * (1.0 / d) * acc);
        let cos = [132.0, 90.0, 56.0, 30.0, 12.0, 2.0].iter().fold(1.0, |acc, d| 1.0 - p2 * (1.0 / d) * acc);
        (phi * sin_factor, cos)
    } else {
        phi.sin_cos()
    }
}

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
