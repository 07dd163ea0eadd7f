//! Running a sweep over fields (`Sweep((…))`) and writing its results: each case's own outputs in
//! `OUT/cases/NNN/` (what `dem run` writes for that scene, atomically), its record `OUT/cases/NNN.ron`
//! last (the marker that it is complete: a case without one is run again), then `results.csv` with one
//! row per case (every axis value beside every output, and whether it failed), the charts and
//! `summary.txt`.

use crate::cases::{Outcomes, Provenance, run_cases};
use crate::error::{BatchError, Result};
use crate::shard::Part;
use dem_files::SingleScene;
use dem_files::field_sweep::{BaseKind, ChartSpec, FieldSweep};
use dem_files::laws::{collide, shear_scene};
use dem_output::{Chart, Curve, OutputError, SeriesLabelPosition, draw, message, write_atomically};
use dem_scene::GeneralResult;
use dem_scene::{CollisionResult, ShearCellResult, ShearCellScene};
use dem_shear::Estimate;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What a case gave: named outputs (finite values only).
pub type CaseOutputs = Vec<(String, f64)>;

/// The folder of case `k`'s own outputs.
pub fn case_folder(out: &Path, k: usize) -> PathBuf {
    out.join("cases").join(format!("{k:03}"))
}

/// Runs the sweep (or `part` of it) into `out`; a case with a reason in `refused` (its plan's) is not run
/// but reported as failed with it.
pub fn run(sweep: &FieldSweep, refused: &[Option<String>], out: &Path, part: Option<&Part>) -> Result<()> {
    let start = Instant::now();
    let cases: Vec<(String, usize)> = sweep.cases.iter().enumerate().map(|(k, c)| (c.label.clone(), k)).collect();
    let run = |&k: &usize, report: &(dyn Fn(String) + Sync)| match &refused[k] {
        Some(why) => Err(BatchError::CannotRun(why.clone())),
        None => run_case(sweep, k, out, report),
    };
    if let Some(part) = part {
        return part.report(&run_cases(out, &cases, &part.cases, sweep.one_case_at_a_time, run), out);
    }
    let all: Vec<usize> = (0..cases.len()).collect();
    let outcomes = run_cases(out, &cases, &all, sweep.one_case_at_a_time, run);
    results(sweep, &outcomes, out, &Provenance::Run(start))
}

/// Runs case `k` and writes its own outputs into its folder.
fn run_case(sweep: &FieldSweep, k: usize, out: &Path, report: &(dyn Fn(String) + Sync)) -> Result<CaseOutputs> {
    let folder = case_folder(out, k);
    std::fs::create_dir_all(&folder).map_err(OutputError::io("create", &folder))?;
    let start = Instant::now();
    let scene = sweep.cases[k].scene.as_ref().map_err(|why| BatchError::CannotRun(why.clone()))?;
    match &**scene {
        SingleScene::TwoRodCollision(scene) => {
            let result = collide(scene, &mut |_, _| {})?;
            let title = format!("Energy history, {} (COR {:.3})", sweep.cases[k].label, result.cor);
            crate::collision_run::write_collision(&folder, &result, start.elapsed().as_secs_f64(), &title)?;
            Ok(collision_outputs(&result))
        }
        SingleScene::ShearFlow(scene) => {
            // A long case logs its progress (a tenth of its strain at a time) when the log is not a terminal;
            // in a terminal the bar over cases shows the sweep's.
            let plain_log = !std::io::stderr().is_terminal();
            let mut next_tenth = 1;
            let observe = &mut |world: &dem_integrate::World<dem_geometry::ShearedBox>,
                                _: &dyn dem_integrate::Sample| {
                let done = world.time * scene.shear_rate / scene.total_strain;
                report(format!("case {k:03} at {:.0} % of its strain", 100.0 * done));
                if plain_log && done >= 0.1 * f64::from(next_tenth) && next_tenth < 10 {
                    eprintln!(
                        "case {k:03}: {:.0} % of its strain, {:.1} s so far",
                        100.0 * done,
                        start.elapsed().as_secs_f64()
                    );
                    next_tenth = (10.0 * done).floor() as u32 + 1;
                }
            };
            if scene.replicas > 1 {
                let (_, replicas) = crate::replica_run::run_shear_replicas(scene, &folder, &|line| {
                    report(format!("case {k:03}: {line}"));
                })?;
                return Ok(replica_outputs(scene, &replicas));
            }
            let result = shear_scene(scene, observe)?;
            crate::shear_files::write_shear(&folder, &result, start.elapsed().as_secs_f64())?;
            Ok(shear_outputs(scene, &result))
        }
        SingleScene::Scene(scene) => {
            if scene.replicas > 1 {
                let (_, replicas) = crate::general_replicas::run_general_replicas(
                    scene,
                    &sweep.base_origin,
                    &folder,
                    Default::default(),
                    &|line| report(format!("case {k:03}: {line}")),
                )?;
                return Ok(general_replica_outputs(&replicas));
            }
            let plain_log = !std::io::stderr().is_terminal();
            let (result, _) =
                crate::general_run::run_in(scene, &sweep.base_origin, &folder, 0, Default::default(), plain_log)?;
            Ok(general_outputs(&result))
        }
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
        ("broken_bonds", r.broken_bonds as f64),
    ])
}

