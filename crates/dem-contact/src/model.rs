//! Composition of a contact law from sub-models, after LAMMPS's granular sub-models, resolved at compile time.
//!
//! A [`ContactModel`] evaluates, in this order and from one [`ContactGeometry`]:
//! 1. the normal law: elastic force `F_ne(delta)`, tangent stiffness `K_n = dF_ne/d delta`, energy `U_n`;
//! 2. the normal dashpot `F_nd = -eta_n v_n`, `eta_n` from the damping law and `K_n`;
//! 3. the tangential law, which receives the damping law to build its own dashpot from its stiffness `K_t`
//!    and keeps its spring and dashpot within the Coulomb cap `mu F_ne`.
//!
//! Force on `i`: `F = (F_ne + F_nd) n + F_t`. Rolling and twisting resistance would add a couple.

use crate::geometry::ContactGeometry;
use crate::law::{ContactLaw, ContactResponse};
use dem_core::Vec3;
use serde::{Deserialize, Serialize};

/// The elastic normal response at one overlap.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NormalResponse {
    /// Elastic normal force `F_ne` (repulsive when positive), N.
    pub force: f64,
    /// Tangent stiffness `K_n = dF_ne/d delta`, N/m: the stiffness the dampers use.
    pub stiffness: f64,
    /// Stored energy `U_n(delta)` with `F_ne = dU_n/d delta`, J.
    pub elastic_energy: f64,
}

/// An elastic law for the normal direction.
pub trait NormalLaw: Send + Sync {
    /// Force, tangent stiffness and stored energy at overlap `delta > 0` and effective radius `R*`.
    fn evaluate(&self, overlap: f64, effective_radius: f64) -> NormalResponse;
}

/// A viscous dashpot in parallel with a spring.
pub trait DampingLaw: Send + Sync {
    /// Dashpot coefficient `eta` (force `-eta v`), N s/m, for bodies of reduced mass `m*` and a spring of
    /// tangent stiffness `K`. Never negative.
    fn coefficient(&self, effective_mass: f64, stiffness: f64) -> f64;

    /// Whether any coefficient can be non-zero.
    fn damps(&self) -> bool;
}

/// The tangential force of one evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TangentialResponse {
    /// Tangential force on `i` (spring and dashpot), N; `|force| <= mu F_ne`.
    pub force: Vec3,
    /// Energy stored in the tangential spring, J.
    pub elastic_energy: f64,
    /// Power removed by the tangential dashpot and by sliding, W.
    pub dissipation_power: f64,
    /// The share of `force` that does no elastic work (the dashpot's; all of it while sliding), N.
    pub dissipative_force: Vec3,
}

/// A law for the tangential direction, with the history it keeps per contact.
pub trait TangentialLaw: Send + Sync {
    /// What is remembered between steps; `()` for [`NoTangential`]. Serde, for checkpoints.
    type History: Copy + Default + Send + Sync + std::fmt::Debug + serde::Serialize + serde::de::DeserializeOwned;
    /// `false`: the engine need store nothing per contact.
    const KEEPS_HISTORY: bool;

    /// Whether the law has friction (so its force may be dissipative without a dashpot).
    fn has_friction(&self) -> bool;

    /// Tangential force for this step; the elastic normal response sets the Coulomb cap.
    fn evaluate<D: DampingLaw>(
        &self,
        geometry: &ContactGeometry,
        normal: &NormalResponse,
        damping: &D,
        history: &mut Self::History,
    ) -> TangentialResponse;
}

/// No tangential force and no history: what a frictionless material gets. Costs nothing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoTangential;

impl TangentialLaw for NoTangential {
    type History = ();
    const KEEPS_HISTORY: bool = false;

    fn has_friction(&self) -> bool {
        false
    }

    #[inline]
    fn evaluate<D: DampingLaw>(
        &self,
        _: &ContactGeometry,
        _: &NormalResponse,
        _: &D,
        _: &mut (),
    ) -> TangentialResponse {
        TangentialResponse::default()
    }
}

/// A contact law made of a normal law, a damping law and a tangential law.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactModel<N, D, T = NoTangential> {
    /// Elastic normal law (`Hertz`, `Hooke`, …).
    pub normal: N,
    /// Dashpot law, applied normally and (through the tangential law) tangentially.
    pub damping: D,
    /// Tangential law (`NoTangential`, `Mindlin`, `ThorntonYin`).
    pub tangential: T,
}

impl<N: NormalLaw, D: DampingLaw, T: TangentialLaw> ContactLaw for ContactModel<N, D, T> {
    type History = T::History;
    const KEEPS_HISTORY: bool = T::KEEPS_HISTORY;

    #[inline]
    fn evaluate(&self, geometry: &ContactGeometry, history: &mut Self::History) -> ContactResponse {
        if geometry.overlap <= 0.0 {
            *history = T::History::default();
            return ContactResponse::default();
        }
        let normal = self.normal.evaluate(geometry.overlap, geometry.effective_radius);
        let normal_velocity = geometry.normal_velocity();
        let normal_damping = self.damping.coefficient(geometry.effective_mass, normal.stiffness);
        let normal_damper = -normal_damping * normal_velocity;
        let tangential = self.tangential.evaluate(geometry, &normal, &self.damping, history);
        ContactResponse {
            force: geometry.normal * (normal.force + normal_damper) + tangential.force,
            couple: Vec3::zeros(),
            elastic_energy: normal.elastic_energy + tangential.elastic_energy,
            dissipation_power: normal_damping * normal_velocity * normal_velocity + tangential.dissipation_power,
            dissipative_force: geometry.normal * normal_damper + tangential.dissipative_force,
        }
    }

    fn has_dissipative_forces(&self) -> bool {
        self.damping.damps() || self.tangential.has_friction()
    }

    fn normal_stiffness(&self, overlap: f64, effective_radius: f64) -> f64 {
        self.normal.evaluate(overlap, effective_radius).stiffness
    }
}
