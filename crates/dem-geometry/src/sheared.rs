//! Sheared periodic box (Lees–Edwards geometry): periodic in x and z; the images across y are shifted in
//! x by `s` and move with `U = gamma_dot L_y` in x.
//!
//! The shift `s(t) = U t mod L_x` and the velocity jump `U` are set from outside (the shear cell drives
//! them, see `dem-shear`). Minimum image of `d`: `k = round(d_y/L_y)`, `d_y -= k L_y`, `d_x -= k s`, then
//! the x and z wraps; the relative velocity loses `k U e_x`. A sphere leaving through the top re-enters at
//! the bottom with `x -= s`, `v_x -= U`, and the reverse through the bottom.

use crate::space::{
    GeometryError, PairImage, SlidingImages, Space, check_length, round_to_integer, wrap_coordinate, wrap_outside_cell,
};
use dem_core::Vec3;

/// Periodic box whose y-images slide in x. Serde keeps the shift and the velocity jump, so a checkpoint
/// resumes the images where they were.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(from = "ShearedBoxFields", into = "ShearedBoxFields")]
pub struct ShearedBox {
    lengths: Vec3,
    /// `1/L` per axis (derived: the minimum image multiplies instead of dividing).
    inverse_lengths: Vec3,
    shift: f64,
    jump_velocity: f64,
    /// The shift as set, not reduced modulo `L_x` (the distance the image above has slid), m.
    sliding: f64,
}

/// What a [`ShearedBox`] is stored as.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct ShearedBoxFields {
    lengths: Vec3,
    shift: f64,
    jump_velocity: f64,
    #[serde(default)]
    sliding: f64,
}

impl From<ShearedBoxFields> for ShearedBox {
    fn from(f: ShearedBoxFields) -> Self {
        let inverse_lengths = f.lengths.map(|l| 1.0 / l);
        Self { lengths: f.lengths, inverse_lengths, shift: f.shift, jump_velocity: f.jump_velocity, sliding: f.sliding }
    }
}

impl From<ShearedBox> for ShearedBoxFields {
    fn from(b: ShearedBox) -> Self {
        Self { lengths: b.lengths, shift: b.shift, jump_velocity: b.jump_velocity, sliding: b.sliding }
    }
}

impl ShearedBox {
    /// A sheared box with edges `lengths`, no shift and no velocity jump yet.
    pub fn new(lengths: Vec3) -> Result<Self, GeometryError> {
        for (axis, length) in ['x', 'y', 'z'].into_iter().zip(lengths.iter()) {
            check_length(axis, *length)?;
        }
        Ok(ShearedBoxFields { lengths, shift: 0.0, jump_velocity: 0.0, sliding: 0.0 }.into())
    }

    /// Edge lengths, m.
    pub fn lengths(&self) -> Vec3 {
        self.lengths
    }

    /// Sets the x-offset `s` of the image above (reduced to `[0, L_x)`), m.
    pub fn set_shift(&mut self, shift: f64) {
        self.shift = wrap_coordinate(shift, self.lengths.x);
        self.sliding = shift;
    }

    /// Sets the x-velocity `U` of the image above relative to the primary cell, m/s.
    pub fn set_jump_velocity(&mut self, jump_velocity: f64) {
        self.jump_velocity = jump_velocity;
    }

    /// The x-velocity `U` of the image above, m/s.
    pub fn jump_velocity(&self) -> f64 {
        self.jump_velocity
    }
}

/// The nearest image of the pair vector `d` in a box of edges `lengths` (inverses `inverse_lengths`) whose
/// y-images are shifted by `shift` along x: `k = round(d_y/L_y)`, `d_y -= k L_y`, `d_x -= k s`, then the x and
/// z wraps. An edge and inverse of 0 leave that axis alone (an open axis of [`crate::AxisBox`]). The one
/// minimum image of every box whose y-images slide.
#[inline]
pub(crate) fn sliding_minimum_image(d: Vec3, lengths: &Vec3, inverse_lengths: &Vec3, shift: f64) -> PairImage {
    let (l, inverse) = (lengths, inverse_lengths);
    let image = round_to_integer(d.y * inverse.y);
    let x = d.x - image * shift;
    PairImage {
        displacement: Vec3::new(
            x - l.x * round_to_integer(x * inverse.x),
            d.y - image * l.y,
            d.z - l.z * round_to_integer(d.z * inverse.z),
        ),
        image: image as i32,
    }
}

/// Brings `position.y` back into `[0, height)` across the sliding faces: each crossing upward moves the sphere
/// to the image below, `x -= s`, `v_x -= U` (and the reverse downward); returns the new position and
/// velocity. The one rule for every box whose y-images slide ([`ShearedBox`], [`crate::AxisBox`]); x and z
/// are wrapped by the caller. Rare (a sphere crossing the face), so kept out of the drift's loop, and by value
/// so that the caller's state can stay in registers.
#[cold]
#[inline(never)]
pub(crate) fn cross_sliding_face(
    mut position: Vec3,
    mut velocity: Vec3,
    height: f64,
    shift: f64,
    jump_velocity: f64,
) -> (Vec3, Vec3) {
    let mut crossings = (position.y / height).floor();
    let mut y = position.y - crossings * height;
    if y >= height {
        // Round-off put a sphere just below the bottom at the top edge: it has not crossed.
        y -= height;
        crossings += 1.0;
    }
    if crossings != 0.0 {
        position.x -= crossings * shift;
        velocity.x -= crossings * jump_velocity;
    }
    position.y = y.max(0.0);
    (position, velocity)
}

impl Space for ShearedBox {
    #[inline(always)]
    fn minimum_image(&self, a: &Vec3, b: &Vec3) -> PairImage {
        sliding_minimum_image(a - b, &self.lengths, &self.inverse_lengths, self.shift)
    }

    #[inline]
    fn velocity_jump(&self, image: i32) -> Vec3 {
        Vec3::new(f64::from(image) * self.jump_velocity, 0.0, 0.0)
    }

    #[inline(always)]
    fn wrap(&self, position: &mut Vec3, velocity: &mut Vec3) {
        let height = self.lengths.y;
        if (0.0..height).contains(&position.y) {
            // Nearly every call: no crossing of the sliding boundary.
            position.x = wrap_coordinate(position.x, self.lengths.x);
            position.z = wrap_coordinate(position.z, self.lengths.z);
            return;
        }
        (*position, *velocity) = cross_sliding_face(*position, *velocity, height, self.shift, self.jump_velocity);
        position.x = wrap_coordinate(position.x, self.lengths.x);
        position.z = wrap_coordinate(position.z, self.lengths.z);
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

    fn image_shift(&self) -> f64 {
        self.shift
    }

    fn image_sliding(&self) -> f64 {
        self.sliding
    }
}

impl SlidingImages for ShearedBox {
    fn height(&self) -> f64 {
        self.lengths().y
    }

    fn set_shift(&mut self, shift: f64) {
        ShearedBox::set_shift(self, shift);
    }

    fn set_jump_velocity(&mut self, jump_velocity: f64) {
        ShearedBox::set_jump_velocity(self, jump_velocity);
    }
}
