//! Walls: a shape ([`WallShape`]) placed in the world by a pose and moved by a prescribed motion
//! ([`WallMotion`]), and a sphere's contact with it.
//!
//! The wall is a body of infinite mass. Its contact with a sphere of radius `r` centred at `x` has the
//! overlap `delta` and unit normal `n` (from the wall toward `x`) of the shape's local query, turned into
//! the world frame, the contact point midway through the overlap, `c = x - n (r - delta/2)` (as for two
//! spheres), and the wall's surface velocity at `c`, which the contact law sees as the other side's
//! velocity: a rotating drum drags the spheres along through friction.

use crate::mesh_file::{MeshError, TriangleMesh};
use crate::shapes::to_glam;
use crate::wall_motion::{WallMotion, WallPose};
use crate::wall_shape::WallShape;
use dem_core::{Quat, Vec3};
use parry3d_f64::shape::{Cuboid, Cylinder, TriMesh};
use std::sync::Arc;
use thiserror::Error;

/// A wall that cannot be built.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum WallError {
    /// A length that must be positive is not.
    #[error("wall `{field}` is {value}, but it must be a finite number > 0")]
    NotPositive {
        /// The field, as in scene files.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A direction of zero length (or not finite).
    #[error("wall `{field}` is {value:?}, but it must be a finite vector of non-zero length")]
    NoDirection {
        /// The field, as in scene files.
        field: &'static str,
        /// The value given.
        value: [f64; 3],
    },
    /// The mesh has no triangles or parry refused it.
    #[error("wall mesh: {0}")]
    Mesh(#[from] MeshError),
}

/// A sphere touching a wall, in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallContact {
    /// Overlap `delta > 0`, m.
    pub overlap: f64,
    /// Unit normal from the wall toward the sphere's centre.
    pub normal: Vec3,
    /// Contact point, midway through the overlap: `x - n (r - delta/2)`, m.
    pub contact_point: Vec3,
    /// Hertz equivalent radius of the sphere and the wall (`r` on a flat face), m.
    pub effective_radius: f64,
}

/// A wall: a shape, where it is at `t = 0`, how it moves, and where it is now.
#[derive(Clone, Debug)]
pub struct Wall {
    /// The shape in its local frame.
    pub shape: WallShape,
    /// The pose at `t = 0`.
    pub initial_pose: WallPose,
    /// The prescribed motion.
    pub motion: WallMotion,
    pose: WallPose,
}

fn positive(field: &'static str, value: f64) -> Result<f64, WallError> {
    if value.is_finite() && value > 0.0 { Ok(value) } else { Err(WallError::NotPositive { field, value }) }
}

fn unit(field: &'static str, value: &Vec3) -> Result<Vec3, WallError> {
    let length = value.norm();
    if length.is_finite() && length > 0.0 {
        Ok(value / length)
    } else {
        Err(WallError::NoDirection { field, value: [value.x, value.y, value.z] })
    }
}

/// The rotation taking the local `y` axis onto unit `axis`.
fn y_onto(axis: &Vec3) -> Quat {
    Quat::rotation_between(&Vec3::y(), axis)
        .unwrap_or_else(|| Quat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI))
}

impl Wall {
    /// A fixed wall of `shape` at `pose`.
    pub fn new(shape: WallShape, pose: WallPose) -> Self {
        Self { shape, initial_pose: pose, motion: WallMotion::Fixed, pose }
    }

    /// The half-space behind the plane through `point` with outward `normal` (any length > 0).
    pub fn plane(point: Vec3, normal: Vec3) -> Result<Self, WallError> {
        let normal = unit("normal", &normal)?;
        Ok(Self::new(WallShape::HalfSpace { normal }, WallPose::at(point)))
    }

    /// A solid box of `half_extents` (along its local axes) centred at `centre`, turned by `orientation`.
    pub fn cuboid(centre: Vec3, half_extents: Vec3, orientation: Quat) -> Result<Self, WallError> {
        for (field, value) in
            [("half_extents.x", half_extents.x), ("half_extents.y", half_extents.y), ("half_extents.z", half_extents.z)]
        {
            positive(field, value)?;
        }
        let pose = WallPose { position: centre, orientation };
        Ok(Self::new(WallShape::Cuboid(Cuboid::new(to_glam(&half_extents))), pose))
    }

