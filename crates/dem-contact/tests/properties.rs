//! Properties every law must have, each law alone, over random contacts (proptest, 256 cases each).

use dem_contact::{
    ContactGeometry, ContactLaw, ContactModel, ContactResponse, DampingLaw, FrictionlessHertz, Hertz, Hooke, Mindlin,
    NoTangential, NormalLaw, RestitutionDamping, RestitutionSpring, ThorntonYin, ViscousDamping,
};
use dem_core::{Quat, Vec3};
use proptest::prelude::*;

/// Two spheres of different bodies, overlapping, with their motion.
#[derive(Clone, Copy, Debug)]
struct Pair {
    radii: [f64; 2],
    positions: [Vec3; 2],
    velocities: [Vec3; 2],
    angular_velocities: [Vec3; 2],
    effective_mass: f64,
    time_step: f64,
}

impl Pair {
    /// Geometry with `first` as sphere i; `None` when the spheres no longer overlap.
    fn geometry(&self, first: usize) -> Option<ContactGeometry> {
        let (i, j) = (first, 1 - first);
        ContactGeometry::new(
            self.positions[i] - self.positions[j],
            self.radii[i],
            self.radii[j],
            self.effective_mass,
            self.velocities[i],
            self.angular_velocities[i],
            self.velocities[j],
            self.angular_velocities[j],
            self.time_step,
        )
    }

    /// Drift the centres by one step (the law sees a moving contact; no dynamics needed).
    fn advance(&mut self) {
        for k in 0..2 {
            self.positions[k] += self.velocities[k] * self.time_step;
        }
    }

    /// The pair after a rigid rotation `rotation` about the origin and a translation `shift`.
    fn moved(&self, rotation: &Quat, shift: Vec3) -> Self {
        Self {
            positions: self.positions.map(|x| rotation * x + shift),
            velocities: self.velocities.map(|v| rotation * v),
            angular_velocities: self.angular_velocities.map(|w| rotation * w),
            ..*self
        }
    }
}

