//! Resuming a general scene from its checkpoint ([`crate::general_state`]): the simulation made again from its
//! state, the laws and the walls made again from its scene (a checkpoint stores data, not code), every part
//! checked; the run then gives the uninterrupted run's result bit for bit, on any number of ranks, whichever
//! count wrote the checkpoint.

use crate::general_state::{GeneralCheckpoint, GeneralSpace, SaveGeneral};
use crate::run::{Checkpointing, GeneralError, GeneralResult, Progress, SphereWatch, finish, scene_walls};
use crate::scene::GeneralScene;
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::ContactMaterial;
use dem_integrate::{CheckpointError, Simulation};
use std::path::PathBuf;

/// Continues the general scene of `checkpoint` to its end with the laws its scene names (the caller makes
/// them, as for [`crate::run_general`]); `watch` sees every later sample, and `save` every
/// `checkpoint_every`-th, counted from the start of the run. On the ranks of an installed transport the
/// scene is decomposed over them, however many wrote the checkpoint.
pub fn resume_general_watched<S: GeneralSpace, C: ContactLaw + Clone + 'static, B: BondLaw + Clone>(
    checkpoint: GeneralCheckpoint<S, C::History, B::State>,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    watch: &mut dyn SphereWatch,
    checkpoint_every: usize,
    save: &mut impl SaveGeneral,
) -> Result<GeneralResult, GeneralError> {
    let Restored { simulation, scene, folder, impact_speed, stable_time_step, progress } =
        restore(checkpoint, make_contact, bond_law)?;
    let checkpoints = Checkpointing { every: checkpoint_every, save, folder: &folder, impact_speed };
    finish(&scene, simulation, stable_time_step, Some(progress), watch, checkpoints)
}

/// Every check [`resume_general_watched`] makes before its first step, without stepping.
pub fn check_general_checkpoint<S: GeneralSpace, C: ContactLaw + Clone + 'static, B: BondLaw + Clone>(
    checkpoint: GeneralCheckpoint<S, C::History, B::State>,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<(), GeneralError> {
    restore(checkpoint, make_contact, bond_law).map(|_| ())
}

/// A checkpoint made a simulation again, with the rest of what it holds.
struct Restored<S: GeneralSpace, C: ContactLaw, B: BondLaw> {
    simulation: Simulation<S, C, B, S::Hook>,
    scene: GeneralScene,
    folder: PathBuf,
    impact_speed: f64,
    stable_time_step: f64,
    progress: Progress,
}

/// The simulation of a checkpoint, walls attached, every part checked.
fn restore<S: GeneralSpace, C: ContactLaw + Clone + 'static, B: BondLaw + Clone>(
    checkpoint: GeneralCheckpoint<S, C::History, B::State>,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<Restored<S, C, B>, GeneralError> {
    let GeneralCheckpoint { scene, folder, impact_speed, stable_time_step, simulation, samples, most_kinetic, quiet } =
        checkpoint;
    scene.validate()?;
    let inconsistent = |what: String| GeneralError::Checkpoint(CheckpointError::Inconsistent(what));
    if simulation.world.space.periodic_lengths() != scene.boundaries.periodic_lengths() {
        return Err(inconsistent("the boundaries of the simulation are not the scene's".into()));
    }
    if samples.last().is_none_or(|s| s.time != simulation.world.time) {
        return Err(inconsistent("the last sample is not at the simulation's time".into()));
    }
    let walls = scene_walls(&scene, &folder, make_contact, |_, _| Ok(()))?;
    if walls.is_empty() && !simulation.walls.is_empty() {
        return Err(inconsistent("the checkpoint holds the state of walls its scene does not have".into()));
    }
    let hook = S::hook(&scene.boundaries);
    let mut simulation = Simulation::from_checkpoint(simulation, make_contact(&scene.contact), bond_law.clone(), hook)
        .map_err(GeneralError::Checkpoint)?;
    if !walls.is_empty() {
        simulation = simulation.try_with_walls(walls.clone()).map_err(GeneralError::Checkpoint)?;
    }
    // The time step must be the one the scene gives for this world.
    let advice = crate::law_choice::contact_advice(
        scene.contact_law.as_ref(),
        &simulation.bonds,
        &simulation.world,
        &scene.contact,
        make_contact,
        impact_speed,
    )
    .including(&walls.time_step_limits(&simulation.world, impact_speed));
    let dt = scene.time_step.resolve(&advice, scene.allow_unstable_time_step)?;
    crate::law_choice::check_resumed_step(simulation.time_step(), stable_time_step, dt, advice.stable.limit)
        .map_err(GeneralError::Checkpoint)?;
    simulation.check_space()?;
    let progress = Progress { samples, most_kinetic, quiet };
    Ok(Restored { simulation, scene, folder, impact_speed, stable_time_step, progress })
}
