//! When the parts must be refreshed, judged without a pass over the spheres at every step.
//!
//! The rule is the Verlet list's (`dem_geometry::verlet`) with the ghost margin as its skin: refresh once
//! `u'_1 + u'_2 + (1 - σ(ε_R)) r` may reach the margin, `u'_k` the own spheres' displacements since the
//! refresh `R` apart from the mean shear. The drift already measures each own sphere's displacement since
//! the list's last build `B` (the list's skin). Write `s` for the images' slide, `H` the sheared height,
//! `ε_B = (s - s_B) / H` the strain since the build. For a sphere whose positions at `R`, `B` and now are
//! each other's nearest images (the rule's own premise: every displacement here is far below half the
//! cell), the `H`-multiples of the slide cancel and
//!
//! ```text
//! u'_R(now) = u'_R(B) + u'_B(now) + ε_B Δy_RB e_x
//! ```
//!
//! exactly, `Δy_RB` its y displacement from `R` to `B`. At each build this part measures the two largest
//! `|u'_R(B)|`, `R_1 >= R_2`, and the largest `|Δy_RB|`, `Y`, in one pass over its own spheres. After it,
//! with `B_1 >= B_2` the two largest `|u'_B(now)|` (the drift's), the two largest `|u'_R(now)|` sum to at
//! most `(R_1 + R_2) + (B_1 + B_2) + 2 |ε_B| Y`, and either alone is at most `R_1 + B_1 + |ε_B| Y`: the
//! part reports `(R_1 + B_1 + |ε_B| Y, R_2 + B_2 + |ε_B| Y)`, whose sum bounds its own pair's and whose
//! first bounds its largest, so the parts' reports merged as displacements are bounds on the merged pair.
//! A part whose bound alone would call for a refresh measures exactly instead (one pass), so a refresh
//! comes early only by what the parts' bounds add across parts. When the refresh comes changes no bit
//! (the ghosts held are always enough), only how many there are.

use dem_core::Vec3;
use dem_geometry::{SkinProbe, Space, VerletList};

/// What a part of a decomposed domain watches besides its list: its own spheres' displacements since the
/// parts were last refreshed.
#[derive(Clone, Debug)]
pub(super) struct RefreshWatch {
    /// Positions at the refresh (all the part's spheres; only own ones are measured), m.
    reference: Vec<Vec3>,
    /// How far the images had slid then, m.
    sliding: f64,
    /// The range of the pairs the ghosts are kept for (the ghost range), m.
    range: f64,
    /// What was measured at the list's last build, if the list has been built since the refresh.
    mark: Option<BuildMark>,
}

/// The displacements since the refresh at one build of the list (module header).
#[derive(Clone, Copy, Debug)]
struct BuildMark {
    /// Which build ([`VerletList::builds`]).
    build: usize,
    /// `R_1 >= R_2`, m.
    top: (f64, f64),
    /// `Y`, m.
    rise: f64,
    /// The slide of the images at the build, m.
    sliding: f64,
}

impl RefreshWatch {
    /// A watch from a refresh with the spheres at `positions` in `space`, for pairs up to `range` apart.
    pub(super) fn new<S: Space>(space: &S, positions: &[Vec3], range: f64) -> Self {
        Self { reference: positions.to_vec(), sliding: space.image_sliding(), range, mark: None }
    }

