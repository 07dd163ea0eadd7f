//! Sweep files over any field of any scene (`Sweep((…))`): a base scene, blocks of cases that set values
//! at paths into it (combined as a grid or zipped), and the charts to draw. Every case is built and read
//! by the scene's own parser, validated and planned before any work; a misspelt path or a value of the
//! wrong type or out of range refuses the sweep with the file, line and column of what is wrong. A
//! combination of valid values that does not make a runnable scene (a grid cannot leave it out) is that
//! case's failure, with its block's position: `dem check` refuses the file for it, `dem sweep` runs the
//! other cases and reports it with them.
//!
//! ```ron
//! Sweep((
//!     base: ShearFlow((…)),            // or "scene.ron", read relative to this file
//!     cases: [
//!         Grid([                        // every combination, the last axis fastest
//!             ("model.Flexible.damping_ratio", [0.0, 0.676]),
//!             ("model.Flexible.youngs_modulus", [1.0e6, 1.0e8]),
//!         ]),
//!         Zip([("model", [Rigid])]),    // the i-th values together
//!     ],
//!     charts: [(file: "tau", y: "tau_star", x: "model.Flexible.youngs_modulus",
//!               curves: Some("model.Flexible.damping_ratio"), log_x: true)],
//! ))
//! ```

use crate::error::{FileError, Result};
use crate::ron_tree::{self, Kind, Node, Span};
use crate::scene::{SingleScene, folder_of, parse_scene};

/// A sweep over fields of a base scene.
#[derive(Clone, Debug)]
pub struct FieldSweep {
    /// The file the base was written in (its relative paths are read from its folder).
    pub base_origin: String,
    /// Which scene kind the base is.
    pub kind: BaseKind,
    /// Every axis path, in order of first appearance.
    pub axes: Vec<String>,
    /// The cases, in order.
    pub cases: Vec<SweepCase>,
    /// The charts of the results.
    pub charts: Vec<ChartSpec>,
    /// Run one case at a time (each with every thread), so that their wall times are comparable; by default
    /// the cases run side by side.
    pub one_case_at_a_time: bool,
}

/// The scene kind of a sweep's base.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseKind {
    /// `TwoRodCollision`.
    Collision,
    /// `ShearFlow`.
    Shear,
    /// `Scene` (general).
    General,
}

impl BaseKind {
    /// The outputs a case of this kind gives (a general scene adds its measurements).
    pub fn outputs(self) -> &'static [&'static str] {
        match self {
            BaseKind::Collision => &[
                "cor",
                "cor_first_episode",
                "episodes",
                "contact_damping_ratio",
                "time_step_s",
                "stable_time_step_s",
                "steps",
                "max_sideways_velocity",
                "broken_bonds",
            ],
            BaseKind::Shear => &[
                "replicas",
                "tau_star",
                "tau_star_error",
                "tau_star_n_eff",
                "tau_star_spread",
                "tau_star_chi2_dof",
                "tau_star_kinetic",
                "tau_star_kinetic_error",
                "tau_star_kinetic_n_eff",
                "tau_star_kinetic_spread",
                "tau_star_kinetic_chi2_dof",
                "tau_star_collisional",
                "tau_star_collisional_error",
                "tau_star_collisional_n_eff",
                "tau_star_collisional_spread",
                "tau_star_collisional_chi2_dof",
                "p_xx_star",
                "p_xx_star_error",
                "p_xx_star_n_eff",
                "p_xx_star_spread",
                "p_xx_star_chi2_dof",
                "p_yy_star",
                "p_yy_star_error",
                "p_yy_star_n_eff",
                "p_yy_star_spread",
                "p_yy_star_chi2_dof",
                "p_zz_star",
                "p_zz_star_error",
                "p_zz_star_n_eff",
                "p_zz_star_spread",
                "p_zz_star_chi2_dof",
                "pressure_star",
                "pressure_star_error",
                "pressure_star_n_eff",
                "pressure_star_spread",
                "pressure_star_chi2_dof",
                "unconverged_errors",
                "tau_star_halves_sigmas",
                "tau_star_kinetic_halves_sigmas",
                "lun_tau_star",
                "lun_pressure_star",
                "lun_temperature_star",
                "contact_damping_ratio",
                "rods",
                "broken_bonds",
                "time_step_s",
                "stable_time_step_s",
                "steps",
            ],
            BaseKind::General => &[
                "unconverged_errors",
                "spheres",
                "bodies",
                "broken_bonds",
                "time_step_s",
                "stable_time_step_s",
                "steps",
            ],
        }
    }
}

