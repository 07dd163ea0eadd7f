//! Thornton–Yin (1991) tangential contact: Mindlin–Deresiewicz loading, unloading and reloading.
//!
//! The no-slip stiffness `8 G* a` is softened by micro-slip in the annulus of the contact:
//! `K_t = 8 G* a theta`, with, for the tangential load `T` measured along the axis of first loading,
//! - loading:   `theta^3 = 1 - T / (mu F_ne)`,
//! - unloading from the turning point `T*`:   `theta^3 = 1 - (T* - T) / (2 mu F_ne)`,
//! - reloading from the turning point `T**`:  `theta^3 = 1 - (T - T**) / (2 mu F_ne)`,
//!
//! so that a constant-load curve is Mindlin's `T = mu F_ne [1 - (1 - 16 G* a u / (3 mu F_ne))^(3/2)]` and the
//! unloading and reloading curves follow Masing's rule. Reloading past `T*` continues as loading.
//! The load increment `K_t v_t dt` is applied as a vector; the 1-D theory decides `theta` along the axis.
//! Gross sliding caps `|T| <= mu F_ne` and restarts loading along the sliding direction.
//! Normal unloading (`a < a_prev`) scales the stored load and turning points by `(a/a_prev)^2`, as Mindlin's
//! `xi *= a/a_prev` does; the Thornton–Yin `mu dF_n` terms are not included.
//! Stored energy `E = |T|^2 / (2 K_0)`, `K_0 = 8 G* a` (the recoverable part at the no-slip stiffness). Below
//! the cap the spring is softer than `K_0` (micro-slip), so the whole tangential force is dissipative
//! ([`crate::ContactResponse::dissipative_force`]: the engine books its work over the kicks): a step's loss
//! is its work against the motion less what the spring stores more, `-F_t . v_t dt - (E - E_prev)`,
//! dashpot, micro-slip, gross sliding and the change of `E` with the contact radius included. It is positive
//! along a loading branch and can be negative along an unloading one (which returns more than `E` says it
//! holds); over a closed loop it is the Mindlin–Deresiewicz hysteresis.

use crate::contact_frame::follow_contact_frame;
use crate::coulomb::damper_fraction_within_cap;
use crate::geometry::ContactGeometry;
use crate::model::{DampingLaw, NormalResponse, TangentialLaw, TangentialResponse};
use dem_core::Vec3;
use serde::{Deserialize, Serialize};

/// Thornton–Yin tangential law with Coulomb friction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThorntonYin {
    /// Effective shear modulus `G*` of the pair, Pa.
    pub effective_shear_modulus: f64,
    /// Coulomb friction coefficient `mu`.
    pub friction: f64,
}

/// Where on the Mindlin–Deresiewicz curves a contact is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum TangentialRegime {
    /// Virgin loading (or reloading past the last turning point).
    #[default]
    Loading,
    /// Load decreasing from the turning point `T*`.
    Unloading,
    /// Load increasing again from the turning point `T**`.
    Reloading,
}

/// What a Thornton–Yin contact remembers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ThorntonYinHistory {
    /// Tangential spring load `T` (the force on `i` is `-T`), tangent to `normal`, N.
    pub load: Vec3,
    /// Unit axis of first loading, along which `T` and the turning points are measured (zero: not set).
    pub axis: Vec3,
    /// Current regime.
    pub regime: TangentialRegime,
    /// Turning point `T*` where unloading began, N.
    pub unloading_from: f64,
    /// Turning point `T**` where reloading began, N.
    pub reloading_from: f64,
    /// The contact normal when the history was stored (zero on a new contact).
    pub normal: Vec3,
    /// The contact radius `a` when the history was stored, m.
    pub contact_radius: f64,
}

impl TangentialLaw for ThorntonYin {
    type History = ThorntonYinHistory;
    const KEEPS_HISTORY: bool = true;

