//! One contact evaluation, frictionless and with Mindlin history (ns per call).

use criterion::{Criterion, criterion_group, criterion_main};
use dem_contact::{ContactGeometry, ContactLaw, frictionless_hertz, hertz_mindlin};
use dem_core::{ContactMaterial, Vec3};
use std::hint::black_box;

fn reference_geometry() -> ContactGeometry {
    // The project's reference spheres (d = 1 mm, rho = 2500) at about half the 1 m/s peak overlap.
    let radius = 0.5e-3;
    let mass = dem_core::sphere_mass(2500.0, radius);
    ContactGeometry::new(
        Vec3::new(2.0 * radius - 7.0e-6, 1.0e-6, 0.0),
        radius,
        radius,
        dem_core::reduced(6.0 * mass, 6.0 * mass),
        Vec3::new(-0.6, 0.2, 0.05),
        Vec3::new(3.0, -1.0, 2.0),
        Vec3::new(0.3, 0.0, 0.0),
        Vec3::new(-2.0, 0.5, 1.0),
        1.0e-7,
    )
    .expect("the reference spheres overlap")
}

fn contact_evaluation(c: &mut Criterion) {
    let geometry = reference_geometry();
    let frictionless = frictionless_hertz(&ContactMaterial::new(1e8, 0.3, 0.0, 0.0149).unwrap());
    let frictional = hertz_mindlin(&ContactMaterial::new(1e8, 0.3, 0.5, 0.0149).unwrap());
    c.bench_function("frictionless_hertz", |b| {
        b.iter(|| frictionless.evaluate(black_box(&geometry), black_box(&mut ())))
    });
    let mut history = Default::default();
    frictional.evaluate(&geometry, &mut history);
    c.bench_function("hertz_mindlin", |b| {
        b.iter(|| frictional.evaluate(black_box(&geometry), black_box(&mut history)))
    });
}

criterion_group!(benches, contact_evaluation);
criterion_main!(benches);
