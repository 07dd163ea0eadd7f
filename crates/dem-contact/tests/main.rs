//! The contact laws' integration tests: one module per file, in one binary
//! (`cargo test -p dem-contact --test contact FILE::` runs one file): a binary per file would build the engine anew.

mod impacts;
mod properties;
mod tangential;
