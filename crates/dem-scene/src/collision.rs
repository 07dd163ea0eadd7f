//! The two-rod collision study (paper Figs. 1–3): rod A, axis along y, flies along x at `v0` into rod B,
//! axis along z, at rest; their centres lie on the x axis. Measured: the coefficient of restitution of the
//! centres of mass and the energy history (Eqs. 13–16), normalised by the initial total energy.
//!
//! With even `n` the rods meet where four spheres touch, symmetrically about the x axis, so the centres of
//! mass gain no sideways motion and the rods no spin (a test checks it).

use crate::budget::{BudgetError, Cost, RunPlan, default_max_hours};
use crate::law_choice::{ContactLawChoice, DampingChoice, check_contact_law, contact_advice};
use crate::restitution::RestitutionMeter;
use crate::rod_model::{BondLawChoice, Observer, RodModel};
use crate::rods::{RodGeometry, push_rod};
use crate::scene_error::SceneError;
use dem_bond::{BondLaw, BondStrength};
use dem_contact::{Calibration, CalibrationError, ContactLaw, calibrate_damping};
use dem_core::{Bodies, BodyKind, ContactMaterial, Spheres, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::{Simulation, StepError, TimeStep, TimeStepAdvice, TimeStepError, World};
use serde::{Deserialize, Serialize};
use thiserror::Error;

fn default_separation() -> f64 {
    0.5e-3
}

fn default_max_time() -> f64 {
    0.02
}

fn default_sample_interval() -> f64 {
    1e-5
}

/// A two-rod collision, as read from a scene file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CollisionScene {
    /// Both rods' shape and density.
    pub rod: RodGeometry,
    /// Rigid or flexible rods.
    pub model: RodModel,
    /// The bond law of flexible rods.
    #[serde(default)]
    pub bond_law: BondLawChoice,
    /// Contact material; its `damping_ratio` is `beta_c` unless calibrated.
    pub contact: ContactMaterial,
    /// The contact law composed of its sub-models (default: Hertz, viscous, Mindlin when `friction > 0`).
    #[serde(default)]
    pub contact_law: Option<ContactLawChoice>,
    /// If set, `beta_c` is calibrated so that two rigid rods of this scene collide with this COR.
    #[serde(default)]
    pub calibrate_rigid_cor: Option<f64>,
    /// If set, a flexible rod's bonds break when their stresses exceed these strengths, Pa.
    #[serde(default)]
    pub bond_strength: Option<BondStrength>,
    /// Speed of rod A, m/s.
    pub impact_speed: f64,
    /// Gap between the surfaces at the start, m.
    pub gap: f64,
    /// Time step.
    #[serde(default)]
    pub time_step: TimeStep,
    /// Allow a time step above the stable limit (stability studies only).
    #[serde(default)]
    pub allow_unstable_time_step: bool,
    /// Relative travel without contact after which the collision is over, m.
    #[serde(default = "default_separation")]
    pub separation_distance: f64,
    /// Simulated time after which the run stops even if the rods still touch, s.
    #[serde(default = "default_max_time")]
    pub max_time: f64,
    /// Interval between energy samples, s (at least one time step).
    #[serde(default = "default_sample_interval")]
    pub sample_interval: f64,
    /// A run estimated to take longer than this on 2 cores is refused, h.
    #[serde(default = "default_max_hours")]
    pub max_estimated_hours: f64,
}

/// Why a collision could not be run.
#[derive(Debug, Error)]
pub enum CollisionError {
    /// A scene value is out of range.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The time step cannot be used.
    #[error(transparent)]
    TimeStep(#[from] TimeStepError),
    /// The run blew up.
    #[error(transparent)]
    Step(#[from] StepError),
    /// The rods were still touching (or had not separated far enough) at `max_time`.
    #[error(
        "the rods had not separated by max_time = {max_time:e} s ({episodes} contact episodes so far); raise `max_time`"
    )]
    Unfinished {
        /// The limit, s.
        max_time: f64,
        /// Episodes seen.
        episodes: usize,
    },
    /// The contact damping calibration failed.
    #[error("calibrating beta_c: {0}")]
    Calibration(String),
    /// The run cannot fit or would not finish.
    #[error(transparent)]
    Budget(#[from] BudgetError),
}

impl CollisionError {
    /// The scene field the error is about, where there is one (`contact.poisson_ratio`).
    pub fn field(&self) -> Option<String> {
        match self {
            CollisionError::Scene(scene) => Some(scene.field()),
            CollisionError::TimeStep(_) => Some("time_step".into()),
            CollisionError::Unfinished { .. } => Some("max_time".into()),
            CollisionError::Calibration(_) => Some("calibrate_rigid_cor".into()),
            CollisionError::Budget(BudgetError::Memory { .. }) => Some("rod.spheres".into()),
            CollisionError::Budget(BudgetError::Time { .. }) => Some("max_estimated_hours".into()),
            CollisionError::Step(_) => None,
        }
    }
}

/// One point of the energy history, each energy divided by the initial total energy.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergySample {
    /// Time, s.
    pub time: f64,
    /// Global kinetic energy (Eq. 14).
    pub global_kinetic: f64,
    /// Local kinetic energy (Eq. 15).
    pub local_kinetic: f64,
    /// Bond potential energy (Eq. 16).
    pub bond_potential: f64,
    /// Contact elastic energy.
    pub contact_elastic: f64,
    /// Work dissipated so far (contacts and bonds).
    pub dissipated: f64,
}