    /// The probe of displacements since the refresh, in the space of now.
    pub(super) fn probe<S: Space>(&self, space: &S) -> SkinProbe<'_> {
        SkinProbe::since(space, &self.reference, self.sliding, self.range)
    }

    /// The margin used since the refresh by the displacements whose two largest squares are `top`.
    pub(super) fn used<S: Space>(&self, space: &S, top: (f64, f64)) -> f64 {
        self.probe(space).skin_used(top)
    }

    /// The two largest squared displacements of the `owned` spheres since the refresh, in a pass of their own.
    pub(super) fn measure<S: Space>(&self, space: &S, positions: &[Vec3], owned: &[bool]) -> (f64, f64) {
        self.probe(space).top(space, positions, owned)
    }

    /// Notes the list's build if it is one not yet seen: one pass over the `owned` spheres at the build's
    /// positions. Call it in the space of the build (before the space moves on).
    pub(super) fn note_build<S: Space>(&mut self, space: &S, list: &VerletList, owned: &[bool]) {
        let build = list.builds();
        let (at_build, sliding) = list.reference();
        if self.mark.is_some_and(|m| m.build == build) || at_build.len() != self.reference.len() {
            return;
        }
        debug_assert_eq!(sliding, space.image_sliding(), "a build is noted in its own space");
        let probe = self.probe(space);
        let (mut top, mut rise) = ((0.0, 0.0), 0.0_f64);
        for (k, x) in at_build.iter().enumerate().filter(|(k, _)| owned[*k]) {
            top = SkinProbe::insert(top, probe.displacement_squared(space, k, x));
            // NaN is kept (f64::max would drop it).
            let dy = space.displacement(x, &self.reference[k]).y.abs();
            rise = if dy > rise || dy.is_nan() { dy } else { rise };
        }
        self.mark = Some(BuildMark { build, top: (top.0.sqrt(), top.1.sqrt()), rise, sliding });
    }

    /// Bounds on the two largest squared displacements of the own spheres since the refresh (module header),
    /// from `own_top`, the two largest squared displacements of the own spheres since the list's build;
    /// `None` when the list's build was not noted.
    pub(super) fn bound<S: Space>(&self, space: &S, list: &VerletList, own_top: (f64, f64)) -> Option<(f64, f64)> {
        let mark = self.mark.filter(|m| m.build == list.builds())?;
        let strain = match space.periodic_lengths()[1] {
            Some(height) => (space.image_sliding() - mark.sliding) / height,
            None => 0.0,
        };
        let shear = strain.abs() * mark.rise;
        let first = mark.top.0 + own_top.0.sqrt() + shear;
        let second = mark.top.1 + own_top.1.sqrt() + shear;
        Some((first * first, second * second))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_geometry::{PeriodicBox, ShearedBox};

    /// A small deterministic generator of numbers in [-0.5, 0.5) (xorshift).
    struct Noise(u64);

    impl Noise {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        }

        fn vector(&mut self) -> Vec3 {
            Vec3::new(self.next(), self.next(), self.next())
        }
    }

    /// Moves 64 spheres of `space` (edges `lengths`) by a wandering peculiar velocity plus the mean shear
    /// `shear_rate` (m per m and step; the images slide with it), rebuilds the list every `every` steps, and
    /// checks at every step that the bound is not below the exact measure.
    fn bound_holds<S: Space>(mut space: S, lengths: Vec3, shear_rate: f64, slide: impl Fn(&mut S, f64), every: usize) {
        let (n, steps) = (64, 400);
        let mut noise = Noise(0x9e37_79b9_7f4a_7c15);
        let mid_height = 0.5 * lengths.y;
        let mut x: Vec<Vec3> = (0..n).map(|_| (noise.vector() + Vec3::repeat(0.5)).component_mul(&lengths)).collect();
        let mut peculiar: Vec<Vec3> = (0..n).map(|_| noise.vector() * 4e-5).collect();
        let owned: Vec<bool> = (0..n).map(|k| k % 3 != 0).collect();
        let radii = vec![0.005; n];
        let mut list = VerletList::new(0.004);
        let watch_range = 0.015;
        let mut watch = RefreshWatch::new(&space, &x, watch_range);
        let mut largest: f64 = 0.0;
        for step in 1..=steps {
            slide(&mut space, step as f64);
            for (k, p) in x.iter_mut().enumerate() {
                peculiar[k] += noise.vector() * 4e-6;
                let mut v = peculiar[k] + Vec3::x() * (shear_rate * (p.y - mid_height));
                *p += v;
                space.wrap(p, &mut v);
            }
            if step % every == 1 {
                list.build(&space, &x, &radii, |_, _| true).unwrap();
                watch.note_build(&space, &list, &owned);
            }
            let since_build = list.skin_probe(&space, n).unwrap().top(&space, &x, &owned);
            let bound = watch.bound(&space, &list, since_build).expect("the build was noted");
            let exact = watch.measure(&space, &x, &owned);
            // The bound adds the same rounded terms the exact value is made of: a few ulps apart at most.
            let (b1, e1) = (bound.0.sqrt(), exact.0.sqrt());
            assert!(b1 >= e1 * (1.0 - 1e-12), "step {step}: the largest, {e1} m, above its bound {b1} m");
            let (b, e) = (b1 + bound.1.sqrt(), e1 + exact.1.sqrt());
            assert!(b >= e * (1.0 - 1e-12), "step {step}: the pair, {e} m, above its bound {b} m");
            largest = largest.max(e);
        }
        // The walk went far enough to matter: beyond a margin of a radius, below the cell's half.
        assert!(largest > 0.005 && largest < 0.05, "the spheres moved {largest} m");
    }

    #[test]
    fn the_bound_holds_in_a_periodic_box() {
        let lengths = Vec3::new(0.2, 0.15, 0.1);
        bound_holds(PeriodicBox::new(lengths).unwrap(), lengths, 0.0, |_, _| {}, 37);
    }

    #[test]
    fn the_bound_holds_in_a_sheared_cell_whose_images_slide_a_cell_height() {
        // The images slide 4e-4 m a step, 0.16 m over the run: the strain since a build (up to 0.14 between
        // builds 53 steps apart) times the rise since the refresh is a term the bound needs.
        let lengths = Vec3::new(0.2, 0.15, 0.1);
        let shear_rate = 4e-4 / lengths.y;
        let space = ShearedBox::new(lengths).unwrap();
        bound_holds(space, lengths, shear_rate, |s, step| s.set_shift(step * 4e-4), 53);
    }
}
