//! Scenes and analysis: rods built from spheres, the two-rod collision study, the Lees–Edwards driver of a
//! sheared box, and what is measured (energies, restitution), plus VTK snapshots for ParaView.
//!
//! Scene descriptions are plain serde structs (the CLI reads them from RON files); building and running a
//! scene is generic over the contact and bond laws, so a researcher's own law runs through the same path.

pub mod budget;
pub mod collision;
pub mod kinetic_theory;
pub mod law_choice;
pub mod lees_edwards;
pub mod placement;
pub mod restitution;
pub mod rod_model;
pub mod rods;
pub mod scene_error;
pub mod shear_averages;
pub mod shear_bench;
pub mod shear_cell;
pub mod shear_checkpoint;
pub mod shear_scene;
pub mod shear_state;
pub mod statistics;
pub mod stress;

pub use budget::{BudgetError, Cost, RunPlan};
pub use collision::{
    CALIBRATION_RUNS, CollisionError, CollisionResult, CollisionScene, EnergySample, build_collision,
    calibrate_contact_damping, collision_simulation, run_collision,
};
pub use kinetic_theory::{SimpleShearTheory, lun_simple_shear};
pub use law_choice::{ContactLawChoice, DampingChoice, NormalChoice, TangentialChoice};
pub use lees_edwards::LeesEdwards;
pub use restitution::RestitutionMeter;
pub use rod_model::{BondLawChoice, Observer, RodModel};
pub use rods::{RodGeometry, push_rod};
pub use scene_error::SceneError;
pub use shear_averages::{ShearAverages, ShearSample, WorkBalance};
pub use shear_bench::{ShearBench, bench_shear_cell};
pub use shear_cell::{
    ShearCellResult, build_shear_cell, run_shear_cell, run_shear_cell_with_checkpoints, shear_cell_simulation,
};
pub use shear_checkpoint::{check_shear_checkpoint, resume_shear_cell};
pub use shear_scene::{BoxEdges, SaveError, ShearCellError, ShearCellScene};
pub use shear_state::{SaveCheckpoint, ShearCheckpoint};
pub use statistics::Estimate;
pub use stress::{ShearFrame, SphereVirial, StressTensor, rod_stress, sphere_virial};