fn shear_outputs(scene: &ShearCellScene, r: &ShearCellResult) -> CaseOutputs {
    let a = &r.averages;
    let mut outputs = Vec::new();
    let mut estimate = |name: &'static str, e: Estimate| {
        let (_, error, n_eff) = ERROR_NAMES.iter().find(|(n, _, _)| *n == name).expect("named");
        outputs.push((name, e.mean));
        outputs.push((*error, e.error));
        outputs.push((*n_eff, e.effective_samples));
    };
    estimate("tau_star", a.shear_stress);
    estimate("tau_star_kinetic", a.shear_stress_kinetic);
    estimate("tau_star_collisional", a.shear_stress_collisional);
    estimate("p_xx_star", a.normal_stress[0]);
    estimate("p_yy_star", a.normal_stress[1]);
    estimate("p_zz_star", a.normal_stress[2]);
    estimate("pressure_star", a.pressure);
    outputs.push(("unconverged_errors", shear_unconverged(r) as f64));
    outputs.push(("tau_star_halves_sigmas", r.steadiness.shear_stress.difference_in_sigmas()));
    outputs.push(("tau_star_kinetic_halves_sigmas", r.steadiness.shear_stress_kinetic.difference_in_sigmas()));
    if let Some(theory) = scene.kinetic_theory() {
        outputs.push(("lun_tau_star", theory.shear_stress));
        outputs.push(("lun_pressure_star", theory.pressure));
        outputs.push(("lun_temperature_star", theory.temperature));
    }
    outputs.extend([
        ("contact_damping_ratio", r.contact_damping_ratio),
        ("rods", r.rods as f64),
        ("broken_bonds", r.broken_bonds as f64),
        ("time_step_s", r.time_step),
        ("stable_time_step_s", r.stable_time_step),
        ("steps", r.steps as f64),
    ]);
    finite(outputs)
}

/// The outputs of a case with replicas: per output its ensemble mean, standard error (`_error`, the one the
/// charts draw), spread and `chi^2/dof`; then the replica count and replica 0's other outputs.
fn replica_outputs(scene: &ShearCellScene, replicas: &crate::replica_run::ShearReplicas) -> CaseOutputs {
    let mut outputs: Vec<(String, f64)> = vec![("replicas".into(), replicas.runs.len() as f64)];
    for ((name, _, _), e) in crate::replica_run::OUTPUTS.iter().zip(&replicas.ensembles) {
        outputs.extend([
            (name.to_string(), e.mean),
            (format!("{name}_error"), e.error),
            (format!("{name}_spread"), e.spread),
            (format!("{name}_chi2_dof"), e.chi_square_per_dof),
        ]);
    }
    let unconverged: usize = replicas.runs.iter().map(|(_, r)| shear_unconverged(r)).sum();
    outputs.push(("unconverged_errors".into(), unconverged as f64));
    let (_, first) = &replicas.runs[0];
    let per_run = shear_outputs(scene, first);
    let taken = |n: &str| outputs.iter().any(|(o, _)| o == n) || n.ends_with("_n_eff") || n.contains("_halves_");
    let rest: Vec<(String, f64)> = per_run.into_iter().filter(|(n, _)| !taken(n)).collect();
    outputs.extend(rest);
    outputs.retain(|(_, v)| v.is_finite());
    outputs
}

