//! The time-step advisor: the stable limit of the explicit scheme for what a scene actually contains, the
//! recommended step, and which element sets it (docs/physics.md §4).
//!
//! Velocity Verlet with damping taken from the lagged (half-step) velocity is stable exactly while
//! `dt^2 K + 2 dt C < 4 M` (see `dem_bond::time_step`); for one oscillator of `omega` and damping ratio
//! `zeta` this is `omega dt < 2 (sqrt(1 + zeta^2) - zeta)` (`omega dt < 2` undamped).
//!
//! - Bonds: the axial, shear–bending and twisting branches of a chain of spheres like the lighter end of
//!   each bond, from [`dem_bond::mode_limits`] (the one formula; it solves the damped shear–bending branch
//!   exactly, and a free 10-sphere rod is measured stable up to 1.000–1.013 times its limit for
//!   `beta_b` in [0, 1], `dem stability`).
//! - Contacts: the Hertz tangent stiffness at the peak overlap of an impact at the expected speed,
//!   `K = 2 E* sqrt(R* delta_max)`, on the pair mobility `2 w` of two of the most mobile points a contact
//!   can hit ([`contact_mobility`]): `w = 1/m` on a flexible sphere; on sphere `k` of a rigid body of mass
//!   `M` and inertia tensor `I`, the normal force acts through the sphere's centre `r_k` (from the centre
//!   of mass), so `w = 1/M + lambda_max(S_k^T I^-1 S_k)`, `S_k = skew(r_k)`, the largest over the body's
//!   spheres (a 6-sphere rod's end: `0.512/m_s`, heavier than a free sphere; the clump test measures it).
//!   The contact time `t_c` at that speed must also be resolved (the recommended step is at most
//!   `t_c / 50`).
//! - Friction: a sticking Mindlin contact is a second spring, `K_t = 8 G* a` (`0.82 K` at `nu = 0.3`), at
//!   the contact point, where a sphere's own rotation makes it lighter: `w_t = 1/m + R^2/J = 3.5/m` for a
//!   free sphere, so `omega_t = 1.70 omega_n` for two free spheres. Measured (the `friction_*` test of
//!   `tests/clump.rs`): a sphere rolling between two held spheres follows the tangential spring's limit,
//!   not the normal one, and runs between the two blow up. So with `mu > 0` the advisor adds
//!   `K_t` on `2 w_t` (`w_t` of a rigid body from `1/M + (p x t)^T I^-1 (p x t)`, `p = r_k + R n`, largest
//!   over `n` and `t`). Without friction there is no tangential spring and no such limit.
//! - Rigid clumps add no limit of their own: a scene of rigid rods is limited by contacts alone.

use crate::clump::is_clump;
use dem_bond::{BondMode, BondProperties};
use dem_core::{Bodies, Body, ContactMaterial, Mat3, Spheres, Vec3};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::f64::consts::PI;
use thiserror::Error;

/// Steps per contact duration that the recommended step resolves (accurate restitution needs ≥ 30).
pub const STEPS_PER_CONTACT: f64 = 50.0;

/// What sets a stability limit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum LimitSource {
    /// Stretching of bond `bond`.
    BondAxial { bond: usize },
    /// Bending, and the shear and sphere rotation it couples to, of bond `bond`.
    BondBending { bond: usize },
    /// Twisting of bond `bond`.
    BondTwisting { bond: usize },
    /// Normal contact stiffness (Hertz, or the scene's law) at the peak overlap of an impact at `impact_speed`.
    Contact { impact_speed: f64 },
    /// Mindlin tangential (sticking friction) stiffness at the peak overlap of an impact at `impact_speed`.
    ContactTangential { impact_speed: f64 },
    /// Normal stiffness of wall `wall`'s law at the peak overlap of an impact at `impact_speed`.
    Wall { wall: usize, impact_speed: f64 },
    /// Tangential (sticking friction) stiffness of wall `wall`'s law at that overlap.
    WallTangential { wall: usize, impact_speed: f64 },
}

