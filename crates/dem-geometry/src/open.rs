//! Open space: no periodicity, the displacement of a pair is plain `a - b`.

use crate::space::{PairImage, Space};
use dem_core::Vec3;

/// Unbounded space (walls, if any, are separate objects).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OpenSpace;

impl Space for OpenSpace {
    #[inline(always)]
    fn minimum_image(&self, a: &Vec3, b: &Vec3) -> PairImage {
        PairImage { displacement: a - b, image: 0 }
    }

    #[inline]
    fn velocity_jump(&self, _image: i32) -> Vec3 {
        Vec3::zeros()
    }

    #[inline(always)]
    fn wrap(&self, _position: &mut Vec3, _velocity: &mut Vec3) {}

    #[inline(always)]
    fn wrap_all(&self, _positions: &mut [Vec3], _velocities: &mut [Vec3]) {}

    #[inline]
    fn wrap_all_where<F: Fn(usize) -> bool>(&self, _positions: &mut [Vec3], _velocities: &mut [Vec3], _wraps: F) {}

    fn periodic_lengths(&self) -> [Option<f64>; 3] {
        [None; 3]
    }
}
