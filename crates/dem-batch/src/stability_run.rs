//! The stability map of a free vibrating bonded rod (`dem_scene::stability_map`), written
//! as `stability.csv` and `stability.svg` and printed.

use crate::error::Result;
use dem_output::{Chart, Curve, SeriesLabelPosition, draw, write_csv};
use dem_scene::stability_map::stability_map;
use std::path::Path;

/// Runs the map and writes `stability.csv` and `stability.svg` under `out`; returns the table to print.
pub fn stability(out: &Path) -> Result<String> {
    let ratios = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.676, 0.8, 1.0];
    let rows: Vec<Vec<f64>> = stability_map(&ratios)
        .into_iter()
        .map(|r| {
            vec![
                r.damping_ratio,
                r.axial_zeta,
                r.axial_theory,
                r.axial_measured,
                r.advisor,
                r.general_measured,
                r.general_measured / r.advisor,
            ]
        })
        .collect();
    let header = [
        "bond_damping_ratio",
        "axial_zeta",
        "axial_theory",
        "axial_measured",
        "advisor",
        "general_measured",
        "general_measured_over_advisor",
    ];
    write_csv(&out.join("stability.csv"), &header, &rows)?;
    let curve = |label: &str, column: usize| Curve::of_column(label, &rows, column);
    draw(
        &out.join("stability.svg"),
        &Chart {
            title: "Stable step of a free 10-sphere rod, dt / sqrt(m_s/K_n), velocity Verlet",
            x_label: "bond damping ratio beta_b",
            y_label: "largest stable dt / sqrt(m_s / K_n)",
            log_x: false,
            log_y: false,
            curves: vec![
                curve("axial theory: (sqrt(1 + zeta^2) - zeta) / cos(pi/2N)", 2),
                curve("measured, axial excitation", 3),
                curve("measured, general excitation", 5),
                curve("engine's advisor (all modes, exact for the infinite chain)", 4),
            ],
            legend: SeriesLabelPosition::UpperRight,
            reference: None,
        },
    )?;
    let mut table = String::from("beta_b  axial theory  axial measured  general measured  advisor  measured/advisor\n");
    for r in &rows {
        table += &format!("{:6.3}  {:12.4}  {:14.4}  {:16.4}  {:7.4}  {:16.4}\n", r[0], r[2], r[3], r[5], r[4], r[6]);
    }
    Ok(table)
}
