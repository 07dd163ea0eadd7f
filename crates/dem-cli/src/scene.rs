//! Scene files: RON with serde, unknown fields rejected, every value validated before any work. Errors
//! name the file, the line and column, and what would be valid.

use anyhow::{Context, Result};
use dem_scene::{CollisionScene, ShearCellScene};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The scene kinds a file can hold.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum SceneFile {
    /// One two-rod collision.
    TwoRodCollision(CollisionScene),
    /// Simple shear flow in a Lees–Edwards cell.
    ShearFlow(ShearCellScene),
    /// A general scene: rods from generators, walls, gravity (`dem-scene`).
    Scene(dem_scene::GeneralScene),
    /// A sweep over any fields of a base scene (`Sweep((…))`, read by [`crate::field_sweep`], not serde).
    #[serde(skip)]
    Sweep(crate::field_sweep::FieldSweep),
}

impl SceneFile {
    /// Whether the file holds a sweep (many scenes) rather than one scene.
    pub fn is_sweep(&self) -> bool {
        matches!(self, SceneFile::Sweep(_))
    }
}

/// The embedded default scene: the two-rod collision of `configs/two_rod_collision.ron`.
pub const DEFAULT_SCENE: &str = include_str!("../../../configs/two_rod_collision.ron");

/// Parses and validates `text` read from `origin` (a UTF-8 byte-order mark is skipped).
pub fn parse(text: &str, origin: &str) -> Result<SceneFile> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    match crate::field_sweep::detect(text) {
        Some(Ok(root)) => return Ok(SceneFile::Sweep(crate::field_sweep::parse(text, origin, &root)?)),
        Some(Err(e)) => {
            let (line, column) = crate::ron_tree::Span { start: e.at, end: e.at }.line_column(text);
            anyhow::bail!("{origin}:{line}:{column}: {}", e.message);
        }
        None => {}
    }
    // Optional sections may be written without `Some(…)`: `contact_law: (normal: Hertz, …)`.
    let options = ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    let scene: SceneFile = options.from_str(text).map_err(|e| {
        let first = text.lines().map(str::trim_start).find(|l| !l.is_empty() && !l.starts_with("//")).unwrap_or("");
        if let Some(kind) = ["CollisionSweep", "ShearSweep"].into_iter().find(|k| first.starts_with(k)) {
            anyhow::anyhow!(
                "{origin}: `{kind}` is now written as a sweep over fields, `Sweep((base: …, cases: [Grid([…])]))`: see \
                 configs/fig3_cor_sweep.ron and configs/fig5_shear_sweep.ron, which are the two former grids"
            )
        } else if text.trim_start().starts_with("ShearFlow") && text.contains("stable_time_step:") {
            anyhow::anyhow!(
                "{origin} is a checkpoint, not a scene file: continue it with `dem run --resume {origin} --out DIR`"
            )
        } else {
            syntax_error(text, origin, &e)
        }
    })?;
    // A `contact_law` sets the material's damping ratio and friction (its parameters replace them).
    let scene = match scene {
        SceneFile::TwoRodCollision(s) => SceneFile::TwoRodCollision(s.normalized()),
        SceneFile::ShearFlow(s) => SceneFile::ShearFlow(s.normalized()),
        SceneFile::Scene(s) => SceneFile::Scene(s.normalized()),
        SceneFile::Sweep(_) => unreachable!("read above"),
    };
    let check =
        |scene: &CollisionScene| -> Result<()> { scene.validate().map_err(|e| locate(text, origin, e.field(), &e)) };
    let check_shear =
        |scene: &ShearCellScene| -> Result<()> { scene.validate().map_err(|e| locate(text, origin, e.field(), &e)) };
    match &scene {
        SceneFile::TwoRodCollision(scene) => check(scene)?,
        SceneFile::ShearFlow(scene) => check_shear(scene)?,
        SceneFile::Sweep(_) => unreachable!("read above"),
        SceneFile::Scene(scene) => scene.validate().map_err(|e| locate(text, origin, Some(e.field()), &e))?,
    }
    Ok(scene)
}

/// A RON error with the file, line and column, and the field it is in where the line names one
/// (`seed: -1` gives `Integer is out of bounds` without saying where; this adds `(in field `seed`)`).
pub fn syntax_error(text: &str, origin: &str, e: &ron::error::SpannedError) -> anyhow::Error {
    let (line, col) = (e.span.start.line, e.span.start.col);
    let field = text.lines().nth(line.saturating_sub(1)).and_then(|l| {
        let before: String = l.chars().take(col.saturating_sub(1)).collect();
        let name_end = before.rfind(':')?;
        let name: String = before[..name_end]
            .chars()
            .rev()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect();
        (!name.is_empty()).then_some(name)
    });
    match field {
        Some(name) if !e.code.to_string().contains(&format!("`{name}`")) => {
            anyhow::anyhow!("{origin}:{line}:{col}: {} (in field `{name}`)", e.code)
        }
        _ => anyhow::anyhow!("{origin}:{line}:{col}: {}", e.code),
    }
}

