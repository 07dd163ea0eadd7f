//! The space a scene lives in and the search for sphere pairs that may touch.
//!
//! - [`Space`]: open box, fully periodic box, sheared periodic (Lees–Edwards) box and a box open or
//!   periodic per axis ([`AxisBox`], optionally sliding across y), behind one trait
//!   that gives the minimum-image displacement of a pair, its image index, the velocity jump of that
//!   image and the wrapping of a position and velocity. Every use of a pair goes through
//!   [`Space::minimum_image`].
//! - [`CellGrid`] and [`VerletList`]: a uniform cell grid and a Verlet neighbour list with a skin, rebuilt
//!   only when accumulated displacements (and the change of the image shift) could let a contact be missed.
//! - [`walls`]: walls of the shapes of [`wall_shape`] (half-space, box, cylinder, drum, triangle mesh from
//!   [`mesh_file`]), placed and moved by [`wall_motion`], and a sphere's contact with them.
//! - [`shapes`]: parry `Ball`/`Aabb` for spheres, cells and the domain; the glam ↔ nalgebra edge.

pub mod axis_box;
pub mod grid;
pub mod mesh_file;
pub mod open;
pub mod periodic;
pub mod shapes;
pub mod sheared;
pub mod space;
pub mod verlet;
pub mod wall_motion;
pub mod wall_shape;
pub mod walls;

pub use axis_box::AxisBox;
pub use grid::{CellGrid, brute_force_pairs};
pub use mesh_file::{MeshError, TriangleMesh};
pub use open::OpenSpace;
pub use periodic::PeriodicBox;
pub use sheared::ShearedBox;
pub use space::{GeometryError, PairImage, SlidingImages, Space};
pub use verlet::{SkinProbe, VerletList};
pub use wall_motion::{WallMotion, WallPose};
pub use wall_shape::{LocalContact, WallShape};
pub use walls::{Wall, WallContact, WallError};
