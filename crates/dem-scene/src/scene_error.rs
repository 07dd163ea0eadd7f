//! A scene value out of range, shared by every scene kind: the field (as written in scene files), its
//! value and what would be valid, so the CLI can point at the line of the file.

use dem_core::MaterialError;
use thiserror::Error;

/// Why a scene description is invalid.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum SceneError {
    /// A material value is out of range.
    #[error("`{section}.{}` is {}, but it must be {}", source.field, number(source.value), source.allowed)]
    Material {
        /// `contact` or `model`.
        section: &'static str,
        /// What is wrong.
        source: MaterialError,
    },
    /// A file the scene names cannot be used.
    #[error("`{field}`: {message}")]
    File {
        /// The field naming the file.
        field: &'static str,
        /// What is wrong.
        message: String,
    },
    /// An error of one item of a list (a particle kind, a wall, a measurement): the item's own error, its
    /// field read inside the item (`walls[2].shape`).
    #[error("{}", in_item(list, *index, source))]
    InItem {
        /// The list's field (`walls`).
        list: &'static str,
        /// The item, from 0.
        index: usize,
        /// The item's error, its field relative to the item.
        source: Box<SceneError>,
    },
    /// A field contradicts another part of the scene (a boundary the walls or measurements cannot have).
    #[error("`{field}`: {message}")]
    Conflict {
        /// The field, as a path in the scene file.
        field: &'static str,
        /// What contradicts what, and what would be valid.
        message: String,
    },
    /// A scene value is out of range.
    #[error("`{field}` is {}, but it must be {allowed}", number(*value))]
    Invalid {
        /// The field, as a path in the scene file (`rod.spheres`).
        field: &'static str,
        /// Its value.
        value: f64,
        /// What is allowed.
        allowed: String,
    },
}

/// A value as a person reads it: plain for ordinary magnitudes, `1e100` rather than 101 digits.
pub fn number(value: f64) -> String {
    let magnitude = value.abs();
    if value.is_finite() && magnitude != 0.0 && !(1e-4..1e6).contains(&magnitude) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}

/// The item's message with its field read inside the list: `` `walls[2].shape`: … ``.
fn in_item(list: &str, index: usize, source: &SceneError) -> String {
    let field = source.field();
    source.to_string().replacen(&format!("`{field}`"), &format!("`{list}[{index}].{field}`"), 1)
}

impl SceneError {
    /// The path of the offending field in the scene file (`contact.poisson_ratio`; `walls.2.shape` for an
    /// item of a list).
    pub fn field(&self) -> String {
        match self {
            SceneError::Material { section, source } => format!("{section}.{}", source.field),
            SceneError::Invalid { field, .. } | SceneError::File { field, .. } | SceneError::Conflict { field, .. } => {
                (*field).to_string()
            }
            SceneError::InItem { list, index, source } => format!("{list}.{index}.{}", source.field()),
        }
    }

    /// This error as one of item `index` of the list `list`.
    pub fn in_item(self, list: &'static str, index: usize) -> Self {
        SceneError::InItem { list, index, source: Box::new(self) }
    }

    /// `Err(Invalid)` unless `value` is a finite number > 0.
    pub fn positive(field: &'static str, value: f64) -> Result<(), Self> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(SceneError::Invalid { field, value, allowed: "a finite number > 0".into() })
        }
    }
}
