//! Building and running a general scene: the rods of every kind placed (checked for overlaps), their
//! bonds, the walls with their own materials, gravity, the time step from the stiffest thing present
//! (bonds, particle contacts, wall contacts), then velocity Verlet to `duration` (or until the packing is at
//! rest), sampling energies, wall forces and measurements every `sample_interval`.
//!
//! The energy books close with gravity and moving walls: `E_kin + E_bond + E_contact + W_dissipated
//! + U_gravity - W_walls` stays constant to the integrator's error, `U_gravity = -sum m g . x`.

use crate::budget::{BudgetError, Cost, RunPlan};
pub use crate::general_sample::GeneralSample;
use crate::general_state::{GeneralCheckpoint, NoCheckpoints, SaveGeneral};
use crate::placement::{Placed, PlacementError, first_overlap, place_kind};
use crate::scene::{Boundaries, GeneralScene, Measurement};
use crate::shear_scene::SaveError;
use crate::{RodModel, SceneError, push_rod};
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::{Bodies, BodyKind, ContactMaterial, Spheres, Vec3};
use dem_geometry::{AxisBox, GeometryError, OpenSpace, PeriodicBox, ShearedBox, Space};
use dem_integrate::domain::{Distributed, DomainError, Stepper};
use dem_integrate::{
    Bonds, CheckpointError, Guard, NoHook, Simulation, StepError, StepHook, TimeStepAdvice, TimeStepError, WallSet,
    World,
};
use dem_shear::{Estimate, LeesEdwards};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// Why a general scene could not be built or run.
#[derive(Debug, Error)]
pub enum GeneralError {
    /// A scene value is out of range.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The rods of a kind could not be placed.
    #[error("`particles[{kind}].placement`: {source}")]
    Placement {
        /// The particle kind, from 0.
        kind: usize,
        /// Why.
        source: PlacementError,
    },
    /// Two rods of a lattice or a file overlap.
    #[error(
        "rods {0} and {1} overlap, directly or through a periodic face (a lattice spacing or the file's positions \
         are too close, or a placement box reaches past a periodic box)"
    )]
    Overlap(usize, usize),
    /// The periodic box cannot be made.
    #[error("boundaries: {0}")]
    Geometry(#[from] GeometryError),
    /// The time step cannot be used.
    #[error(transparent)]
    TimeStep(#[from] TimeStepError),
    /// The run blew up.
    #[error(transparent)]
    Step(#[from] StepError),
    /// The run cannot fit or would not finish.
    #[error(transparent)]
    Budget(#[from] BudgetError),
    /// The scene cannot be decomposed over the ranks it was started on.
    #[error(transparent)]
    Domain(#[from] DomainError),
    /// A checkpoint cannot be resumed.
    #[error(transparent)]
    Checkpoint(CheckpointError),
    /// The caller could not save a checkpoint.
    #[error("cannot save a checkpoint: {0}")]
    Save(#[source] SaveError),
}

impl GeneralError {
    /// The scene field the error is about, where there is one.
    pub fn field(&self) -> Option<String> {
        match self {
            GeneralError::Scene(scene) => Some(scene.field()),
            GeneralError::Placement { kind, .. } => Some(format!("particles.{kind}.placement")),
            GeneralError::Overlap(..) => Some("particles".into()),
            GeneralError::Geometry(_) => Some("boundaries".into()),
            GeneralError::TimeStep(_) => Some("time_step".into()),
            GeneralError::Budget(BudgetError::Memory { .. }) => Some("particles".into()),
            GeneralError::Budget(BudgetError::Time { .. }) => Some("max_estimated_hours".into()),
            GeneralError::Step(_) | GeneralError::Domain(_) | GeneralError::Checkpoint(_) | GeneralError::Save(_) => {
                None
            }
        }
    }
}

/// What a general run gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GeneralResult {
    /// Spheres and bodies.
    pub spheres: usize,
    /// Bodies.
    pub bodies: usize,
    /// The time step used, s.
    pub time_step: f64,
    /// The advisor's stable limit, s.
    pub stable_time_step: f64,
    /// Steps taken.
    pub steps: u64,
    /// Whether the run stopped because the packing came to rest.
    pub at_rest: bool,
    /// Bonds broken by the end (with a kind's `bond_strength`).
    pub broken_bonds: usize,
    /// The samples.
    pub samples: Vec<GeneralSample>,
    /// Each measurement's columns summarised: the last value (packing fraction) or the block average from
    /// its start time (angle of repose, stress), with its error (0 for a last value).
    pub measured: Vec<(String, Estimate)>,
}

/// Observes the spheres at every sample (snapshots), with what else it may ask of the state (the bond pairs,
/// the fields) and the time.
pub type SphereObserver<'a> = dyn FnMut(&Spheres, &dyn dem_integrate::Sample, f64) + 'a;

/// What a general scene shows at its samples: each sample's time, and the spheres (with the bond pairs and
/// fields) at the samples it asks for and at the last. A scene decomposed over ranks sums its samples part
/// by part and assembles the whole only when some rank's watch asks for it.
pub trait SphereWatch {
    /// Whether the whole is wanted at the next sample.
    fn wants_whole(&self) -> bool;
    /// A sample at `time`, s, with the whole when some rank wanted it (always at the last sample).
    fn observe(&mut self, time: f64, whole: Option<(&Spheres, &dyn dem_integrate::Sample)>);
}

/// A [`SphereObserver`] as a [`SphereWatch`] that wants the whole at every sample.
pub struct EverySphereSample<'a, 'o>(pub &'a mut SphereObserver<'o>);

impl SphereWatch for EverySphereSample<'_, '_> {
    fn wants_whole(&self) -> bool {
        true
    }

    fn observe(&mut self, time: f64, whole: Option<(&Spheres, &dyn dem_integrate::Sample)>) {
        if let Some((spheres, sample)) = whole {
            (self.0)(spheres, sample, time);
        }
    }
}

/// A watch that wants nothing but the last sample (a rank that computes only).
pub struct SpheresUnwatched;

impl SphereWatch for SpheresUnwatched {
    fn wants_whole(&self) -> bool {
        false
    }

    fn observe(&mut self, _time: f64, _whole: Option<(&Spheres, &dyn dem_integrate::Sample)>) {}
}

/// The built world's parts: spheres, bodies, and what the advisor designs for.
struct Built {
    spheres: Spheres,
    bodies: Bodies,
    /// The kind of each body.
    kinds: Vec<usize>,
    impact_speed: f64,
}

fn build(scene: &GeneralScene, folder: &Path) -> Result<Built, GeneralError> {
    let longest = scene.particles.iter().map(|k| k.rod.length() + k.rod.sphere_diameter).fold(0.0, f64::max);
    let mut placed = Placed::new(longest, scene.boundaries.periodic_lengths());
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(scene.seed);
    let mut kinds = Vec::new();
    for (k, kind) in scene.particles.iter().enumerate() {
        let before = placed.rods().len();
        place_kind(&kind.rod, &kind.placement, &mut placed, &mut rng, folder)
            .map_err(|source| GeneralError::Placement { kind: k, source })?;
        kinds.push((before, placed.rods().len()));
    }
    if let Some((a, b)) = first_overlap(&placed) {
        return Err(GeneralError::Overlap(a, b));
    }
    let spheres_wanted: usize = placed.rods().iter().map(|(_, _, rod)| rod.spheres).sum();
    let mut spheres = Spheres::with_capacity(spheres_wanted);
    let mut bodies = Bodies::default();
    let mut body_kinds = Vec::with_capacity(placed.rods().len());
    for (k, (kind, &(from, to))) in scene.particles.iter().zip(&kinds).enumerate() {
        let body_kind = match kind.model {
            RodModel::Rigid => BodyKind::Rigid,
            RodModel::Flexible(_) => BodyKind::Flexible,
        };
        for (centre, axis, rod) in &placed.rods()[from..to] {
            let velocity = kind.velocity + scene.boundaries.mean_flow(centre);
            push_rod(&mut spheres, &mut bodies, rod, body_kind, *centre, *axis, velocity);
            body_kinds.push(k);
        }
    }
    // The advisor designs for the fastest impact the scene can make: a fall over its height, the initial
    // speeds, and the walls' surfaces; at least 0.1 m/s.
    let (lo, hi) = spheres
        .position
        .iter()
        .fold((Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY)), |(lo, hi), x| (lo.inf(x), hi.sup(x)));
    let height = if scene.gravity.norm() > 0.0 { (hi - lo).dot(&scene.gravity.normalize()).abs() } else { 0.0 };
    let fall = (2.0 * scene.gravity.norm() * height).sqrt();
    let initial = scene.particles.iter().map(|k| k.velocity.norm()).fold(0.0, f64::max);
    let reach = (hi - lo).norm() + spheres.position.iter().map(|x| x.norm()).fold(0.0, f64::max);
    let walls = scene.walls.iter().map(|w| w.surface_speed(reach)).fold(0.0, f64::max);
    // Sheared: rods meet with the mean-flow difference across the longest rod plus fluctuations of the same
    // size (the shear cell's `2 gamma_dot n d_s`).
    let longest_rod = scene.particles.iter().map(|k| k.rod.length()).fold(0.0, f64::max);
    let sheared = scene.boundaries.shear().map_or(0.0, |(shear_rate, _)| 2.0 * shear_rate * longest_rod);
    let impact_speed = scene.impact_speed.unwrap_or((fall + initial + walls + sheared).max(0.1));
    Ok(Built { spheres, bodies, kinds: body_kinds, impact_speed })
}

/// A general scene ready to step: the simulation, the advisor's answer and the plan.
pub type Prepared<S, C, B, H> = (Simulation<S, C, B, H>, TimeStepAdvice, RunPlan);

/// The walls of `scene`, their files read relative to `folder`, each with its law made from its material
/// (the scene's contact material where it names none); `check` sees each wall with its index first.
pub(crate) fn scene_walls<C: ContactLaw + Clone + 'static>(
    scene: &GeneralScene,
    folder: &Path,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    check: impl Fn(usize, &dem_geometry::Wall) -> Result<(), GeneralError>,
) -> Result<WallSet<C>, GeneralError> {
    let mut walls = WallSet::new();
    for (index, spec) in scene.walls.iter().enumerate() {
        let material = spec.material.unwrap_or(scene.contact);
        let wall = spec.build(folder)?;
        check(index, &wall)?;
        walls.push(wall, make_contact(&material));
    }
    Ok(walls)
}

/// The simulation of a general scene at time zero, ready to step, with the advisor's answer and its plan.
/// `make_contact` makes the particles' law and each wall's (from the wall's own material).
pub fn general_simulation<S: Space + Clone, C: ContactLaw + Clone + 'static, B: BondLaw + Clone, H: StepHook<S>>(
    scene: &GeneralScene,
    folder: &Path,
    space: (S, H),
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    memory_limit_bytes: f64,
) -> Result<Prepared<S, C, B, H>, GeneralError> {
    prepare(scene, folder, space, make_contact, bond_law, memory_limit_bytes).map(|(prepared, _)| prepared)
}

/// A [`Prepared`] scene with the impact speed its time step was designed for, m/s.
type PreparedAt<S, C, B, H> = (Prepared<S, C, B, H>, f64);

/// [`general_simulation`], with the impact speed its time step was designed for, m/s.
fn prepare<S: Space + Clone, C: ContactLaw + Clone + 'static, B: BondLaw + Clone, H: StepHook<S>>(
    scene: &GeneralScene,
    folder: &Path,
    (space, hook): (S, H),
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    memory_limit_bytes: f64,
) -> Result<PreparedAt<S, C, B, H>, GeneralError> {
    scene.validate()?;
    let known: f64 = scene.particles.iter().map(|k| k.placement.count().unwrap_or(0.0) * k.rod.spheres as f64).sum();
    Cost::of(known, 0.0).check_memory(memory_limit_bytes)?;
    let Built { spheres, bodies, kinds, impact_speed } = build(scene, folder)?;
    let mut world = World::new(spheres, bodies, space);
    // A sphere placed outside a periodic box re-enters it (in a sheared box, with its velocity jump).
    for k in 0..world.spheres.len() {
        let (position, velocity) = (&mut world.spheres.position[k], &mut world.spheres.velocity[k]);
        world.space.wrap(position, velocity);
    }
    world.gravity = (scene.gravity.norm() > 0.0).then_some(scene.gravity);
    let mut bonds = Bonds::new();
    for (body, &kind) in world.bodies.list.clone().iter().zip(&kinds) {
        if let RodModel::Flexible(material) = &scene.particles[kind].model {
            let first = bonds.len();
            for i in body.first..body.first + body.count.saturating_sub(1) {
                bonds.add(bond_law, &world, i, i + 1, material);
            }
            if let Some(strength) = scene.particles[kind].bond_strength {
                bonds.set_strength(first..bonds.len(), strength);
            }
        }
    }
    // A sphere placed into a wall would be shot out by the overlap's force on the first step.
    let walls = scene_walls(scene, folder, make_contact, |index, wall| {
        let s = &world.spheres;
        let Some((k, contact)) = (0..s.len()).find_map(|k| wall.contact(&s.position[k], s.radius[k]).map(|c| (k, c)))
        else {
            return Ok(());
        };
        let message = format!(
            "overlaps the initial packing: sphere {k} (of rod {}) at {:?} m is {:e} m into it; move the wall or the \
             placement (a random placement keeps its rods inside its `min`–`max` box)",
            s.body[k],
            s.position[k].as_slice(),
            contact.overlap
        );
        Err(SceneError::Conflict { field: "shape", message }.in_item("walls", index).into())
    })?;
    let advice = crate::law_choice::contact_advice(
        scene.contact_law.as_ref(),
        &bonds,
        &world,
        &scene.contact,
        make_contact,
        impact_speed,
    )
    .including(&walls.time_step_limits(&world, impact_speed));
    let dt = scene.time_step.resolve(&advice, scene.allow_unstable_time_step)?;
    if scene.sample_interval < dt {
        let allowed = format!("at least the time step, {dt:e} s");
        return Err(SceneError::Invalid { field: "sample_interval", value: scene.sample_interval, allowed }.into());
    }
    let cost = Cost::of(world.spheres.len() as f64, (scene.duration / dt).ceil());
    cost.check_memory(memory_limit_bytes)?;
    cost.check_time(scene.max_estimated_hours)?;
    let (bodies, bond_count) = (world.bodies.len(), bonds.len());
    let contact = make_contact(&scene.contact);
    let mut simulation =
        Simulation::with_hook(world, contact, bond_law.clone(), bonds, dt, hook).with_guard(Guard::driven());
    if !walls.is_empty() {
        simulation = simulation.with_walls(walls);
    }
    simulation.check_space()?;
    let rods = scene
        .particles
        .iter()
        .map(|k| match &k.model {
            RodModel::Rigid => format!("rigid rods of {} spheres (clumps)", k.rod.spheres),
            RodModel::Flexible(b) => format!(
                "flexible rods of {} spheres ({:?} bonds, E_b = {:e} Pa, beta_b = {})",
                k.rod.spheres, scene.bond_law, b.youngs_modulus, b.damping_ratio
            ),
        })
        .collect::<Vec<_>>()
        .join(", ");
    let plan = RunPlan::new(cost, dt, &advice, bodies, bond_count);
    let plan = RunPlan {
        laws: format!("contact: {}; {} walls; kinds: {rods}", scene.contact_law(), scene.walls.len()),
        ..plan
    };
    Ok(((simulation, advice, plan), impact_speed))
}

