//! Verlet neighbour list with a skin: the pairs within `r_i + r_j + skin`, kept until motion could bring
//! a pair that is not listed into contact.
//!
//! A pair left out at the build was farther than `r_i + r_j + skin` in every image. Since then its
//! distance can have shrunk by at most `u_i + u_j + |Δs|`: the two spheres' displacements and, for pairs
//! across the y boundary of a sheared box, the change of the image shift. The list is rebuilt when the two
//! largest displacements plus `|Δs|` reach the skin, so no contact is ever missed.

use crate::grid::CellGrid;
use crate::space::{GeometryError, Space, nearest};
use dem_core::Vec3;
use rayon::prelude::*;

/// The candidate pairs of the contact search.
#[derive(Clone, Debug)]
pub struct VerletList {
    skin: f64,
    grid: CellGrid,
    pairs: Vec<(u32, u32)>,
    reference_positions: Vec<Vec3>,
    reference_shift: f64,
    builds: usize,
}

impl VerletList {
    /// An empty list with the given skin, m. It is built on the first [`VerletList::update`].
    pub fn new(skin: f64) -> Self {
        Self {
            skin,
            grid: CellGrid::new(),
            pairs: Vec::new(),
            reference_positions: Vec::new(),
            reference_shift: 0.0,
            builds: 0,
        }
    }

    /// The skin, m.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// The listed pairs `(i, j)`, `i < j`, in ascending order.
    pub fn pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }

    /// How many times the list has been built.
    pub fn builds(&self) -> usize {
        self.builds
    }

    /// The grid of the last build.
    pub fn grid(&self) -> &CellGrid {
        &self.grid
    }

    /// How much of the skin has been used since the build: `u_1 + u_2 + |Δs|`, with `u_1 >= u_2` the two
    /// largest displacements. Infinite when there is no valid build.
    pub fn skin_used<S: Space>(&self, space: &S, positions: &[Vec3]) -> f64 {
        if self.builds == 0 || positions.len() != self.reference_positions.len() {
            return f64::INFINITY;
        }
        let (first, second) = positions
            .par_iter()
            .zip(&self.reference_positions)
            .with_min_len(4096)
            .map(|(x, x0)| (space.displacement(x, x0).norm(), 0.0))
            .reduce(|| (0.0, 0.0), top_two);
        let shift_change = match space.periodic_lengths()[0] {
            Some(length) => nearest(space.image_shift() - self.reference_shift, length).abs(),
            None => 0.0,
        };
        let used = first + second + shift_change;
        if used.is_nan() { f64::INFINITY } else { used }
    }

    /// True when the list must be rebuilt before it can be trusted.
    pub fn needs_rebuild<S: Space>(&self, space: &S, positions: &[Vec3]) -> bool {
        self.skin_used(space, positions) >= self.skin
    }

    /// Builds the list from scratch. `may_touch(i, j)` excludes pairs (same rod, bonded, …).
    pub fn build<S: Space>(
        &mut self,
        space: &S,
        positions: &[Vec3],
        radii: &[f64],
        may_touch: impl Fn(usize, usize) -> bool + Sync,
    ) -> Result<(), GeometryError> {
        let range = 2.0 * radii.iter().copied().fold(0.0, f64::max) + self.skin;
        self.grid.build(space, positions, radii, range)?;
        self.grid.pairs_within(space, positions, radii, self.skin, may_touch, &mut self.pairs);
        self.reference_positions.clear();
        self.reference_positions.extend_from_slice(positions);
        self.reference_shift = space.image_shift();
        self.builds += 1;
        Ok(())
    }

    /// Rebuilds the list if motion since the last build could let a contact be missed; returns whether
    /// it did.
    pub fn update<S: Space>(
        &mut self,
        space: &S,
        positions: &[Vec3],
        radii: &[f64],
        may_touch: impl Fn(usize, usize) -> bool + Sync,
    ) -> Result<bool, GeometryError> {
        if self.needs_rebuild(space, positions) {
            self.build(space, positions, radii, may_touch)?;
            Ok(true)
        } else {
            Ok(false)
        }
    }
}

/// Merges two (largest, second largest) pairs.
fn top_two(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let mut all = [a.0, a.1, b.0, b.1];
    all.sort_unstable_by(|x, y| y.total_cmp(x));
    (all[0], all[1])
}
