//! The file readers' tests: one module per file, in one binary
//! (`cargo test -p dem-files --test files FILE::` runs one file).

mod checkpoint_seal;
mod configs;
mod parser_fuzz;
mod plan_replicas;
mod ron_tree;
mod scene_errors;
