//! Simple shear flow of rods in a Lees–Edwards cell (paper Figs. 4–5): rods placed at random, without
//! overlaps, on the linear profile `u_x = gamma_dot (y - L_y/2)`, sheared at `gamma_dot` with the images
//! sliding (docs/physics.md §5). Measured: the stress tensor per rod ([`dem_shear::stress`]), its steady-state
//! averages with block-averaged error bars, normalised as `tau* = -P_xy / (rho_p d_v^2 gamma_dot^2)`, and
//! the work balance of docs/physics.md §6.

use crate::budget::{Cost, RunPlan};
use crate::cell_placement::place_rods;
use crate::law_choice::contact_advice;
use crate::rod_model::{EverySample, Observer, RodModel, Watch};
use crate::rods::push_rod;
use crate::scene_error::SceneError;
use crate::shear_sample::{SampleSums, sample};
use crate::shear_scene::{ShearCellError, ShearCellScene};
use crate::shear_state::{SaveCheckpoint, ShearCheckpoint};
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::{Bodies, BodyKind, ContactMaterial, Spheres, Vec3};
use dem_geometry::{ShearedBox, Space};
use dem_integrate::domain::{Distributed, Stepper};
use dem_integrate::{Guard, Simulation, TimeStepAdvice, World};
use dem_shear::lees_edwards::LeesEdwards;
use dem_shear::shear_averages::{ShearAverages, ShearSample, Steadiness, WorkBalance, averages, work_balance};
use dem_shear::stress::ShearFrame;
use serde::{Deserialize, Serialize};

/// What a shear cell gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShearCellResult {
    /// Rods in the cell.
    pub rods: usize,
    /// Cell edges, m.
    pub box_lengths: Vec3,
    /// The stress unit `rho_p d_v^2 gamma_dot^2`, Pa.
    pub stress_scale: f64,
    /// The time step used, s.
    pub time_step: f64,
    /// The advisor's stable limit, s.
    pub stable_time_step: f64,
    /// The contact damping ratio `beta_c` used (calibrated, with `calibrate_cor`).
    #[serde(default)]
    pub contact_damping_ratio: f64,
    /// Bonds broken by the end (with `bond_strength`).
    #[serde(default)]
    pub broken_bonds: usize,
    /// Steps taken.
    pub steps: u64,
    /// Samples from strain 0 to the end.
    pub samples: Vec<ShearSample>,
    /// Steady-state averages over the samples from `averaging_start_strain` on.
    pub averages: ShearAverages,
    /// The work balance over the same window.
    pub work_balance: WorkBalance,
    /// The window's halves compared and the start with the most effective samples.
    #[serde(default)]
    pub steadiness: Steadiness,
}

impl ShearCellScene {
    /// What the run will cost, checked against `memory_limit_bytes` before anything is allocated and
    /// against `max_estimated_hours` once the time step is known. Every check of [`run_shear_cell`] before
    /// its first step runs here (placement included), so `dem check` refuses what `dem run` would.
    pub fn plan<C: ContactLaw, B: BondLaw + Clone>(
        &self,
        make_contact: &impl Fn(&ContactMaterial) -> C,
        bond_law: &B,
        memory_limit_bytes: f64,
    ) -> Result<RunPlan, ShearCellError> {
        self.validate()?;
        let spheres = self.rods_wanted() * self.rod.spheres as f64;
        Cost::of(spheres, 0.0).check_memory(memory_limit_bytes)?;
        // The calibration is run (it is short: rigid bodies of a few spheres), so that the plan's time step
        // is the run's; its cost is budgeted as `CALIBRATION_RUNS` collisions.
        let scene = self.calibrated(make_contact, bond_law)?;
        let (simulation, advice) = shear_cell_simulation_advice(&scene, make_contact, bond_law)?;
        let dt = simulation.time_step();
        let mut cost = Cost::of(spheres, self.steps(dt));
        if let Some(collision) = self.calibration_collision() {
            let (rigid, advice) = crate::collision::collision_simulation(&collision, make_contact, bond_law)
                .map_err(|e| ShearCellError::Calibration(e.to_string()))?;
            let steps = collision.expected_steps(rigid.time_step(), &advice);
            let one = Cost::of(2.0 * self.rod.spheres as f64, steps);
            cost = (0..crate::collision::CALIBRATION_RUNS).fold(cost, |total, _| total.then(one));
        }
        Ok(RunPlan::new(cost, dt, &advice, simulation.world.bodies.len(), simulation.bonds.pairs.len()).with_laws(
            &self.contact_law(),
            &self.model,
            self.bond_law,
        ))
    }
}

