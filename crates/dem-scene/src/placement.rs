//! Where the rods of a kind go: at random without overlap in a box (random sequential addition on a cell
//! grid, linear in the number of rods), on a lattice, or as listed in a CSV file of centres and axes
//! (`x,y,z,axis_x,axis_y,axis_z` per line, metres; a header line is skipped).

use crate::{RodGeometry, SceneError};
use dem_core::Vec3;
use rand::{Rng, RngExt};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::path::Path;

/// Random sequential addition gives up after this many attempts for one rod.
pub const ATTEMPTS_PER_ROD: usize = 10_000;

/// How the copies of a kind are placed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Placement {
    /// `count` rods at random positions and orientations, wholly inside the box `[min, max]`, overlapping
    /// no rod placed before (of any kind).
    Random {
        /// Rods.
        count: usize,
        /// Lower corner of the box the rods lie in (across a periodic axis it spans, the box is that axis's
        /// `[0, L)` and rods may cross its faces), m.
        min: Vec3,
        /// Upper corner, m.
        max: Vec3,
    },
    /// A lattice of `counts` rods along `axis`, the first centred at `origin`, `spacing` apart.
    Lattice {
        /// Centre of the first rod, m.
        origin: Vec3,
        /// Centre-to-centre spacing along x, y, z, m.
        spacing: Vec3,
        /// Rods along x, y, z.
        counts: (usize, usize, usize),
        /// Direction of every rod.
        axis: Vec3,
    },
    /// Centres and axes from a CSV file (relative to the scene file).
    File(String),
}

impl Placement {
    /// Checks the values (the file is read when the scene is built).
    pub fn validate(&self) -> Result<(), SceneError> {
        let invalid = |field, value, allowed: &str| SceneError::Invalid { field, value, allowed: allowed.into() };
        let finite = |v: &Vec3| v.iter().all(|c| c.is_finite());
        match self {
            Placement::Random { count, min, max } => {
                if *count == 0 {
                    return Err(invalid("placement.count", 0.0, "at least 1"));
                }
                if !(finite(min) && finite(max) && (max - min).iter().all(|d| *d > 0.0)) {
                    return Err(invalid("placement.max", max.x, "finite, and above `min` on every axis"));
                }
            }
            Placement::Lattice { origin, spacing, counts, axis } => {
                if !(finite(origin) && finite(spacing) && spacing.iter().all(|s| *s > 0.0)) {
                    return Err(invalid("placement.spacing", spacing.x, "finite and > 0 on every axis"));
                }
                if counts.0 == 0 || counts.1 == 0 || counts.2 == 0 {
                    return Err(invalid("placement.counts", 0.0, "at least 1 along every axis"));
                }
                if !(finite(axis) && axis.norm() > 0.0) {
                    return Err(invalid("placement.axis", axis.norm(), "a non-zero finite vector"));
                }
            }
            Placement::File(name) => {
                if name.is_empty() {
                    return Err(invalid("placement", 0.0, "a file name"));
                }
            }
        }
        Ok(())
    }

    /// How many rods the placement asks for, if known without reading a file (as a float: a count of
    /// 2^64 - 1 rods must be refused by the memory budget, not overflow).
    pub fn count(&self) -> Option<f64> {
        match self {
            Placement::Random { count, .. } => Some(*count as f64),
            Placement::Lattice { counts, .. } => Some(counts.0 as f64 * counts.1 as f64 * counts.2 as f64),
            Placement::File(_) => None,
        }
    }
}

/// Why rods could not be placed.
#[derive(Debug, thiserror::Error)]
pub enum PlacementError {
    /// Random sequential addition found no free place.
    #[error(
        "placed only {placed} of {wanted} rods without overlap after {ATTEMPTS_PER_ROD} attempts for the next; \
         enlarge the box or place fewer"
    )]
    Full {
        /// Rods placed.
        placed: usize,
        /// Rods wanted.
        wanted: usize,
    },
    /// A rod does not fit in its box.
    #[error("a rod of length {length:e} m does not fit in the placement box")]
    TooLong {
        /// Its length, m.
        length: f64,
    },
    /// The CSV file cannot be read.
    #[error("{file}{}: {message}", if *line > 0 { format!(":{line}") } else { String::new() })]
    File {
        /// The file.
        file: String,
        /// The line (1-based; 0: the file as a whole).
        line: usize,
        /// What is wrong.
        message: String,
    },
}

