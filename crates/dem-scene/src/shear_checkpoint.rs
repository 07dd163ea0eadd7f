//! Checkpoints of a shear cell: the scene, the simulation between two steps and the samples so far, so that
//! a run of hours survives an interruption. Resuming gives the result the uninterrupted run gives, bit for
//! bit (the laws are chosen again from the scene; a checkpoint stores data, not code).

use crate::rod_model::{EverySample, Observer, Watch};
use crate::shear_cell::{ShearCellResult, ShearRun};
use crate::shear_scene::ShearCellError;
use crate::shear_state::{SaveCheckpoint, ShearCheckpoint};
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::ContactMaterial;
use dem_geometry::ShearedBox;
use dem_integrate::{CheckpointError, Simulation};
use dem_shear::lees_edwards::LeesEdwards;

/// Continues the shear cell of `checkpoint` to its total strain with the laws its scene names (the caller
/// makes them, as for [`crate::run_shear_cell`]); `observe` sees every later sample, and `save` every
/// `checkpoint_every`-th one, counted from the start of the run.
pub fn resume_shear_cell<C: ContactLaw + Clone, B: BondLaw + Clone>(
    checkpoint: ShearCheckpoint<C::History, B::State>,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    observe: &mut Observer<'_, ShearedBox>,
    checkpoint_every: usize,
    save: &mut SaveCheckpoint<'_, C::History, B::State>,
) -> Result<ShearCellResult, ShearCellError> {
    resume_shear_cell_watched(checkpoint, make_contact, bond_law, &mut EverySample(observe), checkpoint_every, save)
}

/// [`resume_shear_cell`] with a [`Watch`] (see [`crate::run_shear_cell_watched`]).
pub fn resume_shear_cell_watched<C: ContactLaw + Clone, B: BondLaw + Clone>(
    checkpoint: ShearCheckpoint<C::History, B::State>,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    watch: &mut dyn Watch<ShearedBox>,
    checkpoint_every: usize,
    save: &mut SaveCheckpoint<'_, C::History, B::State>,
) -> Result<ShearCellResult, ShearCellError> {
    restore(checkpoint, make_contact, bond_law)?.finish(watch, checkpoint_every, save)
}

/// Every check [`resume_shear_cell`] makes before its first step, without stepping.
pub fn check_shear_checkpoint<C: ContactLaw, B: BondLaw + Clone>(
    checkpoint: ShearCheckpoint<C::History, B::State>,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<(), ShearCellError> {
    restore(checkpoint, make_contact, bond_law).map(|_| ())
}

/// The run of a checkpoint, every part checked.
fn restore<C: ContactLaw, B: BondLaw + Clone>(
    checkpoint: ShearCheckpoint<C::History, B::State>,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<ShearRun<C, B>, ShearCellError> {
    let ShearCheckpoint { scene, stable_time_step, simulation, samples } = checkpoint;
    scene.validate()?;
    let inconsistent = |what: String| ShearCellError::Checkpoint(CheckpointError::Inconsistent(what));
    if simulation.world.space.lengths() != scene.box_lengths() {
        return Err(inconsistent("the box of the simulation is not the scene's".into()));
    }
    if samples.last().is_none_or(|s| s.time != simulation.world.time) {
        return Err(inconsistent("the last sample is not at the simulation's time".into()));
    }
    let driver = LeesEdwards { shear_rate: scene.shear_rate };
    let simulation = Simulation::from_checkpoint(simulation, make_contact(&scene.contact), bond_law.clone(), driver)?;
    // The time step must be the one the scene gives for this world.
    let advice = crate::law_choice::contact_advice(
        scene.contact_law.as_ref(),
        &simulation.bonds,
        &simulation.world,
        &scene.contact,
        make_contact,
        scene.impact_speed(),
    );
    let dt = scene.time_step.resolve(&advice, scene.allow_unstable_time_step)?;
    let stored = simulation.time_step();
    crate::law_choice::check_resumed_step(stored, stable_time_step, dt, advice.stable.limit)?;
    Ok(ShearRun { scene, simulation, samples, stable_time_step })
}
