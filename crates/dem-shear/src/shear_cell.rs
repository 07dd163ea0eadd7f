//! Simple shear flow of rods in a Lees–Edwards cell (paper Figs. 4–5): rods placed at random, without
//! overlaps, on the linear profile `u_x = gamma_dot (y - L_y/2)`, sheared at `gamma_dot` with the images
//! sliding (physics.md §5). Measured: the stress tensor per rod ([`crate::stress`]), its steady-state
//! averages with block-averaged error bars, normalised as `tau* = -P_xy / (rho_p d_v^2 gamma_dot^2)`, and
//! the work balance of physics.md §6.

use crate::budget::{BudgetError, Cost, RunPlan, default_max_hours};
use crate::collision::{BondLawChoice, CollisionScene, Observer, RodModel, calibrate_contact_damping};
use crate::kinetic_theory::{SimpleShearTheory, lun_simple_shear};
use crate::law_choice::{ContactLawChoice, DampingChoice, check_contact_law, contact_advice};
use crate::lees_edwards::LeesEdwards;
use crate::placement::{ATTEMPTS_PER_ROD, place_rods};
use crate::rods::{RodGeometry, push_rod};
use crate::scene_error::SceneError;
use crate::shear_averages::{ShearAverages, ShearSample, WorkBalance, averages, work_balance};
use crate::shear_checkpoint::{SaveCheckpoint, SaveError, ShearCheckpoint};
use crate::stress::{ShearFrame, rod_stress, sphere_virial};
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::{Bodies, BodyKind, ContactMaterial, Spheres, Vec3};
use dem_geometry::{GeometryError, ShearedBox, Space};
use dem_integrate::{
    Bonds, CheckpointError, Guard, Simulation, StepError, TimeStep, TimeStepAdvice, TimeStepError, World, rod_energy,
};
use serde::{Deserialize, Serialize};
use thiserror::Error;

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

/// A shear cell, as read from a scene file. Reference values (physics.md §8): solid fraction 0.1,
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
    /// Blocks of the block average (error bars).
    #[serde(default = "default_blocks")]
    pub averaging_blocks: usize,
    /// A run estimated to take longer than this on 2 cores is refused, h.
    #[serde(default = "default_max_hours")]
    pub max_estimated_hours: f64,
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
            ShearCellError::Step(_)
            | ShearCellError::Checkpoint(_)
            | ShearCellError::Save(_)
            | ShearCellError::NonFinite(_)
            | ShearCellError::BlownUp { .. } => None,
        }
    }
}