    /// A solid cylinder of `radius` and length `2 half_length` about `axis` through `centre`.
    pub fn cylinder(centre: Vec3, axis: Vec3, radius: f64, half_length: f64) -> Result<Self, WallError> {
        let shape = Cylinder::new(positive("half_length", half_length)?, positive("radius", radius)?);
        let pose = WallPose { position: centre, orientation: y_onto(&unit("axis", &axis)?) };
        Ok(Self::new(WallShape::Cylinder(shape), pose))
    }

    /// The inside of a hollow cylinder (a drum) of inner `radius` and length `2 half_length` about `axis`
    /// through `centre`; open at the ends.
    pub fn drum(centre: Vec3, axis: Vec3, radius: f64, half_length: f64) -> Result<Self, WallError> {
        let shape = WallShape::CylinderShell {
            radius: positive("radius", radius)?,
            half_length: positive("half_length", half_length)?,
        };
        Ok(Self::new(shape, WallPose { position: centre, orientation: y_onto(&unit("axis", &axis)?) }))
    }

    /// A triangle mesh (vertices in its local frame) placed at `pose`.
    pub fn mesh(mesh: &TriangleMesh, pose: WallPose) -> Result<Self, WallError> {
        let vertices = mesh.vertices.iter().map(to_glam).collect();
        let trimesh =
            TriMesh::new(vertices, mesh.triangles.clone()).map_err(|error| MeshError::Rejected(error.to_string()))?;
        Ok(Self::new(WallShape::Mesh(Arc::new(trimesh)), pose))
    }

    /// The same wall, moving by `motion` from its present pose at `t = 0`.
    pub fn with_motion(self, motion: WallMotion) -> Self {
        Self { motion, ..self }
    }

    /// Places the wall where its motion has it at `time`.
    pub fn place(&mut self, time: f64) {
        if !self.motion.is_fixed() {
            self.pose = self.motion.pose_at(&self.initial_pose, time);
        }
    }

    /// The pose now (after the last [`Wall::place`]).
    pub fn pose(&self) -> &WallPose {
        &self.pose
    }

    /// The contact of a sphere of `radius` centred at `centre` with the wall where it is now, `None` when
    /// they do not overlap.
    pub fn contact(&self, centre: &Vec3, radius: f64) -> Option<WallContact> {
        let local = self.shape.contact(&self.pose.to_local(centre), radius)?;
        let normal = self.pose.direction_to_world(&local.normal);
        Some(WallContact {
            overlap: local.overlap,
            normal,
            contact_point: centre - normal * (radius - 0.5 * local.overlap),
            effective_radius: local.effective_radius,
        })
    }

    /// Velocity of the wall's surface at `point`, m/s.
    pub fn surface_velocity(&self, point: &Vec3) -> Vec3 {
        self.motion.surface_velocity(point)
    }

