//! Tangential laws alone, against Mindlin's and Masing's closed forms and rigid motions of the pair.

use dem_contact::{ContactGeometry, ContactLaw, ContactModel, Hertz, Mindlin, NormalLaw, ThorntonYin, ViscousDamping};
use dem_core::{Quat, Vec3};

const RADIUS: f64 = 0.5e-3;
const OVERLAP: f64 = 5e-6;
const SHEAR_MODULUS: f64 = 1.131e7; // G* of E = 1e8, nu = 0.3
const MU: f64 = 0.3;

fn hertz() -> Hertz {
    Hertz { effective_modulus: 5.4945e7 }
}

fn model<T>(tangential: T) -> ContactModel<Hertz, ViscousDamping, T> {
    ContactModel { normal: hertz(), damping: ViscousDamping { damping_ratio: 0.0 }, tangential }
}

/// Spheres at overlap `overlap` along x, `i` sliding at `speed` along y relative to `j`.
fn sliding(overlap: f64, speed: f64, dt: f64) -> ContactGeometry {
    let zero = Vec3::zeros();
    let d = Vec3::new(2.0 * RADIUS - overlap, 0.0, 0.0);
    ContactGeometry::new(d, RADIUS, RADIUS, 1e-6, Vec3::new(0.0, speed, 0.0), zero, zero, zero, dt).unwrap()
}

fn normal_force(overlap: f64) -> f64 {
    hertz().evaluate(overlap, 0.5 * RADIUS).force
}

/// Mindlin's no-slip stiffness `8 G* a` at `OVERLAP`.
fn no_slip_stiffness() -> f64 {
    8.0 * SHEAR_MODULUS * (0.5 * RADIUS * OVERLAP).sqrt()
}

#[test]
fn mindlin_spring_is_linear_until_the_coulomb_cap_then_slides_at_it() {
    let law = model(Mindlin { effective_shear_modulus: SHEAR_MODULUS, friction: MU });
    let (speed, dt) = (1e-3, 1e-6);
    let slip_displacement = MU * normal_force(OVERLAP) / no_slip_stiffness();
    let mut history = Default::default();
    for step in 1..=2000 {
        let response = law.evaluate(&sliding(OVERLAP, speed, dt), &mut history);
        let displacement = speed * dt * step as f64;
        let expected = (no_slip_stiffness() * displacement).min(MU * normal_force(OVERLAP));
        // Linear spring and cap, no dashpot: exact to rounding.
        assert!((-response.force.y / expected - 1.0).abs() < 1e-9, "step {step}: {} vs {expected}", response.force.y);
        if displacement > slip_displacement + speed * dt {
            assert!(response.dissipation_power > 0.0, "sliding must dissipate");
        }
    }
    assert!(2000.0 * speed * dt > 1.5 * slip_displacement, "the test must reach sliding");
}

#[test]
fn mindlin_sliding_dissipates_the_work_of_the_friction_force() {
    let law = model(Mindlin { effective_shear_modulus: SHEAR_MODULUS, friction: MU });
    // A fast slip: each step the trial spring overshoots the cap by K_t v dt = 82 % of it.
    let (speed, dt) = (1.0, 1e-6);
    let cap = MU * normal_force(OVERLAP);
    assert!(no_slip_stiffness() * speed * dt > 0.5 * cap);
    let mut history = Default::default();
    for step in 1..=20 {
        let response = law.evaluate(&sliding(OVERLAP, speed, dt), &mut history);
        if step > 2 {
            // Step 2 reaches the cap (sticks, then slides by 0.64 of the cap's displacement); from step 3
            // on it slides at the cap all along: the power is mu F_ne v, exact to rounding.
            assert!((response.dissipation_power / (cap * speed) - 1.0).abs() < 1e-12, "step {step}: {response:?}");
        }
    }
}

#[test]
fn mindlin_unloading_scales_the_spring_with_the_contact_radius() {
    let law = model(Mindlin { effective_shear_modulus: SHEAR_MODULUS, friction: MU });
    let mut history = Default::default();
    let (speed, dt) = (1.0, 1e-7);
    let loaded = law.evaluate(&sliding(OVERLAP, speed, dt), &mut history);
    let unloaded = law.evaluate(&sliding(0.5 * OVERLAP, 0.0, dt), &mut history);
    // xi *= a/a_prev and K_t *= a/a_prev: the force scales with (a/a_prev)^2 = delta/delta_prev = 1/2.
    assert!((unloaded.force.y / loaded.force.y - 0.5).abs() < 1e-12);
    // The stored energy K_t xi^2/2 scales with (a/a_prev)^3; the loss is booked as dissipated.
    let loaded_energy = 0.5 * no_slip_stiffness() * (speed * dt).powi(2);
    let lost = loaded_energy * (1.0 - 0.5_f64.powf(1.5));
    assert!((unloaded.dissipation_power * dt / lost - 1.0).abs() < 1e-9, "{unloaded:?}");
    let normal_energy = hertz().evaluate(0.5 * OVERLAP, 0.5 * RADIUS).elastic_energy;
    assert!((unloaded.elastic_energy - normal_energy - (loaded_energy - lost)).abs() < 1e-6 * loaded_energy);
}

