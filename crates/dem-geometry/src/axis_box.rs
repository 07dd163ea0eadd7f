//! A box whose boundaries are chosen per axis: open, periodic, or (along y) sliding Lees–Edwards images.
//!
//! On a periodic axis `a` of edge `L_a` the pair vector is reduced as in [`crate::PeriodicBox`],
//! `d_a -= L_a round(d_a / L_a)`; on an open axis it is left alone. The reduction is branch-free: an open
//! axis stores `L_a = 1/L_a = 0`, so `d_a - 0 round(0 d_a) = d_a` exactly. With sliding images on y (x must
//! then be periodic), the y-image `k = round(d_y / L_y)` shifts x by `k s` and moves with `k U e_x`, as in
//! [`crate::ShearedBox`] (shift `s` and velocity jump `U` set from outside, see `dem-shear`'s driver).
//!
//! This is the space of a general scene that mixes boundaries (a chute periodic along the flow and open
//! above its base; a drum periodic along its axis; a sheared layer confined by walls in z); the all-open,
//! all-periodic and all-sheared boxes keep their own types.

use crate::SlidingImages;
use crate::sheared::{cross_sliding_face, sliding_minimum_image};
use crate::space::{GeometryError, PairImage, Space, check_length, wrap_coordinate, wrap_outside_cell};
use dem_core::Vec3;

/// A box open or periodic per axis, optionally with sliding images across y.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AxisBox {
    /// Edge per axis, 0 on an open axis, m.
    lengths: Vec3,
    /// `1/L` per axis, 0 on an open axis.
    inverse_lengths: Vec3,
    /// Whether the y-images slide (Lees–Edwards).
    sliding_images: bool,
    shift: f64,
    jump_velocity: f64,
    sliding: f64,
}

impl AxisBox {
    /// A box periodic with edge `L` where `lengths` holds `Some(L)`, open where it holds `None`; the
    /// y-images slide along x when `sliding_images` (which needs x and y periodic).
    pub fn new(lengths: [Option<f64>; 3], sliding_images: bool) -> Result<Self, GeometryError> {
        for (axis, length) in ['x', 'y', 'z'].into_iter().zip(lengths) {
            if let Some(length) = length {
                check_length(axis, length)?;
            }
        }
        if sliding_images && (lengths[0].is_none() || lengths[1].is_none()) {
            return Err(GeometryError::SlidingNeedsPeriodic);
        }
        let edge = |a: usize| lengths[a].unwrap_or(0.0);
        let inverse = |a: usize| lengths[a].map_or(0.0, |l| 1.0 / l);
        Ok(Self {
            lengths: Vec3::new(edge(0), edge(1), edge(2)),
            inverse_lengths: Vec3::new(inverse(0), inverse(1), inverse(2)),
            sliding_images,
            shift: 0.0,
            jump_velocity: 0.0,
            sliding: 0.0,
        })
    }

    fn periodic(&self, axis: usize) -> bool {
        self.lengths[axis] > 0.0
    }
}

impl SlidingImages for AxisBox {
    fn height(&self) -> f64 {
        self.lengths.y
    }

    fn set_shift(&mut self, shift: f64) {
        if self.sliding_images {
            self.shift = wrap_coordinate(shift, self.lengths.x);
            self.sliding = shift;
        }
    }

    fn set_jump_velocity(&mut self, jump_velocity: f64) {
        if self.sliding_images {
            self.jump_velocity = jump_velocity;
        }
    }
}

impl Space for AxisBox {
    #[inline(always)]
    fn minimum_image(&self, a: &Vec3, b: &Vec3) -> PairImage {
        // An open y axis (inverse 0) gives image 0, so no x shift either; without sliding the shift is 0.
        sliding_minimum_image(a - b, &self.lengths, &self.inverse_lengths, self.shift)
    }

    #[inline]
    fn velocity_jump(&self, image: i32) -> Vec3 {
        Vec3::new(f64::from(image) * self.jump_velocity, 0.0, 0.0)
    }

    #[inline(always)]
    fn wrap(&self, position: &mut Vec3, velocity: &mut Vec3) {
        if self.periodic(1) && !(0.0..self.lengths.y).contains(&position.y) {
            (*position, *velocity) =
                cross_sliding_face(*position, *velocity, self.lengths.y, self.shift, self.jump_velocity);
        }
        for axis in [0, 2] {
            if self.periodic(axis) {
                position[axis] = wrap_coordinate(position[axis], self.lengths[axis]);
            }
        }
    }

    #[inline]
    fn wrap_all(&self, positions: &mut [Vec3], velocities: &mut [Vec3]) {
        // Every coordinate of a periodic axis in [0, L) is left as it is by `wrap`; an open axis is not wrapped.
        wrap_outside_cell(self, self.periodic_lengths(), positions, velocities, |_| true);
    }

    #[inline]
    fn wrap_all_where<F: Fn(usize) -> bool>(&self, positions: &mut [Vec3], velocities: &mut [Vec3], wraps: F) {
        wrap_outside_cell(self, self.periodic_lengths(), positions, velocities, wraps);
    }

    fn periodic_lengths(&self) -> [Option<f64>; 3] {
        [0, 1, 2].map(|a| self.periodic(a).then_some(self.lengths[a]))
    }

