//! Two-sphere impacts against closed forms: Hertz peak overlap and contact time, speed-independent
//! restitution with the paper's damping, the linear spring–dashpot restitution, and the calibration of
//! `beta_c` for a restitution of 0.95.

use dem_contact::{
    ContactLaw, ContactModel, FrictionlessHertz, Hertz, Hooke, Mindlin, RestitutionDamping, RestitutionSpring,
    TwoSphereCollision, ViscousDamping, calibrate_damping, collide_two_spheres, hertz_contact_time, hertz_peak_overlap,
    linear_restitution,
};
use dem_core::ContactMaterial;

/// The reference spheres of docs/physics.md §2: d = 1 mm, rho = 2500 kg/m^3, E = 1e8 Pa, nu = 0.3.
const RADIUS: f64 = 0.5e-3;

fn sphere_mass() -> f64 {
    dem_core::sphere_mass(2500.0, RADIUS)
}

fn effective_modulus() -> f64 {
    let material = ContactMaterial::new(1e8, 0.3, 0.0, 0.0).unwrap();
    material.effective_modulus(&material)
}

fn hertz_with(damping_ratio: f64) -> FrictionlessHertz {
    ContactModel {
        normal: Hertz { effective_modulus: effective_modulus() },
        damping: ViscousDamping { damping_ratio },
        tangential: dem_contact::NoTangential,
    }
}

/// The Hertz contact time of the reference pair at `speed`.
fn reference_contact_time(speed: f64) -> f64 {
    hertz_contact_time(0.5 * sphere_mass(), 0.5 * RADIUS, effective_modulus(), speed)
}

/// A head-on impact of two reference spheres at `speed`, with `steps` time steps per undamped contact time.
fn impact(speed: f64, steps: f64) -> TwoSphereCollision {
    TwoSphereCollision {
        radius_i: RADIUS,
        radius_j: RADIUS,
        mass_i: sphere_mass(),
        mass_j: sphere_mass(),
        normal_speed: speed,
        tangential_speed: 0.0,
        time_step: reference_contact_time(speed) / steps,
        max_steps: 100 * steps as usize,
    }
}

fn restitution<C: ContactLaw>(law: &C, setup: &TwoSphereCollision) -> f64 {
    collide_two_spheres(law, setup).unwrap().restitution
}

#[test]
fn undamped_hertz_impact_matches_the_closed_form_peak_overlap_and_contact_time() {
    let outcome = collide_two_spheres(&hertz_with(0.0), &impact(1.0, 100.0)).unwrap();
    let (m, r, e) = (0.5 * sphere_mass(), 0.5 * RADIUS, effective_modulus());
    // 100 steps per contact: the brief asks for 0.5 %; velocity Verlet's error is O((dt/t_c)^2).
    assert!((outcome.peak_overlap / hertz_peak_overlap(m, r, e, 1.0) - 1.0).abs() < 5e-3, "{outcome:?}");
    assert!((outcome.contact_time / hertz_contact_time(m, r, e, 1.0) - 1.0).abs() < 5e-3, "{outcome:?}");
    // The quoted reference values, to 0.5 % as well.
    assert!((outcome.peak_overlap / 1.3791e-5 - 1.0).abs() < 5e-3);
    assert!((outcome.contact_time / 4.059e-5 - 1.0).abs() < 5e-3);
    // Verlet is symplectic: an undamped impact returns all its energy, to O((dt/t_c)^2).
    assert!((outcome.restitution - 1.0).abs() < 1e-3, "{outcome:?}");
    // At peak overlap the relative motion has stopped: the spring holds the initial kinetic energy.
    assert!((outcome.peak_elastic_energy / outcome.initial_kinetic_energy - 1.0).abs() < 5e-3, "{outcome:?}");
}

#[test]
fn with_the_papers_damping_the_restitution_does_not_depend_on_impact_speed() {
    let law = hertz_with(0.0149);
    // The same resolution at every speed, so only the physics could make the COR depend on speed.
    let at_one = restitution(&law, &impact(1.0, 400.0));
    for speed in [0.1, 10.0] {
        let at_speed = restitution(&law, &impact(speed, 400.0));
        // The brief's 0.2 %; with the tangent stiffness the law is scale-free, so the difference is rounding.
        assert!((at_speed / at_one - 1.0).abs() < 2e-3, "COR {at_speed} at {speed} m/s, {at_one} at 1 m/s");
    }
    assert!(at_one < 0.96 && at_one > 0.94, "beta_c = 0.0149 should give about 0.95, got {at_one}");
}

#[test]
fn linear_spring_dashpot_restitution_is_the_damped_oscillator_value() {
    let (mass, stiffness) = (sphere_mass(), 2.0e4);
    let angular_frequency = (stiffness / (0.5 * mass)).sqrt();
    for (damping_ratio, expected) in [(0.1, 0.7292), (0.3, 0.3723)] {
        let law = ContactModel {
            normal: Hooke { stiffness },
            damping: ViscousDamping { damping_ratio },
            tangential: dem_contact::NoTangential,
        };
        let contact_time = std::f64::consts::PI / (angular_frequency * (1.0 - damping_ratio * damping_ratio).sqrt());
        let setup = TwoSphereCollision { time_step: contact_time / 200.0, ..impact(1.0, 200.0) };
        let outcome = collide_two_spheres(&law, &setup).unwrap();
        // The brief's 0.5 %. The linear dashpot's force jumps to zero at separation, an O(dt/t_c) error
        // (0.6 % at 100 steps for zeta = 0.1, 0.3 % at 200): 200 steps per contact.
        assert!((outcome.restitution / expected - 1.0).abs() < 5e-3, "zeta {damping_ratio}: {outcome:?}");
        assert!((outcome.contact_time / contact_time - 1.0).abs() < 5e-3, "zeta {damping_ratio}: {outcome:?}");
        assert!((linear_restitution(damping_ratio) / expected - 1.0).abs() < 1e-4);
    }
}

