//! The errors of running scene files and sweeps: those of the files and outputs they use, and their own
//! (a case that failed, a folder of another sweep, a SLURM option or submission refused).

use dem_files::FileError;
use dem_output::OutputError;
use dem_scene::CollisionError;
use dem_scene::run::GeneralError;
use std::path::PathBuf;

/// Why a run, a sweep, a merge or a SLURM submission failed or was refused.
#[derive(Debug, thiserror::Error)]
pub enum BatchError {
    /// Reading, checking, planning (or a run dispatched by) the input file.
    #[error(transparent)]
    Files(#[from] FileError),
    /// Writing an output.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A two-rod collision failed.
    #[error(transparent)]
    Collision(#[from] CollisionError),
    /// A general scene failed.
    #[error(transparent)]
    General(#[from] GeneralError),
    /// The command does not apply to this input, or an option is not valid: what to do instead.
    #[error("{0}")]
    Refused(String),
    /// A case that cannot run (its values do not make a runnable scene), with why.
    #[error("{0}")]
    CannotRun(String),
    /// Cases of a sweep failed (after the others' results were written).
    #[error("{} of {cases} cases failed (the others' results are written):\n{}", failed.len(), failed.join("\n"))]
    Failed {
        /// `  label: why` per failed case.
        failed: Vec<String>,
        /// The number of cases.
        cases: usize,
    },
    /// A kept case that cannot be read back.
    #[error("{} is damaged", path.display())]
    Damaged {
        /// The case's record.
        path: PathBuf,
        /// What the RON reader found.
        #[source]
        source: Box<ron::error::SpannedError>,
    },
    /// A case's record cannot be encoded.
    #[error("cannot encode the case")]
    Encode(#[source] ron::Error),
    /// A kept case that cannot be copied into the merged folder.
    #[error("cannot read case {index:03}")]
    ReadCase {
        /// The case's index.
        index: usize,
        /// The system's error.
        #[source]
        source: std::io::Error,
    },
    /// A shard's folder whose manifests cannot be read.
    #[error("cannot merge {}", folder.display())]
    Merge {
        /// The folder.
        folder: PathBuf,
        /// Why.
        #[source]
        source: OutputError,
    },
    /// The `dem` executable cannot be found (for the SLURM scripts).
    #[error("cannot find the dem executable")]
    Executable(#[source] std::io::Error),
    /// `sbatch` failed, or cannot be run.
    #[error("{0}")]
    Sbatch(String),
}

/// The results of this crate.
pub type Result<T, E = BatchError> = std::result::Result<T, E>;
