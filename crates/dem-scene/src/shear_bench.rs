//! A shear cell timed as a benchmark: the scene users run, stepped for a warm-up and then for a fixed number
//! of timed steps, with the stress sampled at the scene's interval as in a real run. Reports throughput in
//! sphere-steps per second, the stepper's phase breakdown plus the sampling ("analysis"), and a digest of
//! the final state (so runs on different thread counts can be checked bit for bit).

use crate::shear_cell::shear_cell_simulation;
use crate::shear_sample::{SampleSums, sample};
use crate::shear_scene::{ShearCellError, ShearCellScene};
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::ContactMaterial;
use dem_integrate::domain::{Distributed, DomainStats};
use dem_integrate::{PhaseTimes, Simulation};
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
    /// On the ranks of an installed transport: each rank's phases and counters over the timed steps, in
    /// rank order (empty on one part).
    pub ranks: Vec<RankBench>,
}

/// One rank's share of a decomposed benchmark.
#[derive(Clone, Debug, PartialEq)]
pub struct RankBench {
    /// Its stepper's phases (its own spheres and ghosts).
    pub phases: PhaseTimes,
    /// Its exchanges, gathers, refreshes and sizes.
    pub stats: DomainStats,
}

impl RankBench {
    /// As numbers, to gather: the five phases and four communication times in s, then the counters.
    fn encode(&self) -> Vec<u8> {
        let p = &self.phases;
        let s = &self.stats;
        let seconds = [
            p.neighbours,
            p.contacts,
            p.bonds,
            p.clumps,
            p.integration,
            s.exchange_time,
            s.gather_time,
            s.refresh_time,
            s.assembly_time,
        ];
        let counts = [
            s.refreshes,
            s.own_spheres as u64,
            s.ghost_spheres as u64,
            s.halo_bytes,
            s.gather_bytes,
            s.messages,
            p.steps,
            s.assemblies,
        ];
        let mut bytes: Vec<u8> = seconds.iter().flat_map(|d| d.as_secs_f64().to_le_bytes()).collect();
        bytes.extend(counts.iter().flat_map(|c| c.to_le_bytes()));
        bytes.extend(s.imbalance.to_le_bytes());
        bytes.extend((s.grid.len() as u64).to_le_bytes());
        bytes.extend(s.grid.iter().flat_map(|&(axis, parts)| [axis as u64, parts as u64]).flat_map(u64::to_le_bytes));
        bytes
    }

    fn decode(bytes: &[u8]) -> RankBench {
        let word = |k: usize| <[u8; 8]>::try_from(&bytes[8 * k..8 * k + 8]).expect("8 bytes");
        let time = |k: usize| Duration::from_secs_f64(f64::from_le_bytes(word(k)));
        let count = |k: usize| u64::from_le_bytes(word(k));
        RankBench {
            phases: PhaseTimes {
                neighbours: time(0),
                contacts: time(1),
                bonds: time(2),
                clumps: time(3),
                integration: time(4),
                steps: count(15),
            },
            stats: DomainStats {
                exchange_time: time(5),
                gather_time: time(6),
                refresh_time: time(7),
                assembly_time: time(8),
                refreshes: count(9),
                own_spheres: count(10) as usize,
                ghost_spheres: count(11) as usize,
                halo_bytes: count(12),
                gather_bytes: count(13),
                messages: count(14),
                assemblies: count(16),
                imbalance: f64::from_le_bytes(word(17)),
                grid: (0..count(18) as usize)
                    .map(|k| (count(19 + 2 * k) as usize, count(20 + 2 * k) as usize))
                    .collect(),
                list_builds: 0, // the run's total is in `ShearBench::list_builds`
            },
        }
    }
}

impl ShearBench {
    /// Sphere-steps per second.
    pub fn throughput(&self) -> f64 {
        self.spheres as f64 * self.steps as f64 / self.seconds
    }
}

/// Builds `scene`, runs `warmup` steps, then times `steps` steps (sampling as the scene asks). On the ranks
/// of an installed transport ([`dem_integrate::domain::install`]) the cell is decomposed over them, as
/// `dem run` would, and each rank's phases and counters are gathered into [`ShearBench::ranks`].
pub fn bench_shear_cell<C: ContactLaw + Clone, B: BondLaw + Clone>(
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
    let Some(transport) = dem_integrate::domain::installed() else {
        simulation.run(warmup)?;
        simulation.reset_phase_times();
        let builds_before = simulation.contacts().list().builds();
        let mut analysis = Duration::ZERO;
        let start = Instant::now();
        let end = simulation.world.step + steps;
        while simulation.world.step < end {
            simulation.run(crate::run::steps_to_sample(simulation.world.step, sample_every, end))?;
            if simulation.world.step.is_multiple_of(sample_every) {
                let sampling = Instant::now();
                std::hint::black_box(sample(&simulation, &frame));
                analysis += sampling.elapsed();
            }
        }
        let seconds = start.elapsed().as_secs_f64();
        let phases = *simulation.phase_times();
        let builds = simulation.contacts().list().builds() - builds_before;
        return Ok(summary(&simulation, bond_count, steps, seconds, phases, analysis, builds, Vec::new()));
    };
    let mut parts = Distributed::new(simulation, &*transport)?;
    parts.run(warmup)?;
    parts.reset_phase_times();
    let (stats_before, builds_before) = (parts.stats(), parts.list_builds());
    let mut analysis = Duration::ZERO;
    let start = Instant::now();
    let end = parts.steps() + steps;
    while parts.steps() < end {
        // In runs up to the next sample, as a run steps (a step's status is gathered with the next one's).
        parts.run(crate::run::steps_to_sample(parts.steps(), sample_every, end))?;
        if parts.steps().is_multiple_of(sample_every) {
            // Summed part by part, as in a run (one gather of the parts' sums).
            let sampling = Instant::now();
            std::hint::black_box(parts.sum(|simulation| SampleSums::of(simulation, &frame))?.sample(&frame));
            analysis += sampling.elapsed();
        }
    }
    let seconds = start.elapsed().as_secs_f64();
    let builds = parts.list_builds() - builds_before;
    let mine = RankBench { phases: *parts.phase_times(), stats: parts.stats().since(&stats_before) };
    let ranks: Vec<RankBench> = transport.all_gather(&mine.encode()).iter().map(|b| RankBench::decode(b)).collect();
    let phases = mine.phases;
    let simulation = parts.whole()?;
    Ok(summary(simulation, bond_count, steps, seconds, phases, analysis, builds, ranks))
}

/// The figures of a timed run, with the final state's digest.
#[allow(clippy::too_many_arguments)]
fn summary<S: dem_geometry::Space, C: ContactLaw, B: BondLaw, H: dem_integrate::StepHook<S>>(
    simulation: &Simulation<S, C, B, H>,
    bonds: usize,
    steps: u64,
    seconds: f64,
    phases: PhaseTimes,
    analysis: Duration,
    list_builds: usize,
    ranks: Vec<RankBench>,
) -> ShearBench {
    let spheres = &simulation.world.spheres;
    let mut digest: u64 = 0xcbf2_9ce4_8422_2325;
    for value in spheres.position.iter().chain(&spheres.velocity).flat_map(|v| v.iter()) {
        for byte in value.to_bits().to_le_bytes() {
            digest = (digest ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
    ShearBench {
        spheres: spheres.len(),
        bonds,
        time_step: simulation.time_step(),
        steps,
        seconds,
        phases,
        analysis,
        list_builds,
        touching: simulation.contacts().touching_count(),
        state_digest: digest,
        ranks,
    }
}