#[test]
fn a_restitution_of_0_95_between_spheres_calibrates_to_beta_0_01490() {
    let setup = impact(1.0, 400.0);
    let calibration = calibrate_damping(0.95, (0.0, 0.2), 1e-7, |beta| {
        collide_two_spheres(&hertz_with(beta), &setup).map(|o| o.restitution)
    })
    .unwrap();
    // docs/physics.md §2: beta_c = 0.01490 for two spheres; the brief's +- 0.00005.
    assert!((calibration.damping_ratio - 0.01490).abs() < 5e-5, "{calibration:?}");
    // The root finder stops within its tolerance of the root: the COR there is the target to ~1e-6.
    assert!((calibration.restitution - 0.95).abs() < 1e-5, "{calibration:?}");
}

#[test]
fn restitution_damping_reaches_its_target() {
    let (mass, stiffness) = (sphere_mass(), 2.0e4);
    let linear_contact_time = std::f64::consts::PI / (stiffness / (0.5 * mass)).sqrt();
    for target in [0.3, 0.7, 0.95] {
        let law = ContactModel {
            normal: Hooke { stiffness },
            damping: RestitutionDamping::new(target, RestitutionSpring::Linear).unwrap(),
            tangential: dem_contact::NoTangential,
        };
        let setup = TwoSphereCollision { time_step: linear_contact_time / 400.0, ..impact(1.0, 400.0) };
        // Exact mapping: only the integrator's error remains, well under 0.5 % at 400 steps.
        assert!((restitution(&law, &setup) / target - 1.0).abs() < 5e-3, "linear target {target}");
    }
    for target in [0.95, 0.7, 0.3] {
        let law = ContactModel {
            normal: Hertz { effective_modulus: effective_modulus() },
            damping: RestitutionDamping::new(target, RestitutionSpring::Hertzian).unwrap(),
            tangential: dem_contact::NoTangential,
        };
        // The sqrt(5/6) fit is good to 3e-4 (measured at 1000 steps); 400 steps add < 1e-4.
        let measured = restitution(&law, &impact(1.0, 400.0));
        assert!((measured / target - 1.0).abs() < 1e-3, "Hertz target {target}: measured {measured}");
    }
}

#[test]
fn the_energy_ledger_of_a_damped_impact_closes() {
    for damping_ratio in [0.0149, 0.3] {
        let outcome = collide_two_spheres(&hertz_with(damping_ratio), &impact(1.0, 400.0)).unwrap();
        let balance = outcome.final_kinetic_energy + outcome.dissipated_energy;
        // Dissipation is sampled once per step at the predicted velocity; at 400 steps per contact the
        // mismatch is ~2e-5 of the energy lost. 1e-3 still catches any error in the power's form.
        let lost = outcome.initial_kinetic_energy - outcome.final_kinetic_energy;
        assert!((balance - outcome.initial_kinetic_energy).abs() < 1e-3 * lost, "beta {damping_ratio}: {outcome:?}");
    }
}

#[test]
fn a_sliding_oblique_impact_spins_the_spheres_with_mu_times_the_normal_impulse() {
    let (friction, normal_speed) = (0.1, 0.01);
    let material = ContactMaterial::new(1e8, 0.3, friction, 0.0).unwrap();
    let law = ContactModel {
        normal: Hertz::between(&material, &material),
        damping: ViscousDamping { damping_ratio: 0.0 },
        tangential: Mindlin::between(&material, &material, friction),
    };
    // Gross sliding throughout needs v_t/v_n > 7/2 mu (1 + e) = 0.7; 2 is well above. At 1 cm/s the line
    // of centres turns by only ~2e-3 rad during contact, so normal and tangential impulses stay separate.
    let setup = TwoSphereCollision { tangential_speed: 2.0 * normal_speed, ..impact(normal_speed, 400.0) };
    let outcome = collide_two_spheres(&law, &setup).unwrap();
    // Sliding: |F_t| = mu F_n at every step, so the torque r |F_t| gives J w = mu r J_n,
    // J_n = m* (1 + e) v_n.
    let normal_impulse = 0.5 * sphere_mass() * (1.0 + outcome.restitution) * normal_speed;
    let expected_spin = friction * RADIUS * normal_impulse / dem_core::sphere_inertia(sphere_mass(), RADIUS);
    let [w_i, w_j] = outcome.final_angular_velocities;
    // The spring needs a step or two to reach the cap and the lever is r - delta/2, not r: well under 0.5 %.
    assert!((w_i.z / expected_spin - 1.0).abs() < 5e-3, "{} vs {expected_spin}: {outcome:?}", w_i.z);
    // Equal spheres spin equally, in the same sense: each receives the same torque b x F.
    assert!((w_i - w_j).norm() < 1e-9 * w_i.norm(), "{w_i} vs {w_j}");
}
