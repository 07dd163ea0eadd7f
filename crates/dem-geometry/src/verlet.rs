//! Verlet neighbour list with a skin: the pairs within `r_i + r_j + skin`, kept until motion could bring
//! a pair that is not listed into contact.
//!
//! A pair left out at the build was farther than `r_c = r_i + r_j + skin` in every image. In a sheared box
//! the images themselves move: the lattice has slid by `Δs` since the build, a strain `ε = Δs / L_y`. Write
//! each sphere's displacement since the build as the mean shear's part plus the rest,
//! `u_i = ε (y_i0 - L_y/2) e_x + u'_i`. The separation of a pair in any image `k` is then
//! `d_k = A d_k0 + u'_i - u'_j` with the simple-shear map `A = 1 + ε e_x e_y^T` (the image's own slide
//! `k Δs` is exactly the mean shear of its height `k L_y`). So
//! `|d_k| >= σ(ε) |d_k0| - |u'_i| - |u'_j|`, `σ(ε) = sqrt(1 + ε²/4) - |ε|/2` the smallest stretch of `A`,
//! and an unlisted pair cannot touch while
//!
//! ```text
//! u'_1 + u'_2 + (1 - σ(ε)) r_c,max < skin
//! ```
//!
//! with `u'_1 >= u'_2` the two largest non-affine displacements. Without shear `ε = 0` and this is the
//! usual two-largest-displacements rule. Charging the mean flow (up to `γ̇ L_y / 2` at the top and bottom)
//! or the slide of the images `|Δs|` to every pair instead would rebuild a large sheared box every few
//! dozen steps, although only the fluctuations bring pairs together.

use crate::grid::CellGrid;
use crate::space::{GeometryError, Space};
use dem_core::Vec3;
use rayon::prelude::*;

/// The candidate pairs of the contact search.
#[derive(Clone, Debug)]
pub struct VerletList {
    skin: f64,
    grid: CellGrid,
    pairs: Vec<(u32, u32)>,
    reference_positions: Vec<Vec3>,
    reference_sliding: f64,
    range: f64,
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
            reference_sliding: 0.0,
            range: 0.0,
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

    /// The positions of the last build and how far the images had slid then, m.
    pub fn reference(&self) -> (&[Vec3], f64) {
        (&self.reference_positions, self.reference_sliding)
    }

    /// The grid of the last build.
    pub fn grid(&self) -> &CellGrid {
        &self.grid
    }

    /// How much of the skin has been used since the build: `u'_1 + u'_2 + (1 - σ(ε)) r_c,max` (module
    /// header), with `u'_1 >= u'_2` the two largest displacements apart from the mean shear. Infinite when
    /// there is no valid build.
    pub fn skin_used<S: Space>(&self, space: &S, positions: &[Vec3]) -> f64 {
        self.skin_used_of(space, positions, &[])
    }

    /// [`VerletList::skin_used`] over the spheres marked in `watched` only (all when it is empty): where
    /// the others are known to touch none that matters until the list is built again (the ghosts of a
    /// decomposed domain that are out of reach of its own spheres, and are not moved), their drift would
    /// rebuild the list for nothing.
    pub fn skin_used_of<S: Space>(&self, space: &S, positions: &[Vec3], watched: &[bool]) -> f64 {
        let Some(probe) = self.skin_probe(space, positions.len()) else {
            return f64::INFINITY;
        };
        probe.skin_used(probe.top(space, positions, watched))
    }

    /// What the skin check needs to measure `n` spheres' displacements since the build, for a pass that moves
    /// them to measure as it goes ([`SkinProbe`]); `None` when there is no valid build for `n` spheres.
    pub fn skin_probe<S: Space>(&self, space: &S, n: usize) -> Option<SkinProbe<'_>> {
        if self.builds == 0 || n != self.reference_positions.len() {
            return None;
        }
        Some(SkinProbe::since(space, &self.reference_positions, self.reference_sliding, self.range))
    }

    /// True when the list must be rebuilt before it can be trusted.
    pub fn needs_rebuild<S: Space>(&self, space: &S, positions: &[Vec3]) -> bool {
        self.skin_used(space, positions) >= self.skin
    }

    /// The pair search range for spheres of `radii`: the largest pair's contact distance plus the skin, m.
    pub fn range(&self, radii: &[f64]) -> f64 {
        2.0 * radii.iter().copied().fold(0.0, f64::max) + self.skin
    }

    /// Builds the list from scratch. `may_touch(i, j)` excludes pairs (same rod, bonded, …).
    pub fn build<S: Space>(
        &mut self,
        space: &S,
        positions: &[Vec3],
        radii: &[f64],
        may_touch: impl Fn(usize, usize) -> bool + Sync,
    ) -> Result<(), GeometryError> {
        let range = self.range(radii);
        self.grid.build(space, positions, radii, range)?;
        self.grid.pairs_within(space, positions, radii, self.skin, may_touch, &mut self.pairs);
        self.reference_positions.clear();
        self.reference_positions.extend_from_slice(positions);
        self.reference_sliding = space.image_sliding();
        self.range = range;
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

/// The skin check of one list in the space of now, for a pass over the spheres that measures each one's
/// displacement since the build as it moves it (the stepper's drift), instead of a pass of its own: the
/// same numbers as [`VerletList::skin_used`], which is built from it.
#[derive(Clone, Copy, Debug)]
pub struct SkinProbe<'a> {
    reference: &'a [Vec3],
    strain: f64,
    mid_height: f64,
    range: f64,
}

