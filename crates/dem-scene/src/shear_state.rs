//! What a shear cell hands to its saver between two steps: the scene, the simulation's state and the
//! samples so far ([`ShearCheckpoint`]), and the saver's signature. Written by a run
//! ([`crate::run_shear_cell_with_checkpoints`]), read by a resume ([`crate::resume_shear_cell`]).

use crate::shear_scene::{SaveError, ShearCellScene};
use dem_geometry::ShearedBox;
use dem_integrate::Checkpoint;
use dem_shear::shear_averages::ShearSample;
use serde::{Deserialize, Serialize};

/// What receives the checkpoints of a run (writes them to a file, typically atomically).
pub type SaveCheckpoint<'a, H, B> = dyn FnMut(&ShearCheckpoint<H, B>) -> Result<(), SaveError> + 'a;

/// A shear cell right after a sample: contact history `H`, bond state `B`.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShearCheckpoint<H, B> {
    /// The scene being run.
    pub scene: ShearCellScene,
    /// The advisor's stable limit at the start, s (reported in the result).
    pub stable_time_step: f64,
    /// The simulation.
    pub simulation: Checkpoint<ShearedBox, H, B>,
    /// The samples so far, the last one taken at the checkpoint's state.
    pub samples: Vec<ShearSample>,
}
