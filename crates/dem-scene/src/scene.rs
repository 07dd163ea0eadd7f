//! The general scene as read from a scene file (`Scene((…))`): particle kinds, boundaries, walls, gravity,
//! the laws, the run length and what is written and measured. Every value is checked by
//! [`GeneralScene::validate`] before anything is built.

use crate::placement::Placement;
use crate::wall_spec::WallSpec;
use dem_bond::BondStrength;
use dem_core::{ContactMaterial, Vec3};
use dem_integrate::TimeStep;
use dem_shear::budget::default_max_hours;
use dem_shear::{BondLawChoice, ContactLawChoice, RodGeometry, RodModel, SceneError};
use serde::{Deserialize, Serialize};

/// One kind of particle: a rod of `n` spheres (`n = 1`: a sphere), rigid or flexible, and where its
/// copies go.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticleKind {
    /// Shape and density.
    pub rod: RodGeometry,
    /// Rigid clumps, or spheres joined by bonds of this material.
    pub model: RodModel,
    /// Where the copies are placed.
    pub placement: Placement,
    /// Initial velocity of every copy, m/s.
    #[serde(default = "zero")]
    pub velocity: Vec3,
    /// If set, the bonds of flexible copies break when their stresses exceed these strengths, Pa.
    #[serde(default)]
    pub bond_strength: Option<BondStrength>,
}

fn zero() -> Vec3 {
    Vec3::zeros()
}

/// The space the particles live in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum Boundaries {
    /// Unbounded (walls confine the particles).
    #[default]
    Open,
    /// Periodic on every axis, a box `[0, L_x) x [0, L_y) x [0, L_z)`, m.
    Periodic(f64, f64, f64),
    /// Periodic on every axis with Lees–Edwards images: the box `[0, L)` shears at `shear_rate` (flow along
    /// x, gradient along y, the images above and below sliding at `shear_rate L_y`); every rod starts with
    /// the mean flow at its centre, `u_x = shear_rate (y - L_y/2)`, added to its kind's velocity.
    LeesEdwards {
        /// `(L_x, L_y, L_z)`, m.
        lengths: Vec3,
        /// `gamma_dot`, 1/s.
        shear_rate: f64,
    },
}

/// What is measured and reported in `summary.txt` (and `measurements.csv` over time).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Measurement {
    /// Solid fraction of the spheres whose centres lie in the box `[min, max]` (sphere volumes over the box
    /// volume; take the box inside the bed, a few diameters from walls and free surface).
    PackingFraction {
        /// Lower corner, m.
        min: Vec3,
        /// Upper corner, m.
        max: Vec3,
    },
    /// Dynamic angle of repose of a bed in a drum turning about `axis`: the angle between the bed's free
    /// surface (the long principal axis of its cross-section) and the plane normal to gravity, averaged over
    /// the samples from `from_time` on, degrees.
    AngleOfRepose {
        /// The drum's axis.
        axis: Vec3,
        /// Start of the average, s.
        from_time: f64,
    },
}

/// A general scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneralScene {
    /// The particle kinds (a mixture when more than one).
    pub particles: Vec<ParticleKind>,
    /// Contact material between particles (and walls without their own).
    pub contact: ContactMaterial,
    /// The contact law (default: Hertz, viscous damping, Mindlin when `friction > 0`).
    #[serde(default)]
    pub contact_law: Option<ContactLawChoice>,
    /// The bond law of flexible kinds.
    #[serde(default)]
    pub bond_law: BondLawChoice,
    /// Open or periodic space.
    #[serde(default)]
    pub boundaries: Boundaries,
    /// Walls.
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    /// Gravity, m/s².
    #[serde(default = "zero")]
    pub gravity: Vec3,
    /// Seed of the random placements (ChaCha8).
    #[serde(default)]
    pub seed: u64,
    /// Time step.
    #[serde(default)]
    pub time_step: TimeStep,
    /// Allow a time step above the stable limit (stability studies only).
    #[serde(default)]
    pub allow_unstable_time_step: bool,
    /// The largest impact speed the time-step advisor designs for, m/s (default: from gravity over the
    /// scene's height, the initial velocities and the walls' speeds).
    #[serde(default)]
    pub impact_speed: Option<f64>,
    /// Simulated time, s.
    pub duration: f64,
    /// Time between samples (energy, wall forces, measurements), s.
    pub sample_interval: f64,
    /// Stop early once the kinetic energy has stayed below this fraction of the largest kinetic energy seen
    /// for 10 samples (the packing has come to rest).
    #[serde(default)]
    pub stop_when_at_rest: Option<f64>,
    /// What is measured.
    #[serde(default)]
    pub measurements: Vec<Measurement>,
    /// A run estimated to take longer than this on 2 cores is refused, h.
    #[serde(default = "default_max_hours")]
    pub max_estimated_hours: f64,
}

