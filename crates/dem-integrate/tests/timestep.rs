//! The time-step advisor and `TimeStep::resolve`.

mod support;

use dem_core::{Bodies, BodyKind, Spheres, Vec3};
use dem_geometry::OpenSpace;
use dem_integrate::{LimitSource, TimeStep, TimeStepError, World};
use support::{advice, bond_material, chain, contact_material, rod_world};

/// Two 6-sphere rods a rod's length apart, of `kind`, bonded with `E_b` if flexible; the advisor's answer.
fn two_rods(kind: BodyKind, youngs_modulus: f64) -> dem_integrate::TimeStepAdvice {
    let (mut spheres, mut bodies) = (Spheres::with_capacity(12), Bodies::default());
    support::push_rod(&mut spheres, &mut bodies, 6, Vec3::zeros(), Vec3::y(), Vec3::zeros(), kind);
    support::push_rod(&mut spheres, &mut bodies, 6, Vec3::x() * 6e-3, Vec3::z(), Vec3::zeros(), kind);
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
