//! `MPI_COMM_WORLD` as a [`Transport`].

use dem_integrate::domain::Transport;
use mpi::Count;
use mpi::datatype::{Partition, PartitionMut};
use mpi::environment::Universe;
use mpi::request::WaitGuard;
use mpi::topology::SimpleCommunicator;
use mpi::traits::*;

/// `MPI_COMM_WORLD` of an initialised MPI environment (finalised when dropped).
pub struct MpiTransport {
    world: SimpleCommunicator,
    _universe: Universe,
}

impl MpiTransport {
    /// Initialises MPI; `None` if it was initialised already.
    pub fn initialize() -> Option<MpiTransport> {
        let universe = mpi::initialize()?;
        Some(MpiTransport { world: universe.world(), _universe: universe })
    }

    /// Ends every rank of the job at once with `code` (after a rank's error has been printed), so that no
    /// rank waits for one that will never come.
    pub fn abort(&self, code: i32) -> ! {
        self.world.abort(code)
    }

    /// The name of the MPI library (e.g. "Open MPI v4.1.4 …").
    pub fn library_version() -> String {
        mpi::environment::library_version().unwrap_or_else(|_| "unknown MPI library".into())
    }
}

impl MpiTransport {
    /// `MPI_Alltoallv` of `outgoing[q]` to each part `q` (this rank's own entry is not sent).
    fn all_to_all<T: Equivalence + Copy + Default>(&self, outgoing: &[Vec<T>]) -> Vec<Vec<T>> {
        let (parts, rank) = (self.parts(), self.rank());
        let send_counts: Vec<Count> =
            outgoing.iter().enumerate().map(|(q, m)| if q == rank { 0 } else { count(m.len()) }).collect();
        let mut receive_counts = vec![0 as Count; parts];
        self.world.all_to_all_into(&send_counts[..], &mut receive_counts[..]);
        let flat: Vec<T> =
            outgoing.iter().enumerate().filter(|(q, _)| *q != rank).flat_map(|(_, m)| m.iter().copied()).collect();
        let send_displs = displacements(&send_counts);
        let receive_displs = displacements(&receive_counts);
        let total: usize = receive_counts.iter().map(|&c| c as usize).sum();
        let mut buffer = vec![T::default(); total];
        {
            let send = Partition::new(&flat[..], &send_counts[..], &send_displs[..]);
            let mut receive = PartitionMut::new(&mut buffer[..], &receive_counts[..], &receive_displs[..]);
            self.world.all_to_all_varcount_into(&send, &mut receive);
        }
        receive_counts
            .iter()
            .zip(&receive_displs)
            .map(|(&c, &d)| buffer[d as usize..(d + c) as usize].to_vec())
            .collect()
    }
}

/// Displacements of consecutive blocks of `counts`.
fn displacements(counts: &[Count]) -> Vec<Count> {
    counts
        .iter()
        .scan(0, |offset, &count| {
            let at = *offset;
            *offset += count;
            Some(at)
        })
        .collect()
}

fn count(len: usize) -> Count {
    Count::try_from(len).expect("an MPI message above 2^31 elements")
}

impl Transport for MpiTransport {
    fn rank(&self) -> usize {
        self.world.rank() as usize
    }

    fn parts(&self) -> usize {
        self.world.size() as usize
    }

    fn all_gather(&self, mine: &[u8]) -> Vec<Vec<u8>> {
        let parts = self.parts();
        let mut counts = vec![0 as Count; parts];
        self.world.all_gather_into(&count(mine.len()), &mut counts[..]);
        let displs = displacements(&counts);
        let total: usize = counts.iter().map(|&c| c as usize).sum();
        let mut buffer = vec![0u8; total];
        {
            let mut partition = PartitionMut::new(&mut buffer[..], &counts[..], &displs[..]);
            self.world.all_gather_varcount_into(mine, &mut partition);
        }
        counts.iter().zip(&displs).map(|(&c, &d)| buffer[d as usize..(d + c) as usize].to_vec()).collect()
    }

    fn exchange(&self, outgoing: &[Vec<f64>]) -> Vec<Vec<f64>> {
        self.all_to_all(outgoing)
    }

    fn exchange_bytes(&self, outgoing: &[Vec<u8>]) -> Vec<Vec<u8>> {
        self.all_to_all(outgoing)
    }

    /// The ghosts point to point with the neighbours only (`MPI_Irecv` of each expected message,
    /// `MPI_Isend` of each non-empty one: no collective over every rank, so a step's exchange costs the
    /// messages of its neighbours) and `MPI_Iallgather` of the reports, posted together and waited for
    /// together: one wait per step for both.
    fn exchange_reporting(
        &self,
        outgoing: &[Vec<f64>],
        incoming: &mut [Vec<f64>],
        report: &[f64],
        reports: &mut [f64],
    ) {
        mpi::request::scope(|scope| {
            let gather = self.world.immediate_all_gather_into(scope, report, reports);
            self.post_and_wait(scope, outgoing, incoming);
            gather.wait();
        });
    }
}

impl MpiTransport {
    /// Posts `MPI_Irecv` into each non-empty buffer of `incoming` and `MPI_Isend` of each non-empty message
    /// of `outgoing`, and waits for all of them.
    fn post_and_wait<'a, Sc: mpi::request::Scope<'a> + Copy>(
        &self,
        scope: Sc,
        outgoing: &'a [Vec<f64>],
        incoming: &'a mut [Vec<f64>],
    ) {
        let rank = self.rank();
        let mut receives = Vec::new();
        for (q, buffer) in incoming.iter_mut().enumerate().filter(|(_, b)| !b.is_empty()) {
            let from = self.world.process_at_rank(q as i32);
            let expected = buffer.len();
            receives.push((q, expected, from.immediate_receive_into_with_tag(scope, &mut buffer[..], GHOST_TAG)));
        }
        let mut sends = Vec::new();
        for (q, message) in outgoing.iter().enumerate().filter(|(q, m)| *q != rank && !m.is_empty()) {
            let to = self.world.process_at_rank(q as i32);
            sends.push(WaitGuard::from(to.immediate_send_with_tag(scope, &message[..], GHOST_TAG)));
        }
        for (q, expected, request) in receives {
            let received = request.wait().count(f64::equivalent_datatype());
            // Both sides build their lists from the same cut: another size is a bug, never input.
            assert_eq!(received as usize, expected, "rank {rank}: the ghosts from rank {q} are not the expected");
        }
    }
}

/// The tag of the ghost exchange's messages (no other point-to-point message is sent).
const GHOST_TAG: mpi::Tag = 17;
