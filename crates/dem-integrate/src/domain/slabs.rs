//! The domain cut into slabs across one axis, one slab per part, each holding about the same number of
//! spheres (the cost of a part), and the bodies each part needs.
//!
//! A body belongs to the slab of its first sphere's coordinate `c` along the axis: part `r` owns
//! `cuts[r-1] <= c < cuts[r]`. Part `r` also holds, whole, every body with a sphere within `reach` of the
//! span of its own bodies' spheres (along the axis, through periodic faces): with `reach = 2 r_max + margin`
//! and the parts refreshed before any sphere has moved `margin / 2`, every sphere that can touch an owned
//! one is present. In a sheared box the x-axis is never cut (its images slide), y and z are.

use crate::world::World;
use dem_geometry::Space;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a domain cannot be cut into parts.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum DomainError {
    /// The slabs would be thinner than the ghost range.
    #[error(
        "the domain is too thin for {parts} parts: its longest edge that can be cut ({axis} = {extent:e} m) \
         holds at most {most} slabs as thick as the ghost range ({reach:e} m); run on at most {most} ranks"
    )]
    TooThin {
        /// The parts asked for.
        parts: usize,
        /// The axis that would be cut.
        axis: char,
        /// Its extent, m.
        extent: f64,
        /// The ghost range, m.
        reach: f64,
        /// The most parts it allows.
        most: usize,
    },
    /// A part's message could not be read (a rank of another build, or a corrupted message).
    #[error("a message from rank {rank} cannot be read: {reason}")]
    Message {
        /// The sending rank.
        rank: usize,
        /// Why.
        reason: String,
    },
}

/// Slabs across `axis`: part `r` owns the bodies whose key lies in `[cuts[r-1], cuts[r])`.
#[derive(Clone, Debug, PartialEq)]
pub struct Slabs {
    /// The axis cut (0 x, 1 y, 2 z).
    pub axis: usize,
    /// `parts - 1` ascending cut positions, m.
    pub cuts: Vec<f64>,
    /// The periodic length along the axis, if periodic, m.
    pub period: Option<f64>,
    /// The ghost range, m.
    pub reach: f64,
}

impl Slabs {
    /// Slabs for `parts` parts holding about equal numbers of spheres, across the longest axis that may be
    /// cut. Refused when a slab would be thinner than `reach`. The census of a decomposed run's refresh
    /// ([`Extents`], then [`Census`]) gathered from its parts gives the same slabs without the whole.
    pub fn balanced<S: Space>(world: &World<S>, parts: usize, reach: f64) -> Result<Slabs, DomainError> {
        let extents = Extents::of(world.spheres.position.iter());
        let axis = Slabs::axis(&world.space, &extents, parts, reach)?;
        let mut census = Census::new(&extents, axis);
        census.count(world, 0..world.bodies.list.len());
        Ok(Slabs::from_census(&census, parts, reach, world.space.periodic_lengths()[axis]))
    }

    /// The axis to cut for `parts` parts of spheres spanning `extents`: the longest that may be cut (never x
    /// of a sheared box, whose images slide; a periodic axis by its period). Refused when a slab would be
    /// thinner than `reach`.
    pub fn axis<S: Space>(space: &S, extents: &Extents, parts: usize, reach: f64) -> Result<usize, DomainError> {
        let sheared = space.image_shift() != 0.0 || space.velocity_jump(1) != dem_core::Vec3::zeros();
        let periods = space.periodic_lengths();
        let extent = |axis: usize| {
            let (lo, hi) = (extents.lo[axis], extents.hi[axis]);
            periods[axis].unwrap_or(if lo <= hi { hi - lo } else { 0.0 })
        };
        let candidates: Vec<usize> = (0..3).filter(|&axis| !(sheared && axis == 0)).collect();
        let axis =
            candidates.iter().copied().fold(candidates[0], |best, a| if extent(a) > extent(best) { a } else { best });
        let length = extent(axis);
        if parts > 1 && length < parts as f64 * reach {
            let most = ((length / reach).floor() as usize).max(1);
            return Err(DomainError::TooThin { parts, axis: ['x', 'y', 'z'][axis], extent: length, reach, most });
        }
        Ok(axis)
    }

    /// The slabs of a census: a cut at the upper edge of the bin at which the running count of spheres
    /// passes each part's share.
    pub fn from_census(census: &Census, parts: usize, reach: f64, period: Option<f64>) -> Slabs {
        let total: u64 = census.counts.iter().sum();
        let parts_u = parts as u64;
        let mut cuts = Vec::with_capacity(parts.saturating_sub(1));
        let mut so_far = 0;
        for (k, &count) in census.counts.iter().enumerate() {
            so_far += count;
            while cuts.len() + 1 < parts && so_far * parts_u >= (cuts.len() as u64 + 1) * total {
                cuts.push(if k + 1 == BINS { f64::INFINITY } else { census.edge(k + 1) });
            }
        }
        while cuts.len() + 1 < parts {
            cuts.push(f64::INFINITY);
        }
        Slabs { axis: census.axis, cuts, period, reach }
    }

    /// The part that owns a body whose first sphere is at `coordinate` along the axis.
    pub fn owner(&self, coordinate: f64) -> usize {
        self.cuts.partition_point(|&cut| cut <= coordinate)
    }

    /// The span of body `b`'s spheres along the axis, unwrapped about its first sphere.
    pub fn span_of<S: Space>(&self, world: &World<S>, b: usize) -> (f64, f64) {
        let (spheres, axis) = (&world.spheres, self.axis);
        let body = &world.bodies.list[b];
        let anchor = spheres.position[body.first];
        body.spheres().fold((f64::MAX, f64::MIN), |(lo, hi), s| {
            let c = anchor[axis] + world.space.displacement(&spheres.position[s], &anchor)[axis];
            (lo.min(c), hi.max(c))
        })
    }

