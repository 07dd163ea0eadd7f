//! The domain cut into a grid of boxes, one per part, each holding about the same number of spheres (the
//! cost of a part), and the bodies each part needs.
//!
//! The parts form a `p_x x p_y x p_z` grid over the axes that may be cut (never x of a sheared box, whose
//! images slide), the factors chosen, as LAMMPS's `processors` grid is, to give each part the least
//! boundary area, `sum_a 2 prod_{b != a} e_b / p_b` over the cut axes `a` (`e` the box's edges): slabs
//! for few parts, columns and blocks for many, so the ranks no longer stop at `L / reach`. The cuts are
//! balanced level by level on sphere counts (multi-jagged): slabs across the axis with the most parts,
//! each holding `1/p` of the spheres; each slab cut across the next axis into boxes holding equal shares
//! of *its* spheres; and so on, so that each part's share holds however the spheres gather.
//!
//! A body belongs to the box of its first sphere. The spheres of other parts' bodies within `reach` of the
//! box spanned by part `q`'s own bodies' spheres (on each cut axis, through periodic faces) are the
//! candidates for its ghosts (it holds those among them closer to one of its own than a contact's reach and
//! the margin, `split::followers`, each ghost body with the whole body's mass):
//! with `reach = 2 r_max + margin` and the parts refreshed before the loads of any step whose drift could
//! have used up the margin (two spheres closing in by as much), every
//! sphere that can touch an owned one is present (two spheres closer than `reach` are closer than it on
//! every axis).

use crate::world::World;
use dem_core::Vec3;
use dem_geometry::Space;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Why a domain cannot be cut into parts.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum DomainError {
    /// No grid of the parts has boxes as thick as the ghost range.
    #[error(
        "the domain is too thin for {parts} parts: boxes as thick as the ghost range ({reach:.3e} m) fit at most {}, \
         and no grid of {parts} parts does; run on at most {most} ranks",
        edges.iter().map(|(axis, extent, boxes)| format!("{boxes} across {axis} ({extent:.3e} m)")).collect::<Vec<_>>().join(" and ")
    )]
    TooThin {
        /// The parts asked for.
        parts: usize,
        /// Each axis that may be cut, its extent (m) and the most boxes as thick as the ghost range it holds.
        edges: Vec<(char, f64, usize)>,
        /// The ghost range, m.
        reach: f64,
        /// The most parts, up to those asked for, that a grid of such boxes can have.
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

/// The grid of parts: the axes cut, in the order they are cut (most parts first), each with its parts.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Grid {
    pub axes: Vec<(usize, usize)>,
}

impl Grid {
    /// The grid for `parts` parts over the spheres spanning `extents` in `space` (a periodic axis counts
    /// by its period): the factors with the least boundary area per part among those whose boxes are at
    /// least `reach` thick; refused when there is none.
    pub fn plan<S: Space>(space: &S, extents: &Extents, parts: usize, reach: f64) -> Result<Grid, DomainError> {
        let sheared = space.image_shift() != 0.0 || space.velocity_jump(1) != Vec3::zeros();
        let periods = space.periodic_lengths();
        let edge = |axis: usize| {
            let (lo, hi) = (extents.lo[axis], extents.hi[axis]);
            periods[axis].unwrap_or(if lo <= hi { hi - lo } else { 0.0 })
        };
        let edges = [edge(0), edge(1), edge(2)];
        let cuttable = |axis: usize| !(sheared && axis == 0);
        let limits: [usize; 3] =
            std::array::from_fn(|a| if cuttable(a) { ((edges[a] / reach).floor() as usize).max(1) } else { 1 });
        if let Some(factors) = best_factors(parts, &edges, &limits) {
            let mut axes: Vec<(usize, usize)> = (0..3).map(|a| (a, factors[a])).filter(|&(_, p)| p > 1).collect();
            // Most parts first; among equals, the lower axis (a stable sort keeps the order).
            axes.sort_by_key(|&(_, p)| std::cmp::Reverse(p));
            return Ok(Grid { axes });
        }
        let most = (1..=parts.min(limits.iter().product())).rev().find(|&p| best_factors(p, &edges, &limits).is_some());
        Err(DomainError::TooThin {
            parts,
            edges: (0..3).filter(|&a| cuttable(a)).map(|a| (['x', 'y', 'z'][a], edges[a], limits[a])).collect(),
            reach,
            most: most.unwrap_or(1),
        })
    }