impl std::fmt::Display for LimitSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            LimitSource::BondAxial { bond } => write!(f, "the stretching of bond {bond}"),
            LimitSource::BondBending { bond } => write!(f, "the bending of bond {bond}"),
            LimitSource::BondTwisting { bond } => write!(f, "the twisting of bond {bond}"),
            LimitSource::Contact { impact_speed } => {
                write!(f, "the normal contact stiffness at an impact speed of {impact_speed:.4} m/s")
            }
            LimitSource::ContactTangential { impact_speed } => {
                write!(f, "the sticking-friction contact stiffness at an impact speed of {impact_speed:.4} m/s")
            }
            LimitSource::Wall { wall, impact_speed } => {
                write!(f, "the contact stiffness of wall {wall} at an impact speed of {impact_speed:.4} m/s")
            }
            LimitSource::WallTangential { wall, impact_speed } => {
                write!(f, "the sticking-friction stiffness of wall {wall} at an impact speed of {impact_speed:.4} m/s")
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
    /// The stable limit itself is not a positive number (stiffness or damping beyond what can be integrated).
    #[error("the stable limit is {limit:e} s (set by {set_by}): no time step can integrate this scene")]
    NoStableStep {
        /// The limit, s.
        limit: f64,
        /// What sets it.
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
        if !(limit.is_finite() && limit > 0.0) {
            return Err(TimeStepError::NoStableStep { limit, set_by: advice.stable.source });
        }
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

/// Largest stable step of an oscillator with `omega^2` and damping ratio `zeta`, damping lagged:
/// `2 (sqrt(1 + zeta^2) - zeta) / omega`, evaluated above `zeta = 1` as `2 / (omega (sqrt(1 + zeta^2) +
/// zeta))` (no cancellation to 0 for a huge damping).
pub fn oscillator_limit(omega_squared: f64, zeta: f64) -> f64 {
    if zeta <= 1.0 {
        2.0 * ((1.0 + zeta * zeta).sqrt() - zeta) / omega_squared.sqrt()
    } else {
        2.0 / (omega_squared.sqrt() * ((1.0 + zeta * zeta).sqrt() + zeta))
    }
}

/// The stability limits of one bond's modes, for end masses `m` and inertias `J` (the smaller ones): the
/// branches of [`dem_bond::mode_limits`] (axial, shear–bending, twisting), the one formula for bonds.
pub fn bond_limits(properties: &BondProperties, bond: usize, mass: f64, inertia: f64) -> [StabilityLimit; 3] {
    dem_bond::mode_limits(properties, mass, inertia).map(|(limit, mode)| StabilityLimit {
        limit,
        source: match mode {
            BondMode::Axial => LimitSource::BondAxial { bond },
            BondMode::Bending => LimitSource::BondBending { bond },
            BondMode::Twisting => LimitSource::BondTwisting { bond },
        },
    })
}

/// `source` with its bond index replaced by `bond`.
fn renumbered(source: LimitSource, bond: usize) -> LimitSource {
    match source {
        LimitSource::BondAxial { .. } => LimitSource::BondAxial { bond },
        LimitSource::BondBending { .. } => LimitSource::BondBending { bond },
        LimitSource::BondTwisting { .. } => LimitSource::BondTwisting { bond },
        other => other,
    }
}

/// Everything the advisor needs to know about a scene.
#[derive(Clone, Copy)]
pub struct TimeStepInputs<'a> {
    /// The spheres (masses, inertias, radii).
    pub spheres: &'a Spheres,
    /// The bodies (which are rigid).
    pub bodies: &'a Bodies,
    /// Each bond's sphere pair.
    pub bond_pairs: &'a [(u32, u32)],
    /// Each bond's constants, in the order of `bond_pairs`.
    pub bond_properties: &'a [BondProperties],
    /// The contact material, if spheres can touch: [`advise_time_step`] takes Hertz with the paper's
    /// damping from it; [`crate::advise_time_step_for_law`] ignores it and asks the chosen law instead.
    pub contact: Option<&'a ContactMaterial>,
    /// The highest impact speed expected, m/s.
    pub impact_speed: f64,
    /// The space's minimum-image displacement `a - b` (a rigid body may straddle a periodic boundary).
    pub displacement: &'a dyn Fn(&Vec3, &Vec3) -> Vec3,
}

/// How easily a contact force moves the point it acts on, `1/m_eff` (1/kg): the largest over a body's
/// spheres and over the directions of the force.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactMobility {
    /// For a normal force (through a sphere's centre).
    pub normal: f64,
    /// For a tangential force (at the contact point, a radius from the centre).
    pub tangential: f64,
}

