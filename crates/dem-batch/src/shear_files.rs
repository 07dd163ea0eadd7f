//! The files of a shear flow: `stress.csv` (the stress time series), `stress.svg` (its chart) and
//! `summary.txt` (the steady averages with their errors, the checks of the averaging window, the work
//! balance), written for a run, a resumed run, each replica and each case of a sweep.

use crate::error::Result;
use dem_output::{Chart, Curve, SeriesLabelPosition, draw, write_atomically, write_csv};
use dem_scene::ShearCellResult;
use dem_shear::Estimate;
use std::path::Path;

pub(crate) fn estimate(e: &Estimate) -> String {
    format!("{:.4} ± {:.4}", e.mean, e.error)
}

/// The lines on the error bars: each one's effective samples, the estimator, and warnings where an error has
/// not converged or the window's halves differ.
fn error_lines(result: &ShearCellResult) -> String {
    let a = &result.averages;
    let named = [
        ("tau*", a.shear_stress),
        ("kinetic", a.shear_stress_kinetic),
        ("collisional", a.shear_stress_collisional),
        ("-P_yx*", a.shear_stress_yx),
        ("virial", a.virial_shear_stress),
        ("P_xx*", a.normal_stress[0]),
        ("P_yy*", a.normal_stress[1]),
        ("P_zz*", a.normal_stress[2]),
    ];
    let counts: Vec<String> = named.iter().map(|(n, e)| format!("{n} {:.0}", e.effective_samples)).collect();
    let mut text = format!(
        "effective independent samples: {}
{}
",
        counts.join(", "),
        dem_shear::statistics::ESTIMATOR
    );
    let unconverged: Vec<&str> = named.iter().filter(|(_, e)| !e.converged).map(|(n, _)| *n).collect();
    if !unconverged.is_empty() {
        text += &format!(
            "warning: the error of {} has not converged: the averaging window is too short for the series' \
             correlation time, and the error is likely too small (average over more strain, or run replicas)\n",
            unconverged.join(", ")
        );
    }
    let st = &result.steadiness;
    for (name, halves) in [("tau*", st.shear_stress), ("kinetic tau*", st.shear_stress_kinetic)] {
        let z = halves.difference_in_sigmas();
        text += &format!(
            "{name} over the halves of the averaging window: {} then {} ({z:+.1} sigma)\n",
            estimate(&halves.first),
            estimate(&halves.second)
        );
        if halves.drifts() {
            text += &format!(
                "warning: {name} differs between the halves of the averaging window by more than {} sigma: the \
                 start-up may not be over (the most effective samples come from strain {:.3} on)\n",
                dem_shear::stationarity::DRIFT_SIGMAS,
                st.most_samples_start_strain
            );
        }
    }
    text
}

fn summary(result: &ShearCellResult, wall: f64) -> String {
    let a = &result.averages;
    let w = &result.work_balance;
    let broken = match result.broken_bonds {
        0 => String::new(),
        n => format!("bonds broken: {n}\n"),
    };
    broken
        + &format!(
            "rods: {} in a {:.2} x {:.2} x {:.2} mm box\ntime step: {:e} s (stable limit {:e} s), {} steps\n\
         tau* = -P_xy / (rho d_v^2 gamma_dot^2) = {} (kinetic {}, collisional {})\n\
         -P_yx* = {} (symmetry check), per-sphere virial tau* = {}\n\
         P_xx* = {}, P_yy* = {}, P_zz* = {}\n\
         work balance over the averaging window: work {:.4e} ± {:.1e} J = dissipated {:.4e} J + energy change {:.4e} J\n\
         {}\
         wall time: {wall:.1} s\n",
            result.rods,
            result.box_lengths.x * 1e3,
            result.box_lengths.y * 1e3,
            result.box_lengths.z * 1e3,
            result.time_step,
            result.stable_time_step,
            result.steps,
            estimate(&a.shear_stress),
            estimate(&a.shear_stress_kinetic),
            estimate(&a.shear_stress_collisional),
            estimate(&a.shear_stress_yx),
            estimate(&a.virial_shear_stress),
            estimate(&a.normal_stress[0]),
            estimate(&a.normal_stress[1]),
            estimate(&a.normal_stress[2]),
            w.work.mean,
            w.work.error,
            w.dissipated,
            w.energy_change,
            error_lines(result),
        )
}

/// Writes a shear flow's `stress.csv`, `stress.svg` and `summary.txt` under `out`; returns the summary.
pub fn write_shear(out: &Path, result: &ShearCellResult, wall: f64) -> Result<String> {
    let scale = result.stress_scale;
    let rows: Vec<Vec<f64>> = result
        .samples
        .iter()
        .map(|s| {
            let (kinetic, collisional) = (s.stress.kinetic / scale, s.stress.collisional / scale);
            let total = kinetic + collisional;
            vec![
                s.strain,
                -total[(0, 1)],
                -kinetic[(0, 1)],
                -collisional[(0, 1)],
                total[(0, 0)],
                total[(1, 1)],
                total[(2, 2)],
                s.contacts as f64,
            ]
        })
        .collect();
    let header = [
        "strain",
        "tau_star",
        "tau_star_kinetic",
        "tau_star_collisional",
        "p_xx_star",
        "p_yy_star",
        "p_zz_star",
        "contacts",
    ];
    write_csv(&out.join("stress.csv"), &header, &rows)?;
    let curve = |label: &str, column: usize| Curve::of_column(label, &rows, column);
    draw(
        &out.join("stress.svg"),
        &Chart {
            title: &format!("Shear flow: tau* = {}", estimate(&result.averages.shear_stress)),
            x_label: "strain gamma_dot t",
            y_label: "stress / (rho_p d_v^2 gamma_dot^2)",
            log_x: false,
            log_y: false,
            curves: vec![curve("tau* (total)", 1), curve("kinetic", 2), curve("collisional", 3), curve("P_yy*", 5)],
            legend: SeriesLabelPosition::UpperRight,
            reference: None,
        },
    )?;
    let text = summary(result, wall);
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    Ok(text)
}
