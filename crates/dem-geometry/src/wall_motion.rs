//! Where a wall is at time `t`, and how fast its surface moves: a pose (local → world) and a prescribed
//! motion.
//!
//! The pose at `t` is computed from the pose at `t = 0` in closed form, never by accumulating steps, so a
//! run resumed at `t` puts its walls exactly where the uninterrupted run had them:
//!
//! - translating at `u`: `x(t) = x_0 + u t`, orientation fixed; surface velocity `u` everywhere;
//! - rotating at `omega` about the axis through the fixed point `p`: `R(t) = exp(t [omega]x)`,
//!   `x(t) = p + R(t) (x_0 - p)`, `q(t) = R(t) q_0`; surface velocity `omega x (y - p)` at the point `y`.

use dem_core::{Quat, Vec3};
use serde::{Deserialize, Serialize};

/// A rigid placement of a wall's local frame in the world: `y_world = position + orientation y_local`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallPose {
    /// Where the local origin is, m.
    pub position: Vec3,
    /// Local → world rotation.
    pub orientation: Quat,
}

impl WallPose {
    /// The local frame moved to `position`, not rotated.
    pub fn at(position: Vec3) -> Self {
        Self { position, orientation: Quat::identity() }
    }

    /// A world point in the local frame, `q^-1 (y - position)`.
    pub fn to_local(&self, point: &Vec3) -> Vec3 {
        self.orientation.inverse_transform_vector(&(point - self.position))
    }

    /// A local direction in the world frame, `q v`.
    pub fn direction_to_world(&self, direction: &Vec3) -> Vec3 {
        self.orientation * direction
    }
}

/// How a wall moves.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum WallMotion {
    /// It stays where it is.
    #[default]
    Fixed,
    /// Constant velocity, no rotation.
    Translating {
        /// Velocity `u`, m/s.
        velocity: Vec3,
    },
    /// Constant angular velocity about the axis through a fixed point (a rotating drum).
    Rotating {
        /// A point on the axis of rotation, m.
        centre: Vec3,
        /// Angular velocity `omega` (axis times rate, right-handed), rad/s.
        angular_velocity: Vec3,
    },
}

impl WallMotion {
    /// The pose at `time` of a wall whose pose at `t = 0` is `initial`.
    pub fn pose_at(&self, initial: &WallPose, time: f64) -> WallPose {
        match *self {
            WallMotion::Fixed => *initial,
            WallMotion::Translating { velocity } => {
                WallPose { position: initial.position + velocity * time, orientation: initial.orientation }
            }
            WallMotion::Rotating { centre, angular_velocity } => {
                let turn = Quat::from_scaled_axis(angular_velocity * time);
                WallPose {
                    position: centre + turn * (initial.position - centre),
                    orientation: turn * initial.orientation,
                }
            }
        }
    }

    /// Velocity of the wall's material point at `point`, m/s.
    pub fn surface_velocity(&self, point: &Vec3) -> Vec3 {
        match *self {
            WallMotion::Fixed => Vec3::zeros(),
            WallMotion::Translating { velocity } => velocity,
            WallMotion::Rotating { centre, angular_velocity } => angular_velocity.cross(&(point - centre)),
        }
    }

    /// The wall's angular velocity, rad/s.
    pub fn angular_velocity(&self) -> Vec3 {
        match *self {
            WallMotion::Rotating { angular_velocity, .. } => angular_velocity,
            _ => Vec3::zeros(),
        }
    }

    /// Whether the wall moves at all.
    pub fn is_fixed(&self) -> bool {
        matches!(self, WallMotion::Fixed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_quarter_turn_about_z_carries_x_onto_y() {
        let motion = WallMotion::Rotating { centre: Vec3::new(1.0, 0.0, 0.0), angular_velocity: Vec3::z() * 2.0 };
        let initial = WallPose::at(Vec3::new(2.0, 0.0, 0.0));
        // 2 rad/s for pi/4 s is a quarter turn: (2,0,0) about (1,0,0) goes to (1,1,0). Rounding of pi/4 only.
        let pose = motion.pose_at(&initial, std::f64::consts::FRAC_PI_4);
        assert_relative_eq!(pose.position, Vec3::new(1.0, 1.0, 0.0), epsilon = 1e-15);
        assert_relative_eq!(pose.direction_to_world(&Vec3::x()), Vec3::y(), epsilon = 1e-15);
        // omega x (y - p) at (1, 1, 0): 2 z x y = -2 x.
        assert_relative_eq!(motion.surface_velocity(&pose.position), Vec3::new(-2.0, 0.0, 0.0), epsilon = 1e-15);
    }

    #[test]
    fn the_surface_velocity_is_the_time_derivative_of_the_placement() {
        let motion =
            WallMotion::Rotating { centre: Vec3::new(0.1, -0.2, 0.3), angular_velocity: Vec3::new(1.0, -2.0, 0.5) };
        let initial = WallPose {
            position: Vec3::new(0.4, 0.5, -0.6),
            orientation: Quat::from_scaled_axis(Vec3::new(0.3, 0.1, 0.2)),
        };
        let (t, h) = (0.7, 1e-6);
        let local = Vec3::new(0.2, 0.1, -0.3);
        let world = |time: f64| {
            let pose = motion.pose_at(&initial, time);
            pose.position + pose.direction_to_world(&local)
        };
        // Central difference: truncation h^2 |omega|^3 |y| / 6 ~ 1e-12, rounding 1e-16 / h ~ 1e-10.
        let numeric = (world(t + h) - world(t - h)) / (2.0 * h);
        assert_relative_eq!(motion.surface_velocity(&world(t)), numeric, epsilon = 1e-9);
        let translating = WallMotion::Translating { velocity: Vec3::new(0.0, 0.0, -3.0) };
        assert_eq!(translating.pose_at(&initial, 2.0).position, initial.position + Vec3::new(0.0, 0.0, -6.0));
    }
}