/// The largest contact mobilities of `body`.
///
/// A flexible sphere (or a rigid body of one sphere) of mass `m`, inertia `J` and radius `R`: `1/m` for a
/// normal force, `1/m + R^2/J` (`3.5/m` for a solid sphere) for a tangential one. A rigid body of mass `M`
/// and inertia tensor `I` about its centre of mass, hit on sphere `k` at `r_k` from the centre along `n`:
/// `1/M + (r_k x n)^T I^-1 (r_k x n)`, largest over `n` at `1/M + lambda_max(S_k^T I^-1 S_k)`,
/// `S_k = skew(r_k)`; tangentially, force `t` at `p = r_k + R n` (`t . n = 0`):
/// `1/M + (p x t)^T I^-1 (p x t)`, the largest over `t` for each `n` in closed form, over `n` searched
/// (a 24 x 48 grid of directions, then a pattern search that halves its step 30 times).
pub fn contact_mobility(
    body: &Body,
    spheres: &Spheres,
    displacement: &dyn Fn(&Vec3, &Vec3) -> Vec3,
) -> ContactMobility {
    let s = spheres;
    if !is_clump(body) {
        return body.spheres().fold(ContactMobility { normal: 0.0, tangential: 0.0 }, |most, k| ContactMobility {
            normal: most.normal.max(1.0 / s.mass[k]),
            tangential: most.tangential.max(1.0 / s.mass[k] + s.radius[k] * s.radius[k] / s.inertia[k]),
        });
    }
    let mass = body.mass(s);
    let centre = body.centre_of_mass(s, displacement);
    // A body of spheres has a positive-definite inertia tensor; one whose inverse cannot be formed (values
    // at the edge of f64: a sphere of 1e19 m) is taken as infinitely mobile, so its limit is 0 s and the
    // time step is refused with a message rather than a panic.
    let Some(inverse_inertia) = body.inertia_tensor(s, displacement).try_inverse() else {
        return ContactMobility { normal: f64::INFINITY, tangential: f64::INFINITY };
    };
    let mut most = ContactMobility { normal: 0.0, tangential: 0.0 };
    for k in body.spheres() {
        let branch_vector = displacement(&s.position[k], &centre);
        let skew = branch_vector.cross_matrix();
        let normal = 1.0 / mass + (skew.transpose() * inverse_inertia * skew).symmetric_eigenvalues().max();
        let tangential = 1.0 / mass + largest_tangential_rotation(&branch_vector, s.radius[k], &inverse_inertia);
        most.normal = most.normal.max(normal);
        most.tangential = most.tangential.max(tangential);
    }
    most
}

/// What fixes a rigid body's contact mobilities up to a rotation or reflection: its spheres' masses, radii
/// and inertias (to 2^-32 relative) and the Gram matrix `r_a . r_b` of their branch vectors from the centre
/// of mass (to 1e-9 of the largest `|r|^2 + R^2`).
fn shape_key(body: &Body, spheres: &Spheres, displacement: &dyn Fn(&Vec3, &Vec3) -> Vec3) -> Vec<i64> {
    let s = spheres;
    let centre = body.centre_of_mass(s, displacement);
    let branch: Vec<Vec3> = body.spheres().map(|k| displacement(&s.position[k], &centre)).collect();
    let size =
        body.spheres().zip(&branch).map(|(k, r)| r.norm_squared() + s.radius[k] * s.radius[k]).fold(0.0, f64::max);
    let coarse = |x: f64| (x.to_bits() >> 20) as i64;
    let mut key = vec![body.count as i64];
    for k in body.spheres() {
        key.extend([coarse(s.mass[k]), coarse(s.radius[k]), coarse(s.inertia[k])]);
    }
    for a in &branch {
        key.extend(branch.iter().map(|b| (a.dot(b) / (1e-9 * size)).round() as i64));
    }
    key
}

/// `max (p x t)^T I^-1 (p x t)` over unit normals `n` and unit `t` normal to `n`, `p = r + R n`.
fn largest_tangential_rotation(branch_vector: &Vec3, radius: f64, inverse_inertia: &Mat3) -> f64 {
    let at = |polar: f64, azimuth: f64| {
        let n = Vec3::new(polar.sin() * azimuth.cos(), polar.sin() * azimuth.sin(), polar.cos());
        let p = branch_vector + n * radius;
        let form = p.cross_matrix().transpose() * inverse_inertia * p.cross_matrix();
        // An orthonormal pair normal to n, and the largest eigenvalue of the form restricted to it.
        let e1 = if n.x.abs() < 0.9 { n.cross(&Vec3::x()) } else { n.cross(&Vec3::y()) }.normalize();
        let e2 = n.cross(&e1);
        let (a, b, c) = (e1.dot(&(form * e1)), e1.dot(&(form * e2)), e2.dot(&(form * e2)));
        0.5 * (a + c) + (0.25 * (a - c) * (a - c) + b * b).sqrt()
    };
    let (polar_steps, azimuth_steps) = (24, 48);
    let (mut best, mut polar, mut azimuth) = (f64::NEG_INFINITY, 0.0, 0.0);
    for i in 0..=polar_steps {
        for j in 0..azimuth_steps {
            let (u, v) = (PI * i as f64 / polar_steps as f64, 2.0 * PI * j as f64 / azimuth_steps as f64);
            let value = at(u, v);
            if value > best {
                (best, polar, azimuth) = (value, u, v);
            }
        }
    }
    let mut step = PI / polar_steps as f64;
    for _ in 0..30 {
        // A converged climb moves a few times per step size; rounding noise on a flat ridge (a shape at the
        // edge of f64's precision, found by fuzzing) could keep it creeping for minutes: at most 64 moves.
        let (mut moved, mut moves) = (true, 0);
        while moved && moves < 64 {
            moved = false;
            moves += 1;
            for (du, dv) in [(step, 0.0), (-step, 0.0), (0.0, step), (0.0, -step)] {
                let value = at(polar + du, azimuth + dv);
                if value > best {
                    (best, polar, azimuth, moved) = (value, polar + du, azimuth + dv, true);
                }
            }
        }
        step *= 0.5;
    }
    best
}

