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
    /// [`Transport::exchange`] where both sides know the sizes: `expected[q]` values come from part `q`
    /// (none from this part). Only the parts with something to send or receive exchange messages, and no
    /// counts are exchanged first: the ghost exchange of every step, whose sizes are fixed between refreshes.
    /// Collective among the parts that exchange.
    fn exchange_expecting(&self, outgoing: &[Vec<f64>], expected: &[usize]) -> Vec<Vec<f64>> {
        let incoming = self.exchange(outgoing);
        debug_assert!(incoming.iter().zip(expected).all(|(m, &n)| m.len() == n), "an exchange of other sizes");
        incoming
    }
    /// [`Transport::exchange_expecting`] and, at the same time, a gather of a report of the same number of
    /// values from every part (`report.len()` on each): returns what came from each part and every part's
    /// report, in rank order (this part's own included). What a step needs after its drift, in one wait
    /// instead of a gather and an exchange one after the other. Collective.
    fn exchange_reporting(
        &self,
        outgoing: &[Vec<f64>],
        expected: &[usize],
        report: &[f64],
    ) -> (Vec<Vec<f64>>, Vec<f64>) {
        let bytes: Vec<u8> = report.iter().flat_map(|v| v.to_le_bytes()).collect();
        let reports = self.all_gather(&bytes);
        assert!(reports.iter().all(|r| r.len() == bytes.len()), "reports of other sizes");
        let reports = reports
            .iter()
            .flat_map(|r| r.chunks_exact(8).map(|v| f64::from_le_bytes(v.try_into().expect("8 bytes"))))
            .collect();
        (self.exchange_expecting(outgoing, expected), reports)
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
