//! Domain decomposition: one simulation split over parts (MPI ranks, or threads in a test) that together
//! give the bits of the one-part run, for any number of parts.
//!
//! - [`Cut`]: the cut (a grid of boxes with the least boundary area, balanced by sphere count level by level)
//!   and which bodies each part holds;
//! - [`split`]: a part cut out of the whole, in global order;
//! - `migrate`: a refresh, each part's own bodies sent to the parts that need them under a new cut;
//! - [`PartState`] and [`assemble`]: what a part hands the others when the whole is read, and the whole;
//! - [`Distributed`]: a part stepping, exchanging ghosts and status, refreshing;
//! - [`Stepper`]: what a run loop steps, one part or many, and samples ([`PartSum`]: summed part by part);
//!   [`install`]: the transport of a front end;
//! - [`Transport`]: the three collective operations it needs ([`InProcess`] threads here, MPI in `dem-mpi`).

mod cut;
mod distributed;
mod migrate;
mod part_state;
mod part_sum;
mod refresh_watch;
mod split;
mod status;
mod stepper;
mod transport;

pub use cut::{BINS, Census, Cut, DomainError, Extents, Grid, LEAST_BINS, Reach, Span};
pub use distributed::{Distributed, DomainStats, ghost_range, initial_cut};
pub use part_state::{PartState, assemble};
pub use part_sum::PartSum;
pub use split::{PartMap, split};
pub use stepper::{Stepper, install, installed};
pub use transport::{Alone, InProcess, Transport};
