//! Contact laws chosen in the scene file (`contact_law:`), run through the `dem` binary: a head-on impact
//! of two spheres (rods of one sphere) gives the restitution its damping asks for, with Hooke and with
//! Hertz, and the time step follows the law (a soft Hooke spring gets a longer step than Hertz).

use std::process::Command;

use crate::common::scratch;

/// Runs a two-sphere collision with `law` and returns `(COR, time step)` from its summary.
fn collide(name: &str, law: &str) -> (f64, f64) {
    let folder = scratch(name);
    let scene = folder.join("scene.ron");
    let text = format!(
        "TwoRodCollision((
    rod: (spheres: 1, sphere_diameter: 1.0e-3, density: 2500.0),
    model: Rigid,
    contact: (youngs_modulus: 1.0e8, poisson_ratio: 0.3, friction: 0.0, damping_ratio: 0.0),
    contact_law: {law},
    impact_speed: 1.0,
    gap: 0.05e-3,
    separation_distance: 3.0e-3,
))"
    );
    std::fs::write(&scene, text).unwrap();
    let out = folder.join("out");
    let output =
        Command::new(env!("CARGO_BIN_EXE_dem")).arg("run").arg(&scene).arg("--out").arg(&out).output().unwrap();
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    let value = |key: &str| -> f64 {
        let line = summary.lines().find(|l| l.starts_with(key)).unwrap_or_else(|| panic!("{key} in {summary}"));
        line[key.len()..].split_whitespace().next().unwrap().parse().unwrap()
    };
    let result = (value("COR (after the last contact episode):"), value("time step:"));
    std::fs::remove_dir_all(&folder).unwrap();
    result
}

#[test]
fn a_hooke_spring_with_restitution_damping_gives_its_restitution() {
    let (cor, dt) = collide("hooke", "(normal: Hooke(2000.0), damping: Restitution(0.8), tangential: None)");
    // The linear mapping e -> beta is exact for the continuous oscillator; at the advisor's 50 steps per
    // contact the dashpot acting on half-step velocities shifts the COR by O(omega dt / 50) ~ 5e-4.
    assert!((cor / 0.8 - 1.0).abs() < 1e-3, "COR {cor}");
    // The step follows the spring: t_c = pi / (omega_0 sqrt(1 - zeta^2)), omega_0 = sqrt(k / m*), capped at
    // t_c / 50 by the advisor; m* = m / 2 of a 1 mm sphere of 2500 kg/m^3. The advisor does not solve the
    // law: it integrates a probe impact numerically (dem-integrate's law_limits), 0.25 % short of the
    // closed form here; 1 % bounds that and is far below what tells the laws apart (Hertz: -29 %).
    let mass = 2500.0 * std::f64::consts::PI / 6.0 * 1e-9;
    let zeta: f64 = -(0.8f64.ln()) / (std::f64::consts::PI.powi(2) + 0.8f64.ln().powi(2)).sqrt();
    let contact_time = std::f64::consts::PI / ((2000.0 / (0.5 * mass)).sqrt() * (1.0 - zeta * zeta).sqrt());
    assert!((dt / (contact_time / 50.0) - 1.0).abs() < 1e-2, "dt {dt} for t_c {contact_time}");
}

#[test]
fn hertz_with_restitution_damping_gives_its_restitution_and_another_step() {
    let (cor, dt_hertz) = collide("hertz", "(normal: Hertz, damping: Restitution(0.8), tangential: None)");
    // The Tsuji fit of e -> beta for a Hertzian spring: within 0.03 % at 1000 steps per contact
    // (restitution_damping.rs); at 50 steps the half-step dashpot adds ~5e-4.
    assert!((cor / 0.8 - 1.0).abs() < 1e-3, "COR {cor}");
    let (_, dt_hooke) = collide("hooke-soft", "(normal: Hooke(2000.0), damping: Restitution(0.8), tangential: None)");
    assert!(dt_hooke > 1.2 * dt_hertz, "Hooke {dt_hooke} s, Hertz {dt_hertz} s: the step does not follow the law");
}

#[test]
fn a_frictional_law_runs_and_a_bad_parameter_is_refused_at_its_place() {
    let (cor, _) = collide("thornton-yin", "(normal: Hertz, damping: Viscous(0.05), tangential: ThorntonYin(0.3))");
    assert!(cor > 0.0 && cor < 1.0, "COR {cor}");
    let folder = scratch("bad-law");
    let scene = folder.join("bad.ron");
    std::fs::write(
        &scene,
        "TwoRodCollision((\n    rod: (spheres: 1, sphere_diameter: 1.0e-3, density: 2500.0),\n    model: Rigid,\n    \
         contact: (youngs_modulus: 1.0e8, poisson_ratio: 0.3, friction: 0.0, damping_ratio: 0.0),\n    \
         contact_law: (normal: Hooke(-5.0), damping: None, tangential: None),\n    impact_speed: 1.0,\n    gap: 0.05e-3,\n))",
    )
    .unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_dem")).arg("check").arg(&scene).output().unwrap();
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success());
    assert!(message.contains("bad.ron:5:") && message.contains("`contact_law.normal` is -5"), "{message}");
    std::fs::remove_dir_all(&folder).unwrap();
}
