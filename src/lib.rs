//! Facade of the engine: re-exports the layers.
pub use dem_bond as bond;
pub use dem_contact as contact;
pub use dem_core as core;
pub use dem_geometry as geometry;
pub use dem_integrate as integrate;
pub use dem_scene as scene;
pub use dem_shear as shear;
