//! Mindlin no-slip tangential contact with a Coulomb cap: `F_t = -K_t xi`, `K_t = 8 G* a`, `|F_t| <= mu F_ne`.
//!
//! The spring displacement `xi` integrates the tangential relative velocity at the contact point,
//! `xi += v_t dt`, after being turned with the contact frame (tumbling and spin about `n`). Each step:
//! 1. unloading (`a < a_prev`): `xi *= a / a_prev`, so that unloading releases no spurious energy; the
//!    stored energy lost, `(K_t,prev |xi_prev|^2 - K_t |xi|^2)/2`, is reported as dissipated (and the energy
//!    loading gains, the same difference, negative: see below);
//! 2. sliding (`K_t |xi| > mu F_ne`): `xi` is shortened to the cap, the whole tangential force is friction
//!    (returned as [`crate::ContactResponse::dissipative_force`], so that the engine books its work over
//!    the kicks that apply it), and the loss is its work against the motion, `-F_t . v_t dt`, less the
//!    change of the stored energy: in steady sliding the friction force times the slip (booking the trial
//!    spring's energy above the cap instead overcounts by `K_t |v_t|^2 dt^2 / 2` per step, several times the
//!    friction's work at the usual steps); the dashpot is idle while sliding;
//! 3. sticking: the dashpot `-eta_t v_t` (`eta_t` from the damping law with `K_t`) adds to the spring, as
//!    much of it as the cap allows.
//!
//! Stored energy `K_t |xi|^2 / 2`. Known limitation of the incremental law: when the normal load grows at
//! fixed `xi`, `K_t` grows and so does the stored energy, with no work done. That gain is booked, as a
//! negative dissipation, so that the energy books close; the reported dissipation of one step can then be
//! negative (the dashpot's power, `-F_d . v_t`, never is).

use crate::contact_frame::follow_contact_frame;
use crate::coulomb::damper_fraction_within_cap;
use crate::geometry::ContactGeometry;
use crate::model::{DampingLaw, NormalResponse, TangentialLaw, TangentialResponse};
use dem_core::{ContactMaterial, Vec3};
use serde::{Deserialize, Serialize};

/// Mindlin tangential law with Coulomb friction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Mindlin {
    /// Effective shear modulus `G*` of the pair, Pa.
    pub effective_shear_modulus: f64,
    /// Coulomb friction coefficient `mu`.
    pub friction: f64,
}

impl Mindlin {
    /// Mindlin law between materials `a` and `b` (`1/G* = (2-nu_a)/G_a + (2-nu_b)/G_b`) with friction `mu`.
    pub fn between(a: &ContactMaterial, b: &ContactMaterial, friction: f64) -> Self {
        Self { effective_shear_modulus: a.effective_shear_modulus(b), friction }
    }
}

/// What a Mindlin contact remembers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MindlinHistory {
    /// Elastic tangential displacement `xi`, tangent to `normal`, m.
    pub displacement: Vec3,
    /// The contact normal when `displacement` was stored (zero on a new contact).
    pub normal: Vec3,
    /// The contact radius `a` when `displacement` was stored, m.
    pub contact_radius: f64,
}

impl TangentialLaw for Mindlin {
    type History = MindlinHistory;
    const KEEPS_HISTORY: bool = true;

    fn has_friction(&self) -> bool {
        self.friction > 0.0
    }

    fn evaluate<D: DampingLaw>(
        &self,
        geometry: &ContactGeometry,
        normal: &NormalResponse,
        damping: &D,
        history: &mut MindlinHistory,
    ) -> TangentialResponse {
        let contact_radius = (geometry.effective_radius * geometry.overlap).sqrt();
        let stiffness = 8.0 * self.effective_shear_modulus * contact_radius;
        let dt = geometry.time_step;
        let mut displacement = follow_contact_frame(history.displacement, history.normal, geometry);
        // What the spring stored at the last step, 4 G* a_prev |xi|^2. Unloading shrinks `xi` and the energy
        // lost is dissipated; loading stiffens the spring at a fixed `xi`, and the energy it gains (with no
        // work done: the incremental law's known defect) is booked as a negative dissipation, so that the
        // books close.
        let previous_energy = 4.0 * self.effective_shear_modulus * history.contact_radius * displacement.norm_squared();
        if contact_radius < history.contact_radius {
            displacement *= contact_radius / history.contact_radius;
        }
        let start_energy = 0.5 * stiffness * displacement.norm_squared();
        let mut dissipated_energy = previous_energy - start_energy;
        let tangential_velocity = geometry.tangential_velocity();
        displacement += tangential_velocity * dt;

        let cap = self.friction * normal.force.max(0.0);
        let spring = -stiffness * displacement;
        let spring_magnitude = spring.norm();
        let force = if spring_magnitude > cap {
            // Sliding: the spring is shortened to the cap, the dashpot idle.
            displacement *= cap / spring_magnitude;
            -stiffness * displacement
        } else {
            let eta = damping.coefficient(geometry.effective_mass, stiffness);
            let damper = -eta * tangential_velocity;
            spring + damper_fraction_within_cap(spring, damper, cap) * damper
        };
        // The force is the spring's history, not a potential's gradient: all of it is booked as dissipative,
        // its loss its work against the motion less what the spring stores more.
        let end_energy = 0.5 * stiffness * displacement.norm_squared();
        dissipated_energy += -force.dot(&tangential_velocity) * dt - (end_energy - start_energy);
        *history = MindlinHistory { displacement, normal: geometry.normal, contact_radius };
        TangentialResponse {
            force,
            elastic_energy: end_energy,
            dissipation_power: dissipated_energy / dt,
            dissipative_force: force,
        }
    }
}
