//! Bonds that break (`bond_strength`): a strength no load reaches changes nothing, to the last bit; a weak
//! one breaks bonds in a collision, which are then counted and no longer drawn; a strength is refused where
//! it cannot apply.

use dem_bond::{BondStrength, PotyondyCundall};
use dem_contact::frictionless_hertz;
use dem_core::{BondMaterial, ContactMaterial};
use dem_scene::{CollisionScene, RodGeometry, RodModel, run_collision};

fn scene(strength: Option<BondStrength>) -> CollisionScene {
    CollisionScene {
        rod: RodGeometry { spheres: 6, sphere_diameter: 1e-3, density: 2500.0 },
        model: RodModel::Flexible(BondMaterial::new(1e8, 0.3, 0.676).unwrap()),
        bond_law: Default::default(),
        contact: ContactMaterial::new(1e8, 0.3, 0.0, 0.010650).unwrap(),
        contact_law: None,
        calibrate_rigid_cor: None,
        bond_strength: strength,
        impact_speed: 1.0,
        gap: 0.05e-3,
        time_step: Default::default(),
        allow_unstable_time_step: false,
        separation_distance: 0.5e-3,
        max_time: 0.05,
        sample_interval: 1e-5,
        max_estimated_hours: 24.0,
    }
}

fn strength(pa: f64) -> Option<BondStrength> {
    Some(BondStrength { tensile: pa, compressive: pa, shear: pa })
}

#[test]
fn a_strength_no_load_reaches_changes_nothing() {
    let collide = |s| run_collision(&scene(s), &frictionless_hertz, &PotyondyCundall, &mut |_, _| {}).unwrap();
    let (without, with) = (collide(None), collide(strength(1e300)));
    assert_eq!(with.broken_bonds, 0);
    assert_eq!(without, with, "the failure check reads the loads, it does not change them");
}

#[test]
fn weak_bonds_break_in_the_impact_and_are_no_longer_drawn() {
    // At 1 m/s the struck rod's bonds carry stresses between 5e5 and 6e5 Pa at most (6e5 Pa breaks none, the
    // COR is the unbreakable rods' 0.75549; 5e5 Pa breaks some). At 3e5 Pa bonds fail, and a broken bond is
    // not drawn: the observer's bond list shrinks below the 10 bonds. The fragments of a broken rod touch
    // each other, so the collision never counts as over: the run ends at `max_time`, saying so.
    let mut drawn = Vec::new();
    let outcome = run_collision(&scene(strength(3e5)), &frictionless_hertz, &PotyondyCundall, &mut |_, sample| {
        drawn.push(sample.bond_pairs().len())
    });
    assert_eq!(drawn[0], 10, "every bond is drawn before the impact");
    let last = *drawn.last().unwrap();
    assert!(last < 10, "no bond broke at 3e5 Pa");
    assert!(drawn.windows(2).all(|w| w[1] <= w[0]), "a broken bond stays broken: {drawn:?}");
    assert!(matches!(outcome, Err(dem_scene::CollisionError::Unfinished { .. })), "{outcome:?}");
    let unbroken = run_collision(&scene(strength(6e5)), &frictionless_hertz, &PotyondyCundall, &mut |_, _| {}).unwrap();
    assert_eq!(unbroken.broken_bonds, 0);
    assert!((unbroken.cor - 0.75549).abs() < 1e-5, "{}", unbroken.cor);
}

#[test]
fn a_strength_is_refused_where_it_cannot_apply() {
    let error = scene(strength(-1.0)).validate().unwrap_err();
    assert_eq!(error.field().as_deref(), Some("bond_strength.tensile"), "{error}");
    let weak_shear = Some(BondStrength { tensile: 1e6, compressive: 1e6, shear: f64::NAN });
    let error = scene(weak_shear).validate().unwrap_err();
    assert_eq!(error.field().as_deref(), Some("bond_strength.shear"), "{error}");
    let rigid = CollisionScene { model: RodModel::Rigid, ..scene(strength(1e6)) };
    let error = rigid.validate().unwrap_err();
    assert_eq!(error.field().as_deref(), Some("bond_strength"), "{error}");
    assert!(error.to_string().contains("rigid rods have no bonds to break"), "{error}");
}
