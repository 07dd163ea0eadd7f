//! The geometry's integration tests: one module per file, in one binary
//! (`cargo test -p dem-geometry --test geometry FILE::` runs one file): a binary per file would build the engine anew.

mod mesh_files;
mod neighbour_search;
