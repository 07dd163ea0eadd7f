//! The batch runner's integration tests: one module per file, in one binary
//! (`cargo test -p dem-batch --test batch FILE::` runs one file): a binary per file would build the engine anew.

mod common;

mod general_replicas;
mod replicas;
mod slurm_run;
