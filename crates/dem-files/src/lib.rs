//! The files `dem` reads, as a library: scene files (RON, every value validated, errors at their line and
//! column), sweeps over their fields, checkpoints of shear flows, the one dispatch from the laws a scene
//! names to the monomorphised run ([`with_laws`]), and the plan of a file (every check before a first step,
//! and its estimated cost). It runs nothing itself beyond a plan and writes only checkpoints; running a
//! sweep's cases is `dem-batch`'s.
//!
//! A scene read and planned:
//!
//! ```
//! let file = dem_files::parse(dem_files::DEFAULT_SCENE, "two_rod_collision.ron")?;
//! let plan = dem_files::plan(&file, dem_files::DEFAULT_SCENE, "two_rod_collision.ron")?;
//! plan.runnable()?;
//! let [(case, Ok(run))] = plan.cases.as_slice() else { panic!("one case") };
//! assert_eq!(case, "collision");
//! assert!(run.time_step > 0.0 && run.cost.seconds > 0.0);
//! # Ok::<(), dem_files::FileError>(())
//! ```

pub mod checkpoint;
mod error;
pub mod field_sweep;
pub mod general_plan;
pub mod input;
pub mod laws;
mod memory;
pub mod plan;
pub mod ron_tree;
pub mod scene;

pub use error::{FileError, Result};
pub use input::{SceneFile, load, parse};
pub use laws::{WithLaws, with_laws};
pub use memory::memory_limit;
pub use plan::{FilePlan, load_planned, plan};
pub use scene::{DEFAULT_SCENE, SingleScene, folder_of, read};
