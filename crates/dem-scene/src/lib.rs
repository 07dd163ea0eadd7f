//! General scenes, beside the paper's studies: rods of any length (one sphere: a sphere) from generators —
//! placed at random without overlap in a region, on a lattice, or read from a CSV of centres and axes —
//! rigid or flexible per kind; boundaries open, periodic or Lees–Edwards, per axis; walls from parry shapes (half-space, box, cylinder,
//! drum, triangle mesh from OBJ/STL), fixed or moving, each with its own contact material; gravity; and the
//! outputs and measurements a researcher asks for (energy history, wall forces, snapshots, packing
//! fraction, dynamic angle of repose, the stress of a periodic box).
//!
//! The scene is plain serde data ([`GeneralScene`]); running it ([`run_general`]) is generic over the
//! contact and bond laws, like the studies. The stability map of a free vibrating rod
//! ([`stability_map`]) is here too: a study the CLI only writes out.

pub mod measure;
pub mod placement;
pub mod run;
pub mod scene;
pub mod stability_map;
pub mod wall_spec;

pub use measure::{angle_of_repose, packing_fraction};
pub use placement::{Placement, place_kind};
pub use run::{GeneralError, GeneralResult, GeneralSample, general_simulation, run_general};
pub use scene::{AxisBoundary, Boundaries, GeneralScene, Measurement, ParticleKind};
pub use wall_spec::{WallShapeSpec, WallSpec};
