//! Shared scenes and strategies for the property tests: a bonded pair of spheres in random poses.

#![allow(dead_code, reason = "each test file uses a different part of the shared support")]

use dem_bond::{BondKinematics, BondProperties};
use dem_core::{BondMaterial, Quat, Vec3, sphere_inertia, sphere_mass};
use proptest::prelude::*;

/// Number of proptest cases per property (the issue asks for at least 256).
pub const CASES: u32 = 256;

/// A unit vector, uniform enough on the sphere for our purpose.
pub fn unit_vector() -> impl Strategy<Value = Vec3> {
    (-1.0..1.0f64, 0.0..std::f64::consts::TAU).prop_map(|(z, phi)| {
        let s = (1.0 - z * z).sqrt();
        Vec3::new(s * phi.cos(), s * phi.sin(), z)
    })
}

/// Any orientation.
pub fn orientation() -> impl Strategy<Value = Quat> {
    (unit_vector(), 0.0..std::f64::consts::PI).prop_map(|(axis, angle)| Quat::from_scaled_axis(axis * angle))
}

/// Two spheres with their masses and inertias, bonded at their current distance.
#[derive(Clone, Debug)]
pub struct Pair {
    pub properties: BondProperties,
    pub position_i: Vec3,
    pub position_j: Vec3,
    pub orientation_i: Quat,
    pub orientation_j: Quat,
    pub mass_i: f64,
    pub mass_j: f64,
    pub inertia_i: f64,
    pub inertia_j: f64,
}

impl Pair {
    /// Kinematics of the pair moving with the given velocities over `time_step`.
    pub fn kinematics(&self, velocities: &Velocities, time_step: f64) -> BondKinematics {
        BondKinematics {
            displacement: self.position_j - self.position_i,
            velocity_i: velocities.velocity_i,
            velocity_j: velocities.velocity_j,
            angular_velocity_i: velocities.angular_velocity_i,
            angular_velocity_j: velocities.angular_velocity_j,
            orientation_i: self.orientation_i,
            orientation_j: self.orientation_j,
            time_step,
        }
    }

    /// Moves both spheres with constant velocities for `dt` (drift of a Verlet step).
    pub fn drift(&mut self, velocities: &Velocities, dt: f64) {
        self.position_i += velocities.velocity_i * dt;
        self.position_j += velocities.velocity_j * dt;
        self.orientation_i = Quat::from_scaled_axis(velocities.angular_velocity_i * dt) * self.orientation_i;
        self.orientation_j = Quat::from_scaled_axis(velocities.angular_velocity_j * dt) * self.orientation_j;
    }

    /// A force scale `K_n l_b` and a moment scale `K_n l_b^2`.
    pub fn force_scale(&self) -> f64 {
        self.properties.normal_stiffness * self.properties.rest_length
    }
}

/// Velocities of both spheres.
#[derive(Clone, Copy, Debug)]
pub struct Velocities {
    pub velocity_i: Vec3,
    pub velocity_j: Vec3,
    pub angular_velocity_i: Vec3,
    pub angular_velocity_j: Vec3,
}

impl Velocities {
    pub fn zero() -> Self {
        Self {
            velocity_i: Vec3::zeros(),
            velocity_j: Vec3::zeros(),
            angular_velocity_i: Vec3::zeros(),
            angular_velocity_j: Vec3::zeros(),
        }
    }
}

/// A bonded pair: radius 0.5 mm scaled by up to 2 for `j`, density 1000–3000, `E_b` 1e6–1e10 Pa,
/// Poisson ratio -0.5–0.45, damping ratio `beta_b` (0 for `undamped`), rest length 2.0–2.2 times the
/// mean radius, random position, axis and orientations.
pub fn bonded_pair(damped: bool) -> impl Strategy<Value = Pair> {
    (
        (1.0..2.0f64, 1000.0..3000.0f64, 6.0..10.0f64, -0.5..0.45f64, 0.0..1.0f64, 1.0..1.1f64),
        (unit_vector(), orientation(), orientation(), -5.0..5.0f64),
    )
        .prop_map(move |((ratio, density, log_modulus, poisson, beta, stretch), (axis, q_i, q_j, offset))| {
            let radius_i = 0.5e-3;
            let radius_j = radius_i * ratio;
            let damping_ratio = if damped { beta } else { 0.0 };
            let material = BondMaterial::new(10f64.powf(log_modulus), poisson, damping_ratio).unwrap();
            let rest_length = stretch * (radius_i + radius_j);
            let mass_i = sphere_mass(density, radius_i);
            let mass_j = sphere_mass(density, radius_j);
            let inertia_i = sphere_inertia(mass_i, radius_i);
            let inertia_j = sphere_inertia(mass_j, radius_j);
            let properties =
                BondProperties::new(&material, radius_i, radius_j, rest_length, mass_i, mass_j, inertia_i, inertia_j);
            let position_i = Vec3::new(offset, -0.5 * offset, 0.25 * offset) * rest_length;
            Pair {
                properties,
                position_i,
                position_j: position_i + axis * rest_length,
                orientation_i: q_i,
                orientation_j: q_j,
                mass_i,
                mass_j,
                inertia_i,
                inertia_j,
            }
        })
}

/// Relative motion that deforms a bond of length `l` by up to `strain` per unit time: sphere `j` moves by
/// up to `strain l` and turns by up to `strain` rad relative to `i`, on top of a common motion of `i` of
/// up to `l` and `turn` rad per unit time.
pub fn deforming_velocities(length: f64, strain: f64, turn: f64) -> impl Strategy<Value = Velocities> {
    (unit_vector(), unit_vector(), unit_vector(), unit_vector(), 0.0..1.0f64, 0.0..1.0f64).prop_map(
        move |(a, b, c, e, s, t)| Velocities {
            velocity_i: a * (s * length),
            velocity_j: a * (s * length) + b * (strain * length),
            angular_velocity_i: c * (t * turn),
            angular_velocity_j: c * (t * turn) + e * strain,
        },
    )
}

/// Relative error `|a - b| / scale`.
pub fn deviation(a: &Vec3, b: &Vec3, scale: f64) -> f64 {
    (a - b).norm() / scale
}
