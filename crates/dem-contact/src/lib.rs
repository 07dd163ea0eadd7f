//! Contact laws between spheres of different bodies: Hertz–Mindlin(–Deresiewicz) with the paper's damping.
//!
//! Designed after LAMMPS's granular sub-models. The engine computes a [`ContactGeometry`] once per touching
//! pair (overlap `delta`, unit normal `n` from `j` to `i`, branch vectors, `R*`, the *bodies'* reduced mass
//! `m*`, relative velocities at the contact point, `dt`) and calls a [`ContactLaw`], which returns a
//! [`ContactResponse`]: the force on `i` at the contact point, a couple, the stored elastic energy and the
//! dissipated power, for the engine's energy ledger.
//!
//! A [`ContactModel`] composes a [`NormalLaw`] ([`Hertz`], [`Hooke`]), a [`DampingLaw`] ([`ViscousDamping`],
//! [`RestitutionDamping`]) and a [`TangentialLaw`] ([`NoTangential`], [`Mindlin`], [`ThorntonYin`]). The
//! composition is generic and monomorphised: no dynamic dispatch per pair. [`NoTangential`] keeps no history
//! (`History = ()`), and is what a frictionless material gets ([`frictionless_hertz`]).
//!
//! # Damping stiffness
//!
//! The dashpots are the paper's Eqs. 7–8, `F_d = -beta_c sqrt(2 m_p K) v` with `2 m_p -> 4 m*`, and `K` the
//! **tangent** stiffness of the spring beside each dashpot: `K_n = dF_n/d delta = 2 E* a` (not the secant
//! `4/3 E* a`) normally, `K_t = 8 G* a` tangentially, with `a = sqrt(R* delta)`. With the tangent
//! stiffness the restitution of a Hertz impact does not depend on the impact speed; `beta_c = 0.01490`
//! gives 0.95 for two spheres.
//!
//! # Extending
//!
//! A new law implements [`NormalLaw`], [`DampingLaw`] or [`TangentialLaw`] and is composed in a
//! [`ContactModel`], or implements [`ContactLaw`] directly; [`collide_two_spheres`] runs any of them on
//! one impact and [`calibrate_damping`] fits its damping to a restitution (see `examples/custom_law.rs`).

mod contact_frame;
mod coulomb;

pub mod calibration;
pub mod collision;
pub mod geometry;
pub mod hertz;
pub mod hooke;
pub mod law;
pub mod mindlin;
pub mod model;
pub mod rayleigh;
pub mod restitution_damping;
pub mod thornton_yin;
pub mod viscous_damping;

pub use calibration::{Calibration, CalibrationError, calibrate_damping};
pub use collision::{CollisionError, CollisionOutcome, TwoSphereCollision, collide_two_spheres};
pub use geometry::ContactGeometry;
pub use hertz::{Hertz, hertz_contact_time, hertz_peak_overlap};
pub use hooke::{Hooke, linear_restitution};
pub use law::{ContactLaw, ContactResponse};
pub use mindlin::{Mindlin, MindlinHistory};
pub use model::{ContactModel, DampingLaw, NoTangential, NormalLaw, NormalResponse, TangentialLaw, TangentialResponse};
pub use rayleigh::rayleigh_time_step;
pub use restitution_damping::{RestitutionDamping, RestitutionSpring};
pub use thornton_yin::{TangentialRegime, ThorntonYin, ThorntonYinHistory};
pub use viscous_damping::ViscousDamping;

use dem_core::ContactMaterial;

/// Hertz normal law, the paper's damping, no tangential force: the paper's frictionless contacts.
pub type FrictionlessHertz = ContactModel<Hertz, ViscousDamping, NoTangential>;
/// Hertz normal law, the paper's damping, Mindlin tangential law with Coulomb friction.
pub type HertzMindlin = ContactModel<Hertz, ViscousDamping, Mindlin>;
/// Hertz normal law, the paper's damping, Thornton–Yin (Mindlin–Deresiewicz) tangential law.
pub type HertzThorntonYin = ContactModel<Hertz, ViscousDamping, ThorntonYin>;

/// The frictionless Hertz law for two surfaces of `material`, with its damping ratio `beta_c`.
/// `material.friction` is ignored: use [`hertz_mindlin`] when it is not zero.
pub fn frictionless_hertz(material: &ContactMaterial) -> FrictionlessHertz {
    ContactModel {
        normal: Hertz::between(material, material),
        damping: ViscousDamping { damping_ratio: material.damping_ratio },
        tangential: NoTangential,
    }
}

/// The Hertz–Mindlin law for two surfaces of `material`, with its friction `mu` and damping ratio `beta_c`.
pub fn hertz_mindlin(material: &ContactMaterial) -> HertzMindlin {
    ContactModel {
        normal: Hertz::between(material, material),
        damping: ViscousDamping { damping_ratio: material.damping_ratio },
        tangential: Mindlin::between(material, material, material.friction),
    }
}

/// The Hertz–Thornton–Yin law for two surfaces of `material`, with its friction and damping ratio.
pub fn hertz_thornton_yin(material: &ContactMaterial) -> HertzThorntonYin {
    ContactModel {
        normal: Hertz::between(material, material),
        damping: ViscousDamping { damping_ratio: material.damping_ratio },
        tangential: ThorntonYin {
            effective_shear_modulus: material.effective_shear_modulus(material),
            friction: material.friction,
        },
    }
}
