//! `N` doubles side by side, for kernels that treat `N` bonds (or spheres) at once: `a + b`, `a * b`,
//! `a / b`, `sqrt a` lane by lane, and 3-vectors of lanes with the products of [`crate::Vec3`].
//!
//! Every operation is the IEEE operation of `f64` in each lane, and the vector products are written in the
//! order nalgebra evaluates them (`a . b = (a_x b_x + a_y b_y) + a_z b_z`, `a x b = (a_y b_z - a_z b_y, …)`,
//! `|a| = sqrt(a . a)`, `a / |a|` by division), so lane `k` of a kernel written with these types gives the
//! bits the scalar kernel gives for item `k`. The compiler turns the fixed-length loops into packed
//! instructions (two doubles per SSE2 register, four per AVX register): the arithmetic is the same whatever
//! the register width, which is why the same binary gives the same bits on every x86-64 CPU.

use crate::{Vec3, sin_cos};
use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// `N` doubles, one per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lanes<const N: usize>(pub [f64; N]);

impl<const N: usize> Lanes<N> {
    /// Every lane `value`.
    #[inline(always)]
    pub fn splat(value: f64) -> Self {
        Self([value; N])
    }

    /// Lane `k` is `f(k)`.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Self(std::array::from_fn(f))
    }

    /// `sqrt` in every lane (correctly rounded, as `f64::sqrt`).
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        let mut out = self.0;
        for value in &mut out {
            *value = value.sqrt();
        }
        Self(out)
    }

    /// True when `predicate` holds in every lane.
    #[inline(always)]
    pub fn all(self, predicate: impl Fn(f64) -> bool) -> bool {
        self.0.iter().all(|&value| predicate(value))
    }
}

macro_rules! lane_operator {
    ($trait:ident, $method:ident) => {
        impl<const N: usize> $trait for Lanes<N> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                let mut out = self.0;
                for k in 0..N {
                    out[k] = $trait::$method(out[k], other.0[k]);
                }
                Self(out)
            }
        }
    };
}

lane_operator!(Add, add);
lane_operator!(Sub, sub);
lane_operator!(Mul, mul);
lane_operator!(Div, div);

impl<const N: usize> AddAssign for Lanes<N> {
    #[inline(always)]
    fn add_assign(&mut self, other: Self) {
        *self = *self + other;
    }
}

impl<const N: usize> Neg for Lanes<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut out = self.0;
        for value in &mut out {
            *value = -*value;
        }
        Self(out)
    }
}

/// `(sin phi, cos phi)` in every lane, as [`sin_cos`] gives it: its series below 1e-3 rad in lanes (the
/// same operations in the same order), else the scalar function lane by lane.
#[inline(always)]
pub fn lane_sin_cos<const N: usize>(phi: Lanes<N>) -> (Lanes<N>, Lanes<N>) {
    if phi.all(|p| p.abs() < 1e-3) {
        let one = Lanes::splat(1.0);
        let p2 = phi * phi;
        let sin = phi * (one - p2 * Lanes::splat(1.0 / 6.0) * (one - p2 * Lanes::splat(1.0 / 20.0)));
        let cos = one - p2 * Lanes::splat(0.5) * (one - p2 * Lanes::splat(1.0 / 12.0));
        (sin, cos)
    } else {
        let pairs: [(f64, f64); N] = std::array::from_fn(|k| sin_cos(phi.0[k]));
        (Lanes::from_fn(|k| pairs[k].0), Lanes::from_fn(|k| pairs[k].1))
    }
}

/// A 3-vector per lane: lane `k` of `x`, `y`, `z` is item `k`'s vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneVec3<const N: usize> {
    /// x components.
    pub x: Lanes<N>,
    /// y components.
    pub y: Lanes<N>,
    /// z components.
    pub z: Lanes<N>,
}

