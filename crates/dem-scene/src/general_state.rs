//! What a general scene hands to its saver between two steps ([`GeneralCheckpoint`]): the scene, the folder
//! its files are read from, the simulation between two steps (the walls' state and history included), the
//! samples so far and the rest detector's count; the saver's trait; and the space of a scene's boundaries
//! ([`GeneralSpace`]), which a reader picks from the scene ([`with_space`]) before it reads the rest, as it
//! picks the laws. Written by a run ([`crate::run_general_checkpointed`]), read by a resume
//! ([`crate::resume_general_watched`]).

use crate::GeneralSample;
use crate::scene::{Boundaries, GeneralScene};
use crate::shear_scene::SaveError;
use dem_geometry::{AxisBox, OpenSpace, PeriodicBox, ShearedBox, Space};
use dem_integrate::{Checkpoint, NoHook, StepHook};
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
}

impl GeneralSpace for OpenSpace {
    type Hook = NoHook;
    fn hook(_: &Boundaries) -> NoHook {
        NoHook
    }
}

impl GeneralSpace for PeriodicBox {
    type Hook = NoHook;
    fn hook(_: &Boundaries) -> NoHook {
        NoHook
    }
}

impl GeneralSpace for ShearedBox {
    type Hook = LeesEdwards;
    fn hook(boundaries: &Boundaries) -> LeesEdwards {
        LeesEdwards { shear_rate: boundaries.shear().map_or(0.0, |(rate, _)| rate) }
    }
}

impl GeneralSpace for AxisBox {
    type Hook = LeesEdwards;
    fn hook(boundaries: &Boundaries) -> LeesEdwards {
        // At shear rate 0, which moves nothing, when the y-images do not slide.
        LeesEdwards { shear_rate: boundaries.shear().map_or(0.0, |(rate, _)| rate) }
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
