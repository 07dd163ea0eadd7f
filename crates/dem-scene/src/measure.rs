//! Measurements of a general scene: the packing fraction in a box, the angle of repose of a bed in a
//! drum, and the stress of a periodic box.
//!
//! - Packing fraction: `phi = sum V_s / V_box` over the spheres whose centres lie in the box (the box should
//!   lie a few diameters inside the bed, where cutting spheres at its faces averages out).
//! - Angle of repose: the sphere centres are projected on the plane normal to the drum axis `a`; the long
//!   principal axis `e` of their second-moment tensor there lies along the bed's free surface (a bed
//!   filling up to half the drum is a circular segment, elongated along its chord); the angle is
//!   `asin(|e . g^|)`, `g^` the unit gravity, in degrees.
//!
//! Each is built from exact sums over the spheres (two passes for the angle: the mean, then the moment
//! about it), so that the parts of a decomposed domain each sum their own and give the one-part values.
//! - Stress: `dem_shear::rod_stress` (docs/physics.md §6) over the box; reported as the pressure
//!   `p = tr P / 3`, the shear stress `tau = -P_xy` and `P_xx, P_yy, P_zz`, each total, kinetic and
//!   collisional ([`STRESS_COLUMNS`]).

use dem_core::{ExactAccumulator, ExactSum, Mat3, Spheres, Vec3};
use dem_shear::StressTensor;
use serde::{Deserialize, Serialize};

/// The columns of a stress measurement, in the order of [`stress_values`].
pub const STRESS_COLUMNS: [&str; 12] = [
    "pressure (Pa)",
    "pressure kinetic (Pa)",
    "pressure collisional (Pa)",
    "shear stress (Pa)",
    "shear stress kinetic (Pa)",
    "shear stress collisional (Pa)",
    "P_xx (Pa)",
    "P_yy (Pa)",
    "P_zz (Pa)",
    "P_xx collisional (Pa)",
    "P_yy collisional (Pa)",
    "P_zz collisional (Pa)",
];

/// The values of [`STRESS_COLUMNS`] for a stress tensor: `tr P / 3`, `-P_xy` (total, kinetic,
/// collisional), the total normal stresses and their collisional parts, Pa.
pub fn stress_values(stress: &StressTensor) -> [f64; 12] {
    let (total, kinetic, collisional) = (stress.total(), stress.kinetic, stress.collisional);
    let pressure = |p: &Mat3| p.trace() / 3.0;
    // -P_xy, as the shear-flow study reports it (-P_yx equals it on average: the study's symmetry check).
    let shear = |p: &Mat3| -p[(0, 1)];
    [
        pressure(&total),
        pressure(&kinetic),
        pressure(&collisional),
        shear(&total),
        shear(&kinetic),
        shear(&collisional),
        total[(0, 0)],
        total[(1, 1)],
        total[(2, 2)],
        collisional[(0, 0)],
        collisional[(1, 1)],
        collisional[(2, 2)],
    ]
}

/// Solid fraction of the spheres whose centres lie in `[min, max]`.
pub fn packing_fraction(spheres: &Spheres, min: &Vec3, max: &Vec3) -> f64 {
    packed_volume(spheres, &[], min, max).value() / (max - min).product()
}

/// `sum V_s` of the spheres marked in `owned` (all when it is empty) whose centres lie in `[min, max]`, an
/// exact sum: a decomposed domain's parts each sum their own.
pub fn packed_volume(spheres: &Spheres, owned: &[bool], min: &Vec3, max: &Vec3) -> ExactSum {
    let inside = |x: &Vec3| (0..3).all(|a| x[a] >= min[a] && x[a] <= max[a]);
    let mut volume = ExactAccumulator::new();
    for k in (0..spheres.len()).filter(|&k| owned.is_empty() || owned[k]) {
        if inside(&spheres.position[k]) {
            volume.add(4.0 / 3.0 * std::f64::consts::PI * spheres.radius[k].powi(3));
        }
    }
    volume.sum()
}

/// The angle between the free surface of the bed in a drum of axis `axis` and the plane normal to
/// `gravity`, degrees (`NaN` with fewer than 3 spheres).
pub fn angle_of_repose(spheres: &Spheres, axis: &Vec3, gravity: &Vec3) -> f64 {
    let centre = ReposeCentre::of(spheres, &[], axis);
    repose_angle(&ReposeMoment::of(spheres, &[], axis, &centre).moment(), centre.count, gravity)
}

/// The first pass of an angle of repose over the spheres marked in `owned` (all when empty): the sum of the
/// projected centres and their count, exact (parts of a decomposed domain merge theirs).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ReposeCentre {
    sum: [ExactSum; 3],
    pub count: u64,
}

