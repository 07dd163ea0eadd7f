//! A general scene interrupted and resumed from a checkpoint (written as RON text and read back) gives the
//! result of the uninterrupted run, bit for bit, and emits the same later checkpoints; on one part or on
//! several (threads standing in for MPI ranks), whichever count wrote the checkpoint. The scenes carry what a
//! checkpoint must keep: walls with friction (their tangential history) and one that moves (its pose and
//! work), gravity, flexible damped rods beside rigid clumps, a rest detector's count, open and periodic axes.

use crate::domain_general::{flexible, kind, plane};
use dem_bond::PotyondyCundall;
use dem_contact::hertz_mindlin;
use dem_core::{ContactMaterial, Vec3};
use dem_geometry::{AxisBox, OpenSpace, WallMotion};
use dem_integrate::TimeStep;
use dem_integrate::domain::{InProcess, install};
use dem_scene::{
    AxisBoundary, BondLawChoice, Boundaries, EverySphereSample, GeneralCheckpoint, GeneralScene, Measurement,
    NoCheckpoints, ParticleKind, RodModel, SaveError, SaveGeneral, WallSpec, resume_general_watched,
    run_general_checkpointed,
};
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::Path;
use std::rc::Rc;

/// Checkpoints every 8 samples after the first.
const EVERY: usize = 8;

fn scene(particles: Vec<ParticleKind>, walls: Vec<WallSpec>, boundaries: Boundaries) -> GeneralScene {
    GeneralScene {
        particles,
        contact: ContactMaterial::new(1e8, 0.3, 0.5, 0.3).unwrap(),
        contact_law: None,
        bond_law: BondLawChoice::PotyondyCundall,
        boundaries,
        walls,
        gravity: Vec3::new(0.0, 0.0, -9.81),
        seed: 5,
        time_step: Default::default(),
        allow_unstable_time_step: false,
        impact_speed: None,
        duration: 0.01,
        sample_interval: 2e-4,
        // The rest detector runs (its count is part of a checkpoint); a fall this short never rests.
        stop_when_at_rest: Some(1e-3),
        measurements: vec![Measurement::AngleOfRepose { axis: Vec3::new(0.0, 1.0, 0.0), from_time: 0.0 }],
        max_estimated_hours: 24.0,
        replicas: 1,
    }
}

/// A mixture poured onto a sliding frictional floor between two closing walls, open on every axis.
fn pour() -> GeneralScene {
    let (min, max) = (Vec3::new(0.0, 0.0, 0.0006), Vec3::new(0.008, 0.008, 0.014));
    let walls = vec![
        plane(Vec3::zeros(), Vec3::z(), WallMotion::Translating { velocity: Vec3::new(0.05, 0.0, 0.0) }),
        plane(Vec3::zeros(), Vec3::x(), WallMotion::Translating { velocity: Vec3::new(0.2, 0.0, 0.0) }),
        plane(Vec3::new(0.008, 0.0, 0.0), -Vec3::x(), WallMotion::Translating { velocity: Vec3::new(-0.2, 0.0, 0.0) }),
    ];
    scene(vec![kind(RodModel::Rigid, 12, min, max), kind(flexible(), 12, min, max)], walls, Boundaries::Open)
}

/// Flexible rods settling on a fixed frictional floor, periodic along x and y.
fn bed() -> GeneralScene {
    let boundaries =
        Boundaries::Axes { x: AxisBoundary::Periodic(0.012), y: AxisBoundary::Periodic(0.006), z: AxisBoundary::Open };
    let (min, max) = (Vec3::new(0.0, 0.0, 0.0006), Vec3::new(0.012, 0.006, 0.006));
    scene(vec![kind(flexible(), 20, min, max)], vec![plane(Vec3::zeros(), Vec3::z(), WallMotion::Fixed)], boundaries)
}

/// Keeps every checkpoint as RON text.
#[derive(Default)]
struct Texts(Vec<String>);

impl SaveGeneral for Texts {
    fn save<S: Serialize, H: Serialize, B: Serialize>(
        &mut self,
        checkpoint: &GeneralCheckpoint<S, H, B>,
    ) -> Result<(), SaveError> {
        self.0.push(ron::ser::to_string_pretty(checkpoint, ron::ser::PrettyConfig::default())?);
        Ok(())
    }
}

/// The scene run through on this thread's transport (none: one part): its result as text (`{:?}` of an
/// `f64` tells every bit of a finite value apart) and its checkpoints.
fn straight(scene: &GeneralScene, every: usize) -> (String, Vec<String>) {
    let mut texts = Texts::default();
    let watch = &mut EverySphereSample(&mut |_, _, _| {});
    let result = run_general_checkpointed(
        scene,
        Path::new("."),
        &hertz_mindlin,
        &PotyondyCundall,
        f64::INFINITY,
        watch,
        every,
        &mut texts,
    )
    .unwrap();
    (format!("{result:?}"), texts.0)
}

/// The checkpoint `text` resumed on this thread's transport: the result as text and the later checkpoints,
/// and how many samples the watch saw.
fn resumed<S: dem_scene::GeneralSpace>(text: &str) -> (String, Vec<String>, usize)
where
    GeneralCheckpoint<S, <Mindlin as dem_contact::ContactLaw>::History, <PotyondyCundall as dem_bond::BondLaw>::State>:
        DeserializeOwned,
{
    let checkpoint = ron::from_str(text).unwrap();
    let mut texts = Texts::default();
    let mut observed = 0;
    let watch = &mut EverySphereSample(&mut |_, _, _| observed += 1);
    let result =
        resume_general_watched::<S, _, _>(checkpoint, &hertz_mindlin, &PotyondyCundall, watch, EVERY, &mut texts)
            .unwrap();
    (format!("{result:?}"), texts.0, observed)
}

