//! `dem bench`: throughput in sphere-steps per second on the benchmark scenes (`configs/bench_shear_*.ron`,
//! embedded; or the shear-flow files given), for each thread count asked, with the stepper's phase
//! breakdown, the time step, and a check that every thread count ends in the same state bit for bit. Under
//! `mpirun` (a build with the `mpi` feature) each run is decomposed over the ranks, the thread counts are
//! per rank, rank 0 prints, and each rank's phases, exchanges, gathers, refreshes and traffic follow.

use anyhow::{Context, Result, bail};
use dem_bond::BondLaw;
use dem_contact::ContactLaw;
use dem_core::ContactMaterial;
use dem_files::{SceneFile, WithLaws, parse, with_laws};
use dem_integrate::Phase;
use dem_scene::{ShearBench, ShearCellError, ShearCellScene, bench_shear_cell};
use std::path::PathBuf;

/// The benchmark scenes shipped in `configs/`.
const SCENES: [(&str, &str); 3] = [
    ("configs/bench_shear_rods.ron", include_str!("../../../configs/bench_shear_rods.ron")),
    ("configs/bench_shear_spheres.ron", include_str!("../../../configs/bench_shear_spheres.ron")),
    ("configs/bench_shear_rigid.ron", include_str!("../../../configs/bench_shear_rigid.ron")),
];

/// How to run the benchmark.
pub struct BenchOptions {
    /// Shear-flow files; none: the shipped benchmark scenes.
    pub files: Vec<PathBuf>,
    /// Timed steps per run.
    pub steps: u64,
    /// Untimed steps before.
    pub warmup: u64,
    /// Thread counts to run each scene with.
    pub threads: Vec<usize>,
    /// Volume factor: every box edge is multiplied by its cube root, so the scene has this many times the
    /// spheres at the same solid fraction.
    pub scale: f64,
}

struct Timed<'a> {
    scene: &'a ShearCellScene,
    warmup: u64,
    steps: u64,
}

impl WithLaws for Timed<'_> {
    type Output = Result<ShearBench, ShearCellError>;
    fn run<C: ContactLaw + Clone + 'static, B: BondLaw + Clone, F: Fn(&ContactMaterial) -> C>(
        self,
        make_contact: &F,
        bond_law: &B,
    ) -> Self::Output {
        bench_shear_cell(self.scene, make_contact, bond_law, self.warmup, self.steps)
    }
}

/// Runs every scene for every thread count and prints one line per run plus its phase breakdown.
pub fn bench(options: &BenchOptions) -> Result<()> {
    if options.steps == 0 {
        bail!("--steps is 0, but a benchmark needs at least 1 timed step");
    }
    if options.threads.is_empty() || options.threads.contains(&0) {
        bail!("--threads must list thread counts of at least 1 (e.g. `--threads 1,2`)");
    }
    let mut scenes = Vec::new();
    if options.files.is_empty() {
        for (name, text) in SCENES {
            scenes.push((name.to_string(), parse(text, name)?));
        }
    } else {
        for path in &options.files {
            scenes.push((path.display().to_string(), dem_files::load(path)?));
        }
    }
    if !(options.scale.is_finite() && options.scale > 0.0 && options.scale <= 1e3) {
        bail!("--scale is {}, but it must be a volume factor in (0, 1000]", options.scale);
    }
    let rank = dem_integrate::domain::installed().map_or(0, |t| t.rank());
    let decomposed = dem_integrate::domain::installed().is_some();
    if decomposed {
        let [threads] = options.threads[..] else {
            bail!("under mpirun, --threads takes one count (threads per rank), not {:?}", options.threads);
        };
        rayon::ThreadPoolBuilder::new().num_threads(threads).use_current_thread().build_global()?;
    }
    for (name, scene) in &scenes {
        let SceneFile::ShearFlow(scene) = scene else {
            bail!("{name}: `dem bench` times shear flows (`ShearFlow(...)`), and this file holds another scene kind");
        };
        let mut scene = scene.clone();
        let lengths = scene.box_lengths() * options.scale.cbrt();
        scene.box_edges = dem_scene::BoxEdges::Metres(lengths.x, lengths.y, lengths.z);
        scene.validate().with_context(|| format!("{name} scaled by {}", options.scale))?;
        let scene = &scene;
        let mut digests = Vec::new();
        for &threads in &options.threads {
            let job = Timed { scene, warmup: options.warmup, steps: options.steps };
            let result = if decomposed {
                // MPI is called from the thread that initialised it: the run stays on this thread, a worker
                // of the global pool of `threads` threads (built above), as in `dem run`.
                with_laws(&scene.contact_law(), scene.bond_law, job)
            } else {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
                pool.install(|| with_laws(&scene.contact_law(), scene.bond_law, job))
            }
            .with_context(|| format!("{name} on {threads} threads"))?;
            if rank == 0 {
                report(name, threads, &result);
            }
            digests.push(result.state_digest);
        }
        if digests.windows(2).any(|pair| pair[0] != pair[1]) {
            bail!("{name}: the final state differs between thread counts {:?}: determinism is broken", options.threads);
        }
        if digests.len() > 1 && rank == 0 {
            println!("  final state bit-identical on {:?} threads", options.threads);
        }
        if let Some(peak) = peak_memory().filter(|_| rank == 0) {
            let spheres = scene.rod_count() * scene.rod.spheres;
            println!(
                "  peak memory of the process {:.1} MiB, {:.0} bytes per sphere",
                peak as f64 / 1048576.0,
                peak as f64 / spheres as f64
            );
        }
    }
    Ok(())
}