    /// The number of parts.
    pub fn parts(&self) -> usize {
        self.axes.iter().map(|&(_, p)| p).product()
    }
}

/// The factors `p_a <= limits[a]` with `p_x p_y p_z = parts` and the least boundary area per part for a box
/// of `edges`; among areas equal to round-off, the one with fewer axes cut, then the first found (the lower
/// axes cut most). `None` when no factors fit.
fn best_factors(parts: usize, edges: &[f64; 3], limits: &[usize; 3]) -> Option<[usize; 3]> {
    let area = |p: [usize; 3]| -> f64 {
        (0..3)
            .filter(|&a| p[a] > 1)
            .map(|a| 2.0 * (0..3).filter(|&b| b != a).map(|b| edges[b] / p[b] as f64).product::<f64>())
            .sum()
    };
    let mut best: Option<([usize; 3], f64, usize)> = None;
    for px in (1..=parts.min(limits[0])).rev().filter(|&p| parts.is_multiple_of(p)) {
        let rest = parts / px;
        for py in (1..=rest.min(limits[1])).rev().filter(|&p| rest.is_multiple_of(p)) {
            let pz = rest / py;
            if pz > limits[2] {
                continue;
            }
            let p = [px, py, pz];
            let (a, cut) = (area(p), p.iter().filter(|&&f| f > 1).count());
            let better = match best {
                None => true,
                Some((_, best_area, best_cut)) => {
                    let tolerance = 1e-9 * best_area.abs().max(a.abs());
                    a < best_area - tolerance || ((a - best_area).abs() <= tolerance && cut < best_cut)
                }
            };
            if better {
                best = Some((p, a, cut));
            }
        }
    }
    best.map(|(p, _, _)| p)
}

/// The cut: per level (an axis of the grid), per box of the levels above (in part order), the `p - 1`
/// ascending cut positions across it. Part `q = (i_1 p_2 + i_2) p_3 + i_3` owns the bodies whose first
/// sphere lies in box `i_1` of the first level, box `i_2` of its cut on the second, and so on.
#[derive(Clone, Debug, PartialEq)]
pub struct Cut {
    /// The grid.
    pub grid: Grid,
    /// Per level, per box of the levels above, the cut positions, m.
    pub cuts: Vec<Vec<Vec<f64>>>,
    /// The periodic length of each axis, if periodic, m.
    pub periods: [Option<f64>; 3],
    /// The ghost range, m.
    pub reach: f64,
}

impl Cut {
    /// The cut of `world` for `parts` parts holding about equal numbers of spheres. Refused when no grid
    /// has boxes as thick as `reach`. The census of a decomposed run's refresh ([`Extents`], then a
    /// [`Census`] per level) gathered from its parts gives the same cut without the whole.
    pub fn balanced<S: Space>(world: &World<S>, parts: usize, reach: f64) -> Result<Cut, DomainError> {
        let extents = Extents::of(world.spheres.position.iter());
        let grid = Grid::plan(&world.space, &extents, parts, reach)?;
        Cut::by_levels(grid, &extents, world.space.periodic_lengths(), reach, |cut, mut census| {
            census.count(world, 0..world.bodies.list.len(), cut);
            Ok(census)
        })
    }