    /// The bodies each part needs (its own and its ghosts), ascending, each body's owner, and the reach of
    /// each part (to ask [`Reach::covers`] which ghost spheres must follow their owners).
    pub fn assign<S: Space>(&self, world: &World<S>) -> (Vec<Vec<usize>>, Vec<usize>, Reach) {
        let parts = self.cuts.len() + 1;
        let (spheres, axis) = (&world.spheres, self.axis);
        let bodies = &world.bodies.list;
        let owner: Vec<usize> = bodies.iter().map(|b| self.owner(spheres.position[b.first][axis])).collect();
        // The span of each part's own spheres, unwrapped about each body's first sphere.
        let mut spans = vec![(f64::MAX, f64::MIN); parts];
        for b in 0..bodies.len() {
            let (lo, hi) = self.span_of(world, b);
            let span = &mut spans[owner[b]];
            *span = (span.0.min(lo), span.1.max(hi));
        }
        let reach = Reach { spans, reach: self.reach, period: self.period, axis };
        let needed = (0..parts)
            .map(|part| {
                (0..bodies.len())
                    .filter(|&b| {
                        owner[b] == part || bodies[b].spheres().any(|s| reach.covers(part, spheres.position[s][axis]))
                    })
                    .collect()
            })
            .collect();
        (needed, owner, reach)
    }
}

/// Bins of the sphere-count histogram a cut is balanced on: a cut falls on a bin's edge, so a part's share
/// is off by at most one bin's spheres (1/4096 of them, for evenly spread spheres).
pub const BINS: usize = 4096;

/// How far the spheres reach on each axis (the first step of a census).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Extents {
    /// The least and the largest coordinate on each axis, m (`lo > hi`: no spheres).
    pub lo: [f64; 3],
    pub hi: [f64; 3],
}

impl Extents {
    /// The extents of `positions`.
    pub fn of<'a>(positions: impl Iterator<Item = &'a dem_core::Vec3>) -> Extents {
        let mut extents = Extents { lo: [f64::MAX; 3], hi: [f64::MIN; 3] };
        for x in positions {
            for axis in 0..3 {
                extents.lo[axis] = extents.lo[axis].min(x[axis]);
                extents.hi[axis] = extents.hi[axis].max(x[axis]);
            }
        }
        extents
    }

    /// Both parts' extents together.
    pub fn merge(&mut self, other: &Extents) {
        for axis in 0..3 {
            self.lo[axis] = self.lo[axis].min(other.lo[axis]);
            self.hi[axis] = self.hi[axis].max(other.hi[axis]);
        }
    }
}

/// The spheres per bin along the cut axis, by the coordinate of each body's first sphere (the second step
/// of a census): integer counts, so that the parts' censuses add up to the whole's in any order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Census {
    axis: usize,
    lo: f64,
    hi: f64,
    counts: Vec<u64>,
}

impl Census {
    /// An empty census along `axis` over the spheres' extent on it.
    pub fn new(extents: &Extents, axis: usize) -> Census {
        Census { axis, lo: extents.lo[axis], hi: extents.hi[axis], counts: vec![0; BINS] }
    }

    /// The lower edge of bin `k`, m.
    fn edge(&self, k: usize) -> f64 {
        self.lo + (self.hi - self.lo) * (k as f64 / BINS as f64)
    }

    /// Counts the spheres of `bodies` of `world`.
    pub fn count<S: Space>(&mut self, world: &World<S>, bodies: impl Iterator<Item = usize>) {
        let width = self.hi - self.lo;
        for b in bodies {
            let body = &world.bodies.list[b];
            let c = world.spheres.position[body.first][self.axis];
            let bin = if width > 0.0 { ((c - self.lo) / width * BINS as f64) as usize } else { 0 };
            self.counts[bin.min(BINS - 1)] += body.count as u64;
        }
    }

    /// Both parts' counts together (the same axis and extent).
    pub fn merge(&mut self, other: &Census) {
        self.counts.iter_mut().zip(&other.counts).for_each(|(a, b)| *a += b);
    }
}

/// Where each part's own spheres can be touched: the span of their coordinates along the cut axis, widened
/// by the ghost range.
#[derive(Clone, Debug)]
pub struct Reach {
    spans: Vec<(f64, f64)>,
    reach: f64,
    period: Option<f64>,
    axis: usize,
}

impl Reach {
    /// Whether a sphere at `position` is within reach of part `part`'s own spheres (through periodic faces):
    /// one that is not can touch none of them before the next refresh.
    pub fn covers(&self, part: usize, c: f64) -> bool {
        let (lo, hi) = self.spans[part];
        if lo > hi {
            return false; // a part without spheres
        }
        let (lo, hi) = (lo - self.reach, hi + self.reach);
        match self.period {
            Some(period) if hi - lo >= period => true,
            Some(period) => (-2..=2).any(|k| (lo..=hi).contains(&(c + k as f64 * period))),
            None => (lo..=hi).contains(&c),
        }
    }

    /// The cut axis (0 x, 1 y, 2 z).
    pub fn axis(&self) -> usize {
        self.axis
    }

    /// The reach of `slabs` whose parts' own spheres span `spans` along the axis (`lo > hi`: none).
    pub fn of_spans(slabs: &Slabs, spans: Vec<(f64, f64)>) -> Reach {
        Reach { spans, reach: slabs.reach, period: slabs.period, axis: slabs.axis }
    }
}
