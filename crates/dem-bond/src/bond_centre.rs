//! Kinematics at the bond centre and the loads the bond puts on its spheres (paper Eqs. 1–4, 9–12, 16).
//!
//! With `d = x_j - x_i`, axis `n = d/|d|` and centre `c = x_i + d/2`:
//!
//! - relative velocity at `c`: `v_rel = (v_j + w_j x (c - x_j)) - (v_i + w_i x (c - x_i))
//!   = (v_j - v_i) - (w_i + w_j) x d/2`, split into `v_n = v_rel . n` and `v_t = v_rel - v_n n`;
//! - relative angular velocity `w_rel = w_j - w_i`, split into twist `w_n = w_rel . n` and bending
//!   `w_t = w_rel - w_n n`.
//!
//! Loads are applied at `c`: sphere `i` gets `F_i` and the couple `M_i`, sphere `j` gets `-F_i` and `-M_i`,
//! so the moments about the centres are `(d/2) x F_i + M_i` and `(d/2) x F_i - M_i` and the pair's total
//! moment about any point vanishes. Damping (Eqs. 9–12) adds `c_n v_n n + c_t v_t` to `F_i` and
//! `c_tor w_n n + c_ben w_t` to `M_i`; it is not stored.
//!
//! Every expression is odd or even under `(i, j) -> (j, i)` operation by operation (`d -> -d` negates
//! `n`, `v_rel`, `w_rel` exactly and leaves `v_n`, `w_n` unchanged), so the swapped evaluation gives the
//! same loads bit for bit.
//!
//! # A toolkit for bond laws
//!
//! The built-in laws and a law written outside this crate use the same three pieces:
//! [`BondCentre::new`] (the kinematics above), [`ElasticLoads`] (the loads the law's springs carry, with
//! [`ElasticLoads::failure`] for breakage against [`crate::BondStrength`] and [`ElasticLoads::response`]
//! to add the dampers of Eqs. 9–12 and apply everything at the centre), and [`DamperLoads`] (the dampers'
//! part, which the engine books apart; [`DamperLoads::applied`] builds it for a law's own dashpots and
//! [`ElasticLoads::response_with_dampers`] applies those instead). See `examples/custom_bond_law.rs`.

use crate::breakage::BondFailure;
use crate::{BondKinematics, BondProperties, BondResponse};
use dem_core::Vec3;

/// Geometry and relative motion of the two spheres, seen from the bond centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondCentre {
    /// `d/2`, from `x_i` to the centre `c`.
    pub half_displacement: Vec3,
    /// `|d|`, m.
    pub length: f64,
    /// Axis `n = d/|d|`, from `i` to `j`.
    pub axis: Vec3,
    /// `v_n = v_rel . n`, m/s (positive when stretching).
    pub normal_velocity: f64,
    /// `v_t = v_rel - v_n n`, m/s.
    pub shear_velocity: Vec3,
    /// `w_n = (w_j - w_i) . n`, rad/s.
    pub twist_rate: f64,
    /// `w_t = (w_j - w_i) - w_n n`, rad/s.
    pub bending_rate: Vec3,
}

impl BondCentre {
    /// The bond centre's geometry and relative motion for bond `(i, j)` (`|d| > 0`).
    pub fn new(kinematics: &BondKinematics) -> Self {
        let d = kinematics.displacement;
        let length = d.norm();
        let axis = d * (1.0 / length);
        let half_displacement = d * 0.5;
        let spin_sum = kinematics.angular_velocity_i + kinematics.angular_velocity_j;
        let relative_velocity = (kinematics.velocity_j - kinematics.velocity_i) - spin_sum.cross(&half_displacement);
        let normal_velocity = relative_velocity.dot(&axis);
        let relative_spin = kinematics.angular_velocity_j - kinematics.angular_velocity_i;
        let twist_rate = relative_spin.dot(&axis);
        Self {
            half_displacement,
            length,
            axis,
            normal_velocity,
            shear_velocity: relative_velocity - axis * normal_velocity,
            twist_rate,
            bending_rate: relative_spin - axis * twist_rate,
        }
    }
}

/// The elastic loads a bond carries, as felt by sphere `i`: what a law's springs compute.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ElasticLoads {
    /// `F_n`, positive in tension (pulls `i` towards `j`), N.
    pub normal_force: f64,
    /// `F_t` on `i`, perpendicular to `n`, N.
    pub shear_force: Vec3,
    /// `M_n`, the twisting moment on `i` about `n`, N m.
    pub twist_moment: f64,
    /// `M_t` on `i`, perpendicular to `n`, N m.
    pub bending_moment: Vec3,
}