    /// The cut of `grid` level by level: `count` fills each level's census (empty, over `extents`) of the
    /// bodies by the boxes of the levels cut so far (`cut`) and returns the whole's.
    pub fn by_levels(
        grid: Grid,
        extents: &Extents,
        periods: [Option<f64>; 3],
        reach: f64,
        mut count: impl FnMut(&Cut, Census) -> Result<Census, DomainError>,
    ) -> Result<Cut, DomainError> {
        let mut cut = Cut { grid: Grid { axes: Vec::new() }, cuts: Vec::new(), periods, reach };
        for &(axis, parts) in &grid.axes {
            let boxes = cut.grid.parts();
            let census = count(&cut, Census::new(extents, axis, boxes))?;
            cut.cuts.push((0..boxes).map(|b| census.cuts(b, parts)).collect());
            cut.grid.axes.push((axis, parts));
        }
        Ok(cut)
    }

    /// The number of parts.
    pub fn parts(&self) -> usize {
        self.grid.parts()
    }

    /// The part that owns a body whose first sphere is at `position`.
    pub fn owner(&self, position: &Vec3) -> usize {
        let mut part = 0;
        for (&(axis, parts), cuts) in self.grid.axes.iter().zip(&self.cuts) {
            let across = &cuts[part];
            part = part * parts + across.partition_point(|&cut| cut <= position[axis]);
        }
        part
    }

    /// The box spanned by body `b`'s spheres, unwrapped about its first sphere.
    pub fn span_of<S: Space>(world: &World<S>, b: usize) -> Span {
        let spheres = &world.spheres;
        let body = &world.bodies.list[b];
        let anchor = spheres.position[body.first];
        let mut span = Span::EMPTY;
        for s in body.spheres() {
            span.include(&(anchor + world.space.displacement(&spheres.position[s], &anchor)));
        }
        span
    }

    /// The bodies each part may need (its own and those with a sphere within its reach: the candidates for
    /// its ghosts), ascending, each body's owner, and the reach of each part (to find, with
    /// [`Reach::covers`], which ghost spheres follow their owners).
    pub fn assign<S: Space>(&self, world: &World<S>) -> (Vec<Vec<usize>>, Vec<usize>, Reach) {
        let parts = self.parts();
        let (spheres, bodies) = (&world.spheres, &world.bodies.list);
        let owner: Vec<usize> = bodies.iter().map(|b| self.owner(&spheres.position[b.first])).collect();
        let mut spans = vec![Span::EMPTY; parts];
        for b in 0..bodies.len() {
            spans[owner[b]].merge(&Cut::span_of(world, b));
        }
        let reach = Reach::of_spans(self, spans);
        let needed = (0..parts)
            .map(|part| {
                (0..bodies.len())
                    .filter(|&b| {
                        owner[b] == part || bodies[b].spheres().any(|s| reach.covers(part, &spheres.position[s]))
                    })
                    .collect()
            })
            .collect();
        (needed, owner, reach)
    }
}

/// Bins of the sphere-count histogram a one-level cut is balanced on: a cut falls on a bin's edge, so a
/// part's share is off by at most one bin's spheres (1/4096 of them, for evenly spread spheres). A level
/// cutting `n` boxes gives each `BINS / n` bins, at least [`LEAST_BINS`], so that a census stays as small
/// however many parts there are.
pub const BINS: usize = 4096;

/// The fewest bins per box of a level.
pub const LEAST_BINS: usize = 256;

/// How far the spheres reach on each axis (the first step of a census).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Extents {
    /// The least and the largest coordinate on each axis, m (`lo > hi`: no spheres).
    pub lo: [f64; 3],
    pub hi: [f64; 3],
}

impl Extents {
    /// The extents of `positions`.
    pub fn of<'a>(positions: impl Iterator<Item = &'a Vec3>) -> Extents {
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

/// The spheres per bin along one level's axis in each box of the levels above, by the coordinate of each
/// body's first sphere: integer counts, so that the parts' censuses add up to the whole's in any order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Census {
    axis: usize,
    lo: f64,
    hi: f64,
    bins: usize,
    /// Box-major: `counts[box * bins + bin]`.
    counts: Vec<u64>,
}

