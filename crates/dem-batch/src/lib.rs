//! Running scene files, as a library: one scene to its output folder (a two-rod collision, a shear flow,
//! a general scene), or a sweep's cases side by side, each kept on disk the moment it finishes
//! ([`cases`]), a scene's replicas ([`replica_run`], [`general_replicas`]), in cost-balanced shards
//! ([`shard`]) merged afterwards ([`merge`]) or submitted as a SLURM job array ([`slurm`]; one scene on MPI
//! ranks as one SLURM job: [`slurm_run`]), and the sweep's results table, charts and summary
//! ([`sweep_results`]). The files are read and planned by `dem-files`; what is written goes through
//! `dem-output`.
//!
//! A sweep run from Rust: two impact speeds of the embedded two-rod collision, each case's outputs in
//! `OUT/cases/NNN/`, then `OUT/results.csv`:
//!
//! ```
//! use dem_files::{DEFAULT_SCENE, SceneFile, parse, plan};
//! let text = format!("Sweep((base: {DEFAULT_SCENE}, cases: [Zip([(\"impact_speed\", [0.5, 1.0])])]))");
//! let file = parse(&text, "speeds.ron")?;
//! let planned = plan(&file, &text, "speeds.ron")?;
//! let refused: Vec<Option<String>> = planned.cases.iter().map(|(_, p)| p.as_ref().err().cloned()).collect();
//! let SceneFile::Sweep(sweep) = file else { unreachable!("a sweep") };
//! let out = std::env::temp_dir().join(format!("dem-batch-doc-{}", std::process::id()));
//! dem_batch::sweep_results::run(&sweep, &refused, &out, None)?;
//! let table = std::fs::read_to_string(out.join("results.csv"))?;
//! assert_eq!(table.lines().count(), 3, "{table}");
//! assert!(table.lines().skip(1).all(|row| row.ends_with(",done")), "{table}");
//! # std::fs::remove_dir_all(&out)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod cases;
pub mod collision_run;
mod error;
pub mod general_replicas;
pub mod general_run;
pub mod merge;
pub mod replica_run;
pub mod replica_set;
pub mod shard;
pub mod shear_files;
pub mod shear_run;
pub mod slurm;
pub mod slurm_run;
pub mod stability_run;
pub mod sweep_results;

pub use error::{BatchError, Result};
pub use shard::{Part, Shard};