impl<'a> SkinProbe<'a> {
    /// The probe of displacements since `reference` was taken, when the images had slid by
    /// `reference_sliding` (m), for pairs listed up to `range` apart (the largest contact distance plus the
    /// skin, m): the rule of the module header for any set of spheres and any skin.
    pub fn since<S: Space>(space: &S, reference: &'a [Vec3], reference_sliding: f64, range: f64) -> Self {
        let (strain, mid_height) = match space.periodic_lengths()[1] {
            Some(height) => ((space.image_sliding() - reference_sliding) / height, 0.5 * height),
            None => (0.0, 0.0),
        };
        SkinProbe { reference, strain, mid_height, range }
    }

    /// The squared displacement of sphere `k`, now at `x`, since the build, apart from the mean shear.
    #[inline]
    pub fn displacement_squared<S: Space>(&self, space: &S, k: usize, x: &Vec3) -> f64 {
        self.squared_from(space, x, &self.reference[k])
    }

    /// The squared displacement from `x0` (a sphere's reference position) to `x`, apart from the mean shear.
    #[inline(always)]
    fn squared_from<S: Space>(&self, space: &S, x: &Vec3, x0: &Vec3) -> f64 {
        let mut u = space.displacement(x, x0);
        u.x -= self.strain * (x0.y - self.mid_height);
        u.norm_squared()
    }

    /// [`SkinProbe::displacement_squared`] of spheres `first..first + positions.len()`, now at `positions`,
    /// into `squared`: a loop without a branch, which the compiler can pack.
    #[inline(always)]
    pub fn displacements_squared<S: Space>(&self, space: &S, first: usize, positions: &[Vec3], squared: &mut [f64]) {
        let reference = &self.reference[first..first + positions.len()];
        for ((x, x0), squared) in positions.iter().zip(reference).zip(squared) {
            *squared = self.squared_from(space, x, x0);
        }
    }

    /// The two largest squared displacements of the spheres at `positions` marked in `watched` (all when it
    /// is empty), in a pass of its own (per chunk, then merged; NaN is kept as the largest).
    pub fn top<S: Space>(&self, space: &S, positions: &[Vec3], watched: &[bool]) -> (f64, f64) {
        let watch = |k: usize| watched.is_empty() || watched[k];
        positions
            .par_iter()
            .enumerate()
            .with_min_len(4096)
            .filter(|(k, _)| watch(*k))
            .fold(|| (0.0, 0.0), |top, (k, x)| SkinProbe::insert(top, self.displacement_squared(space, k, x)))
            .reduce(|| (0.0, 0.0), SkinProbe::merge)
    }

    /// The skin used, `u'_1 + u'_2 + (1 - σ(ε)) r_c,max`, when `top` holds the two largest squared
    /// displacements; infinite if either is NaN.
    pub fn skin_used(&self, (first, second): (f64, f64)) -> f64 {
        let (first, second) = (first.sqrt(), second.sqrt());
        let strain = self.strain;
        let least_stretch = (1.0 + 0.25 * strain * strain).sqrt() - 0.5 * strain.abs();
        let used = first + second + (1.0 - least_stretch) * self.range;
        if used.is_nan() { f64::INFINITY } else { used }
    }

    /// `(largest, second largest)` after seeing `value`; a NaN counts as larger than anything. Any order
    /// of the same values gives the same pair (up to which NaN), so chunks may be merged in any split.
    #[inline]
    pub fn insert((first, second): (f64, f64), value: f64) -> (f64, f64) {
        if value > first || value.is_nan() {
            (value, first)
        } else if value > second {
            (first, value)
        } else {
            (first, second)
        }
    }

    /// The two largest of two chunks' pairs.
    pub fn merge(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
        Self::insert(Self::insert(a, b.0), b.1)
    }
}
