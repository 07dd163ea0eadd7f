//! The `dem` command's integration tests (each runs the binary): one module per file, in one binary
//! (`cargo test -p dem-cli --test cli FILE::` runs one file): a binary per file would build the engine anew.

mod common;

mod bad_inputs;
mod contact_laws;
mod field_sweeps;
mod general_scene;
mod kill_and_resume;
mod output_folders;
mod run_slurm;
mod shards;
mod snapshot_series;
mod sweep_cases;
