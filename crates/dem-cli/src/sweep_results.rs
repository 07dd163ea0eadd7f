//! Running a sweep over fields (`Sweep((…))`) and writing its results: each case's own outputs in
//! `OUT/cases/NNN/` (what `dem run` writes for that scene, atomically), its record `OUT/cases/NNN.ron`
//! last (the marker that it is complete: a case without one is run again), then `results.csv` with one
//! row per case (every axis value beside every output, and whether it failed), the charts and
//! `summary.txt`.

use crate::cases::{Outcomes, Provenance, run_cases};
use crate::chart::{Chart, Curve, SeriesLabelPosition, draw};
use crate::field_sweep::{BaseKind, ChartSpec, FieldSweep};
use crate::laws::{collide, shear_scene};
use crate::output::write_atomically;
use crate::scene::SceneFile;
use crate::shard::Part;
use anyhow::{Context, Result, bail};
use dem_scene::GeneralResult;
use dem_shear::{CollisionResult, Estimate, ShearCellResult, ShearCellScene};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What a case gave: named outputs (finite values only).
pub type CaseOutputs = Vec<(String, f64)>;

/// The folder of case `k`'s own outputs.
pub fn case_folder(out: &Path, k: usize) -> PathBuf {
    out.join("cases").join(format!("{k:03}"))
}

/// Runs the sweep (or `part` of it) into `out`.
pub fn run(sweep: &FieldSweep, out: &Path, part: Option<&Part>) -> Result<()> {
    let start = Instant::now();
    let cases: Vec<(String, usize)> = sweep.cases.iter().enumerate().map(|(k, c)| (c.label.clone(), k)).collect();
    let run = |&k: &usize| run_case(sweep, k, out);
    if let Some(part) = part {
        return part.report(&run_cases(out, &cases, &part.cases, run), out);
    }
    let all: Vec<usize> = (0..cases.len()).collect();
    let outcomes = run_cases(out, &cases, &all, run);
    results(sweep, &outcomes, out, &Provenance::Run(start))
}

/// Runs case `k` and writes its own outputs into its folder.
fn run_case(sweep: &FieldSweep, k: usize, out: &Path) -> Result<CaseOutputs> {
    let folder = case_folder(out, k);
    std::fs::create_dir_all(&folder).with_context(|| format!("cannot create {}", folder.display()))?;
    let start = Instant::now();
    match &*sweep.cases[k].scene {
        SceneFile::TwoRodCollision(scene) => {
            let result = collide(scene, &mut |_, _| {})?;
            let title = format!("Energy history, {} (COR {:.3})", sweep.cases[k].label, result.cor);
            crate::run::write_collision(&folder, &result, start.elapsed().as_secs_f64(), &title)?;
            Ok(collision_outputs(&result))
        }
        SceneFile::ShearFlow(scene) => {
            let result = shear_scene(scene, &mut |_, _| {})?;
            crate::shear::write_shear(&folder, &result, start.elapsed().as_secs_f64())?;
            Ok(shear_outputs(scene, &result))
        }
        SceneFile::Scene(scene) => {
            let (result, _) = crate::general::run_in(scene, &sweep.base_origin, &folder, 0, false)?;
            Ok(general_outputs(&result))
        }
        other => bail!("a sweep case is one scene, not {}", if other.is_sweep() { "a sweep" } else { "this" }),
    }
}

fn finite(outputs: Vec<(&str, f64)>) -> CaseOutputs {
    outputs.into_iter().filter(|(_, v)| v.is_finite()).map(|(n, v)| (n.to_string(), v)).collect()
}

fn collision_outputs(r: &CollisionResult) -> CaseOutputs {
    finite(vec![
        ("cor", r.cor),
        ("cor_first_episode", r.cor_first_episode),
        ("episodes", r.episodes as f64),
        ("contact_damping_ratio", r.contact_damping_ratio),
        ("time_step_s", r.time_step),
        ("stable_time_step_s", r.stable_time_step),
        ("steps", r.steps as f64),
        ("max_sideways_velocity", r.max_sideways_velocity),
    ])
}

fn shear_outputs(scene: &ShearCellScene, r: &ShearCellResult) -> CaseOutputs {
    let a = &r.averages;
    let mut outputs = Vec::new();
    let mut estimate = |name: &'static str, e: Estimate| {
        outputs.push((name, e.mean));
        outputs.push((ERROR_NAMES.iter().find(|(n, _)| *n == name).expect("named").1, e.error));
    };
    estimate("tau_star", a.shear_stress);
    estimate("tau_star_kinetic", a.shear_stress_kinetic);
    estimate("tau_star_collisional", a.shear_stress_collisional);
    estimate("p_xx_star", a.normal_stress[0]);
    estimate("p_yy_star", a.normal_stress[1]);
    estimate("p_zz_star", a.normal_stress[2]);
    // The mean of the three normal stresses; its error is the mean of theirs, the bound for any
    // correlation between them.
    let pressure = Estimate {
        mean: a.normal_stress.iter().map(|e| e.mean).sum::<f64>() / 3.0,
        error: a.normal_stress.iter().map(|e| e.error).sum::<f64>() / 3.0,
    };
    estimate("pressure_star", pressure);
    if let Some(theory) = scene.kinetic_theory() {
        outputs.push(("lun_tau_star", theory.shear_stress));
        outputs.push(("lun_pressure_star", theory.pressure));
        outputs.push(("lun_temperature_star", theory.temperature));
    }
    outputs.extend([
        ("contact_damping_ratio", r.contact_damping_ratio),
        ("rods", r.rods as f64),
        ("time_step_s", r.time_step),
        ("stable_time_step_s", r.stable_time_step),
        ("steps", r.steps as f64),
    ]);
    finite(outputs)
}

