//! A block of bonds handed to a law at once ([`crate::BondLaw::evaluate_block`]): their kinematics and their
//! responses as structures of arrays, so that a kernel over SIMD lanes loads and stores `L` consecutive
//! bonds' components with one instruction each (`displacement[axis][k]` is component `axis` of bond `k`).
//!
//! [`KinematicsBlock::get`] / [`ResponseBlock::set`] give the one-bond view, for laws that evaluate bonds one
//! at a time.

use crate::{BondKinematics, BondResponse, DamperLoads};
use dem_core::{Quat, Vec3};

/// The most bonds in a block: enough to fill SIMD lanes many times, few enough that a block's kinematics and
/// responses stay in the first-level cache.
pub const BOND_BLOCK: usize = 32;

/// Components `[x, y, z]` of a vector for every bond of a block.
pub type BlockVec3 = [[f64; BOND_BLOCK]; 3];

fn put(target: &mut BlockVec3, k: usize, value: &Vec3) {
    for axis in 0..3 {
        target[axis][k] = value[axis];
    }
}

fn take(source: &BlockVec3, k: usize) -> Vec3 {
    Vec3::new(source[0][k], source[1][k], source[2][k])
}

/// The kinematics of a block of bonds (see [`BondKinematics`] for each field's meaning).
#[derive(Clone, Debug, PartialEq)]
pub struct KinematicsBlock {
    /// `d = x_j - x_i` (minimum image), m.
    pub displacement: BlockVec3,
    /// `v_i`, m/s.
    pub velocity_i: BlockVec3,
    /// `v_j` with the space's velocity jump, m/s.
    pub velocity_j: BlockVec3,
    /// `w_i`, rad/s.
    pub angular_velocity_i: BlockVec3,
    /// `w_j`, rad/s.
    pub angular_velocity_j: BlockVec3,
    /// Orientations of `i` (set only for a law that reads them, [`crate::BondLaw::USES_ORIENTATION`]).
    pub orientation_i: [Quat; BOND_BLOCK],
    /// Orientations of `j` (likewise).
    pub orientation_j: [Quat; BOND_BLOCK],
    /// The time step of every bond of the block, s.
    pub time_step: f64,
}

impl Default for KinematicsBlock {
    fn default() -> Self {
        let zero = [[0.0; BOND_BLOCK]; 3];
        Self {
            displacement: zero,
            velocity_i: zero,
            velocity_j: zero,
            angular_velocity_i: zero,
            angular_velocity_j: zero,
            orientation_i: [Quat::identity(); BOND_BLOCK],
            orientation_j: [Quat::identity(); BOND_BLOCK],
            time_step: 0.0,
        }
    }
}

impl KinematicsBlock {
    /// Sets bond `k`'s motion (not its orientations).
    #[inline]
    pub fn set_motion(
        &mut self,
        k: usize,
        displacement: &Vec3,
        velocity_i: &Vec3,
        velocity_j: &Vec3,
        spins: [&Vec3; 2],
    ) {
        put(&mut self.displacement, k, displacement);
        put(&mut self.velocity_i, k, velocity_i);
        put(&mut self.velocity_j, k, velocity_j);
        put(&mut self.angular_velocity_i, k, spins[0]);
        put(&mut self.angular_velocity_j, k, spins[1]);
    }

    /// Sets bond `k` from its one-bond kinematics (whose time step must be the block's).
    pub fn set(&mut self, k: usize, kinematics: &BondKinematics) {
        let spins = [&kinematics.angular_velocity_i, &kinematics.angular_velocity_j];
        self.set_motion(k, &kinematics.displacement, &kinematics.velocity_i, &kinematics.velocity_j, spins);
        self.orientation_i[k] = kinematics.orientation_i;
        self.orientation_j[k] = kinematics.orientation_j;
        self.time_step = kinematics.time_step;
    }

    /// Bond `k`'s kinematics.
    #[inline]
    pub fn get(&self, k: usize) -> BondKinematics {
        BondKinematics {
            displacement: take(&self.displacement, k),
            velocity_i: take(&self.velocity_i, k),
            velocity_j: take(&self.velocity_j, k),
            angular_velocity_i: take(&self.angular_velocity_i, k),
            angular_velocity_j: take(&self.angular_velocity_j, k),
            orientation_i: self.orientation_i[k],
            orientation_j: self.orientation_j[k],
            time_step: self.time_step,
        }
    }

