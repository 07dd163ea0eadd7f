//! The time-step advisor: the stable limit of the explicit scheme for what a scene actually contains, the
//! recommended step, and which element sets it (physics.md §4).
//!
//! Each element is an oscillator of highest angular frequency `omega` and damping ratio `zeta` whose
//! damping is evaluated from the lagged (half-step) velocity. Velocity Verlet is then stable for
//! `omega dt < 2 (sqrt(1 + zeta^2) - zeta)` (`omega dt < 2` undamped).
//!
//! - Bonds, per mode, in a chain of spheres of mass `m` and inertia `J` (the smaller of the two ends):
//!   axial `omega^2 = 4 K_n / m` (the zone-boundary mode of a chain; `zeta = c_n / sqrt(K_n m)`, which is
//!   `sqrt(2) beta_b` for equal spheres); twisting `omega^2 = 4 K_tor / J`; shear and bending are coupled
//!   through the lever arm `r = l_b / 2`, and their highest frequency is bounded (Gershgorin, on the
//!   mass-normalised stiffness rows) by `4 K_t / m + 4 K_t r / sqrt(m J)` and
//!   `(2 K_t r^2 + 2 K_ben + 2 |K_t r^2 - K_ben|) / J + 4 K_t r / sqrt(m J)`. A mode's damping ratio is at
//!   most `(c/K)_max omega / 2` over the springs it works; for the shear–bending modes `omega` is far
//!   above `sqrt(4 K_t / m)`, so their `zeta` is about twice the axial one (taking `sqrt(2) beta_b` there
//!   let a run at 0.95 of the limit blow up at `beta_b = 0.676`).
//! - Contacts: the Hertz tangent stiffness at the peak overlap of an impact at the expected speed,
//!   `K = 2 E* sqrt(R* delta_max)`, acting on the pair mass at the contact; the contact time `t_c` at that
//!   speed must also be resolved (the recommended step is at most `t_c / 50`).
//! - Rigid clumps add no limit of their own: a scene of rigid rods is limited by contacts alone.

use dem_bond::BondProperties;
use dem_core::{Bodies, BodyKind, ContactMaterial, Spheres};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Steps per contact duration that the recommended step resolves (accurate restitution needs ≥ 30).
pub const STEPS_PER_CONTACT: f64 = 50.0;

/// What sets a stability limit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum LimitSource {
    /// Stretching of bond `bond`.
    BondAxial { bond: usize },
    /// Shear (with the rotation it couples to) of bond `bond`.
    BondShear { bond: usize },
    /// Bending (with the shear it couples to) of bond `bond`.
    BondBending { bond: usize },
    /// Twisting of bond `bond`.
    BondTwisting { bond: usize },
    /// Hertz contact stiffness at the peak overlap of an impact at `impact_speed`.
    Contact { impact_speed: f64 },
}

impl std::fmt::Display for LimitSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LimitSource::BondAxial { bond } => write!(f, "the stretching of bond {bond}"),
            LimitSource::BondShear { bond } => write!(f, "the shear of bond {bond}"),
            LimitSource::BondBending { bond } => write!(f, "the bending of bond {bond}"),
            LimitSource::BondTwisting { bond } => write!(f, "the twisting of bond {bond}"),
            LimitSource::Contact { impact_speed } => {
                write!(f, "the Hertz contact stiffness at an impact speed of {impact_speed} m/s")
            }
        }
    }
}

/// One stability limit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StabilityLimit {
    /// Largest stable step, s.
    pub limit: f64,
    /// What sets it.
    pub source: LimitSource,
}

/// The advisor's answer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeStepAdvice {
    /// The smallest stability limit.
    pub stable: StabilityLimit,
    /// Hertz contact duration at the expected impact speed, s (`None` without contacts).
    pub contact_time: Option<f64>,
    /// Half the stable limit, capped at `t_c / STEPS_PER_CONTACT`, s.
    pub recommended: f64,
}

/// How a scene asks for its time step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub enum TimeStep {
    /// The advisor's recommendation.
    #[default]
    Auto,
    /// This fraction of the stable limit (in `(0, 1)`).
    Fraction(f64),
    /// This step, s (refused above the stable limit unless unstable steps are allowed).
    Fixed(f64),
}