/// Reads a file as text, with its name for messages.
pub fn read(path: &Path) -> Result<(String, String)> {
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    Ok((text, path.display().to_string()))
}

/// Reads, parses and validates a scene file.
pub fn load(path: &Path) -> Result<SceneFile> {
    let (text, origin) = read(path)?;
    parse(&text, &origin)
}

/// Reads, parses, validates and plans a scene file: every check made before a first step.
pub fn load_planned(path: &Path) -> Result<(SceneFile, crate::plan::FilePlan)> {
    let (text, origin) = read(path)?;
    let file = parse(&text, &origin)?;
    let plan = crate::plan::plan(&file, &text, &origin)?;
    Ok((file, plan))
}

/// Adds the file, line and column of the offending `field` (or, where the file does not spell it out, of
/// its nearest enclosing field: `box_edges` for `box_edges.x`) to a validation error.
/// A path with an item's index (`walls.2.shape`) is found in the parsed tree, so that it points at that item.
pub fn locate(text: &str, origin: &str, field: Option<String>, error: &dyn std::fmt::Display) -> anyhow::Error {
    let root = crate::ron_tree::parse(text).ok();
    let in_tree = |path: &str| {
        let span = crate::ron_tree::find(root.as_ref()?, path)?;
        Some(span.line_column(text))
    };
    // The longest part of the path the tree holds (the field, else the item or section it is in); a path
    // the tree does not hold at all (a field named apart from its section) by the text.
    let position = field.as_deref().and_then(|field| {
        let parts: Vec<&str> = field.split('.').collect();
        let prefixes = || (1..=parts.len()).rev().map(|n| parts[..n].join("."));
        prefixes().find_map(|p| in_tree(&p)).or_else(|| prefixes().find_map(|p| find_field(text, &p)))
    });
    match position {
        Some((line, column)) => anyhow::anyhow!("{origin}:{line}:{column}: {error}"),
        None => anyhow::anyhow!("{origin}: {error}"),
    }
}

/// Line and column (1-based) of `a.b.c: ` in RON text: the last name, searched after the first's.
fn find_field(text: &str, path: &str) -> Option<(usize, usize)> {
    let mut from = 0;
    let mut found = None;
    for name in path.split('.') {
        let needle = format!("{name}:");
        let at = text[from..]
            .match_indices(&needle)
            .map(|(i, _)| from + i)
            .find(|&i| i == 0 || !text[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_'))?;
        found = Some(at);
        from = at + needle.len();
    }
    let at = found?;
    let line = text[..at].matches('\n').count() + 1;
    let column = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    Some((line, column))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_config_file_loads_and_validates() {
        let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs");
        let mut count = 0;
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "ron") {
                load(&path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
                count += 1;
            }
        }
        assert!(count >= 2, "found {count} configs");
        parse(DEFAULT_SCENE, "embedded").unwrap();
    }

    #[test]
    fn every_config_file_passes_dem_check() {
        // `dem check` is load + plan: the placements, the advisor, every sweep case's plan, the cost.
        let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs");
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "ron") {
                let (_, plan) = load_planned(&path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
                if let Some((case, Err(error))) = plan.cases.iter().find(|(_, p)| p.is_err()) {
                    panic!("{}: case {case}: {error}", path.display());
                }
            }
        }
    }

    #[test]
    fn an_invalid_value_is_reported_with_its_line_and_column() {
        let text = DEFAULT_SCENE.replace("poisson_ratio: 0.3, friction", "poisson_ratio: 0.7, friction");
        let error = parse(&text, "scene.ron").unwrap_err().to_string();
        let line = text.lines().position(|l| l.contains("poisson_ratio: 0.7")).unwrap() + 1;
        assert!(error.starts_with(&format!("scene.ron:{line}:")), "{error}");
        assert!(error.contains("`contact.poisson_ratio` is 0.7, but it must be in (-1, 0.5)"), "{error}");
    }

    #[test]
    fn an_unknown_field_is_refused_with_its_position() {
        let text = DEFAULT_SCENE.replace("impact_speed: 1.0,", "impact_sped: 1.0,");
        let error = parse(&text, "scene.ron").unwrap_err().to_string();
        let line = text.lines().position(|l| l.contains("impact_sped")).unwrap() + 1;
        assert!(error.starts_with(&format!("scene.ron:{line}:")), "{error}");
        assert!(error.contains("impact_sped"), "{error}");
    }

    #[test]
    fn a_malformed_file_is_refused_with_its_position() {
        let error = parse("TwoRodCollision((rod: (spheres: 6,", "bad.ron").unwrap_err().to_string();
        assert!(error.starts_with("bad.ron:1:"), "{error}");
    }

    #[test]
    fn a_nested_field_is_located_after_its_section() {
        let text = "a: (x: 1),\nmodel: (\n  x: 2)";
        assert_eq!(find_field(text, "model.x"), Some((3, 3)));
        assert_eq!(find_field(text, "x"), Some((1, 5)));
    }
}