const ERROR_NAMES: [(&str, &str); 7] = [
    ("tau_star", "tau_star_error"),
    ("tau_star_kinetic", "tau_star_kinetic_error"),
    ("tau_star_collisional", "tau_star_collisional_error"),
    ("p_xx_star", "p_xx_star_error"),
    ("p_yy_star", "p_yy_star_error"),
    ("p_zz_star", "p_zz_star_error"),
    ("pressure_star", "pressure_star_error"),
];

/// The name of a general scene's measurement as an output (`packing fraction` → `packing_fraction`).
pub fn output_name(measurement: &str) -> String {
    measurement.replace(' ', "_").replace(['(', ')'], "")
}

fn general_outputs(r: &GeneralResult) -> CaseOutputs {
    let mut outputs: CaseOutputs = Vec::new();
    for (name, e) in &r.measured {
        outputs.push((output_name(name), e.mean));
        outputs.push((format!("{}_error", output_name(name)), e.error));
    }
    outputs.extend([
        ("spheres".to_string(), r.spheres as f64),
        ("bodies".to_string(), r.bodies as f64),
        ("time_step_s".to_string(), r.time_step),
        ("stable_time_step_s".to_string(), r.stable_time_step),
        ("steps".to_string(), r.steps as f64),
    ]);
    outputs.retain(|(_, v)| v.is_finite());
    outputs
}

/// One CSV cell: quoted when it holds a comma, a quote or a line break.
fn cell(text: &str) -> String {
    if text.contains([',', '"', '\n']) { format!("\"{}\"", text.replace('"', "\"\"")) } else { text.to_string() }
}

/// The output names of the sweep's cases, in the kind's order, then any other (general scenes'
/// measurements) in order of first appearance.
fn output_columns(kind: BaseKind, outcomes: &Outcomes<CaseOutputs>) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for (_, outputs, _) in outcomes.finished() {
        for (name, _) in outputs {
            if !names.contains(name) {
                names.push(name.clone());
            }
        }
    }
    let rank = |name: &String| kind.outputs().iter().position(|n| n == name).unwrap_or(usize::MAX);
    // A stable sort: the kind's outputs in its order, the others (measurements) first, as they came.
    names.sort_by_key(|n| {
        let r = rank(n);
        if r == usize::MAX { 0 } else { r + 1 }
    });
    names
}

/// Writes `results.csv`, the charts and `summary.txt` from the outcomes of every case (run here, or
/// merged), then fails naming the failed cases (with their axis values) if any.
pub fn results(
    sweep: &FieldSweep,
    outcomes: &Outcomes<CaseOutputs>,
    out: &Path,
    provenance: &Provenance,
) -> Result<()> {
    let names = output_columns(sweep.kind, outcomes);
    let value = |k: usize, name: &str| -> Option<f64> {
        let (_, Ok((outputs, _))) = &outcomes.cases[k] else { return None };
        outputs.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    };
    let mut csv = String::from("case");
    for axis in &sweep.axes {
        csv += &format!(",{}", cell(axis));
    }
    for name in &names {
        csv += &format!(",{name}");
    }
    csv += ",wall_s,status\n";
    for (k, case) in sweep.cases.iter().enumerate() {
        csv += &format!("{k:03}");
        for v in &case.values {
            csv += &format!(",{}", cell(v.as_deref().unwrap_or("")));
        }
        for name in &names {
            csv += &format!(",{}", value(k, name).map_or(String::new(), |v| format!("{v:e}")));
        }
        match &outcomes.cases[k].1 {
            Ok((_, wall)) => csv += &format!(",{wall:e},done\n"),
            Err(_) => csv += ",,failed\n",
        }
    }
    write_atomically(&out.join("results.csv"), |o| o.write_all(csv.as_bytes()))?;
    let mut drawn = Vec::new();
    for spec in &sweep.charts {
        if !names.contains(&spec.y) && outcomes.finished().next().is_some() {
            bail!(
                "chart `{}`: no case gave the output `{}`; the outputs are `{}`",
                spec.file,
                spec.y,
                names.join("`, `")
            );
        }
        if let Some(chart) = chart(sweep, spec, &value) {
            chart.draw(&out.join(format!("{}.svg", spec.file)))?;
            drawn.push(format!("{}.svg", spec.file));
        }
    }
    let mut text = format!("{} cases of {} axes\n", sweep.cases.len(), sweep.axes.len());
    for (k, (case, (_, outcome))) in sweep.cases.iter().zip(&outcomes.cases).enumerate() {
        let headline = sweep.charts.first().map_or("", |c| c.y.as_str());
        let shown = match outcome {
            Ok(_) => match (value(k, headline), value(k, &format!("{headline}_error"))) {
                (Some(v), Some(e)) => format!("{headline} = {v:.5} ± {e:.5}"),
                (Some(v), None) => format!("{headline} = {v:.5}"),
                _ => "done".to_string(),
            },
            Err(e) => format!("FAILED: {}", crate::message(e)),
        };
        text += &format!("  {k:03} {}: {shown}\n", case.label);
    }
    if !drawn.is_empty() {
        text += &format!("charts: {}\n", drawn.join(", "));
    }
    text += &provenance.summary(outcomes, 1);
    write_atomically(&out.join("summary.txt"), |o| o.write_all(text.as_bytes()))?;
    print!("{text}");
    println!("results in {}", out.display());
    outcomes.failures()
}