/// The world of the scene: rods at random positions and orientations without overlaps (random sequential
/// addition, seeded ChaCha8), each moving with the mean flow at its centre, `u_x = gamma_dot (y - L_y/2)`,
/// in a sheared box whose velocity jump is already set.
pub fn build_shear_cell(scene: &ShearCellScene) -> Result<World<ShearedBox>, ShearCellError> {
    scene.validate()?;
    let lengths = scene.box_lengths();
    let mut space = ShearedBox::new(lengths)?;
    LeesEdwards { shear_rate: scene.shear_rate }.apply(&mut space, 0.0);
    let kind = match scene.model {
        RodModel::Rigid => BodyKind::Rigid,
        RodModel::Flexible(_) => BodyKind::Flexible,
    };
    let wanted = scene.rod_count();
    let placed = place_rods(&space, &scene.rod, wanted, scene.seed)
        .map_err(|placed| ShearCellError::Placement { placed, wanted })?;
    let n = scene.rod.spheres;
    let mut spheres = Spheres::with_capacity(wanted * n);
    let mut bodies = Bodies::default();
    let frame = ShearFrame::of_box(&space, scene.shear_rate);
    for (centre, axis) in &placed {
        push_rod(&mut spheres, &mut bodies, &scene.rod, kind, *centre, *axis, frame.mean_flow(centre));
    }
    for k in 0..spheres.len() {
        // A sphere of a rod straddling a face re-enters in the next image, with its velocity jump.
        space.wrap(&mut spheres.position[k], &mut spheres.velocity[k]);
    }
    Ok(World::new(spheres, bodies, space))
}

/// Runs a shear cell with the contact law `make_contact(material)` and the bond law `bond_law`;
/// `observe` is called at every sample with the world and the bond pairs (progress: the strain is
/// `gamma_dot t`; snapshots).
pub fn run_shear_cell<C: ContactLaw + Clone, B: BondLaw + Clone>(
    scene: &ShearCellScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    observe: &mut Observer<'_, ShearedBox>,
) -> Result<ShearCellResult, ShearCellError> {
    run_shear_cell_with_checkpoints(scene, make_contact, bond_law, observe, 0, &mut |_| Ok(()))
}

/// [`run_shear_cell`], handing a [`ShearCheckpoint`] to `save` every `checkpoint_every` samples (0: never;
/// the first sample, at strain 0, counts as one). [`crate::resume_shear_cell`] continues from any of them.
pub fn run_shear_cell_with_checkpoints<C: ContactLaw + Clone, B: BondLaw + Clone>(
    scene: &ShearCellScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    observe: &mut Observer<'_, ShearedBox>,
    checkpoint_every: usize,
    save: &mut SaveCheckpoint<'_, C::History, B::State>,
) -> Result<ShearCellResult, ShearCellError> {
    run_shear_cell_watched(scene, make_contact, bond_law, &mut EverySample(observe), checkpoint_every, save)
}

/// [`run_shear_cell_with_checkpoints`] with a [`Watch`]: on ranks, the whole is assembled only at the
/// samples some rank's watch asks for, or a checkpoint is due.
pub fn run_shear_cell_watched<C: ContactLaw + Clone, B: BondLaw + Clone>(
    scene: &ShearCellScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    watch: &mut dyn Watch<ShearedBox>,
    checkpoint_every: usize,
    save: &mut SaveCheckpoint<'_, C::History, B::State>,
) -> Result<ShearCellResult, ShearCellError> {
    let scene = &scene.calibrated(make_contact, bond_law)?;
    let (mut simulation, stable_time_step) = shear_cell_simulation(scene, make_contact, bond_law)?;
    let frame = ShearFrame::of_box(&simulation.world.space, scene.shear_rate);
    simulation.prepare()?;
    let samples = vec![sample(&simulation, &frame)];
    watch.observe(simulation.world.time, Some((&simulation.world, &simulation)));
    let run = ShearRun { scene: scene.clone(), simulation, samples, stable_time_step };
    run.finish(watch, checkpoint_every, save)
}

