//! The general scene as read from a scene file (`Scene((…))`): particle kinds, boundaries, walls, gravity,
//! the laws, the run length and what is written and measured. Every value is checked by
//! [`GeneralScene::validate`] before anything is built.

use crate::budget::default_max_hours;
use crate::placement::Placement;
use crate::wall_spec::WallSpec;
use crate::{BondLawChoice, ContactLawChoice, RodGeometry, RodModel, SceneError, TangentialChoice};
use dem_bond::BondStrength;
use dem_core::{ContactMaterial, Vec3};
use dem_integrate::TimeStep;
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

impl ParticleKind {
    /// Checks the kind's values (fields named inside the kind: `placement.count`).
    pub fn validate(&self) -> Result<(), SceneError> {
        self.rod.validate()?;
        if let RodModel::Flexible(bond) = &self.model {
            bond.validate().map_err(|source| SceneError::Material { section: "model", source })?;
        }
        crate::rod_model::check_bond_strength(self.bond_strength.as_ref(), &self.model)?;
        self.placement.validate()?;
        if !self.velocity.iter().all(|v| v.is_finite()) {
            let allowed = "a finite vector, m/s".into();
            return Err(SceneError::Invalid { field: "velocity", value: f64::NAN, allowed });
        }
        Ok(())
    }
}

fn zero() -> Vec3 {
    Vec3::zeros()
}

/// The space the particles live in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// Chosen per axis: `Axes(x: Periodic(0.02), y: Open, z: Periodic(0.01))` (a chute's bed periodic along
    /// the flow and across it, open above its base), or `y: LeesEdwards(length: …, shear_rate: …)` with a
    /// periodic x (a sheared layer, open in z between walls). Walls must be ones the periodic images leave
    /// unchanged (see [`crate::wall_spec::WallSpec::check_periodic`]).
    Axes {
        /// Along x.
        x: AxisBoundary,
        /// Along y (the only axis that may carry Lees–Edwards images).
        y: AxisBoundary,
        /// Along z.
        z: AxisBoundary,
    },
}

/// One axis of [`Boundaries::Axes`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum AxisBoundary {
    /// Unbounded along this axis (walls may confine it).
    Open,
    /// Periodic, `[0, L)`, m.
    Periodic(f64),
    /// Periodic `[0, L)` with images sliding along x at `shear_rate L` (y only; x must be periodic); rods
    /// start with the mean flow `u_x = shear_rate (y - L/2)`.
    LeesEdwards {
        /// `L_y`, m.
        length: f64,
        /// `gamma_dot`, 1/s.
        shear_rate: f64,
    },
}

impl AxisBoundary {
    fn length(&self) -> Option<f64> {
        match *self {
            AxisBoundary::Open => None,
            AxisBoundary::Periodic(length) | AxisBoundary::LeesEdwards { length, .. } => Some(length),
        }
    }
}

impl Boundaries {
    /// The edge of each periodic axis (`None` where open), m.
    pub fn periodic_lengths(&self) -> [Option<f64>; 3] {
        match *self {
            Boundaries::Open => [None; 3],
            Boundaries::Periodic(x, y, z) => [Some(x), Some(y), Some(z)],
            Boundaries::LeesEdwards { lengths, .. } => [Some(lengths.x), Some(lengths.y), Some(lengths.z)],
            Boundaries::Axes { x, y, z } => [x.length(), y.length(), z.length()],
        }
    }

    /// The shear rate and the height `L_y` when the y-images slide (Lees–Edwards), 1/s and m.
    pub fn shear(&self) -> Option<(f64, f64)> {
        match *self {
            Boundaries::LeesEdwards { lengths, shear_rate } => Some((shear_rate, lengths.y)),
            Boundaries::Axes { y: AxisBoundary::LeesEdwards { length, shear_rate }, .. } => Some((shear_rate, length)),
            _ => None,
        }
    }

    /// The mean flow at `position`, `u_x = gamma_dot (y - L_y/2)` where the images slide (zero otherwise),
    /// m/s.
    pub fn mean_flow(&self, position: &Vec3) -> Vec3 {
        self.shear().map_or(Vec3::zeros(), |(rate, height)| Vec3::x() * rate * (position.y - 0.5 * height))
    }

