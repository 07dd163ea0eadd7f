//! Checkpoints of a general scene: the scene, the folder its files are read from, the simulation between two
//! steps (the walls' state and history included), the samples so far and the rest detector's count, so that
//! a long pour or drum survives an interruption. Resuming gives the uninterrupted run's result bit for bit,
//! on any number of ranks (the laws and the walls are made again from the scene: a checkpoint stores data,
//! not code).
//!
//! The space of a checkpoint is the scene's boundaries' ([`GeneralSpace`]): a reader picks it from the scene
//! ([`with_space`]) before it reads the rest, as it picks the laws.

use crate::GeneralSample;
use crate::run::{
    Checkpointing, GeneralError, GeneralResult, Progress, SphereWatch, axis_space, finish, scene_walls, sheared_space,
};
use crate::scene::{Boundaries, GeneralScene};
use crate::scene_error::SceneError;
use crate::shear_scene::SaveError;
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::{ContactMaterial, Vec3};
use dem_geometry::{AxisBox, OpenSpace, PeriodicBox, ShearedBox, Space};
use dem_integrate::{Checkpoint, CheckpointError, NoHook, Simulation, StepHook};
use dem_shear::LeesEdwards;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A general scene right after a sample: space `S`, contact history `H`, bond state `B`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneralCheckpoint<S, H, B> {
    /// The scene being run.
    pub scene: GeneralScene,
    /// The folder the scene's files (meshes) are read from.
    pub folder: PathBuf,
    /// The impact speed the time step was designed for, m/s (from the initial packing).
    pub impact_speed: f64,
    /// The advisor's stable limit at the start, s.
    pub stable_time_step: f64,
    /// The simulation.
    pub simulation: Checkpoint<S, H, B>,
    /// The samples so far, the last one taken at the checkpoint's state.
    pub samples: Vec<GeneralSample>,
    /// The largest kinetic energy sampled so far, J (the rest detector's reference).
    pub most_kinetic: f64,
    /// Consecutive quiet samples so far (the rest detector's count).
    pub quiet: usize,
}

/// What receives the checkpoints of a general run (writes them to a file, typically atomically), of any
/// space.
pub trait SaveGeneral {
    /// Saves `checkpoint`.
    fn save<S: Serialize, H: Serialize, B: Serialize>(
        &mut self,
        checkpoint: &GeneralCheckpoint<S, H, B>,
    ) -> Result<(), SaveError>;
}

/// A saver that keeps nothing (a run without checkpoints, a rank that computes only).
pub struct NoCheckpoints;

impl SaveGeneral for NoCheckpoints {
    fn save<S: Serialize, H: Serialize, B: Serialize>(
        &mut self,
        _: &GeneralCheckpoint<S, H, B>,
    ) -> Result<(), SaveError> {
        Ok(())
    }
}

/// The space of a general scene's boundaries, with the hook that drives it.
pub trait GeneralSpace: Space + Clone + Serialize + DeserializeOwned + 'static {
    /// What moves the space between steps (the sliding images), if anything.
    type Hook: StepHook<Self> + Clone;
    /// The hook of `boundaries`.
    fn hook(boundaries: &Boundaries) -> Self::Hook;
    /// The space of `boundaries` at time zero, with its hook; refused for boundaries of another space.
    fn initial(boundaries: &Boundaries) -> Result<(Self, Self::Hook), GeneralError>;
}

/// The refusal of boundaries that are not of the space asked for.
fn other_space(boundaries: &Boundaries, space: &str) -> GeneralError {
    let message = format!("{boundaries:?} are not the boundaries of {space}");
    GeneralError::Scene(SceneError::Conflict { field: "boundaries", message })
}

impl GeneralSpace for OpenSpace {
    type Hook = NoHook;
    fn hook(_: &Boundaries) -> NoHook {
        NoHook
    }
    fn initial(boundaries: &Boundaries) -> Result<(Self, NoHook), GeneralError> {
        match boundaries {
            Boundaries::Open => Ok((OpenSpace, NoHook)),
            other => Err(other_space(other, "an open space")),
        }
    }
}

impl GeneralSpace for PeriodicBox {
    type Hook = NoHook;
    fn hook(_: &Boundaries) -> NoHook {
        NoHook
    }
    fn initial(boundaries: &Boundaries) -> Result<(Self, NoHook), GeneralError> {
        match *boundaries {
            Boundaries::Periodic(x, y, z) => Ok((PeriodicBox::new(Vec3::new(x, y, z))?, NoHook)),
            ref other => Err(other_space(other, "a periodic box")),
        }
    }
}

impl GeneralSpace for ShearedBox {
    type Hook = LeesEdwards;
    fn hook(boundaries: &Boundaries) -> LeesEdwards {
        LeesEdwards { shear_rate: boundaries.shear().map_or(0.0, |(rate, _)| rate) }
    }
    fn initial(boundaries: &Boundaries) -> Result<(Self, LeesEdwards), GeneralError> {
        match *boundaries {
            Boundaries::LeesEdwards { lengths, shear_rate } => sheared_space(lengths, shear_rate),
            ref other => Err(other_space(other, "a Lees-Edwards box")),
        }
    }
}