fn vector(scale: f64) -> impl Strategy<Value = Vec3> {
    (-scale..scale, -scale..scale, -scale..scale).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn direction() -> impl Strategy<Value = Vec3> {
    vector(1.0).prop_filter("a direction needs a length", |v| v.norm() > 0.1).prop_map(|v| v.normalize())
}

/// Millimetre spheres overlapping by up to 2 % of the smaller radius, moving at up to 1 m/s and spinning at up
/// to 2000 rad/s (rim speeds of order 1 m/s), with steps of 0.1 µs: the overlap changes by < 0.5 µm per step.
fn pair() -> impl Strategy<Value = Pair> {
    (
        (2e-4..1e-3_f64, 2e-4..1e-3_f64, 0.01..1.0_f64, direction(), vector(3.0)),
        (vector(1.0), vector(1.0), vector(2000.0), vector(2000.0), 1e-7..1e-5_f64),
    )
        .prop_map(|((r_i, r_j, overlap_fraction, normal, shift), (v_i, v_j, w_i, w_j, effective_mass))| {
            let overlap = overlap_fraction * 0.02 * r_i.min(r_j);
            Pair {
                radii: [r_i, r_j],
                positions: [shift + normal * (r_i + r_j - overlap), shift],
                velocities: [v_i, v_j],
                angular_velocities: [w_i, w_j],
                effective_mass,
                time_step: 1e-7,
            }
        })
}

fn rotation() -> impl Strategy<Value = Quat> {
    vector(std::f64::consts::PI).prop_map(Quat::from_scaled_axis)
}

/// The four laws of the crate, with E = 1e8, nu = 0.3, random friction and damping.
fn hertz(beta: f64) -> FrictionlessHertz {
    ContactModel {
        normal: Hertz { effective_modulus: 5.4945e7 },
        damping: ViscousDamping { damping_ratio: beta },
        tangential: NoTangential,
    }
}

fn mindlin(beta: f64, mu: f64) -> ContactModel<Hertz, ViscousDamping, Mindlin> {
    let tangential = Mindlin { effective_shear_modulus: 1.131e7, friction: mu };
    ContactModel { normal: hertz(beta).normal, damping: hertz(beta).damping, tangential }
}

fn thornton_yin(beta: f64, mu: f64) -> ContactModel<Hertz, ViscousDamping, ThorntonYin> {
    let tangential = ThorntonYin { effective_shear_modulus: 1.131e7, friction: mu };
    ContactModel { normal: hertz(beta).normal, damping: hertz(beta).damping, tangential }
}

fn hooke(beta: f64) -> ContactModel<Hooke, RestitutionDamping, NoTangential> {
    let restitution = (1.0 - beta).clamp(0.05, 1.0);
    ContactModel {
        normal: Hooke { stiffness: 2e4 },
        damping: RestitutionDamping::new(restitution, RestitutionSpring::Linear).unwrap(),
        tangential: NoTangential,
    }
}

/// Evaluates `law` along `steps` steps of `pair` seen from both sides; calls `check` with both responses.
fn run_both_sides<C: ContactLaw>(
    law: &C,
    mut pair: Pair,
    steps: usize,
    mut check: impl FnMut(
        &Pair,
        &ContactGeometry,
        &ContactResponse,
        &ContactGeometry,
        &ContactResponse,
    ) -> Result<(), TestCaseError>,
) -> Result<(), TestCaseError> {
    let (mut history_ij, mut history_ji) = (C::History::default(), C::History::default());
    for _ in 0..steps {
        let (Some(g_ij), Some(g_ji)) = (pair.geometry(0), pair.geometry(1)) else { break };
        let response_ij = law.evaluate(&g_ij, &mut history_ij);
        let response_ji = law.evaluate(&g_ji, &mut history_ji);
        check(&pair, &g_ij, &response_ij, &g_ji, &response_ji)?;
        pair.advance();
    }
    Ok(())
}

/// Newton's third law between the two orderings, and zero net moment about `point`.
fn balance<C: ContactLaw>(law: &C, pair: Pair, point: Vec3) -> Result<(), TestCaseError> {
    run_both_sides(law, pair, 8, |pair, g_ij, f_ij, g_ji, f_ji| {
        let scale = f_ij.force.norm().max(1e-30);
        // Both orderings do the same arithmetic up to signs: equal to rounding (1e-9 relative).
        prop_assert!((f_ij.force + f_ji.force).norm() <= 1e-9 * scale, "{:?} vs {:?}", f_ij.force, f_ji.force);
        let contact_ij = pair.positions[0] + g_ij.branch_i;
        let contact_ji = pair.positions[1] + g_ji.branch_i;
        let moment = (contact_ij - point).cross(&f_ij.force)
            + f_ij.couple
            + (contact_ji - point).cross(&f_ji.force)
            + f_ji.couple;
        let lever = (contact_ij - point).norm() + pair.radii[0];
        prop_assert!(moment.norm() <= 1e-9 * scale * lever, "net moment {moment:?}");
        prop_assert!((f_ij.elastic_energy - f_ji.elastic_energy).abs() <= 1e-9 * f_ij.elastic_energy.abs().max(1e-30));
        Ok(())
    })
}

/// Forces rotate with the inputs; energies and powers do not change.
fn frame_invariance<C: ContactLaw>(law: &C, pair: Pair, rotation: Quat, shift: Vec3) -> Result<(), TestCaseError> {
    let (mut original, mut moved) = (pair, pair.moved(&rotation, shift));
    let (mut history, mut moved_history) = (C::History::default(), C::History::default());
    for _ in 0..8 {
        let (Some(g), Some(g_moved)) = (original.geometry(0), moved.geometry(0)) else { break };
        let (f, f_moved) = (law.evaluate(&g, &mut history), law.evaluate(&g_moved, &mut moved_history));
        // Rotation of millimetre positions shifted by metres: relative agreement to 1e-6 of the force, plus
        // the position round-off: coordinates of a few metres carry ~1e-15 m of rounding per step, which the
        // overlap inherits (`rounding_length` after 8 steps). The force then moves by dF/d(delta) times that,
        // with dF/d(delta) = K_n + F_d / (4 delta): the dashpot's coefficient grows as K_n^(1/2) ~ delta^(1/4),
        // so near separation its force is finite but steep in delta. Both matter where the net force is small
        // next to its parts or the overlap is nanometres (proptest found both: 2.5e-5 N from parts of 0.02 N;
        // a 1.3e-10 m overlap).
        let scale = f.force.norm().max(1e-30);
        let coordinates = 1.0 + original.positions[0].norm() + moved.positions[0].norm();
        let rounding_length = 1e-15 * coordinates * 8.0;
        let stiffness = law.normal_stiffness(g.overlap, g.effective_radius);
        let position_rounding = (stiffness + scale / g.overlap) * rounding_length;
        prop_assert!(
            (rotation * f.force - f_moved.force).norm() <= 1e-6 * scale + position_rounding,
            "{:?} vs {:?}",
            f.force,
            f_moved.force
        );
        // The stored energy inherits the same overlap rounding: dU = F_el d(delta) <= K delta d(delta), which
        // dominates when the overlap has shrunk to a few nanometres.
        prop_assert!(
            (f.elastic_energy - f_moved.elastic_energy).abs()
                <= 1e-6 * f.elastic_energy.max(1e-30) + stiffness * g.overlap * rounding_length
        );
        // A dissipated power is a residual: of the power flowing through the contact, |F| |v_rel|, to 1e-6;
        // of the overlap change per step where it is booked from normal unloading of a sliding spring
        // (Thornton–Yin: (L^2 - cap^2) / 2K with L/cap - 1 ~ d(delta)/delta), so its relative rounding is
        // `rounding_length / |v_n dt|` (found by proptest: 2e-5 relative at |v_n dt| ~ 1e-12 m); and the
        // dashpot's coefficient goes as delta^(1/4): dP = P d(delta) / (4 delta).
        let power_flow = scale * g.relative_velocity.norm();
        let overlap_change = (g.normal_velocity() * g.time_step).abs().max(f64::MIN_POSITIVE);
        prop_assert!(
            (f.dissipation_power - f_moved.dissipation_power).abs()
                <= 1e-6 * f.dissipation_power.max(1e-30)
                    + 1e-6 * power_flow
                    + f.dissipation_power * rounding_length * (1.0 / g.overlap + 1.0 / overlap_change),
            "P {:e} vs {:e}, flow {power_flow:e}, overlap {:e}",
            f.dissipation_power,
            f_moved.dissipation_power,
            g.overlap
        );
        original.advance();
        moved.advance();
    }
    Ok(())
}

/// The normal dashpot opposes the normal motion, and so does the normal part of the dissipative force (the
/// dashpot's); with `pointwise`, the dissipated power is never negative. A tangential spring with history
/// (Mindlin, Thornton–Yin) is not checked pointwise: it may give back more than its elastic energy in one
/// step (Mindlin's spring stiffening at a fixed displacement, Thornton–Yin's unloading branch), and its loss
/// over a closed cycle is checked against Masing's loop in `tangential.rs`.
fn dampers_take_energy<N: NormalLaw, D: DampingLaw, T: dem_contact::TangentialLaw>(
    law: &ContactModel<N, D, T>,
    pair: Pair,
    pointwise: bool,
) -> Result<(), TestCaseError> {
    run_both_sides(law, pair, 8, |_, g, f, _, _| {
        if pointwise {
            prop_assert!(f.dissipation_power >= 0.0, "negative dissipation {}", f.dissipation_power);
        }
        let elastic = law.normal.evaluate(g.overlap, g.effective_radius).force;
        let normal_damping_force = f.force.dot(&g.normal) - elastic;
        // To rounding: `F . n - F_ne` is a difference of terms of size |F| and |F_ne| (a tangential force's
        // projection on the normal is a few ulps of |F|, not zero).
        let scale = 1e-12 * (f.force.norm() + elastic.abs());
        let rounding = scale * g.normal_velocity().abs();
        prop_assert!(normal_damping_force * g.normal_velocity() <= rounding, "dashpot pushes along the motion");
        // The same force, returned apart (to the rounding of the difference above).
        let returned = f.dissipative_force.dot(&g.normal);
        prop_assert!(
            (returned - normal_damping_force).abs() <= scale,
            "dissipative normal force {returned}, dashpot {normal_damping_force}"
        );
        Ok(())
    })
}

/// `|F_t| <= mu F_ne` after every call.
fn coulomb_cap<T: dem_contact::TangentialLaw>(
    law: &ContactModel<Hertz, ViscousDamping, T>,
    mu: f64,
    pair: Pair,
) -> Result<(), TestCaseError> {
    run_both_sides(law, pair, 12, |_, g, f, _, _| {
        let tangential = f.force - g.normal * f.force.dot(&g.normal);
        let cap = mu * law.normal.evaluate(g.overlap, g.effective_radius).force;
        // The cap is applied by scaling to it: exceeded by rounding only, of the cap and of the projection
        // that splits F_t from the (larger) normal force.
        let rounding = 1e-12 * cap + 1e-14 * f.force.norm();
        prop_assert!(tangential.norm() <= cap + rounding, "|F_t| = {} > {cap}", tangential.norm());
        Ok(())
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Newton's third law: the forces on the two spheres cancel, and so do their moments about any point.
    #[test]
    fn forces_and_moments_balance(pair in pair(), point in vector(0.01), beta in 0.0..1.0, mu in 0.0..1.0) {
        balance(&hertz(beta), pair, point)?;
        balance(&mindlin(beta, mu), pair, point)?;
        balance(&thornton_yin(beta, mu), pair, point)?;
        balance(&hooke(beta), pair, point)?;
    }

    /// Rotating and translating the whole pair rotates the forces and leaves energies unchanged.
    #[test]
    fn outputs_rotate_and_translate_with_the_inputs(
        pair in pair(), rotation in rotation(), shift in vector(1.0), beta in 0.0..1.0, mu in 0.0..1.0,
    ) {
        frame_invariance(&hertz(beta), pair, rotation, shift)?;
        frame_invariance(&mindlin(beta, mu), pair, rotation, shift)?;
        frame_invariance(&thornton_yin(beta, mu), pair, rotation, shift)?;
        frame_invariance(&hooke(beta), pair, rotation, shift)?;
    }

    /// Spheres that do not overlap have no geometry, and a law given no overlap returns nothing and forgets.
    #[test]
    fn no_force_without_overlap(pair in pair(), gap in 0.0..1e-4_f64, beta in 0.0..1.0, mu in 0.01..1.0) {
        let mut apart = pair;
        let normal = (pair.positions[0] - pair.positions[1]).normalize();
        apart.positions[0] = pair.positions[1] + normal * (pair.radii[0] + pair.radii[1] + gap);
        prop_assert!(apart.geometry(0).is_none());
        let touching = pair.geometry(0).unwrap();
        let separated = ContactGeometry { overlap: -gap, ..touching };
        let law = mindlin(beta, mu);
        let mut history = Default::default();
        law.evaluate(&touching, &mut history);
        let response = law.evaluate(&separated, &mut history);
        prop_assert_eq!(response, ContactResponse::default());
        prop_assert_eq!(history, dem_contact::MindlinHistory::default());
        let mut history = Default::default();
        thornton_yin(beta, mu).evaluate(&touching, &mut history);
        prop_assert_eq!(thornton_yin(beta, mu).evaluate(&separated, &mut history), ContactResponse::default());
        prop_assert_eq!(history, dem_contact::ThorntonYinHistory::default());
        prop_assert_eq!(hertz(beta).evaluate(&separated, &mut ()), ContactResponse::default());
    }

    /// The normal force is the derivative of the stored energy, and the stiffness that of the force.
    #[test]
    fn normal_force_is_minus_the_energy_gradient(overlap in 1e-8..2e-5, radius in 1e-4..1e-3, modulus in 1e6..1e10, k in 1e2..1e6) {
        fn check(law: &impl NormalLaw, overlap: f64, radius: f64) -> Result<(), TestCaseError> {
            let h = 1e-4 * overlap;
            let (minus, plus) = (law.evaluate(overlap - h, radius), law.evaluate(overlap + h, radius));
            let here = law.evaluate(overlap, radius);
            // Central differences: truncation (h/delta)^2 ~ 1e-8, rounding ~ 1e-16 / 1e-4.
            let force = (plus.elastic_energy - minus.elastic_energy) / (2.0 * h);
            let stiffness = (plus.force - minus.force) / (2.0 * h);
            prop_assert!((force / here.force - 1.0).abs() < 1e-7, "F = {} vs dU/d delta = {force}", here.force);
            prop_assert!((stiffness / here.stiffness - 1.0).abs() < 1e-7, "K = {} vs dF/d delta = {stiffness}", here.stiffness);
            Ok(())
        }
        // F = dU/d delta = -dU/d|d|: the force pushes the centres apart as the energy falls with distance.
        check(&Hertz { effective_modulus: modulus }, overlap, radius)?;
        check(&Hooke { stiffness: k }, overlap, radius)?;
    }

    /// The tangential force never exceeds the Coulomb cap, after any call.
    #[test]
    fn tangential_force_stays_within_the_coulomb_cap(pair in pair(), beta in 0.0..1.0, mu in 0.0..1.0) {
        coulomb_cap(&mindlin(beta, mu), mu, pair)?;
        coulomb_cap(&thornton_yin(beta, mu), mu, pair)?;
    }

    /// Dashpots only ever take energy out, and laws without a tangential spring never report a gain.
    #[test]
    fn dampers_never_add_energy(pair in pair(), beta in 0.0..1.0, mu in 0.0..1.0, stiffness in 0.0..1e9, mass in 1e-9..1.0) {
        dampers_take_energy(&hertz(beta), pair, true)?;
        dampers_take_energy(&mindlin(beta, mu), pair, false)?;
        dampers_take_energy(&thornton_yin(beta, mu), pair, false)?;
        dampers_take_energy(&hooke(beta), pair, true)?;
        let viscous = ViscousDamping { damping_ratio: beta };
        prop_assert!(viscous.coefficient(mass, stiffness) >= 0.0);
        prop_assert!(hooke(beta).damping.coefficient(mass, stiffness) >= 0.0);
    }

    /// The frictionless law keeps nothing and pushes only along the normal; Mindlin with mu = 0 stores no spring.
    #[test]
    fn the_frictionless_law_stores_nothing(pair in pair(), beta in 0.0..1.0) {
        prop_assert_eq!(std::mem::size_of::<<FrictionlessHertz as ContactLaw>::History>(), 0);
        prop_assert!(!FrictionlessHertz::KEEPS_HISTORY);
        run_both_sides(&hertz(beta), pair, 4, |_, g, f, _, _| {
            // Purely normal: the cross product vanishes to rounding of |F|.
            prop_assert!(f.force.cross(&g.normal).norm() <= 1e-12 * f.force.norm());
            prop_assert_eq!(f.couple, Vec3::zeros());
            Ok(())
        })?;
        let law = mindlin(beta, 0.0);
        let mut history = Default::default();
        let mut moving = pair;
        for _ in 0..4 {
            let Some(g) = moving.geometry(0) else { break };
            let response = law.evaluate(&g, &mut history);
            prop_assert_eq!(history.displacement, Vec3::zeros());
            prop_assert!(response.force.cross(&g.normal).norm() <= 1e-12 * response.force.norm());
            moving.advance();
        }
    }
}
