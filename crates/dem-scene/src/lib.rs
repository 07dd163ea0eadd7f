//! Scenes, their generators and the studies built on them; the CLI only reads files and writes results.
//!
//! - **General scenes** ([`GeneralScene`], [`run_general`]): rods of any length (one sphere: a sphere)
//!   placed at random without overlap, on a lattice or from a CSV of centres and axes, rigid or flexible per
//!   kind; boundaries open, periodic or Lees–Edwards, per axis; walls from parry shapes (half-space, box,
//!   cylinder, drum, triangle mesh from OBJ/STL), fixed or moving, each with its own contact material;
//!   gravity; energy history, wall forces, snapshots, packing fraction, dynamic angle of repose and the
//!   stress of a periodic box.
//! - **The paper's studies**: the two-rod collision and its COR ([`collision`], [`restitution`]), the
//!   shear flow in a Lees–Edwards cell ([`shear_scene`], [`shear_cell`], checkpoints in [`shear_state`] and
//!   [`shear_checkpoint`], the benchmark scene in [`shear_bench`]), and the stability map of a free
//!   vibrating rod ([`stability_map`]).
//! - What every scene kind shares: rods ([`rods`], [`rod_model`]), the seeds of replicas ([`replicas`]), the contact law a file composes
//!   ([`law_choice`]), the cost estimate and plan ([`budget`]) and the errors ([`scene_error`]).
//!
//! Scene descriptions are plain serde data; building and running one is generic over the contact and bond
//! laws, so a researcher's own law runs through the same path as the built-in ones.

pub mod budget;
pub mod cell_placement;
pub mod collision;
pub mod general_checkpoint;
mod general_sample;
pub mod general_state;
pub mod impact_range;
pub mod law_choice;
pub mod measure;
pub mod placement;
pub mod replicas;
pub mod restitution;
pub mod rod_model;
pub mod rods;
pub mod run;
pub mod scene;
pub mod scene_error;
pub mod shear_bench;
pub mod shear_cell;
pub mod shear_checkpoint;
mod shear_sample;
pub mod shear_scene;
pub mod shear_state;
pub mod stability_map;
pub mod wall_spec;

pub use budget::{BudgetError, Cost, RunPlan};
pub use collision::{
    CALIBRATION_RUNS, CollisionError, CollisionResult, CollisionScene, EnergySample, build_collision,
    calibrate_contact_damping, collision_simulation, run_collision,
};
pub use general_checkpoint::{check_general_checkpoint, resume_general_watched};
pub use general_state::{GeneralCheckpoint, GeneralSpace, NoCheckpoints, SaveGeneral, WithSpace, with_space};
pub use law_choice::{ContactLawChoice, DampingChoice, NormalChoice, TangentialChoice};
pub use measure::{angle_of_repose, packing_fraction};
pub use placement::{Placement, place_kind};
pub use restitution::RestitutionMeter;
pub use rod_model::{BondLawChoice, EverySample, Observer, RodModel, Unwatched, Watch};
pub use rods::{RodGeometry, push_rod};
pub use run::{
    EverySphereSample, GeneralError, GeneralResult, GeneralSample, SphereWatch, SpheresUnwatched, general_simulation,
    run_general, run_general_checkpointed, run_general_watched,
};
pub use scene::{AxisBoundary, Boundaries, GeneralScene, Measurement, ParticleKind};
pub use scene_error::SceneError;
pub use shear_bench::{ShearBench, bench_shear_cell};
pub use shear_cell::{
    ShearCellResult, build_shear_cell, run_shear_cell, run_shear_cell_watched, run_shear_cell_with_checkpoints,
    shear_cell_simulation,
};
pub use shear_checkpoint::{check_shear_checkpoint, resume_shear_cell, resume_shear_cell_watched};
pub use shear_scene::{BoxEdges, SaveError, ShearCellError, ShearCellScene};
pub use shear_state::{SaveCheckpoint, ShearCheckpoint};
pub use wall_spec::{WallShapeSpec, WallSpec};
