//! What a wall receives from the spheres touching it, summed exactly: for wall `W` and its touching spheres
//! `i`, the force `F_W = -sum_i F_i`, the torque about its reference point `T_W = sum_i (b_W,i x (-F_i) -
//! C_i)`, the elastic energy and dissipation power of its contacts, the power it delivers `P_W = sum_i (F_i
//! . u_W(c_i) + C_i . w_W)`, and over a step of `dt` the work booked at the evaluation and the work it does,
//! each contact's `P_i dt` rounded on its own before it is added.
//!
//! Every sum is an [`ExactSum`], so that it does not depend on how the spheres are cut into chunks (threads)
//! or parts (MPI ranks): the parts' sums merge into the one-part run's bits.

use dem_core::{ExactSum, Vec3};
use serde::{Deserialize, Serialize};

/// What one wall received in the last force evaluation, rounded ([`WallLoadSums::rounded`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallLoad {
    /// Total force on the wall (the negative of the sum of its loads on the spheres), N.
    pub force: Vec3,
    /// Total torque on the wall about its reference point (the origin of its pose now), N m.
    pub torque: Vec3,
    /// Elastic energy stored in its contacts, J.
    pub elastic_energy: f64,
    /// Power dissipated in its contacts, W.
    pub dissipation_power: f64,
    /// The part of it booked at the evaluation, W: all of it, or, when the dampers' work on the spheres is
    /// booked over the kicks, the rest and their work against the wall's surface velocity, `F_d . u_W`.
    pub booked_power: f64,
    /// Rate at which it does work on the spheres (0 for a fixed wall), W.
    pub power: f64,
    /// Number of spheres touching it.
    pub touching: u32,
}

/// What one wall received, as exact sums (see the module header).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WallLoadSums {
    /// Force on the wall, per component, N.
    pub force: [ExactSum; 3],
    /// Torque on the wall about its reference point, per component, N m.
    pub torque: [ExactSum; 3],
    /// Elastic energy of its contacts, J.
    pub elastic_energy: ExactSum,
    /// Power dissipated in its contacts, W.
    pub dissipation_power: ExactSum,
    /// Power booked at the evaluation, W.
    pub booked_power: ExactSum,
    /// Power it delivers to the spheres, W.
    pub power: ExactSum,
    /// The booked work over the step, `sum_i booked_i dt`, J.
    pub booked_work: ExactSum,
    /// The work it does over the step, `sum_i P_i dt`, J.
    pub work: ExactSum,
    /// Spheres touching it.
    pub touching: u32,
}

impl WallLoadSums {
    /// Adds one contact's share (`touching` aside) over a step of `dt`.
    #[inline]
    pub(crate) fn add(&mut self, share: &WallLoad, dt: f64) {
        for axis in 0..3 {
            self.force[axis].add(share.force[axis]);
            self.torque[axis].add(share.torque[axis]);
        }
        self.elastic_energy.add(share.elastic_energy);
        self.dissipation_power.add(share.dissipation_power);
        self.booked_power.add(share.booked_power);
        self.power.add(share.power);
        self.booked_work.add(share.booked_power * dt);
        self.work.add(share.power * dt);
        self.touching += 1;
    }

    /// Adds another chunk's or part's sums.
    pub fn merge(&mut self, other: &WallLoadSums) {
        for axis in 0..3 {
            self.force[axis].merge(&other.force[axis]);
            self.torque[axis].merge(&other.torque[axis]);
        }
        self.elastic_energy.merge(&other.elastic_energy);
        self.dissipation_power.merge(&other.dissipation_power);
        self.booked_power.merge(&other.booked_power);
        self.power.merge(&other.power);
        self.booked_work.merge(&other.booked_work);
        self.work.merge(&other.work);
        self.touching += other.touching;
    }

    /// Whether no contact was added (then every sum is zero and [`WallLoadSums::clear`] has nothing to do).
    pub fn is_empty(&self) -> bool {
        self.touching == 0
    }

    /// Back to zero; costs nothing when nothing was added.
    pub fn clear(&mut self) {
        if !self.is_empty() {
            *self = WallLoadSums::default();
        }
    }

    /// The sums rounded, each once.
    pub fn rounded(&self) -> WallLoad {
        let vector = |sums: &[ExactSum; 3]| Vec3::new(sums[0].value(), sums[1].value(), sums[2].value());
        WallLoad {
            force: vector(&self.force),
            torque: vector(&self.torque),
            elastic_energy: self.elastic_energy.value(),
            dissipation_power: self.dissipation_power.value(),
            booked_power: self.booked_power.value(),
            power: self.power.value(),
            touching: self.touching,
        }
    }
}

/// What every wall of a simulation gave the ledger in one evaluation.
#[derive(Clone, Debug, Default)]
pub struct WallTotals {
    /// Elastic energy of all wall contacts, J.
    pub elastic_energy: ExactSum,
    /// Work booked at the evaluation over the step, J.
    pub booked_work: ExactSum,
    /// Work the walls do on the spheres over the step, J.
    pub work: ExactSum,
}

impl WallTotals {
    /// Adds one wall's sums.
    pub fn add(&mut self, sums: &WallLoadSums) {
        if !sums.is_empty() {
            self.elastic_energy.merge(&sums.elastic_energy);
            self.booked_work.merge(&sums.booked_work);
            self.work.merge(&sums.work);
        }
    }

    /// Adds another set's totals.
    pub fn merge(&mut self, other: &WallTotals) {
        self.elastic_energy.merge(&other.elastic_energy);
        self.booked_work.merge(&other.booked_work);
        self.work.merge(&other.work);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn share(k: f64) -> WallLoad {
        WallLoad {
            force: Vec3::new(k, -2.0 * k, 1e-17 * k),
            torque: Vec3::new(1e-9 * k, 3.0, -k),
            elastic_energy: 1e-12 * k,
            dissipation_power: 0.1 / k,
            booked_power: 0.05 / k,
            power: k.sin(),
            touching: 1,
        }
    }

    #[test]
    fn sums_split_anyhow_merge_to_the_same_bits() {
        let dt = 3.7e-7;
        let mut whole = WallLoadSums::default();
        (1..200).for_each(|k| whole.add(&share(k as f64 * 0.37), dt));
        // Three parts of uneven sizes, merged in another order than they were added.
        let mut parts = [WallLoadSums::default(), WallLoadSums::default(), WallLoadSums::default()];
        (1..200).for_each(|k| parts[(k * 7) % 3].add(&share(k as f64 * 0.37), dt));
        let mut merged = WallLoadSums::default();
        for part in parts.iter().rev() {
            merged.merge(part);
        }
        // The limbs may carry differently (`==` on the sums compares them): the values are exact, so compare
        // them, every one, and the works over the step the rounded load does not show.
        assert_eq!(merged.rounded(), whole.rounded());
        assert_eq!(merged.work.value().to_bits(), whole.work.value().to_bits());
        assert_eq!(merged.booked_work.value().to_bits(), whole.booked_work.value().to_bits());
        assert_eq!(whole.touching, 199);
    }

    #[test]
    fn clearing_returns_to_zero() {
        let mut sums = WallLoadSums::default();
        sums.add(&share(2.0), 1e-6);
        assert!(!sums.is_empty());
        sums.clear();
        assert!(sums.is_empty() && sums.work.is_zero() && sums.force.iter().all(ExactSum::is_zero));
        assert_eq!(sums.rounded(), WallLoad::default());
    }
}