/// One case: the values it sets and the scene they make.
#[derive(Clone, Debug)]
pub struct SweepCase {
    /// `path = value, …`.
    pub label: String,
    /// Per axis (in [`FieldSweep::axes`] order), the value this case sets, as RON.
    pub values: Vec<Option<String>>,
    /// The scene, or why the values of this case do not make one (each value alone does).
    pub scene: Result<Box<SingleScene>, String>,
    /// The scene as RON text (what its plan's errors refer to).
    pub text: String,
    /// Where the case's block is in the sweep file, `file:line:column`.
    pub at: String,
}

impl SweepCase {
    /// The value of axis `axis` as a number, if this case sets it to one.
    pub fn number(&self, axis: usize) -> Option<f64> {
        self.values[axis].as_deref().and_then(|v| v.replace('_', "").parse().ok())
    }
}

/// A chart of the results: output `y` (or its error against a reference case) against axis or output `x`,
/// one curve per value of axis `curves`.
#[derive(Clone, Debug, PartialEq)]
pub struct ChartSpec {
    /// File name under the output folder, without `.svg`.
    pub file: String,
    /// The output on the y axis.
    pub y: String,
    /// The axis path (numeric values) or the output (`wall_s`, `steps`, …) on the x axis.
    pub x: String,
    /// Draw `|y - y_ref| / |y_ref|` instead of `y`, against the case of this list with the curve's value of
    /// `curves` (the first listed where none has it); the reference cases themselves are left out.
    pub error_against: Vec<usize>,
    /// Mark the Pareto front: the points no other point beats in both x and y.
    pub pareto: bool,
    /// The axis whose values make the curves (one curve without).
    pub curves: Option<String>,
    /// Another output drawn beside each curve (a theory's prediction), one curve per value.
    pub compare: Option<String>,
    /// Title (default: `y vs x`).
    pub title: Option<String>,
    /// Axis labels (default: the names).
    pub x_label: Option<String>,
    /// Axis labels (default: the names).
    pub y_label: Option<String>,
    /// Logarithmic axes.
    pub log_x: bool,
    /// Logarithmic axes.
    pub log_y: bool,
}

/// `file:line:column: message` at `span` of `text`.
fn at(text: &str, origin: &str, span: Span, message: impl std::fmt::Display) -> FileError {
    let (line, column) = span.line_column(text);
    FileError::at(origin, line, column, message.to_string())
}

/// Whether `text` is a sweep over fields (its value is `Sweep(…)`); its tree if so.
pub fn detect(text: &str) -> Option<Result<Node, ron_tree::SyntaxError>> {
    match ron_tree::parse(text) {
        Ok(node) => (node.name() == Some("Sweep")).then_some(Ok(node)),
        // A syntax error is this parser's to report only if the file says it is a sweep.
        Err(e) => {
            let stripped = text.lines().filter(|l| !l.trim_start().starts_with("//")).collect::<Vec<_>>().join("\n");
            stripped.trim_start().starts_with("Sweep").then_some(Err(e))
        }
    }
}

/// The fields of `Sweep((…))` or `Sweep(…)`.
fn sweep_fields(root: &Node) -> Option<&[(String, Node)]> {
    match &root.kind {
        Kind::Struct(_, fields) => Some(fields),
        Kind::Tuple(_, items) if items.len() == 1 => match &items[0].kind {
            Kind::Struct(None, fields) => Some(fields),
            _ => None,
        },
        _ => None,
    }
}

/// The boolean field `name` (`false` when absent), refused at its position unless `true` or `false`.
fn flag(text: &str, origin: &str, name: &str, value: Option<&Node>) -> Result<bool> {
    match value.map(|v| (v, v.ident())) {
        None => Ok(false),
        Some((_, Some("true"))) => Ok(true),
        Some((_, Some("false"))) => Ok(false),
        Some((v, _)) => Err(at(text, origin, v.span, format!("`{name}` is `true` or `false`"))),
    }
}

/// The scene struct inside a base `Kind((…))`, where paths start.
fn scene_struct(base: &mut Node) -> &mut Node {
    if !matches!(&base.kind, Kind::Tuple(_, items) if items.len() == 1) {
        return base;
    }
    match &mut base.kind {
        Kind::Tuple(_, items) => &mut items[0],
        _ => unreachable!("checked"),
    }
}

