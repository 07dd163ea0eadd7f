//! The MPI transport of a decomposed domain: [`dem_integrate::domain::Transport`]'s two collectives over
//! `MPI_COMM_WORLD` (rsmpi over the system's MPI library, OpenMPI on Debian), and the abort that ends the
//! whole job when one rank fails.
//!
//! `all_gather` is `MPI_Allgather` of the byte counts then `MPI_Allgatherv` of the bytes; `exchange` is
//! `MPI_Alltoall` of the counts then `MPI_Alltoallv` of the values. Both are deterministic: what arrives
//! does not depend on timing.
//!
//! Without the `mpi` feature the crate is empty, so that the workspace builds on a machine without MPI.

#[cfg(feature = "mpi")]
mod transport;
#[cfg(feature = "mpi")]
pub use transport::MpiTransport;