/// Runs a general scene with the laws given, reading files relative to `folder`; `observe` sees the spheres
/// at every sample.
pub fn run_general<C: ContactLaw + Clone + 'static, B: BondLaw + Clone>(
    scene: &GeneralScene,
    folder: &Path,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    memory_limit_bytes: f64,
    observe: &mut SphereObserver<'_>,
) -> Result<GeneralResult, GeneralError> {
    let watch = &mut EverySphereSample(observe);
    run_general_watched(scene, folder, make_contact, bond_law, memory_limit_bytes, watch)
}

/// [`run_general`] with a [`SphereWatch`]: on ranks, the whole is assembled only at the samples some rank's
/// watch asks for, and at the last.
pub fn run_general_watched<C: ContactLaw + Clone + 'static, B: BondLaw + Clone>(
    scene: &GeneralScene,
    folder: &Path,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    memory_limit_bytes: f64,
    observe: &mut dyn SphereWatch,
) -> Result<GeneralResult, GeneralError> {
    run_general_checkpointed(scene, folder, make_contact, bond_law, memory_limit_bytes, observe, 0, &mut NoCheckpoints)
}

/// [`run_general_watched`], handing a [`GeneralCheckpoint`] to `save` every `checkpoint_every` samples after
/// the first (0: never; the whole is assembled for it on ranks). `folder` is kept in the checkpoint: a resume
/// reads the walls' files from it again (give it absolute to resume from anywhere).
#[allow(clippy::too_many_arguments)]
pub fn run_general_checkpointed<C: ContactLaw + Clone + 'static, B: BondLaw + Clone>(
    scene: &GeneralScene,
    folder: &Path,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    memory_limit_bytes: f64,
    observe: &mut dyn SphereWatch,
    checkpoint_every: usize,
    save: &mut impl SaveGeneral,
) -> Result<GeneralResult, GeneralError> {
    let memory = memory_limit_bytes;
    fn start<
        S: Space + Clone + Serialize,
        H: StepHook<S> + Clone,
        C: ContactLaw + Clone + 'static,
        B: BondLaw + Clone,
    >(
        scene: &GeneralScene,
        folder: &Path,
        space: (S, H),
        make_contact: &impl Fn(&ContactMaterial) -> C,
        bond_law: &B,
        memory: f64,
        (observe, every, save): (&mut dyn SphereWatch, usize, &mut impl SaveGeneral),
    ) -> Result<GeneralResult, GeneralError> {
        let ((simulation, advice, _), impact_speed) = prepare(scene, folder, space, make_contact, bond_law, memory)?;
        let checkpoints = Checkpointing { every, save, folder, impact_speed };
        finish(scene, simulation, advice.stable.limit, None, observe, checkpoints)
    }
    let watching = (observe, checkpoint_every, save);
    match scene.boundaries {
        Boundaries::Open => start(scene, folder, (OpenSpace, NoHook), make_contact, bond_law, memory, watching),
        Boundaries::Periodic(x, y, z) => {
            let space = (PeriodicBox::new(Vec3::new(x, y, z))?, NoHook);
            start(scene, folder, space, make_contact, bond_law, memory, watching)
        }
        Boundaries::LeesEdwards { lengths, shear_rate } => {
            let space = sheared_space(lengths, shear_rate)?;
            start(scene, folder, space, make_contact, bond_law, memory, watching)
        }
        Boundaries::Axes { .. } => {
            let space = axis_space(&scene.boundaries)?;
            start(scene, folder, space, make_contact, bond_law, memory, watching)
        }
    }
}

