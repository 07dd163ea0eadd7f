//! Uniform cell grid: spheres binned into cells at least one interaction range wide, so every partner of a
//! sphere lies in the cells its range box `[x - c, x + c]` covers (at most 3 per axis).
//!
//! Periodic axes wrap cell indices. Across the y boundary of a sheared box the partner's image is shifted
//! by `k s` in x, so the x range searched in the row beyond is shifted by `-k s`: the cells that neighbour a
//! cell across y are not the ones straight across. The pair test itself is always
//! [`Space::minimum_image`], so the grid only decides which spheres are looked at.

use crate::shapes::{bounding_box, from_glam};
use crate::space::{GeometryError, Space};
use dem_core::Vec3;
use rayon::prelude::*;

/// Spheres handled by one parallel task of the pair search.
const CHUNK: usize = 256;

/// What one parallel task of the pair search finds: its pairs, and the partners of its sphere of the moment.
type TaskPairs = (Vec<(u32, u32)>, Vec<u32>);

/// Up to four cells along one axis: `(index, periods away)`.
struct AxisCells {
    cells: [(usize, i64); 4],
    len: usize,
}

impl AxisCells {
    fn as_slice(&self) -> &[(usize, i64)] {
        &self.cells[..self.len]
    }
}

/// A uniform grid of cells with the spheres binned by a counting sort (reused between builds).
#[derive(Clone, Debug, Default)]
pub struct CellGrid {
    counts: [usize; 3],
    widths: Vec3,
    origin: Vec3,
    periodic: [bool; 3],
    shift: f64,
    range: f64,
    cell_start: Vec<u32>,
    cell_spheres: Vec<u32>,
    cursor: Vec<u32>,
    /// The cell of each sphere, from the binning's count to its placement.
    sphere_cell: Vec<u32>,
    /// Each parallel task's pairs and one sphere's partners (reused between builds).
    found: Vec<TaskPairs>,
}

impl CellGrid {
    /// An empty grid; [`CellGrid::build`] sizes it.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of cells along each axis.
    pub fn counts(&self) -> [usize; 3] {
        self.counts
    }

