//! `dem accuracy`: speed against accuracy for the two-rod collision.
//!
//! 1. Step size: the collision of `configs/two_rod_collision.ron` (E_b = 1e8 Pa, beta_b = 0.676, beta_c
//!    calibrated on rigid rods) at time steps from 0.95 to 0.01 of the stable limit; the COR error against a
//!    converged run at 0.0025 of the limit, charted against the wall time (best of three runs).
//! 2. Model: flexible rods whose bonds stiffen (E_b = 1e8 … 1e12 Pa, undamped and damped) against rigid
//!    clumps: COR and wall time. Stiff bonds force small steps (`dt ~ 1/sqrt(E_b)`), a clump costs what its
//!    contacts cost: model no more than the scene needs.

use crate::chart::{Chart, Curve, SeriesLabelPosition, draw};
use crate::laws::{calibrate, collide};
use crate::output::write_csv;
use crate::scene::{DEFAULT_SCENE, SceneFile, parse};
use anyhow::{Result, bail};
use dem_core::BondMaterial;
use dem_integrate::TimeStep;
use dem_shear::{CollisionResult, CollisionScene, RodModel};
use std::path::Path;
use std::time::Instant;

/// The best wall time of three runs, and the result.
fn timed(scene: &CollisionScene) -> Result<(CollisionResult, f64)> {
    let mut best = f64::INFINITY;
    let mut result = None;
    for _ in 0..3 {
        let start = Instant::now();
        let r = collide(scene, &mut |_, _| {})?;
        best = best.min(start.elapsed().as_secs_f64());
        result = Some(r);
    }
    Ok((result.expect("three runs"), best))
}

