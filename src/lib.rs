//! Facade of the engine: re-exports the layers, from the physics up to the files, batch runs and outputs
//! of the `dem` command.
pub use dem_batch as batch;
pub use dem_bond as bond;
pub use dem_contact as contact;
pub use dem_core as core;
pub use dem_files as files;
pub use dem_geometry as geometry;
pub use dem_integrate as integrate;
pub use dem_output as output;
pub use dem_scene as scene;
pub use dem_shear as shear;
