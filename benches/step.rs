//! One whole step of each benchmark scene (`configs/bench_shear_*.ron`): 2000 rods of 6 spheres (12,000
//! spheres) at solid fraction 0.1 in a 39.755 mm cube sheared at 100 1/s with Hertz–Mindlin contacts
//! (mu = 0.3): flexible rods with Potyondy–Cundall bonds at dt = 3.6e-7 s, the same spheres unbonded, and
//! the rods as rigid clumps at the advisor's step. Throughput is reported in spheres per second of one step
//! (sphere-steps per second). `dem bench` gives the same figures with the phase breakdown.
//!
//! Beside each whole step, the phases the performance targets name, timed inside the same step of the same
//! scene (criterion's custom timing with the stepper's own phase clock): `integration/<scene>` is the kicks
//! and drifts of the free spheres (throughput per sphere), `bonds/<scene>` the bond kernel with its
//! kinematics and per-sphere sums (per bond), `clumps/<scene>` the rigid clumps (per clump).
//!
//! Run with `cargo bench --bench step` (about two minutes).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dem::bond::{BondLaw, PotyondyCundall};
use dem::contact::{ContactLaw, hertz_mindlin};
use dem::core::{BondMaterial, ContactMaterial};
use dem::integrate::Phase;
use dem::integrate::TimeStep;
use dem::scene::{BoxEdges, RodGeometry, RodModel, ShearCellScene, shear_cell_simulation};
use std::time::Instant;

fn scene(spheres: usize, model: RodModel, time_step: TimeStep) -> ShearCellScene {
    ShearCellScene {
        rod: RodGeometry { spheres, sphere_diameter: 1e-3, density: 2500.0 },
        model,
        bond_law: Default::default(),
        contact: ContactMaterial::new(1e8, 0.3, 0.3, 0.03).unwrap(),
        contact_law: None,
        calibrate_cor: None,
        bond_strength: None,
        solid_fraction: 0.1,
        box_edges: BoxEdges::Metres(0.039755, 0.039755, 0.039755),
        shear_rate: 100.0,
        seed: 1,
        time_step,
        allow_unstable_time_step: false,
        total_strain: 0.1872,
        averaging_start_strain: 0.05,
        sample_interval_strain: 0.01,
        averaging_blocks: 2,
        replicas: 1,
        max_estimated_hours: 24.0,
    }
}

fn bench_scene<C: ContactLaw, B: BondLaw + Clone>(
    c: &mut Criterion,
    name: &str,
    scene: &ShearCellScene,
    contact: &impl Fn(&ContactMaterial) -> C,
    bond_law: &B,
) {
    let (mut simulation, _) = shear_cell_simulation(scene, contact, bond_law).unwrap();
    simulation.run(200).unwrap();
    let mut group = c.benchmark_group("step");
    group.sample_size(20);
    group.throughput(Throughput::Elements(simulation.world.spheres.len() as u64));
    // The steps in one run, as a scene's run loop takes them between samples (each step's second half kick in
    // the next step's pass).
    group.bench_function(name, |b| {
        b.iter_custom(|steps| {
            let start = Instant::now();
            simulation.run(steps).unwrap();
            start.elapsed()
        })
    });
    group.finish();
    let bodies = simulation.world.bodies.list.len() as u64;
    let phases = [
        ("integration", Phase::Integration, simulation.world.spheres.len() as u64),
        ("bonds", Phase::Bonds, simulation.bonds.len() as u64),
        ("clumps", Phase::Clumps, if simulation.clumps.list.is_empty() { 0 } else { bodies }),
    ];
    for (phase_name, phase, items) in phases {
        if items == 0 {
            continue;
        }
        let mut group = c.benchmark_group(phase_name);
        group.sample_size(20);
        group.throughput(Throughput::Elements(items));
        group.bench_function(name, |b| {
            b.iter_custom(|steps| {
                simulation.reset_phase_times();
                simulation.run(steps).unwrap();
                simulation.phase_times().get(phase)
            })
        });
        group.finish();
    }
}

fn step(c: &mut Criterion) {
    let bonds = RodModel::Flexible(BondMaterial::new(1e8, 0.3, 0.1).unwrap());
    let fixed = TimeStep::Fixed(3.6e-7);
    bench_scene(c, "shear_rods", &scene(6, bonds, fixed), &hertz_mindlin, &PotyondyCundall);
    bench_scene(c, "shear_spheres", &scene(1, bonds, fixed), &hertz_mindlin, &PotyondyCundall);
    bench_scene(c, "shear_rigid", &scene(6, RodModel::Rigid, TimeStep::Auto), &hertz_mindlin, &PotyondyCundall);
}

criterion_group!(benches, step);
criterion_main!(benches);
