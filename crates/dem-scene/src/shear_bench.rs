//! A shear cell timed as a benchmark: the scene users run, stepped for a warm-up and then for a fixed number
//! of timed steps, with the stress sampled at the scene's interval as in a real run. Reports throughput in
//! sphere-steps per second, the stepper's phase breakdown plus the sampling ("analysis"), and a digest of
//! the final state (so runs on different thread counts can be checked bit for bit).

use crate::shear_cell::{sample, shear_cell_simulation};
use crate::shear_scene::{ShearCellError, ShearCellScene};
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::ContactMaterial;
use dem_integrate::PhaseTimes;
use dem_shear::stress::ShearFrame;
use std::time::{Duration, Instant};

/// What a timed shear cell gave.
#[derive(Clone, Debug, PartialEq)]
pub struct ShearBench {
    /// Spheres in the cell.
    pub spheres: usize,
    /// Bonds in the cell.
    pub bonds: usize,
    /// The time step used, s.
    pub time_step: f64,
    /// Timed steps.
    pub steps: u64,
    /// Wall time of the timed steps, sampling included, s.
    pub seconds: f64,
    /// The stepper's phases over the timed steps.
    pub phases: PhaseTimes,
    /// Time spent sampling the stress and energies over the timed steps.
    pub analysis: Duration,
    /// Neighbour-list builds during the timed steps.
    pub list_builds: usize,
    /// Pairs touching at the end.
    pub touching: usize,
    /// A digest of every sphere's position and velocity bits at the end (FNV-1a).
    pub state_digest: u64,
}

impl ShearBench {
    /// Sphere-steps per second.
    pub fn throughput(&self) -> f64 {
        self.spheres as f64 * self.steps as f64 / self.seconds
    }
}

/// Builds `scene`, runs `warmup` steps, then times `steps` steps (sampling as the scene asks).
pub fn bench_shear_cell<C: ContactLaw, B: BondLaw + Clone>(
    scene: &ShearCellScene,
    make_contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
    warmup: u64,
    steps: u64,
) -> Result<ShearBench, ShearCellError> {
    let (mut simulation, _) = shear_cell_simulation(scene, make_contact, bond_law)?;
    let frame = ShearFrame::of_box(&simulation.world.space, scene.shear_rate);
    let (bond_count, dt) = (simulation.bonds.len(), simulation.time_step());
    simulation.prepare()?;
    let sample_every = ((scene.sample_interval_strain / (scene.shear_rate * dt)).round() as u64).max(1);
    simulation.run(warmup)?;
    simulation.reset_phase_times();
    let builds_before = simulation.contacts().list().builds();
    let mut analysis = Duration::ZERO;
    let start = Instant::now();
    for _ in 0..steps {
        simulation.step()?;
        if simulation.world.step.is_multiple_of(sample_every) {
            let sampling = Instant::now();
            std::hint::black_box(sample(&simulation, &frame));
            analysis += sampling.elapsed();
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    let spheres = &simulation.world.spheres;
    let mut digest: u64 = 0xcbf2_9ce4_8422_2325;
    for value in spheres.position.iter().chain(&spheres.velocity).flat_map(|v| v.iter()) {
        for byte in value.to_bits().to_le_bytes() {
            digest = (digest ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    Ok(ShearBench {
        spheres: spheres.len(),
        bonds: bond_count,
        time_step: dt,
        steps,
        seconds,
        phases: *simulation.phase_times(),
        analysis,
        list_builds: simulation.contacts().list().builds() - builds_before,
        touching: simulation.contacts().touching_count(),
        state_digest: digest,
    })
}