/// Reads a sweep over fields from `text` (read from `origin`), its tree `root`.
pub fn parse(text: &str, origin: &str, root: &Node) -> Result<FieldSweep> {
    let fields = sweep_fields(root)
        .ok_or_else(|| at(text, origin, root.span, "a sweep is `Sweep((base: …, cases: [...], charts: [...]))`"))?;
    for (name, value) in fields {
        if !["base", "cases", "charts", "one_case_at_a_time"].contains(&name.as_str()) {
            return Err(at(
                text,
                origin,
                value.span,
                format!("unknown field `{name}`, expected `base`, `cases`, `charts` or `one_case_at_a_time`"),
            ));
        }
    }
    let field = |name: &str| fields.iter().find(|(n, _)| n == name).map(|(_, v)| v);
    let missing = |name: &str| at(text, origin, root.span, format!("the sweep has no `{name}`"));
    let base_node = field("base").ok_or_else(|| missing("base"))?;
    let (base, base_origin, kind) = base_scene(text, origin, base_node)?;

    let blocks = field("cases").ok_or_else(|| missing("cases"))?;
    let Kind::List(blocks) = &blocks.kind else {
        return Err(at(text, origin, blocks.span, "`cases` is a list of blocks: `[Grid([...]), Zip([...])]`"));
    };
    if blocks.is_empty() {
        return Err(at(
            text,
            origin,
            field("cases").expect("present").span,
            "`cases` is empty: list at least one block",
        ));
    }
    let mut axes: Vec<String> = Vec::new();
    let mut cases = Vec::new();
    for block in blocks {
        for assignment in block_cases(text, origin, &base, block)? {
            let mut scene = base.clone();
            let mut values = Vec::new();
            let mut label = Vec::new();
            for (path, value) in &assignment {
                ron_tree::set(scene_struct(&mut scene), path, (*value).clone())?;
                let axis = axes.iter().position(|a| a == path).unwrap_or_else(|| {
                    axes.push(path.clone());
                    axes.len() - 1
                });
                values.push((axis, value.to_string()));
                label.push(format!("{path} = {value}"));
            }
            let label = label.join(", ");
            let scene_text = scene.to_string();
            let (line, column) = block.span.line_column(text);
            let case_at = format!("{origin}:{line}:{column}");
            // Each value was valid on its own (checked above); a combination that is not is this case's
            // failure, reported with the others' results (a grid cannot leave a combination out).
            let parsed = parse_case(&scene_text)
                .map(Box::new)
                .map_err(|e| format!("{case_at}: case {:03} ({label}) is not a valid scene: {e}", cases.len()));
            cases.push((label, values, parsed, scene_text, case_at));
        }
    }
    let cases: Vec<SweepCase> = cases
        .into_iter()
        .map(|(label, set, scene, text, at)| {
            let mut values = vec![None; axes.len()];
            for (axis, value) in set {
                values[axis] = Some(value);
            }
            SweepCase { label, values, scene, text, at }
        })
        .collect();
    let charts = match field("charts") {
        None => Vec::new(),
        Some(node) => charts(text, origin, node, &axes, kind, cases.len())?,
    };
    let one_case_at_a_time = flag(text, origin, "one_case_at_a_time", field("one_case_at_a_time"))?;
    Ok(FieldSweep { base_origin, kind, axes, cases, charts, one_case_at_a_time })
}

/// The base scene's tree, the file it was written in, and its kind: written inline, or named as a file
/// relative to the sweep's folder. The base alone must be a valid scene (its errors at its own lines).
fn base_scene(text: &str, origin: &str, node: &Node) -> Result<(Node, String, BaseKind)> {
    let (tree, base_text, base_origin) = match node.string() {
        Some(file) => {
            let path = folder_of(origin).join(file);
            let base_origin = path.display().to_string();
            let base_text = std::fs::read_to_string(&path)
                .map_err(|e| at(text, origin, node.span, format!("cannot read the base scene {base_origin}: {e}")))?;
            let tree = ron_tree::parse(&base_text)
                .map_err(|e| at(&base_text, &base_origin, Span { start: e.at, end: e.at }, &e.message))?;
            (tree, base_text, base_origin)
        }
        None => {
            // The base's own errors are reported at their lines in the sweep file: everything else is blanked.
            let masked: String = text
                .char_indices()
                .map(|(i, c)| if (node.span.start..node.span.end).contains(&i) || c == '\n' { c } else { ' ' })
                .collect();
            (node.clone(), masked, origin.to_string())
        }
    };
    let kind = match tree.name() {
        Some("TwoRodCollision") => BaseKind::Collision,
        Some("ShearFlow") => BaseKind::Shear,
        Some("Scene") => BaseKind::General,
        _ => {
            return Err(at(
                text,
                origin,
                node.span,
                "the base is one scene, `TwoRodCollision((…))`, `ShearFlow((…))` or `Scene((…))`, or the name of a \
                 file holding one",
            ));
        }
    };
    parse_scene(&base_text, &base_origin)?;
    Ok((tree, base_origin, kind))
}