impl GeneralSpace for AxisBox {
    type Hook = LeesEdwards;
    fn hook(boundaries: &Boundaries) -> LeesEdwards {
        // At shear rate 0, which moves nothing, when the y-images do not slide.
        LeesEdwards { shear_rate: boundaries.shear().map_or(0.0, |(rate, _)| rate) }
    }
    fn initial(boundaries: &Boundaries) -> Result<(Self, LeesEdwards), GeneralError> {
        match boundaries {
            Boundaries::Axes { .. } => axis_space(boundaries),
            other => Err(other_space(other, "a box of per-axis boundaries")),
        }
    }
}

/// A job generic over the space of a general scene.
pub trait WithSpace {
    /// What it gives.
    type Output;
    /// Runs with the space `S`.
    fn run<S: GeneralSpace>(self) -> Self::Output;
}

/// Runs `job` with the space of `boundaries`.
pub fn with_space<W: WithSpace>(boundaries: &Boundaries, job: W) -> W::Output {
    match boundaries {
        Boundaries::Open => job.run::<OpenSpace>(),
        Boundaries::Periodic(..) => job.run::<PeriodicBox>(),
        Boundaries::LeesEdwards { .. } => job.run::<ShearedBox>(),
        Boundaries::Axes { .. } => job.run::<AxisBox>(),
    }
}

/// Continues the general scene of `checkpoint` to its end with the laws its scene names (the caller makes
/// them, as for [`crate::run_general`]); `watch` sees every later sample, and `save` every
/// `checkpoint_every`-th, counted from the start of the run. On the ranks of an installed transport the
/// scene is decomposed over them, however many wrote the checkpoint.
pub fn resume_general_watched<S: GeneralSpace, C: ContactLaw + Clone + 'static, B: BondLaw + Clone>(
    checkpoint: GeneralCheckpoint<S, C::History, B::State>,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    watch: &mut dyn SphereWatch,
    checkpoint_every: usize,
    save: &mut impl SaveGeneral,
) -> Result<GeneralResult, GeneralError> {
    let Restored { simulation, scene, folder, impact_speed, stable_time_step, progress } =
        restore(checkpoint, make_contact, bond_law)?;
    let checkpoints = Checkpointing { every: checkpoint_every, save, folder: &folder, impact_speed };
    finish(&scene, simulation, stable_time_step, Some(progress), watch, checkpoints)
}

/// Every check [`resume_general_watched`] makes before its first step, without stepping.
pub fn check_general_checkpoint<S: GeneralSpace, C: ContactLaw + Clone + 'static, B: BondLaw + Clone>(
    checkpoint: GeneralCheckpoint<S, C::History, B::State>,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<(), GeneralError> {
    restore(checkpoint, make_contact, bond_law).map(|_| ())
}

/// A checkpoint made a simulation again, with the rest of what it holds.
struct Restored<S: GeneralSpace, C: ContactLaw, B: BondLaw> {
    simulation: Simulation<S, C, B, S::Hook>,
    scene: GeneralScene,
    folder: PathBuf,
    impact_speed: f64,
    stable_time_step: f64,
    progress: Progress,
}

/// The simulation of a checkpoint, walls attached, every part checked.
fn restore<S: GeneralSpace, C: ContactLaw + Clone + 'static, B: BondLaw + Clone>(
    checkpoint: GeneralCheckpoint<S, C::History, B::State>,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<Restored<S, C, B>, GeneralError> {
    let GeneralCheckpoint { scene, folder, impact_speed, stable_time_step, simulation, samples, most_kinetic, quiet } =
        checkpoint;
    scene.validate()?;
    let inconsistent = |what: String| GeneralError::Checkpoint(CheckpointError::Inconsistent(what));
    if simulation.world.space.periodic_lengths() != scene.boundaries.periodic_lengths() {
        return Err(inconsistent("the boundaries of the simulation are not the scene's".into()));
    }
    if samples.last().is_none_or(|s| s.time != simulation.world.time) {
        return Err(inconsistent("the last sample is not at the simulation's time".into()));
    }
    let walls = scene_walls(&scene, &folder, make_contact, |_, _| Ok(()))?;
    if walls.is_empty() && !simulation.walls.is_empty() {
        return Err(inconsistent("the checkpoint holds the state of walls its scene does not have".into()));
    }
    let hook = S::hook(&scene.boundaries);
    let mut simulation = Simulation::from_checkpoint(simulation, make_contact(&scene.contact), bond_law.clone(), hook)
        .map_err(GeneralError::Checkpoint)?;
    if !walls.is_empty() {
        simulation = simulation.try_with_walls(walls.clone()).map_err(GeneralError::Checkpoint)?;
    }
    // The time step must be the one the scene gives for this world.
    let advice = crate::law_choice::contact_advice(
        scene.contact_law.as_ref(),
        &simulation.bonds,
        &simulation.world,
        &scene.contact,
        make_contact,
        impact_speed,
    )
    .including(&walls.time_step_limits(&simulation.world, impact_speed));
    let dt = scene.time_step.resolve(&advice, scene.allow_unstable_time_step)?;
    crate::law_choice::check_resumed_step(simulation.time_step(), stable_time_step, dt, advice.stable.limit)
        .map_err(GeneralError::Checkpoint)?;
    simulation.check_space()?;
    let progress = Progress { samples, most_kinetic, quiet };
    Ok(Restored { simulation, scene, folder, impact_speed, stable_time_step, progress })
}
