//! Cost of one bond evaluation (one bond, one step) for each law, and of a block of [`BOND_BLOCK`] bonds
//! evaluated one by one and as a block (`evaluate_block`: the Potyondy–Cundall law in SIMD lanes), per bond.
//!
//! Run with `cargo bench -p dem-bond --bench bond -- --warm-up-time 1 --measurement-time 3`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use dem_bond::{
    BOND_BLOCK, BondKinematics, BondLaw, BondProperties, BondResponse, KinematicsBlock, PotyondyCundall, ResponseBlock,
    TotalRotation,
};
use dem_core::{BondMaterial, Quat, Vec3};
use std::hint::black_box;

/// A stretched, sheared, bent and twisted bond between moving, spinning spheres with damping on.
fn scene() -> (BondProperties, BondKinematics) {
    let material = BondMaterial::new(1e8, 0.3, 0.3).unwrap();
    let radius = 0.5e-3;
    let properties = BondProperties::touching_equal_spheres(&material, radius, 2500.0);
    let kinematics = BondKinematics {
        displacement: Vec3::new(1.0e-3, 1.0e-6, -2.0e-6),
        velocity_i: Vec3::new(0.1, 0.2, -0.1),
        velocity_j: Vec3::new(0.11, 0.19, -0.12),
        angular_velocity_i: Vec3::new(10.0, -5.0, 3.0),
        angular_velocity_j: Vec3::new(11.0, -4.0, 2.5),
        orientation_i: Quat::from_scaled_axis(Vec3::new(0.1, 0.2, 0.3)),
        orientation_j: Quat::from_scaled_axis(Vec3::new(0.1, 0.21, 0.29)),
        time_step: 1e-7,
    };
    (properties, kinematics)
}

fn bench_law<L: BondLaw>(c: &mut Criterion, name: &str, law: L) {
    let (properties, kinematics) = scene();
    let reference = BondKinematics { orientation_j: kinematics.orientation_i, ..kinematics };
    let mut state = law.new_state(&properties, &reference);
    c.bench_function(name, |b| {
        b.iter(|| law.evaluate(black_box(&properties), black_box(&kinematics), black_box(&mut state)))
    });
}

/// A block of bonds, each its own slight variation of [`scene`] (so no two lanes are alike).
fn block_scene() -> (Vec<BondProperties>, Vec<BondKinematics>) {
    let (properties, kinematics) = scene();
    let bonds = (0..BOND_BLOCK).map(|k| {
        let f = 1.0 + 1e-3 * k as f64;
        let mut bond = kinematics;
        bond.displacement *= f;
        bond.velocity_j *= f;
        bond.angular_velocity_j *= f;
        bond
    });
    (vec![properties; BOND_BLOCK], bonds.collect())
}

fn bench_block<L: BondLaw>(c: &mut Criterion, name: &str, law: L) {
    let (properties, kinematics) = block_scene();
    let mut states: Vec<_> = properties.iter().zip(&kinematics).map(|(p, k)| law.new_state(p, k)).collect();
    let skip = vec![false; BOND_BLOCK];
    let mut one_by_one = vec![BondResponse::BROKEN; BOND_BLOCK];
    let mut block = KinematicsBlock::default();
    for (k, kinematics) in kinematics.iter().enumerate() {
        block.set(k, kinematics);
    }
    let mut responses = ResponseBlock::default();
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(BOND_BLOCK as u64));
    group.bench_function("one_by_one", |b| {
        b.iter(|| {
            for k in 0..BOND_BLOCK {
                one_by_one[k] = law.evaluate(black_box(&properties[k]), black_box(&kinematics[k]), &mut states[k]);
            }
            black_box(&one_by_one);
        })
    });
    group.bench_function("block", |b| {
        b.iter(|| {
            law.evaluate_block(black_box(&properties), black_box(&block), &mut states, &skip, &mut responses);
            black_box(&responses);
        })
    });
    group.finish();
}

fn bond(c: &mut Criterion) {
    bench_law(c, "potyondy_cundall", PotyondyCundall);
    bench_law(c, "total_rotation", TotalRotation);
    bench_block(c, "potyondy_cundall_block", PotyondyCundall);
}

criterion_group!(benches, bond);
criterion_main!(benches);
