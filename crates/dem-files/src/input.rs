//! Any file `dem` reads as input: one scene, or a sweep over fields of one ([`crate::field_sweep`]).

use crate::error::{FileError, Result};
use crate::field_sweep::{self, FieldSweep};
use crate::scene::{SingleScene, parse_scene, read};
use dem_scene::{CollisionScene, GeneralScene, ShearCellScene};
use std::path::Path;

/// The kinds a file can hold.
#[derive(Clone, Debug)]
pub enum SceneFile {
    /// One two-rod collision.
    TwoRodCollision(CollisionScene),
    /// Simple shear flow in a Lees–Edwards cell.
    ShearFlow(ShearCellScene),
    /// A general scene: rods from generators, walls, gravity (`dem-scene`).
    Scene(GeneralScene),
    /// A sweep over any fields of a base scene (`Sweep((…))`, read by [`crate::field_sweep`], not serde).
    Sweep(FieldSweep),
}

impl SceneFile {
    /// Whether the file holds a sweep (many scenes) rather than one scene.
    pub fn is_sweep(&self) -> bool {
        matches!(self, SceneFile::Sweep(_))
    }
}

impl From<SingleScene> for SceneFile {
    fn from(scene: SingleScene) -> Self {
        match scene {
            SingleScene::TwoRodCollision(s) => SceneFile::TwoRodCollision(s),
            SingleScene::ShearFlow(s) => SceneFile::ShearFlow(s),
            SingleScene::Scene(s) => SceneFile::Scene(s),
        }
    }
}

/// Parses and validates `text` read from `origin` (a UTF-8 byte-order mark is skipped): a sweep, or one
/// scene.
///
/// ```
/// let file = dem_files::parse(dem_files::DEFAULT_SCENE, "two_rod_collision.ron")?;
/// assert!(matches!(file, dem_files::SceneFile::TwoRodCollision(_)));
/// let error = dem_files::parse("TwoRodCollision((rod: (spheres: 6,", "bad.ron").unwrap_err();
/// assert!(error.to_string().starts_with("bad.ron:1:"), "{error}");
/// # Ok::<(), dem_files::FileError>(())
/// ```
pub fn parse(text: &str, origin: &str) -> Result<SceneFile> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    match field_sweep::detect(text) {
        Some(Ok(root)) => Ok(SceneFile::Sweep(field_sweep::parse(text, origin, &root)?)),
        Some(Err(e)) => {
            let (line, column) = crate::ron_tree::Span { start: e.at, end: e.at }.line_column(text);
            Err(FileError::at(origin, line, column, e.message))
        }
        None => Ok(parse_scene(text, origin)?.into()),
    }
}

/// Reads, parses and validates a scene file.
pub fn load(path: &Path) -> Result<SceneFile> {
    let (text, origin) = read(path)?;
    parse(&text, &origin)
}
