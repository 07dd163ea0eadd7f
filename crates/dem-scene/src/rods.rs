//! Rods: `n` equal spheres in a straight line, touching, as one body.

use crate::scene_error::SceneError;
use dem_core::{Bodies, BodyKind, Spheres, Vec3};
use serde::{Deserialize, Serialize};

/// The shape and material of a rod.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RodGeometry {
    /// Spheres per rod `n` (the aspect ratio).
    pub spheres: usize,
    /// Sphere diameter `d_s`, m.
    pub sphere_diameter: f64,
    /// Density `rho_p`, kg/m³.
    pub density: f64,
}

impl RodGeometry {
    /// Checks the shape: at least one sphere, a diameter and density `> 0` whose rod volume and mass are
    /// finite (a diameter of `1e300` is refused here, not later as a solid fraction that cannot be met).
    pub fn validate(&self) -> Result<(), SceneError> {
        SceneError::positive("rod.sphere_diameter", self.sphere_diameter)?;
        SceneError::positive("rod.density", self.density)?;
        if self.spheres == 0 {
            return Err(SceneError::Invalid { field: "rod.spheres", value: 0.0, allowed: "at least 1".into() });
        }
        if !(self.volume().is_finite() && self.volume() > 0.0) {
            let allowed = "small enough for a finite rod volume n pi d_s^3 / 6 (and > 0)".into();
            return Err(SceneError::Invalid { field: "rod.sphere_diameter", value: self.sphere_diameter, allowed });
        }
        // The mass and moment of inertia of one sphere, `m_s d_s^2 / 10`, must be normal numbers: a density of
        // 5e-324 gave a zero inertia and a singular clump inertia tensor, 1e300 an infinite mass.
        let sphere_mass = self.mass() / self.spheres as f64;
        let sphere_inertia = 0.1 * sphere_mass * self.sphere_diameter * self.sphere_diameter;
        for value in [self.mass(), sphere_mass, sphere_inertia] {
            if !(value.is_normal() && value > 0.0) {
                let allowed = "such that a sphere's mass and moment of inertia are normal positive numbers".into();
                return Err(SceneError::Invalid { field: "rod.density", value: self.density, allowed });
            }
        }
        Ok(())
    }

    /// Rod length `n d_s`, m.
    pub fn length(&self) -> f64 {
        self.spheres as f64 * self.sphere_diameter
    }

    /// Rod volume `n pi d_s^3 / 6`, m³.
    pub fn volume(&self) -> f64 {
        self.spheres as f64 * std::f64::consts::PI / 6.0 * self.sphere_diameter.powi(3)
    }

    /// Equivalent volume diameter `d_v = (6 V_p / pi)^(1/3) = n^(1/3) d_s`, m.
    pub fn volume_diameter(&self) -> f64 {
        (6.0 * self.volume() / std::f64::consts::PI).cbrt()
    }

    /// Rod mass `m_p`, kg.
    pub fn mass(&self) -> f64 {
        self.density * self.volume()
    }
}

/// Appends a rod centred at `centre` along unit `axis`, moving with `velocity`, and returns its body index.
pub fn push_rod(
    spheres: &mut Spheres,
    bodies: &mut Bodies,
    rod: &RodGeometry,
    kind: BodyKind,
    centre: Vec3,
    axis: Vec3,
    velocity: Vec3,
) -> u32 {
    let body = bodies.push(rod.spheres, kind);
    let radius = 0.5 * rod.sphere_diameter;
    let axis = axis.normalize();
    for k in 0..rod.spheres {
        let offset = (k as f64 - 0.5 * (rod.spheres as f64 - 1.0)) * rod.sphere_diameter;
        let index = spheres.push(centre + axis * offset, radius, rod.density, body);
        spheres.velocity[index] = velocity;
    }
    body
}