/// Runs both studies and writes CSV and charts under `out`.
pub fn accuracy(out: &Path) -> Result<()> {
    let SceneFile::TwoRodCollision(mut base) = parse(DEFAULT_SCENE, "embedded configs/two_rod_collision.ron")? else {
        bail!("the embedded scene is not a collision");
    };
    if let Some(target) = base.calibrate_rigid_cor.take() {
        base.contact.damping_ratio = calibrate(&base, target)?;
    }
    base.sample_interval = 1.0;
    base.separation_distance = 0.5e-3;

    let reference = collide(&CollisionScene { time_step: TimeStep::Fraction(0.0025), ..base.clone() }, &mut |_, _| {})?;
    let mut rows = Vec::new();
    for fraction in [0.95, 0.8, 0.6, 0.4, 0.2, 0.1, 0.05, 0.02, 0.01] {
        let (result, wall) = timed(&CollisionScene { time_step: TimeStep::Fraction(fraction), ..base.clone() })?;
        let error = (result.cor - reference.cor).abs();
        rows.push(vec![fraction, result.time_step, result.cor, error.max(1e-16), result.steps as f64, wall]);
    }
    let header = ["fraction_of_stable_step", "time_step_s", "cor", "cor_error", "steps", "wall_s"];
    write_csv(&out.join("step_accuracy.csv"), &header, &rows)?;
    draw(
        &out.join("step_accuracy.svg"),
        &Chart {
            title: &format!("Two-rod collision: COR error vs cost (converged COR {:.6})", reference.cor),
            x_label: "wall time per collision (s)",
            y_label: "|COR - COR(0.0025 of the stable step)|",
            log_x: true,
            log_y: true,
            curves: vec![Curve {
                label: "velocity Verlet, dt = 0.95 ... 0.01 of the stable limit".to_string(),
                points: rows.iter().map(|r| (r[5], r[3])).collect(),
                errors: None,
            }],
            legend: SeriesLabelPosition::UpperRight,
            reference: None,
        },
    )?;

    let (rigid, rigid_wall) =
        timed(&CollisionScene { model: RodModel::Rigid, time_step: TimeStep::Auto, ..base.clone() })?;
    let moduli = [1e8, 3e8, 1e9, 3e9, 1e10, 3e10, 1e11, 1e12];
    let mut model_rows = Vec::new();
    for damping in [0.0, 0.676] {
        for &modulus in &moduli {
            let bond = BondMaterial::new(modulus, 0.3, damping)?;
            let scene = CollisionScene { model: RodModel::Flexible(bond), time_step: TimeStep::Auto, ..base.clone() };
            let (result, wall) = timed(&scene)?;
            model_rows.push(vec![modulus, damping, result.cor, result.time_step, result.steps as f64, wall]);
        }
    }
    let header = ["bond_youngs_modulus_pa", "bond_damping_ratio", "cor", "time_step_s", "steps", "wall_s"];
    write_csv(&out.join("flexible_vs_rigid.csv"), &header, &model_rows)?;
    let curves = |column: usize| -> Vec<Curve> {
        [0.0, 0.676]
            .iter()
            .map(|&b| Curve {
                label: format!("flexible rods, beta_b = {b}"),
                points: model_rows.iter().filter(|r| r[1] == b).map(|r| (r[0], r[column])).collect(),
                errors: None,
            })
            .collect()
    };
    draw(
        &out.join("flexible_vs_rigid_cor.svg"),
        &Chart {
            title: "COR of stiffening flexible rods and of rigid clumps",
            x_label: "bond Young's modulus E_b (Pa)",
            y_label: "coefficient of restitution",
            log_x: true,
            log_y: false,
            curves: curves(2),
            legend: SeriesLabelPosition::LowerRight,
            reference: Some((format!("rigid clumps: {:.4}", rigid.cor), rigid.cor)),
        },
    )?;
    draw(
        &out.join("flexible_vs_rigid_cost.svg"),
        &Chart {
            title: "Cost of one collision: stiff bonds against rigid clumps",
            x_label: "bond Young's modulus E_b (Pa)",
            y_label: "wall time per collision (s)",
            log_x: true,
            log_y: true,
            curves: curves(5),
            legend: SeriesLabelPosition::UpperLeft,
            reference: Some((format!("rigid clumps: {rigid_wall:.2e} s"), rigid_wall)),
        },
    )?;
    println!("converged COR {:.6} ({} steps)", reference.cor, reference.steps);
    println!("fraction  dt (s)      COR       |error|    wall (s)");
    for r in &rows {
        println!("{:8.3}  {:.3e}  {:.6}  {:.2e}  {:.2e}", r[0], r[1], r[2], r[3], r[5]);
    }
    println!("rigid clumps: COR {:.6}, {} steps, {rigid_wall:.2e} s", rigid.cor, rigid.steps);
    println!("E_b (Pa)  beta_b  COR       steps    wall (s)");
    for r in &model_rows {
        println!("{:.1e}  {:6.3}  {:.6}  {:7}  {:.2e}", r[0], r[1], r[2], r[4], r[5]);
    }
    println!("results in {}", out.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The COR converges as the step shrinks: from 0.4 to 0.1 of the stable step its error falls by more
    /// than 3 (measured ~4.5: the scheme is first order here, through the dashpot evaluated at half-step
    /// velocities and the force jump at the end of contact).
    #[test]
    fn the_collision_cor_converges_as_the_step_shrinks() {
        let SceneFile::TwoRodCollision(mut base) = parse(DEFAULT_SCENE, "embedded").unwrap() else { panic!() };
        base.calibrate_rigid_cor = None;
        base.contact.damping_ratio = 0.01065;
        base.separation_distance = 0.5e-3;
        base.sample_interval = 1.0;
        let cor = |fraction| {
            collide(&CollisionScene { time_step: TimeStep::Fraction(fraction), ..base.clone() }, &mut |_, _| {})
                .unwrap()
                .cor
        };
        let fine = cor(0.025);
        let (coarse, middle) = ((cor(0.4) - fine).abs(), (cor(0.1) - fine).abs());
        assert!(coarse > 3.0 * middle, "errors {coarse:e} at 0.4, {middle:e} at 0.1");
    }
}