/// A sheared box of `lengths` at strain 0 and its Lees–Edwards driver.
fn sheared_space(lengths: Vec3, shear_rate: f64) -> Result<(ShearedBox, LeesEdwards), GeneralError> {
    let mut space = ShearedBox::new(lengths)?;
    let driver = LeesEdwards { shear_rate };
    driver.apply(&mut space, 0.0);
    Ok((space, driver))
}

/// The box of per-axis boundaries at strain 0 and its Lees–Edwards driver (at shear rate 0, which moves
/// nothing, when the y-images do not slide).
fn axis_space(boundaries: &Boundaries) -> Result<(AxisBox, LeesEdwards), GeneralError> {
    let shear = boundaries.shear();
    let mut space = AxisBox::new(boundaries.periodic_lengths(), shear.is_some())?;
    let driver = LeesEdwards { shear_rate: shear.map_or(0.0, |(rate, _)| rate) };
    driver.apply(&mut space, 0.0);
    Ok((space, driver))
}

/// Whether a general scene can start on `ranks` MPI ranks: its domain cut into a grid of as many boxes, each
/// at least as thick as the ghost range ([`DomainError::TooThin`] names the most ranks it allows). What `dem run
/// --slurm` checks before it writes a job; builds the rods, nothing else.
pub fn check_general_ranks(scene: &GeneralScene, folder: &Path, ranks: usize) -> Result<(), GeneralError> {
    scene.validate()?;
    let Built { spheres, bodies, .. } = build(scene, folder)?;
    fn cut<S: Space>(world: World<S>, ranks: usize) -> Result<(), GeneralError> {
        Ok(dem_integrate::domain::initial_cut(&world, ranks).map(|_| ())?)
    }
    match scene.boundaries {
        Boundaries::Open => cut(World::new(spheres, bodies, OpenSpace), ranks),
        Boundaries::Periodic(x, y, z) => cut(World::new(spheres, bodies, PeriodicBox::new(Vec3::new(x, y, z))?), ranks),
        Boundaries::LeesEdwards { lengths, shear_rate } => {
            cut(World::new(spheres, bodies, sheared_space(lengths, shear_rate)?.0), ranks)
        }
        Boundaries::Axes { .. } => cut(World::new(spheres, bodies, axis_space(&scene.boundaries)?.0), ranks),
    }
}