/// What a collision gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CollisionResult {
    /// COR after the last contact episode.
    pub cor: f64,
    /// COR at the end of the first episode.
    pub cor_first_episode: f64,
    /// Number of contact episodes.
    pub episodes: usize,
    /// The contact damping ratio used.
    pub contact_damping_ratio: f64,
    /// The time step used, s.
    pub time_step: f64,
    /// The advisor's stable limit, s.
    pub stable_time_step: f64,
    /// Steps taken.
    pub steps: u64,
    /// Largest sideways speed of either centre of mass, relative to the impact speed (0 by symmetry).
    pub max_sideways_velocity: f64,
    /// Bonds broken by the end (with `bond_strength`).
    #[serde(default)]
    pub broken_bonds: usize,
    /// The energy history.
    pub series: Vec<EnergySample>,
}

impl CollisionScene {
    /// Checks every value of the scene.
    pub fn validate(&self) -> Result<(), CollisionError> {
        let positive = SceneError::positive;
        self.rod.validate()?;
        check_contact_law(self.contact_law.as_ref(), &self.contact)?;
        if let RodModel::Flexible(bond) = &self.model {
            bond.validate().map_err(|source| SceneError::Material { section: "model", source })?;
        }
        crate::law_choice::check_calibration(
            "calibrate_rigid_cor",
            self.calibrate_rigid_cor,
            self.contact_law.as_ref(),
        )?;
        crate::rod_model::check_bond_strength(self.bond_strength.as_ref(), &self.model)?;
        positive("impact_speed", self.impact_speed)?;
        positive("gap", self.gap)?;
        positive("separation_distance", self.separation_distance)?;
        positive("max_time", self.max_time)?;
        positive("max_estimated_hours", self.max_estimated_hours)?;
        Ok(positive("sample_interval", self.sample_interval)?)
    }

    /// What the run will cost, checked against `memory_limit_bytes` before anything is allocated and
    /// against `max_estimated_hours` once the time step is known; a calibration counts
    /// [`CALIBRATION_RUNS`] rigid collisions of at most 1 s each. Every check of [`run_collision`] before its
    /// first step runs here (so `dem check` refuses what `dem run` would).
    pub fn plan<C: ContactLaw, B: BondLaw + Clone>(
        &self,
        make_contact: &impl Fn(&ContactMaterial) -> C,
        bond_law: &B,
        memory_limit_bytes: f64,
    ) -> Result<RunPlan, CollisionError> {
        self.validate()?;
        let spheres = 2.0 * self.rod.spheres as f64;
        Cost::of(spheres, 0.0).check_memory(memory_limit_bytes)?;
        let (simulation, advice) = collision_simulation(self, make_contact, bond_law)?;
        let dt = simulation.time_step();
        let mut cost = Cost::of(spheres, self.expected_steps(dt, &advice));
        if self.calibrate_rigid_cor.is_some() {
            let rigid = calibration_scene(self);
            let (simulation, advice) = collision_simulation(&rigid, make_contact, bond_law)?;
            let one = Cost::of(spheres, rigid.expected_steps(simulation.time_step(), &advice));
            cost = (0..CALIBRATION_RUNS).fold(cost, |total, _| total.then(one));
        }
        cost.check_time(self.max_estimated_hours)?;
        Ok(RunPlan::new(cost, dt, &advice, simulation.world.bodies.len(), simulation.bonds.pairs.len()).with_laws(
            &self.contact_law(),
            &self.model,
            self.bond_law,
        ))
    }

    /// The steps a collision is expected to take at the step `dt`: closing the gap and travelling the
    /// separation distance at the impact speed, plus 20 contact durations (flexible rods meet several
    /// times), at most `max_time`.
    pub fn expected_steps(&self, dt: f64, advice: &TimeStepAdvice) -> f64 {
        let contact_time = advice.contact_time.unwrap_or(0.0);
        let expected = (self.gap + self.separation_distance) / self.impact_speed + 20.0 * contact_time;
        (expected.min(self.max_time) / dt).ceil()
    }