impl GeneralScene {
    /// The scene with its material's friction and damping set from its `contact_law` (if any).
    pub fn normalized(self) -> Self {
        // A wall's own material keeps its own friction and damping ratio.
        Self { contact: dem_shear::law_choice::normalized(self.contact_law.as_ref(), &self.contact), ..self }
    }

    /// The contact law the scene runs.
    pub fn contact_law(&self) -> ContactLawChoice {
        dem_shear::law_choice::resolved(self.contact_law.as_ref(), &self.contact)
    }

    /// Checks every value of the scene.
    pub fn validate(&self) -> Result<(), SceneError> {
        let invalid = |field, value, allowed: &str| SceneError::Invalid { field, value, allowed: allowed.into() };
        if self.particles.is_empty() {
            return Err(invalid("particles", 0.0, "at least one particle kind"));
        }
        for kind in &self.particles {
            kind.rod.validate()?;
            if let RodModel::Flexible(bond) = &kind.model {
                bond.validate().map_err(|source| SceneError::Material { section: "model", source })?;
            }
            dem_shear::rod_model::check_bond_strength(kind.bond_strength.as_ref(), &kind.model)?;
            kind.placement.validate()?;
            if !kind.velocity.iter().all(|v| v.is_finite()) {
                return Err(invalid("particles.velocity", f64::NAN, "a finite vector, m/s"));
            }
        }
        dem_shear::law_choice::check_contact_law(self.contact_law.as_ref(), &self.contact)?;
        if let Boundaries::Periodic(x, y, z) = self.boundaries {
            for (field, l) in [("boundaries.x", x), ("boundaries.y", y), ("boundaries.z", z)] {
                SceneError::positive(field, l)?;
            }
        }
        if let Boundaries::LeesEdwards { lengths, shear_rate } = self.boundaries {
            let fields = ["boundaries.lengths.x", "boundaries.lengths.y", "boundaries.lengths.z"];
            for (field, l) in fields.into_iter().zip(lengths.iter()) {
                SceneError::positive(field, *l)?;
            }
            SceneError::positive("boundaries.shear_rate", shear_rate)?;
            if !self.walls.is_empty() {
                let allowed = "none with `LeesEdwards` boundaries: the images slide past a wall (use `Open`)";
                return Err(invalid("walls", self.walls.len() as f64, allowed));
            }
        }
        for wall in &self.walls {
            wall.validate()?;
        }
        if !self.gravity.iter().all(|g| g.is_finite()) {
            return Err(invalid("gravity", f64::NAN, "a finite vector, m/s²"));
        }
        if let Some(v) = self.impact_speed {
            SceneError::positive("impact_speed", v)?;
        }
        SceneError::positive("duration", self.duration)?;
        SceneError::positive("sample_interval", self.sample_interval)?;
        if self.sample_interval > self.duration {
            return Err(invalid("sample_interval", self.sample_interval, "at most `duration`"));
        }
        if let Some(fraction) = self.stop_when_at_rest
            && !(fraction > 0.0 && fraction < 1.0)
        {
            return Err(invalid("stop_when_at_rest", fraction, "in (0, 1)"));
        }
        for m in &self.measurements {
            match m {
                Measurement::PackingFraction { min, max } => {
                    if !(min.iter().chain(max.iter()).all(|v| v.is_finite()) && (max - min).iter().all(|d| *d > 0.0)) {
                        return Err(invalid("measurements.min", min.x, "a box with max > min on every axis"));
                    }
                }
                Measurement::AngleOfRepose { axis, from_time } => {
                    if !(axis.iter().all(|v| v.is_finite()) && axis.norm() > 0.0) {
                        return Err(invalid("measurements.axis", axis.norm(), "a non-zero finite vector"));
                    }
                    if !(from_time.is_finite() && *from_time >= 0.0 && *from_time < self.duration) {
                        return Err(invalid("measurements.from_time", *from_time, "in [0, duration)"));
                    }
                    if self.gravity.norm() == 0.0 {
                        return Err(invalid("gravity", 0.0, "non-zero for an angle of repose"));
                    }
                }
            }
        }
        SceneError::positive("max_estimated_hours", self.max_estimated_hours)
    }
}
