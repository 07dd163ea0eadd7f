//! Shared vocabulary of the engine: vector types, sphere and body storage, materials and their errors.
//!
//! Everything above this crate speaks in these types. SI units throughout, `f64`.

pub mod bodies;
pub mod material;
pub mod spheres;

pub use bodies::{Bodies, Body, BodyKind};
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
