//! The bond-law interface: what the engine hands a law for bond `(i, j)`, and what it gets back.
//!
//! A law sees only the two spheres' kinematics, the bond's constants and its own state; the space
//! (periodic or Lees–Edwards) has already turned positions into the minimum-image displacement
//! `d = x_j - x_i` and added its velocity jump to `v_j`. Forces act at the bond centre
//! `c = x_i + d/2`, so the moments returned include the moments of the forces about each centre.

use crate::{BondProperties, DamperLoads, KinematicsBlock, ResponseBlock};
use dem_core::{Quat, Vec3};

/// What the engine hands the law each step, for bond `(i, j)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondKinematics {
    /// `d = x_j - x_i`, minimum image, m: the bond axis points from `i` to `j`.
    pub displacement: Vec3,
    /// Velocity of sphere `i`, m/s (for a velocity-Verlet engine, the half-step velocity).
    pub velocity_i: Vec3,
    /// Velocity of sphere `j`, m/s, including the space's velocity jump for this image.
    pub velocity_j: Vec3,
    /// Angular velocity of sphere `i` (world frame), rad/s.
    pub angular_velocity_i: Vec3,
    /// Angular velocity of sphere `j` (world frame), rad/s.
    pub angular_velocity_j: Vec3,
    /// Orientation of sphere `i` (body to world).
    pub orientation_i: Quat,
    /// Orientation of sphere `j` (body to world).
    pub orientation_j: Quat,
    /// Time step `dt` over which the velocities act, s.
    pub time_step: f64,
}

impl BondKinematics {
    /// The same bond seen as `(j, i)`: `d -> -d` and the two spheres exchanged.
    pub fn swapped(&self) -> Self {
        Self {
            displacement: -self.displacement,
            velocity_i: self.velocity_j,
            velocity_j: self.velocity_i,
            angular_velocity_i: self.angular_velocity_j,
            angular_velocity_j: self.angular_velocity_i,
            orientation_i: self.orientation_j,
            orientation_j: self.orientation_i,
            time_step: self.time_step,
        }
    }
}

/// What the law returns for bond `(i, j)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BondResponse {
    /// Force on sphere `i`, N; sphere `j` gets `-force_on_i`.
    pub force_on_i: Vec3,
    /// Total moment on `i` about its centre, N m: `(c - x_i) x F_i + M_i`.
    pub moment_on_i: Vec3,
    /// Total moment on `j` about its centre, N m: `(c - x_j) x (-F_i) + M_j`.
    pub moment_on_j: Vec3,
    /// Stored energy of Eq. 16 after the update, J.
    pub potential_energy: f64,
    /// The dampers' part of the loads above (Eqs. 9–12) and the power they remove,
    /// `c_n v_n^2 + c_t |v_t|^2 + c_tor w_n^2 + c_ben |w_t|^2 >= 0`: an engine that books the dampers' work
    /// over its own kicks needs them apart.
    pub dampers: DamperLoads,
    /// The bond has broken (this step or before): it carries nothing and the engine should drop it.
    pub broken: bool,
}

impl BondResponse {
    /// The response of a broken bond: no load, no energy.
    pub const BROKEN: Self = Self {
        force_on_i: Vec3::new(0.0, 0.0, 0.0),
        moment_on_i: Vec3::new(0.0, 0.0, 0.0),
        moment_on_j: Vec3::new(0.0, 0.0, 0.0),
        potential_energy: 0.0,
        dampers: DamperLoads {
            force_on_i: Vec3::new(0.0, 0.0, 0.0),
            moment_on_i: Vec3::new(0.0, 0.0, 0.0),
            moment_on_j: Vec3::new(0.0, 0.0, 0.0),
            dissipation_power: 0.0,
        },
        broken: true,
    };
}

/// A bond law: forces and moments between two bonded spheres from their kinematics and the bond state.
pub trait BondLaw: Send + Sync {
    /// What the bond remembers between steps. Serde, so that a checkpoint of a run can store it.
    type State: Clone + Send + Sync + std::fmt::Debug + serde::Serialize + serde::de::DeserializeOwned;

    /// Whether the law reads the spheres' orientations (`BondKinematics::orientation_i/j`). An engine may
    /// skip integrating orientations that no law reads; a law that needs them keeps the default.
    const USES_ORIENTATION: bool = true;

    /// Whether this law damps a bond of `properties` (its [`BondResponse::dampers`] can be non-zero): the
    /// engine books the dampers' work only for damped bonds. The built-in laws damp with the coefficients
    /// of Eqs. 9–12 in `properties`; a law with dashpots of its own says so here.
    fn is_damped(&self, properties: &BondProperties) -> bool {
        properties.is_damped()
    }

    /// State of a fresh, unstressed bond made from the current kinematics.
    fn new_state(&self, properties: &BondProperties, kinematics: &BondKinematics) -> Self::State;

    /// Advances the state by one step and returns the loads on both spheres.
    fn evaluate(
        &self,
        properties: &BondProperties,
        kinematics: &BondKinematics,
        state: &mut Self::State,
    ) -> BondResponse;

    /// Evaluates a block of bonds: bond `k < properties.len()` (at most [`crate::BOND_BLOCK`]) has the kinematics
    /// `kinematics.get(k)` and the state `states[k]`; it is left alone when `skip[k]` (its response is not
    /// read), and otherwise gets its response set and its state advanced exactly as [`BondLaw::evaluate`]
    /// does. The default evaluates the bonds one by one; a law may evaluate several at once (the built-in
    /// Potyondy–Cundall law does, in SIMD lanes) as long as every bond gets the bits it would get alone.
    fn evaluate_block(
        &self,
        properties: &[BondProperties],
        kinematics: &KinematicsBlock,
        states: &mut [Self::State],
        skip: &[bool],
        responses: &mut ResponseBlock,
    ) {
        for k in 0..properties.len() {
            if !skip[k] {
                let response = self.evaluate(&properties[k], &kinematics.get(k), &mut states[k]);
                responses.set(k, &response);
            }
        }
    }
}