    /// Bins `positions` into cells at least `range` wide (`range` is the largest pair cut-off).
    #[expect(clippy::needless_range_loop, reason = "counts, widths and origins are indexed by the same axis")]
    pub fn build<S: Space>(
        &mut self,
        space: &S,
        positions: &[Vec3],
        radii: &[f64],
        range: f64,
    ) -> Result<(), GeometryError> {
        if let Some(sphere) = positions.iter().position(|x| !x.iter().all(|c| c.is_finite())) {
            return Err(GeometryError::NonFinitePosition { sphere });
        }
        space.check_cutoff(range)?;
        let lengths = space.periodic_lengths();
        let bounds = bounding_box(positions, radii);
        // An open axis is sized to the spheres; cap the cell count so a sparse scene cannot ask for a
        // huge grid (cells then grow wider, which stays correct).
        let max_cells = (8 * positions.len()).max(64) as f64;
        let mut width = range.max(f64::MIN_POSITIVE);
        loop {
            let mut total = 1.0;
            for axis in 0..3 {
                let (origin, extent) = match (lengths[axis], &bounds) {
                    (Some(length), _) => (0.0, length),
                    (None, Some(aabb)) => {
                        let (lo, hi) = (from_glam(aabb.mins)[axis], from_glam(aabb.maxs)[axis]);
                        (lo, (hi - lo).max(width))
                    }
                    (None, None) => (0.0, width),
                };
                let count = ((extent / width).floor() as usize).max(1);
                self.counts[axis] = count;
                // The cells tile the whole extent, open axes too: with cells of exactly `width` the spheres
                // past `count * width` were clamped into the last cell, which a range box reaching in from
                // beyond the grid's end then missed (a touching pair lost in open space).
                self.widths[axis] = extent / count as f64;
                self.origin[axis] = origin;
                self.periodic[axis] = lengths[axis].is_some();
                total *= count as f64;
            }
            if total <= max_cells {
                break;
            }
            width *= (total / max_cells).cbrt() * 1.01;
        }
        self.shift = space.image_shift();
        self.range = range;

        let cells = self.counts.iter().product::<usize>();
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        let mut sphere_cell = std::mem::take(&mut self.sphere_cell);
        sphere_cell.clear();
        sphere_cell.extend(positions.iter().map(|x| self.cell_of(x) as u32));
        for &c in &sphere_cell {
            self.cell_start[c as usize + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.cell_spheres.clear();
        self.cell_spheres.resize(positions.len(), 0);
        let mut cursor = std::mem::take(&mut self.cursor);
        cursor.clear();
        cursor.extend_from_slice(&self.cell_start[..cells]);
        for (i, &c) in sphere_cell.iter().enumerate() {
            let c = c as usize;
            self.cell_spheres[cursor[c] as usize] = i as u32;
            cursor[c] += 1;
        }
        self.cursor = cursor;
        self.sphere_cell = sphere_cell;
        Ok(())
    }

    fn axis_index(&self, axis: usize, coordinate: f64) -> i64 {
        floor_to_integer((coordinate - self.origin[axis]) / self.widths[axis])
    }

    fn cell_of(&self, x: &Vec3) -> usize {
        let mut index = [0usize; 3];
        for axis in 0..3 {
            index[axis] = self.axis_index(axis, x[axis]).clamp(0, self.counts[axis] as i64 - 1) as usize;
        }
        self.flat(index)
    }

    fn flat(&self, [x, y, z]: [usize; 3]) -> usize {
        (z * self.counts[1] + y) * self.counts[0] + x
    }

    /// The cells (index along one axis, and how many periods it is away) covering `[lo, hi]`, wrapped or
    /// clipped, without repeats. Cells are at least the range wide, so a range box covers at most 3.
    fn axis_cells(&self, axis: usize, lo: f64, hi: f64) -> AxisCells {
        let mut cells = AxisCells { cells: [(0, 0); 4], len: 0 };
        let n = self.counts[axis] as i64;
        let (first, last) = (self.axis_index(axis, lo), self.axis_index(axis, hi));
        // Along y of a sheared box one cell can be reached twice with different crossings (different x
        // shifts), so repeats are not dropped here; the caller dedups whole cells.
        // Saturating: a blown-up sphere far outside (index near i64::MAX) must not overflow here; the guard
        // reports it after the step.
        for unwrapped in first..=last.min(first.saturating_add(3)) {
            if self.periodic[axis] {
                cells.cells[cells.len] = (unwrapped.rem_euclid(n) as usize, unwrapped.div_euclid(n));
                cells.len += 1;
            } else if (0..n).contains(&unwrapped) {
                cells.cells[cells.len] = (unwrapped as usize, 0);
                cells.len += 1;
            }
        }
        cells
    }

    /// Calls `visit(j)` once for every sphere `j` in the cells that the range box of `x` covers.
    fn for_each_candidate(&self, x: &Vec3, visit: impl FnMut(u32)) {
        if self.covers_no_cell_twice() { self.rows(x, visit) } else { self.deduplicated_cells(x, visit) }
    }

    /// Whether every periodic axis has at least 4 cells, so that a range box (at most 4 cells along an axis)
    /// covers no cell twice.
    fn covers_no_cell_twice(&self) -> bool {
        (0..3).all(|axis| !self.periodic[axis] || self.counts[axis] >= 4)
    }

    /// [`CellGrid::for_each_candidate`] when no cell can be covered twice: the cells of one x row are
    /// consecutive in the binning, so each row's spheres are one slice (two where the row wraps), found with
    /// two lookups instead of two per cell.
    fn rows(&self, x: &Vec3, mut visit: impl FnMut(u32)) {
        let c = self.range;
        let n = self.counts[0] as i64;
        let ys = self.axis_cells(1, x.y - c, x.y + c);
        let zs = self.axis_cells(2, x.z - c, x.z + c);
        for &(cy, crossing) in ys.as_slice() {
            // Partners beyond the y boundary are images shifted by `crossing * s` in x.
            let offset = crossing as f64 * self.shift;
            let first = self.axis_index(0, x.x - c - offset);
            let last = self.axis_index(0, x.x + c - offset).min(first.saturating_add(3));
            // The row's cells as at most two runs `[a, b)` of indices along x (`last - first < 4 <= n`: a
            // periodic row wraps at most once).
            let runs = if self.periodic[0] {
                let (a, b) = (first.rem_euclid(n), last.rem_euclid(n));
                if a <= b { [(a, b + 1), (0, 0)] } else { [(a, n), (0, b + 1)] }
            } else {
                [(first.clamp(0, n), last.saturating_add(1).clamp(0, n)), (0, 0)]
            };
            for &(cz, _) in zs.as_slice() {
                let row = self.flat([0, cy, cz]);
                for (a, b) in runs {
                    if a < b {
                        let (start, end) =
                            (self.cell_start[row + a as usize] as usize, self.cell_start[row + b as usize] as usize);
                        self.cell_spheres[start..end].iter().for_each(|&j| visit(j));
                    }
                }
            }
        }
    }

    /// [`CellGrid::for_each_candidate`] in a grid with a periodic axis of fewer than 4 cells, where a range box
    /// can cover a cell twice: the cells are listed, sorted and visited once each.
    fn deduplicated_cells(&self, x: &Vec3, mut visit: impl FnMut(u32)) {
        let c = self.range;
        let mut cells = [0usize; 64];
        let mut found = 0;
        let ys = self.axis_cells(1, x.y - c, x.y + c);
        let zs = self.axis_cells(2, x.z - c, x.z + c);
        for &(cy, crossing) in ys.as_slice() {
            // Partners beyond the y boundary are images shifted by `crossing * s` in x.
            let offset = crossing as f64 * self.shift;
            let xs = self.axis_cells(0, x.x - c - offset, x.x + c - offset);
            for &(cz, _) in zs.as_slice() {
                for &(cx, _) in xs.as_slice() {
                    cells[found] = self.flat([cx, cy, cz]);
                    found += 1;
                }
            }
        }
        let cells = &mut cells[..found];
        cells.sort_unstable();
        let mut previous = usize::MAX;
        for &cell in cells.iter() {
            if cell == previous {
                continue;
            }
            previous = cell;
            let (start, end) = (self.cell_start[cell] as usize, self.cell_start[cell + 1] as usize);
            self.cell_spheres[start..end].iter().for_each(|&j| visit(j));
        }
    }

    /// Appends to `out` every pair `(i, j)`, `i < j`, with `|d_ij| < r_i + r_j + margin` and
    /// `may_touch(i, j)`, ordered by `i` then `j`. The grid must have been built with
    /// `range >= 2 max(r) + margin`. Parallel, and the same output for any number of threads.
    pub fn pairs_within<S: Space>(
        &mut self,
        space: &S,
        positions: &[Vec3],
        radii: &[f64],
        margin: f64,
        may_touch: impl Fn(usize, usize) -> bool + Sync,
        out: &mut Vec<(u32, u32)>,
    ) {
        let chunks = positions.len().div_ceil(CHUNK);
        let mut found = std::mem::take(&mut self.found);
        found.resize_with(chunks, Default::default);
        let grid = &*self;
        found[..chunks].par_iter_mut().enumerate().for_each(|(chunk, (pairs, partners))| {
            pairs.clear();
            for i in chunk * CHUNK..((chunk + 1) * CHUNK).min(positions.len()) {
                partners.clear();
                grid.for_each_candidate(&positions[i], |j| {
                    let j = j as usize;
                    if j > i {
                        // The distance first: `may_touch` looks up bodies and bonds, and most candidates
                        // are out of reach.
                        let reach = radii[i] + radii[j] + margin;
                        if space.displacement(&positions[i], &positions[j]).norm_squared() < reach * reach
                            && may_touch(i, j)
                        {
                            partners.push(j as u32);
                        }
                    }
                });
                partners.sort_unstable();
                pairs.extend(partners.iter().map(|&j| (i as u32, j)));
            }
        });
        out.clear();
        for (pairs, _) in &found[..chunks] {
            out.extend_from_slice(pairs);
        }
        self.found = found;
    }
}

/// `t.floor() as i64` without the library call that `floor` is on baseline x86-64 (no SSE4.1 `roundsd`):
/// truncation, one less where it rounded up (a negative fraction). The same value for every `t`, the
/// saturation of `as` past `i64`'s range included (NaN: 0, as `floor(NaN) as i64`).
#[inline]
pub(crate) fn floor_to_integer(t: f64) -> i64 {
    let truncated = t as i64;
    if (truncated as f64) > t { truncated.saturating_sub(1) } else { truncated }
}

/// The reference answer: every pair `(i, j)`, `i < j`, with `|d_ij| < r_i + r_j + margin` and
/// `may_touch(i, j)`, by an O(N²) minimum-image search.
pub fn brute_force_pairs<S: Space>(
    space: &S,
    positions: &[Vec3],
    radii: &[f64],
    margin: f64,
    may_touch: impl Fn(usize, usize) -> bool,
) -> Vec<(u32, u32)> {
    let mut pairs = Vec::new();
    for i in 0..positions.len() {
        for j in i + 1..positions.len() {
            let reach = radii[i] + radii[j] + margin;
            if may_touch(i, j) && space.displacement(&positions[i], &positions[j]).norm_squared() < reach * reach {
                pairs.push((i as u32, j as u32));
            }
        }
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::floor_to_integer;
    use proptest::prelude::*;

    #[test]
    fn the_floor_without_the_library_is_the_floor_at_the_edges() {
        let edges = [
            0.0,
            -0.0,
            0.5,
            -0.5,
            -1.0,
            1.0 - f64::EPSILON,
            -f64::MIN_POSITIVE,
            9.223_372_036_854_775e18,
            -9.223_372_036_854_775e18,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        for t in edges {
            assert_eq!(floor_to_integer(t), t.floor() as i64, "t = {t:e}");
        }
    }

    proptest! {
        #[test]
        fn the_floor_without_the_library_is_the_floor(t in prop::num::f64::ANY, scale in -60i32..70) {
            let t = t * 2f64.powi(scale);
            prop_assert_eq!(floor_to_integer(t), t.floor() as i64);
        }
    }
}