impl ElasticLoads {
    /// The failure, if the bond has a strength and these loads exceed it.
    pub fn failure(&self, properties: &BondProperties) -> Option<BondFailure> {
        properties.strength.and_then(|strength| {
            strength.failure(
                properties,
                self.normal_force,
                self.shear_force.norm(),
                self.twist_moment.abs(),
                self.bending_moment.norm(),
            )
        })
    }

    /// Adds the dampers of Eqs. 9–12 (from `properties`) and applies everything at the bond centre; the
    /// stored energy is Eq. 16 with the stiffnesses of `properties`.
    pub fn response(&self, properties: &BondProperties, centre: &BondCentre) -> BondResponse {
        self.response_with_dampers(properties, centre, DamperLoads::new(properties, centre))
    }

    /// Applies these loads and the given `dampers` (a law's own, from [`DamperLoads::applied`]) at the
    /// bond centre; the stored energy is Eq. 16 with the stiffnesses of `properties`.
    pub fn response_with_dampers(
        &self,
        properties: &BondProperties,
        centre: &BondCentre,
        dampers: DamperLoads,
    ) -> BondResponse {
        let n = centre.axis;
        let elastic_force = n * self.normal_force + self.shear_force;
        let elastic_couple = n * self.twist_moment + self.bending_moment;
        let elastic_moment_of_force = centre.half_displacement.cross(&elastic_force);
        BondResponse {
            force_on_i: elastic_force + dampers.force_on_i,
            moment_on_i: elastic_moment_of_force + elastic_couple + dampers.moment_on_i,
            moment_on_j: elastic_moment_of_force - elastic_couple + dampers.moment_on_j,
            potential_energy: properties.potential_energy(
                self.normal_force,
                self.shear_force.norm_squared(),
                self.twist_moment,
                self.bending_moment.norm_squared(),
            ),
            dampers,
            broken: false,
        }
    }
}

/// The dampers' part of a bond's loads (Eqs. 9–12): the force `c_n v_n n + c_t v_t` and the couple
/// `c_tor w_n n + c_ben w_t` on `i`, applied at the bond centre like the elastic loads.
///
/// An engine that books the dampers' work over its own kicks (the ledger of `dem-integrate`) needs this
/// part alone: it depends on the kinematics only, never on the law's state, so it is the same for every law.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DamperLoads {
    /// Damping force on `i`, N; `j` gets `-force_on_i`.
    pub force_on_i: Vec3,
    /// Damping moment on `i` about its centre, `(d/2) x F_d + C_d`, N m.
    pub moment_on_i: Vec3,
    /// Damping moment on `j` about its centre, `(d/2) x F_d - C_d`, N m.
    pub moment_on_j: Vec3,
    /// Power the dampers remove at these velocities, `c_n v_n^2 + c_t |v_t|^2 + c_tor w_n^2 + c_ben |w_t|^2`, W.
    pub dissipation_power: f64,
}

impl DamperLoads {
    /// A damping force `force_on_i` and couple `couple_on_i` on `i`, applied at the bond centre like the
    /// elastic loads, removing `dissipation_power` (W, >= 0): for a law with dashpots of its own.
    pub fn applied(centre: &BondCentre, force_on_i: Vec3, couple_on_i: Vec3, dissipation_power: f64) -> Self {
        let moment_of_force = centre.half_displacement.cross(&force_on_i);
        Self {
            force_on_i,
            moment_on_i: moment_of_force + couple_on_i,
            moment_on_j: moment_of_force - couple_on_i,
            dissipation_power,
        }
    }

    /// The dampers of Eqs. 9–12 with the coefficients of `properties`.
    pub fn new(properties: &BondProperties, centre: &BondCentre) -> Self {
        let n = centre.axis;
        let force_on_i =
            n * (properties.normal_damping * centre.normal_velocity) + centre.shear_velocity * properties.shear_damping;
        let couple_on_i =
            n * (properties.twist_damping * centre.twist_rate) + centre.bending_rate * properties.bending_damping;
        let dissipation_power = properties.normal_damping * centre.normal_velocity * centre.normal_velocity
            + properties.shear_damping * centre.shear_velocity.norm_squared()
            + properties.twist_damping * centre.twist_rate * centre.twist_rate
            + properties.bending_damping * centre.bending_rate.norm_squared();
        Self::applied(centre, force_on_i, couple_on_i, dissipation_power)
    }
}