/// A time step that cannot be used.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum TimeStepError {
    /// Above the stable limit.
    #[error(
        "time step {requested:e} s is above the stable limit {limit:e} s set by {set_by}; use `Auto`, a \
         `Fraction` below 1 or a value below the limit"
    )]
    AboveStableLimit {
        /// The step asked for, s.
        requested: f64,
        /// The stable limit, s.
        limit: f64,
        /// What sets the limit.
        set_by: LimitSource,
    },
    /// Not a positive finite number, or a fraction outside (0, 1).
    #[error("time step {what} is {value}, but it must be {allowed}")]
    Invalid {
        /// `Fixed` or `Fraction`.
        what: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        allowed: &'static str,
    },
}

impl TimeStep {
    /// The step to use. `allow_unstable` lets a stability study run above the limit on purpose.
    pub fn resolve(&self, advice: &TimeStepAdvice, allow_unstable: bool) -> Result<f64, TimeStepError> {
        let limit = advice.stable.limit;
        let dt = match *self {
            TimeStep::Auto => advice.recommended,
            TimeStep::Fraction(f) => {
                let ok = f.is_finite() && f > 0.0 && (f < 1.0 || allow_unstable);
                if !ok {
                    return Err(TimeStepError::Invalid { what: "Fraction", value: f, allowed: "in (0, 1)" });
                }
                f * limit
            }
            TimeStep::Fixed(dt) => {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(TimeStepError::Invalid { what: "Fixed", value: dt, allowed: "a finite number > 0" });
                }
                dt
            }
        };
        if dt > limit && !allow_unstable {
            return Err(TimeStepError::AboveStableLimit { requested: dt, limit, set_by: advice.stable.source });
        }
        Ok(dt)
    }
}

/// Largest stable step of an oscillator with `omega^2` and damping ratio `zeta`, damping lagged.
pub fn oscillator_limit(omega_squared: f64, zeta: f64) -> f64 {
    2.0 * ((1.0 + zeta * zeta).sqrt() - zeta) / omega_squared.sqrt()
}

/// Largest stable step of a mode of `omega^2` whose dampers have damping times `c/K` of at most
/// `damping_time`: the mode's damping ratio is `zeta = (phi^T C phi) omega / (2 phi^T K phi)`, at most
/// `damping_time omega / 2`, and the limit falls as `omega` and `zeta` grow, so bounds on both bound it.
fn mode_limit(omega_squared: f64, damping_time: f64) -> f64 {
    oscillator_limit(omega_squared, 0.5 * damping_time * omega_squared.sqrt())
}

/// The stability limits of one bond's four modes, for end masses `m` and inertias `J` (the smaller ones).
///
/// Each mode's damping ratio is bounded by `zeta <= (c/K)_max omega / 2` over the springs the mode works
/// ([`mode_limit`]): for the axial and twisting modes this is `c / sqrt(K m)` (`sqrt(2) beta_b` for equal
/// spheres); the shear–rotation modes work the soft shear spring through the lever arm at a frequency far
/// above `sqrt(4 K_t / m)`, so their damping ratio is larger (about `2.9 beta_b` for the paper's bonds) and
/// their limit shorter than `sqrt(2) beta_b` would give.
pub fn bond_limits(properties: &BondProperties, bond: usize, mass: f64, inertia: f64) -> [StabilityLimit; 4] {
    let p = properties;
    let lever = 0.5 * p.rest_length;
    let coupling = 4.0 * p.shear_stiffness * lever / (mass * inertia).sqrt();
    let shear_rotation = p.shear_stiffness * lever * lever;
    // The shear and bending modes are coupled: both see the slower of the two dampers.
    let bending_shear_damping_time = (p.shear_damping / p.shear_stiffness).max(p.bending_damping / p.bending_stiffness);
    [
        StabilityLimit {
            limit: mode_limit(4.0 * p.normal_stiffness / mass, p.normal_damping / p.normal_stiffness),
            source: LimitSource::BondAxial { bond },
        },
        StabilityLimit {
            limit: mode_limit(4.0 * p.shear_stiffness / mass + coupling, bending_shear_damping_time),
            source: LimitSource::BondShear { bond },
        },
        StabilityLimit {
            limit: mode_limit(
                (2.0 * shear_rotation + 2.0 * p.bending_stiffness + 2.0 * (shear_rotation - p.bending_stiffness).abs())
                    / inertia
                    + coupling,
                bending_shear_damping_time,
            ),
            source: LimitSource::BondBending { bond },
        },
        StabilityLimit {
            limit: mode_limit(4.0 * p.twist_stiffness / inertia, p.twist_damping / p.twist_stiffness),
            source: LimitSource::BondTwisting { bond },
        },
    ]
}