/// The plan of a general scene (every check before the first step), with the laws given.
pub fn plan_general<C: ContactLaw + Clone + 'static, B: BondLaw + Clone>(
    scene: &GeneralScene,
    folder: &Path,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    memory_limit_bytes: f64,
) -> Result<RunPlan, GeneralError> {
    let memory = memory_limit_bytes;
    match scene.boundaries {
        Boundaries::Open => {
            general_simulation(scene, folder, (OpenSpace, NoHook), make_contact, bond_law, memory).map(|r| r.2)
        }
        Boundaries::Periodic(x, y, z) => {
            let space = (PeriodicBox::new(Vec3::new(x, y, z))?, NoHook);
            general_simulation(scene, folder, space, make_contact, bond_law, memory).map(|r| r.2)
        }
        Boundaries::LeesEdwards { lengths, shear_rate } => {
            let space = sheared_space(lengths, shear_rate)?;
            general_simulation(scene, folder, space, make_contact, bond_law, memory).map(|r| r.2)
        }
        Boundaries::Axes { .. } => {
            let space = axis_space(&scene.boundaries)?;
            general_simulation(scene, folder, space, make_contact, bond_law, memory).map(|r| r.2)
        }
    }
}

/// The steps from `step` to the next multiple of `sample_every`, or to `end` if that comes first: what a run
/// loop hands one `run` (which leaves each step's second kick to the next step's pass) between samples.
pub(crate) fn steps_to_sample(step: u64, sample_every: u64, end: u64) -> u64 {
    (sample_every - step % sample_every).min(end.saturating_sub(step))
}