/// Distinct clump shapes whose mobilities are searched; the others get [`mobility_bound`].
const SEARCHED_SHAPES: usize = 16;

/// An upper bound of a clump's contact mobilities, without a search: `(p x t)^T I^-1 (p x t) <= |p|^2
/// lambda_max(I^-1)`, with `|p| <= |r| + R` tangentially and the branch vector `r` normally, so
/// `1/M + |r|^2 lambda_max` and `1/M + (|r| + R)^2 lambda_max` (a smaller, safe time step).
fn mobility_bound(body: &Body, s: &Spheres, displacement: &dyn Fn(&Vec3, &Vec3) -> Vec3) -> ContactMobility {
    let mass = body.mass(s);
    let centre = body.centre_of_mass(s, displacement);
    let Some(inverse_inertia) = body.inertia_tensor(s, displacement).try_inverse() else {
        return ContactMobility { normal: f64::INFINITY, tangential: f64::INFINITY };
    };
    let largest = inverse_inertia.symmetric_eigenvalues().max();
    body.spheres().fold(ContactMobility { normal: 0.0, tangential: 0.0 }, |most, k| {
        let r = displacement(&s.position[k], &centre).norm();
        ContactMobility {
            normal: most.normal.max(1.0 / mass + r * r * largest),
            tangential: most.tangential.max(1.0 / mass + (r + s.radius[k]).powi(2) * largest),
        }
    })
}

/// The largest contact mobilities over the bodies of a scene, and the lightest body's mass.
///
/// Clumps of one shape (the same spheres at the same distances from one another, in any orientation) have
/// the same mobilities, which cost a search over directions: computed once per shape, and a shared value
/// raised by 1e-8 relative, far more than the 1e-9 to which the shapes agree can move it.
pub(crate) fn most_mobile(
    s: &Spheres,
    bodies: &Bodies,
    displacement: &dyn Fn(&Vec3, &Vec3) -> Vec3,
) -> (ContactMobility, f64) {
    let mut mobility = ContactMobility { normal: 0.0, tangential: 0.0 };
    let mut body_mass = f64::INFINITY;
    let mut shapes: HashMap<Vec<i64>, ContactMobility> = HashMap::new();
    for body in &bodies.list {
        body_mass = body_mass.min(body.mass(s));
        let this = if is_clump(body) {
            let key = shape_key(body, s, displacement);
            match shapes.get(&key) {
                Some(shared) => ContactMobility {
                    normal: shared.normal * (1.0 + 1e-8),
                    tangential: shared.tangential * (1.0 + 1e-8),
                },
                // Past a few shapes (a mixture, or clumps whose shapes differ at the rounding of huge
                // coordinates) the search per shape would dominate start-up: the cheap upper bound instead.
                None if shapes.len() >= SEARCHED_SHAPES => mobility_bound(body, s, displacement),
                None => {
                    let own = contact_mobility(body, s, displacement);
                    shapes.insert(key, own);
                    own
                }
            }
        } else {
            contact_mobility(body, s, displacement)
        };
        mobility.normal = mobility.normal.max(this.normal);
        mobility.tangential = mobility.tangential.max(this.tangential);
    }
    (mobility, body_mass)
}

