//! A reproducible stream of random doubles for the unit tests (xorshift64*: the same values on every
//! machine, no dependency).

use dem_core::Vec3;

/// A stream of doubles in [-1, 1); the seed must not be 0.
pub(crate) struct Stream(pub(crate) u64);

impl Stream {
    pub(crate) fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        bits as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// A vector of components in [-scale, scale).
    pub(crate) fn vec(&mut self, scale: f64) -> Vec3 {
        Vec3::new(self.next(), self.next(), self.next()) * scale
    }

    /// `n` such vectors.
    pub(crate) fn vecs(&mut self, n: usize, scale: f64) -> Vec<Vec3> {
        (0..n).map(|_| self.vec(scale)).collect()
    }
}