/// A simulation of a sheared box driven by Lees–Edwards images.
pub type ShearSimulation<C, B> = Simulation<ShearedBox, C, B, LeesEdwards>;

/// The simulation of a shear cell at strain 0, ready to step: the built world, its bonds, the laws, the
/// Lees–Edwards driver and the time step the scene asks for; and the advisor's stable limit.
pub fn shear_cell_simulation<C: ContactLaw, B: BondLaw + Clone>(
    scene: &ShearCellScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<(ShearSimulation<C, B>, f64), ShearCellError> {
    shear_cell_simulation_advice(scene, make_contact, bond_law)
        .map(|(simulation, advice)| (simulation, advice.stable.limit))
}

/// [`shear_cell_simulation`] with the advisor's whole answer. The time step is checked against the sample
/// interval (a sample interval below one step gave `tau* = NaN`) and the run against its time budget.
fn shear_cell_simulation_advice<C: ContactLaw, B: BondLaw + Clone>(
    scene: &ShearCellScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) -> Result<(ShearSimulation<C, B>, TimeStepAdvice), ShearCellError> {
    let scene = &scene.calibrated(make_contact, bond_law)?;
    let world = build_shear_cell(scene)?;
    let bonds = crate::rod_model::rod_bonds(&scene.model, bond_law, &world, scene.bond_strength);
    let advice =
        contact_advice(scene.contact_law.as_ref(), &bonds, &world, &scene.contact, make_contact, scene.impact_speed());
    let dt = scene.time_step.resolve(&advice, scene.allow_unstable_time_step)?;
    let strain_per_step = scene.shear_rate * dt;
    if scene.sample_interval_strain < strain_per_step {
        let allowed = format!("at least the strain of one time step, gamma_dot dt = {strain_per_step:e}");
        let value = scene.sample_interval_strain;
        return Err(SceneError::Invalid { field: "sample_interval_strain", value, allowed }.into());
    }
    let cost = Cost::of(world.spheres.len() as f64, scene.steps(dt));
    cost.check_time(scene.max_estimated_hours)?;
    let driver = LeesEdwards { shear_rate: scene.shear_rate };
    let simulation = Simulation::with_hook(world, make_contact(&scene.contact), bond_law.clone(), bonds, dt, driver)
        .with_guard(Guard::driven());
    Ok((simulation, advice))
}

/// A shear cell under way: the scene, the simulation, the samples so far and the advisor's limit.
pub(crate) struct ShearRun<C: ContactLaw, B: BondLaw> {
    pub scene: ShearCellScene,
    pub simulation: ShearSimulation<C, B>,
    pub samples: Vec<ShearSample>,
    pub stable_time_step: f64,
}

impl<C: ContactLaw + Clone, B: BondLaw + Clone> ShearRun<C, B> {
    /// Steps to the scene's total strain, sampling (and checkpointing every `checkpoint_every` samples),
    /// then averages; on the ranks of an installed transport ([`dem_integrate::domain::install`]), the
    /// cell decomposed over them (every rank returns the same result).
    pub(crate) fn finish(
        self,
        watch: &mut dyn Watch<ShearedBox>,
        checkpoint_every: usize,
        save: &mut SaveCheckpoint<'_, C::History, B::State>,
    ) -> Result<ShearCellResult, ShearCellError> {
        let ShearRun { scene, simulation, samples, stable_time_step } = self;
        let dt = simulation.time_step();
        let frame = ShearFrame::of_box(&simulation.world.space, scene.shear_rate);
        let run = ShearLoop { scene: &scene, samples, stable_time_step, dt, frame };
        match dem_integrate::domain::installed() {
            Some(transport) => {
                let mut parts = Distributed::new(simulation, &*transport)?;
                run.finish(&mut parts, watch, checkpoint_every, save)
            }
            None => {
                let mut simulation = simulation;
                run.finish(&mut simulation, watch, checkpoint_every, save)
            }
        }
    }
}

/// The loop of a shear cell under way, over one simulation or the parts of one.
struct ShearLoop<'a> {
    scene: &'a ShearCellScene,
    samples: Vec<ShearSample>,
    stable_time_step: f64,
    dt: f64,
    frame: ShearFrame,
}