fn report(name: &str, threads: usize, result: &ShearBench) {
    println!(
        "{name}: {} spheres, {} bonds, dt {:.3e} s, {} steps on {threads} thread(s) in {:.3} s: {:.3e} sphere-steps/s \
         ({:.3} ms/step, {} list builds, {} touching)",
        result.spheres,
        result.bonds,
        result.time_step,
        result.steps,
        result.seconds,
        result.throughput(),
        1e3 * result.seconds / result.steps as f64,
        result.list_builds,
        result.touching,
    );
    let per_step = |d: std::time::Duration| 1e3 * d.as_secs_f64() / result.steps as f64;
    let phases = [
        ("neighbours", Phase::Neighbours),
        ("contacts", Phase::Contacts),
        ("bonds", Phase::Bonds),
        ("clumps", Phase::Clumps),
        ("integration", Phase::Integration),
    ];
    let mut line = String::from("  ms/step:");
    for (label, phase) in phases {
        line += &format!(" {label} {:.3},", per_step(result.phases.get(phase)));
    }
    line += &format!(" analysis {:.3}", per_step(result.analysis));
    println!("{line}");
    println!("  final state digest {:016x} (positions and velocities, FNV-1a)", result.state_digest);
    if result.ranks.is_empty() {
        return;
    }
    let steps = result.steps as f64;
    println!(
        "  on {} ranks ({}), imbalance {:.3} (largest part's own spheres over the mean); per rank, ms/step:",
        result.ranks.len(),
        grid_label(&result.ranks[0].stats.grid),
        result.ranks[0].stats.imbalance
    );
    for (rank, r) in result.ranks.iter().enumerate() {
        let (p, s) = (&r.phases, &r.stats);
        println!(
            "    rank {rank}: own {} + ghosts {} spheres; compute {:.3} (neighbours {:.3}, contacts {:.3}, bonds {:.3}, \
             clumps {:.3}, integration {:.3}), exchange and report {:.3} (waiting included), gather {:.3}, refresh {:.3} \
             ({} refreshes), whole {:.3} ({} assembled); sent {:.0} B and {:.1} messages per step",
            s.own_spheres,
            s.ghost_spheres,
            per_step(p.total()),
            per_step(p.neighbours),
            per_step(p.contacts),
            per_step(p.bonds),
            per_step(p.clumps),
            per_step(p.integration),
            per_step(s.exchange_time),
            per_step(s.gather_time),
            per_step(s.refresh_time),
            s.refreshes,
            per_step(s.assembly_time),
            s.assemblies,
            (s.halo_bytes + s.gather_bytes) as f64 / steps,
            s.messages as f64 / steps,
        );
    }
}

/// The process's peak resident memory, bytes (Linux: `VmHWM` of `/proc/self/status`).
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// A grid of parts as a person reads it: `y 3 x z 2`, or `one part`.
fn grid_label(grid: &[(usize, usize)]) -> String {
    if grid.is_empty() {
        return "one part".to_string();
    }
    let axes: Vec<String> = grid.iter().map(|&(axis, parts)| format!("{} {parts}", ['x', 'y', 'z'][axis])).collect();
    format!("cut {}", axes.join(" x "))
}