/// Where a general run stands between samples: the samples so far and the rest detector's state.
pub(crate) struct Progress {
    pub samples: Vec<GeneralSample>,
    pub most_kinetic: f64,
    pub quiet: usize,
}

/// Where a general run's checkpoints go: every `every` samples after the first (0: never) to `save`, with
/// the folder of the scene's files and the impact speed its time step was designed for.
pub(crate) struct Checkpointing<'a, V> {
    pub every: usize,
    pub save: &'a mut V,
    pub folder: &'a Path,
    pub impact_speed: f64,
}

/// Steps a general scene to its end (or until its packing rests), sampling, from its first step or from
/// `progress` (a resume); on the ranks of an installed transport ([`dem_integrate::domain::install`]) the
/// scene is decomposed over them, walls, gravity and open axes included (every rank returns the same
/// result, the one-rank run's to the bit).
pub(crate) fn finish<S, C, B, H, V>(
    scene: &GeneralScene,
    simulation: Simulation<S, C, B, H>,
    stable_time_step: f64,
    progress: Option<Progress>,
    observe: &mut dyn SphereWatch,
    checkpoints: Checkpointing<'_, V>,
) -> Result<GeneralResult, GeneralError>
where
    S: Space + Clone + Serialize,
    C: ContactLaw + Clone,
    B: BondLaw + Clone,
    H: StepHook<S> + Clone,
    V: SaveGeneral,
{
    let run = GeneralLoop { scene, dt: simulation.time_step(), stable_time_step, checkpoints };
    match dem_integrate::domain::installed() {
        Some(transport) => {
            let mut parts = Distributed::new(simulation, &*transport)?;
            run.finish(&mut parts, progress, observe)
        }
        None => {
            let mut simulation = simulation;
            simulation.prepare()?;
            run.finish(&mut simulation, progress, observe)
        }
    }
}

