//! The shapes a wall can have, and a sphere's contact with each in the wall's local frame.
//!
//! A contact is the overlap `delta`, the unit normal `n` from the wall toward the sphere's centre and the
//! Hertz equivalent radius `R_e = sqrt(R' R'')` of the pair's two principal relative radii (Johnson,
//! *Contact Mechanics*, 1985, §4.2), which is what a contact law takes as `R*`:
//!
//! - [`WallShape::HalfSpace`]: the solid behind a plane through the local origin, closed form:
//!   `delta = r - n . x`; a flat face, `R_e = r`.
//! - [`WallShape::CylinderShell`]: the inside of a hollow cylinder of radius `R` about the local `y` axis
//!   (a drum), closed form: with `rho` the centre's distance from the axis, `delta = r - (R - rho)`,
//!   `n = -(x - (x . y) y) / rho` (toward the axis); concave across the axis and flat along it,
//!   `1/R' = 1/r - 1/R`, `R'' = r`, so `R_e = r sqrt(R / (R - r))`. Open at the ends (`|x . y| <= h`):
//!   close a drum with planes.
//! - [`WallShape::Cuboid`], [`WallShape::Cylinder`] (solid, axis `y` as in parry) and
//!   [`WallShape::Mesh`]: parry's point projection of the centre onto the shape (for the solids, onto the
//!   boundary when the centre is inside), `delta = r - |x - p|` (`r + |x - p|` inside), `n` along `x - p`.
//!   Faces, edges and corners count as flat (`R_e = r`) except the curved side of a cylinder, convex
//!   across the axis: `1/R' = 1/r + 1/R`, `R_e = r sqrt(R / (R + r))`. A mesh is a two-sided surface and a
//!   sphere feels only its nearest point: one contact per sphere and mesh, so a sphere in a concave corner
//!   of a single mesh feels one face (make such corners of separate walls).
//!
//! A centre exactly on a shape's boundary (measure zero) leaves the normal undefined and gives no contact.

use crate::shapes::{from_glam, to_glam};
use dem_core::Vec3;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{Cuboid, Cylinder, TriMesh};
use std::sync::Arc;

/// A wall's shape in its local frame.
#[derive(Clone, Debug)]
pub enum WallShape {
    /// The solid `n . x <= 0` behind the plane through the local origin with unit outward normal `n`.
    HalfSpace {
        /// Unit normal pointing out of the solid, into the domain.
        normal: Vec3,
    },
    /// A solid box centred on the local origin.
    Cuboid(Cuboid),
    /// A solid cylinder about the local `y` axis, centred on the origin.
    Cylinder(Cylinder),
    /// The inner surface of a hollow cylinder about the local `y` axis, centred on the origin.
    CylinderShell {
        /// Inner radius `R`, m.
        radius: f64,
        /// Half the length along `y`, m.
        half_length: f64,
    },
    /// A triangle mesh, two-sided.
    Mesh(Arc<TriMesh>),
}

/// A sphere's contact with a shape, in the shape's local frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalContact {
    /// Overlap `delta > 0`, m.
    pub overlap: f64,
    /// Unit normal from the wall toward the sphere's centre (local frame).
    pub normal: Vec3,
    /// Hertz equivalent radius `R_e` of the sphere and the wall, m.
    pub effective_radius: f64,
}

impl WallShape {
    /// The largest equivalent radius a sphere of `radius` can have against this shape: `r` for flat faces
    /// (a solid cylinder's caps beat its convex side), `r sqrt(R / (R - r))` inside a drum.
    pub fn largest_effective_radius(&self, radius: f64) -> f64 {
        match self {
            WallShape::CylinderShell { radius: inner, .. } if *inner > radius => {
                radius * (inner / (inner - radius)).sqrt()
            }
            _ => radius,
        }
    }

    /// The contact of a sphere of `radius` centred at `centre` (local frame), `None` when they do not overlap.
    pub fn contact(&self, centre: &Vec3, radius: f64) -> Option<LocalContact> {
        match self {
            WallShape::HalfSpace { normal } => {
                let overlap = radius - normal.dot(centre);
                (overlap > 0.0).then_some(LocalContact { overlap, normal: *normal, effective_radius: radius })
            }
            WallShape::CylinderShell { radius: inner, half_length } => {
                let radial = Vec3::new(centre.x, 0.0, centre.z);
                let distance = radial.norm();
                let overlap = radius - (inner - distance);
                if overlap <= 0.0 || distance == 0.0 || centre.y.abs() > *half_length {
                    return None;
                }
                let effective_radius =
                    if *inner > radius { radius * (inner / (inner - radius)).sqrt() } else { radius };
                Some(LocalContact { overlap, normal: -radial / distance, effective_radius })
            }
            WallShape::Cuboid(cuboid) => {
                let local_box = cuboid.half_extents;
                let outside = (0..3).any(|k| centre[k].abs() - radius >= local_box[k]);
                if outside {
                    return None;
                }
                project(cuboid, centre, radius, true).map(|(overlap, normal)| LocalContact {
                    overlap,
                    normal,
                    effective_radius: radius,
                })
            }
            WallShape::Cylinder(cylinder) => {
                let beyond_ends = centre.y.abs() - radius >= cylinder.half_height;
                let beyond_side = centre.x * centre.x + centre.z * centre.z >= (cylinder.radius + radius).powi(2);
                if beyond_ends || beyond_side {
                    return None;
                }
                let (overlap, normal) = project(cylinder, centre, radius, true)?;
                // The curved side: the normal has no axial part (the caps' and rims' normals do).
                let on_side = normal.y.abs() < 1e-12 && centre.y.abs() < cylinder.half_height;
                let effective_radius =
                    if on_side { radius * (cylinder.radius / (cylinder.radius + radius)).sqrt() } else { radius };
                Some(LocalContact { overlap, normal, effective_radius })
            }
            WallShape::Mesh(mesh) => {
                let bounds = mesh.local_aabb();
                let (mins, maxs) = (from_glam(bounds.mins), from_glam(bounds.maxs));
                if (0..3).any(|k| centre[k] + radius <= mins[k] || centre[k] - radius >= maxs[k]) {
                    return None;
                }
                project(mesh.as_ref(), centre, radius, false).map(|(overlap, normal)| LocalContact {
                    overlap,
                    normal,
                    effective_radius: radius,
                })
            }
        }
    }
}

/// Overlap and normal of a sphere with `shape` from parry's projection of its centre; `solid` shapes push a
/// centre that lies inside them out through the nearest boundary point.
fn project(shape: &impl PointQuery, centre: &Vec3, radius: f64, solid: bool) -> Option<(f64, Vec3)> {
    let projection = shape.project_local_point(to_glam(centre), solid);
    if solid && projection.is_inside {
        let boundary = from_glam(shape.project_local_point(to_glam(centre), false).point);
        let outward = boundary - centre;
        let depth = outward.norm();
        return (depth > 0.0).then(|| (radius + depth, outward / depth));
    }
    let away = centre - from_glam(projection.point);
    let distance = away.norm();
    (distance < radius && distance > 0.0).then(|| (radius - distance, away / distance))
}
