//! Cost of one bond evaluation (one bond, one step) for each law.
//!
//! Run with `cargo bench -p dem-bond --bench bond -- --warm-up-time 1 --measurement-time 3`.

use criterion::{Criterion, criterion_group, criterion_main};
use dem_bond::{BondKinematics, BondLaw, BondProperties, PotyondyCundall, TotalRotation};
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

fn bond(c: &mut Criterion) {
    bench_law(c, "potyondy_cundall", PotyondyCundall);
    bench_law(c, "total_rotation", TotalRotation);
}

criterion_group!(benches, bond);
criterion_main!(benches);
