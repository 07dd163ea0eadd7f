//! A refresh that moves only what must move, in work and memory of one part's bodies (O(N/P)), not the
//! whole's:
//!
//! 1. a census of the parts' own spheres, in small gathers: their extent on each axis (the grid of parts),
//!    per axis of the grid the spheres per bin along it in each box cut so far ([`Census`](super::cut::Census): where to cut),
//!    then the box spanned by each new part's own spheres ([`Reach`]: which bodies each part needs);
//! 2. each part sends each of its own bodies with its spheres' state and its touching pairs' history to
//!    every part that needs it under the new cut: to its new owner whole, with its bonds, clump and wall
//!    histories ([`Ownership`]), and to each part within whose reach some of its spheres lie those spheres
//!    only, with the body's mass (one `MPI_Alltoallv`);
//! 3. each part builds its new part from what it received, in global order, keeping of the ghost spheres
//!    only those that follow their owners (within reach of one of its own: the rest can touch none of them
//!    before the next refresh).
//!
//! The part built is the one [`split`](super::split) would cut from the assembled whole with the same
//! cut, but for the running sums (the ledger, the dampers' pending work, the walls' sums), which each part
//! keeps: they are exact sums ([`dem_core::ExactSum`]), so the parts' still add up to the whole's bits.

use super::cut::{Cut, DomainError, Extents, Grid, Reach, Span};
use super::split::{PartMap, exchange_lists, followers};
use super::transport::Transport;
use crate::bonds::BondsCheckpoint;
use crate::checkpoint::Checkpoint;
use crate::clump::{Clump, Clumps};
use crate::contacts::ContactsCheckpoint;
use crate::wall_state::{WallGroupCheckpoint, WallHistory, WallsCheckpoint};
use crate::world::World;
use dem_bond::BondProperties;
use dem_core::{Bodies, Body, BodyKind, Quat, Spheres, Vec3};
use dem_geometry::Space;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// One sphere as it travels: its state, its constants and its dampers' last loads (zero without dampers).
#[derive(Clone, Debug, Serialize, Deserialize)]
struct SphereParcel {
    position: Vec3,
    velocity: Vec3,
    angular_velocity: Vec3,
    orientation: Quat,
    radius: f64,
    mass: f64,
    inertia: f64,
    force: Vec3,
    torque: Vec3,
    damper_force: Vec3,
    damper_torque: Vec3,
}

/// One bond as it travels: its global index, its spheres (global), its constants, state and whether it broke.
type BondParcel<B> = (u32, (u32, u32), BondProperties, B, bool);

/// What the new owner of a body takes over besides its spheres.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Ownership<B> {
    bonds: Vec<BondParcel<B>>,
    clump: Option<Clump>,
    /// Per set of walls, the histories of the body's spheres (global sphere indices), ascending.
    walls: Vec<Vec<WallHistory>>,
}

/// One body as its owner hands it to a part that needs it.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Parcel<H, B> {
    /// Global indices of the body and of its first sphere.
    body: u32,
    first: u32,
    kind: BodyKind,
    /// The part that owns the body under the new cut.
    owner: u32,
    /// The whole body's mass, kg.
    mass: f64,
    /// Whether the bonds have dampers (their loads are kept per sphere).
    damped: bool,
    /// Where only some of the body's spheres travel (to a part that holds them as ghosts), their places in
    /// it (sphere `first + k`), ascending; empty: all.
    held: Vec<u32>,
    spheres: Vec<SphereParcel>,
    /// The touching pairs whose first sphere is the body's, in global indices, with their history.
    pairs: Vec<((u32, u32), H)>,
    /// For the body's new owner only.
    ownership: Option<Ownership<B>>,
}

impl<H, B> Parcel<H, B> {
    /// The parcel with only the spheres whose global index `keep` takes (a ghost's); `None` if none is left.
    fn keeping(mut self, keep: impl Fn(u32) -> bool) -> Option<Self> {
        if self.ownership.is_some() {
            return Some(self);
        }
        let kept: Vec<bool> = (0..self.spheres.len()).map(|k| keep(self.sphere_id(k))).collect();
        self.held = (0..kept.len()).filter(|&k| kept[k]).map(|k| self.sphere_id(k) - self.first).collect();
        let mut keep_next = kept.iter();
        self.spheres.retain(|_| *keep_next.next().expect("a flag per sphere"));
        (!self.spheres.is_empty()).then_some(self)
    }