/// A pair rotating rigidly about the origin at angular velocity `omega`, at time `t`.
fn rigid_rotation(omega: Vec3, t: f64, dt: f64) -> ContactGeometry {
    let rotation = Quat::from_scaled_axis(omega * t);
    let (x_i, x_j) = (rotation * Vec3::new(2.0 * RADIUS - OVERLAP, 0.0, 0.0), Vec3::zeros());
    let (v_i, v_j) = (omega.cross(&x_i), omega.cross(&x_j));
    ContactGeometry::new(x_i - x_j, RADIUS, RADIUS, 1e-6, v_i, omega, v_j, omega, dt).unwrap()
}

#[test]
fn the_stored_spring_turns_with_the_pair_when_it_tumbles_or_spins() {
    let law = model(Mindlin { effective_shear_modulus: SHEAR_MODULUS, friction: MU });
    // About z the normal tumbles; about x the pair spins about its own normal.
    for omega in [Vec3::new(0.0, 0.0, 1000.0), Vec3::new(1000.0, 0.0, 0.0), Vec3::new(300.0, -400.0, 500.0)] {
        let mut history = Default::default();
        let first = law.evaluate(&sliding(OVERLAP, 0.3, 1e-8), &mut history);
        let dt = 1e-6;
        let steps = 1571; // a quarter turn at 1000 rad/s
        let mut last = first;
        for step in 1..=steps {
            last = law.evaluate(&rigid_rotation(omega, step as f64 * dt, dt), &mut history);
        }
        let expected = Quat::from_scaled_axis(omega * steps as f64 * dt) * first.force;
        // First-order turning per step (1e-3 rad) with the magnitude restored: angle error ~ 1e-6 per step.
        assert!(
            (last.force - expected).norm() < 2e-3 * first.force.norm(),
            "omega {omega}: {} vs {expected}",
            last.force
        );
        assert!((last.force.norm() / first.force.norm() - 1.0).abs() < 1e-9, "a rotation keeps the magnitude");
    }
}

/// Mindlin's constant-normal-load loading curve, `T = mu N [1 - (1 - 16 G* a u / (3 mu N))^(3/2)]`.
fn mindlin_curve(displacement: f64) -> f64 {
    let cap = MU * normal_force(OVERLAP);
    cap * (1.0 - (1.0 - 2.0 * no_slip_stiffness() * displacement / (3.0 * cap)).max(0.0).powf(1.5))
}

#[test]
fn thornton_yin_follows_mindlins_curve_and_masings_rule() {
    let law = model(ThorntonYin { effective_shear_modulus: SHEAR_MODULUS, friction: MU });
    let slip_displacement = 1.5 * MU * normal_force(OVERLAP) / no_slip_stiffness();
    let steps = 20_000;
    let (dt, speed) = (1e-6, 0.8 * slip_displacement / (steps as f64 * 1e-6));
    let mut history = Default::default();
    let mut load = 0.0;
    for step in 1..=steps {
        load = -law.evaluate(&sliding(OVERLAP, speed, dt), &mut history).force.y;
        if step % 1000 == 0 {
            let expected = mindlin_curve(speed * dt * step as f64);
            // Explicit stiffness update: first-order error ~ 1/steps near slip; 1e-3 at 20 000 steps.
            assert!((load / expected - 1.0).abs() < 1e-3, "loading step {step}: {load} vs {expected}");
        }
    }
    let turning_load = load;
    for step in 1..=steps {
        let unloading = -law.evaluate(&sliding(OVERLAP, -speed, dt), &mut history).force.y;
        if step % 1000 == 0 {
            // Masing: the unloading branch is the loading curve doubled in both axes.
            let expected = turning_load - 2.0 * mindlin_curve(0.5 * speed * dt * step as f64);
            assert!(
                (unloading - expected).abs() < 1e-3 * turning_load,
                "unloading step {step}: {unloading} vs {expected}"
            );
        }
    }
    for _ in 1..=steps {
        load = -law.evaluate(&sliding(OVERLAP, speed, dt), &mut history).force.y;
    }
    // Reloading by the same displacement closes the hysteresis loop at the turning point.
    assert!((load / turning_load - 1.0).abs() < 2e-3, "reloaded to {load}, turned at {turning_load}");
}