/// Rods placed so far: centre, unit axis, sphere offsets along the axis and radius, binned by centre; in a
/// space periodic with edge `L` where `periodic` holds `Some(L)`, centres lie in `[0, L)` there and a rod
/// meets the others' periodic images too.
#[derive(Default)]
pub struct Placed {
    rods: Vec<(Vec3, Vec3, RodGeometry)>,
    cells: HashMap<[i64; 3], Vec<usize>>,
    width: f64,
    periodic: [Option<f64>; 3],
}

impl Placed {
    /// An empty set binned in cells of `width` (at least the longest rod's length plus a diameter), in a
    /// space with the periodic edges `periodic`.
    pub fn new(width: f64, periodic: [Option<f64>; 3]) -> Self {
        Self { rods: Vec::new(), cells: HashMap::new(), width, periodic }
    }

    /// `x` wrapped into `[0, L)` on each periodic axis.
    fn wrap(&self, x: &Vec3) -> Vec3 {
        Vec3::from_fn(|a, _| self.periodic[a].map_or(x[a], |l| x[a].rem_euclid(l)))
    }

    /// A wrapped centre and, within reach (the cell width) of a periodic face, its copies shifted by `±L`
    /// across it: every image a placed rod could meet.
    fn images(&self, centre: &Vec3) -> Vec<Vec3> {
        let shifts = |a: usize| -> &'static [f64] {
            match self.periodic[a] {
                Some(l) if centre[a] < self.width || centre[a] > l - self.width => &[0.0, -1.0, 1.0],
                _ => &[0.0],
            }
        };
        let lengths = Vec3::from_fn(|a, _| self.periodic[a].unwrap_or(0.0));
        let mut images = Vec::new();
        for &i in shifts(0) {
            for &j in shifts(1) {
                for &k in shifts(2) {
                    images.push(centre + Vec3::new(i, j, k).component_mul(&lengths));
                }
            }
        }
        images
    }

    /// The rods, in order.
    pub fn rods(&self) -> &[(Vec3, Vec3, RodGeometry)] {
        &self.rods
    }

    fn cell(&self, x: &Vec3) -> [i64; 3] {
        std::array::from_fn(|a| (x[a] / self.width).floor() as i64)
    }

    fn push(&mut self, centre: Vec3, axis: Vec3, rod: RodGeometry) {
        let centre = self.wrap(&centre);
        let cell = self.cell(&centre);
        self.cells.entry(cell).or_default().push(self.rods.len());
        self.rods.push((centre, axis, rod));
    }

    /// Whether a rod at `centre` along unit `axis` overlaps a placed one (sphere against sphere), directly
    /// or through a periodic face.
    fn overlaps(&self, centre: &Vec3, axis: &Vec3, rod: &RodGeometry) -> bool {
        self.first_overlapping(centre, axis, rod).is_some()
    }

    /// The first placed rod that a rod at `centre` along unit `axis` overlaps, directly or through a
    /// periodic face (in the order of the images, then of the neighbouring cells).
    fn first_overlapping(&self, centre: &Vec3, axis: &Vec3, rod: &RodGeometry) -> Option<usize> {
        self.images(&self.wrap(centre)).iter().find_map(|image| self.first_overlapping_at(image, axis, rod))
    }

    /// The first placed rod that a rod at exactly `centre` overlaps.
    fn first_overlapping_at(&self, centre: &Vec3, axis: &Vec3, rod: &RodGeometry) -> Option<usize> {
        let c = self.cell(centre);
        for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    // Saturating: a centre far out (1e300 m) has cell i64::MAX, whose neighbour must not overflow.
                    let neighbour = [c[0].saturating_add(dx), c[1].saturating_add(dy), c[2].saturating_add(dz)];
                    let Some(list) = self.cells.get(&neighbour) else { continue };
                    for &k in list {
                        let (other_centre, other_axis, other) = &self.rods[k];
                        if rods_overlap(centre, axis, rod, other_centre, other_axis, other) {
                            return Some(k);
                        }
                    }
                }
            }
        }
        None
    }
}

/// Offsets of a rod's spheres along its axis from its centre, m.
fn offsets(rod: &RodGeometry) -> impl Iterator<Item = f64> + '_ {
    (0..rod.spheres).map(move |k| (k as f64 - 0.5 * (rod.spheres as f64 - 1.0)) * rod.sphere_diameter)
}