    /// The global index of the parcel's `k`-th sphere.
    fn sphere_id(&self, k: usize) -> u32 {
        self.first + self.held.get(k).copied().unwrap_or(k as u32)
    }
}

/// What a refresh did, for the part's counters.
pub(super) struct Migrated<S, H, B> {
    pub part: Checkpoint<S, H, B>,
    pub map: PartMap,
    /// Bytes this part sent (census and bodies) and the messages.
    pub bytes: u64,
    pub messages: u64,
}

/// Gathers `mine` from every part, in rank order, read back with postcard.
fn gather<T: Serialize + DeserializeOwned, P: Transport + ?Sized>(
    transport: &P,
    mine: &T,
    bytes: &mut u64,
) -> Result<Vec<T>, DomainError> {
    let encoded = postcard::to_stdvec(mine).expect("a census serialises");
    *bytes += encoded.len() as u64 * (transport.parts() as u64 - 1);
    transport
        .all_gather(&encoded)
        .iter()
        .enumerate()
        .map(|(rank, b)| postcard::from_bytes(b).map_err(|e| DomainError::Message { rank, reason: e.to_string() }))
        .collect()
}

/// Cuts the domain afresh from the parts' census and moves the bodies (collective: see the module header).
/// `part` is this part's present state with its `map`; `reach` the ghost range.
pub(super) fn migrate<S, H, B, P>(
    part: &Checkpoint<S, H, B>,
    map: &PartMap,
    reach: f64,
    transport: &P,
) -> Result<Migrated<S, H, B>, DomainError>
where
    P: Transport + ?Sized,
    S: Space + Clone,
    H: Clone + Default + Serialize + DeserializeOwned,
    B: Clone + Serialize + DeserializeOwned,
{
    let (rank, parts) = (transport.rank(), transport.parts());
    let world = &part.world;
    let bodies = &world.bodies.list;
    let own: Vec<usize> = (0..bodies.len()).filter(|&b| map.owned[bodies[b].first]).collect();
    let mut bytes = 0;
    // 1. The census: extents, counts per bin, the new parts' spans and sizes.
    let own_positions = own.iter().flat_map(|&b| bodies[b].spheres()).map(|s| &world.spheres.position[s]);
    let mut extents = Extents::of(own_positions);
    gather(transport, &extents, &mut bytes)?.iter().for_each(|e| extents.merge(e));
    let grid = Grid::plan(&world.space, &extents, parts, reach)?;
    let periods = world.space.periodic_lengths();
    let cut = Cut::by_levels(grid, &extents, periods, reach, |above, mut census| {
        let mut whole = census.clone();
        census.count(world, own.iter().copied(), above);
        gather(transport, &census, &mut bytes)?.iter().for_each(|c| whole.merge(c));
        Ok(whole)
    })?;
    let owner_of = |b: usize| cut.owner(&world.spheres.position[bodies[b].first]);
    let mut spans = vec![(Span::EMPTY, 0u64); parts];
    for &b in &own {
        let span = &mut spans[owner_of(b)];
        span.0.merge(&Cut::span_of(world, b));
        span.1 += bodies[b].count as u64;
    }
    let mut whole_spans = vec![(Span::EMPTY, 0u64); parts];
    for theirs in gather(transport, &spans, &mut bytes)? {
        for (into, from) in whole_spans.iter_mut().zip(&theirs) {
            into.0.merge(&from.0);
            into.1 += from.1;
        }
    }
    let own_per_part: Vec<usize> = whole_spans.iter().map(|s| s.1 as usize).collect();
    let reach = Reach::of_spans(&cut, whole_spans.iter().map(|s| s.0).collect());
    // 2. The own bodies to the parts that need them.
    let mut outgoing: Vec<Vec<Parcel<H, B>>> = (0..parts).map(|_| Vec::new()).collect();
    let packer = Packer::new(part, map);
    for &b in &own {
        let new_owner = owner_of(b);
        let all = |_: usize| true;
        let mut whole = packer.parcel(b, new_owner, &all);
        whole.ownership = Some(packer.ownership(b));
        outgoing[new_owner].push(whole);
        for q in (0..parts).filter(|&q| q != new_owner) {
            let covered = |s: usize| reach.covers(q, &world.spheres.position[s]);
            if bodies[b].spheres().any(covered) {
                outgoing[q].push(packer.parcel(b, new_owner, &covered));
            }
        }
    }
    let mine = std::mem::take(&mut outgoing[rank]);
    let encoded: Vec<Vec<u8>> = outgoing
        .iter()
        .map(
            |parcels| {
                if parcels.is_empty() { Vec::new() } else { postcard::to_stdvec(parcels).expect("bodies serialise") }
            },
        )
        .collect();
    bytes += encoded.iter().map(|e| e.len() as u64).sum::<u64>();
    let messages =
        (parts as u64 - 1) * (2 + cut.grid.axes.len() as u64) + encoded.iter().filter(|e| !e.is_empty()).count() as u64;
    let mut received = mine;
    for (from, message) in transport.exchange_bytes(&encoded).iter().enumerate() {
        if !message.is_empty() {
            let parcels: Vec<Parcel<H, B>> = postcard::from_bytes(message)
                .map_err(|e| DomainError::Message { rank: from, reason: e.to_string() })?;
            received.extend(parcels);
        }
    }
    // 3. The new part, in global order.
    received.sort_unstable_by_key(|p| p.body);
    let (mut built, mut map) = build(part, &received, &cut, &reach, rank, own_per_part.clone());
    // Only the ghost spheres that follow are kept: the part is built again without the others.
    let mut follows: Vec<u32> = map.receives.iter().flatten().map(|&k| map.sphere[k as usize]).collect();
    if follows.len() < map.owned.iter().filter(|own| !**own).count() {
        follows.sort_unstable();
        let kept: Vec<Parcel<H, B>> =
            received.into_iter().filter_map(|p| p.keeping(|s| follows.binary_search(&s).is_ok())).collect();
        (built, map) = build(part, &kept, &cut, &reach, rank, own_per_part);
    }
    let part = built;
    Ok(Migrated { part, map, bytes, messages })
}