    fn validate(&self) -> Result<(), SceneError> {
        match *self {
            Boundaries::Open => {}
            Boundaries::Periodic(x, y, z) => {
                for (field, l) in [("boundaries.x", x), ("boundaries.y", y), ("boundaries.z", z)] {
                    SceneError::positive(field, l)?;
                }
            }
            Boundaries::LeesEdwards { lengths, shear_rate } => {
                let fields = ["boundaries.lengths.x", "boundaries.lengths.y", "boundaries.lengths.z"];
                for (field, l) in fields.into_iter().zip(lengths.iter()) {
                    SceneError::positive(field, *l)?;
                }
                SceneError::positive("boundaries.shear_rate", shear_rate)?;
            }
            Boundaries::Axes { x, y, z } => {
                for (field, axis) in [("boundaries.x", x), ("boundaries.y", y), ("boundaries.z", z)] {
                    match axis {
                        AxisBoundary::Open => {}
                        AxisBoundary::Periodic(length) => SceneError::positive(field, length)?,
                        AxisBoundary::LeesEdwards { length, shear_rate } => {
                            if field != "boundaries.y" {
                                let message = "must be `Open` or `Periodic(L)`: Lees–Edwards images slide across y \
                                               only (flow along x, gradient along y)";
                                return Err(SceneError::Conflict { field, message: message.into() });
                            }
                            SceneError::positive("boundaries.y.length", length)?;
                            SceneError::positive("boundaries.y.shear_rate", shear_rate)?;
                            if x.length().is_none() {
                                let message = "must be `Periodic(L_x)` when y carries Lees–Edwards images: they \
                                               slide along x";
                                return Err(SceneError::Conflict { field: "boundaries.x", message: message.into() });
                            }
                        }
                    }
                }
            }
        }
        Ok(())
    }
}

/// What is measured and reported in `summary.txt` (and `measurements.csv` over time).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// The stress of the particles in a box periodic on every axis, per rod (kinetic
    /// `(1/V) sum m v' (x) v'` with `v'` a rod's velocity apart from the mean shear flow, collisional
    /// `(1/V) sum r_pq (x) F_pq` over the contacts between rods, compressive positive; `V` the box), block
    /// averaged over the samples from `from_time` on, with errors: the pressure `tr P / 3`, the shear stress
    /// `-P_xy` and the normal stresses `P_xx, P_yy, P_zz`, each with its kinetic and collisional parts.
    Stress {
        /// Start of the average, s.
        from_time: f64,
    },
}

impl Measurement {
    /// The names of what the measurement reports, one per column of `measurements.csv`.
    pub fn columns(&self) -> &'static [&'static str] {
        match self {
            Measurement::PackingFraction { .. } => &["packing fraction"],
            Measurement::AngleOfRepose { .. } => &["dynamic angle of repose (degrees)"],
            Measurement::Stress { .. } => &crate::measure::STRESS_COLUMNS,
        }
    }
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
    /// Runs of the scene from independent seeds ([`crate::replicas::replica_seed`]), each reported and the
    /// measurements as an ensemble (default 1: the scene alone).
    #[serde(default = "crate::replicas::one_replica")]
    pub replicas: usize,
}

impl GeneralScene {
    /// Replica `r` of the scene: its seed [`crate::replicas::replica_seed`]`(seed, r)`, one replica.
    pub fn replica(&self, r: usize) -> Self {
        Self { seed: crate::replicas::replica_seed(self.seed, r), replicas: 1, ..self.clone() }
    }

    /// The scene with its material's friction and damping set from its `contact_law` (if any).
    pub fn normalized(self) -> Self {
        // A wall's own material keeps its own friction and damping ratio.
        Self { contact: crate::law_choice::normalized(self.contact_law.as_ref(), &self.contact), ..self }
    }

    /// The contact law the scene runs.
    pub fn contact_law(&self) -> ContactLawChoice {
        crate::law_choice::resolved(self.contact_law.as_ref(), &self.contact)
    }

