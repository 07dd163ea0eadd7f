//! Random sequential addition of rods: each rod gets a uniform random centre and a uniformly random axis
//! direction, and is kept only if none of its spheres overlaps a sphere of a rod already placed (minimum
//! image, so rods straddling a face count). Seeded ChaCha8: the same seed gives the same packing.

use crate::rods::RodGeometry;
use dem_core::Vec3;
use dem_geometry::{ShearedBox, Space};
use rand::{RngExt, SeedableRng};

/// Placement attempts per rod before random sequential addition gives up.
pub const ATTEMPTS_PER_ROD: usize = 10_000;

/// Centres and unit axes of `wanted` non-overlapping rods in `space`; on failure, how many were placed.
pub fn place_rods(space: &ShearedBox, rod: &RodGeometry, wanted: usize, seed: u64) -> Result<Vec<(Vec3, Vec3)>, usize> {
    let lengths = space.lengths();
    let n = rod.spheres;
    let (diameter, rod_length) = (rod.sphere_diameter, rod.length());
    let offsets: Vec<f64> = (0..n).map(|k| (k as f64 - 0.5 * (n as f64 - 1.0)) * diameter).collect();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut placed: Vec<(Vec3, Vec3)> = Vec::with_capacity(wanted);
    while placed.len() < wanted {
        let mut attempt = 0;
        let rod = loop {
            if attempt == ATTEMPTS_PER_ROD {
                return Err(placed.len());
            }
            attempt += 1;
            let centre =
                Vec3::new(rng.random::<f64>(), rng.random::<f64>(), rng.random::<f64>()).component_mul(&lengths);
            let cos_polar = 2.0 * rng.random::<f64>() - 1.0;
            let azimuth = std::f64::consts::TAU * rng.random::<f64>();
            let sin_polar = (1.0 - cos_polar * cos_polar).sqrt();
            let axis = Vec3::new(sin_polar * azimuth.cos(), sin_polar * azimuth.sin(), cos_polar);
            let overlaps = placed.iter().any(|(other, other_axis)| {
                let d = space.displacement(&centre, other);
                // Spheres of two rods can only overlap if the centres are closer than a rod length.
                d.norm() < rod_length
                    && offsets
                        .iter()
                        .any(|a| offsets.iter().any(|b| (d + axis * *a - other_axis * *b).norm() < diameter))
            });
            if !overlaps {
                break (centre, axis);
            }
        };
        placed.push(rod);
    }
    Ok(placed)
}
