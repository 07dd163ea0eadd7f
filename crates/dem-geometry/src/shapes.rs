//! parry at the edge: spheres as `Ball`s and their bounding boxes as `Aabb`s, and the conversion between
//! the engine's nalgebra vectors and parry's glam vectors.
//!
//! The closed-form sphere–sphere geometry, `delta = r_a + r_b - |d|`, `n = d / |d|`, is what the hot loop
//! uses; parry's ball–ball contact query is the reference it is tested against.

use dem_core::Vec3;
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::math::{Pose, Vector};
use parry3d_f64::query;
use parry3d_f64::shape::Ball;

/// nalgebra → glam.
pub fn to_glam(v: &Vec3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// glam → nalgebra.
pub fn from_glam(v: Vector) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// The axis-aligned bounding box of a sphere, from parry's `Ball`.
pub fn sphere_aabb(centre: &Vec3, radius: f64) -> Aabb {
    Ball::new(radius).aabb(&Pose::from_translation(to_glam(centre)))
}

/// The bounding box of a set of spheres (`None` when there are none).
pub fn bounding_box(positions: &[Vec3], radii: &[f64]) -> Option<Aabb> {
    positions.iter().zip(radii).map(|(x, r)| sphere_aabb(x, *r)).reduce(|a, b| a.merged(&b))
}

/// Overlap and unit normal (from `b` to `a`) of two spheres whose centres are `displacement = x_a - x_b`
/// apart: `delta = r_a + r_b - |d|`, `n = d / |d|`. `None` when they do not overlap.
pub fn sphere_overlap(displacement: &Vec3, radius_a: f64, radius_b: f64) -> Option<(f64, Vec3)> {
    let distance_squared = displacement.norm_squared();
    let reach = radius_a + radius_b;
    if distance_squared >= reach * reach || distance_squared == 0.0 {
        return None;
    }
    let distance = distance_squared.sqrt();
    Some((reach - distance, displacement / distance))
}

/// parry's answer to the same question: overlap and normal from `b` to `a`, from its ball–ball contact.
pub fn parry_sphere_overlap(centre_a: &Vec3, radius_a: f64, centre_b: &Vec3, radius_b: f64) -> Option<(f64, Vec3)> {
    let contact = query::contact(
        &Pose::from_translation(to_glam(centre_b)),
        &Ball::new(radius_b),
        &Pose::from_translation(to_glam(centre_a)),
        &Ball::new(radius_a),
        0.0,
    )
    .ok()
    .flatten()?;
    (contact.dist < 0.0).then(|| (-contact.dist, from_glam(contact.normal1)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn vector(range: f64) -> impl Strategy<Value = Vec3> {
        (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vec3::new(x, y, z))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        /// The closed form and parry agree on whether two spheres touch, by how much, and along which normal.
        #[test]
        fn closed_form_sphere_overlap_matches_parry(a in vector(2e-3), b in vector(2e-3), ra in 1e-4..1e-3, rb in 1e-4..1e-3) {
            let closed = sphere_overlap(&(a - b), ra, rb);
            let reference = parry_sphere_overlap(&a, ra, &b, rb);
            // Near grazing contact, round-off can flip the answer: only compare away from |d| = r_a + r_b.
            let gap = (a - b).norm() - ra - rb;
            prop_assume!(gap.abs() > 1e-12);
            prop_assert_eq!(closed.is_some(), reference.is_some());
            if let (Some((overlap, normal)), Some((overlap_ref, normal_ref))) = (closed, reference) {
                // Both are a subtraction of lengths of order 1e-3 m: agreement to ~1e-15 m absolute.
                prop_assert!((overlap - overlap_ref).abs() < 1e-14);
                prop_assert!((normal - normal_ref).norm() < 1e-9);
            }
        }
    }

    #[test]
    fn a_sphere_box_is_its_centre_plus_minus_radius() {
        let aabb = sphere_aabb(&Vec3::new(1.0, 2.0, 3.0), 0.5);
        assert_relative_eq!(from_glam(aabb.mins), Vec3::new(0.5, 1.5, 2.5));
        assert_relative_eq!(from_glam(aabb.maxs), Vec3::new(1.5, 2.5, 3.5));
        let all = bounding_box(&[Vec3::zeros(), Vec3::new(4.0, 0.0, 0.0)], &[1.0, 2.0]).unwrap();
        assert_relative_eq!(from_glam(all.mins), Vec3::new(-1.0, -2.0, -2.0));
        assert_relative_eq!(from_glam(all.maxs), Vec3::new(6.0, 2.0, 2.0));
    }
}
