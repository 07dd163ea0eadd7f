//! Stability limits and contact duration of any contact law, asked of the law itself (docs/physics.md §4): what
//! the time-step advisor needs of a sphere pair or of a wall, whatever the law (Hertz, Hooke, a user's).
//!
//! For a contact of effective radius `R*` and effective (body) mass `m*` between points of mobility `w`
//! (`1/m_eff`, [`crate::timestep::contact_mobility`]; twice one point's for two alike points, one point's
//! against a wall) hit at the expected speed `v`:
//!
//! 1. the peak overlap of an undamped impact, from the law's own energy: `U(delta) = m* v^2 / 2` with `U`
//!    the elastic energy the law reports at rest (bisection; Hertz gives its closed form, Hooke
//!    `v sqrt(m*/k)`);
//! 2. the law's tangent normal stiffness there, [`ContactLaw::normal_stiffness`], and its normal dashpot,
//!    probed as the change of the normal force with the approach speed, `eta_n = dF_n/d(-v_n)`;
//! 3. its sticking tangential spring and dashpot, probed from one step of a slip `s` too small to reach the
//!    Coulomb cap, over steps `h` and `2h`: an incremental law returns `F_t = -(K_t h + eta_t) s`
//!    (Mindlin, Thornton–Yin), so the two give `K_t` and `eta_t`; a law without friction gives zero;
//! 4. `omega^2 = K w`, `zeta = eta w / (2 omega)`, and the lagged-damping limit of [`oscillator_limit`];
//! 5. the duration of the undamped impact, `t_c = 2 int_0^delta_max d delta / sqrt(v^2 - 2 U(delta)/m*)`:
//!    with `delta = delta_max (1 - u^2)` the integrand is smooth on `[0, 1]` and a midpoint rule of 1000
//!    points gives it to 1e-6 (Hooke's `pi sqrt(m*/k)`, Hertz's `2.943 delta_max / v`).
//!
//! [`advise_time_step_for_law`] is the advisor with the sphere–sphere contact limit taken this way from the
//! chosen law (a Hooke law gets a Hooke step); for the paper's Hertz law with viscous damping it gives the
//! material-based limits of [`crate::advise_time_step`].

use crate::timestep::{
    ContactMobility, LimitSource, StabilityLimit, TimeStepAdvice, TimeStepInputs, advise_time_step, most_mobile,
    oscillator_limit,
};
use dem_contact::{ContactGeometry, ContactLaw};
use dem_core::Vec3;

/// The limits one kind of contact (a sphere pair, or a sphere on a wall) sets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactLimits {
    /// From the normal spring and dashpot.
    pub normal: StabilityLimit,
    /// From the sticking tangential spring and dashpot (`None` for a law without friction).
    pub tangential: Option<StabilityLimit>,
    /// Duration of the undamped impact at the expected speed, s.
    pub contact_time: f64,
}

/// What the advisor learns of a contact law at one overlap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawProbe {
    /// Tangent normal stiffness `K_n`, N/m.
    pub normal_stiffness: f64,
    /// Normal dashpot `eta_n`, N s/m.
    pub normal_damping: f64,
    /// Sticking tangential stiffness `K_t`, N/m (0 without friction).
    pub tangential_stiffness: f64,
    /// Tangential dashpot `eta_t`, N s/m.
    pub tangential_damping: f64,
}

/// A contact along `z` at `overlap`, with relative velocity `velocity`, over a step `time_step`.
fn probe_geometry(
    overlap: f64,
    effective_radius: f64,
    effective_mass: f64,
    velocity: Vec3,
    time_step: f64,
) -> ContactGeometry {
    ContactGeometry {
        overlap,
        normal: Vec3::z(),
        branch_i: Vec3::zeros(),
        branch_j: Vec3::zeros(),
        effective_radius,
        effective_mass,
        relative_velocity: velocity,
        relative_angular_velocity: Vec3::zeros(),
        mean_angular_velocity: Vec3::zeros(),
        time_step,
    }
}

/// The law's response on a fresh contact.
fn fresh<L: ContactLaw>(law: &L, geometry: &ContactGeometry) -> dem_contact::ContactResponse {
    law.evaluate(geometry, &mut L::History::default())
}

/// The peak overlap of an undamped impact at `speed` of a body of `effective_mass`: `U(delta) = m v^2/2`,
/// `U` the law's elastic energy at rest (bisection to 1e-14 relative; at most `effective_radius`).
pub fn peak_overlap<L: ContactLaw>(law: &L, effective_radius: f64, effective_mass: f64, speed: f64) -> f64 {
    let target = 0.5 * effective_mass * speed * speed;
    let energy = |overlap: f64| {
        fresh(law, &probe_geometry(overlap, effective_radius, effective_mass, Vec3::zeros(), 1.0)).elastic_energy
    };
    let mut high = 1e-12 * effective_radius;
    while energy(high) < target {
        if high >= effective_radius {
            return effective_radius;
        }
        high = (2.0 * high).min(effective_radius);
    }
    let mut low = 0.0;
    while high - low > 1e-14 * high {
        let middle = 0.5 * (low + high);
        if energy(middle) < target { low = middle } else { high = middle }
    }
    high
}

/// The impact speed at which the undamped peak overlap of a body of `effective_mass` reaches `overlap`:
/// `v = sqrt(2 U(overlap) / m*)`, `U` the law's elastic energy at rest (the inverse of [`peak_overlap`]).
pub fn impact_speed_for_overlap<L: ContactLaw>(
    law: &L,
    effective_radius: f64,
    effective_mass: f64,
    overlap: f64,
) -> f64 {
    let at_rest = fresh(law, &probe_geometry(overlap, effective_radius, effective_mass, Vec3::zeros(), 1.0));
    (2.0 * at_rest.elastic_energy / effective_mass).sqrt()
}