/// How many of a run's estimates have errors that did not converge.
fn shear_unconverged(r: &ShearCellResult) -> usize {
    crate::replica_run::OUTPUTS.iter().filter(|(_, _, of)| !of(&r.averages).converged).count()
}

const ERROR_NAMES: [(&str, &str, &str); 7] = [
    ("tau_star", "tau_star_error", "tau_star_n_eff"),
    ("tau_star_kinetic", "tau_star_kinetic_error", "tau_star_kinetic_n_eff"),
    ("tau_star_collisional", "tau_star_collisional_error", "tau_star_collisional_n_eff"),
    ("p_xx_star", "p_xx_star_error", "p_xx_star_n_eff"),
    ("p_yy_star", "p_yy_star_error", "p_yy_star_n_eff"),
    ("p_zz_star", "p_zz_star_error", "p_zz_star_n_eff"),
    ("pressure_star", "pressure_star_error", "pressure_star_n_eff"),
];

/// The name of a general scene's measurement as an output (`packing fraction` → `packing_fraction`).
pub fn output_name(measurement: &str) -> String {
    measurement.replace(' ', "_").replace(['(', ')'], "")
}

fn general_outputs(r: &GeneralResult) -> CaseOutputs {
    let mut outputs: CaseOutputs = Vec::new();
    let mut unconverged = 0;
    for (name, e) in &r.measured {
        outputs.push((output_name(name), e.mean));
        outputs.push((format!("{}_error", output_name(name)), e.error));
        if e.effective_samples.is_finite() {
            outputs.push((format!("{}_n_eff", output_name(name)), e.effective_samples));
        }
        unconverged += usize::from(!e.converged);
    }
    outputs.push(("unconverged_errors".to_string(), unconverged as f64));
    outputs.extend([
        ("spheres".to_string(), r.spheres as f64),
        ("bodies".to_string(), r.bodies as f64),
        ("broken_bonds".to_string(), r.broken_bonds as f64),
        ("time_step_s".to_string(), r.time_step),
        ("stable_time_step_s".to_string(), r.stable_time_step),
        ("steps".to_string(), r.steps as f64),
    ]);
    outputs.retain(|(_, v)| v.is_finite());
    outputs
}