#[test]
fn frictionless_tangential_laws_keep_no_spring() {
    let mut mindlin_history = Default::default();
    let mut thornton_yin_history = Default::default();
    for _ in 0..10 {
        let g = sliding(OVERLAP, 1.0, 1e-7);
        let f =
            model(Mindlin { effective_shear_modulus: SHEAR_MODULUS, friction: 0.0 }).evaluate(&g, &mut mindlin_history);
        assert_eq!(f.force.y, 0.0);
        let f = model(ThorntonYin { effective_shear_modulus: SHEAR_MODULUS, friction: 0.0 })
            .evaluate(&g, &mut thornton_yin_history);
        assert_eq!(f.force.y, 0.0);
    }
    assert_eq!(mindlin_history.displacement, Vec3::zeros());
    assert_eq!(thornton_yin_history.load, Vec3::zeros());
}

/// The area of Masing's loop between `T*` and `-T*` on Mindlin's curve, `int (u_unload - u_reload) dT`,
/// by Simpson's rule on the closed-form branches (`u_v(T) = (3 cap / (2 K_0)) [1 - (1 - T/cap)^(2/3)]`, the
/// unloading branch `u* - 2 u_v((T* - T)/2)`, the reloading one its mirror).
fn masing_loop_area(turning_load: f64) -> f64 {
    let cap = MU * normal_force(OVERLAP);
    let virgin = |t: f64| 1.5 * cap / no_slip_stiffness() * (1.0 - (1.0 - t / cap).powf(2.0 / 3.0));
    let width = |t: f64| {
        let unloading = virgin(turning_load) - 2.0 * virgin(0.5 * (turning_load - t));
        let reloading = -virgin(turning_load) + 2.0 * virgin(0.5 * (turning_load + t));
        unloading - reloading
    };
    let n = 2000;
    let h = 2.0 * turning_load / n as f64;
    let sum: f64 = (0..=n)
        .map(|k| {
            let weight = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            weight * width(-turning_load + k as f64 * h)
        })
        .sum();
    sum * h / 3.0
}

#[test]
fn thornton_yin_dissipates_the_mindlin_deresiewicz_loop_over_a_closed_cycle() {
    let law = model(ThorntonYin { effective_shear_modulus: SHEAR_MODULUS, friction: MU });
    let cap = MU * normal_force(OVERLAP);
    // Loaded to 0.8 of the slip displacement (T* about 0.99 cap), then unloaded by twice that to -T* and
    // reloaded to T*: a closed loop, over which the spring's stored energy comes back to its value.
    let amplitude = 0.8 * 1.5 * cap / no_slip_stiffness();
    let steps = 20_000;
    let dt = 1e-6;
    let speed = amplitude / (steps as f64 * dt);
    let mut history = Default::default();
    let mut turning_load = 0.0;
    let mut loading_loss = 0.0;
    for _ in 0..steps {
        let response = law.evaluate(&sliding(OVERLAP, speed, dt), &mut history);
        loading_loss += response.dissipation_power * dt;
        turning_load = -response.force.y;
    }
    // Micro-slip on the virgin curve: what the motion did, int T du, less what is stored, T*^2 / (2 K_0).
    assert!(loading_loss > 0.0, "loading dissipated {loading_loss}");
    let (mut loop_loss, mut unloading_loss) = (0.0, 0.0);
    for direction in [-1.0, 1.0] {
        for _ in 0..2 * steps {
            let response = law.evaluate(&sliding(OVERLAP, direction * speed, dt), &mut history);
            loop_loss += response.dissipation_power * dt;
            if direction < 0.0 {
                unloading_loss += response.dissipation_power * dt;
            }
        }
    }
    let end_load = -law.evaluate(&sliding(OVERLAP, 0.0, dt), &mut history).force.y;
    assert!((end_load / turning_load - 1.0).abs() < 2e-3, "the loop did not close: {end_load} vs {turning_load}");
    let area = masing_loop_area(turning_load);
    // The explicit stiffness update has a first-order error ~ 1/steps in the load near slip (1e-3 at 20 000
    // steps, as on the loading curve); the loop's area, an integral of it, is held to 1 %.
    assert!((loop_loss / area - 1.0).abs() < 1e-2, "loop dissipated {loop_loss:e} J, Masing's loop {area:e} J");
    // From T* to -T* the stored energy comes back to its value too, so the unloading branch alone loses
    // half the loop (the loop is symmetric), though step by step its loss is negative near -T*.
    assert!((unloading_loss / loop_loss - 0.5).abs() < 1e-2, "unloading {unloading_loss:e}, loop {loop_loss:e}");
}
