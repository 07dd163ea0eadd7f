//! The [`Space`] trait: minimum image, image index, velocity jump and wrapping.
//!
//! For a pair vector `d = x_a - x_b` the space picks the nearest image of `b`,
//! `b' = b + k (s, L_y, 0) + m_x L_x e_x + m_z L_z e_z`, and reports `d' = x_a - x_b'` and the
//! y-image index `k`. In a sheared box the image `k` moves with `k U e_x` (`U = gamma_dot L_y`), so the
//! relative velocity of the pair is `v_a - v_b - k U e_x`: [`Space::velocity_jump`] gives `k U e_x`.

use dem_core::Vec3;
use thiserror::Error;

/// A pair vector reduced to the nearest image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairImage {
    /// Minimum-image displacement `x_a - x_b'`, m.
    pub displacement: Vec3,
    /// The y-image index `k` of `b'` (0 in spaces not periodic in y).
    pub image: i32,
}

/// Errors of geometry set-up.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum GeometryError {
    /// A periodic edge shorter than twice the interaction range: the minimum image is not unique.
    #[error(
        "the periodic box edge along {axis} is {length:e} m, but it must be at least twice the interaction range \
         ({cutoff:e} m) so that each pair has one nearest image"
    )]
    BoxTooSmall {
        /// `x`, `y` or `z`.
        axis: char,
        /// Edge length, m.
        length: f64,
        /// Largest pair cut-off (sum of radii plus skin), m.
        cutoff: f64,
    },
    /// A box edge that is not a positive finite length.
    #[error("the box edge along {axis} is {length}, but it must be a finite length > 0")]
    InvalidLength {
        /// `x`, `y` or `z`.
        axis: char,
        /// The value given.
        length: f64,
    },
    /// Sliding (Lees–Edwards) images across y in a box not periodic in x and y.
    #[error("sliding images across y need periodic x and y axes (the images slide along x)")]
    SlidingNeedsPeriodic,
    /// A non-finite position handed to the neighbour search.
    #[error("sphere {sphere} has a non-finite position: the state has blown up")]
    NonFinitePosition {
        /// Sphere index.
        sphere: usize,
    },
}

/// Checks that a box edge is a positive finite length.
pub(crate) fn check_length(axis: char, length: f64) -> Result<(), GeometryError> {
    if length.is_finite() && length > 0.0 { Ok(()) } else { Err(GeometryError::InvalidLength { axis, length }) }
}

/// The geometry of the domain: how pairs see each other and how spheres re-enter.
pub trait Space: Send + Sync {
    /// Minimum-image displacement `a - b` and the y-image index.
    fn minimum_image(&self, a: &Vec3, b: &Vec3) -> PairImage;

    /// The velocity of y-image `image` relative to the primary cell, `k U e_x` (zero unless sheared).
    fn velocity_jump(&self, image: i32) -> Vec3;

    /// Brings a position back into the primary cell and adjusts the velocity by the jump of the image
    /// it came from. Idempotent.
    fn wrap(&self, position: &mut Vec3, velocity: &mut Vec3);

    /// [`Space::wrap`] of every sphere of a slice (a chunk of a drift): the same as wrapping each. A space
    /// may skip the spheres it knows to be inside its primary cell, where `wrap` changes nothing.
    #[inline]
    fn wrap_all(&self, positions: &mut [Vec3], velocities: &mut [Vec3]) {
        for (position, velocity) in positions.iter_mut().zip(velocities.iter_mut()) {
            self.wrap(position, velocity);
        }
    }

    /// [`Space::wrap_all`] of the spheres `k` of the slice with `wraps(k)` only; the others are left exactly as
    /// they are, inside the cell or not (a chunk in which some spheres are not integrated alone).
    #[inline]
    fn wrap_all_where<F: Fn(usize) -> bool>(&self, positions: &mut [Vec3], velocities: &mut [Vec3], wraps: F)
    where
        Self: Sized,
    {
        for (k, (position, velocity)) in positions.iter_mut().zip(velocities.iter_mut()).enumerate() {
            if wraps(k) {
                self.wrap(position, velocity);
            }
        }
    }

    /// Edge lengths of the periodic directions (`None` where the space is open).
    fn periodic_lengths(&self) -> [Option<f64>; 3];

    /// The x-offset `s` of the first y-image (zero unless sheared), m.
    fn image_shift(&self) -> f64 {
        0.0
    }

    /// The x-offset of the first y-image as it has grown, not reduced modulo `L_x` (zero unless sheared), m:
    /// how far the lattice of images has slid, so that a point at height `y` of the primary cell has been
    /// carried `(sliding change) (y - L_y/2) / L_y` along x by the mean shear.
    fn image_sliding(&self) -> f64 {
        0.0
    }

