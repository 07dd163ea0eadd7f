//! The stepper's integration tests: one module per file, in one binary
//! (`cargo test -p dem-integrate --test integrate FILE::` runs one file): a binary per file would build the
//! engine anew.

mod support;

mod batched_run;
mod bond_law_dashpot;
mod checkpoint;
mod clump;
mod contact_stability;
mod determinism;
mod domain_refresh;
mod energy;
mod fields;
mod flexible_vs_rigid;
mod gravity;
mod stability;
mod timestep;
mod timestep_for_law;
mod walls_balance;
mod walls_bounce;
mod walls_checkpoint;
mod walls_drum;
mod walls_resting;
mod walls_rolling;
mod walls_timestep;
