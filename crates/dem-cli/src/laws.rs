//! The one place where the concrete laws are chosen, from the scene: frictionless Hertz when `mu = 0`
//! (no tangential history is kept), Hertz–Mindlin otherwise; the bond law the scene names. Each choice
//! monomorphises the whole run.

use dem_bond::{PotyondyCundall, TotalRotation};
use dem_contact::{frictionless_hertz, hertz_mindlin};
use dem_geometry::{OpenSpace, ShearedBox};
use dem_shear::{
    BondLawChoice, CollisionError, CollisionResult, CollisionScene, Observer, ShearCellError, ShearCellResult,
    ShearCellScene, run_collision, run_shear_cell,
};

/// Runs a collision with the laws its scene asks for.
pub fn collide(
    scene: &CollisionScene,
    observe: &mut Observer<'_, OpenSpace>,
) -> Result<CollisionResult, CollisionError> {
    match (scene.contact.friction == 0.0, scene.bond_law) {
        (true, BondLawChoice::PotyondyCundall) => run_collision(scene, &frictionless_hertz, &PotyondyCundall, observe),
        (true, BondLawChoice::TotalRotation) => run_collision(scene, &frictionless_hertz, &TotalRotation, observe),
        (false, BondLawChoice::PotyondyCundall) => run_collision(scene, &hertz_mindlin, &PotyondyCundall, observe),
        (false, BondLawChoice::TotalRotation) => run_collision(scene, &hertz_mindlin, &TotalRotation, observe),
    }
}

/// Runs a shear flow with the laws its scene asks for; `observe` sees every sample.
pub fn shear(
    scene: &ShearCellScene,
    observe: &mut Observer<'_, ShearedBox>,
) -> Result<ShearCellResult, ShearCellError> {
    match (scene.contact.friction == 0.0, scene.bond_law) {
        (true, BondLawChoice::PotyondyCundall) => run_shear_cell(scene, &frictionless_hertz, &PotyondyCundall, observe),
        (true, BondLawChoice::TotalRotation) => run_shear_cell(scene, &frictionless_hertz, &TotalRotation, observe),
        (false, BondLawChoice::PotyondyCundall) => run_shear_cell(scene, &hertz_mindlin, &PotyondyCundall, observe),
        (false, BondLawChoice::TotalRotation) => run_shear_cell(scene, &hertz_mindlin, &TotalRotation, observe),
    }
}

/// Calibrates `beta_c` on rigid rods with the scene's contact law.
pub fn calibrate(scene: &CollisionScene, target: f64) -> Result<f64, CollisionError> {
    let calibration = if scene.contact.friction == 0.0 {
        dem_shear::calibrate_contact_damping(scene, target, &frictionless_hertz, &PotyondyCundall)?
    } else {
        dem_shear::calibrate_contact_damping(scene, target, &hertz_mindlin, &PotyondyCundall)?
    };
    Ok(calibration.damping_ratio)
}