    /// Minimum-image displacement alone.
    fn displacement(&self, a: &Vec3, b: &Vec3) -> Vec3 {
        self.minimum_image(a, b).displacement
    }

    /// Checks that every periodic edge is at least twice `cutoff`.
    fn check_cutoff(&self, cutoff: f64) -> Result<(), GeometryError> {
        for (axis, length) in ['x', 'y', 'z'].into_iter().zip(self.periodic_lengths()) {
            if let Some(length) = length
                && length < 2.0 * cutoff
            {
                return Err(GeometryError::BoxTooSmall { axis, length, cutoff });
            }
        }
        Ok(())
    }
}

/// A space whose y-images slide along x (Lees–Edwards): a driver sets the shift `s` of the image above and
/// its velocity `U` relative to the primary cell.
pub trait SlidingImages {
    /// The edge `L_y` across which the images slide, m.
    fn height(&self) -> f64;
    /// Sets the x-offset `s` of the image above, m.
    fn set_shift(&mut self, shift: f64);
    /// Sets the x-velocity `U` of the image above relative to the primary cell, m/s.
    fn set_jump_velocity(&mut self, jump_velocity: f64);
}

/// [`Space::wrap_all`] of a space whose `wrap` leaves a position unchanged when every coordinate `c` with a
/// length `L_c` in `lengths` lies in `[0, L_c)` (the others are not wrapped): four spheres at a time, tested
/// without a branch, and only a group with a sphere outside (or not finite) is wrapped sphere by sphere, of
/// its spheres `k` with `wraps(k)` ([`Space::wrap_all_where`]; `|_| true` for [`Space::wrap_all`]).
#[inline(always)]
pub(crate) fn wrap_outside_cell<S: Space>(
    space: &S,
    lengths: [Option<f64>; 3],
    positions: &mut [Vec3],
    velocities: &mut [Vec3],
    wraps: impl Fn(usize) -> bool,
) {
    let upper = Vec3::from_fn(|c, _| lengths[c].unwrap_or(f64::INFINITY));
    let lower = Vec3::from_fn(|c, _| if lengths[c].is_some() { 0.0 } else { f64::NEG_INFINITY });
    for (group, (positions, velocities)) in positions.chunks_mut(4).zip(velocities.chunks_mut(4)).enumerate() {
        let inside = positions.iter().fold(true, |inside, x| {
            inside
                & (x.x >= lower.x)
                & (x.x < upper.x)
                & (x.y >= lower.y)
                & (x.y < upper.y)
                & (x.z >= lower.z)
                & (x.z < upper.z)
        });
        if !inside {
            for (j, (position, velocity)) in positions.iter_mut().zip(velocities.iter_mut()).enumerate() {
                if wraps(4 * group + j) {
                    space.wrap(position, velocity);
                }
            }
        }
    }
}

/// Wraps `x` into `[0, length)`, robust to round-off at the upper edge.
#[inline(always)]
pub(crate) fn wrap_coordinate(x: f64, length: f64) -> f64 {
    if (0.0..length).contains(&x) {
        // Nearly every call, every step: already inside, no library call.
        return x;
    }
    wrap_outside(x, length)
}

/// [`wrap_coordinate`] of a coordinate outside the box: rare, kept out of the drift's loop.
#[cold]
#[inline(never)]
fn wrap_outside(x: f64, length: f64) -> f64 {
    let wrapped = x.rem_euclid(length);
    if wrapped >= length { 0.0 } else { wrapped }
}

/// `1.5 * 2^52`: adding and subtracting it rounds any `|t| < 2^51` to the nearest integer in two additions.
const ROUNDING_SHIFT: f64 = 6_755_399_441_055_744.0;

/// The integer nearest to `t` (ties to even), branch-free and without a library call: `(t + M) - M` with
/// `M = 1.5 * 2^52`, where the spacing of doubles is 1, so the addition itself rounds. Exact for
/// `|t| < 2^51`, far beyond any image index (a pair 2^51 box lengths apart has no meaningful fraction left);
/// NaN stays NaN. Rust never reassociates floating-point sums, so the two additions are kept as written.
#[inline]
pub fn round_to_integer(t: f64) -> f64 {
    (t + ROUNDING_SHIFT) - ROUNDING_SHIFT
}

/// Reduces a component of a displacement to the nearest image, `d - L round(d / L)`.
#[inline]
pub(crate) fn nearest(d: f64, length: f64) -> f64 {
    d - length * round_to_integer(d / length)
}
