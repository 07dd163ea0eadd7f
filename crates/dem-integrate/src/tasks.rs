//! Deterministic parallel work over disjoint ranges of spheres.
//!
//! Bonds of one rod, and the spheres of one clump, touch only that rod's spheres, which are stored
//! contiguously. [`Tasks`] cuts a list of items (bonds, clumps) into runs whose spheres lie in disjoint,
//! ascending ranges; [`Tasks::run`] hands each run its own mutable slices of the sphere arrays (split with
//! `split_at_mut`, no locks, no copies) and a result slot, and runs them in parallel. Within a run the items
//! are processed in order, so every sphere receives its loads in the same order as a serial pass would
//! give them, and the runs are fixed by the data alone: the result is bit-identical for any thread count.

/// Slices that can be cut at an index (`&mut [T]`, and tuples of them indexed alike).
pub(crate) trait SplitAt: Sized + Send {
    /// The part before index `at` (relative to the start of the view) and the rest.
    fn split_at_index(self, at: usize) -> (Self, Self);
}

impl<T: Send> SplitAt for &mut [T] {
    /// An empty view (the dampers' loads of undamped bonds) splits into two empty views.
    fn split_at_index(self, at: usize) -> (Self, Self) {
        if self.is_empty() { (self, &mut []) } else { self.split_at_mut(at) }
    }
}

impl<A: SplitAt, B: SplitAt> SplitAt for (A, B) {
    fn split_at_index(self, at: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split_at_index(at);
        let (b0, b1) = self.1.split_at_index(at);
        ((a0, b0), (a1, b1))
    }
}

/// One run of items: items `items.start..items.end`, touching only spheres from `first_sphere` up to the
/// next run's first sphere.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Task {
    /// The items of the run.
    pub items: std::ops::Range<usize>,
    /// The first sphere of the run's range.
    pub first_sphere: usize,
}

/// Runs of items over disjoint, ascending sphere ranges.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Tasks {
    tasks: Vec<Task>,
    /// How many items the runs cover.
    items: usize,
}

impl Tasks {
    /// Cuts items whose spheres span `spans[k] = (lowest, highest)` (inclusive) into runs of at least `grain`
    /// items, cutting only where every item before the cut lies below every item after it. Items in any
    /// other order still work: they form fewer runs, at worst one (a serial pass).
    pub fn new(spans: &[(usize, usize)], grain: usize) -> Self {
        let n = spans.len();
        let mut lowest_after = vec![usize::MAX; n + 1];
        for k in (0..n).rev() {
            lowest_after[k] = lowest_after[k + 1].min(spans[k].0);
        }
        let mut tasks = Vec::new();
        let (mut start, mut highest_before) = (0, 0);
        for k in 0..n {
            highest_before = highest_before.max(spans[k].1);
            let long_enough = k + 1 - start >= grain;
            if long_enough && k + 1 < n && highest_before < lowest_after[k + 1] {
                tasks.push(Task { items: start..k + 1, first_sphere: 0 });
                start = k + 1;
            }
        }
        if start < n {
            tasks.push(Task { items: start..n, first_sphere: 0 });
        }
        // A run's range starts at its lowest sphere (the first run at 0, so the view covers all spheres).
        for k in 1..tasks.len() {
            tasks[k].first_sphere = lowest_after[tasks[k].items.start];
        }
        Self { tasks, items: n }
    }

    /// Number of runs.
    pub fn len(&self) -> usize {
        self.tasks.len()
    }

    /// Whether the runs were cut for `items` items (else the caller cuts them again).
    pub fn cover(&self, items: usize) -> bool {
        self.items == items
    }

    /// Runs `work(task, spheres, items, slot)` for every run, in parallel: `spheres` is the run's part of
    /// the sphere-indexed view (its index `k` is sphere `task.first_sphere + k`), `items` its part of the
    /// item-indexed view (index `k` is item `task.items.start + k`) and `slot` its entry of `results`
    /// (`results.len()` must be [`Tasks::len`]).
    pub fn run<V, W, R, F>(&self, spheres: V, items: W, results: &mut [R], work: &F)
    where
        V: SplitAt,
        W: SplitAt,
        R: Send,
        F: Fn(&Task, V, W, &mut R) + Sync,
    {
        assert_eq!(results.len(), self.tasks.len(), "one result slot per task");
        if !self.tasks.is_empty() {
            run_tasks(&self.tasks, spheres, items, results, work);
        }
    }
}

fn run_tasks<V, W, R, F>(tasks: &[Task], spheres: V, items: W, results: &mut [R], work: &F)
where
    V: SplitAt,
    W: SplitAt,
    R: Send,
    F: Fn(&Task, V, W, &mut R) + Sync,
{
    if let [task] = tasks {
        work(task, spheres, items, &mut results[0]);
        return;
    }
    let middle = tasks.len() / 2;
    let (left_spheres, right_spheres) = spheres.split_at_index(tasks[middle].first_sphere - tasks[0].first_sphere);
    let (left_items, right_items) = items.split_at_index(tasks[middle].items.start - tasks[0].items.start);
    let (left_results, right_results) = results.split_at_mut(middle);
    rayon::join(
        || run_tasks(&tasks[..middle], left_spheres, left_items, left_results, work),
        || run_tasks(&tasks[middle..], right_spheres, right_items, right_results, work),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chains_are_cut_between_rods_and_a_tangle_is_one_run() {
        // Three rods of three spheres: bonds (0,1) (1,2) | (3,4) (4,5) | (6,7) (7,8).
        let chain = [(0, 1), (1, 2), (3, 4), (4, 5), (6, 7), (7, 8)];
        let tasks = Tasks::new(&chain, 2);
        let runs: Vec<_> = tasks.tasks.iter().map(|t| (t.items.clone(), t.first_sphere)).collect();
        assert_eq!(runs, vec![(0..2, 0), (2..4, 3), (4..6, 6)]);
        // A bond joining the first and the last rod ties everything into one run.
        let tangle = [(0, 1), (1, 8), (3, 4), (7, 8)];
        assert_eq!(Tasks::new(&tangle, 1).len(), 1);
    }

    #[test]
    fn every_sphere_gets_its_items_in_order_for_any_number_of_threads() {
        let spans: Vec<(usize, usize)> = (0..1000).map(|k| (k / 3 * 4, k / 3 * 4 + 2)).collect();
        let tasks = Tasks::new(&spans, 7);
        assert!(tasks.len() > 10);
        let run = |threads| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let mut order = vec![Vec::new(); 1400];
            let mut sums = vec![0.0; tasks.len()];
            pool.install(|| {
                let mut seen = vec![0_usize; spans.len()];
                let work = |task: &Task, view: &mut [Vec<usize>], items: &mut [usize], sum: &mut f64| {
                    for k in task.items.clone() {
                        view[spans[k].0 - task.first_sphere].push(k);
                        items[k - task.items.start] = k;
                        *sum += 0.1 * k as f64;
                    }
                };
                tasks.run(&mut order[..], &mut seen[..], &mut sums, &work);
                assert!(seen.iter().enumerate().all(|(k, &s)| k == s));
            });
            (order, sums)
        };
        let (order, sums) = run(1);
        for (k, span) in spans.iter().enumerate() {
            assert!(order[span.0].contains(&k));
        }
        assert!(order.iter().all(|items| items.is_sorted()));
        assert_eq!((order.clone(), sums.clone()), run(2));
        assert_eq!((order, sums), run(3));
    }
}
