//! The time-step advisor and `TimeStep::resolve`.

use crate::support::{advice, bond_material, chain, contact_material, rod_world};
use dem_core::{Bodies, BodyKind, Spheres, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::{Bonds, LimitSource, TimeStep, TimeStepError, World};

/// Two 6-sphere rods a rod's length apart, of `kind`, bonded with `E_b` if flexible; the advisor's answer.
fn two_rods(kind: BodyKind, youngs_modulus: f64) -> dem_integrate::TimeStepAdvice {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(12), Bodies::default());
    crate::support::push_rod(&mut spheres, &mut bodies, 6, Vec3::zeros(), Vec3::y(), Vec3::zeros(), kind);
    crate::support::push_rod(&mut spheres, &mut bodies, 6, Vec3::x() * 6e-3, Vec3::z(), Vec3::zeros(), kind);
    let world = World::new(spheres, bodies, OpenSpace);
    let bonds = chain(&world, &bond_material(youngs_modulus, 0.0));
    advice(&world, &bonds, Some(&contact_material(0.02)), 1.0)
}

#[test]
fn fixed_step_above_the_limit_is_refused_with_the_limit_and_its_cause() {
    let world = rod_world(6, BodyKind::Flexible, OpenSpace);
    let bonds = chain(&world, &bond_material(1e10, 0.0));
    let advice = advice(&world, &bonds, None, 1.0);
    let limit = advice.stable.limit;
    let error = TimeStep::Fixed(1.5 * limit).resolve(&advice, false).unwrap_err();
    assert!(matches!(error, TimeStepError::AboveStableLimit { .. }));
    let message = error.to_string();
    assert!(message.contains(&format!("{limit:e}")), "no limit in: {message}");
    assert!(message.contains(&advice.stable.source.to_string()), "no cause in: {message}");
    assert!(message.contains("bond"), "the cause is a bond mode: {message}");
    // Below the limit, and above it on purpose, the step is taken as given.
    assert_eq!(TimeStep::Fixed(0.5 * limit).resolve(&advice, false), Ok(0.5 * limit));
    assert_eq!(TimeStep::Fixed(1.5 * limit).resolve(&advice, true), Ok(1.5 * limit));
}

#[test]
fn fraction_gives_that_share_of_the_limit_and_auto_resolves_the_contact() {
    let advice = two_rods(BodyKind::Flexible, 1e8);
    let limit = advice.stable.limit;
    // One multiplication: exact.
    assert_eq!(TimeStep::Fraction(0.5).resolve(&advice, false), Ok(0.5 * limit));
    assert!(TimeStep::Fraction(1.5).resolve(&advice, false).is_err());
    let auto = TimeStep::Auto.resolve(&advice, false).unwrap();
    let contact_time = advice.contact_time.unwrap();
    assert!(auto <= limit && auto <= contact_time / 50.0, "Auto {auto:e}, limit {limit:e}, t_c {contact_time:e}");
}

#[test]
fn rigid_rods_are_limited_by_contacts_alone() {
    let rigid = two_rods(BodyKind::Rigid, 1e10);
    assert!(matches!(rigid.stable.source, LimitSource::Contact { .. }), "set by {}", rigid.stable.source);
    // Stiff flexible rods of the same shape are limited by their bonds, far below.
    let flexible = two_rods(BodyKind::Flexible, 1e10);
    assert!(!matches!(flexible.stable.source, LimitSource::Contact { .. }));
    assert!(flexible.stable.limit < 0.5 * rigid.stable.limit);
}

#[test]
fn bond_limit_scales_as_one_over_root_youngs_modulus() {
    let soft = two_rods(BodyKind::Flexible, 1e9);
    let stiff = two_rods(BodyKind::Flexible, 1e11);
    assert_eq!(soft.stable.source, stiff.stable.source);
    // Every bond stiffness is proportional to E_b (undamped): omega ~ sqrt(E_b), limit ~ 1/sqrt(E_b);
    // only round-off separates the ratio from 10.
    let ratio = soft.stable.limit / stiff.stable.limit;
    assert!((ratio - 10.0).abs() < 1e-12 * 10.0, "ratio {ratio}");
}