/// The stable limit, the recommended step and what sets them.
pub fn advise_time_step(inputs: &TimeStepInputs<'_>) -> TimeStepAdvice {
    let s = inputs.spheres;
    let mut limits: Vec<StabilityLimit> = Vec::new();
    // The bonds of a scene are mostly alike, but their rest lengths (measured when they were made) differ in
    // the last bits, and one bond's limits cost a search over the chain's waves. Bonds whose constants and
    // end spheres agree to 2^-32 share one computation; a shared limit is lowered by 1e-8 relative, far more
    // than 2^-32 can move it (the limits scale as sqrt(m/K)), so it stays a lower bound for every bond.
    let mut computed: HashMap<[u64; 11], [StabilityLimit; 3]> = HashMap::new();
    for (bond, ((i, j), properties)) in inputs.bond_pairs.iter().zip(inputs.bond_properties).enumerate() {
        let (i, j) = (*i as usize, *j as usize);
        let (mass, inertia) = (s.mass[i].min(s.mass[j]), s.inertia[i].min(s.inertia[j]));
        let p = properties;
        let coarse = |x: f64| x.to_bits() >> 20;
        let key = [
            p.rest_length,
            p.normal_stiffness,
            p.shear_stiffness,
            p.twist_stiffness,
            p.bending_stiffness,
            p.normal_damping,
            p.shear_damping,
            p.twist_damping,
            p.bending_damping,
            mass,
            inertia,
        ]
        .map(coarse);
        let these = match computed.get(&key) {
            Some(shared) => shared.map(|limit| StabilityLimit {
                limit: limit.limit * (1.0 - 1e-8),
                source: renumbered(limit.source, bond),
            }),
            None => {
                let own = bond_limits(properties, bond, mass, inertia);
                computed.insert(key, own);
                own
            }
        };
        limits.extend(these);
    }
    let mut contact_time = None;
    if let Some(material) = inputs.contact
        && !s.is_empty()
    {
        let speed = inputs.impact_speed.max(f64::MIN_POSITIVE);
        let radius = s.radius.iter().copied().fold(f64::INFINITY, f64::min);
        let effective_radius = 0.5 * radius;
        let effective_modulus = material.effective_modulus(material);
        // The most mobile point that can be hit, on either side of the contact (both sides alike).
        let (mobility, body_mass) = most_mobile(s, inputs.bodies, inputs.displacement);
        let pair_body_mass = 0.5 * body_mass;
        let peak_overlap = dem_contact::hertz_peak_overlap(pair_body_mass, effective_radius, effective_modulus, speed);
        let contact_radius = (effective_radius * peak_overlap).sqrt();
        let stiffness = 2.0 * effective_modulus * contact_radius;
        // The pair mobility of two such points is twice one's. Damping beta sqrt(4 m*_body K) on the
        // effective mass 1/(2 mobility): zeta = beta sqrt(m*_body 2 mobility).
        let pair_normal = 2.0 * mobility.normal;
        let zeta = material.damping_ratio * (pair_body_mass * pair_normal).sqrt();
        limits.push(StabilityLimit {
            limit: oscillator_limit(stiffness * pair_normal, zeta),
            source: LimitSource::Contact { impact_speed: inputs.impact_speed },
        });
        if material.friction > 0.0 {
            // Mindlin's sticking spring K_t = 8 G* a at the contact point (a = sqrt(R* delta_max)), damped
            // like the normal one.
            let tangential_stiffness = 8.0 * material.effective_shear_modulus(material) * contact_radius;
            let pair_tangential = 2.0 * mobility.tangential;
            let zeta = material.damping_ratio * (pair_body_mass * pair_tangential).sqrt();
            limits.push(StabilityLimit {
                limit: oscillator_limit(tangential_stiffness * pair_tangential, zeta),
                source: LimitSource::ContactTangential { impact_speed: inputs.impact_speed },
            });
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use dem_core::BodyKind;

    #[test]
    fn the_cheap_mobility_bound_is_above_the_searched_mobility() {
        // Rods of 2 to 6 spheres at several tilts: the bound used past SEARCHED_SHAPES shapes must never be
        // below the searched value (it would give a time step above the stable one).
        for n in 2..=6usize {
            for tilt in [0.0f64, 0.3, 1.1] {
                let mut spheres = Spheres::with_capacity(n);
                let mut bodies = Bodies::default();
                let body = bodies.push(n, BodyKind::Rigid);
                let axis = Vec3::new(tilt.cos(), tilt.sin(), 0.2).normalize();
                for k in 0..n {
                    spheres.push(axis * (k as f64 * 1e-3), 0.5e-3, 2500.0, body);
                }
                let displacement = |a: &Vec3, b: &Vec3| a - b;
                let body = &bodies.list[0];
                let searched = contact_mobility(body, &spheres, &displacement);
                let bound = mobility_bound(body, &spheres, &displacement);
                assert!(bound.normal >= searched.normal * (1.0 - 1e-12), "n {n}: {bound:?} < {searched:?}");
                assert!(bound.tangential >= searched.tangential * (1.0 - 1e-12), "n {n}: {bound:?} < {searched:?}");
            }
        }
    }
}
