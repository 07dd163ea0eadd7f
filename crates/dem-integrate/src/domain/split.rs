//! A part cut out of the whole: the bodies it needs (its own, whole, and of the others the spheres that
//! follow their owners into it, in ascending global order, so that every local index order is the global
//! one), the touching pairs among them with their
//! history, the bonds and clumps of its own bodies and their spheres' wall histories (a ghost is never
//! integrated and touches no wall: its owner's state overwrites it every step), and the maps back to global
//! indices and to the other parts.
//!
//! Because local order is global order, the part's neighbour list holds its pairs in global pair order and
//! each owned sphere sums its loads in the order the whole would: the part's owned spheres get the bits of
//! the one-part run.

use super::cut::{Cut, Reach};
use crate::bonds::BondsCheckpoint;
use crate::checkpoint::Checkpoint;
use crate::clump::Clumps;
use crate::contacts::ContactsCheckpoint;
use crate::energy::LedgerSums;
use crate::world::World;
use dem_core::{Bodies, Body, BodyKind, ExactSum, Spheres};
use dem_geometry::{CellGrid, Space};

/// Where a part's spheres, bodies and bonds are in the whole, and what it exchanges with the other parts.
#[derive(Clone, Debug, Default)]
pub struct PartMap {
    /// Global index of each local sphere.
    pub sphere: Vec<u32>,
    /// Global index of each local body.
    pub body: Vec<u32>,
    /// Global index of each local bond.
    pub bond: Vec<u32>,
    /// Whether each local sphere is this part's own (not a ghost).
    pub owned: Vec<bool>,
    /// Per part: the local spheres of this part that are ghosts there, ascending.
    pub sends: Vec<Vec<u32>>,
    /// Per part: the local ghosts that part owns, ascending.
    pub receives: Vec<Vec<u32>>,
    /// Per part: how many spheres it owns (the balance of the cut).
    pub own_per_part: Vec<usize>,
    /// The grid of the cut: each axis cut (0 x, 1 y, 2 z) with its parts ([`Grid`](super::cut::Grid)).
    pub grid: Vec<(usize, usize)>,
}