    fn image_shift(&self) -> f64 {
        self.shift
    }

    fn image_sliding(&self) -> f64 {
        self.sliding
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{OpenSpace, PeriodicBox, ShearedBox};
    use proptest::prelude::*;

    fn point() -> impl Strategy<Value = Vec3> {
        (-0.05..0.05f64, -0.05..0.05f64, -0.05..0.05f64).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    proptest! {
        /// All open is the open space and all periodic the periodic box, image for image: the per-axis box
        /// reduces each axis as its all-open or all-periodic counterpart does.
        #[test]
        fn all_open_and_all_periodic_agree_with_their_boxes(a in point(), b in point()) {
            let open = AxisBox::new([None; 3], false).unwrap();
            prop_assert_eq!(open.minimum_image(&a, &b), OpenSpace.minimum_image(&a, &b));
            let lengths = Vec3::new(0.02, 0.03, 0.04);
            let periodic = AxisBox::new([Some(0.02), Some(0.03), Some(0.04)], false).unwrap();
            let reference = PeriodicBox::new(lengths).unwrap().minimum_image(&a, &b).displacement;
            let d = periodic.minimum_image(&a, &b).displacement;
            // The periodic box divides by L, this one multiplies by 1/L: the two roundings may differ by an
            // ulp of the quotient, which moves the result by rounding only (or by L exactly at a tie).
            for axis in 0..3 {
                let diff = (d[axis] - reference[axis]).abs();
                prop_assert!(diff < 1e-15 || (diff - lengths[axis]).abs() < 1e-15, "{d} vs {reference}");
            }
        }

        /// A mixed box reduces its periodic axes and leaves its open axis alone; the result is a nearest
        /// image: at most half an edge on each periodic axis.
        #[test]
        fn a_mixed_box_reduces_only_its_periodic_axes(a in point(), b in point()) {
            let mixed = AxisBox::new([Some(0.02), None, Some(0.03)], false).unwrap();
            let d = mixed.minimum_image(&a, &b);
            prop_assert_eq!(d.displacement.y, a.y - b.y);
            prop_assert_eq!(d.image, 0);
            prop_assert!(d.displacement.x.abs() <= 0.01 + 1e-15 && d.displacement.z.abs() <= 0.015 + 1e-15);
            let mut wrapped = a;
            mixed.wrap(&mut wrapped, &mut Vec3::zeros());
            prop_assert_eq!(wrapped.y, a.y);
            prop_assert!((0.0..0.02).contains(&wrapped.x) && (0.0..0.03).contains(&wrapped.z));
        }

        /// Sliding images with an open z axis are the sheared box on x and y, and open on z.
        #[test]
        fn sliding_images_with_open_z_agree_with_the_sheared_box_on_x_and_y(
            a in point(), b in point(), shift in 0.0..0.04f64
        ) {
            let mut mixed = AxisBox::new([Some(0.02), Some(0.03), None], true).unwrap();
            let mut sheared = ShearedBox::new(Vec3::new(0.02, 0.03, 1.0)).unwrap();
            for space in [&mut mixed as &mut dyn SlidingImages, &mut sheared] {
                space.set_shift(shift);
                space.set_jump_velocity(2.0);
            }
            let (m, s) = (mixed.minimum_image(&a, &b), sheared.minimum_image(&a, &b));
            prop_assert_eq!(m.image, s.image);
            prop_assert_eq!(m.displacement.x, s.displacement.x);
            prop_assert_eq!(m.displacement.y, s.displacement.y);
            prop_assert_eq!(m.displacement.z, a.z - b.z);
            prop_assert_eq!(mixed.velocity_jump(m.image), sheared.velocity_jump(s.image));
            let (mut x, mut v) = (a + Vec3::new(0.0, 0.05, 0.0), Vec3::zeros());
            let (mut x2, mut v2) = (x, v);
            mixed.wrap(&mut x, &mut v);
            sheared.wrap(&mut x2, &mut v2);
            prop_assert_eq!((x.x, x.y, v), (x2.x, x2.y, v2));
            prop_assert_eq!(x.z, a.z);
        }
    }

    #[test]
    fn sliding_images_need_x_and_y_periodic() {
        assert_eq!(AxisBox::new([None, Some(0.02), Some(0.02)], true), Err(GeometryError::SlidingNeedsPeriodic));
        assert_eq!(AxisBox::new([Some(0.02), None, Some(0.02)], true), Err(GeometryError::SlidingNeedsPeriodic));
        assert!(AxisBox::new([Some(0.02), Some(0.02), None], true).is_ok());
    }

    #[test]
    fn without_sliding_images_the_shift_is_ignored() {
        let mut mixed = AxisBox::new([Some(0.02), Some(0.03), None], false).unwrap();
        mixed.set_shift(0.01);
        mixed.set_jump_velocity(3.0);
        let d = mixed.minimum_image(&Vec3::new(0.001, 0.029, 0.0), &Vec3::new(0.001, 0.001, 0.0));
        assert_eq!((d.image, d.displacement.x), (1, 0.0));
        assert_eq!(mixed.velocity_jump(1), Vec3::zeros());
    }
}