    /// Checks every value of the scene.
    pub fn validate(&self) -> Result<(), SceneError> {
        let invalid = |field, value, allowed: &str| SceneError::Invalid { field, value, allowed: allowed.into() };
        if self.particles.is_empty() {
            return Err(invalid("particles", 0.0, "at least one particle kind"));
        }
        for (index, kind) in self.particles.iter().enumerate() {
            kind.validate().map_err(|e| e.in_item("particles", index))?;
        }
        crate::law_choice::check_contact_law(self.contact_law.as_ref(), &self.contact)?;
        self.boundaries.validate()?;
        let periodic = self.boundaries.periodic_lengths();
        let frictionless = self.contact_law().tangential == TangentialChoice::None;
        for (index, wall) in self.walls.iter().enumerate() {
            wall.validate().and_then(|()| wall.check_periodic(&periodic)).map_err(|e| e.in_item("walls", index))?;
            // One law runs for every pair (monomorphised): without a tangential part no wall can have friction.
            if frictionless && wall.material.is_some_and(|m| m.friction > 0.0) {
                let message = "is more than 0, but the scene's contact law has no tangential part (`tangential: \
                               None`, or the short form with `contact.friction: 0`), so no contact has friction: \
                               give the scene a tangential law (`contact_law: (…, tangential: Mindlin(mu))`) or \
                               the wall friction 0"
                    .into();
                return Err(SceneError::Conflict { field: "material.friction", message }.in_item("walls", index));
            }
        }
        if !self.gravity.iter().all(|g| g.is_finite()) {
            return Err(invalid("gravity", f64::NAN, "a finite vector, m/s²"));
        }
        if let Some(v) = self.impact_speed {
            SceneError::positive("impact_speed", v)?;
        }
        SceneError::positive("duration", self.duration)?;
        if !(1..=crate::replicas::MAX_REPLICAS).contains(&self.replicas) {
            let allowed = format!("from 1 (the scene alone) to {}", crate::replicas::MAX_REPLICAS);
            return Err(invalid("replicas", self.replicas as f64, &allowed));
        }
        SceneError::positive("sample_interval", self.sample_interval)?;
        if self.sample_interval > self.duration {
            return Err(invalid("sample_interval", self.sample_interval, "at most `duration`"));
        }
        if let Some(fraction) = self.stop_when_at_rest
            && !(fraction > 0.0 && fraction < 1.0)
        {
            return Err(invalid("stop_when_at_rest", fraction, "in (0, 1)"));
        }
        for (index, m) in self.measurements.iter().enumerate() {
            if matches!(m, Measurement::AngleOfRepose { .. }) && self.gravity.norm() == 0.0 {
                return Err(invalid("gravity", 0.0, "non-zero for an angle of repose"));
            }
            self.check_measurement(m).map_err(|e| e.in_item("measurements", index))?;
        }
        SceneError::positive("max_estimated_hours", self.max_estimated_hours)
    }

    /// Checks one measurement (fields named inside it).
    fn check_measurement(&self, measurement: &Measurement) -> Result<(), SceneError> {
        let invalid = |field, value, allowed: &str| SceneError::Invalid { field, value, allowed: allowed.into() };
        match measurement {
            Measurement::PackingFraction { min, max } => {
                if !(min.iter().chain(max.iter()).all(|v| v.is_finite()) && (max - min).iter().all(|d| *d > 0.0)) {
                    return Err(invalid("min", min.x, "a box with max > min on every axis"));
                }
            }
            Measurement::AngleOfRepose { axis, from_time } => {
                if !(axis.iter().all(|v| v.is_finite()) && axis.norm() > 0.0) {
                    return Err(invalid("axis", axis.norm(), "a non-zero finite vector"));
                }
                self.check_from_time(*from_time)?;
            }
            Measurement::Stress { from_time } => {
                self.check_from_time(*from_time)?;
                let open: Vec<&str> = ["x", "y", "z"]
                    .into_iter()
                    .zip(self.boundaries.periodic_lengths())
                    .filter_map(|(axis, l)| l.is_none().then_some(axis))
                    .collect();
                if !open.is_empty() {
                    let message = format!(
                        "a `Stress` measurement is averaged over the box, so it needs boundaries periodic on \
                         every axis (`Periodic`, `LeesEdwards`, or `Axes` of periodic axes), but {} open",
                        if open.len() == 1 { format!("{} is", open[0]) } else { format!("{} are", open.join(", ")) }
                    );
                    return Err(SceneError::Conflict { field: "Stress", message });
                }
            }
        }
        Ok(())
    }

    fn check_from_time(&self, from_time: f64) -> Result<(), SceneError> {
        if from_time.is_finite() && from_time >= 0.0 && from_time < self.duration {
            Ok(())
        } else {
            let allowed = "in [0, duration)".into();
            Err(SceneError::Invalid { field: "from_time", value: from_time, allowed })
        }
    }
}