    /// Bond `k`'s velocity of `j` as the law sees it (with the space's jump).
    #[inline]
    pub fn velocity_j(&self, k: usize) -> Vec3 {
        take(&self.velocity_j, k)
    }
}

/// The responses of a block of bonds (see [`BondResponse`] for each field's meaning).
#[derive(Clone, Debug, PartialEq)]
pub struct ResponseBlock {
    /// Force on `i`, N.
    pub force_on_i: BlockVec3,
    /// Total moment on `i`, N m.
    pub moment_on_i: BlockVec3,
    /// Total moment on `j`, N m.
    pub moment_on_j: BlockVec3,
    /// Stored energy, J.
    pub potential_energy: [f64; BOND_BLOCK],
    /// The dampers' force on `i`, N.
    pub damper_force_on_i: BlockVec3,
    /// The dampers' moment on `i`, N m.
    pub damper_moment_on_i: BlockVec3,
    /// The dampers' moment on `j`, N m.
    pub damper_moment_on_j: BlockVec3,
    /// Power the dampers remove, W.
    pub dissipation_power: [f64; BOND_BLOCK],
    /// The bond has broken.
    pub broken: [bool; BOND_BLOCK],
}

impl Default for ResponseBlock {
    fn default() -> Self {
        let zero = [[0.0; BOND_BLOCK]; 3];
        Self {
            force_on_i: zero,
            moment_on_i: zero,
            moment_on_j: zero,
            potential_energy: [0.0; BOND_BLOCK],
            damper_force_on_i: zero,
            damper_moment_on_i: zero,
            damper_moment_on_j: zero,
            dissipation_power: [0.0; BOND_BLOCK],
            broken: [true; BOND_BLOCK],
        }
    }
}

impl ResponseBlock {
    /// Sets bond `k`'s response.
    #[inline]
    pub fn set(&mut self, k: usize, response: &BondResponse) {
        put(&mut self.force_on_i, k, &response.force_on_i);
        put(&mut self.moment_on_i, k, &response.moment_on_i);
        put(&mut self.moment_on_j, k, &response.moment_on_j);
        self.potential_energy[k] = response.potential_energy;
        put(&mut self.damper_force_on_i, k, &response.dampers.force_on_i);
        put(&mut self.damper_moment_on_i, k, &response.dampers.moment_on_i);
        put(&mut self.damper_moment_on_j, k, &response.dampers.moment_on_j);
        self.dissipation_power[k] = response.dampers.dissipation_power;
        self.broken[k] = response.broken;
    }

    /// Bond `k`'s response.
    #[inline]
    pub fn get(&self, k: usize) -> BondResponse {
        BondResponse {
            force_on_i: take(&self.force_on_i, k),
            moment_on_i: take(&self.moment_on_i, k),
            moment_on_j: take(&self.moment_on_j, k),
            potential_energy: self.potential_energy[k],
            dampers: DamperLoads {
                force_on_i: take(&self.damper_force_on_i, k),
                moment_on_i: take(&self.damper_moment_on_i, k),
                moment_on_j: take(&self.damper_moment_on_j, k),
                dissipation_power: self.dissipation_power[k],
            },
            broken: self.broken[k],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bond_set_in_a_block_is_read_back_whole() {
        let v = |a: f64| Vec3::new(a, -2.0 * a, 0.5 + a);
        let kinematics = BondKinematics {
            displacement: v(1.0),
            velocity_i: v(2.0),
            velocity_j: v(3.0),
            angular_velocity_i: v(4.0),
            angular_velocity_j: v(5.0),
            orientation_i: Quat::from_scaled_axis(v(0.1)),
            orientation_j: Quat::from_scaled_axis(v(0.2)),
            time_step: 1e-7,
        };
        let mut block = KinematicsBlock::default();
        block.set(7, &kinematics);
        assert_eq!(block.get(7), kinematics);
        assert_eq!(block.velocity_j(7), v(3.0));
        let response = BondResponse {
            force_on_i: v(6.0),
            moment_on_i: v(7.0),
            moment_on_j: v(8.0),
            potential_energy: 9.0,
            dampers: DamperLoads {
                force_on_i: v(10.0),
                moment_on_i: v(11.0),
                moment_on_j: v(12.0),
                dissipation_power: 13.0,
            },
            broken: false,
        };
        let mut responses = ResponseBlock::default();
        responses.set(BOND_BLOCK - 1, &response);
        assert_eq!(responses.get(BOND_BLOCK - 1), response);
    }
}