/// Packs the own bodies of a part: its touching pairs, bonds and clumps found per body once.
struct Packer<'a, S, H, B> {
    part: &'a Checkpoint<S, H, B>,
    map: &'a PartMap,
    /// Per local body: its bonds and its clump.
    bonds: Vec<Vec<usize>>,
    clump: Vec<Option<usize>>,
}

impl<'a, S, H: Clone, B: Clone> Packer<'a, S, H, B> {
    fn new(part: &'a Checkpoint<S, H, B>, map: &'a PartMap) -> Self {
        let bodies = part.world.bodies.list.len();
        let mut bonds = vec![Vec::new(); bodies];
        for (k, &(i, _)) in part.bonds.pairs.iter().enumerate() {
            bonds[part.world.spheres.body[i as usize] as usize].push(k);
        }
        let mut clump = vec![None; bodies];
        for (k, c) in part.clumps.list.iter().enumerate() {
            clump[c.body] = Some(k);
        }
        Packer { part, map, bonds, clump }
    }

    /// The local spheres of body `b`, as a range of their first indices.
    fn range(&self, b: usize) -> std::ops::Range<u32> {
        let body = &self.part.world.bodies.list[b];
        body.first as u32..(body.first + body.count) as u32
    }

    /// Body `b` for the part that holds its spheres for which `carried` is true (a ghost's within that
    /// part's reach, or all for its new owner, `owner`).
    fn parcel(&self, b: usize, owner: usize, carried: &impl Fn(usize) -> bool) -> Parcel<H, B> {
        let (part, map) = (self.part, self.map);
        let (s, body) = (&part.world.spheres, &part.world.bodies.list[b]);
        let damped = !part.bonds.damper_force.is_empty();
        let local: Vec<usize> = body.spheres().filter(|&k| carried(k)).collect();
        let held = if local.len() == body.count {
            Vec::new()
        } else {
            local.iter().map(|&k| (k - body.first) as u32).collect()
        };
        let spheres = local
            .iter()
            .map(|&k| SphereParcel {
                position: s.position[k],
                velocity: s.velocity[k],
                angular_velocity: s.angular_velocity[k],
                orientation: s.orientation[k],
                radius: s.radius[k],
                mass: s.mass[k],
                inertia: s.inertia[k],
                force: s.force[k],
                torque: s.torque[k],
                damper_force: if damped { part.bonds.damper_force[k] } else { Vec3::zeros() },
                damper_torque: if damped { part.bonds.damper_torque[k] } else { Vec3::zeros() },
            })
            .collect();
        // The touching pairs are ascending by first sphere: the body's are one run of them.
        let range = self.range(b);
        let list = &part.contacts.pairs;
        let (from, to) = (list.partition_point(|p| p.0 < range.start), list.partition_point(|p| p.0 < range.end));
        let global = |k: u32| map.sphere[k as usize];
        let pairs = (from..to).map(|k| ((global(list[k].0), global(list[k].1)), part.contacts.history[k].clone()));
        Parcel {
            body: map.body[b],
            first: map.sphere[body.first],
            kind: body.kind,
            owner: owner as u32,
            mass: body.mass(s),
            held,
            damped,
            spheres,
            pairs: pairs.collect(),
            ownership: None,
        }
    }

