//! Breakage: off by default; with a strength, a bond breaks in tension, compression or shear, each against
//! its own strength, and a broken bond carries nothing and says so. Each law alone.

use dem_bond::{
    BondFailure, BondKinematics, BondLaw, BondProperties, BondResponse, BondStrength, PotyondyCundall, TotalRotation,
};
use dem_core::{BondMaterial, Quat, Vec3};

const RADIUS: f64 = 0.5e-3;

fn properties() -> BondProperties {
    let material = BondMaterial::new(1e8, 0.3, 0.0).unwrap();
    BondProperties::touching_equal_spheres(&material, RADIUS, 2500.0)
}

fn at(displacement: Vec3, velocity_j: Vec3, time_step: f64) -> BondKinematics {
    BondKinematics {
        displacement,
        velocity_i: Vec3::zeros(),
        velocity_j,
        angular_velocity_i: Vec3::zeros(),
        angular_velocity_j: Vec3::zeros(),
        orientation_i: Quat::identity(),
        orientation_j: Quat::identity(),
        time_step,
    }
}

/// The response of a fresh bond after its length changes by `strain` (normal stress `E strain`).
fn stretched<L: BondLaw>(law: &L, properties: &BondProperties, strain: f64) -> (BondResponse, BondResponse) {
    let l = properties.rest_length;
    let mut state = law.new_state(properties, &at(Vec3::new(l, 0.0, 0.0), Vec3::zeros(), 1.0));
    let first = law.evaluate(properties, &at(Vec3::new(l * (1.0 + strain), 0.0, 0.0), Vec3::zeros(), 1.0), &mut state);
    // A later step back at rest length: a broken bond stays broken.
    let later = law.evaluate(properties, &at(Vec3::new(l, 0.0, 0.0), Vec3::zeros(), 1.0), &mut state);
    (first, later)
}

fn tension_and_compression_are_told_apart<L: BondLaw>(law: L) {
    // Normal stress E strain; tensile strength 1e5 Pa (strain 1e-3), compressive 1e7 Pa (strain 1e-1).
    let weak_in_tension = properties().with_strength(BondStrength { tensile: 1e5, compressive: 1e7, shear: 1e9 });
    let (response, later) = stretched(&law, &weak_in_tension, 2e-3);
    assert!(response.broken && later.broken, "stretched past the tensile strength");
    assert_eq!(response, BondResponse::BROKEN);
    let (response, _) = stretched(&law, &weak_in_tension, -2e-3);
    assert!(!response.broken, "the same stress in compression is below the compressive strength");
    assert!(response.force_on_i.x < 0.0, "a compressed bond pushes i away from j");
    let (response, _) = stretched(&law, &weak_in_tension, -0.2);
    assert!(response.broken, "compressed past the compressive strength");
    // Without a strength nothing breaks, even at 50 % strain.
    assert!(!stretched(&law, &properties(), 0.5).0.broken);
}

#[test]
fn tension_and_compression_are_told_apart_incremental() {
    tension_and_compression_are_told_apart(PotyondyCundall);
}

#[test]
fn tension_and_compression_are_told_apart_total() {
    tension_and_compression_are_told_apart(TotalRotation);
}

fn a_sheared_bond_breaks_in_shear<L: BondLaw>(law: L) {
    // Shear stress K_t delta / A = G delta / l_b; G = E / 2.6: delta = 1e-3 l_b gives 3.85e4 Pa.
    let p = properties().with_strength(BondStrength { tensile: 1e9, compressive: 1e9, shear: 3e4 });
    let l = p.rest_length;
    let mut state = law.new_state(&p, &at(Vec3::new(l, 0.0, 0.0), Vec3::zeros(), 1.0));
    let sheared = Vec3::new(l, 1e-3 * l, 0.0);
    let response = law.evaluate(&p, &at(sheared, Vec3::new(0.0, 1e-3 * l, 0.0), 1.0), &mut state);
    assert!(response.broken);
    let expected_stress = p.shear_stiffness * 1e-3 * l / p.area;
    assert!(expected_stress > 3e4 && expected_stress < 4e4);
}

#[test]
fn a_sheared_bond_breaks_in_shear_incremental() {
    a_sheared_bond_breaks_in_shear(PotyondyCundall);
}

#[test]
fn a_sheared_bond_breaks_in_shear_total() {
    a_sheared_bond_breaks_in_shear(TotalRotation);
}

#[test]
fn the_stresses_are_those_of_the_bond_cylinder() {
    let p = properties();
    let strength = BondStrength { tensile: 1.0, compressive: 2.0, shear: 3.0 };
    // F_n/A + |M_t| r/I just above and below the tensile strength of 1 Pa.
    let bending = 0.25 * p.moment_of_area / p.radius;
    assert_eq!(strength.failure(&p, 0.76 * p.area, 0.0, 0.0, bending), Some(BondFailure::Tension));
    assert_eq!(strength.failure(&p, 0.74 * p.area, 0.0, 0.0, bending), None);
    // A compressed, bent bond: -F_n/A + |M_t| r/I = 1.75 Pa < 2, while its convex side is at -1.5 + 0.25 < 1.
    assert_eq!(strength.failure(&p, -1.5 * p.area, 0.0, 0.0, bending), None);
    assert_eq!(strength.failure(&p, -1.8 * p.area, 0.0, 0.0, bending), Some(BondFailure::Compression));
    // Bent alone to 1.25 Pa: the convex side fails in tension.
    assert_eq!(strength.failure(&p, 0.0, 0.0, 0.0, 5.0 * bending), Some(BondFailure::Tension));
    // |F_t|/A + |M_n| r/I_p against 3 Pa.
    let twist = p.polar_moment_of_area / p.radius;
    assert_eq!(strength.failure(&p, 0.0, 2.1 * p.area, twist, 0.0), Some(BondFailure::Shear));
    assert_eq!(strength.failure(&p, 0.0, 1.9 * p.area, twist, 0.0), None);
}