/// The sampling loop of [`finish`], over one simulation or the parts of one.
struct GeneralLoop<'a, V> {
    scene: &'a GeneralScene,
    dt: f64,
    stable_time_step: f64,
    checkpoints: Checkpointing<'a, V>,
}

impl<V: SaveGeneral> GeneralLoop<'_, V> {
    fn finish<S: Space + Clone + Serialize, C: ContactLaw, B: BondLaw, H: StepHook<S>>(
        self,
        stepper: &mut impl Stepper<S, C, B, H>,
        progress: Option<Progress>,
        watch: &mut dyn SphereWatch,
    ) -> Result<GeneralResult, GeneralError> {
        let (scene, dt) = (self.scene, self.dt);
        let sample_every = ((scene.sample_interval / dt).round() as u64).max(1);
        let total_steps = (scene.duration / dt).ceil() as u64;
        let Progress { mut samples, mut most_kinetic, mut quiet } = match progress {
            Some(progress) => progress,
            None => {
                let first = crate::general_sample::general_sample(scene, stepper)?;
                let simulation = stepper.whole()?;
                watch.observe(first.time, Some((&simulation.world.spheres, simulation)));
                Progress { most_kinetic: first.kinetic, samples: vec![first], quiet: 0 }
            }
        };
        // A checkpoint is never taken at the last sample, so a resumed run is not at rest yet.
        let mut at_rest = false;
        while stepper.steps() < total_steps && !at_rest {
            stepper.run(steps_to_sample(stepper.steps(), sample_every, total_steps))?;
            if stepper.steps().is_multiple_of(sample_every) {
                // Summed part by part: the whole is read only where a snapshot or a checkpoint wants it, and at
                // the last sample.
                let sample = crate::general_sample::general_sample(scene, stepper)?;
                most_kinetic = most_kinetic.max(sample.kinetic);
                if let Some(fraction) = scene.stop_when_at_rest {
                    quiet = if sample.kinetic < fraction * most_kinetic { quiet + 1 } else { 0 };
                    at_rest = quiet >= 10;
                }
                // No sample after this one: the run rests, or ends before the next sample's step.
                let last = at_rest || stepper.steps() + sample_every > total_steps;
                let time = sample.time;
                samples.push(sample);
                let every = self.checkpoints.every;
                let checkpoint_due = every > 0 && !last && (samples.len() - 1).is_multiple_of(every);
                if !stepper.any(watch.wants_whole() || last || checkpoint_due)? {
                    watch.observe(time, None);
                    continue;
                }
                let simulation = stepper.whole()?;
                watch.observe(time, Some((&simulation.world.spheres, simulation)));
                if checkpoint_due {
                    let checkpoint = GeneralCheckpoint {
                        scene: scene.clone(),
                        folder: self.checkpoints.folder.to_path_buf(),
                        impact_speed: self.checkpoints.impact_speed,
                        stable_time_step: self.stable_time_step,
                        simulation: simulation.checkpoint(),
                        samples: samples.clone(),
                        most_kinetic,
                        quiet,
                    };
                    self.checkpoints.save.save(&checkpoint).map_err(GeneralError::Save)?;
                }
            }
        }
        self.results(stepper, samples, at_rest)
    }

    /// The result of a run that ended with `samples` (`at_rest`: stopped as its packing came to rest).
    fn results<S: Space, C: ContactLaw, B: BondLaw, H: StepHook<S>>(
        &self,
        stepper: &mut impl Stepper<S, C, B, H>,
        samples: Vec<GeneralSample>,
        at_rest: bool,
    ) -> Result<GeneralResult, GeneralError> {
        let (scene, dt) = (self.scene, self.dt);
        let simulation = stepper.whole()?;
        // Five blocks, the block average's count before the blocking analysis, now its coarsest level.
        const MEASUREMENT_MIN_BLOCKS: usize = 5;
        let mut measured = Vec::new();
        for (index, m) in scene.measurements.iter().enumerate() {
            // A second measurement of a kind gets names of its own (`packing fraction 2`).
            let same_kind = |other: &Measurement| std::mem::discriminant(other) == std::mem::discriminant(m);
            let ordinal = scene.measurements[..index].iter().filter(|o| same_kind(o)).count();
            for name in m.columns() {
                let k = measured.len();
                let estimate = match m {
                    Measurement::PackingFraction { .. } => {
                        Estimate::exact(samples.last().map_or(f64::NAN, |s| s.measurements[k]))
                    }
                    Measurement::AngleOfRepose { from_time, .. } | Measurement::Stress { from_time } => {
                        let values: Vec<f64> =
                            samples.iter().filter(|s| s.time >= *from_time).map(|s| s.measurements[k]).collect();
                        Estimate::of_series(&values, MEASUREMENT_MIN_BLOCKS)
                    }
                };
                let name = if ordinal == 0 { name.to_string() } else { format!("{name} {}", ordinal + 1) };
                measured.push((name, estimate));
            }
        }
        Ok(GeneralResult {
            spheres: simulation.world.spheres.len(),
            bodies: simulation.world.bodies.len(),
            time_step: dt,
            stable_time_step: self.stable_time_step,
            steps: simulation.world.step,
            at_rest,
            broken_bonds: simulation.bonds.broken_count(),
            samples,
            measured,
        })
    }
}
