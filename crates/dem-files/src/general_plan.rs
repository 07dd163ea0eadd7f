//! The plan of a general scene (`Scene((…))`): every check before its first step, with the laws it names.

use crate::laws::{WithLaws, with_laws};
use crate::scene::folder_of;
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::ContactMaterial;
use dem_scene::GeneralScene;
use dem_scene::RunPlan;
use dem_scene::run::{GeneralError, plan_general};
use std::path::Path;

/// The plan of a general scene read from `origin` (its files are read relative to it), within `memory`
/// bytes.
pub fn plan(scene: &GeneralScene, origin: &str, memory: f64) -> Result<RunPlan, GeneralError> {
    struct Plan<'a> {
        scene: &'a GeneralScene,
        folder: &'a Path,
        memory: f64,
    }
    impl WithLaws for Plan<'_> {
        type Output = Result<RunPlan, GeneralError>;
        fn run<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C>(
            self,
            contact: &F,
            bond: &B,
        ) -> Self::Output {
            plan_general(self.scene, self.folder, contact, bond, self.memory)
        }
    }
    with_laws(&scene.contact_law(), scene.bond_law, Plan { scene, folder: folder_of(origin), memory })
}