    /// The wall's angular velocity, rad/s.
    pub fn angular_velocity(&self) -> Vec3 {
        self.motion.angular_velocity()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_sphere_sinking_into_a_floor_overlaps_by_its_depth() {
        let floor = Wall::plane(Vec3::zeros(), Vec3::new(0.0, 0.0, 2.0)).unwrap();
        let contact = floor.contact(&Vec3::new(0.3, -0.2, 0.4), 0.5).unwrap();
        // Differences of numbers of order 1: exact to a few ulp.
        assert_relative_eq!(contact.overlap, 0.1, epsilon = 1e-15);
        assert_relative_eq!(contact.normal, Vec3::z(), epsilon = 1e-15);
        assert_relative_eq!(contact.contact_point, Vec3::new(0.3, -0.2, -0.05), epsilon = 1e-15);
        assert_eq!(contact.effective_radius, 0.5);
        assert!(floor.contact(&Vec3::new(0.0, 0.0, 0.6), 0.5).is_none());
    }

    #[test]
    fn a_sphere_beside_a_turned_box_touches_its_nearest_face() {
        // The unit box turned by 90 degrees about z is the same box: the face at x = 1 is still there.
        let turn = Quat::from_axis_angle(&Vec3::z_axis(), std::f64::consts::FRAC_PI_2);
        let block = Wall::cuboid(Vec3::new(1.0, 0.0, 0.0), Vec3::new(1.0, 2.0, 1.0), turn).unwrap();
        // Turned, the half extents along world x are 2: the face is at x = 3.
        let contact = block.contact(&Vec3::new(3.4, 0.2, -0.3), 0.5).unwrap();
        // parry's projection on a rotated box: rounding of the quaternion, ~1e-15.
        assert_relative_eq!(contact.overlap, 0.1, epsilon = 1e-12);
        assert_relative_eq!(contact.normal, Vec3::x(), epsilon = 1e-12);
        assert!(block.contact(&Vec3::new(3.6, 0.0, 0.0), 0.5).is_none());
        // A centre inside the box is pushed out through the nearest face.
        let inside = block.contact(&Vec3::new(2.8, 0.0, 0.0), 0.5).unwrap();
        assert_relative_eq!(inside.overlap, 0.7, epsilon = 1e-12);
        assert_relative_eq!(inside.normal, Vec3::x(), epsilon = 1e-12);
    }

    #[test]
    fn a_sphere_inside_a_drum_touches_the_inner_surface() {
        let drum = Wall::drum(Vec3::new(0.0, 0.0, 1.0), Vec3::z(), 2.0, 0.5).unwrap();
        let contact = drum.contact(&Vec3::new(0.0, -1.6, 1.2), 0.5).unwrap();
        // rho = 1.6, delta = r - (R - rho) = 0.1; the normal points to the axis; the contact point is midway
        // between the sphere's surface (y = -2.1) and the wall (y = -2).
        assert_relative_eq!(contact.overlap, 0.1, epsilon = 1e-15);
        assert_relative_eq!(contact.normal, Vec3::y(), epsilon = 1e-15);
        assert_relative_eq!(contact.contact_point, Vec3::new(0.0, -2.05, 1.2), epsilon = 1e-15);
        // R_e = r sqrt(R / (R - r)) = 0.5 sqrt(4/3).
        assert_relative_eq!(contact.effective_radius, 0.5 * (4.0_f64 / 3.0).sqrt(), max_relative = 1e-15);
        assert!(drum.contact(&Vec3::new(0.0, -1.4, 1.0), 0.5).is_none());
        assert!(drum.contact(&Vec3::new(0.0, -1.6, 1.6), 0.5).is_none(), "beyond the open end");
    }

    #[test]
    fn a_solid_cylinder_is_curved_on_its_side_and_flat_on_its_caps() {
        let post = Wall::cylinder(Vec3::zeros(), Vec3::x(), 1.0, 2.0).unwrap();
        let side = post.contact(&Vec3::new(0.5, 0.0, 1.4), 0.5).unwrap();
        assert_relative_eq!(side.overlap, 0.1, epsilon = 1e-12);
        assert_relative_eq!(side.normal, Vec3::z(), epsilon = 1e-12);
        assert_relative_eq!(side.effective_radius, 0.5 * (1.0_f64 / 1.5).sqrt(), max_relative = 1e-12);
        let cap = post.contact(&Vec3::new(2.4, 0.1, 0.0), 0.5).unwrap();
        assert_relative_eq!(cap.overlap, 0.1, epsilon = 1e-12);
        assert_relative_eq!(cap.normal, Vec3::x(), epsilon = 1e-12);
        assert_eq!(cap.effective_radius, 0.5);
    }

    #[test]
    fn degenerate_walls_are_refused() {
        assert_eq!(
            Wall::plane(Vec3::zeros(), Vec3::zeros()).unwrap_err(),
            WallError::NoDirection { field: "normal", value: [0.0, 0.0, 0.0] }
        );
        assert_eq!(
            Wall::drum(Vec3::zeros(), Vec3::z(), -1.0, 1.0).unwrap_err().to_string(),
            "wall `radius` is -1, but it must be a finite number > 0"
        );
    }
}
