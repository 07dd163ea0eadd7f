//! Random sequential addition of rods: each rod gets a uniform random centre and a uniformly random axis
//! direction, and is kept only if none of its spheres overlaps a sphere of a rod already placed (minimum
//! image, so rods straddling a face count). Seeded ChaCha8: the same seed gives the same packing.
//!
//! Two rods can only overlap if their centres are closer than a rod length, so placed rods are kept in a
//! grid of cells at least a rod length wide and a candidate is tested against the 27 cells around its
//! own: the work grows linearly with the number of rods (it was quadratic: 28,000 rods took over a
//! minute). The test and the random draws are the same as a search over every placed rod, so the packing
//! is the same.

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
    let mut grid = CentreGrid::new(lengths, rod_length.max(diameter), space.image_shift() != 0.0);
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
            let overlaps = grid.near(&centre).any(|r| {
                let (other, other_axis) = &placed[r];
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
        grid.insert(&rod.0, placed.len());
        placed.push(rod);
    }
    Ok(placed)
}

/// Placed rods by the cell of their centre; cells at least `reach` wide.
struct CentreGrid {
    cells: [usize; 3],
    width: Vec3,
    rods: Vec<Vec<usize>>,
    /// The images across y are shifted in x: search every x cell of the rows across the boundary.
    sheared: bool,
}

impl CentreGrid {
    fn new(lengths: Vec3, reach: f64, sheared: bool) -> Self {
        // At most 128 cells a side (2M cells): wider cells stay correct, only slower.
        let count = |length: f64| ((length / reach).floor() as usize).clamp(1, 128);
        let cells = [count(lengths.x), count(lengths.y), count(lengths.z)];
        let width = Vec3::new(lengths.x / cells[0] as f64, lengths.y / cells[1] as f64, lengths.z / cells[2] as f64);
        Self { cells, width, rods: vec![Vec::new(); cells[0] * cells[1] * cells[2]], sheared }
    }

    fn cell_of(&self, x: &Vec3) -> [usize; 3] {
        std::array::from_fn(|a| ((x[a] / self.width[a]).floor().max(0.0) as usize).min(self.cells[a] - 1))
    }

    fn index(&self, c: [usize; 3]) -> usize {
        (c[0] * self.cells[1] + c[1]) * self.cells[2] + c[2]
    }

    fn insert(&mut self, centre: &Vec3, rod: usize) {
        let at = self.index(self.cell_of(centre));
        self.rods[at].push(rod);
    }

    /// The cells within one cell of `a` along one axis of `n` cells, each once (periodic).
    fn around(a: usize, n: usize, all: bool) -> impl Iterator<Item = usize> {
        let span: Vec<usize> = if all || n < 3 { (0..n).collect() } else { vec![(a + n - 1) % n, a, (a + 1) % n] };
        span.into_iter()
    }

    /// The rods whose centre lies in the 27 cells around `centre`'s (every x cell of each row when the
    /// images are already shifted, as they are not when a shear cell is built).
    fn near(&self, centre: &Vec3) -> impl Iterator<Item = usize> + '_ {
        let c = self.cell_of(centre);
        Self::around(c[1], self.cells[1], false).flat_map(move |y| {
            Self::around(c[0], self.cells[0], self.sheared).flat_map(move |x| {
                Self::around(c[2], self.cells[2], false)
                    .flat_map(move |z| self.rods[self.index([x, y, z])].iter().copied())
            })
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search over every placed rod that the grid replaces.
    fn place_by_brute_force(space: &ShearedBox, rod: &RodGeometry, wanted: usize, seed: u64) -> Vec<(Vec3, Vec3)> {
        let n = rod.spheres;
        let offsets: Vec<f64> = (0..n).map(|k| (k as f64 - 0.5 * (n as f64 - 1.0)) * rod.sphere_diameter).collect();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut placed: Vec<(Vec3, Vec3)> = Vec::new();
        while placed.len() < wanted {
            let centre = Vec3::new(rng.random::<f64>(), rng.random::<f64>(), rng.random::<f64>())
                .component_mul(&space.lengths());
            let cos_polar = 2.0 * rng.random::<f64>() - 1.0;
            let azimuth = std::f64::consts::TAU * rng.random::<f64>();
            let sin_polar = (1.0 - cos_polar * cos_polar).sqrt();
            let axis = Vec3::new(sin_polar * azimuth.cos(), sin_polar * azimuth.sin(), cos_polar);
            let overlaps = placed.iter().any(|(other, other_axis)| {
                let d = space.displacement(&centre, other);
                offsets
                    .iter()
                    .any(|a| offsets.iter().any(|b| (d + axis * *a - other_axis * *b).norm() < rod.sphere_diameter))
            });
            if !overlaps {
                placed.push((centre, axis));
            }
        }
        placed
    }

    #[test]
    fn the_grid_gives_the_packing_of_the_search_over_every_rod() {
        for (spheres, edges, wanted) in
            [(6, [20.0, 14.0, 31.0], 150), (1, [9.0, 9.0, 9.0], 120), (3, [7.0, 30.0, 7.0], 60)]
        {
            let rod = RodGeometry { spheres, sphere_diameter: 1.0, density: 1.0 };
            let space = ShearedBox::new(Vec3::from(edges)).unwrap();
            for seed in 0..3 {
                assert_eq!(
                    place_rods(&space, &rod, wanted, seed).unwrap(),
                    place_by_brute_force(&space, &rod, wanted, seed)
                );
            }
        }
    }
}
