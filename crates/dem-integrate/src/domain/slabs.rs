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
    /// cut. Refused when a slab would be thinner than `reach`.
    pub fn balanced<S: Space>(world: &World<S>, parts: usize, reach: f64) -> Result<Slabs, DomainError> {
        let space = &world.space;
        let spheres = &world.spheres;
        let sheared = space.image_shift() != 0.0 || space.velocity_jump(1) != dem_core::Vec3::zeros();
        let periods = space.periodic_lengths();
        let extent = |axis: usize| {
            periods[axis].unwrap_or_else(|| {
                let (lo, hi) = spheres
                    .position
                    .iter()
                    .fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(x[axis]), hi.max(x[axis])));
                if lo <= hi { hi - lo } else { 0.0 }
            })
        };
        let candidates: Vec<usize> = (0..3).filter(|&axis| !(sheared && axis == 0)).collect();
        let axis =
            candidates.iter().copied().fold(candidates[0], |best, a| if extent(a) > extent(best) { a } else { best });
        let length = extent(axis);
        if parts > 1 && length < parts as f64 * reach {
            let most = ((length / reach).floor() as usize).max(1);
            return Err(DomainError::TooThin { parts, axis: ['x', 'y', 'z'][axis], extent: length, reach, most });
        }
        let bodies = &world.bodies.list;
        let mut keyed: Vec<(f64, usize)> =
            bodies.iter().enumerate().map(|(b, body)| (spheres.position[body.first][axis], b)).collect();
        keyed.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let total: usize = bodies.iter().map(|b| b.count).sum();
        let mut cuts = Vec::with_capacity(parts.saturating_sub(1));
        let mut so_far = 0;
        for (k, &(key, b)) in keyed.iter().enumerate() {
            so_far += bodies[b].count;
            // Cut after this body when the running count passes the next share, between two distinct keys.
            while cuts.len() + 1 < parts && so_far * parts >= (cuts.len() + 1) * total {
                let next = keyed.get(k + 1).map_or(key, |n| n.0);
                cuts.push(if next > key { 0.5 * (key + next) } else { key });
            }
        }
        while cuts.len() + 1 < parts {
            cuts.push(f64::INFINITY);
        }
        Ok(Slabs { axis, cuts, period: periods[axis], reach })
    }

    /// The part that owns a body whose first sphere is at `coordinate` along the axis.
    pub fn owner(&self, coordinate: f64) -> usize {
        self.cuts.partition_point(|&cut| cut <= coordinate)
    }

    /// The bodies each part needs (its own and its ghosts), ascending, each body's owner, and the reach of
    /// each part (to ask [`Reach::covers`] which ghost spheres must follow their owners).
    pub fn assign<S: Space>(&self, world: &World<S>) -> (Vec<Vec<usize>>, Vec<usize>, Reach) {
        let parts = self.cuts.len() + 1;
        let (spheres, space, axis) = (&world.spheres, &world.space, self.axis);
        let bodies = &world.bodies.list;
        let owner: Vec<usize> = bodies.iter().map(|b| self.owner(spheres.position[b.first][axis])).collect();
        // The span of each part's own spheres, unwrapped about each body's first sphere.
        let mut spans = vec![(f64::MAX, f64::MIN); parts];
        for (b, body) in bodies.iter().enumerate() {
            let anchor = spheres.position[body.first];
            let span = &mut spans[owner[b]];
            for s in body.spheres() {
                let c = anchor[axis] + space.displacement(&spheres.position[s], &anchor)[axis];
                span.0 = span.0.min(c);
                span.1 = span.1.max(c);
            }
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
}
