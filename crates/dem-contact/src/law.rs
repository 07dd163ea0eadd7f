//! The contact-law interface the engine calls once per touching pair: geometry in, force and energies out.
//!
//! Torques follow from the response: `tau_i = b_i x F + C`, `tau_j = b_j x (-F) - C`, with `F` the force on
//! `i` at the contact point and `C` a pure couple (rolling or twisting resistance; zero for the laws here).

use crate::geometry::ContactGeometry;
use dem_core::Vec3;

/// What one evaluation of a contact law returns.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactResponse {
    /// Force on sphere `i`, applied at the contact point; `j` gets `-force`, N.
    pub force: Vec3,
    /// Extra pure moment on `i` (rolling or twisting resistance); `j` gets `-couple`, N m.
    pub couple: Vec3,
    /// Energy stored in the contact springs now, J.
    pub elastic_energy: f64,
    /// Power removed by dampers, sliding and the springs' losses at these velocities, W:
    /// `-dissipative_force . v_rel` plus the decrease of the stored energy that is not elastic work (it can
    /// be negative: an incremental spring that stiffens at a fixed displacement gains energy).
    pub dissipation_power: f64,
    /// The share of `force` that does no elastic work (the dashpots', and a sliding or micro-slipping
    /// tangential force), N; zero for a purely elastic law. The engine books the work of this force over the
    /// kicks that apply it (exact for velocity Verlet) instead of its power at the evaluation's velocities,
    /// and the rest of `dissipation_power` at the evaluation.
    pub dissipative_force: Vec3,
}

impl ContactResponse {
    /// Torque on sphere `i` about its centre: `b_i x F + C`.
    pub fn torque_i(&self, geometry: &ContactGeometry) -> Vec3 {
        geometry.branch_i.cross(&self.force) + self.couple
    }

    /// Torque on sphere `j` about its centre: `b_j x (-F) - C`.
    pub fn torque_j(&self, geometry: &ContactGeometry) -> Vec3 {
        geometry.branch_j.cross(&(-self.force)) - self.couple
    }
}

/// A complete contact law between two spheres of different bodies.
///
/// The engine is generic over it, so every call is monomorphised: no dynamic dispatch per pair.
pub trait ContactLaw: Send + Sync {
    /// What the law remembers between steps for one contact; `()` for a frictionless law. Serde, so that a
    /// checkpoint of a run can store it.
    type History: Copy + Default + Send + Sync + std::fmt::Debug + serde::Serialize + serde::de::DeserializeOwned;
    /// `false`: the engine need store nothing per contact.
    const KEEPS_HISTORY: bool;

    /// Force and energies of one contact; `history` is updated in place (reset to default when the spheres
    /// do not overlap).
    fn evaluate(&self, geometry: &ContactGeometry, history: &mut Self::History) -> ContactResponse;

    /// Tangent normal stiffness `K_n = dF_n/d delta` at overlap `overlap` and effective radius `R*`, N/m: what
    /// a time-step advisor needs (the largest expected overlap gives the largest stiffness).
    fn normal_stiffness(&self, overlap: f64, effective_radius: f64) -> f64;

    /// Whether the law may return a non-zero [`ContactResponse::dissipative_force`]; `false` lets the engine
    /// skip the bookkeeping of its work.
    fn has_dissipative_forces(&self) -> bool {
        true
    }
}
