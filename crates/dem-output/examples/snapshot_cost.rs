//! The cost of one snapshot at 200,000 spheres (20,000 rods of 10, 180,000 bonds), in each format, and as a
//! `.vtp` with a run's fields (contacts, body stress, bond force and tension; their computation is the run's,
//! not timed here): the median wall time of five atomic writes (to a file on disk, synced, as a run writes
//! it) and the file size.
//! The numbers of README's "Snapshots" come from
//! `cargo run --release -p dem-output --example snapshot_cost`.

use dem_core::{Mat3, Spheres, Vec3};
use dem_integrate::{Fields, GivenSample};
use dem_output::{SnapshotFormat, Snapshots};
use std::time::Instant;

fn main() {
    let (rods, per_rod) = (20_000, 10);
    let mut spheres = Spheres::default();
    let mut bonds = Vec::new();
    // A fixed pseudo-random state, every value with full digits (as in a run).
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for rod in 0..rods {
        let start = Vec3::new(next(), next(), next()) * 0.2;
        for k in 0..per_rod {
            let i = spheres.len();
            spheres.push(start + Vec3::new(1e-3 * k as f64, 0.0, 0.0), 0.5e-3, 2500.0, rod as u32);
            spheres.velocity[i] = Vec3::new(next(), next(), next());
            spheres.angular_velocity[i] = Vec3::new(next(), next(), next()) * 100.0;
            spheres.force[i] = Vec3::new(next(), next(), next()) * 1e-3;
            spheres.torque[i] = Vec3::new(next(), next(), next()) * 1e-7;
            if k > 0 {
                bonds.push((i as u32 - 1, i as u32));
            }
        }
    }
    let folder = std::env::temp_dir().join(format!("dem-snapshot-cost-{}", std::process::id()));
    println!("{} spheres, {} bonds; median of 5 writes", spheres.len(), bonds.len());
    let fields = Fields {
        contacts: (0..spheres.len()).map(|_| (4.0 * (next() + 0.5)) as u32).collect(),
        bond_force: bonds.iter().map(|_| Vec3::new(next(), next(), next())).collect(),
        bond_tension: bonds.iter().map(|_| next()).collect(),
        body_stress: (0..rods).map(|_| Mat3::from_fn(|_, _| next() * 1e3)).collect(),
    };
    let shown = GivenSample { bonds: bonds.clone(), fields };
    for (format, with_fields) in
        [(SnapshotFormat::Vtk, false), (SnapshotFormat::Vtp, false), (SnapshotFormat::Vtp, true)]
    {
        let mut times = Vec::new();
        let mut series = Snapshots::new(folder.clone(), "cost", 1).format(format);
        for k in 0..5 {
            let start = Instant::now();
            if with_fields {
                series.observe_sample(&spheres, &shown, 1e-3 * k as f64);
            } else {
                series.observe_spheres(&spheres, &bonds, 1e-3 * k as f64);
            }
            times.push(start.elapsed().as_secs_f64());
        }
        series.finish().expect("the snapshots are written");
        times.sort_by(f64::total_cmp);
        let file = folder.join(format!("cost_00000.{}", format.extension()));
        let bytes = std::fs::metadata(&file).expect("a snapshot").len();
        let with = if with_fields { " with fields" } else { "" };
        println!(
            "{format}{with}: {:.1} MB per snapshot ({:.1} bytes per sphere), {:.3} s per write",
            bytes as f64 / 1e6,
            bytes as f64 / spheres.len() as f64,
            times[2]
        );
    }
    std::fs::remove_dir_all(&folder).expect("the scratch folder is removed");
}
