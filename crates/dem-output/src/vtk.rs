//! Legacy VTK snapshots (ASCII polydata, `--snapshot-format vtk`) that ParaView opens: sphere centres as points with radius,
//! velocity, angular velocity and body id, and bonds as lines.
//!
//! In ParaView, apply a Glyph filter (sphere, scale by `radius`, factor 2) to see the spheres.

use dem_core::Spheres;
use std::io::{self, Write};

/// Writes one snapshot of `spheres` and the bond lines `bonds` to `out`.
pub fn write_snapshot(
    out: &mut (impl Write + ?Sized),
    spheres: &Spheres,
    bonds: &[(u32, u32)],
    time: f64,
) -> io::Result<()> {
    let n = spheres.len();
    writeln!(out, "# vtk DataFile Version 3.0")?;
    writeln!(out, "dem snapshot t = {time:e} s")?;
    writeln!(out, "ASCII")?;
    writeln!(out, "DATASET POLYDATA")?;
    writeln!(out, "POINTS {n} double")?;
    for x in &spheres.position {
        writeln!(out, "{:e} {:e} {:e}", x.x, x.y, x.z)?;
    }
    writeln!(out, "VERTICES {n} {}", 2 * n)?;
    for i in 0..n {
        writeln!(out, "1 {i}")?;
    }
    if !bonds.is_empty() {
        writeln!(out, "LINES {} {}", bonds.len(), 3 * bonds.len())?;
        for (i, j) in bonds {
            writeln!(out, "2 {i} {j}")?;
        }
    }
    writeln!(out, "POINT_DATA {n}")?;
    writeln!(out, "SCALARS radius double 1")?;
    writeln!(out, "LOOKUP_TABLE default")?;
    for r in &spheres.radius {
        writeln!(out, "{r:e}")?;
    }
    writeln!(out, "SCALARS body int 1")?;
    writeln!(out, "LOOKUP_TABLE default")?;
    for b in &spheres.body {
        writeln!(out, "{b}")?;
    }
    for (name, field) in [("velocity", &spheres.velocity), ("angular_velocity", &spheres.angular_velocity)] {
        writeln!(out, "VECTORS {name} double")?;
        for v in field {
            writeln!(out, "{:e} {:e} {:e}", v.x, v.y, v.z)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_core::Vec3;

    #[test]
    fn a_snapshot_lists_every_sphere_and_bond() {
        let mut spheres = Spheres::default();
        spheres.push(Vec3::zeros(), 0.5, 1000.0, 0);
        spheres.push(Vec3::new(1.0, 0.0, 0.0), 0.5, 1000.0, 0);
        let mut out = Vec::new();
        write_snapshot(&mut out, &spheres, &[(0, 1)], 0.0).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert!(text.contains("POINTS 2 double"));
        assert!(text.contains("LINES 1 3\n2 0 1\n"));
        assert!(text.contains("SCALARS radius double 1"));
        assert_eq!(text.lines().filter(|l| l.starts_with("VECTORS")).count(), 2);
    }
}
