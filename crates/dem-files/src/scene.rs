//! One scene in a file: RON with serde, unknown fields rejected, every value validated before any work.
//! Errors name the file, the line and column, and what would be valid. (A file may hold a sweep of scenes
//! instead: [`crate::input`] tells them apart.)

use crate::error::{FileError, Result};
use dem_scene::{CollisionScene, GeneralScene, ShearCellScene};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The scene kinds a file can hold, one scene each (the RON enum `SceneFile`, as in the files).
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(rename = "SceneFile")]
pub enum SingleScene {
    /// One two-rod collision.
    TwoRodCollision(CollisionScene),
    /// Simple shear flow in a Lees–Edwards cell.
    ShearFlow(ShearCellScene),
    /// A general scene: rods from generators, walls, gravity (`dem-scene`).
    Scene(GeneralScene),
}

/// The embedded default scene: the two-rod collision of `configs/two_rod_collision.ron`.
pub const DEFAULT_SCENE: &str = include_str!("../../../configs/two_rod_collision.ron");

/// The folder a scene's files are read relative to: the scene file's own.
pub fn folder_of(origin: &str) -> &Path {
    Path::new(origin).parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."))
}

/// Parses and validates one scene, `text` read from `origin` (a UTF-8 byte-order mark is skipped).
pub fn parse_scene(text: &str, origin: &str) -> Result<SingleScene> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // Optional sections may be written without `Some(…)`: `contact_law: (normal: Hertz, …)`.
    let options = ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
    let scene: SingleScene = options.from_str(text).map_err(|e| {
        let first = text.lines().map(str::trim_start).find(|l| !l.is_empty() && !l.starts_with("//")).unwrap_or("");
        if let Some(kind) = ["CollisionSweep", "ShearSweep"].into_iter().find(|k| first.starts_with(k)) {
            FileError::WrongKind(format!(
                "{origin}: `{kind}` is now written as a sweep over fields, `Sweep((base: …, cases: [Grid([…])]))`: see \
                 configs/fig3_cor_sweep.ron and configs/fig5_shear_sweep.ron, which are the two former grids"
            ))
        } else if text.trim_start().starts_with("ShearFlow") && text.contains("stable_time_step:") {
            FileError::WrongKind(format!(
                "{origin} is a checkpoint, not a scene file: continue it with `dem run --resume {origin} --out DIR`"
            ))
        } else {
            syntax_error(text, origin, &e)
        }
    })?;
    // A `contact_law` sets the material's damping ratio and friction (its parameters replace them).
    let scene = match scene {
        SingleScene::TwoRodCollision(s) => SingleScene::TwoRodCollision(s.normalized()),
        SingleScene::ShearFlow(s) => SingleScene::ShearFlow(s.normalized()),
        SingleScene::Scene(s) => SingleScene::Scene(s.normalized()),
    };
    let check =
        |scene: &CollisionScene| -> Result<()> { scene.validate().map_err(|e| locate(text, origin, e.field(), &e)) };
    let check_shear =
        |scene: &ShearCellScene| -> Result<()> { scene.validate().map_err(|e| locate(text, origin, e.field(), &e)) };
    match &scene {
        SingleScene::TwoRodCollision(scene) => check(scene)?,
        SingleScene::ShearFlow(scene) => check_shear(scene)?,
        SingleScene::Scene(scene) => scene.validate().map_err(|e| locate(text, origin, Some(e.field()), &e))?,
    }
    Ok(scene)
}

/// A RON error with the file, line and column, and the field it is in where the line names one
/// (`seed: -1` gives `Integer is out of bounds` without saying where; this adds `(in field `seed`)`).
pub fn syntax_error(text: &str, origin: &str, e: &ron::error::SpannedError) -> FileError {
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
            FileError::at(origin, line, col, format!("{} (in field `{name}`)", e.code))
        }
        _ => FileError::at(origin, line, col, e.code.to_string()),
    }
}

/// Reads a file as text, with its name for messages.
pub fn read(path: &Path) -> Result<(String, String)> {
    let text = std::fs::read_to_string(path).map_err(|source| FileError::Read { path: path.to_path_buf(), source })?;
    Ok((text, path.display().to_string()))
}

/// Adds the file, line and column of the offending `field` (or, where the file does not spell it out, of
/// its nearest enclosing field: `box_edges` for `box_edges.x`) to a validation error.
/// A path with an item's index (`walls.2.shape`) is found in the parsed tree, so that it points at that item.
pub fn locate(text: &str, origin: &str, field: Option<String>, error: &dyn std::fmt::Display) -> FileError {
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
        Some((line, column)) => FileError::at(origin, line, column, error.to_string()),
        None => FileError::In { origin: origin.to_string(), message: error.to_string() },
    }
}

/// Line and column (1-based) of `a.b.c: ` in RON text: the last name, searched after the first's.
pub fn find_field(text: &str, path: &str) -> Option<(usize, usize)> {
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
