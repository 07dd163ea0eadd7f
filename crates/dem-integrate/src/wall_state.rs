//! A simulation's walls as data, for a checkpoint: what the walls remember (the tangential history of each
//! touching (sphere, wall) pair, the work they have done so far) and what they received in the last
//! evaluation. The walls themselves (shapes, motions, laws) are code and scene: a resumed simulation attaches
//! them again ([`crate::Simulation::with_walls`]), and they take their state back from here, so that a run
//! with frictional walls resumes bit for bit.
//!
//! A history is kept as the bytes of its law's `History` (postcard), because the sets of one simulation may
//! hold laws of several types; only pairs whose history differs from the default (untouched) one are kept.

use crate::wall_load::WallLoadSums;
use dem_core::ExactSum;
use serde::{Deserialize, Serialize};

/// The tangential history of one (sphere, wall) pair.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WallHistory {
    /// The sphere.
    pub sphere: u32,
    /// The wall, within its set.
    pub wall: u32,
    /// Its law's history, as postcard bytes.
    pub history: Vec<u8>,
}

/// One set of walls: each wall's sums of the last evaluation, and the histories of its pairs, ascending by
/// (sphere, wall).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WallGroupCheckpoint {
    /// Each wall's sums of the last evaluation.
    pub loads: Vec<WallLoadSums>,
    /// The histories that are not the default one.
    pub history: Vec<WallHistory>,
}

/// Every set of walls of a simulation, in the order attached, and the work the walls have done.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WallsCheckpoint {
    /// Work done on the spheres by moving walls so far, J.
    pub work: ExactSum,
    /// The sets.
    pub groups: Vec<WallGroupCheckpoint>,
}

impl WallsCheckpoint {
    /// Whether there is nothing (no sets, no work): a simulation without walls.
    pub fn is_empty(&self) -> bool {
        self.groups.is_empty() && self.work.is_zero()
    }

    /// The same state with every sphere renamed by `rename` (`None`: the pair is dropped), for a part cut
    /// out of a whole or handed back to it; the histories stay ascending when `rename` keeps order.
    pub fn relabelled(&self, rename: impl Fn(u32) -> Option<u32>) -> WallsCheckpoint {
        let groups = self
            .groups
            .iter()
            .map(|group| WallGroupCheckpoint {
                loads: group.loads.clone(),
                history: group
                    .history
                    .iter()
                    .filter_map(|h| rename(h.sphere).map(|sphere| WallHistory { sphere, ..h.clone() }))
                    .collect(),
            })
            .collect();
        WallsCheckpoint { work: self.work.clone(), groups }
    }

    /// The same state without its sums (work and loads zero), for every part but one of a cut: the parts'
    /// sums then add up to the whole's.
    pub fn without_sums(&self) -> WallsCheckpoint {
        let groups = self
            .groups
            .iter()
            .map(|group| WallGroupCheckpoint {
                loads: vec![WallLoadSums::default(); group.loads.len()],
                history: group.history.clone(),
            })
            .collect();
        WallsCheckpoint { work: ExactSum::new(), groups }
    }

    /// The parts' states merged: sums added, histories joined in ascending (sphere, wall) order.
    pub fn merged<'a>(parts: impl IntoIterator<Item = &'a WallsCheckpoint>) -> WallsCheckpoint {
        let mut whole = WallsCheckpoint::default();
        for part in parts {
            whole.work.merge(&part.work);
            if whole.groups.len() < part.groups.len() {
                whole.groups.resize_with(part.groups.len(), Default::default);
            }
            for (into, from) in whole.groups.iter_mut().zip(&part.groups) {
                if into.loads.len() < from.loads.len() {
                    into.loads.resize_with(from.loads.len(), Default::default);
                }
                into.loads.iter_mut().zip(&from.loads).for_each(|(a, b)| a.merge(b));
                into.history.extend(from.history.iter().cloned());
            }
        }
        for group in &mut whole.groups {
            group.history.sort_by_key(|h| (h.sphere, h.wall));
        }
        whole
    }

    /// The first history naming a sphere at or past `spheres`, as a message.
    pub fn check(&self, spheres: usize) -> Result<(), String> {
        for (g, group) in self.groups.iter().enumerate() {
            if let Some(h) = group.history.iter().find(|h| h.sphere as usize >= spheres) {
                return Err(format!("walls: set {g} keeps a history of sphere {} of {spheres}", h.sphere));
            }
            if !group.history.windows(2).all(|w| (w[0].sphere, w[0].wall) < (w[1].sphere, w[1].wall)) {
                return Err(format!("walls: the histories of set {g} are not in ascending (sphere, wall) order"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part(spheres: &[u32], work: f64) -> WallsCheckpoint {
        let history = spheres.iter().map(|&sphere| WallHistory { sphere, wall: 1, history: vec![7] }).collect();
        let mut loads = vec![WallLoadSums::default(); 2];
        loads[1].work.add(work);
        loads[1].touching = spheres.len() as u32;
        WallsCheckpoint { work: ExactSum::of(work), groups: vec![WallGroupCheckpoint { loads, history }] }
    }

    #[test]
    fn parts_merge_into_ascending_histories_and_added_sums() {
        let whole = WallsCheckpoint::merged(&[part(&[4, 9], 0.25), part(&[1, 6], 0.5)]);
        let order: Vec<u32> = whole.groups[0].history.iter().map(|h| h.sphere).collect();
        assert_eq!(order, [1, 4, 6, 9]);
        assert_eq!(whole.work.value(), 0.75);
        assert_eq!(whole.groups[0].loads[1].touching, 4);
        assert!(whole.check(10).is_ok());
        assert!(whole.check(9).is_err());
    }

    #[test]
    fn a_cut_keeps_the_sums_once_and_renames_the_spheres() {
        let whole = part(&[2, 5, 8], 1.0);
        let renamed = whole.relabelled(|s| (s != 5).then_some(s / 2));
        let order: Vec<u32> = renamed.groups[0].history.iter().map(|h| h.sphere).collect();
        assert_eq!(order, [1, 4]);
        let others = whole.without_sums();
        assert!(others.work.is_zero() && others.groups[0].loads.iter().all(|l| l.work.is_zero()));
        assert_eq!(WallsCheckpoint::merged(&[whole.clone(), others]).work.value(), whole.work.value());
    }
}