/// Stiffnesses and dashpots of `law` at `overlap` (see the module header), with `time_scale` the step over
/// which the tangential probe is taken (any step of the order of the contact's period).
pub fn probe_law<L: ContactLaw>(
    law: &L,
    overlap: f64,
    effective_radius: f64,
    effective_mass: f64,
    time_scale: f64,
) -> LawProbe {
    let normal_stiffness = law.normal_stiffness(overlap, effective_radius);
    let at_rest = fresh(law, &probe_geometry(overlap, effective_radius, effective_mass, Vec3::zeros(), time_scale));
    let approach = 1.0;
    let approaching = fresh(
        law,
        &probe_geometry(overlap, effective_radius, effective_mass, Vec3::new(0.0, 0.0, -approach), time_scale),
    );
    let normal_damping = ((approaching.force.z - at_rest.force.z) / approach).max(0.0);
    // A slip so small that the spring and dashpot stay far below any Coulomb cap: F_t ~ 1e-12 of the
    // elastic normal force for the laws here.
    let slip = 1e-12 * (at_rest.force.z / (normal_stiffness * time_scale + normal_damping)).abs();
    let tangential = |h: f64| {
        fresh(law, &probe_geometry(overlap, effective_radius, effective_mass, Vec3::new(slip, 0.0, 0.0), h)).force.x
    };
    let (first, second) = (tangential(time_scale), tangential(2.0 * time_scale));
    let (tangential_stiffness, tangential_damping) = if slip > 0.0 {
        let stiffness = (-(second - first) / (slip * time_scale)).max(0.0);
        (stiffness, (-first / slip - stiffness * time_scale).max(0.0))
    } else {
        (0.0, 0.0)
    };
    LawProbe { normal_stiffness, normal_damping, tangential_stiffness, tangential_damping }
}

/// The duration of an undamped impact at `speed` through `law` (see the module header), s.
pub fn contact_time<L: ContactLaw>(law: &L, effective_radius: f64, effective_mass: f64, speed: f64) -> f64 {
    let deepest = peak_overlap(law, effective_radius, effective_mass, speed);
    let energy = |overlap: f64| {
        fresh(law, &probe_geometry(overlap, effective_radius, effective_mass, Vec3::zeros(), 1.0)).elastic_energy
    };
    let points = 1000;
    let h = 1.0 / points as f64;
    let sum: f64 = (0..points)
        .map(|k| {
            let u = (k as f64 + 0.5) * h;
            let squared = speed * speed - 2.0 * energy(deepest * (1.0 - u * u)) / effective_mass;
            2.0 * deepest * u / squared.max(f64::MIN_POSITIVE).sqrt()
        })
        .sum();
    2.0 * sum * h
}

/// The limits of a contact through `law` of effective radius `R*` and body mass `m*` between points of
/// total `mobility`, hit at `speed`; the limits are attributed to `normal_source` and `tangential_source`.
pub fn contact_limits<L: ContactLaw>(
    law: &L,
    effective_radius: f64,
    effective_mass: f64,
    mobility: ContactMobility,
    speed: f64,
    (normal_source, tangential_source): (LimitSource, LimitSource),
) -> ContactLimits {
    let speed = speed.max(f64::MIN_POSITIVE);
    let overlap = peak_overlap(law, effective_radius, effective_mass, speed);
    let stiffness = law.normal_stiffness(overlap, effective_radius);
    let probe = probe_law(law, overlap, effective_radius, effective_mass, (effective_mass / stiffness).sqrt());
    let limit = |k: f64, eta: f64, w: f64| {
        let omega_squared = k * w;
        oscillator_limit(omega_squared, eta * w / (2.0 * omega_squared.sqrt()))
    };
    ContactLimits {
        normal: StabilityLimit {
            limit: limit(probe.normal_stiffness, probe.normal_damping, mobility.normal),
            source: normal_source,
        },
        tangential: (probe.tangential_stiffness > 0.0).then(|| StabilityLimit {
            limit: limit(probe.tangential_stiffness, probe.tangential_damping, mobility.tangential),
            source: tangential_source,
        }),
        contact_time: contact_time(law, effective_radius, effective_mass, speed),
    }
}

/// The advisor with the contact limits from `law` (`None`: spheres never touch): the bond limits of
/// [`advise_time_step`] (whose `inputs.contact` is not used), and a contact between two of the most mobile
/// points of the scene, `R* = r_min/2`, `m* = m_min/2` (the lightest body), mobility twice one point's.
pub fn advise_time_step_for_law<C: ContactLaw>(inputs: &TimeStepInputs<'_>, law: Option<&C>) -> TimeStepAdvice {
    let bonds_only = advise_time_step(&TimeStepInputs { contact: None, ..*inputs });
    let s = inputs.spheres;
    let Some(law) = law.filter(|_| !s.is_empty()) else {
        return bonds_only;
    };
    let (mobility, body_mass) = most_mobile(s, inputs.bodies, inputs.displacement);
    let radius = s.radius.iter().copied().fold(f64::INFINITY, f64::min);
    let pair = ContactMobility { normal: 2.0 * mobility.normal, tangential: 2.0 * mobility.tangential };
    let speed = inputs.impact_speed;
    let sources =
        (LimitSource::Contact { impact_speed: speed }, LimitSource::ContactTangential { impact_speed: speed });
    bonds_only.including(&[contact_limits(law, 0.5 * radius, 0.5 * body_mass, pair, speed, sources)])
}
