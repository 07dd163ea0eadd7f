//! Shards of a sweep: `--shard k/n` runs the k-th of n parts of the case list. The parts balance the
//! plan's estimated seconds by greedy longest-processing-time: cases in order of decreasing cost (ties in
//! case order), each to the part with the least cost so far (ties to the lowest part). The partition depends
//! on the sweep file only (the plan's costs), so every machine computes the same one; every case is in
//! exactly one part, and no part's cost exceeds another's by more than the largest case's cost.

use crate::cases::Outcomes;
use crate::error::Result;
use dem_files::FilePlan;
use dem_scene::{Cost, RunPlan};
use std::fmt;
use std::path::Path;
use std::str::FromStr;

/// Part `index` (1-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which part, 1 to `count`.
    pub index: usize,
    /// How many parts.
    pub count: usize,
}

impl Shard {
    /// The name of this part in an output folder: `shard-K-of-N`.
    pub fn name(&self) -> String {
        format!("shard-{}-of-{}", self.index, self.count)
    }

    /// The case indices (into `costs`, in increasing order) of this part.
    pub fn cases(&self, costs: &[f64]) -> Vec<usize> {
        let owner = partition(costs, self.count);
        (0..costs.len()).filter(|&k| owner[k] == self.index - 1).collect()
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// A shard and its cases (indices into the sweep's case list).
pub struct Part {
    /// Which shard.
    pub shard: Shard,
    /// Its cases, in increasing order.
    pub cases: Vec<usize>,
}

impl Part {
    /// The cases of `shard` of the sweep planned in `plan`.
    pub fn of(shard: Shard, plan: &FilePlan) -> Self {
        let costs = plan.seconds();
        Self { shard, cases: shard.cases(&costs) }
    }

    /// Reports the shard's outcomes (kept in `out`), failing if a case failed.
    pub fn report<T>(&self, outcomes: &Outcomes<T>, out: &Path) -> Result<()> {
        println!(
            "shard {}: {} of its {} cases finished, kept in {}",
            self.shard,
            outcomes.finished().count(),
            self.cases.len(),
            out.join("cases").display()
        );
        outcomes.failures()
    }
}

/// What `dem sweep --plan` prints: every case of `plan` (or `shard`'s) with its index and estimated cost,
/// and the total.
pub fn listing(plan: &FilePlan, origin: &str, shard: Option<Shard>) -> String {
    let selected: Vec<usize> = match shard {
        None => (0..plan.cases.len()).collect(),
        Some(shard) => Part::of(shard, plan).cases,
    };
    let mut text = match shard {
        None => format!("{origin}: {} cases\n", selected.len()),
        Some(shard) => {
            format!("{origin}, shard {shard}: {} of {} cases\n", selected.len(), plan.cases.len())
        }
    };
    let line = |plan: &Result<RunPlan, String>| match plan {
        Ok(plan) => format!("dt {:.3e} s, {}", plan.time_step, plan.cost_text()),
        Err(why) => format!("CANNOT RUN: {why}"),
    };
    for &k in &selected {
        let (case, plan) = &plan.cases[k];
        text.push_str(&format!("  {k:03} {case}: {}\n", line(plan)));
    }
    let total = selected
        .iter()
        .filter_map(|&k| plan.cases[k].1.as_ref().ok().map(|p| p.cost))
        .reduce(Cost::then)
        .unwrap_or(Cost::of(0.0, 0.0));
    match shard {
        None => text.push_str(&format!("in all: {total}")),
        Some(shard) => text.push_str(&format!("shard {shard}, in all: {total}")),
    }
    text
}

/// Why `--shard` was refused.
#[derive(Debug, PartialEq, Eq)]
pub struct ShardError(String);

impl fmt::Display for ShardError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "--shard {}: expected K/N with 1 <= K <= N (e.g. 2/4)", self.0)
    }
}

impl std::error::Error for ShardError {}

impl FromStr for Shard {
    type Err = ShardError;
    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let refuse = || ShardError(text.to_string());
        let (index, count) = text.split_once('/').ok_or_else(refuse)?;
        let index: usize = index.trim().parse().map_err(|_| refuse())?;
        let count: usize = count.trim().parse().map_err(|_| refuse())?;
        if index == 0 || index > count {
            return Err(refuse());
        }
        Ok(Self { index, count })
    }
}

/// The part (0-based) of each case of cost `costs[k]`, over `parts` parts. A cost that is not a finite
/// number >= 0 counts as 0 (the plan refuses such cases before any work).
pub fn partition(costs: &[f64], parts: usize) -> Vec<usize> {
    let cost = |k: usize| if costs[k].is_finite() && costs[k] > 0.0 { costs[k] } else { 0.0 };
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| cost(b).total_cmp(&cost(a)).then(a.cmp(&b)));
    let mut load = vec![0.0_f64; parts.max(1)];
    let mut owner = vec![0; costs.len()];
    for k in order {
        let lightest = (0..load.len()).min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b))).unwrap_or(0);
        owner[k] = lightest;
        load[lightest] += cost(k);
    }
    owner
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn shard_arguments_are_k_of_n_with_k_from_1_to_n() {
        assert_eq!("2/4".parse(), Ok(Shard { index: 2, count: 4 }));
        assert_eq!("1/1".parse(), Ok(Shard { index: 1, count: 1 }));
        for bad in ["0/2", "3/2", "2", "a/2", "1/0", "-1/2", ""] {
            let error = bad.parse::<Shard>().unwrap_err().to_string();
            assert_eq!(error, format!("--shard {bad}: expected K/N with 1 <= K <= N (e.g. 2/4)"));
        }
    }

    #[test]
    fn equal_costs_are_dealt_round_robin_in_case_order() {
        assert_eq!(partition(&[1.0; 5], 2), vec![0, 1, 0, 1, 0]);
        let second = Shard { index: 2, count: 2 };
        assert_eq!(second.cases(&[1.0; 5]), vec![1, 3]);
    }

    #[test]
    fn the_longest_cases_are_placed_first() {
        // Costs 1, 1, 2: the 2 goes first and the two 1s join the other part, loads 2 and 2 (dealt in case
        // order they would be 3 and 1).
        assert_eq!(partition(&[1.0, 1.0, 2.0], 2), vec![1, 1, 0]);
    }

    proptest! {
        /// Every case is in exactly one part, the partition is the same when computed again, and the parts'
        /// costs differ by at most the largest case's cost.
        #[test]
        fn parts_cover_every_case_once_and_balance_within_the_largest_case(
            costs in prop::collection::vec(0.0..1.0e4_f64, 0..60),
            parts in 1usize..9,
        ) {
            let owner = partition(&costs, parts);
            prop_assert_eq!(&owner, &partition(&costs, parts));
            let shards: Vec<Vec<usize>> =
                (1..=parts).map(|index| Shard { index, count: parts }.cases(&costs)).collect();
            let mut all: Vec<usize> = shards.concat();
            all.sort_unstable();
            prop_assert_eq!(all, (0..costs.len()).collect::<Vec<_>>());
            let loads: Vec<f64> = shards.iter().map(|s| s.iter().map(|&k| costs[k]).sum()).collect();
            let largest = costs.iter().copied().fold(0.0, f64::max);
            let (lo, hi) = loads.iter().fold((f64::INFINITY, 0.0_f64), |(lo, hi), &l| (lo.min(l), hi.max(l)));
            // The sums are of at most 60 values below 1e4: 1e-9 relative covers their round-off.
            prop_assert!(hi - lo <= largest * (1.0 + 1e-9) + 1e-9, "loads {:?}, largest case {}", loads, largest);
        }
    }
}
