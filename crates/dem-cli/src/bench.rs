//! `dem bench`: throughput in sphere-steps per second on the benchmark scenes (`configs/bench_shear_*.ron`,
//! embedded; or the shear-flow files given), for each thread count asked, with the stepper's phase
//! breakdown, the time step, and a check that every thread count ends in the same state bit for bit.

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
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
            let job = Timed { scene, warmup: options.warmup, steps: options.steps };
            let result = pool
                .install(|| with_laws(&scene.contact_law(), scene.bond_law, job))
                .with_context(|| format!("{name} on {threads} threads"))?;
            report(name, threads, &result);
            digests.push(result.state_digest);
        }
        if digests.windows(2).any(|pair| pair[0] != pair[1]) {
            bail!("{name}: the final state differs between thread counts {:?}: determinism is broken", options.threads);
        }
        if digests.len() > 1 {
            println!("  final state bit-identical on {:?} threads", options.threads);
        }
        if let Some(peak) = peak_memory() {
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
}

/// The process's peak resident memory, bytes (Linux: `VmHWM` of `/proc/self/status`).
fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}
