//! Walls as a scene file writes them: a parry shape (half-space, box, solid cylinder, the inside of a
//! drum, a triangle mesh from an OBJ or STL file), a prescribed motion, and optionally a contact material
//! of its own (otherwise the particles'). Built into [`dem_geometry::Wall`]s by [`WallSpec::build`].

use crate::SceneError;
use dem_core::{ContactMaterial, Quat, Vec3};
use dem_geometry::{TriangleMesh, Wall, WallError, WallMotion, WallPose};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The shape of a wall.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum WallShapeSpec {
    /// The solid half-space behind the plane through `point`; `normal` points into the domain.
    Plane {
        /// A point of the plane, m.
        point: Vec3,
        /// Its normal, toward the particles.
        normal: Vec3,
    },
    /// A solid axis-aligned box.
    Cuboid {
        /// Centre, m.
        centre: Vec3,
        /// Half the edges, m.
        half_extents: Vec3,
    },
    /// A solid cylinder.
    Cylinder {
        /// Centre, m.
        centre: Vec3,
        /// Axis direction.
        axis: Vec3,
        /// Radius, m.
        radius: f64,
        /// Half the length, m.
        half_length: f64,
    },
    /// The inside of a hollow cylinder (open ends: close them with planes).
    Drum {
        /// Centre, m.
        centre: Vec3,
        /// Axis direction.
        axis: Vec3,
        /// Inner radius, m.
        radius: f64,
        /// Half the length, m.
        half_length: f64,
    },
    /// A triangle mesh read from an OBJ or STL file (relative to the scene file), placed at `position`.
    Mesh {
        /// The file.
        file: String,
        /// Where the mesh's origin goes, m.
        position: Vec3,
    },
}

/// One wall.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Its shape.
    pub shape: WallShapeSpec,
    /// Its motion (default: fixed).
    #[serde(default)]
    pub motion: WallMotion,
    /// Its own contact material (default: the particles').
    #[serde(default)]
    pub material: Option<ContactMaterial>,
}

