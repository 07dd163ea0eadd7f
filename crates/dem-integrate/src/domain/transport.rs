//! How the parts of a decomposed domain talk: a few collective operations, and an in-process transport (one
//! thread per part) that tests the decomposition without MPI. The MPI transport is `dem-mpi`'s.
//!
//! Every operation is collective: every part calls them in the same order, and each returns only when all
//! have contributed.

use std::sync::{Arc, Barrier, Mutex};

/// The messages a decomposed domain needs between its parts (ranks).
pub trait Transport {
    /// This part's index, `0..parts()`.
    fn rank(&self) -> usize;
    /// How many parts there are.
    fn parts(&self) -> usize;
    /// Every part's bytes, in rank order (this part's own included).
    fn all_gather(&self, mine: &[u8]) -> Vec<Vec<u8>>;
    /// Sends `outgoing[q]` to part `q` (this part's own entry is ignored) and returns what each part sent
    /// here (empty for this part).
    fn exchange(&self, outgoing: &[Vec<f64>]) -> Vec<Vec<f64>>;
    /// [`Transport::exchange`] of bytes (the bodies that move at a refresh).
    fn exchange_bytes(&self, outgoing: &[Vec<u8>]) -> Vec<Vec<u8>>;
    /// What a step needs after its drift, in one wait: sends `outgoing[q]` to each part `q` (this part's own
    /// entry and the empty ones are not sent) and fills `incoming[q]`, sized by the caller (both sides know
    /// the sizes from the cut: the ghost exchange of every step, fixed between refreshes), from each part;
    /// at the same time gathers `report` (the same number of values on every part) into `reports`, every
    /// part's in rank order (this part's own included). Only the parts with something to send or receive
    /// exchange messages, and no counts are exchanged first; the values land in the caller's buffers (this
    /// default, which a test transport may keep, allocates; the MPI transport only keeps a small vector of
    /// requests per neighbour). Collective.
    fn exchange_reporting(
        &self,
        outgoing: &[Vec<f64>],
        incoming: &mut [Vec<f64>],
        report: &[f64],
        reports: &mut [f64],
    ) {
        let bytes: Vec<u8> = report.iter().flat_map(|v| v.to_le_bytes()).collect();
        let gathered = self.all_gather(&bytes);
        assert!(gathered.iter().all(|r| r.len() == bytes.len()), "reports of other sizes");
        let values =
            gathered.iter().flat_map(|r| r.chunks_exact(8).map(|v| f64::from_le_bytes(v.try_into().expect("8 bytes"))));
        reports.iter_mut().zip(values).for_each(|(slot, value)| *slot = value);
        let received = self.exchange(outgoing);
        for (q, (buffer, message)) in incoming.iter_mut().zip(&received).enumerate() {
            assert_eq!(
                buffer.len(),
                message.len(),
                "part {}: the ghosts from part {q} are not the expected",
                self.rank()
            );
            buffer.copy_from_slice(message);
        }
    }
}

/// One part alone: nothing to exchange.
#[derive(Clone, Copy, Debug, Default)]
pub struct Alone;

impl Transport for Alone {
    fn rank(&self) -> usize {
        0
    }

    fn parts(&self) -> usize {
        1
    }

    fn all_gather(&self, mine: &[u8]) -> Vec<Vec<u8>> {
        vec![mine.to_vec()]
    }

    fn exchange(&self, outgoing: &[Vec<f64>]) -> Vec<Vec<f64>> {
        vec![Vec::new(); outgoing.len()]
    }

    fn exchange_bytes(&self, outgoing: &[Vec<u8>]) -> Vec<Vec<u8>> {
        vec![Vec::new(); outgoing.len()]
    }
}

/// What the threads of an [`InProcess`] transport share.
struct Shared {
    barrier: Barrier,
    gathered: Mutex<Vec<Vec<u8>>>,
    /// `mail[from][to]`.
    mail: Mutex<Vec<Vec<Vec<f64>>>>,
    /// `parcels[from][to]`.
    parcels: Mutex<Vec<Vec<Vec<u8>>>>,
}

/// Parts as threads of one process (for tests): [`InProcess::parts`] makes one handle per part.
#[derive(Clone)]
pub struct InProcess {
    rank: usize,
    parts: usize,
    shared: Arc<Shared>,
}

impl InProcess {
    /// One handle for each of `parts` parts, to be moved to one thread each.
    pub fn parts(parts: usize) -> Vec<InProcess> {
        let shared = Arc::new(Shared {
            barrier: Barrier::new(parts),
            gathered: Mutex::new(vec![Vec::new(); parts]),
            mail: Mutex::new(vec![vec![Vec::new(); parts]; parts]),
            parcels: Mutex::new(vec![vec![Vec::new(); parts]; parts]),
        });
        (0..parts).map(|rank| InProcess { rank, parts, shared: shared.clone() }).collect()
    }
}

impl InProcess {
    /// Leaves `outgoing[to]` in `boxes[self][to]`, waits for every part, and takes `boxes[from][self]`.
    fn post<T: Clone>(&self, boxes: &Mutex<Vec<Vec<Vec<T>>>>, outgoing: &[Vec<T>]) -> Vec<Vec<T>> {
        {
            let mut mail = boxes.lock().expect("a part panicked");
            for (to, message) in outgoing.iter().enumerate() {
                if to != self.rank {
                    mail[self.rank][to] = message.clone();
                }
            }
        }
        self.shared.barrier.wait();
        let received = {
            let mail = boxes.lock().expect("a part panicked");
            (0..self.parts)
                .map(|from| if from == self.rank { Vec::new() } else { mail[from][self.rank].clone() })
                .collect()
        };
        self.shared.barrier.wait();
        received
    }
}

impl Transport for InProcess {
    fn rank(&self) -> usize {
        self.rank
    }

    fn parts(&self) -> usize {
        self.parts
    }

    fn all_gather(&self, mine: &[u8]) -> Vec<Vec<u8>> {
        self.shared.gathered.lock().expect("a part panicked")[self.rank] = mine.to_vec();
        self.shared.barrier.wait();
        let all = self.shared.gathered.lock().expect("a part panicked").clone();
        // Nobody writes again before everyone has read.
        self.shared.barrier.wait();
        all
    }

    fn exchange(&self, outgoing: &[Vec<f64>]) -> Vec<Vec<f64>> {
        self.post(&self.shared.mail, outgoing)
    }

    fn exchange_bytes(&self, outgoing: &[Vec<u8>]) -> Vec<Vec<u8>> {
        self.post(&self.shared.parcels, outgoing)
    }
}
