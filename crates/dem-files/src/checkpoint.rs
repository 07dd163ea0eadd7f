//! Checkpoint files of `dem run`: `OUT/checkpoint.ron`, written atomically every `--checkpoint-every`
//! samples of a shear flow or a general scene, and read back by `--resume`. The file names its kind
//! (`ShearFlow(…)`, `Scene(…)`), holds the
//! options the run was started with (so a resume goes on as the run would have), and ends with a digest of
//! everything before it, `// digest: fnv1a64 …`: a file edited or damaged after it was written is refused
//! before its values are read (and the values are checked as strictly as a scene's as well).

use crate::error::{FileError, Result};
use dem_output::{SnapshotFormat, write_atomically};
use dem_scene::{
    GeneralCheckpoint, GeneralSample, GeneralScene, SaveError, SaveGeneral, ShearCellScene, ShearCheckpoint,
};
use dem_shear::ShearSample;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// The kinds of checkpoint a file can hold.
#[derive(Serialize, Deserialize)]
pub enum CheckpointFile<C> {
    /// A shear flow after a sample.
    ShearFlow(Resumable<C>),
    /// A general scene after a sample.
    Scene(Resumable<C>),
}

/// The kind of a checkpoint file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CheckpointKind {
    /// `ShearFlow(…)`.
    ShearFlow,
    /// `Scene(…)`.
    Scene,
}

impl<C> CheckpointFile<C> {
    /// Its kind.
    pub fn kind(&self) -> CheckpointKind {
        match self {
            CheckpointFile::ShearFlow(_) => CheckpointKind::ShearFlow,
            CheckpointFile::Scene(_) => CheckpointKind::Scene,
        }
    }

    /// The checkpoint with its options, whatever its kind.
    pub fn resumable(self) -> Resumable<C> {
        match self {
            CheckpointFile::ShearFlow(r) | CheckpointFile::Scene(r) => r,
        }
    }
}

/// The kind of the checkpoint file `text` from `origin` (read whole, its values skipped; the digest checked).
pub fn kind_of(text: &str, origin: &str) -> Result<CheckpointKind> {
    Ok(parse::<serde::de::IgnoredAny>(text, origin)?.kind())
}

/// Parses `text` from `origin` as a checkpoint file of `kind`: one of another kind is refused (named as such
/// rather than by a field it lacks).
pub fn parse_kind<C: DeserializeOwned>(text: &str, origin: &str, kind: CheckpointKind) -> Result<Resumable<C>> {
    let what = |k: CheckpointKind| match k {
        CheckpointKind::ShearFlow => "a shear flow's",
        CheckpointKind::Scene => "a general scene's",
    };
    let wrong = |found| FileError::WrongKind(format!("{origin} is {} checkpoint, not {}", what(found), what(kind)));
    match parse::<C>(text, origin) {
        Ok(file) if file.kind() == kind => Ok(file.resumable()),
        Ok(file) => Err(wrong(file.kind())),
        // Read as the other kind, the file fails at a field of this one: say which kind it is instead.
        Err(error) => match kind_of(text, origin) {
            Ok(found) if found != kind => Err(wrong(found)),
            _ => Err(error),
        },
    }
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

/// The scene and samples of a general scene's checkpoint, the rest skipped (see [`CheckpointProgress`]).
#[derive(Deserialize)]
#[serde(rename = "GeneralCheckpoint")]
pub struct GeneralProgress {
    /// The scene being run.
    pub scene: GeneralScene,
    /// The samples so far.
    pub samples: Vec<GeneralSample>,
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
        self.write(&CheckpointFile::ShearFlow(Resumable { options: self.options, checkpoint }))
    }

    /// Writes the general scene's `checkpoint` atomically over the previous one.
    pub fn save_general<S: Serialize, H: Serialize, B: Serialize>(
        &self,
        checkpoint: &GeneralCheckpoint<S, H, B>,
    ) -> Result<(), SaveError> {
        self.write(&CheckpointFile::Scene(Resumable { options: self.options, checkpoint }))
    }

    fn write<C: Serialize>(&self, file: &CheckpointFile<C>) -> Result<(), SaveError> {
        // Top levels indented for a reader; the long arrays of sphere data one line each.
        let config = ron::ser::PrettyConfig::new().depth_limit(4);
        let text = seal(&ron::ser::to_string_pretty(file, config)?);
        write_atomically(&self.path, |out| out.write_all(text.as_bytes()))?;
        Ok(())
    }
}

impl SaveGeneral for &CheckpointWriter {
    fn save<S: Serialize, H: Serialize, B: Serialize>(
        &mut self,
        checkpoint: &GeneralCheckpoint<S, H, B>,
    ) -> Result<(), SaveError> {
        self.save_general(checkpoint)
    }
}