fn rods_overlap(a: &Vec3, axis_a: &Vec3, rod_a: &RodGeometry, b: &Vec3, axis_b: &Vec3, rod_b: &RodGeometry) -> bool {
    let reach = 0.5 * (rod_a.length() + rod_b.length()) + rod_a.sphere_diameter.max(rod_b.sphere_diameter);
    let d = a - b;
    if d.norm() >= reach {
        return false;
    }
    let touching = 0.5 * (rod_a.sphere_diameter + rod_b.sphere_diameter);
    offsets(rod_a).any(|s| offsets(rod_b).any(|t| (d + axis_a * s - axis_b * t).norm() < touching))
}

/// Places the rods of `placement` (of shape `rod`) beside those in `placed`, drawing from `rng`; a file is
/// read relative to `folder`.
pub fn place_kind(
    rod: &RodGeometry,
    placement: &Placement,
    placed: &mut Placed,
    rng: &mut impl Rng,
    folder: &Path,
) -> Result<(), PlacementError> {
    match placement {
        Placement::Random { count, min, max } => {
            // Each rod lies wholly inside the box, except across a periodic axis the box spans: there the
            // centres fill it and rods may cross the periodic faces (the overlap test sees the images).
            let reach = 0.5 * (rod.length() + rod.sphere_diameter);
            let spans = |a: usize| placed.periodic[a].is_some_and(|l| min[a] <= 0.0 && max[a] >= l);
            let margin = Vec3::from_fn(|a, _| if spans(a) { 0.0 } else { reach });
            let lo = Vec3::from_fn(|a, _| if spans(a) { 0.0 } else { min[a] + margin[a] });
            let hi = Vec3::from_fn(|a, _| placed.periodic[a].filter(|_| spans(a)).unwrap_or(max[a] - margin[a]));
            if (hi - lo).iter().any(|d| *d < 0.0) {
                return Err(PlacementError::TooLong { length: rod.length() });
            }
            let start = placed.rods().len();
            for _ in 0..*count {
                let mut attempt = 0;
                loop {
                    if attempt == ATTEMPTS_PER_ROD {
                        return Err(PlacementError::Full { placed: placed.rods().len() - start, wanted: *count });
                    }
                    attempt += 1;
                    let u = Vec3::new(rng.random::<f64>(), rng.random::<f64>(), rng.random::<f64>());
                    let centre = lo + (hi - lo).component_mul(&u);
                    let cos_polar = 2.0 * rng.random::<f64>() - 1.0;
                    let azimuth = std::f64::consts::TAU * rng.random::<f64>();
                    let sin_polar = (1.0 - cos_polar * cos_polar).sqrt();
                    let axis = Vec3::new(sin_polar * azimuth.cos(), sin_polar * azimuth.sin(), cos_polar);
                    if !placed.overlaps(&centre, &axis, rod) {
                        placed.push(centre, axis, *rod);
                        break;
                    }
                }
            }
        }
        Placement::Lattice { origin, spacing, counts, axis } => {
            let axis = axis.normalize();
            for i in 0..counts.0 {
                for j in 0..counts.1 {
                    for k in 0..counts.2 {
                        let centre = origin + Vec3::new(i as f64, j as f64, k as f64).component_mul(spacing);
                        placed.push(centre, axis, *rod);
                    }
                }
            }
        }
        Placement::File(name) => {
            let path = folder.join(name);
            let file = path.display().to_string();
            let fail = |line, message: String| PlacementError::File { file: file.clone(), line, message };
            let text = std::fs::read_to_string(&path).map_err(|e| fail(0, format!("cannot read it: {e}")))?;
            let mut any = false;
            for (n, line) in text.lines().enumerate() {
                let fields: Vec<&str> = line.split(',').map(str::trim).collect();
                if line.trim().is_empty() || (n == 0 && fields.iter().any(|f| f.parse::<f64>().is_err())) {
                    continue;
                }
                let values: Vec<f64> = fields
                    .iter()
                    .map(|f| f.parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|_| fail(n + 1, format!("`{line}` is not six numbers x,y,z,axis_x,axis_y,axis_z")))?;
                if values.len() != 6 || !values.iter().all(|v| v.is_finite()) {
                    return Err(fail(n + 1, format!("`{line}` is not six finite numbers x,y,z,axis_x,axis_y,axis_z")));
                }
                let axis = Vec3::new(values[3], values[4], values[5]);
                if axis.norm() == 0.0 {
                    return Err(fail(n + 1, "the axis is zero".into()));
                }
                placed.push(Vec3::new(values[0], values[1], values[2]), axis.normalize(), *rod);
                any = true;
            }
            if !any {
                return Err(fail(0, "no rods listed".into()));
            }
        }
    }
    Ok(())
}