    fn ownership(&self, b: usize) -> Ownership<B> {
        let (part, map) = (self.part, self.map);
        let global = |k: u32| map.sphere[k as usize];
        let bonds = self.bonds[b]
            .iter()
            .map(|&k| {
                let (i, j) = part.bonds.pairs[k];
                let bonds = &part.bonds;
                (map.bond[k], (global(i), global(j)), bonds.properties[k], bonds.states[k].clone(), bonds.broken[k])
            })
            .collect();
        let clump = self.clump[b].map(|k| {
            let mut clump = part.clumps.list[k].clone();
            clump.body = map.body[b] as usize;
            clump
        });
        let range = self.range(b);
        let walls = part
            .walls
            .groups
            .iter()
            .map(|group| {
                let h = &group.history;
                let (from, to) =
                    (h.partition_point(|h| h.sphere < range.start), h.partition_point(|h| h.sphere < range.end));
                h[from..to].iter().map(|h| WallHistory { sphere: global(h.sphere), ..h.clone() }).collect()
            })
            .collect();
        Ownership { bonds, clump, walls }
    }
}

/// Part `rank` built from the bodies it received (`current`: its state before, for what no body carries:
/// the clock, the space, the running sums).
fn build<S: Space + Clone, H: Clone + Default, B: Clone>(
    current: &Checkpoint<S, H, B>,
    parcels: &[Parcel<H, B>],
    cut: &Cut,
    reach: &Reach,
    rank: usize,
    own_per_part: Vec<usize>,
) -> (Checkpoint<S, H, B>, PartMap) {
    let count = parcels.iter().map(|p| p.spheres.len()).sum();
    let (mut spheres, mut bodies) = (Spheres::with_capacity(count), Bodies::default());
    let (mut sphere_ids, mut body_ids, mut owned) = (Vec::with_capacity(count), Vec::new(), Vec::with_capacity(count));
    let mut body_owner = Vec::with_capacity(parcels.len());
    let damped = parcels.iter().any(|p| p.damped);
    let (mut damper_force, mut damper_torque) = (Vec::new(), Vec::new());
    for parcel in parcels {
        let own = parcel.ownership.is_some();
        let local_body = bodies.list.len() as u32;
        // A ghost is a body without bonds or clump here, holding its spheres within reach, as in a cut of
        // the whole.
        let kind = if own { parcel.kind } else { BodyKind::Flexible };
        let mass = (!own).then_some(parcel.mass);
        bodies.list.push(Body { first: spheres.len(), count: parcel.spheres.len(), kind, mass });
        body_ids.push(parcel.body);
        body_owner.push(parcel.owner as usize);
        for (k, s) in parcel.spheres.iter().enumerate() {
            sphere_ids.push(parcel.sphere_id(k));
            owned.push(own);
            spheres.position.push(s.position);
            spheres.velocity.push(s.velocity);
            spheres.angular_velocity.push(s.angular_velocity);
            spheres.orientation.push(s.orientation);
            spheres.radius.push(s.radius);
            spheres.mass.push(s.mass);
            spheres.inertia.push(s.inertia);
            spheres.force.push(s.force);
            spheres.torque.push(s.torque);
            spheres.body.push(local_body);
            if damped {
                damper_force.push(s.damper_force);
                damper_torque.push(s.damper_torque);
            }
        }
    }
    // Local order is global order: a global sphere's local index is found by bisection.
    let local = |g: u32| sphere_ids.binary_search(&g).ok().map(|k| k as u32);
    let ownerships = || parcels.iter().filter_map(|p| p.ownership.as_ref());
    let mut own_bonds: Vec<&BondParcel<B>> = ownerships().flat_map(|o| o.bonds.iter()).collect();
    own_bonds.sort_unstable_by_key(|bond| bond.0);
    let mut bonds = BondsCheckpoint {
        pairs: Vec::with_capacity(own_bonds.len()),
        properties: Vec::with_capacity(own_bonds.len()),
        states: Vec::with_capacity(own_bonds.len()),
        broken: Vec::with_capacity(own_bonds.len()),
        damper_force,
        damper_torque,
        damper_jump_work: current.bonds.damper_jump_work.clone(),
    };
    let mut bond_ids = Vec::with_capacity(own_bonds.len());
    for (id, (i, j), properties, state, broken) in own_bonds {
        let here = |s: u32| local(s).expect("a bond's spheres travel with its body");
        bond_ids.push(*id);
        bonds.pairs.push((here(*i), here(*j)));
        bonds.properties.push(*properties);
        bonds.states.push(state.clone());
        bonds.broken.push(*broken);
    }
    let mut pairs: Vec<((u32, u32), &H)> = parcels
        .iter()
        .flat_map(|p| p.pairs.iter())
        .filter_map(|((i, j), h)| Some(((local(*i)?, local(*j)?), h)))
        .collect();
    pairs.sort_unstable_by_key(|(pair, _)| *pair);
    let contacts = ContactsCheckpoint {
        skin: current.contacts.skin,
        self_contact: current.contacts.self_contact,
        pairs: pairs.iter().map(|(pair, _)| *pair).collect(),
        history: pairs.iter().map(|(_, h)| (*h).clone()).collect(),
    };
    let clumps: Vec<Clump> = parcels
        .iter()
        .enumerate()
        .filter_map(|(local_body, p)| {
            let mut clump = p.ownership.as_ref()?.clump.clone()?;
            clump.body = local_body;
            Some(clump)
        })
        .collect();
    let groups = current
        .walls
        .groups
        .iter()
        .enumerate()
        .map(|(g, group)| {
            let mut history: Vec<WallHistory> = ownerships()
                .filter_map(|o| o.walls.get(g))
                .flatten()
                .map(|h| WallHistory { sphere: local(h.sphere).expect("a sphere travels with its body"), ..h.clone() })
                .collect();
            history.sort_by_key(|h| (h.sphere, h.wall));
            WallGroupCheckpoint { loads: group.loads.clone(), history }
        })
        .collect();
    let world = World {
        spheres,
        bodies,
        space: current.world.space.clone(),
        time: current.world.time,
        step: current.world.step,
        gravity: current.world.gravity,
    };
    let sphere_owner = |s: usize| body_owner[world.spheres.body[s] as usize];
    let parts = own_per_part.len();
    let follows = followers(&world, reach, cut.reach, &sphere_owner, parts);
    let (sends, receives) = exchange_lists(&follows, &sphere_owner, rank, parts, &|s| Some(s as u32));
    let grid = cut.grid.axes.clone();
    let map =
        PartMap { sphere: sphere_ids, body: body_ids, bond: bond_ids, owned, sends, receives, own_per_part, grid };
    let part = Checkpoint {
        world,
        bonds,
        contacts,
        clumps: Clumps::with_list(clumps),
        time_step: current.time_step,
        guard: current.guard,
        initial_total: current.initial_total,
        loads_ready: current.loads_ready,
        ledger: current.ledger.clone(),
        walls: WallsCheckpoint { work: current.walls.work.clone(), groups },
    };
    (part, map)
}