    /// The scene with its material's friction and damping set from its `contact_law` (if any).
    pub fn normalized(self) -> Self {
        Self { contact: crate::law_choice::normalized(self.contact_law.as_ref(), &self.contact), ..self }
    }

    /// The contact law the scene runs.
    pub fn contact_law(&self) -> ContactLawChoice {
        crate::law_choice::resolved(self.contact_law.as_ref(), &self.contact)
    }

    /// The same scene with rigid rods (which have no bonds to break).
    pub fn rigid(&self) -> Self {
        Self { model: RodModel::Rigid, bond_strength: None, ..self.clone() }
    }
}

/// Rigid collisions a calibration of `beta_c` runs, as budgeted (Brent's method to 1e-6 takes 10–20).
pub const CALIBRATION_RUNS: usize = 25;

/// The simulation of a collision at time zero, ready to step, and the advisor's answer: the world built, its
/// bonds, the time step resolved and checked against the sample interval and the time budget.
pub fn collision_simulation<C: ContactLaw, B: BondLaw + Clone>(
    scene: &CollisionScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<(Simulation<OpenSpace, C, B>, TimeStepAdvice), CollisionError> {
    scene.validate()?;
    crate::impact_range::check_impact_speed(&make_contact(&scene.contact), &scene.rod, scene.impact_speed).map_err(
        |fastest| SceneError::Invalid {
            field: "impact_speed",
            value: scene.impact_speed,
            allowed: format!(
                "below {fastest:.3e} m/s: faster, an undamped impact presses the spheres together by their \
                 effective radius d_s/4, outside any contact law's range (they would pass through each other)"
            ),
        },
    )?;
    let world = build_collision(scene);
    let bonds = crate::rod_model::rod_bonds(&scene.model, bond_law, &world, scene.bond_strength);
    let advice =
        contact_advice(scene.contact_law.as_ref(), &bonds, &world, &scene.contact, make_contact, scene.impact_speed);
    let dt = scene.time_step.resolve(&advice, scene.allow_unstable_time_step)?;
    if scene.sample_interval < dt {
        let allowed = format!("at least the time step, {dt:e} s");
        return Err(SceneError::Invalid { field: "sample_interval", value: scene.sample_interval, allowed }.into());
    }
    let cost = Cost::of(world.spheres.len() as f64, scene.expected_steps(dt, &advice));
    cost.check_time(scene.max_estimated_hours)?;
    Ok((Simulation::new(world, make_contact(&scene.contact), bond_law.clone(), bonds, dt), advice))
}

/// The world of the scene: two rods a gap apart, A moving toward B.
pub fn build_collision(scene: &CollisionScene) -> World<OpenSpace> {
    let kind = match scene.model {
        RodModel::Rigid => BodyKind::Rigid,
        RodModel::Flexible(_) => BodyKind::Flexible,
    };
    let mut spheres = Spheres::with_capacity(2 * scene.rod.spheres);
    let mut bodies = Bodies::default();
    let radius = 0.5 * scene.rod.sphere_diameter;
    // With even n the nearest spheres sit at ±r off the x axis, so they first touch at a centre distance
    // sqrt(4 r^2 - 2 r^2) = sqrt(2) r; with odd n a sphere sits on the axis and touches at 2 r.
    let touching = if scene.rod.spheres.is_multiple_of(2) { 2f64.sqrt() * radius } else { 2.0 * radius };
    let separation = touching + scene.gap;
    let velocity = Vec3::new(scene.impact_speed, 0.0, 0.0);
    push_rod(&mut spheres, &mut bodies, &scene.rod, kind, Vec3::new(-0.5 * separation, 0.0, 0.0), Vec3::y(), velocity);
    push_rod(
        &mut spheres,
        &mut bodies,
        &scene.rod,
        kind,
        Vec3::new(0.5 * separation, 0.0, 0.0),
        Vec3::z(),
        Vec3::zeros(),
    );
    World::new(spheres, bodies, OpenSpace)
}

/// Runs one collision with the contact law `make_contact(material)` and the bond law `bond_law`.
/// `observe` is called at every energy sample with the world and the bond pairs (for snapshots).
pub fn run_collision<C: ContactLaw, B: BondLaw + Clone>(
    scene: &CollisionScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    observe: &mut Observer<'_, OpenSpace>,
) -> Result<CollisionResult, CollisionError> {
    // Every check of the scene as given runs before the calibration, so that an unusable time step is
    // reported as the scene's, not as the calibration's.
    collision_simulation(scene, make_contact, bond_law)?;
    let mut contact = scene.contact;
    if let Some(target) = scene.calibrate_rigid_cor {
        contact.damping_ratio = calibrate_contact_damping(scene, target, make_contact, bond_law)?.damping_ratio;
    }
    let contact_law =
        scene.contact_law.map(|l| ContactLawChoice { damping: DampingChoice::Viscous(contact.damping_ratio), ..l });
    let scene = CollisionScene { contact, contact_law, calibrate_rigid_cor: None, ..scene.clone() };
    let (mut simulation, advice) = collision_simulation(&scene, make_contact, bond_law)?;
    let dt = simulation.time_step();
    simulation.prepare()?;
    let initial = simulation.energy().total();
    let mut meter = RestitutionMeter::new(-scene.impact_speed, scene.separation_distance);
    let sample_every = ((scene.sample_interval / dt).round() as u64).max(1);
    let mut series = Vec::new();
    let mut max_sideways: f64 = 0.0;
    let sample = |simulation: &Simulation<OpenSpace, C, B>, series: &mut Vec<EnergySample>| {
        let energy = simulation.energy();
        series.push(EnergySample {
            time: simulation.world.time,
            global_kinetic: energy.global_kinetic / initial,
            local_kinetic: energy.local_kinetic / initial,
            bond_potential: energy.bond_potential / initial,
            contact_elastic: energy.contact_elastic / initial,
            dissipated: (energy.dissipated_contact + energy.dissipated_bond) / initial,
        });
    };
    sample(&simulation, &mut series);
    observe(&simulation.world, &simulation);
    while !meter.finished() {
        if simulation.world.time > scene.max_time {
            return Err(CollisionError::Unfinished { max_time: scene.max_time, episodes: meter.episodes });
        }
        simulation.step()?;
        let s = &simulation.world.spheres;
        let bodies = &simulation.world.bodies.list;
        let (velocity_a, velocity_b) = (bodies[0].velocity(s), bodies[1].velocity(s));
        max_sideways = max_sideways.max(velocity_a.yz().norm()).max(velocity_b.yz().norm());
        let touching = simulation.contacts().touching_count() > 0;
        meter.record(touching, velocity_b.x - velocity_a.x, dt);
        if simulation.world.step.is_multiple_of(sample_every) {
            sample(&simulation, &mut series);
            observe(&simulation.world, &simulation);
        }
    }
    sample(&simulation, &mut series);
    Ok(CollisionResult {
        cor: meter.latest.unwrap_or(f64::NAN),
        cor_first_episode: meter.first_episode.unwrap_or(f64::NAN),
        episodes: meter.episodes,
        contact_damping_ratio: contact.damping_ratio,
        time_step: dt,
        stable_time_step: advice.stable.limit,
        steps: simulation.world.step,
        max_sideways_velocity: max_sideways / scene.impact_speed,
        broken_bonds: simulation.bonds.broken_count(),
        series,
    })
}

/// The rigid collision a calibration runs: rigid rods cannot touch again once they part, so a short
/// separation ends each collision, and a low restitution near the top of the bracket gets 1 s to part.
fn calibration_scene(scene: &CollisionScene) -> CollisionScene {
    CollisionScene {
        calibrate_rigid_cor: None,
        sample_interval: 1.0,
        separation_distance: 0.1 * scene.rod.sphere_diameter,
        max_time: 1.0,
        ..scene.rigid()
    }
}

/// `beta_c` such that two rigid rods of this scene collide with COR `target` (Brent's method over whole
/// collisions, to 1e-6 in `beta_c`).
pub fn calibrate_contact_damping<C: ContactLaw, B: BondLaw + Clone>(
    scene: &CollisionScene,
    target: f64,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<Calibration, CollisionError> {
    let rigid = calibration_scene(scene);
    let restitution = |beta: f64| -> Result<f64, CollisionError> {
        let scene = CollisionScene {
            contact: ContactMaterial { damping_ratio: beta, ..rigid.contact },
            contact_law: rigid.contact_law.map(|l| ContactLawChoice { damping: DampingChoice::Viscous(beta), ..l }),
            ..rigid.clone()
        };
        match run_collision(&scene, make_contact, bond_law, &mut |_, _| {}) {
            Ok(result) => Ok(result.cor),
            // The scene's own `max_time` is not the calibration's: say what was tried.
            Err(CollisionError::Unfinished { max_time, .. }) => Err(CollisionError::Calibration(format!(
                "two rigid rods with beta_c = {beta} had not parted after {max_time} s of simulated time"
            ))),
            Err(other) => Err(other),
        }
    };
    calibrate_damping(target, (0.0, 0.5), 1e-6, restitution).map_err(|e: CalibrationError<CollisionError>| {
        let mut message = e.to_string();
        let mut cause = std::error::Error::source(&e);
        while let Some(inner) = cause {
            message = format!("{message}: {inner}");
            cause = inner.source();
        }
        CollisionError::Calibration(message)
    })
}
