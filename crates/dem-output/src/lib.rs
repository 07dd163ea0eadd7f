//! What `dem` writes, and how: every file atomically (a reader never sees half of one), into an output
//! folder that one run owns at a time (locked, with a manifest of what it wrote), as CSV tables, SVG charts,
//! VTK snapshots (XML PolyData series with a ParaView collection, or legacy ASCII) and pictures of a
//! scene. This crate knows no batch and no scene file; it draws what a run
//! hands it.
//!
//! A CSV table written atomically (a NaN is refused, never written):
//!
//! ```
//! let folder = std::env::temp_dir().join(format!("dem-output-doc-{}", std::process::id()));
//! let table = folder.join("results.csv");
//! dem_output::write_csv(&table, &["time_s", "energy"], &[vec![0.0, 1.0], vec![0.5, 0.25]])?;
//! assert_eq!(std::fs::read_to_string(&table)?, "time_s,energy\n0e0,1e0\n5e-1,2.5e-1\n");
//! assert!(dem_output::write_csv(&table, &["time_s"], &[vec![f64::NAN]]).is_err());
//! # std::fs::remove_dir_all(&folder)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod chart;
mod error;
mod lock;
mod message;
pub mod output;
pub mod pvd;
pub mod scene_picture;
pub mod snapshots;
pub mod vtk;
pub mod vtp;

pub use chart::{Chart, Curve, SeriesLabelPosition, draw};
pub use error::{OutputError, Result};
pub use lock::OutputLock;
pub use message::message;
pub use output::{Manifest, OutputFolder, Reuse, digest, manifests, write_atomically, write_csv};
pub use snapshots::{SnapshotFormat, Snapshots};
