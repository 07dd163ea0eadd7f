//! The shear cell as a scene file describes it (`ShearFlow((…))`): rods, model, laws, solid fraction, box,
//! shear rate and averaging; its checks, its contact damping calibration (`calibrate_cor`) and the kinetic
//! theory it can be compared with. Why a cell could not be built or run ([`ShearCellError`]).

use crate::budget::{BudgetError, default_max_hours};
use crate::cell_placement::ATTEMPTS_PER_ROD;
use crate::collision::{CollisionScene, calibrate_contact_damping};
use crate::law_choice::{ContactLawChoice, DampingChoice, check_contact_law};
use crate::rod_model::{BondLawChoice, RodModel};
use crate::rods::RodGeometry;
use crate::scene_error::SceneError;
use dem_bond::{BondLaw, BondStrength};
use dem_contact::ContactLaw;
use dem_core::{ContactMaterial, Vec3};
use dem_geometry::GeometryError;
use dem_integrate::{CheckpointError, StepError, TimeStep, TimeStepError};
use dem_shear::kinetic_theory::{SimpleShearTheory, lun_simple_shear};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why the caller could not save a checkpoint (its own error, passed through).
pub type SaveError = Box<dyn std::error::Error + Send + Sync>;

/// Edges of the cell.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum BoxEdges {
    /// `(L_x, L_y, L_z)` in rod lengths `n d_s`.
    RodLengths(f64, f64, f64),
    /// `(L_x, L_y, L_z)` in metres.
    Metres(f64, f64, f64),
}

fn default_blocks() -> usize {
    10
}

/// A shear cell, as read from a scene file. Reference values (docs/physics.md §8): solid fraction 0.1,
/// `gamma_dot = 100 1/s`, edges of at least 4 rod lengths (about 450 rods in a 24 mm cube).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShearCellScene {
    /// The rods' shape and density.
    pub rod: RodGeometry,
    /// Rigid or flexible rods.
    pub model: RodModel,
    /// The bond law of flexible rods.
    #[serde(default)]
    pub bond_law: BondLawChoice,
    /// Contact material (`damping_ratio` is `beta_c`).
    pub contact: ContactMaterial,
    /// The contact law composed of its sub-models (default: Hertz, viscous, Mindlin when `friction > 0`).
    #[serde(default)]
    pub contact_law: Option<ContactLawChoice>,
    /// If set, `beta_c` is calibrated so that two of these rods, rigid, colliding head-on at
    /// [`ShearCellScene::impact_speed`]`/2` part with this COR (for rods of one sphere: the spheres' COR);
    /// it replaces `contact.damping_ratio`.
    #[serde(default)]
    pub calibrate_cor: Option<f64>,
    /// If set, a flexible rod's bonds break when their stresses exceed these strengths, Pa.
    #[serde(default)]
    pub bond_strength: Option<BondStrength>,
    /// Solid volume fraction `phi` (0.1 in the paper).
    pub solid_fraction: f64,
    /// Edges of the cell.
    pub box_edges: BoxEdges,
    /// Shear rate `gamma_dot`, 1/s.
    pub shear_rate: f64,
    /// Seed of the placement (ChaCha8).
    pub seed: u64,
    /// Time step.
    #[serde(default)]
    pub time_step: TimeStep,
    /// Allow a time step above the stable limit (stability studies only).
    #[serde(default)]
    pub allow_unstable_time_step: bool,
    /// Strain `gamma_dot t` at which the run stops.
    pub total_strain: f64,
    /// Strain from which samples enter the steady-state averages.
    pub averaging_start_strain: f64,
    /// Strain between stress samples.
    pub sample_interval_strain: f64,
    /// The fewest blocks the blocking analysis of the error bars may end on (its coarsest level; the error
    /// itself comes from the plateau the data show, [`dem_shear::statistics`]).
    #[serde(default = "default_blocks")]
    pub averaging_blocks: usize,
    /// A run estimated to take longer than this on 2 cores is refused, h.
    #[serde(default = "default_max_hours")]
    pub max_estimated_hours: f64,
    /// Runs of the scene from independent seeds ([`crate::replicas::replica_seed`]), reported each and as an
    /// ensemble (default 1: the scene alone).
    #[serde(default = "crate::replicas::one_replica")]
    pub replicas: usize,
}

