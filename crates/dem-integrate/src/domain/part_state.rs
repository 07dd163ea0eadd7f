//! What a part hands the others when the whole is read (a sample, a snapshot, a checkpoint): the present
//! state of its own bodies, bonds, touching pairs and clumps in global indices, its spheres' wall
//! histories, and its share of the ledger and of the walls' sums. Every part assembles the whole from all
//! of them ([`assemble`]) onto the whole last assembled, whose constant data (radii, masses, bond
//! constants, body ranges) no step changes.

use super::split::PartMap;
use crate::checkpoint::Checkpoint;
use crate::clump::{Clump, Clumps};
use crate::contacts::ContactRecord;
use crate::energy::LedgerSums;
use crate::wall_state::WallsCheckpoint;
use dem_core::{ExactSum, Quat, Vec3};
use serde::{Deserialize, Serialize};

/// One part's own state, in global indices.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PartState<H, B> {
    /// Global index of each own sphere, ascending.
    pub spheres: Vec<u32>,
    /// Their positions, velocities, spins, orientations, forces and torques.
    pub position: Vec<Vec3>,
    pub velocity: Vec<Vec3>,
    pub angular_velocity: Vec<Vec3>,
    pub orientation: Vec<Quat>,
    pub force: Vec<Vec3>,
    pub torque: Vec<Vec3>,
    /// Their dampers' loads of the last evaluation (empty without dampers).
    pub damper_force: Vec<Vec3>,
    pub damper_torque: Vec<Vec3>,
    /// Global index of each own bond, with its state and whether it broke.
    pub bonds: Vec<u32>,
    pub bond_states: Vec<B>,
    pub bond_broken: Vec<bool>,
    /// The dampers' pending work of the own rods.
    pub damper_jump_work: ExactSum,
    /// Touching pairs whose first sphere is own, in global indices, with their history and record.
    pub pairs: Vec<(u32, u32)>,
    pub history: Vec<H>,
    pub records: Vec<ContactRecord>,
    /// The own clumps (global body index).
    pub clumps: Vec<Clump>,
    /// The part's share of the ledger.
    pub ledger: LedgerSums,
    /// The part's share of the walls' sums and the wall histories of its own spheres, in global indices.
    pub walls: WallsCheckpoint,
}

impl<H: Clone, B: Clone> PartState<H, B> {
    /// The own state of a part's checkpoint `part` (with its map) and the touching records of its last
    /// evaluation.
    pub fn of<S>(part: &Checkpoint<S, H, B>, map: &PartMap, records: &[ContactRecord]) -> Self {
        let s = &part.world.spheres;
        let own: Vec<usize> = (0..s.len()).filter(|&k| map.owned[k]).collect();
        let pick = |values: &[Vec3]| own.iter().map(|&k| values[k]).collect::<Vec<Vec3>>();
        let global = |k: u32| map.sphere[k as usize];
        let damped = !part.bonds.damper_force.is_empty();
        let mut state = PartState {
            spheres: own.iter().map(|&k| map.sphere[k]).collect(),
            position: pick(&s.position),
            velocity: pick(&s.velocity),
            angular_velocity: pick(&s.angular_velocity),
            orientation: own.iter().map(|&k| s.orientation[k]).collect(),
            force: pick(&s.force),
            torque: pick(&s.torque),
            damper_force: if damped { pick(&part.bonds.damper_force) } else { Vec::new() },
            damper_torque: if damped { pick(&part.bonds.damper_torque) } else { Vec::new() },
            bonds: Vec::new(),
            bond_states: Vec::new(),
            bond_broken: Vec::new(),
            damper_jump_work: part.bonds.damper_jump_work.clone(),
            pairs: Vec::new(),
            history: Vec::new(),
            records: Vec::new(),
            clumps: Vec::new(),
            ledger: part.ledger.clone(),
            walls: part.walls.relabelled(|k| map.owned[k as usize].then(|| global(k))),
        };
        for (k, &(i, _)) in part.bonds.pairs.iter().enumerate() {
            if map.owned[i as usize] {
                state.bonds.push(map.bond[k]);
                state.bond_states.push(part.bonds.states[k].clone());
                state.bond_broken.push(part.bonds.broken[k]);
            }
        }
        for (&(i, j), h) in part.contacts.pairs.iter().zip(&part.contacts.history) {
            if map.owned[i as usize] {
                state.pairs.push((global(i), global(j)));
                state.history.push(h.clone());
            }
        }
        for record in records.iter().filter(|r| map.owned[r.i as usize]) {
            state.records.push(record.relabelled(global(record.i), global(record.j)));
        }
        for clump in &part.clumps.list {
            if map.owned[part.world.bodies.list[clump.body].first] {
                let mut clump = clump.clone();
                clump.body = map.body[clump.body] as usize;
                state.clumps.push(clump);
            }
        }
        state
    }
}

/// The whole at present: `template` (the whole last assembled) with every part's own state written in,
/// the touching pairs, records and clumps merged in global order, the ledger added. Returns the whole and
/// its touching records.
pub fn assemble<S: Clone, H: Clone, B: Clone>(
    template: &Checkpoint<S, H, B>,
    parts: &[PartState<H, B>],
    time: f64,
    step: u64,
    space: S,
) -> (Checkpoint<S, H, B>, Vec<ContactRecord>) {
    let mut whole = template.clone();
    whole.world.time = time;
    whole.world.step = step;
    whole.world.space = space;
    let s = &mut whole.world.spheres;
    let mut ledger = LedgerSums::default();
    let mut jump = ExactSum::new();
    let (mut pairs, mut records, mut clumps) = (Vec::new(), Vec::new(), Vec::new());
    for part in parts {
        for (k, &g) in part.spheres.iter().enumerate() {
            let g = g as usize;
            s.position[g] = part.position[k];
            s.velocity[g] = part.velocity[k];
            s.angular_velocity[g] = part.angular_velocity[k];
            s.orientation[g] = part.orientation[k];
            s.force[g] = part.force[k];
            s.torque[g] = part.torque[k];
            if !part.damper_force.is_empty() {
                whole.bonds.damper_force[g] = part.damper_force[k];
                whole.bonds.damper_torque[g] = part.damper_torque[k];
            }
        }
        for (k, &b) in part.bonds.iter().enumerate() {
            whole.bonds.states[b as usize] = part.bond_states[k].clone();
            whole.bonds.broken[b as usize] = part.bond_broken[k];
        }
        jump.merge(&part.damper_jump_work);
        pairs.extend(part.pairs.iter().copied().zip(part.history.iter().cloned()));
        records.extend(part.records.iter().copied());
        clumps.extend(part.clumps.iter().cloned());
        ledger.merge(&part.ledger);
    }
    pairs.sort_by_key(|(pair, _)| *pair);
    records.sort_by_key(|r| (r.i, r.j));
    clumps.sort_by_key(|c: &Clump| c.body);
    whole.contacts.pairs = pairs.iter().map(|(pair, _)| *pair).collect();
    whole.contacts.history = pairs.into_iter().map(|(_, h)| h).collect();
    whole.clumps = Clumps::with_list(clumps);
    whole.bonds.damper_jump_work = jump;
    whole.ledger = ledger;
    whole.walls = WallsCheckpoint::merged(parts.iter().map(|p| &p.walls));
    (whole, records)
}
