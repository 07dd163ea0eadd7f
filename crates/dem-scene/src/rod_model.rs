//! What every rod scene chooses, shared by the studies and the general scenes: the rod model (rigid clumps,
//! or spheres joined by bonds of a material), the bond law, the bonds' optional strength (breakage,
//! Potyondy & Cundall 2004), and the observer (or, for shear flows, the watch) a run calls at its samples.

use crate::scene_error::SceneError;
use dem_bond::{BondLaw, BondStrength};
use dem_core::BondMaterial;
use dem_integrate::World;
use dem_integrate::{Bonds, Sample};
use serde::{Deserialize, Serialize};

/// Called at every sample of a run with the world and what else it may ask of the state: the bond pairs, the
/// fields for snapshots (progress, snapshots).
pub type Observer<'a, S> = dyn FnMut(&World<S>, &dyn Sample) + 'a;

/// What a shear flow shows at its samples: each sample's time, and the whole state at the samples it asks
/// for. A cell decomposed over ranks sums its samples part by part and assembles the whole only when some
/// rank's watch asks for it (a snapshot or a checkpoint due), so a watch that wants it at every sample costs
/// an assembly per sample there.
pub trait Watch<S> {
    /// Whether the whole is wanted at the next sample.
    fn wants_whole(&self) -> bool;
    /// A sample at `time`, s, with the whole when some rank wanted it.
    fn observe(&mut self, time: f64, whole: Option<(&World<S>, &dyn Sample)>);
}

/// An [`Observer`] as a [`Watch`] that wants the whole at every sample.
pub struct EverySample<'a, 'o, S>(pub &'a mut Observer<'o, S>);

impl<S> Watch<S> for EverySample<'_, '_, S> {
    fn wants_whole(&self) -> bool {
        true
    }

    fn observe(&mut self, _time: f64, whole: Option<(&World<S>, &dyn Sample)>) {
        if let Some((world, sample)) = whole {
            (self.0)(world, sample);
        }
    }
}

/// A watch that wants nothing (a rank that computes only).
pub struct Unwatched;

impl<S> Watch<S> for Unwatched {
    fn wants_whole(&self) -> bool {
        false
    }

    fn observe(&mut self, _time: f64, _whole: Option<(&World<S>, &dyn Sample)>) {}
}

/// How the rods are modelled.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum RodModel {
    /// Rigid clumps: the limit of infinitely stiff bonds.
    Rigid,
    /// Spheres joined by bonds of this material.
    Flexible(BondMaterial),
}

/// Which bond law joins the spheres of a flexible rod.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum BondLawChoice {
    /// The paper's incremental bonded-particle model (Potyondy & Cundall 2004).
    #[default]
    PotyondyCundall,
    /// The total formulation from stored reference orientations.
    TotalRotation,
}

/// Checks a scene's `bond_strength`: each strength a finite number > 0, and flexible rods to break.
pub fn check_bond_strength(strength: Option<&BondStrength>, model: &RodModel) -> Result<(), SceneError> {
    let Some(strength) = strength else { return Ok(()) };
    if let Err((name, value)) = strength.validate() {
        let field = match name {
            "tensile" => "bond_strength.tensile",
            "compressive" => "bond_strength.compressive",
            _ => "bond_strength.shear",
        };
        return Err(SceneError::Invalid { field, value, allowed: "a finite number > 0, Pa".into() });
    }
    if matches!(model, RodModel::Rigid) {
        let allowed = "absent: rigid rods have no bonds to break (use `model: Flexible((…))`)".into();
        return Err(SceneError::Invalid { field: "bond_strength", value: strength.tensile, allowed });
    }
    Ok(())
}

/// The bonds of `model` in `world` (none for rigid rods), breaking at `strength` if one is given.
pub fn rod_bonds<S: dem_geometry::Space, B: BondLaw>(
    model: &RodModel,
    bond_law: &B,
    world: &World<S>,
    strength: Option<BondStrength>,
) -> Bonds<B> {
    let mut bonds = match model {
        RodModel::Flexible(material) => Bonds::chain_flexible_bodies(bond_law, world, material),
        RodModel::Rigid => Bonds::new(),
    };
    if let Some(strength) = strength {
        bonds.set_strength(0..bonds.len(), strength);
    }
    bonds
}