impl ShearLoop<'_> {
    fn finish<C: ContactLaw, B: BondLaw>(
        mut self,
        stepper: &mut impl Stepper<ShearedBox, C, B, LeesEdwards>,
        watch: &mut dyn Watch<ShearedBox>,
        checkpoint_every: usize,
        save: &mut SaveCheckpoint<'_, C::History, B::State>,
    ) -> Result<ShearCellResult, ShearCellError> {
        let (scene, dt, frame) = (self.scene, self.dt, &self.frame);
        let samples = &mut self.samples;
        let strain_per_step = scene.shear_rate * dt;
        let sample_every = ((scene.sample_interval_strain / strain_per_step).round() as u64).max(1);
        let total_steps = (scene.total_strain / strain_per_step).ceil() as u64;
        while stepper.steps() < total_steps {
            stepper.run(crate::run::steps_to_sample(stepper.steps(), sample_every, total_steps))?;
            if stepper.steps().is_multiple_of(sample_every) {
                // Summed part by part: the whole is read only where a snapshot or a checkpoint wants it.
                let s = stepper.sum(|simulation| SampleSums::of(simulation, frame))?.sample(frame);
                if let Some(what) = s.non_finite() {
                    return Err(ShearCellError::BlownUp { step: stepper.steps(), strain: s.strain, what });
                }
                samples.push(s);
                let checkpoint_due = checkpoint_every > 0 && samples.len().is_multiple_of(checkpoint_every);
                if !stepper.any(watch.wants_whole() || checkpoint_due)? {
                    watch.observe(s.time, None);
                    continue;
                }
                let simulation = stepper.whole()?;
                watch.observe(s.time, Some((&simulation.world, simulation)));
                if checkpoint_due {
                    let checkpoint = ShearCheckpoint {
                        scene: scene.clone(),
                        stable_time_step: self.stable_time_step,
                        simulation: simulation.checkpoint(),
                        samples: samples.clone(),
                    };
                    save(&checkpoint).map_err(ShearCellError::Save)?;
                }
            }
        }
        let simulation = stepper.whole()?;
        let first = samples.partition_point(|s| s.strain < scene.averaging_start_strain);
        let stress_scale = scene.rod.density * scene.rod.volume_diameter().powi(2) * scene.shear_rate.powi(2);
        let averages = averages(&samples[first..], stress_scale, scene.averaging_blocks);
        let work_balance = work_balance(&samples[first..], frame, scene.averaging_blocks);
        let steadiness = Steadiness::of(&samples[first..], stress_scale, scene.averaging_blocks);
        let estimates = [
            ("tau*", averages.shear_stress),
            ("kinetic tau*", averages.shear_stress_kinetic),
            ("collisional tau*", averages.shear_stress_collisional),
            ("P_xx*", averages.normal_stress[0]),
            ("P_yy*", averages.normal_stress[1]),
            ("P_zz*", averages.normal_stress[2]),
        ];
        if let Some((name, _)) = estimates.iter().find(|(_, e)| !(e.mean.is_finite() && e.error.is_finite())) {
            return Err(ShearCellError::NonFinite(name));
        }
        Ok(ShearCellResult {
            rods: simulation.world.bodies.len(),
            box_lengths: scene.box_lengths(),
            stress_scale,
            time_step: dt,
            stable_time_step: self.stable_time_step,
            contact_damping_ratio: scene.contact.damping_ratio,
            broken_bonds: simulation.bonds.broken_count(),
            steps: simulation.world.step,
            samples: self.samples,
            averages,
            work_balance,
            steadiness,
        })
    }
}