/// A general case run as replicas: per measurement the ensemble mean, `_error` (the ensemble's), `_spread`
/// and `_chi2_dof`, then the first replica's other outputs.
fn general_replica_outputs(replicas: &crate::general_replicas::GeneralReplicas) -> CaseOutputs {
    let mut outputs: CaseOutputs = vec![("replicas".into(), replicas.runs.len() as f64)];
    for (name, e) in &replicas.ensembles {
        let name = output_name(name);
        outputs.extend([
            (name.clone(), e.mean),
            (format!("{name}_error"), e.error),
            (format!("{name}_spread"), e.spread),
            (format!("{name}_chi2_dof"), e.chi_square_per_dof),
        ]);
    }
    let unconverged: usize =
        replicas.runs.iter().map(|(_, r)| r.measured.iter().filter(|(_, e)| !e.converged).count()).sum();
    outputs.push(("unconverged_errors".into(), unconverged as f64));
    let per_run = general_outputs(&replicas.runs[0].1);
    let taken = |n: &str| outputs.iter().any(|(o, _)| o == n) || n.ends_with("_n_eff");
    let rest: Vec<(String, f64)> = per_run.into_iter().filter(|(n, _)| !taken(n)).collect();
    outputs.extend(rest);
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
        let (_, Ok((outputs, wall))) = &outcomes.cases[k] else { return None };
        if name == "wall_s" {
            return Some(*wall);
        }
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
            return Err(BatchError::Refused(format!(
                "chart `{}`: no case gave the output `{}`; the outputs are `{}`",
                spec.file,
                spec.y,
                names.join("`, `")
            )));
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
            Err(e) => format!("FAILED: {}", message(e)),
        };
        text += &format!("  {k:03} {}: {shown}{}\n", case.label, case_warnings(&|name| value(k, name)));
    }
    if names.iter().any(|n| n.ends_with("_n_eff")) {
        text += &format!("{}\n", dem_shear::statistics::ESTIMATOR);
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

/// The warnings of one case's outputs: errors that have not converged, and an averaging window whose halves
/// differ by more than [`dem_shear::stationarity::DRIFT_SIGMAS`].
fn case_warnings(value: &dyn Fn(&str) -> Option<f64>) -> String {
    let mut text = String::new();
    if let Some(n) = value("unconverged_errors").filter(|n| *n > 0.0) {
        text += &format!(" [warning: {n} errors not converged, likely too small]");
    }
    if let Some(replicas) = value("replicas").filter(|r| *r >= 2.0) {
        let dof = replicas as usize - 1;
        let limit = dem_shear::blocking::chi_square_quantile_99(dof) / dof as f64;
        for name in ["tau_star", "tau_star_kinetic"] {
            if let Some(chi) = value(&format!("{name}_chi2_dof")).filter(|c| *c > limit) {
                text += &format!(" [warning: {name}'s replicas scatter beyond their own errors, chi2/dof {chi:.2}]");
            }
        }
    }
    for name in ["tau_star_halves_sigmas", "tau_star_kinetic_halves_sigmas"] {
        if let Some(z) = value(name).filter(|z| z.abs() > dem_shear::stationarity::DRIFT_SIGMAS) {
            let output = name.trim_end_matches("_halves_sigmas");
            text += &format!(" [warning: {output} differs between the window's halves by {z:+.1} sigma]");
        }
    }
    text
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
    fn draw(self, path: &Path) -> dem_output::Result<()> {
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

/// The chart `spec` of the finished cases: `y` (or, with `error_against`, its relative error against that
/// case) against `x` — the numeric values of an axis, or an output such as `wall_s` — one curve per value of
/// `curves` (in order of first appearance), with error bars where `y_error` is an output, a curve per value
/// for `compare`, and with `pareto` the front of the points no other point beats in both x and y. Against an
/// axis, the first case that does not set it but gives `y` (rigid rods in a sweep over bond stiffness) is a
/// horizontal reference line. `None` when nothing can be drawn.
fn chart(sweep: &FieldSweep, spec: &ChartSpec, value: &dyn Fn(usize, &str) -> Option<f64>) -> Option<OwnedChart> {
    let axis = |path: &str| sweep.axes.iter().position(|a| a == path);
    let x_axis = axis(&spec.x);
    let curve_axis = spec.curves.as_deref().and_then(axis);
    let error_name = format!("{}_error", spec.y);
    let x_of = |k: usize| match x_axis {
        Some(a) => sweep.cases[k].number(a),
        None => value(k, &spec.x),
    };
    // The reference of case k's curve: the listed case with the same value of `curves`, else the first listed.
    let curve_value = |k: usize| curve_axis.and_then(|c| sweep.cases[k].values[c].clone());
    let reference_of = |k: usize| -> Option<usize> {
        let first = *spec.error_against.first()?;
        Some(spec.error_against.iter().copied().find(|&r| curve_value(r) == curve_value(k)).unwrap_or(first))
    };
    // What is drawn for case k: y and its uncertainty, or the relative error against its reference case and
    // the uncertainty of that difference (the two cases' errors in quadrature).
    let y_of = |k: usize| -> Option<(f64, Option<f64>)> {
        let (y, e) = (value(k, &spec.y)?, value(k, &error_name));
        let Some(r) = reference_of(k) else { return Some((y, e)) };
        if spec.error_against.contains(&k) {
            return None;
        }
        let (y_ref, e_ref) = (value(r, &spec.y)?, value(r, &error_name));
        let scale = y_ref.abs();
        let error = match (e, e_ref) {
            (Some(e), Some(e_ref)) => Some(e.hypot(e_ref) / scale),
            _ => None,
        };
        Some(((y - y_ref).abs() / scale, error))
    };
    let drawable =
        |x: f64, y: f64| x.is_finite() && y.is_finite() && (!spec.log_x || x > 0.0) && (!spec.log_y || y > 0.0);
    let mut groups: Vec<(String, Vec<usize>)> = Vec::new();
    let mut level = None;
    for (k, case) in sweep.cases.iter().enumerate() {
        let Some((y, e)) = y_of(k) else { continue };
        if let Some(a) = x_axis
            && case.values[a].is_none()
        {
            if level.is_none() && spec.error_against.is_empty() {
                let label = match e {
                    Some(e) => format!("{}: {y:.4} ± {e:.4}", case.label),
                    None => format!("{}: {y:.4}", case.label),
                };
                level = Some((label, y));
            }
            continue;
        }
        if !x_of(k).is_some_and(|x| drawable(x, y)) {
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
    let x = |k: usize| x_of(k).expect("drawable");
    let mut curves = Vec::new();
    let mut all_points = Vec::new();
    for (label, mut members) in groups {
        members.sort_by(|&a, &b| x(a).total_cmp(&x(b)));
        let drawn: Vec<(f64, (f64, Option<f64>))> = members.iter().map(|&k| (x(k), y_of(k).expect("has y"))).collect();
        let points: Vec<(f64, f64)> = drawn.iter().map(|(x, (y, _))| (*x, *y)).collect();
        all_points.extend(points.iter().copied());
        let errors: Option<Vec<f64>> = drawn.iter().map(|(_, (_, e))| *e).collect();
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
    if spec.pareto {
        curves.push(Curve {
            label: "Pareto front (no case both cheaper and closer)".into(),
            points: pareto_front(all_points),
            errors: None,
        });
    }
    let cases: Vec<String> = spec.error_against.iter().map(|r| format!("{r:03}")).collect();
    let y_name = match cases.as_slice() {
        [] => spec.y.clone(),
        [r] => format!("|{y} - {y}[case {r}]| / |{y}[case {r}]|", y = spec.y),
        _ => format!("|{y} - {y}_ref| / |{y}_ref| (ref: case {} of each curve)", cases.join(" or "), y = spec.y),
    };
    Some(OwnedChart {
        title: spec.title.clone().unwrap_or_else(|| format!("{y_name} vs {}", spec.x)),
        x_label: spec.x_label.clone().unwrap_or_else(|| spec.x.clone()),
        y_label: spec.y_label.clone().unwrap_or(y_name),
        log_x: spec.log_x,
        log_y: spec.log_y,
        curves,
        reference: level,
    })
}

/// The points of `points` that no other point beats in both coordinates (lower x and lower y), in
/// increasing x: the cheapest way to each accuracy.
pub fn pareto_front(mut points: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    points.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut front: Vec<(f64, f64)> = Vec::new();
    for p in points {
        if front.last().is_none_or(|last| p.1 < last.1) {
            front.push(p);
        }
    }
    front
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn the_front_keeps_the_cheapest_point_of_each_accuracy() {
        let points = vec![(1.0, 0.5), (2.0, 0.6), (2.0, 0.1), (3.0, 0.2), (4.0, 0.01), (0.5, 0.9)];
        assert_eq!(pareto_front(points), vec![(0.5, 0.9), (1.0, 0.5), (2.0, 0.1), (4.0, 0.01)]);
    }

    proptest! {
        /// No point of the front is beaten by any point in both coordinates, and every point left out is
        /// beaten by (or equal to) a point of the front.
        #[test]
        fn the_front_is_exactly_the_undominated_points(points in prop::collection::vec((0.0..10.0_f64, 0.0..10.0_f64), 0..40)) {
            let front = pareto_front(points.clone());
            let beats = |a: &(f64, f64), b: &(f64, f64)| a.0 <= b.0 && a.1 <= b.1 && a != b;
            for f in &front {
                prop_assert!(!points.iter().any(|p| beats(p, f)), "{:?} is beaten", f);
            }
            for p in &points {
                prop_assert!(front.iter().any(|f| beats(f, p) || f == p), "{:?} is neither on nor behind the front", p);
            }
        }
    }
}
