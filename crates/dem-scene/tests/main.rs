//! The scenes' integration tests: one module per file, in one binary
//! (`cargo test -p dem-scene --test scene FILE::` runs one file): a binary per file would build the engine anew.

mod bond_breakage;
mod domain;
mod domain_general;
mod energy_books;
mod general_checkpoint;
mod general_scenes;
mod issue_11_images_of_the_new_time;
mod shear_calibration;
mod shear_checkpoint;
mod shear_flow;
mod two_rod_collision;
