//! Walls: an infinite plane or a box obstacle, whose contact with a sphere is parry's contact query.
//!
//! The overlap `delta = -dist` and the normal (from the wall toward the sphere's centre) feed the same
//! contact laws as sphere–sphere contacts, with the wall as a body of infinite mass and radius.

use crate::shapes::{from_glam, to_glam};
use dem_core::Vec3;
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Cuboid, HalfSpace, Shape};
use serde::{Deserialize, Serialize};

/// A fixed wall.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Wall {
    /// The half-space behind a plane through `point` whose outward `normal` points into the domain.
    Plane {
        /// A point on the plane, m.
        point: Vec3,
        /// Outward normal (need not be unit length).
        normal: Vec3,
    },
    /// A solid axis-aligned box obstacle.
    Cuboid {
        /// Centre, m.
        centre: Vec3,
        /// Half the edge lengths, m.
        half_extents: Vec3,
    },
}

/// A sphere touching a wall.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallContact {
    /// Overlap `delta > 0`, m.
    pub overlap: f64,
    /// Unit normal from the wall toward the sphere.
    pub normal: Vec3,
    /// Contact point (midway between the two surfaces), m.
    pub contact_point: Vec3,
}

impl Wall {
    /// The contact of a sphere with this wall, `None` when they do not overlap.
    pub fn contact(&self, centre: &Vec3, radius: f64) -> Option<WallContact> {
        let (pose, shape): (Pose, Box<dyn Shape>) = match self {
            Wall::Plane { point, normal } => {
                (Pose::from_translation(to_glam(point)), Box::new(HalfSpace::new(to_glam(&normal.normalize()))))
            }
            Wall::Cuboid { centre, half_extents } => {
                (Pose::from_translation(to_glam(centre)), Box::new(Cuboid::new(to_glam(half_extents))))
            }
        };
        let ball_pose = Pose::from_translation(to_glam(centre));
        let contact = query::contact(&pose, shape.as_ref(), &ball_pose, &Ball::new(radius), 0.0).ok().flatten()?;
        (contact.dist < 0.0).then(|| WallContact {
            overlap: -contact.dist,
            normal: from_glam(contact.normal1),
            contact_point: 0.5 * (from_glam(contact.point1) + from_glam(contact.point2)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_sphere_sinking_into_a_floor_overlaps_by_its_depth() {
        let floor = Wall::Plane { point: Vec3::zeros(), normal: Vec3::new(0.0, 0.0, 2.0) };
        let contact = floor.contact(&Vec3::new(0.3, -0.2, 0.4), 0.5).unwrap();
        assert_relative_eq!(contact.overlap, 0.1, epsilon = 1e-12);
        assert_relative_eq!(contact.normal, Vec3::z(), epsilon = 1e-12);
        assert_relative_eq!(contact.contact_point, Vec3::new(0.3, -0.2, -0.05), epsilon = 1e-12);
        assert!(floor.contact(&Vec3::new(0.0, 0.0, 0.6), 0.5).is_none());
    }

    #[test]
    fn a_sphere_beside_a_box_touches_its_nearest_face() {
        let block = Wall::Cuboid { centre: Vec3::zeros(), half_extents: Vec3::new(1.0, 1.0, 1.0) };
        let contact = block.contact(&Vec3::new(1.4, 0.2, -0.3), 0.5).unwrap();
        assert_relative_eq!(contact.overlap, 0.1, epsilon = 1e-12);
        assert_relative_eq!(contact.normal, Vec3::x(), epsilon = 1e-12);
        assert!(block.contact(&Vec3::new(1.6, 0.0, 0.0), 0.5).is_none());
    }
}