/// Whether any two of `placed` overlap (for lattices and files, which are not placed by this module's
/// overlap test), directly or through a periodic face of its space (the images of a Lees–Edwards box have
/// not slid yet at time zero): `Some((a, b))` names the first pair.
pub fn first_overlap(placed: &Placed) -> Option<(usize, usize)> {
    let mut check = Placed::new(placed.width, placed.periodic);
    for (k, (centre, axis, rod)) in placed.rods().iter().enumerate() {
        if let Some(j) = check.first_overlapping(centre, axis, rod) {
            return Some((j, k));
        }
        check.push(*centre, *axis, *rod);
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rods_far_out_are_binned_without_overflow() {
        // Found by the parser fuzz: a lattice 1e300 m out put centres in cell i64::MAX, and its neighbour
        // overflowed (a panic in debug builds, a wrap to the far side in release).
        let rod = RodGeometry { spheres: 2, sphere_diameter: 1e-3, density: 2500.0 };
        let mut placed = Placed::new(3e-3, [None; 3]);
        let axis = Vec3::x();
        for x in [1e300, -1e300, f64::MAX] {
            let centre = Vec3::new(x, x, 0.0);
            assert!(!placed.overlaps(&centre, &axis, &rod));
            placed.push(centre, axis, rod);
            assert!(placed.overlaps(&centre, &axis, &rod), "a rod overlaps itself placed again");
        }
        assert_eq!(first_overlap(&placed), None);
    }

    #[test]
    fn rods_overlapping_through_a_periodic_face_are_found() {
        // Two rods of 2 spheres along y at x = 0.2 mm and x = 9.6 mm of a 10 mm periodic x: 0.6 mm apart
        // through the face (< d = 1 mm), 9.4 mm apart in open space. A third rod near the y face but 2 mm
        // from the others touches nothing.
        let rod = RodGeometry { spheres: 2, sphere_diameter: 1e-3, density: 2500.0 };
        let placed = |periodic, centres: &[Vec3]| {
            let mut placed = Placed::new(3e-3, periodic);
            for centre in centres {
                placed.push(*centre, Vec3::y(), rod);
            }
            placed
        };
        let three = [Vec3::new(0.0002, 0.005, 0.005), Vec3::new(0.0096, 0.005, 0.005), Vec3::new(0.005, 0.0002, 0.005)];
        assert_eq!(first_overlap(&placed([None; 3], &three)), None);
        assert_eq!(first_overlap(&placed([Some(0.01), None, None], &three)), Some((0, 1)));
        assert_eq!(first_overlap(&placed([None, Some(0.01), Some(0.01)], &three)), None);
        // A centre placed outside the box is wrapped into it first: x = 10.4 mm is x = 0.4 mm, on rod 0.
        let outside = [Vec3::new(0.0002, 0.005, 0.005), Vec3::new(0.0104, 0.005, 0.005)];
        assert_eq!(first_overlap(&placed([Some(0.01), None, None], &outside)), Some((0, 1)));
        assert_eq!(first_overlap(&placed([None; 3], &outside)), None);
        // The random generator sees the images too: a candidate across the face from rod 0 is refused.
        let one = placed([Some(0.01), None, None], &three[..1]);
        assert!(one.overlaps(&Vec3::new(0.0096, 0.005, 0.005), &Vec3::y(), &rod));
        assert!(!one.overlaps(&Vec3::new(0.0080, 0.005, 0.005), &Vec3::y(), &rod));
    }

    #[test]
    fn random_rods_fill_a_periodic_box_to_the_shear_cells_fraction() {
        // 440 rods of 6 spheres at solid fraction 0.1 in a 24 mm periodic cube (the shear cell's reference):
        // with the images seen, rods may cross the faces and the box takes them all, none overlapping another
        // or its images, every centre in the box. (Kept wholly inside, as before, seed 1 stopped at 412.)
        let rod = RodGeometry { spheres: 6, sphere_diameter: 1e-3, density: 2500.0 };
        let placement = Placement::Random { count: 440, min: Vec3::zeros(), max: Vec3::repeat(0.024) };
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
        let mut periodic = Placed::new(7e-3, [Some(0.024); 3]);
        place_kind(&rod, &placement, &mut periodic, &mut rng, Path::new(".")).unwrap();
        assert_eq!(first_overlap(&periodic), None);
        assert!(periodic.rods().iter().all(|(c, _, _)| c.iter().all(|x| (0.0..0.024).contains(x))));
        assert_eq!(periodic.rods().len(), 440);
    }
}