/// Everything the advisor needs to know about a scene.
pub struct TimeStepInputs<'a> {
    /// The spheres (masses, inertias, radii).
    pub spheres: &'a Spheres,
    /// The bodies (which are rigid).
    pub bodies: &'a Bodies,
    /// Each bond's sphere pair.
    pub bond_pairs: &'a [(u32, u32)],
    /// Each bond's constants, in the order of `bond_pairs`.
    pub bond_properties: &'a [BondProperties],
    /// The contact material, if spheres can touch.
    pub contact: Option<&'a ContactMaterial>,
    /// The highest impact speed expected, m/s.
    pub impact_speed: f64,
}

/// The stable limit, the recommended step and what sets them.
pub fn advise_time_step(inputs: &TimeStepInputs<'_>) -> TimeStepAdvice {
    let s = inputs.spheres;
    let mut limits: Vec<StabilityLimit> = Vec::new();
    for (bond, ((i, j), properties)) in inputs.bond_pairs.iter().zip(inputs.bond_properties).enumerate() {
        let (i, j) = (*i as usize, *j as usize);
        limits.extend(bond_limits(properties, bond, s.mass[i].min(s.mass[j]), s.inertia[i].min(s.inertia[j])));
    }
    let mut contact_time = None;
    if let Some(material) = inputs.contact
        && !s.is_empty()
    {
        let speed = inputs.impact_speed.max(f64::MIN_POSITIVE);
        let radius = s.radius.iter().copied().fold(f64::INFINITY, f64::min);
        let effective_radius = 0.5 * radius;
        let effective_modulus = material.effective_modulus(material);
        // The lightest thing that can be hit: a flexible sphere, or the surface of a rigid body (whose
        // rotation makes it lighter than its mass, 1/m = 1/M + l^2/I_min).
        let mut struck_mass = f64::INFINITY;
        let mut body_mass = f64::INFINITY;
        for body in &inputs.bodies.list {
            let mass = body.mass(s);
            body_mass = body_mass.min(mass);
            let surface_mass = if body.kind == BodyKind::Rigid && body.count > 1 {
                let plain = |a: &dem_core::Vec3, b: &dem_core::Vec3| a - b;
                let centre = body.centre_of_mass(s, plain);
                let reach = body.spheres().map(|k| (s.position[k] - centre).norm() + s.radius[k]).fold(0.0, f64::max);
                let least_inertia = body.inertia_tensor(s, plain).symmetric_eigenvalues().min();
                1.0 / (1.0 / mass + reach * reach / least_inertia)
            } else {
                body.spheres().map(|k| s.mass[k]).fold(f64::INFINITY, f64::min)
            };
            struck_mass = struck_mass.min(surface_mass);
        }
        let pair_mass = 0.5 * struck_mass;
        let pair_body_mass = 0.5 * body_mass;
        let peak_overlap = dem_contact::hertz_peak_overlap(pair_body_mass, effective_radius, effective_modulus, speed);
        let stiffness = 2.0 * effective_modulus * (effective_radius * peak_overlap).sqrt();
        // Damping beta sqrt(4 m*_body K) on the pair mass m*: zeta = beta sqrt(m*_body / m*).
        let zeta = material.damping_ratio * (pair_body_mass / pair_mass).sqrt();
        limits.push(StabilityLimit {
            limit: oscillator_limit(stiffness / pair_mass, zeta),
            source: LimitSource::Contact { impact_speed: inputs.impact_speed },
        });
        contact_time =
            Some(dem_contact::hertz_contact_time(pair_body_mass, effective_radius, effective_modulus, speed));
    }
    let stable = limits
        .into_iter()
        .min_by(|a, b| a.limit.total_cmp(&b.limit))
        .unwrap_or(StabilityLimit { limit: f64::INFINITY, source: LimitSource::Contact { impact_speed: 0.0 } });
    let recommended = (0.5 * stable.limit).min(contact_time.map_or(f64::INFINITY, |t| t / STEPS_PER_CONTACT));
    TimeStepAdvice { stable, contact_time, recommended }
}