/// Reads the case text of a sweep: the scene's parser's message, without the position in the generated
/// text (it means nothing to the user: the caller says where the case is written).
fn parse_case(scene_text: &str) -> Result<SingleScene, String> {
    parse_scene(scene_text, "\u{1}").map_err(|e| {
        let message = dem_output::message(&e);
        let rest = message.strip_prefix('\u{1}').unwrap_or(&message);
        let rest = rest.trim_start_matches(|c: char| c == ':' || c.is_ascii_digit());
        rest.trim_start().to_string()
    })
}

/// The assignments `(path, value)` of each case of `block`, each path and value checked on the base alone
/// first, so that a bad one is reported at its own position.
fn block_cases<'a>(text: &str, origin: &str, base: &Node, block: &'a Node) -> Result<Vec<Vec<(String, &'a Node)>>> {
    let shape = "a block is `Grid([(\"path\", [values…]), …])` or `Zip([…])`";
    let (combine, axes) = match &block.kind {
        Kind::Tuple(Some(name), items) if (name == "Grid" || name == "Zip") && items.len() == 1 => {
            (name.as_str(), &items[0])
        }
        _ => return Err(at(text, origin, block.span, shape)),
    };
    let Kind::List(axes) = &axes.kind else { return Err(at(text, origin, axes.span, shape)) };
    if axes.is_empty() {
        return Err(at(text, origin, block.span, format!("this {combine} has no axis: {shape}")));
    }
    let mut columns: Vec<(String, &[Node])> = Vec::new();
    for axis in axes {
        let form = "an axis is `(\"path.to.field\", [value, …])`";
        let Kind::Tuple(None, parts) = &axis.kind else { return Err(at(text, origin, axis.span, form)) };
        let [path_node, values_node] = parts.as_slice() else { return Err(at(text, origin, axis.span, form)) };
        let path = path_node.string().ok_or_else(|| at(text, origin, path_node.span, form))?;
        let Kind::List(values) = &values_node.kind else { return Err(at(text, origin, values_node.span, form)) };
        if values.is_empty() {
            return Err(at(text, origin, values_node.span, format!("`{path}` lists no value: give at least one")));
        }
        for value in values {
            let mut scene = base.clone();
            ron_tree::set(scene_struct(&mut scene), path, value.clone())
                .map_err(|e| at(text, origin, path_node.span, format!("`{path}`: {e}")))?;
            // A misspelt last field is added by `set` and refused by the scene's parser: at the path.
            parse_case(&scene.to_string()).map_err(|e| {
                let span = if e.contains("Unexpected field") || e.contains("unknown field") {
                    path_node.span
                } else {
                    value.span
                };
                at(text, origin, span, format!("`{path}` = {value}: {e}"))
            })?;
        }
        columns.push((path.to_string(), values));
    }
    let mut cases: Vec<Vec<(String, &Node)>> = Vec::new();
    if combine == "Zip" {
        let length = columns[0].1.len();
        if let Some((path, values)) = columns.iter().find(|(_, v)| v.len() != length) {
            let message = format!(
                "a Zip takes the i-th value of every axis together, but `{path}` lists {} values and `{}` {length}",
                values.len(),
                columns[0].0
            );
            return Err(at(text, origin, block.span, message));
        }
        for i in 0..length {
            cases.push(columns.iter().map(|(path, values)| (path.clone(), &values[i])).collect());
        }
    } else {
        cases.push(Vec::new());
        for (path, values) in &columns {
            cases = cases
                .into_iter()
                .flat_map(|case| {
                    values.iter().map(move |v| {
                        let mut next = case.clone();
                        next.push((path.clone(), v));
                        next
                    })
                })
                .collect();
        }
    }
    Ok(cases)
}