/// Why a shear cell could not be built or run.
#[derive(Debug, Error)]
pub enum ShearCellError {
    /// A scene value is out of range.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// Random sequential addition found no free place.
    #[error(
        "placed only {placed} of {wanted} rods without overlap after {ATTEMPTS_PER_ROD} attempts for the next; \
         lower `solid_fraction` or enlarge `box_edges`"
    )]
    Placement {
        /// Rods placed.
        placed: usize,
        /// Rods wanted.
        wanted: usize,
    },
    /// The box cannot be made.
    #[error("box_edges: {0}")]
    Geometry(#[from] GeometryError),
    /// The time step cannot be used.
    #[error(transparent)]
    TimeStep(#[from] TimeStepError),
    /// The run blew up.
    #[error(transparent)]
    Step(#[from] StepError),
    /// The cell cannot be decomposed over the ranks it was started on.
    #[error(transparent)]
    Domain(#[from] dem_integrate::domain::DomainError),
    /// A checkpoint cannot be resumed.
    #[error(transparent)]
    Checkpoint(#[from] CheckpointError),
    /// The caller could not save a checkpoint.
    #[error("cannot save a checkpoint: {0}")]
    Save(#[source] SaveError),
    /// The run cannot fit or would not finish.
    #[error(transparent)]
    Budget(#[from] BudgetError),
    /// The contact damping calibration (`calibrate_cor`) failed.
    #[error("calibrate_cor: {0}")]
    Calibration(String),
    /// A result came out as NaN or infinite (never reported as a number).
    #[error(
        "the run gave a non-finite {0}: it has blown up (its stresses overflowed); lower the time step (`Auto` \
         is stable). Nothing is reported as a result"
    )]
    NonFinite(&'static str),
    /// A sample came out non-finite: the run blew up without a non-finite sphere state (a driven cell has
    /// no energy bound to trip).
    #[error(
        "the run has blown up by step {step} (strain {strain:.4}): the sampled {what} is not finite; lower the \
         time step (`Auto` is stable)"
    )]
    BlownUp {
        /// The step of the sample.
        step: u64,
        /// Its strain.
        strain: f64,
        /// What was not finite.
        what: &'static str,
    },
}

impl ShearCellError {
    /// The scene field the error is about, where there is one (`contact.poisson_ratio`).
    pub fn field(&self) -> Option<String> {
        match self {
            ShearCellError::Scene(scene) => Some(scene.field()),
            ShearCellError::Placement { .. } => Some("solid_fraction".into()),
            ShearCellError::Geometry(_) | ShearCellError::Budget(BudgetError::Memory { .. }) => {
                Some("box_edges".into())
            }
            ShearCellError::TimeStep(_) => Some("time_step".into()),
            ShearCellError::Budget(BudgetError::Time { .. }) => Some("max_estimated_hours".into()),
            ShearCellError::Calibration(_) => Some("calibrate_cor".into()),
            ShearCellError::Domain(_) => Some("box_edges".into()),
            ShearCellError::Step(_)
            | ShearCellError::Checkpoint(_)
            | ShearCellError::Save(_)
            | ShearCellError::NonFinite(_)
            | ShearCellError::BlownUp { .. } => None,
        }
    }
}

impl ShearCellScene {
    /// Cell edges, m.
    pub fn box_lengths(&self) -> Vec3 {
        match self.box_edges {
            BoxEdges::RodLengths(x, y, z) => Vec3::new(x, y, z) * self.rod.length(),
            BoxEdges::Metres(x, y, z) => Vec3::new(x, y, z),
        }
    }

    /// Rods that give the solid fraction, `round(phi V / V_p)`.
    pub fn rod_count(&self) -> usize {
        self.rods_wanted() as usize
    }

    /// `round(phi V / V_p)` as a float, so that a box too large to build is seen before it overflows.
    pub fn rods_wanted(&self) -> f64 {
        let lengths = self.box_lengths();
        (self.solid_fraction * lengths.x * lengths.y * lengths.z / self.rod.volume()).round()
    }

    /// The scene with its material's friction and damping set from its `contact_law` (if any).
    pub fn normalized(self) -> Self {
        Self { contact: crate::law_choice::normalized(self.contact_law.as_ref(), &self.contact), ..self }
    }

    /// The contact law the scene runs.
    pub fn contact_law(&self) -> ContactLawChoice {
        crate::law_choice::resolved(self.contact_law.as_ref(), &self.contact)
    }

    /// The rigid collision `calibrate_cor` is calibrated on (none without it): the two-rod collision of the
    /// scene's rods made rigid (crossed: A along y, B along z, centres on x — head-on for spheres, `n = 1`),
    /// at `impact_speed() / 2` from a gap of a tenth of a sphere.
    pub fn calibration_collision(&self) -> Option<CollisionScene> {
        self.calibrate_cor.map(|_| CollisionScene {
            rod: self.rod,
            model: RodModel::Rigid,
            bond_law: self.bond_law,
            contact: self.contact,
            contact_law: self.contact_law,
            calibrate_rigid_cor: None,
            bond_strength: None,
            impact_speed: 0.5 * self.impact_speed(),
            gap: 0.1 * self.rod.sphere_diameter,
            time_step: TimeStep::Auto,
            allow_unstable_time_step: false,
            separation_distance: 0.1 * self.rod.sphere_diameter,
            max_time: 1.0,
            sample_interval: 1.0,
            max_estimated_hours: self.max_estimated_hours,
        })
    }

    /// The scene with `contact.damping_ratio` calibrated to `calibrate_cor` (and `calibrate_cor` cleared);
    /// the scene itself without one.
    pub fn calibrated<C: ContactLaw, B: BondLaw + Clone>(
        &self,
        make_contact: &impl Fn(&ContactMaterial) -> C,
        bond_law: &B,
    ) -> Result<Self, ShearCellError> {
        let speed = self.impact_speed();
        crate::impact_range::check_impact_speed(&make_contact(&self.contact), &self.rod, speed).map_err(|fastest| {
            let fastest_rate = fastest / (2.0 * self.rod.length());
            SceneError::Invalid {
                field: "shear_rate",
                value: self.shear_rate,
                allowed: format!(
                    "below {fastest_rate:.3e} 1/s: faster, rods meeting at the expected 2 gamma_dot n d_s = \
                     {speed:.3e} m/s press their spheres together by the effective radius d_s/4, outside any \
                     contact law's range (they would pass through each other)"
                ),
            }
        })?;
        let (Some(collision), Some(target)) = (self.calibration_collision(), self.calibrate_cor) else {
            return Ok(self.clone());
        };
        let beta = calibrate_contact_damping(&collision, target, make_contact, bond_law)
            .map_err(|e| ShearCellError::Calibration(e.to_string()))?
            .damping_ratio;
        let contact = ContactMaterial { damping_ratio: beta, ..self.contact };
        let contact_law = self.contact_law.map(|l| ContactLawChoice { damping: DampingChoice::Viscous(beta), ..l });
        Ok(Self { contact, contact_law, calibrate_cor: None, ..self.clone() })
    }

    /// The kinetic theory's prediction for this cell (Lun et al. 1984, [`dem_shear::kinetic_theory`]) when it
    /// applies: rods of one sphere, no tangential force, and a restitution the scene states
    /// (`calibrate_cor`, or a `Restitution(e)` damping); `None` otherwise.
    pub fn kinetic_theory(&self) -> Option<SimpleShearTheory> {
        let law = self.contact_law();
        let restitution = match (self.calibrate_cor, law.damping) {
            (Some(e), _) | (None, DampingChoice::Restitution(e)) => e,
            _ => return None,
        };
        let smooth = self.rod.spheres == 1 && matches!(law.tangential, crate::law_choice::TangentialChoice::None);
        if smooth { lun_simple_shear(self.solid_fraction, restitution) } else { None }
    }

    /// Replica `r` of the scene: its seed [`crate::replicas::replica_seed`]`(seed, r)`, one replica.
    pub fn replica(&self, r: usize) -> Self {
        Self { seed: crate::replicas::replica_seed(self.seed, r), replicas: 1, ..self.clone() }
    }

    /// Steps to the total strain at the time step `dt`.
    pub fn steps(&self, dt: f64) -> f64 {
        (self.total_strain / (self.shear_rate * dt)).ceil()
    }

    /// The expected largest impact speed for the time-step advisor, `2 gamma_dot n d_s`, m/s: rods meet
    /// with the mean-flow difference across a rod length plus fluctuations of the same size.
    pub fn impact_speed(&self) -> f64 {
        2.0 * self.shear_rate * self.rod.length()
    }

    /// Checks every value of the scene.
    pub fn validate(&self) -> Result<(), ShearCellError> {
        let invalid = |field, value, allowed: &str| SceneError::Invalid { field, value, allowed: allowed.into() };
        let positive = SceneError::positive;
        self.rod.validate()?;
        check_contact_law(self.contact_law.as_ref(), &self.contact)?;
        crate::law_choice::check_calibration("calibrate_cor", self.calibrate_cor, self.contact_law.as_ref())?;
        crate::rod_model::check_bond_strength(self.bond_strength.as_ref(), &self.model)?;
        if let RodModel::Flexible(bond) = &self.model {
            bond.validate().map_err(|source| SceneError::Material { section: "model", source })?;
        }
        let phi = self.solid_fraction;
        if !(phi > 0.0 && phi <= 0.3) {
            return Err(invalid("solid_fraction", phi, "in (0, 0.3] (random sequential addition of rods)").into());
        }
        // Touching rods have centres at most n d_s apart: with edges of at least 2 n d_s the minimum-image
        // vector between their centres is the right one.
        let minimum = 2.0 * self.rod.length();
        for (field, edge) in ["box_edges.x", "box_edges.y", "box_edges.z"].into_iter().zip(self.box_lengths().iter()) {
            if !(edge.is_finite() && *edge >= minimum) {
                let allowed = format!("at least 2 rod lengths ({minimum:e} m); docs/physics.md §8 asks for 4");
                return Err(invalid(field, *edge, &allowed).into());
            }
        }
        if self.rods_wanted() < 1.0 {
            return Err(invalid("solid_fraction", phi, "large enough for at least one rod in the box").into());
        }
        // Spheres are indexed by 32-bit integers (bond and contact pairs).
        let spheres = self.rods_wanted() * self.rod.spheres as f64;
        if spheres > f64::from(u32::MAX) {
            let allowed = format!("small enough for at most {} spheres ({spheres:.3e} asked for)", u32::MAX);
            return Err(invalid("box_edges.x", self.box_lengths().x, &allowed).into());
        }
        positive("max_estimated_hours", self.max_estimated_hours)?;
        positive("shear_rate", self.shear_rate)?;
        positive("total_strain", self.total_strain)?;
        let start = self.averaging_start_strain;
        if !(start >= 0.0 && start < self.total_strain) {
            return Err(invalid("averaging_start_strain", start, "in [0, total_strain)").into());
        }
        positive("sample_interval_strain", self.sample_interval_strain)?;
        let blocks = self.averaging_blocks;
        if blocks < 2 {
            return Err(invalid("averaging_blocks", blocks as f64, "at least 2").into());
        }
        if !(1..=crate::replicas::MAX_REPLICAS).contains(&self.replicas) {
            let allowed = format!("from 1 (the scene alone) to {}", crate::replicas::MAX_REPLICAS);
            return Err(invalid("replicas", self.replicas as f64, &allowed).into());
        }
        let samples = ((self.total_strain - start) / self.sample_interval_strain).floor();
        if samples < blocks as f64 {
            let allowed = "small enough for at least `averaging_blocks` samples after `averaging_start_strain`";
            return Err(invalid("sample_interval_strain", self.sample_interval_strain, allowed).into());
        }
        Ok(())
    }
}