/// A field of a wall's shape as the scene file writes it (`shape.radius`).
fn shape_field(field: &'static str) -> &'static str {
    match field {
        "normal" => "shape.normal",
        "axis" => "shape.axis",
        "radius" => "shape.radius",
        "half_length" => "shape.half_length",
        "half_extents.x" => "shape.half_extents.x",
        "half_extents.y" => "shape.half_extents.y",
        "half_extents.z" => "shape.half_extents.z",
        other => other,
    }
}

fn scene_error(error: WallError) -> SceneError {
    match error {
        WallError::NotPositive { field, value } => {
            SceneError::Invalid { field: shape_field(field), value, allowed: "a finite number > 0".into() }
        }
        WallError::NoDirection { field, value } => SceneError::Invalid {
            field: shape_field(field),
            value: Vec3::from(value).norm(),
            allowed: "a finite vector of non-zero length".into(),
        },
        WallError::Mesh(e) => SceneError::File { field: "shape.file", message: e.to_string() },
    }
}

impl WallSpec {
    /// Checks the values that need no file (the shape's lengths and directions, the motion, the material);
    /// fields are named inside the wall (`shape.file`), the scene adds which wall.
    pub fn validate(&self) -> Result<(), SceneError> {
        if let Some(material) = &self.material {
            material.validate().map_err(|source| SceneError::Material { section: "material", source })?;
        }
        let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
        let moving = match &self.motion {
            WallMotion::Fixed => true,
            WallMotion::Translating { velocity } => finite(velocity),
            WallMotion::Rotating { centre, angular_velocity } => finite(centre) && finite(angular_velocity),
        };
        if !moving {
            let allowed = "finite vectors".into();
            return Err(SceneError::Invalid { field: "motion", value: f64::NAN, allowed });
        }
        match &self.shape {
            WallShapeSpec::Mesh { file, position } => {
                if file.is_empty() || !finite(position) {
                    let allowed = "a file name and a finite position".into();
                    return Err(SceneError::Invalid { field: "shape.file", value: f64::NAN, allowed });
                }
                Ok(())
            }
            _ => self.build(Path::new(".")).map(|_| ()),
        }
    }

    /// The wall (a mesh file read relative to `folder`).
    pub fn build(&self, folder: &Path) -> Result<Wall, SceneError> {
        let wall = match &self.shape {
            WallShapeSpec::Plane { point, normal } => Wall::plane(*point, *normal),
            WallShapeSpec::Cuboid { centre, half_extents } => Wall::cuboid(*centre, *half_extents, Quat::identity()),
            WallShapeSpec::Cylinder { centre, axis, radius, half_length } => {
                Wall::cylinder(*centre, *axis, *radius, *half_length)
            }
            WallShapeSpec::Drum { centre, axis, radius, half_length } => {
                Wall::drum(*centre, *axis, *radius, *half_length)
            }
            WallShapeSpec::Mesh { file, position } => {
                let mesh = TriangleMesh::read(&folder.join(file)).map_err(|e| scene_error(WallError::Mesh(e)))?;
                Wall::mesh(&mesh, WallPose { position: *position, orientation: Quat::identity() })
            }
        }
        .map_err(scene_error)?;
        Ok(wall.with_motion(self.motion))
    }

    /// Checks that the periodic images of a box with periodic edges `lengths` (`None` where open) leave the
    /// wall unchanged, so that a sphere and each of its images feel the same wall: along each periodic
    /// axis `a` (edge `L`), a plane's normal has no `a` component; a drum, cylinder or box lies along `a`
    /// and covers `[0, L]`; a mesh is refused. Its motion must keep that: a rotation about `a` only (or, for
    /// a plane, about its normal), and a translation without an `a` component except for a plane.
    /// Fields are named inside the wall (`shape`, `motion`); the scene adds which wall.
    pub fn check_periodic(&self, lengths: &[Option<f64>; 3]) -> Result<(), SceneError> {
        // Directions are compared to round-off of unit vectors.
        const PARALLEL: f64 = 1e-12;
        let unit = |v: &Vec3| v / v.norm();
        let along = |v: &Vec3, a: usize| (unit(v)[a].abs() - 1.0).abs() <= PARALLEL;
        let fail = |field, message: String| Err(SceneError::Conflict { field, message });
        for (a, length) in lengths.iter().enumerate() {
            let Some(length) = *length else { continue };
            let name = ['x', 'y', 'z'][a];
            let covers = |centre: f64, half: f64| centre - half <= 0.0 && centre + half >= length;
            let (shape_ok, plane_normal) = match &self.shape {
                WallShapeSpec::Plane { normal, .. } => (unit(normal)[a].abs() <= PARALLEL, Some(*normal)),
                WallShapeSpec::Cuboid { centre, half_extents } => (covers(centre[a], half_extents[a]), None),
                WallShapeSpec::Cylinder { centre, axis, half_length, .. }
                | WallShapeSpec::Drum { centre, axis, half_length, .. } => {
                    (along(axis, a) && covers(centre[a], *half_length), None)
                }
                WallShapeSpec::Mesh { .. } => {
                    let message = format!(
                        "a mesh cannot be used with a periodic {name} axis (its images would not meet the mesh's \
                         own images); give the boundaries an open {name} axis, or build the wall from planes, \
                         boxes or cylinders along {name}"
                    );
                    return fail("shape", message);
                }
            };
            if !shape_ok {
                let message = format!(
                    "the {name} axis is periodic (boundaries), so the wall must look the same from every periodic \
                     image: a plane whose normal has no {name} component, or a drum, cylinder or box along {name} \
                     that covers [0, {length}] m"
                );
                return fail("shape", message);
            }
            let motion_ok = match &self.motion {
                WallMotion::Fixed => true,
                WallMotion::Translating { velocity } => plane_normal.is_some() || velocity[a] == 0.0,
                WallMotion::Rotating { angular_velocity, .. } => {
                    *angular_velocity == Vec3::zeros()
                        || along(angular_velocity, a)
                        || plane_normal
                            .is_some_and(|n| (unit(&n).dot(&unit(angular_velocity)).abs() - 1.0).abs() <= PARALLEL)
                }
            };
            if !motion_ok {
                let message = format!(
                    "the {name} axis is periodic (boundaries), so the wall's motion must keep it the same from \
                     every periodic image: a rotation about {name} (a plane may also turn about its normal), a \
                     translation with no {name} component (a plane may slide along {name})"
                );
                return fail("motion", message);
            }
        }
        Ok(())
    }

    /// The fastest its surface moves within `reach` of its reference point, m/s.
    pub fn surface_speed(&self, reach: f64) -> f64 {
        match &self.motion {
            WallMotion::Fixed => 0.0,
            WallMotion::Translating { velocity } => velocity.norm(),
            WallMotion::Rotating { angular_velocity, .. } => angular_velocity.norm() * reach,
        }
    }
}
