//! Checkpoint files of `dem run`: `OUT/checkpoint.ron`, written atomically every `--checkpoint-every`
//! samples of a shear flow, and read back by `--resume`. The file names its kind (`ShearFlow(…)`), holds the
//! options the run was started with (so a resume goes on as the run would have), and ends with a digest of
//! everything before it, `// digest: fnv1a64 …`: a file edited or damaged after it was written is refused
//! before its values are read (and the values are checked as strictly as a scene's as well).

use crate::error::{FileError, Result};
use dem_output::{SnapshotFormat, write_atomically};
use dem_scene::{SaveError, ShearCellScene, ShearCheckpoint};
use dem_shear::ShearSample;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The kinds of checkpoint a file can hold (one, for now).
#[derive(Serialize, Deserialize)]
pub enum CheckpointFile<C> {
    /// A shear flow after a sample.
    ShearFlow(Resumable<C>),
}

/// A checkpoint and the options of the run that wrote it.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Resumable<C> {
    /// The options the run was started with.
    pub options: RunOptions,
    /// The state.
    pub checkpoint: C,
}

/// The options of `dem run` that shape its outputs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunOptions {
    /// `--snapshot-every`.
    pub snapshot_every: usize,
    /// `--checkpoint-every`.
    pub checkpoint_every: usize,
    /// `--snapshot-format` (written only when not the default, so that a checkpoint of the default options
    /// reads as it did before the option existed).
    #[serde(default, skip_serializing_if = "SnapshotFormat::is_default")]
    pub snapshot_format: SnapshotFormat,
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

/// The marker of the digest line.
const DIGEST: &str = "// digest: fnv1a64 ";

/// FNV-1a, 64 bits: enough to tell a damaged or edited file from the one written (it is not a defence
/// against someone forging a checkpoint on purpose).
fn fnv1a64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |hash, &b| (hash ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3))
}

/// Whether `text` is (or was meant to be) a checkpoint file rather than a scene: it names the checkpoint's
/// parts, or ends with a digest line.
pub fn is_checkpoint(text: &str) -> bool {
    text.contains(DIGEST) || (text.contains("options:") && text.contains("checkpoint:") && text.contains("simulation:"))
}

/// `text` with its digest line appended.
pub fn seal(text: &str) -> String {
    format!("{text}\n{DIGEST}{:016x}\n", fnv1a64(text.as_bytes()))
}

/// Checks the digest line of `text` from `origin`.
pub fn verify(text: &str, origin: &str) -> Result<()> {
    let body = text.strip_suffix('\n').unwrap_or(text);
    let Some((content, digest)) = body.rsplit_once('\n').filter(|(_, last)| last.starts_with(DIGEST)) else {
        return Err(FileError::Digest(format!(
            "{origin} has no digest line: it is not a whole checkpoint of `dem run --checkpoint-every` (cut short, \
             or not written by dem)"
        )));
    };
    let found = &digest[DIGEST.len()..];
    let expected = format!("{:016x}", fnv1a64(content.as_bytes()));
    if found != expected {
        return Err(FileError::Digest(format!(
            "{origin}: the digest ({found}) does not match the content ({expected}): the file was edited or damaged \
             after it was written; resume from an intact checkpoint or start the run again"
        )));
    }
    Ok(())
}

/// Parses `text` from `origin` as a checkpoint file; errors carry the file, line and column. The digest is
/// checked after the parse, so that an impossible value is named by its field before the digest is
/// blamed; the values themselves are checked by the resume.
pub fn parse<C: DeserializeOwned>(text: &str, origin: &str) -> Result<CheckpointFile<C>> {
    let file = ron::from_str(text).map_err(|e| {
        if crate::input::parse(text, origin).is_ok() {
            FileError::WrongKind(format!("{origin} is a scene file, not a checkpoint: run it with `dem run {origin}`"))
        } else {
            FileError::IncompleteCheckpoint(Box::new(crate::scene::syntax_error(text, origin, &e)))
        }
    })?;
    verify(text, origin)?;
    Ok(file)
}

/// Where and how often checkpoints are written (every `options.checkpoint_every` samples; 0: never).
pub struct CheckpointWriter {
    /// The file, `OUT/checkpoint.ron`.
    pub path: PathBuf,
    /// The run's options, written into every checkpoint.
    pub options: RunOptions,
}

impl CheckpointWriter {
    /// Writes `checkpoint` atomically over the previous one.
    pub fn save<H: Serialize, B: Serialize>(&self, checkpoint: &ShearCheckpoint<H, B>) -> Result<(), SaveError> {
        // Top levels indented for a reader; the long arrays of sphere data one line each.
        let config = ron::ser::PrettyConfig::new().depth_limit(4);
        let file = CheckpointFile::ShearFlow(Resumable { options: self.options, checkpoint });
        let text = seal(&ron::ser::to_string_pretty(&file, config)?);
        write_atomically(&self.path, |out| out.write_all(text.as_bytes()))?;
        Ok(())
    }
}