/// The chart specifications of `node`.
fn charts(
    text: &str,
    origin: &str,
    node: &Node,
    axes: &[String],
    kind: BaseKind,
    cases: usize,
) -> Result<Vec<ChartSpec>> {
    let form = "`charts` is a list of `(file: \"name\", y: \"output\", x: \"axis path\", …)`";
    let Kind::List(items) = &node.kind else { return Err(at(text, origin, node.span, form)) };
    let mut specs = Vec::new();
    for item in items {
        let Kind::Struct(None, fields) = &item.kind else { return Err(at(text, origin, item.span, form)) };
        let known = [
            "file",
            "y",
            "x",
            "curves",
            "compare",
            "error_against",
            "pareto",
            "title",
            "x_label",
            "y_label",
            "log_x",
            "log_y",
        ];
        for (name, value) in fields {
            if !known.contains(&name.as_str()) {
                let message = format!("unknown chart field `{name}`, expected one of `{}`", known.join("`, `"));
                return Err(at(text, origin, value.span, message));
            }
        }
        let get = |name: &str| fields.iter().find(|(n, _)| n == name).map(|(_, v)| v);
        let string = |name: &str| -> Result<Option<String>> {
            let Some(value) = get(name) else { return Ok(None) };
            let inner = match &value.kind {
                Kind::Tuple(Some(some), items) if some == "Some" && items.len() == 1 => &items[0],
                Kind::Atom(a) if a == "None" => return Ok(None),
                _ => value,
            };
            match inner.string() {
                Some(s) => Ok(Some(s.to_string())),
                None => Err(at(text, origin, value.span, format!("`{name}` is a string"))),
            }
        };
        let flag = |name: &str| flag(text, origin, name, get(name));
        let required = |name: &str| -> Result<String> {
            string(name)?.ok_or_else(|| at(text, origin, item.span, format!("a chart needs `{name}`")))
        };
        let file = required("file")?;
        if file.is_empty()
            || !file.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '-' || c == '.')
            || file.starts_with('.')
        {
            let span = get("file").expect("present").span;
            return Err(at(
                text,
                origin,
                span,
                format!("`file` is `{file}`: use letters, digits, `_`, `-` and `.` only"),
            ));
        }
        // `error_against: 3`, `Some(3)` or `[0, 16]`: case indices.
        let error_against = match get("error_against") {
            None => Vec::new(),
            Some(value) => {
                let inner = match &value.kind {
                    Kind::Tuple(Some(some), items) if some == "Some" && items.len() == 1 => &items[0],
                    _ => value,
                };
                let listed: Vec<&Node> = match &inner.kind {
                    Kind::List(items) => items.iter().collect(),
                    Kind::Atom(a) if a == "None" => Vec::new(),
                    _ => vec![inner],
                };
                let mut indices = Vec::new();
                for node in listed {
                    match node.to_string().parse::<usize>() {
                        Ok(k) if k < cases => indices.push(k),
                        _ => {
                            let message = format!(
                                "`error_against` lists case indices, 0 to {}, but has `{node}`",
                                cases.saturating_sub(1)
                            );
                            return Err(at(text, origin, node.span, message));
                        }
                    }
                }
                indices
            }
        };
        let spec = ChartSpec {
            y: required("y")?,
            x: required("x")?,
            error_against,
            pareto: flag("pareto")?,
            curves: string("curves")?,
            compare: string("compare")?,
            title: string("title")?,
            x_label: string("x_label")?,
            y_label: string("y_label")?,
            log_x: flag("log_x")?,
            log_y: flag("log_y")?,
            file,
        };
        let is_output = |name: &str| kind == BaseKind::General || name == "wall_s" || kind.outputs().contains(&name);
        for (name, path) in [("x", Some(&spec.x)), ("curves", spec.curves.as_ref())] {
            if let Some(path) = path
                && !axes.contains(path)
                && !(name == "x" && is_output(path))
            {
                let span = get(name).expect("present").span;
                let message =
                    format!("`{name}` is `{path}`, which no block sets; the axes are `{}`", axes.join("`, `"));
                return Err(at(text, origin, span, message));
            }
        }
        if kind != BaseKind::General {
            for (name, output) in [("y", Some(&spec.y)), ("compare", spec.compare.as_ref())] {
                if let Some(output) = output
                    && !is_output(output)
                {
                    let span = get(name).expect("present").span;
                    let message = format!(
                        "`{name}` is `{output}`, which is not an output; the outputs are `{}`",
                        kind.outputs().join("`, `")
                    );
                    return Err(at(text, origin, span, message));
                }
            }
        }
        specs.push(spec);
    }
    Ok(specs)
}

/// Refuses a case's plan error with where the case is written.
pub fn case_error(case: &SweepCase, k: usize, error: &FileError) -> FileError {
    let message = dem_output::message(error);
    let rest = message.strip_prefix("case").unwrap_or(&message);
    let rest = rest.trim_start_matches(|c: char| c == ':' || c.is_ascii_digit()).trim_start();
    FileError::Case { at: case.at.clone(), index: k, label: case.label.clone(), message: rest.to_string() }
}