/// Cuts part `rank` out of `whole` with `cut`. The running sums of the ledger (and the dampers' pending
/// work) go to part 0 alone, so that the parts' sums add up to the whole's.
pub fn split<S: Space + Clone, H: Clone + Default, B: Clone>(
    whole: &Checkpoint<S, H, B>,
    cut: &Cut,
    rank: usize,
) -> (Checkpoint<S, H, B>, PartMap) {
    let world = &whole.world;
    let (needed, owner, reach) = cut.assign(world);
    let parts = needed.len();
    let mine = &needed[rank];
    let mut own_per_part = vec![0; parts];
    for (b, body) in world.bodies.list.iter().enumerate() {
        own_per_part[owner[b]] += body.count;
    }
    let n = world.spheres.len();
    // Global sphere -> local sphere (u32::MAX: not here).
    let mut local_sphere = vec![u32::MAX; n];
    let mut map = PartMap { own_per_part, grid: cut.grid.axes.clone(), ..PartMap::default() };
    // The ghost spheres this part holds: those that follow their owners into it, within reach of one of its
    // own (the rest can touch none of them before the next refresh).
    let sphere_owner = |s: usize| owner[world.spheres.body[s] as usize];
    let follows = followers(world, &reach, cut.reach, &sphere_owner, parts);
    let mut follows_here = vec![false; n];
    follows.iter().filter(|&&(_, q)| q as usize == rank).for_each(|&(s, _)| follows_here[s as usize] = true);
    let mut spheres = Spheres::with_capacity(mine.iter().map(|&b| world.bodies.list[b].count).sum());
    let mut bodies = Bodies::default();
    let g = &world.spheres;
    for &b in mine {
        let body = &world.bodies.list[b];
        let own = owner[b] == rank;
        // A ghost has no clump here (its owner integrates it): in the part it is a body without bonds, which
        // touches others as the rigid body does (the same body mass, no contact within itself), and it holds
        // only its spheres that follow.
        let kind = if own { body.kind } else { BodyKind::Flexible };
        let held: Vec<usize> = body.spheres().filter(|&s| own || follows_here[s]).collect();
        if held.is_empty() {
            continue;
        }
        let local_body = bodies.list.len();
        let mass = (!own).then(|| body.mass(&world.spheres));
        bodies.list.push(Body { first: spheres.len(), count: held.len(), kind, mass });
        map.body.push(b as u32);
        for s in held {
            local_sphere[s] = spheres.len() as u32;
            map.sphere.push(s as u32);
            map.owned.push(own);
            spheres.position.push(g.position[s]);
            spheres.velocity.push(g.velocity[s]);
            spheres.angular_velocity.push(g.angular_velocity[s]);
            spheres.orientation.push(g.orientation[s]);
            spheres.radius.push(g.radius[s]);
            spheres.mass.push(g.mass[s]);
            spheres.inertia.push(g.inertia[s]);
            spheres.force.push(g.force[s]);
            spheres.torque.push(g.torque[s]);
            spheres.body.push(local_body as u32);
        }
    }
    // Exchange lists: my own spheres that part q needs, and my ghosts that part p owns, in global order.
    let here = |s: usize| Some(local_sphere[s]).filter(|&k| k != u32::MAX);
    (map.sends, map.receives) = exchange_lists(&follows, &sphere_owner, rank, parts, &here);
    let local = |s: u32| local_sphere[s as usize];
    let bonds = &whole.bonds;
    let mut part_bonds = BondsCheckpoint {
        pairs: Vec::new(),
        properties: Vec::new(),
        states: Vec::new(),
        broken: Vec::new(),
        damper_force: Vec::new(),
        damper_torque: Vec::new(),
        damper_jump_work: if rank == 0 { bonds.damper_jump_work.clone() } else { ExactSum::new() },
    };
    // Only the own rods' bonds: a ghost is moved by its owner's state alone, never by its own loads.
    let own_sphere = |s: u32| owner[world.spheres.body[s as usize] as usize] == rank;
    for (k, &(i, j)) in bonds.pairs.iter().enumerate() {
        if own_sphere(i) {
            map.bond.push(k as u32);
            part_bonds.pairs.push((local(i), local(j)));
            part_bonds.properties.push(bonds.properties[k]);
            part_bonds.states.push(bonds.states[k].clone());
            part_bonds.broken.push(bonds.broken[k]);
        }
    }
    if !bonds.damper_force.is_empty() {
        part_bonds.damper_force = map.sphere.iter().map(|&s| bonds.damper_force[s as usize]).collect();
        part_bonds.damper_torque = map.sphere.iter().map(|&s| bonds.damper_torque[s as usize]).collect();
    }
    let contacts = &whole.contacts;
    let mut part_contacts = ContactsCheckpoint {
        skin: contacts.skin,
        self_contact: contacts.self_contact,
        pairs: Vec::new(),
        history: Vec::new(),
    };
    for (&(i, j), h) in contacts.pairs.iter().zip(&contacts.history) {
        if local(i) != u32::MAX && local(j) != u32::MAX {
            part_contacts.pairs.push((local(i), local(j)));
            part_contacts.history.push(h.clone());
        }
    }
    let mut local_body = vec![usize::MAX; world.bodies.list.len()];
    for (k, &b) in map.body.iter().enumerate() {
        local_body[b as usize] = k;
    }
    let clumps = whole
        .clumps
        .list
        .iter()
        .filter(|c| owner[c.body] == rank)
        .map(|c| {
            let mut clump = c.clone();
            clump.body = local_body[c.body];
            clump
        })
        .collect();
    let ledger = if rank == 0 { whole.ledger.clone() } else { LedgerSums::default() };
    // The walls' sums go to part 0 alone too; each part keeps the wall histories of its own spheres.
    let walls = whole.walls.relabelled(|s| own_sphere(s).then(|| local(s)));
    let walls = if rank == 0 { walls } else { walls.without_sums() };
    let mut guard = whole.guard;
    // The parts' own guards look for non-finite states only; the energy bound is checked on the whole.
    guard.energy_growth_factor = None;
    let part = Checkpoint {
        world: World {
            spheres,
            bodies,
            space: world.space.clone(),
            time: world.time,
            step: world.step,
            gravity: world.gravity,
        },
        bonds: part_bonds,
        contacts: part_contacts,
        clumps: Clumps::with_list(clumps),
        time_step: whole.time_step,
        guard,
        initial_total: whole.initial_total,
        loads_ready: whole.loads_ready,
        ledger,
        walls,
    };
    (part, map)
}

/// The exchange lists of part `rank` (see [`PartMap`]) from the `followers` of the spheres of a world (the
/// whole, or the part itself), each sphere's owner given by `owner` and its index in the part by `local`.
/// Every follower of part `q` is within its reach, so a part finds all of its own followers among the
/// spheres it holds.
pub(super) fn exchange_lists(
    followers: &[(u32, u32)],
    owner: &impl Fn(usize) -> usize,
    rank: usize,
    parts: usize,
    local: &impl Fn(usize) -> Option<u32>,
) -> (Vec<Vec<u32>>, Vec<Vec<u32>>) {
    let (mut sends, mut receives) = (vec![Vec::new(); parts], vec![Vec::new(); parts]);
    // Ascending by sphere, so each list is ascending.
    for &(s, q) in followers {
        let (s, q) = (s as usize, q as usize);
        let Some(k) = local(s) else { continue };
        if owner(s) == rank {
            sends[q].push(k);
        } else if q == rank {
            receives[owner(s)].push(k);
        }
    }
    (sends, receives)
}