/// A chart to draw, owning its texts.
struct OwnedChart {
    title: String,
    x_label: String,
    y_label: String,
    log_x: bool,
    log_y: bool,
    curves: Vec<Curve>,
    reference: Option<(String, f64)>,
}

impl OwnedChart {
    fn draw(self, path: &Path) -> Result<()> {
        draw(
            path,
            &Chart {
                title: &self.title,
                x_label: &self.x_label,
                y_label: &self.y_label,
                log_x: self.log_x,
                log_y: self.log_y,
                curves: self.curves,
                legend: SeriesLabelPosition::LowerRight,
                reference: self.reference,
            },
        )
    }
}

/// The chart `spec` of the finished cases: `y` against the numeric values of axis `x`, one curve per value
/// of `curves` (in order of first appearance), with error bars where `y_error` is an output, a theory curve
/// per value where `compare` is one; the first case that does not set `x` but gives `y` (a reference, such
/// as rigid rods in a sweep over bond stiffness) as a horizontal line. `None` when nothing can be drawn.
fn chart(sweep: &FieldSweep, spec: &ChartSpec, value: &dyn Fn(usize, &str) -> Option<f64>) -> Option<OwnedChart> {
    let axis = |path: &str| sweep.axes.iter().position(|a| a == path).expect("checked when read");
    let x_axis = axis(&spec.x);
    let curve_axis = spec.curves.as_deref().map(axis);
    let error_name = format!("{}_error", spec.y);
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    let mut reference = None;
    for (k, case) in sweep.cases.iter().enumerate() {
        let Some(y) = value(k, &spec.y) else { continue };
        if case.values[x_axis].is_none() {
            if reference.is_none() {
                let label = match value(k, &error_name) {
                    Some(e) => format!("{}: {y:.4} ± {e:.4}", case.label),
                    None => format!("{}: {y:.4}", case.label),
                };
                reference = Some((label, y));
            }
            continue;
        }
        if case.number(x_axis).is_none() {
            continue;
        }
        let group = match curve_axis {
            Some(c) => match &case.values[c] {
                Some(v) => format!("{} = {v}", spec.curves.as_deref().unwrap_or_default()),
                None => continue,
            },
            None => spec.y.clone(),
        };
        match groups.iter_mut().find(|(g, _)| *g == group) {
            Some((_, members)) => members.push(k),
            None => groups.push((group, vec![k])),
        }
    }
    let mut curves = Vec::new();
    for (label, mut members) in groups {
        members.sort_by(|&a, &b| {
            let x = |k: usize| sweep.cases[k].number(x_axis).unwrap_or(f64::NAN);
            x(a).total_cmp(&x(b))
        });
        let x = |k: usize| sweep.cases[k].number(x_axis).expect("numeric");
        let points = members.iter().map(|&k| (x(k), value(k, &spec.y).expect("has y"))).collect();
        let errors: Option<Vec<f64>> = members.iter().map(|&k| value(k, &error_name)).collect();
        curves.push(Curve { label: label.clone(), points, errors });
        if let Some(compare) = &spec.compare {
            let points: Vec<(f64, f64)> =
                members.iter().filter_map(|&k| value(k, compare).map(|v| (x(k), v))).collect();
            if !points.is_empty() {
                curves.push(Curve { label: format!("{label} ({compare})"), points, errors: None });
            }
        }
    }
    if curves.is_empty() {
        return None;
    }
    Some(OwnedChart {
        title: spec.title.clone().unwrap_or_else(|| format!("{} vs {}", spec.y, spec.x)),
        x_label: spec.x_label.clone().unwrap_or_else(|| spec.x.clone()),
        y_label: spec.y_label.clone().unwrap_or_else(|| spec.y.clone()),
        log_x: spec.log_x,
        log_y: spec.log_y,
        curves,
        reference,
    })
}
