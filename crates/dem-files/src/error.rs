//! The errors of reading, checking and planning input files: each names the file, and where it can, the
//! line and column of what is wrong.

use dem_output::OutputError;
use dem_scene::run::GeneralError;
use dem_scene::{CollisionError, ShearCellError};
use std::path::PathBuf;

/// Why a file cannot be read, checked, planned or resumed (or a run from it failed).
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The file cannot be read.
    #[error("cannot read {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The system's error.
        #[source]
        source: std::io::Error,
    },
    /// Something wrong at a line and column of a file.
    #[error("{origin}:{line}:{column}: {message}")]
    At {
        /// The file's name.
        origin: String,
        /// 1-based.
        line: usize,
        /// 1-based.
        column: usize,
        /// What is wrong, and what would be valid.
        message: String,
    },
    /// Something wrong in a file, at no one position.
    #[error("{origin}: {message}")]
    In {
        /// The file's name.
        origin: String,
        /// What is wrong.
        message: String,
    },
    /// A file of another kind than the command reads (a checkpoint given as a scene, a former grid file…):
    /// what it is and what to do with it.
    #[error("{0}")]
    WrongKind(String),
    /// A field path of a sweep that the base scene does not hold.
    #[error(transparent)]
    Path(#[from] crate::ron_tree::PathError),
    /// A checkpoint file cut short or not written by `dem run --checkpoint-every`.
    #[error("not a complete checkpoint of `dem run --checkpoint-every`")]
    IncompleteCheckpoint(#[source] Box<FileError>),
    /// A checkpoint whose digest line is missing or does not match its content.
    #[error("{0}")]
    Digest(String),
    /// A checkpoint whose state cannot be resumed.
    #[error("cannot resume {origin}")]
    Resume {
        /// The checkpoint file.
        origin: String,
        /// Why.
        #[source]
        source: ShearCellError,
    },
    /// A general scene's checkpoint whose state cannot be resumed.
    #[error("cannot resume {origin}")]
    ResumeScene {
        /// The checkpoint file.
        origin: String,
        /// Why.
        #[source]
        source: GeneralError,
    },
    /// A sweep's case whose plan fails, with where the case is written.
    #[error("{at}: case {index:03} ({label}): {message}")]
    Case {
        /// `file:line:column` of the case's block.
        at: String,
        /// The case's index.
        index: usize,
        /// `path = value, …`.
        label: String,
        /// Why it cannot run.
        message: String,
    },
    /// Cases of a file that cannot run, with why.
    #[error("{} of {cases} cases cannot run:\n  {}", refused.len(), refused.join("\n  "))]
    CannotRun {
        /// Why each refused case cannot run.
        refused: Vec<String>,
        /// The number of cases.
        cases: usize,
    },
    /// A two-rod collision failed.
    #[error(transparent)]
    Collision(#[from] CollisionError),
    /// A shear flow failed.
    #[error(transparent)]
    Shear(#[from] ShearCellError),
    /// A general scene failed.
    #[error(transparent)]
    General(#[from] GeneralError),
    /// An output (a checkpoint) could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

impl FileError {
    /// [`FileError::At`].
    pub fn at(origin: &str, line: usize, column: usize, message: impl Into<String>) -> Self {
        FileError::At { origin: origin.to_string(), line, column, message: message.into() }
    }
}

/// The results of this crate.
pub type Result<T, E = FileError> = std::result::Result<T, E>;