/// Two free spheres 6 mm apart.
fn two_spheres() -> World<OpenSpace> {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(2), Bodies::default());
    for k in 0..2 {
        let body = bodies.push(1, BodyKind::Flexible);
        spheres.push(Vec3::x() * (6e-3 * k as f64), crate::support::RADIUS, crate::support::DENSITY, body);
    }
    World::new(spheres, bodies, OpenSpace)
}

#[test]
fn rigid_rods_in_a_shear_flow_are_limited_by_their_contacts_at_the_clump_mobility() {
    // The paper's rigid-rod shear scene (6 spheres, d = 1 mm, rho = 2500, E = 1e8, nu = 0.3) at 100 1/s:
    // impacts up to 2 gamma_dot L = 1.2 m/s. Its limit does not depend on the number of rods.
    let (mut spheres, mut bodies) = (Spheres::with_capacity(12), Bodies::default());
    crate::support::push_rod(&mut spheres, &mut bodies, 6, Vec3::zeros(), Vec3::y(), Vec3::zeros(), BodyKind::Rigid);
    crate::support::push_rod(&mut spheres, &mut bodies, 6, Vec3::x() * 6e-3, Vec3::z(), Vec3::zeros(), BodyKind::Rigid);
    let world = World::new(spheres, bodies, OpenSpace);
    let bonds = chain(&world, &bond_material(1e8, 0.0));
    let rigid = advice(&world, &bonds, Some(&contact_material(0.0)), 1.2);
    println!("rigid rods at 1.2 m/s: stable {:.4e} s, recommended {:.4e} s", rigid.stable.limit, rigid.recommended);
    assert!(matches!(rigid.stable.source, LimitSource::Contact { .. }), "set by {}", rigid.stable.source);
    // The rod's most mobile point (its end, hit across the rod) is 1/0.512 sphere masses: the contact
    // limit is sqrt(1/0.512) = 1.40 times that of two free spheres (round-off apart).
    let free = advice(&two_spheres(), &Bonds::<dem_bond::PotyondyCundall>::new(), Some(&contact_material(0.0)), 1.2);
    // The peak overlap differs too (it is taken for the lightest body, a sphere here, a rod there):
    // K ~ delta_max^(1/2) ~ m*^(1/5), so the ratio is sqrt(1/0.512) 6^(-1/10).
    let expected = (1.0 / 0.512_f64).sqrt() * 6f64.powf(-0.1);
    let ratio = rigid.stable.limit / free.stable.limit;
    assert!((ratio / expected - 1.0).abs() < 1e-3, "ratio {ratio}, expected {expected} (mobility to 4 digits)");
}

#[test]
fn with_friction_the_sticking_spring_sets_the_contact_limit() {
    let material = dem_core::ContactMaterial::new(1e8, 0.3, 0.5, 0.0).unwrap();
    let world = two_spheres();
    let bonds = Bonds::<dem_bond::PotyondyCundall>::new();
    let with_friction = advice(&world, &bonds, Some(&material), 1.0);
    let frictionless = advice(&world, &bonds, Some(&contact_material(0.0)), 1.0);
    assert!(matches!(with_friction.stable.source, LimitSource::ContactTangential { .. }));
    assert!(matches!(frictionless.stable.source, LimitSource::Contact { .. }));
    // Two free spheres: omega_t^2 / omega_n^2 = (K_t/K_n)(w_t/w_n) = (2 (1 - nu)/(2 - nu)) 3.5 = 2.88.
    let expected = (2.0 * 0.7 / 1.7 * 3.5f64).sqrt();
    let ratio = frictionless.stable.limit / with_friction.stable.limit;
    assert!((ratio / expected - 1.0).abs() < 1e-12, "ratio {ratio}, expected {expected}");
}
