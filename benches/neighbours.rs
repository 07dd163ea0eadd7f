//! Neighbour search at solid fraction 0.1 (monodisperse spheres, d = 1 mm, periodic and sheared boxes):
//! a full Verlet-list build, and the rebuild check that every step pays.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use dem::core::Vec3;
use dem::geometry::{PeriodicBox, ShearedBox, Space, VerletList};
use rand::{RngExt, SeedableRng};
use std::hint::black_box;

const RADIUS: f64 = 0.5e-3;
const SKIN: f64 = 0.1 * RADIUS;

/// `count` spheres placed uniformly at random in a cube sized for solid fraction 0.1 (overlaps allowed:
/// the search cost depends on density, not on whether the configuration is physical).
fn dilute_spheres(count: usize) -> (Vec3, Vec<Vec3>, Vec<f64>) {
    let volume = count as f64 * 4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3) / 0.1;
    let edge = volume.cbrt();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let positions =
        (0..count).map(|_| Vec3::new(rng.random::<f64>(), rng.random::<f64>(), rng.random::<f64>()) * edge).collect();
    (Vec3::repeat(edge), positions, vec![RADIUS; count])
}

fn bench_space<S: Space>(c: &mut Criterion, name: &str, make: impl Fn(Vec3) -> S) {
    let mut group = c.benchmark_group(name);
    group.sample_size(10);
    for count in [10_000, 100_000] {
        let (edge, positions, radii) = dilute_spheres(count);
        let space = make(edge);
        group.throughput(Throughput::Elements(count as u64));
        group.bench_with_input(BenchmarkId::new("build", count), &count, |b, _| {
            let mut list = VerletList::new(SKIN);
            b.iter(|| {
                list.build(&space, &positions, &radii, |_, _| true).unwrap();
                black_box(list.pairs().len())
            })
        });
        group.bench_with_input(BenchmarkId::new("rebuild_check", count), &count, |b, _| {
            let mut list = VerletList::new(SKIN);
            list.build(&space, &positions, &radii, |_, _| true).unwrap();
            b.iter(|| black_box(list.needs_rebuild(&space, &positions)))
        });
    }
    group.finish();
}

fn neighbours(c: &mut Criterion) {
    bench_space(c, "periodic", |edge| PeriodicBox::new(edge).unwrap());
    bench_space(c, "sheared", |edge| {
        let mut space = ShearedBox::new(edge).unwrap();
        space.set_shift(0.37 * edge.x);
        space
    });
}

criterion_group!(benches, neighbours);
criterion_main!(benches);
