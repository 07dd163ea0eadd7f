//! Domain decomposition: one simulation split over parts (MPI ranks, or threads in a test) that together
//! give the bits of the one-part run, for any number of parts.
//!
//! - [`Slabs`]: the cut (slabs across one axis, balanced by sphere count) and which bodies each part holds;
//! - [`split`]: a part cut out of the whole, in global order;
//! - [`PartState`] and [`assemble`]: what a part hands the others at a refresh, and the whole rebuilt;
//! - [`Distributed`]: a part stepping, exchanging ghosts and status, refreshing;
//! - [`Stepper`]: what a run loop steps, one part or many; [`install`]: the transport of a front end;
//! - [`Transport`]: the two collective operations it needs ([`InProcess`] threads here, MPI in `dem-mpi`).

mod distributed;
mod part_state;
mod slabs;
mod split;
mod stepper;
mod transport;

pub use distributed::{Distributed, DomainStats, ghost_range, initial_slabs};
pub use part_state::{PartState, assemble};
pub use slabs::{DomainError, Reach, Slabs};
pub use split::{PartMap, split};
pub use stepper::{Stepper, install, installed};
pub use transport::{Alone, InProcess, Transport};