/// What a shear cell gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShearCellResult {
    /// Rods in the cell.
    pub rods: usize,
    /// Cell edges, m.
    pub box_lengths: Vec3,
    /// The stress unit `rho_p d_v^2 gamma_dot^2`, Pa.
    pub stress_scale: f64,
    /// The time step used, s.
    pub time_step: f64,
    /// The advisor's stable limit, s.
    pub stable_time_step: f64,
    /// The contact damping ratio `beta_c` used (calibrated, with `calibrate_cor`).
    #[serde(default)]
    pub contact_damping_ratio: f64,
    /// Steps taken.
    pub steps: u64,
    /// Samples from strain 0 to the end.
    pub samples: Vec<ShearSample>,
    /// Steady-state averages over the samples from `averaging_start_strain` on.
    pub averages: ShearAverages,
    /// The work balance over the same window.
    pub work_balance: WorkBalance,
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

    /// What the run will cost, checked against `memory_limit_bytes` before anything is allocated and
    /// against `max_estimated_hours` once the time step is known. Every check of [`run_shear_cell`] before
    /// its first step runs here (placement included), so `dem check` refuses what `dem run` would.
    pub fn plan<C: ContactLaw, B: BondLaw + Clone>(
        &self,
        make_contact: &impl Fn(&ContactMaterial) -> C,
        bond_law: &B,
        memory_limit_bytes: f64,
    ) -> Result<RunPlan, ShearCellError> {
        self.validate()?;
        let spheres = self.rods_wanted() * self.rod.spheres as f64;
        Cost::of(spheres, 0.0).check_memory(memory_limit_bytes)?;
        // The calibration is run (it is short: rigid bodies of a few spheres), so that the plan's time step
        // is the run's; its cost is budgeted as `CALIBRATION_RUNS` collisions.
        let scene = self.calibrated(make_contact, bond_law)?;
        let (simulation, advice) = shear_cell_simulation_advice(&scene, make_contact, bond_law)?;
        let dt = simulation.time_step();
        let mut cost = Cost::of(spheres, self.steps(dt));
        if let Some(collision) = self.calibration_collision() {
            let (rigid, advice) = crate::collision::collision_simulation(&collision, make_contact, bond_law)
                .map_err(|e| ShearCellError::Calibration(e.to_string()))?;
            let steps = collision.expected_steps(rigid.time_step(), &advice);
            let one = Cost::of(2.0 * self.rod.spheres as f64, steps);
            cost = (0..crate::collision::CALIBRATION_RUNS).fold(cost, |total, _| total.then(one));
        }
        Ok(RunPlan::new(cost, dt, &advice, simulation.world.bodies.len(), simulation.bonds.pairs.len()).with_laws(
            &self.contact_law(),
            &self.model,
            self.bond_law,
        ))
    }

    /// The scene with its material's friction and damping set from its `contact_law` (if any).
    pub fn normalized(self) -> Self {
        Self { contact: crate::law_choice::normalized(self.contact_law.as_ref(), &self.contact), ..self }
    }

    /// The contact law the scene runs.
    pub fn contact_law(&self) -> ContactLawChoice {
        crate::law_choice::resolved(self.contact_law.as_ref(), &self.contact)
    }

    /// The rigid head-on collision `calibrate_cor` is calibrated on (none without it): two of the scene's
    /// rods, end to end along x, approaching at `impact_speed() / 2` from a gap of a tenth of a sphere.
    pub fn calibration_collision(&self) -> Option<CollisionScene> {
        self.calibrate_cor.map(|_| CollisionScene {
            rod: self.rod,
            model: RodModel::Rigid,
            bond_law: self.bond_law,
            contact: self.contact,
            contact_law: self.contact_law,
            calibrate_rigid_cor: None,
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

    /// The kinetic theory's prediction for this cell (Lun et al. 1984, [`crate::kinetic_theory`]) when it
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
                let allowed = format!("at least 2 rod lengths ({minimum:e} m); physics.md §8 asks for 4");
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
        let samples = ((self.total_strain - start) / self.sample_interval_strain).floor();
        if samples < blocks as f64 {
            let allowed = "small enough for at least `averaging_blocks` samples after `averaging_start_strain`";
            return Err(invalid("sample_interval_strain", self.sample_interval_strain, allowed).into());
        }
        Ok(())
    }
}

/// The world of the scene: rods at random positions and orientations without overlaps (random sequential
/// addition, seeded ChaCha8), each moving with the mean flow at its centre, `u_x = gamma_dot (y - L_y/2)`,
/// in a sheared box whose velocity jump is already set.
pub fn build_shear_cell(scene: &ShearCellScene) -> Result<World<ShearedBox>, ShearCellError> {
    scene.validate()?;
    let lengths = scene.box_lengths();
    let mut space = ShearedBox::new(lengths)?;
    LeesEdwards { shear_rate: scene.shear_rate }.apply(&mut space, 0.0);
    let kind = match scene.model {
        RodModel::Rigid => BodyKind::Rigid,
        RodModel::Flexible(_) => BodyKind::Flexible,
    };
    let wanted = scene.rod_count();
    let placed = place_rods(&space, &scene.rod, wanted, scene.seed)
        .map_err(|placed| ShearCellError::Placement { placed, wanted })?;
    let n = scene.rod.spheres;
    let mut spheres = Spheres::with_capacity(wanted * n);
    let mut bodies = Bodies::default();
    let frame = ShearFrame::of_box(&space, scene.shear_rate);
    for (centre, axis) in &placed {
        push_rod(&mut spheres, &mut bodies, &scene.rod, kind, *centre, *axis, frame.mean_flow(centre));
    }
    for k in 0..spheres.len() {
        // A sphere of a rod straddling a face re-enters in the next image, with its velocity jump.
        space.wrap(&mut spheres.position[k], &mut spheres.velocity[k]);
    }
    Ok(World::new(spheres, bodies, space))
}

/// Runs a shear cell with the contact law `make_contact(material)` and the bond law `bond_law`;
/// `observe` is called at every sample with the world and the bond pairs (progress: the strain is
/// `gamma_dot t`; snapshots).
pub fn run_shear_cell<C: ContactLaw, B: BondLaw + Clone>(
    scene: &ShearCellScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    observe: &mut Observer<'_, ShearedBox>,
) -> Result<ShearCellResult, ShearCellError> {
    run_shear_cell_with_checkpoints(scene, make_contact, bond_law, observe, 0, &mut |_| Ok(()))
}

/// [`run_shear_cell`], handing a [`ShearCheckpoint`] to `save` every `checkpoint_every` samples (0: never;
/// the first sample, at strain 0, counts as one). [`crate::resume_shear_cell`] continues from any of them.
pub fn run_shear_cell_with_checkpoints<C: ContactLaw, B: BondLaw + Clone>(
    scene: &ShearCellScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    observe: &mut Observer<'_, ShearedBox>,
    checkpoint_every: usize,
    save: &mut SaveCheckpoint<'_, C::History, B::State>,
) -> Result<ShearCellResult, ShearCellError> {
    let scene = &scene.calibrated(make_contact, bond_law)?;
    let (mut simulation, stable_time_step) = shear_cell_simulation(scene, make_contact, bond_law)?;
    let frame = ShearFrame::of_box(&simulation.world.space, scene.shear_rate);
    simulation.prepare()?;
    let samples = vec![sample(&simulation, &frame)];
    observe(&simulation.world, &simulation.bonds.pairs);
    let run = ShearRun { scene: scene.clone(), simulation, samples, stable_time_step };
    run.finish(observe, checkpoint_every, save)
}

/// A simulation of a sheared box driven by Lees–Edwards images.
pub type ShearSimulation<C, B> = Simulation<ShearedBox, C, B, LeesEdwards>;

/// The simulation of a shear cell at strain 0, ready to step: the built world, its bonds, the laws, the
/// Lees–Edwards driver and the time step the scene asks for; and the advisor's stable limit.
pub fn shear_cell_simulation<C: ContactLaw, B: BondLaw + Clone>(
    scene: &ShearCellScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<(ShearSimulation<C, B>, f64), ShearCellError> {
    shear_cell_simulation_advice(scene, make_contact, bond_law)
        .map(|(simulation, advice)| (simulation, advice.stable.limit))
}

/// [`shear_cell_simulation`] with the advisor's whole answer. The time step is checked against the sample
/// interval (a sample interval below one step gave `tau* = NaN`) and the run against its time budget.
fn shear_cell_simulation_advice<C: ContactLaw, B: BondLaw + Clone>(
    scene: &ShearCellScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<(ShearSimulation<C, B>, TimeStepAdvice), ShearCellError> {
    let scene = &scene.calibrated(make_contact, bond_law)?;
    let world = build_shear_cell(scene)?;
    let bonds = match &scene.model {
        RodModel::Flexible(material) => Bonds::chain_flexible_bodies(bond_law, &world, material),
        RodModel::Rigid => Bonds::new(),
    };
    let advice =
        contact_advice(scene.contact_law.as_ref(), &bonds, &world, &scene.contact, make_contact, scene.impact_speed());
    let dt = scene.time_step.resolve(&advice, scene.allow_unstable_time_step)?;
    let strain_per_step = scene.shear_rate * dt;
    if scene.sample_interval_strain < strain_per_step {
        let allowed = format!("at least the strain of one time step, gamma_dot dt = {strain_per_step:e}");
        let value = scene.sample_interval_strain;
        return Err(SceneError::Invalid { field: "sample_interval_strain", value, allowed }.into());
    }
    let cost = Cost::of(world.spheres.len() as f64, scene.steps(dt));
    cost.check_time(scene.max_estimated_hours)?;
    let driver = LeesEdwards { shear_rate: scene.shear_rate };
    let simulation = Simulation::with_hook(world, make_contact(&scene.contact), bond_law.clone(), bonds, dt, driver)
        .with_guard(Guard::driven());
    Ok((simulation, advice))
}

/// A shear cell under way: the scene, the simulation, the samples so far and the advisor's limit.
pub(crate) struct ShearRun<C: ContactLaw, B: BondLaw> {
    pub scene: ShearCellScene,
    pub simulation: ShearSimulation<C, B>,
    pub samples: Vec<ShearSample>,
    pub stable_time_step: f64,
}

impl<C: ContactLaw, B: BondLaw> ShearRun<C, B> {
    /// Steps to the scene's total strain, sampling (and checkpointing every `checkpoint_every` samples),
    /// then averages.
    pub(crate) fn finish(
        mut self,
        observe: &mut Observer<'_, ShearedBox>,
        checkpoint_every: usize,
        save: &mut SaveCheckpoint<'_, C::History, B::State>,
    ) -> Result<ShearCellResult, ShearCellError> {
        let (scene, dt) = (&self.scene, self.simulation.time_step());
        let simulation = &mut self.simulation;
        let samples = &mut self.samples;
        let frame = ShearFrame::of_box(&simulation.world.space, scene.shear_rate);
        let strain_per_step = scene.shear_rate * dt;
        let sample_every = ((scene.sample_interval_strain / strain_per_step).round() as u64).max(1);
        let total_steps = (scene.total_strain / strain_per_step).ceil() as u64;
        while simulation.world.step < total_steps {
            simulation.step()?;
            if simulation.world.step.is_multiple_of(sample_every) {
                let s = sample(simulation, &frame);
                if let Some(what) = s.non_finite() {
                    return Err(ShearCellError::BlownUp { step: simulation.world.step, strain: s.strain, what });
                }
                observe(&simulation.world, &simulation.bonds.pairs);
                samples.push(s);
                if checkpoint_every > 0 && samples.len().is_multiple_of(checkpoint_every) {
                    let checkpoint = ShearCheckpoint {
                        scene: scene.clone(),
                        stable_time_step: self.stable_time_step,
                        simulation: simulation.checkpoint(),
                        samples: samples.clone(),
                    };
                    save(&checkpoint).map_err(ShearCellError::Save)?;
                }
            }
        }
        let first = samples.partition_point(|s| s.strain < scene.averaging_start_strain);
        let stress_scale = scene.rod.density * scene.rod.volume_diameter().powi(2) * scene.shear_rate.powi(2);
        let averages = averages(&samples[first..], stress_scale, scene.averaging_blocks);
        let work_balance = work_balance(&samples[first..], &frame, scene.averaging_blocks);
        let estimates = [
            ("tau*", averages.shear_stress),
            ("kinetic tau*", averages.shear_stress_kinetic),
            ("collisional tau*", averages.shear_stress_collisional),
            ("P_xx*", averages.normal_stress[0]),
            ("P_yy*", averages.normal_stress[1]),
            ("P_zz*", averages.normal_stress[2]),
        ];
        if let Some((name, _)) = estimates.iter().find(|(_, e)| !(e.mean.is_finite() && e.error.is_finite())) {
            return Err(ShearCellError::NonFinite(name));
        }
        Ok(ShearCellResult {
            rods: simulation.world.bodies.len(),
            box_lengths: scene.box_lengths(),
            stress_scale,
            time_step: dt,
            stable_time_step: self.stable_time_step,
            contact_damping_ratio: scene.contact.damping_ratio,
            steps: simulation.world.step,
            samples: self.samples,
            averages,
            work_balance,
        })
    }
}

/// One sample of the cell: stress (per rod and per sphere), energies, contacts.
pub(crate) fn sample<C: ContactLaw, B: BondLaw>(
    simulation: &Simulation<ShearedBox, C, B, LeesEdwards>,
    frame: &ShearFrame,
) -> ShearSample {
    let world = &simulation.world;
    let energy = simulation.energy();
    let mut fluctuation_energy = 0.0;
    for (b, body) in world.bodies.list.iter().enumerate() {
        let fluctuation = frame.fluctuation(&world.body_centre(b), &world.body_velocity(b));
        fluctuation_energy += 0.5 * body.mass(&world.spheres) * fluctuation.norm_squared()
            + rod_energy(&world.spheres, body, &world.space).local_kinetic;
    }
    ShearSample {
        strain: frame.shear_rate * world.time,
        time: world.time,
        stress: rod_stress(simulation, frame),
        virial: sphere_virial(simulation, frame),
        fluctuation_energy,
        stored_energy: energy.contact_elastic + energy.bond_potential,
        dissipated: energy.dissipated_contact + energy.dissipated_bond,
        contacts: simulation.contacts().touching_count(),
    }
}
