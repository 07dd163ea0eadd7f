//! The bond laws' integration tests: one module per file, in one binary
//! (`cargo test -p dem-bond --test bond FILE::` runs one file): a binary per file would build the engine anew.

mod common;

mod balance_and_symmetry;
mod beam;
mod breakage;
mod energy;
mod lanes;
mod rigid_motion;
mod time_step;