impl ReposeCentre {
    pub fn of(spheres: &Spheres, owned: &[bool], axis: &Vec3) -> Self {
        let a = axis.normalize();
        let mut sum: [ExactAccumulator; 3] = Default::default();
        let mut count = 0;
        for k in (0..spheres.len()).filter(|&k| owned.is_empty() || owned[k]) {
            let x = &spheres.position[k];
            let projected = x - a * a.dot(x);
            (0..3).for_each(|c| sum[c].add(projected[c]));
            count += 1;
        }
        ReposeCentre { sum: sum.map(ExactAccumulator::sum), count }
    }

    pub fn merge(&mut self, other: &ReposeCentre) {
        (0..3).for_each(|c| self.sum[c].merge(&other.sum[c]));
        self.count += other.count;
    }

    /// The mean projected centre, m.
    pub fn centre(&self) -> Vec3 {
        Vec3::new(self.sum[0].value(), self.sum[1].value(), self.sum[2].value()) / self.count as f64
    }
}

/// The second pass: `sum d (x) d` of the projected centres about their mean `d = x - a (a . x) - c`, exact.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ReposeMoment {
    sum: [ExactSum; 9],
}

impl ReposeMoment {
    pub fn of(spheres: &Spheres, owned: &[bool], axis: &Vec3, centre: &ReposeCentre) -> Self {
        let (a, c) = (axis.normalize(), centre.centre());
        let mut sum: [ExactAccumulator; 9] = Default::default();
        for k in (0..spheres.len()).filter(|&k| owned.is_empty() || owned[k]) {
            let x = &spheres.position[k];
            let d = x - a * a.dot(x) - c;
            (0..9).for_each(|e| sum[e].add(d[e / 3] * d[e % 3]));
        }
        ReposeMoment { sum: sum.map(ExactAccumulator::sum) }
    }

    pub fn merge(&mut self, other: &ReposeMoment) {
        (0..9).for_each(|e| self.sum[e].merge(&other.sum[e]));
    }

    /// The second-moment tensor, m².
    pub fn moment(&self) -> Mat3 {
        Mat3::from_fn(|r, c| self.sum[3 * r + c].value())
    }
}

/// The angle of repose from the second-moment tensor of `count` projected centres, degrees (`NaN` with fewer
/// than 3).
pub fn repose_angle(moment: &Mat3, count: u64, gravity: &Vec3) -> f64 {
    if count < 3 {
        return f64::NAN;
    }
    let eigen = moment.symmetric_eigen();
    let longest = (0..3).max_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j])).unwrap_or(0);
    let surface = eigen.eigenvectors.column(longest).into_owned();
    let down = gravity.normalize();
    surface.dot(&down).abs().clamp(0.0, 1.0).asin().to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spheres_at(points: &[Vec3], radius: f64) -> Spheres {
        let mut s = Spheres::with_capacity(points.len());
        for p in points {
            s.push(*p, radius, 1000.0, 0);
        }
        s
    }

    #[test]
    fn a_simple_cubic_lattice_fills_pi_over_six() {
        // Spheres of diameter d on a cubic lattice of spacing d: phi = pi / 6, counting the centres in a
        // box of 10 x 10 x 10 cells (centres at the cell centres).
        let d = 1e-3;
        let points: Vec<Vec3> = (0..10)
            .flat_map(|i| (0..10).flat_map(move |j| (0..10).map(move |k| Vec3::new(i as f64, j as f64, k as f64))))
            .map(|p| (p + Vec3::repeat(0.5)) * d)
            .collect();
        let phi = packing_fraction(&spheres_at(&points, 0.5 * d), &Vec3::zeros(), &Vec3::repeat(10.0 * d));
        assert!((phi - std::f64::consts::PI / 6.0).abs() < 1e-12, "{phi}");
    }

    #[test]
    fn a_tilted_half_disc_bed_gives_its_tilt() {
        // A bed filling the lower half of a drum of axis z, its chord tilted by 30 degrees: sample the half
        // disc on a fine grid and rotate it.
        let tilt = 30f64.to_radians();
        let mut points = Vec::new();
        for i in -100..=100 {
            for j in -100..=0 {
                let (x, y) = (i as f64 / 100.0, j as f64 / 100.0);
                if x * x + y * y <= 1.0 {
                    let (c, s) = (tilt.cos(), tilt.sin());
                    points.push(Vec3::new(c * x - s * y, s * x + c * y, 0.3 * (i % 3) as f64));
                }
            }
        }
        let angle = angle_of_repose(&spheres_at(&points, 0.01), &Vec3::z(), &Vec3::new(0.0, -9.81, 0.0));
        // The grid is symmetric about the tilted chord's normal: the principal axis is the chord to rounding.
        assert!((angle - 30.0).abs() < 1e-9, "{angle}");
    }
}