type Mindlin = dem_contact::HertzMindlin;

/// `job` on each of `parts` threads, each with its part of an in-process transport.
fn on_parts<T: Send>(parts: usize, job: impl Fn() -> T + Sync) -> Vec<T> {
    std::thread::scope(|scope| {
        let handles: Vec<_> = InProcess::parts(parts)
            .into_iter()
            .map(|transport| {
                let job = &job;
                scope.spawn(move || {
                    install(Rc::new(transport));
                    job()
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

/// Run straight, with checkpoints, then resumed from the second checkpoint on `resume_parts` parts after the
/// checkpoints were written on `write_parts`: the same result and later checkpoints as one part straight.
fn resumes_to_the_same_bits<S: dem_scene::GeneralSpace>(scene: &GeneralScene, write_parts: usize, resume_parts: usize)
where
    GeneralCheckpoint<S, <Mindlin as dem_contact::ContactLaw>::History, <PotyondyCundall as dem_bond::BondLaw>::State>:
        DeserializeOwned,
{
    let (uninterrupted, _) = straight(scene, 0);
    let (checkpointed, saved) = straight(scene, EVERY);
    assert_eq!(checkpointed, uninterrupted, "saving checkpoints changes nothing");
    let samples = uninterrupted.matches("GeneralSample {").count();
    // Every EVERY samples after the first, never at the last.
    assert_eq!(saved.len(), (samples - 2) / EVERY, "one checkpoint every {EVERY} samples");
    assert!(saved.len() >= 3, "{} checkpoints", saved.len());
    // A checkpoint is the same text on every count of parts.
    let written = if write_parts == 1 {
        saved.clone()
    } else {
        let all = on_parts(write_parts, || straight(scene, EVERY));
        for (rank, (result, texts)) in all.iter().enumerate() {
            assert!(*result == uninterrupted, "{write_parts} parts, rank {rank}: the result differs");
            assert!(*texts == saved, "{write_parts} parts, rank {rank}: a checkpoint differs from one part's");
        }
        all[0].1.clone()
    };
    let from = &written[1];
    let runs = if resume_parts == 1 { vec![resumed::<S>(from)] } else { on_parts(resume_parts, || resumed::<S>(from)) };
    for (rank, (result, later, observed)) in runs.iter().enumerate() {
        let what = format!("written on {write_parts}, resumed on {resume_parts} parts, rank {rank}");
        assert!(*result == uninterrupted, "{what}: the result differs:\n{result}\n{uninterrupted}");
        assert!(*later == saved[2..], "{what}: the later checkpoints differ");
        assert_eq!(*observed, samples - (2 * EVERY + 1), "{what}: each later sample is observed once");
    }
}

#[test]
fn a_resumed_pour_of_a_mixture_onto_moving_frictional_walls_gives_the_uninterrupted_bits() {
    resumes_to_the_same_bits::<OpenSpace>(&pour(), 1, 1);
}

#[test]
fn a_pour_checkpointed_on_two_parts_resumes_on_three_and_on_one_to_the_same_bits() {
    resumes_to_the_same_bits::<OpenSpace>(&pour(), 2, 3);
    resumes_to_the_same_bits::<OpenSpace>(&pour(), 3, 1);
}

#[test]
fn a_periodic_bed_checkpointed_on_three_parts_resumes_on_two_to_the_same_bits() {
    resumes_to_the_same_bits::<AxisBox>(&bed(), 3, 2);
}

#[test]
fn a_checkpoint_whose_time_step_or_boundaries_were_edited_is_refused() {
    // (An edit that changes neither, a damping ratio, is refused by the checkpoint file's digest: the state
    // keeps no material to compare with.)
    let (_, saved) = straight(&pour(), EVERY);
    let resume = |checkpoint: GeneralCheckpoint<OpenSpace, _, _>| {
        let watch = &mut EverySphereSample(&mut |_, _, _| {});
        resume_general_watched(checkpoint, &hertz_mindlin, &PotyondyCundall, watch, EVERY, &mut NoCheckpoints)
            .unwrap_err()
            .to_string()
    };
    // The step itself: the clock no longer counts its steps.
    let mut checkpoint: GeneralCheckpoint<OpenSpace, _, _> = ron::from_str(&saved[0]).unwrap();
    checkpoint.simulation.time_step *= 0.5;
    let error = resume(checkpoint);
    assert!(error.contains("the clock was edited"), "{error}");
    // The scene's step: it would go on with another step than the one it was run with.
    let mut checkpoint: GeneralCheckpoint<OpenSpace, _, _> = ron::from_str(&saved[0]).unwrap();
    checkpoint.scene.time_step = TimeStep::Fixed(0.5 * checkpoint.simulation.time_step);
    let error = resume(checkpoint);
    assert!(error.contains("but the scene gives"), "{error}");
    // Its boundaries.
    let mut checkpoint: GeneralCheckpoint<OpenSpace, _, _> = ron::from_str(&saved[0]).unwrap();
    // (Periodic along y only: the walls, of normals x and z, still fit the scene.)
    checkpoint.scene.boundaries =
        Boundaries::Axes { x: AxisBoundary::Open, y: AxisBoundary::Periodic(0.1), z: AxisBoundary::Open };
    let error = resume(checkpoint);
    assert!(error.contains("boundaries of the simulation are not the scene's"), "{error}");
}