/// Which spheres follow their owners into which other parts, as ascending `(sphere, part)`: sphere `s`
/// follows into part `q` when one of `q`'s own spheres is closer than `r_s + r_o + margin` (through periodic
/// and sheared faces), `margin = reach - 2 r_max`, the most the two can close in before the next refresh.
/// Only spheres within the reach of another part's box ([`Reach::covers`]) can; the pairs among them are
/// found on a cell grid. If the grid cannot be built, every sphere within the reach of another part's box follows.
pub(super) fn followers<S: Space>(
    world: &World<S>,
    reach: &Reach,
    range: f64,
    owner: &impl Fn(usize) -> usize,
    parts: usize,
) -> Vec<(u32, u32)> {
    let g = &world.spheres;
    let covered = |s: usize| (0..parts).filter(move |&q| q != owner(s) && reach.covers(q, &g.position[s]));
    let candidates: Vec<usize> = (0..g.len()).filter(|&s| covered(s).next().is_some()).collect();
    let positions: Vec<_> = candidates.iter().map(|&s| g.position[s]).collect();
    let radii: Vec<f64> = candidates.iter().map(|&s| g.radius[s]).collect();
    let margin = range - 2.0 * g.max_radius();
    let mut grid = CellGrid::new();
    let mut found = Vec::new();
    if grid.build(&world.space, &positions, &radii, range).is_err() {
        return candidates.iter().flat_map(|&s| covered(s).map(move |q| (s as u32, q as u32))).collect();
    }
    let candidate_owner: Vec<usize> = candidates.iter().map(|&s| owner(s)).collect();
    let may_touch = |i: usize, j: usize| candidate_owner[i] != candidate_owner[j];
    grid.pairs_within(&world.space, &positions, &radii, margin, may_touch, &mut found);
    let mut followers: Vec<(u32, u32)> = found
        .iter()
        .flat_map(|&(i, j)| {
            let (a, b) = (candidates[i as usize], candidates[j as usize]);
            [(a as u32, owner(b) as u32), (b as u32, owner(a) as u32)]
        })
        .collect();
    followers.sort_unstable();
    followers.dedup();
    followers
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_core::Vec3;
    use dem_geometry::PeriodicBox;

    /// The grid finds exactly the followers a search of every pair would: sphere `s` follows into part `q`
    /// when an own sphere of `q` is closer than `r_s + r_o + margin`, through the periodic faces too.
    #[test]
    fn followers_are_the_spheres_within_reach_of_another_part_s_own() {
        let mut state = 0x2545_f491_u64;
        let mut random = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let (mut spheres, mut bodies) = (Spheres::with_capacity(600), Bodies::default());
        for _ in 0..600 {
            let body = bodies.push(1, BodyKind::Rigid);
            let radius = 0.4e-3 + 0.2e-3 * random();
            spheres.push(Vec3::new(random(), random(), random()) * 0.02, radius, 2500.0, body);
        }
        let world = World::new(spheres, bodies, PeriodicBox::new(Vec3::repeat(0.02)).unwrap());
        let range = 2.0 * world.spheres.max_radius() + world.spheres.max_radius();
        // Slabs (2, 3 parts), a grid of 3 x 2 and one of 4 x 2 (the cube's cheapest).
        for parts in [2, 3, 6, 8] {
            let cut = Cut::balanced(&world, parts, range).unwrap();
            assert_eq!(cut.parts(), parts);
            let (_, owner, reach) = cut.assign(&world);
            let found = followers(&world, &reach, range, &|s| owner[s], parts);
            let (g, margin) = (&world.spheres, range - 2.0 * world.spheres.max_radius());
            let mut expected = Vec::new();
            for s in 0..g.len() {
                for q in (0..parts).filter(|&q| q != owner[s]) {
                    let near = |o: usize| {
                        let distance = world.space.displacement(&g.position[s], &g.position[o]).norm();
                        owner[o] == q && distance < g.radius[s] + g.radius[o] + margin
                    };
                    if (0..g.len()).any(near) {
                        expected.push((s as u32, q as u32));
                    }
                }
            }
            assert!(!expected.is_empty() && expected.len() < g.len(), "{parts} parts: {} followers", expected.len());
            assert_eq!(found, expected, "{parts} parts");
        }
    }
}
