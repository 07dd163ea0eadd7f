//! Checkpoint files of `dem run`: `OUT/checkpoint.ron`, written atomically every `--checkpoint-every`
//! samples of a shear flow, and read back by `--resume`. The file names its kind (`ShearFlow(…)`), so
//! that a scene file or another kind of checkpoint is refused with the file, line and column.

use crate::output::write_atomically;
use crate::scene::SceneFile;
use anyhow::Result;
use dem_shear::{SaveError, ShearCellScene, ShearCheckpoint, ShearSample};
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The kinds of checkpoint a file can hold (one, for now).
#[derive(Serialize, Deserialize)]
pub enum CheckpointFile<C> {
    /// A shear flow after a sample.
    ShearFlow(C),
}

/// The scene and samples of a shear-flow checkpoint, the rest skipped: the scene names the laws, and so the
/// types to read the whole file into; the samples say how far the run got.
#[derive(Deserialize)]
#[serde(rename = "ShearCheckpoint")]
pub struct CheckpointProgress {
    /// The scene being run.
    pub scene: ShearCellScene,
    /// The samples so far.
    pub samples: Vec<ShearSample>,
}

/// Parses `text` from `origin` as a checkpoint file; errors carry the file, line and column.
pub fn parse<C: DeserializeOwned>(text: &str, origin: &str) -> Result<CheckpointFile<C>> {
    ron::from_str(text).map_err(|e| {
        if ron::from_str::<SceneFile>(text).is_ok() {
            anyhow::anyhow!("{origin} is a scene file, not a checkpoint: run it with `dem run {origin}`")
        } else {
            anyhow::anyhow!(
                "{origin}:{}:{}: {}: not a complete checkpoint of `dem run --checkpoint-every`",
                e.span.start.line,
                e.span.start.col,
                e.code
            )
        }
    })
}

/// Where and how often checkpoints are written (every `every` samples; 0: never).
pub struct CheckpointWriter {
    /// The file, `OUT/checkpoint.ron`.
    pub path: PathBuf,
    /// Samples between checkpoints.
    pub every: usize,
}

impl CheckpointWriter {
    /// Writes `checkpoint` atomically over the previous one.
    pub fn save<H: Serialize, B: Serialize>(&self, checkpoint: &ShearCheckpoint<H, B>) -> Result<(), SaveError> {
        // Top levels indented for a reader; the long arrays of sphere data one line each.
        let config = ron::ser::PrettyConfig::new().depth_limit(3);
        let text = ron::ser::to_string_pretty(&CheckpointFile::ShearFlow(checkpoint), config)?;
        write_atomically(&self.path, |out| out.write_all(text.as_bytes()))?;
        Ok(())
    }
}