impl Census {
    /// An empty census along `axis` over the spheres' extent on it, in each of `boxes` boxes.
    pub fn new(extents: &Extents, axis: usize, boxes: usize) -> Census {
        let bins = (BINS / boxes.max(1)).max(LEAST_BINS);
        Census { axis, lo: extents.lo[axis], hi: extents.hi[axis], bins, counts: vec![0; bins * boxes.max(1)] }
    }

    /// The lower edge of bin `k`, m.
    fn edge(&self, k: usize) -> f64 {
        self.lo + (self.hi - self.lo) * (k as f64 / self.bins as f64)
    }

    /// Counts the spheres of `bodies` of `world` in the boxes of the levels of `above`.
    pub fn count<S: Space>(&mut self, world: &World<S>, bodies: impl Iterator<Item = usize>, above: &Cut) {
        let width = self.hi - self.lo;
        for b in bodies {
            let body = &world.bodies.list[b];
            let first = &world.spheres.position[body.first];
            let c = first[self.axis];
            let bin = if width > 0.0 { ((c - self.lo) / width * self.bins as f64) as usize } else { 0 };
            self.counts[above.owner(first) * self.bins + bin.min(self.bins - 1)] += body.count as u64;
        }
    }

    /// Both parts' counts together (the same level and extent).
    pub fn merge(&mut self, other: &Census) {
        self.counts.iter_mut().zip(&other.counts).for_each(|(a, b)| *a += b);
    }

    /// The `parts - 1` cuts across box `b`: at the upper edge of the bin at which the running count of its
    /// spheres passes each part's share.
    fn cuts(&self, b: usize, parts: usize) -> Vec<f64> {
        let counts = &self.counts[b * self.bins..(b + 1) * self.bins];
        let total: u64 = counts.iter().sum();
        let parts_u = parts as u64;
        let mut cuts = Vec::with_capacity(parts.saturating_sub(1));
        let mut so_far = 0;
        for (k, &count) in counts.iter().enumerate() {
            so_far += count;
            while cuts.len() + 1 < parts && so_far * parts_u >= (cuts.len() as u64 + 1) * total {
                cuts.push(if k + 1 == self.bins { f64::INFINITY } else { self.edge(k + 1) });
            }
        }
        while cuts.len() + 1 < parts {
            cuts.push(f64::INFINITY);
        }
        cuts
    }
}

/// The box spanned by some spheres (`lo > hi` on an axis: none).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Span {
    pub lo: [f64; 3],
    pub hi: [f64; 3],
}

impl Span {
    /// No spheres.
    pub const EMPTY: Span = Span { lo: [f64::MAX; 3], hi: [f64::MIN; 3] };

    /// The span with `x` in it.
    pub fn include(&mut self, x: &Vec3) {
        for axis in 0..3 {
            self.lo[axis] = self.lo[axis].min(x[axis]);
            self.hi[axis] = self.hi[axis].max(x[axis]);
        }
    }

    /// Both spans together.
    pub fn merge(&mut self, other: &Span) {
        for axis in 0..3 {
            self.lo[axis] = self.lo[axis].min(other.lo[axis]);
            self.hi[axis] = self.hi[axis].max(other.hi[axis]);
        }
    }
}

/// Where each part's own spheres can be touched: the box their coordinates span, widened by the ghost
/// range on each cut axis (the others are never cut: every part spans them).
#[derive(Clone, Debug)]
pub struct Reach {
    spans: Vec<Span>,
    reach: f64,
    periods: [Option<f64>; 3],
    axes: Vec<usize>,
}

impl Reach {
    /// Whether a sphere at `position` is within reach of part `part`'s own spheres (through periodic faces):
    /// one that is not can touch none of them before the next refresh.
    pub fn covers(&self, part: usize, position: &Vec3) -> bool {
        let span = &self.spans[part];
        if span.lo[0] > span.hi[0] {
            return false; // a part without spheres
        }
        self.axes.iter().all(|&axis| {
            let (lo, hi) = (span.lo[axis] - self.reach, span.hi[axis] + self.reach);
            let c = position[axis];
            match self.periods[axis] {
                Some(period) if hi - lo >= period => true,
                Some(period) => (-2..=2).any(|k| (lo..=hi).contains(&(c + k as f64 * period))),
                None => (lo..=hi).contains(&c),
            }
        })
    }