impl<const N: usize> LaneVec3<N> {
    /// Lane `k` is `f(k)`.
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> Vec3) -> Self {
        let vectors: [Vec3; N] = std::array::from_fn(&mut f);
        Self {
            x: Lanes::from_fn(|k| vectors[k].x),
            y: Lanes::from_fn(|k| vectors[k].y),
            z: Lanes::from_fn(|k| vectors[k].z),
        }
    }

    /// Item `k`'s vector.
    #[inline(always)]
    pub fn lane(&self, k: usize) -> Vec3 {
        Vec3::new(self.x.0[k], self.y.0[k], self.z.0[k])
    }

    /// `a . b = (a_x b_x + a_y b_y) + a_z b_z`, nalgebra's order.
    #[inline(always)]
    pub fn dot(&self, other: &Self) -> Lanes<N> {
        self.x * other.x + self.y * other.y + self.z * other.z
    }

    /// `a x b`, nalgebra's order: `(a_y b_z - a_z b_y, a_z b_x - a_x b_z, a_x b_y - a_y b_x)`.
    #[inline(always)]
    pub fn cross(&self, other: &Self) -> Self {
        Self {
            x: self.y * other.z - self.z * other.y,
            y: self.z * other.x - self.x * other.z,
            z: self.x * other.y - self.y * other.x,
        }
    }

    /// `|a|^2 = a . a`.
    #[inline(always)]
    pub fn norm_squared(&self) -> Lanes<N> {
        self.dot(self)
    }

    /// `|a| = sqrt(a . a)`.
    #[inline(always)]
    pub fn norm(&self) -> Lanes<N> {
        self.norm_squared().sqrt()
    }

    /// `a / |a|`, each component divided (as nalgebra's `normalize`).
    #[inline(always)]
    pub fn normalize(&self) -> Self {
        let norm = self.norm();
        Self { x: self.x / norm, y: self.y / norm, z: self.z / norm }
    }

    /// Each component times `factor` (lane by lane).
    #[inline(always)]
    pub fn scale(&self, factor: Lanes<N>) -> Self {
        Self { x: self.x * factor, y: self.y * factor, z: self.z * factor }
    }
}

impl<const N: usize> Add for LaneVec3<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, other: Self) -> Self {
        Self { x: self.x + other.x, y: self.y + other.y, z: self.z + other.z }
    }
}

impl<const N: usize> Sub for LaneVec3<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, other: Self) -> Self {
        Self { x: self.x - other.x, y: self.y - other.y, z: self.z - other.z }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vectors() -> [Vec3; 4] {
        [
            Vec3::new(0.1, -0.7, 3.3e-4),
            Vec3::new(-1.0e-3, 2.0e-3, 0.3),
            Vec3::new(7.0, 1.0 / 3.0, -2.0 / 7.0),
            Vec3::new(1e-9, -5e5, 0.0),
        ]
    }

    #[test]
    fn every_lane_gives_the_bits_of_nalgebra() {
        let a = vectors();
        let b = [a[3], a[0], a[1], a[2]];
        let (la, lb) = (LaneVec3::<4>::from_fn(|k| a[k]), LaneVec3::<4>::from_fn(|k| b[k]));
        for k in 0..4 {
            assert_eq!(la.dot(&lb).0[k].to_bits(), a[k].dot(&b[k]).to_bits());
            assert_eq!(la.cross(&lb).lane(k), a[k].cross(&b[k]));
            assert_eq!(la.norm().0[k].to_bits(), a[k].norm().to_bits());
            assert_eq!(la.norm_squared().0[k].to_bits(), a[k].norm_squared().to_bits());
            assert_eq!(la.normalize().lane(k), a[k].normalize());
            assert_eq!((la + lb).lane(k), a[k] + b[k]);
            assert_eq!((la - lb).lane(k), a[k] - b[k]);
            assert_eq!(la.scale(lb.y).lane(k), a[k] * b[k].y);
            assert_eq!((la.x / lb.z).0[k].to_bits(), (a[k].x / b[k].z).to_bits());
            assert_eq!((-la.y).0[k].to_bits(), (-a[k].y).to_bits());
        }
    }
}