    fn has_friction(&self) -> bool {
        self.friction > 0.0
    }

    fn evaluate<D: DampingLaw>(
        &self,
        geometry: &ContactGeometry,
        normal: &NormalResponse,
        damping: &D,
        history: &mut ThorntonYinHistory,
    ) -> TangentialResponse {
        let contact_radius = (geometry.effective_radius * geometry.overlap).sqrt();
        let no_slip_stiffness = 8.0 * self.effective_shear_modulus * contact_radius;
        let dt = geometry.time_step;
        let mut state = *history;
        state.load = follow_contact_frame(history.load, history.normal, geometry);
        state.axis = follow_contact_frame(history.axis, history.normal, geometry);
        // What the contact stored at the last step, |T|^2 / (2 K_0,prev).
        let previous_energy = if history.contact_radius > 0.0 {
            history.load.norm_squared() / (16.0 * self.effective_shear_modulus * history.contact_radius)
        } else {
            0.0
        };
        if contact_radius < history.contact_radius {
            let scale = (contact_radius / history.contact_radius).powi(2);
            state.load *= scale;
            state.unloading_from *= scale;
            state.reloading_from *= scale;
        }

        let cap = self.friction * normal.force.max(0.0);
        let tangential_velocity = geometry.tangential_velocity();
        let increment = tangential_velocity * dt;
        if state.axis == Vec3::zeros() && increment != Vec3::zeros() {
            state.axis = increment.normalize();
        }
        let along_axis = increment.dot(&state.axis);
        let load_along_axis = state.load.dot(&state.axis);
        state.regime = match state.regime {
            TangentialRegime::Loading if along_axis < 0.0 => {
                state.unloading_from = load_along_axis;
                TangentialRegime::Unloading
            }
            TangentialRegime::Unloading if along_axis > 0.0 => {
                state.reloading_from = load_along_axis;
                TangentialRegime::Reloading
            }
            TangentialRegime::Reloading if along_axis < 0.0 => {
                state.unloading_from = load_along_axis;
                TangentialRegime::Unloading
            }
            TangentialRegime::Reloading if load_along_axis >= state.unloading_from => TangentialRegime::Loading,
            regime => regime,
        };
        let theta_cubed = if cap > 0.0 {
            match state.regime {
                TangentialRegime::Loading => 1.0 - load_along_axis / cap,
                TangentialRegime::Unloading => 1.0 - (state.unloading_from - load_along_axis) / (2.0 * cap),
                TangentialRegime::Reloading => 1.0 - (load_along_axis - state.reloading_from) / (2.0 * cap),
            }
        } else {
            0.0
        };
        let stiffness = no_slip_stiffness * theta_cubed.clamp(0.0, 1.0).cbrt();
        state.load += stiffness * increment;

        let load_magnitude = state.load.norm();
        let force = if load_magnitude > cap {
            state.load *= if load_magnitude > 0.0 { cap / load_magnitude } else { 0.0 };
            state.axis = if cap > 0.0 { state.load / cap } else { Vec3::zeros() };
            state.regime = TangentialRegime::Loading;
            -state.load
        } else {
            let eta = damping.coefficient(geometry.effective_mass, stiffness);
            let damper = -eta * tangential_velocity;
            let fraction = damper_fraction_within_cap(-state.load, damper, cap);
            fraction * damper - state.load
        };
        // The whole force is dissipative (micro-slip, sliding, dashpot): its loss is its work against the
        // motion less what the spring stores more.
        let end_energy = state.load.norm_squared() / (2.0 * no_slip_stiffness);
        let dissipated_energy = -force.dot(&tangential_velocity) * dt + previous_energy - end_energy;
        state.normal = geometry.normal;
        state.contact_radius = contact_radius;
        *history = state;
        TangentialResponse {
            force,
            elastic_energy: end_energy,
            dissipation_power: dissipated_energy / dt,
            dissipative_force: force,
        }
    }
}
