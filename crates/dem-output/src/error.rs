//! The errors of writing outputs: each names the file or folder, and what to do where there is a choice.

use std::io;
use std::path::PathBuf;

/// Why an output could not be written, or a folder not be used.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// A file system operation on `path` failed (`action` is `create`, `write`, `read`, `remove`).
    #[error("cannot {action} {}", path.display())]
    Io {
        /// What was being done.
        action: &'static str,
        /// To what.
        path: PathBuf,
        /// The system's error.
        #[source]
        source: io::Error,
    },
    /// The rename that completes an atomic write failed.
    #[error("cannot rename {} to {}", from.display(), to.display())]
    Rename {
        /// The temporary.
        from: PathBuf,
        /// The target.
        to: PathBuf,
        /// The system's error.
        #[source]
        source: io::Error,
    },
    /// A system error met while listing a folder already opened.
    #[error(transparent)]
    System(#[from] io::Error),
    /// The manifest of a folder opened for a run could not be written.
    #[error("cannot write into {} (checked before any work)", folder.display())]
    Unwritable {
        /// The output folder.
        folder: PathBuf,
        /// Why.
        #[source]
        source: Box<OutputError>,
    },
    /// A manifest that is not one dem wrote.
    #[error("{} is damaged; remove the folder or choose another --out", path.display())]
    Damaged {
        /// The manifest file.
        path: PathBuf,
        /// What the RON reader found.
        #[source]
        source: Box<ron::error::SpannedError>,
    },
    /// A manifest could not be encoded.
    #[error(transparent)]
    Encode(#[from] ron::Error),
    /// The folder may not be used by this run: it holds other results, unknown files, or is being
    /// written by another run; the message says which and what to do.
    #[error("{0}")]
    Refused(String),
    /// A table value that is not finite (a NaN is never written as a result).
    #[error("refusing to write {}: row {row}, column `{column}` is not finite", path.display())]
    NotFinite {
        /// The CSV file.
        path: PathBuf,
        /// The row (0-based).
        row: usize,
        /// The column's name.
        column: String,
    },
    /// A chart that cannot be drawn (no drawable point, mismatched error bars, or the SVG backend's error).
    #[error("{0}")]
    Chart(String),
}

impl OutputError {
    /// `Io` for `action` on `path`: for `map_err`.
    pub fn io(action: &'static str, path: impl Into<PathBuf>) -> impl FnOnce(io::Error) -> Self {
        let path = path.into();
        move |source| OutputError::Io { action, path, source }
    }
}

/// The results of this crate.
pub type Result<T, E = OutputError> = std::result::Result<T, E>;