    /// The reach of `cut` whose parts' own spheres span `spans`.
    pub fn of_spans(cut: &Cut, spans: Vec<Span>) -> Reach {
        Reach { spans, reach: cut.reach, periods: cut.periods, axes: cut.grid.axes.iter().map(|&(a, _)| a).collect() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_geometry::{PeriodicBox, ShearedBox};

    fn extents(edges: [f64; 3]) -> Extents {
        Extents { lo: [0.0; 3], hi: edges }
    }

    /// Few parts are slabs across the longest axis that may be cut (as before the grid), many a grid.
    /// Edges and reach are binary fractions, so that `edge / reach` is exact.
    #[test]
    fn the_grid_has_the_least_boundary_area_per_part() {
        let mut sheared = ShearedBox::new(Vec3::new(1.0, 3.0, 1.0)).unwrap();
        sheared.set_jump_velocity(1.0);
        let e = extents([1.0, 3.0, 1.0]);
        let plan = |parts| Grid::plan(&sheared, &e, parts, 0.125).unwrap().axes;
        assert_eq!(plan(1), vec![]);
        assert_eq!(plan(2), vec![(1, 2)]);
        assert_eq!(plan(3), vec![(1, 3)]);
        assert_eq!(plan(8), vec![(1, 8)]);
        // 12 slabs and 6 x 2 have the same area: fewer axes cut win. From 16 parts on, a grid is cheaper.
        assert_eq!(plan(12), vec![(1, 12)]);
        assert_eq!(plan(16), vec![(1, 8), (2, 2)]);
        assert_eq!(plan(24), vec![(1, 8), (2, 3)]);
        assert_eq!(plan(48), vec![(1, 12), (2, 4)]);
        // A cube: four slabs and 2 x 2 have the same area; six parts make a grid, eight a 4 x 2 one (the
        // same area as 2 x 2 x 2, fewer axes cut), 512 of at most 8 a side the only grid there is.
        let cube = PeriodicBox::new(Vec3::repeat(1.0)).unwrap();
        let c = extents([1.0; 3]);
        let plan = |parts| Grid::plan(&cube, &c, parts, 0.125).unwrap().axes;
        assert_eq!(plan(2), vec![(0, 2)]);
        assert_eq!(plan(4), vec![(0, 4)]);
        assert_eq!(plan(6), vec![(0, 3), (1, 2)]);
        assert_eq!(plan(8), vec![(0, 4), (1, 2)]);
        assert_eq!(plan(512), vec![(0, 8), (1, 8), (2, 8)]);
    }

    /// Too many parts, or a count no grid of thick enough boxes has, is refused with the most it allows.
    #[test]
    fn a_grid_too_fine_is_refused_with_the_most_parts_it_allows() {
        let mut sheared = ShearedBox::new(Vec3::new(1.0, 3.0, 1.0)).unwrap();
        sheared.set_jump_velocity(1.0);
        let e = extents([1.0, 3.0, 1.0]);
        match Grid::plan(&sheared, &e, 193, 0.125) {
            Err(DomainError::TooThin { most, edges, .. }) => {
                assert_eq!(most, 192);
                assert_eq!(edges, vec![('y', 3.0, 24), ('z', 1.0, 8)]);
            }
            other => panic!("{other:?}"),
        }
        // 29 is prime and more than either axis holds.
        match Grid::plan(&sheared, &e, 29, 0.125) {
            Err(error @ DomainError::TooThin { most: 28, .. }) => {
                assert!(error.to_string().contains("run on at most 28 ranks"), "{error}")
            }
            other => panic!("{other:?}"),
        }
    }
}
