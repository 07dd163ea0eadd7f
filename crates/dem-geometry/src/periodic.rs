//! Fully periodic box `[0, L_x) × [0, L_y) × [0, L_z)`: `d_a -= L_a round(d_a / L_a)` per axis.

use crate::space::{
    GeometryError, PairImage, Space, check_length, nearest, round_to_integer, wrap_coordinate, wrap_outside_cell,
};
use dem_core::Vec3;

/// A box periodic in all three directions.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PeriodicBox {
    lengths: Vec3,
}

impl PeriodicBox {
    /// A periodic box with edges `lengths`, m.
    pub fn new(lengths: Vec3) -> Result<Self, GeometryError> {
        for (axis, length) in ['x', 'y', 'z'].into_iter().zip(lengths.iter()) {
            check_length(axis, *length)?;
        }
        Ok(Self { lengths })
    }

    /// Edge lengths, m.
    pub fn lengths(&self) -> Vec3 {
        self.lengths
    }
}

impl Space for PeriodicBox {
    #[inline(always)]
    fn minimum_image(&self, a: &Vec3, b: &Vec3) -> PairImage {
        let d = a - b;
        let image = round_to_integer(d.y / self.lengths.y) as i32;
        PairImage {
            displacement: Vec3::new(
                nearest(d.x, self.lengths.x),
                nearest(d.y, self.lengths.y),
                nearest(d.z, self.lengths.z),
            ),
            image,
        }
    }

    #[inline]
    fn velocity_jump(&self, _image: i32) -> Vec3 {
        Vec3::zeros()
    }

    #[inline(always)]
    fn wrap(&self, position: &mut Vec3, _velocity: &mut Vec3) {
        for axis in 0..3 {
            position[axis] = wrap_coordinate(position[axis], self.lengths[axis]);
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
        [Some(self.lengths.x), Some(self.lengths.y), Some(self.lengths.z)]
    }
}
