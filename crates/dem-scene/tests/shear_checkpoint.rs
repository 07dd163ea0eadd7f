//! A shear cell interrupted and resumed from a checkpoint (written as RON text and read back) gives the
//! result of the uninterrupted run, bit for bit, and emits the same later checkpoints.

use dem_bond::PotyondyCundall;
use dem_contact::{frictionless_hertz, hertz_mindlin};
use dem_core::{BondMaterial, ContactMaterial};
use dem_integrate::TimeStep;
use dem_scene::{
    BoxEdges, RodGeometry, RodModel, ShearCellResult, ShearCellScene, ShearCheckpoint, resume_shear_cell,
    run_shear_cell, run_shear_cell_with_checkpoints,
};

/// A small cell (2 rod lengths, 55 rods) sheared to a strain of 0.2, sampled every 0.01.
fn scene(model: RodModel, friction: f64) -> ShearCellScene {
    ShearCellScene {
        rod: RodGeometry { spheres: 6, sphere_diameter: 1e-3, density: 2500.0 },
        model,
        bond_law: Default::default(),
        contact: ContactMaterial::new(1e8, 0.3, friction, 0.010650).unwrap(),
        contact_law: None,
        calibrate_cor: None,
        bond_strength: None,
        solid_fraction: 0.1,
        box_edges: BoxEdges::RodLengths(2.0, 2.0, 2.0),
        shear_rate: 100.0,
        seed: 1,
        time_step: TimeStep::Fixed(2e-6),
        allow_unstable_time_step: false,
        total_strain: 0.2,
        averaging_start_strain: 0.05,
        sample_interval_strain: 0.01,
        averaging_blocks: 5,
        replicas: 1,
        max_estimated_hours: dem_scene::budget::DEFAULT_MAX_HOURS,
    }
}

/// Checkpoints every 6 samples, as RON text.
const EVERY: usize = 6;

fn ron_text<T: serde::Serialize>(value: &T) -> String {
    ron::ser::to_string_pretty(value, ron::ser::PrettyConfig::default()).unwrap()
}

#[test]
fn a_resumed_shear_cell_of_flexible_frictional_rods_gives_the_uninterrupted_result() {
    let mut scene = scene(RodModel::Flexible(BondMaterial::new(1e8, 0.3, 0.676).unwrap()), 0.5);
    scene.time_step = TimeStep::Fixed(5e-7); // below the bonds' stable limit, 7.9e-7 s
    let uninterrupted = run_shear_cell(&scene, &hertz_mindlin, &PotyondyCundall, &mut |_, _| {}).unwrap();
    let mut saved = Vec::new();
    let checkpointed =
        run_shear_cell_with_checkpoints(&scene, &hertz_mindlin, &PotyondyCundall, &mut |_, _| {}, EVERY, &mut |c| {
            saved.push(ron_text(c));
            Ok(())
        })
        .unwrap();
    assert_eq!(checkpointed, uninterrupted, "saving checkpoints changes nothing");
    assert_eq!(saved.len(), uninterrupted.samples.len() / EVERY);
    assert!(uninterrupted.samples.iter().any(|s| s.contacts > 0));

    // Interrupted after the second checkpoint: resume from its text.
    let checkpoint: ShearCheckpoint<_, _> = ron::from_str(&saved[1]).unwrap();
    assert_eq!(checkpoint.samples.len(), 2 * EVERY);
    let mut later = Vec::new();
    let mut observed = 0;
    let resumed =
        resume_shear_cell(checkpoint, &hertz_mindlin, &PotyondyCundall, &mut |_, _| observed += 1, EVERY, &mut |c| {
            later.push(ron_text(c));
            Ok(())
        })
        .unwrap();
    assert_eq!(resumed, uninterrupted);
    assert_eq!(observed, uninterrupted.samples.len() - 2 * EVERY, "each later sample is observed once");
    assert_eq!(later, saved[2..], "the resumed run emits the same later checkpoints");
}

#[test]
fn a_resumed_shear_cell_of_rigid_rods_gives_the_uninterrupted_result() {
    let scene = scene(RodModel::Rigid, 0.0);
    let mut saved = Vec::new();
    let uninterrupted: ShearCellResult = run_shear_cell_with_checkpoints(
        &scene,
        &frictionless_hertz,
        &PotyondyCundall,
        &mut |_, _| {},
        EVERY,
        &mut |c| {
            saved.push(ron_text(c));
            Ok(())
        },
    )
    .unwrap();
    let checkpoint: ShearCheckpoint<_, _> = ron::from_str(&saved[0]).unwrap();
    let resumed =
        resume_shear_cell(checkpoint, &frictionless_hertz, &PotyondyCundall, &mut |_, _| {}, 0, &mut |_| Ok(()))
            .unwrap();
    assert_eq!(resumed, uninterrupted);
}

#[test]
fn a_checkpoint_of_another_box_is_refused() {
    let scene = scene(RodModel::Rigid, 0.0);
    let mut first = None;
    run_shear_cell_with_checkpoints(&scene, &frictionless_hertz, &PotyondyCundall, &mut |_, _| {}, EVERY, &mut |c| {
        first.get_or_insert_with(|| c.clone());
        Ok(())
    })
    .unwrap();
    let mut checkpoint = first.unwrap();
    checkpoint.scene.box_edges = BoxEdges::RodLengths(2.0, 3.0, 2.0);
    let refused =
        resume_shear_cell(checkpoint, &frictionless_hertz, &PotyondyCundall, &mut |_, _| {}, 0, &mut |_| Ok(()));
    let error = refused.unwrap_err().to_string();
    assert_eq!(error, "inconsistent checkpoint: the box of the simulation is not the scene's");
}
