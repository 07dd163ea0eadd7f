//! VTK XML PolyData snapshots (`.vtp`) with their arrays appended as raw little-endian binary: sphere
//! centres as points (one vertex each) with radius, body id, velocity, angular velocity, force and torque,
//! the bonds as lines (indices `Int32` while they fit), and the time as field data (`TimeValue`). With the
//! run's [`Fields`], also per sphere its number of `contacts` and its body's `body_stress` (9 components, Pa,
//! compressive positive), and per cell `bond_force` (N, on the bond's first sphere) and `bond_tension` (N):
//! cell data run over the vertices first, then the lines, so a sphere's vertex carries zeros there and
//! ParaView colours the lines by their force. Measured at 200,000 spheres against the legacy ASCII file:
//! README, "Snapshots".
//!
//! Each array is an 8-byte length (`header_type="UInt64"`) followed by its bytes, at the `offset` its
//! `DataArray` names from the `_` that opens `<AppendedData encoding="raw">`. In ParaView, a Glyph filter
//! (sphere, scale by `radius`, factor 2) shows the spheres.

use dem_core::{Mat3, Spheres, Vec3};
use dem_integrate::Fields;
use std::io::{self, Write};

/// One array of the appended block: its XML attributes and its bytes.
struct Array {
    name: &'static str,
    kind: &'static str,
    components: usize,
    bytes: Vec<u8>,
}

fn f64s(values: impl Iterator<Item = f64>) -> Vec<u8> {
    values.flat_map(f64::to_le_bytes).collect()
}

fn vectors(values: &[Vec3]) -> Vec<u8> {
    f64s(values.iter().flat_map(|v| [v.x, v.y, v.z]))
}

/// Indices as `Int32` (4 bytes each) while every index of the snapshot fits, else as `Int64`.
fn indices(values: impl Iterator<Item = u64>, wide: bool) -> (&'static str, Vec<u8>) {
    if wide {
        ("Int64", values.flat_map(|v| (v as i64).to_le_bytes()).collect())
    } else {
        ("Int32", values.flat_map(|v| (v as i32).to_le_bytes()).collect())
    }
}

fn array(name: &'static str, kind: &'static str, components: usize, bytes: Vec<u8>) -> Array {
    Array { name, kind, components, bytes }
}

fn u32s(values: impl Iterator<Item = u32>) -> Vec<u8> {
    values.flat_map(u32::to_le_bytes).collect()
}

/// Tensors row by row (VTK's 9-component order).
fn tensors(values: impl Iterator<Item = Mat3>) -> Vec<u8> {
    f64s(values.flat_map(|m| {
        let rows = [0, 1, 2].map(|r| [m[(r, 0)], m[(r, 1)], m[(r, 2)]]);
        rows.into_iter().flatten()
    }))
}

/// Writes one snapshot of `spheres`, the bond lines `bonds` (the intact bonds, in the order of `fields`' bond
/// arrays) and, if given, the `fields` of the state at `time` to `out` as `.vtp`.
pub fn write_snapshot(
    out: &mut (impl Write + ?Sized),
    spheres: &Spheres,
    bonds: &[(u32, u32)],
    fields: Option<&Fields>,
    time: f64,
) -> io::Result<()> {
    let n = spheres.len();
    let field = [array("TimeValue", "Float64", 1, f64s(std::iter::once(time)))];
    let points = [array("Points", "Float64", 3, vectors(&spheres.position))];
    let mut point_data = vec![
        array("radius", "Float64", 1, f64s(spheres.radius.iter().copied())),
        array("body", "UInt32", 1, u32s(spheres.body.iter().copied())),
        array("velocity", "Float64", 3, vectors(&spheres.velocity)),
        array("angular_velocity", "Float64", 3, vectors(&spheres.angular_velocity)),
        array("force", "Float64", 3, vectors(&spheres.force)),
        array("torque", "Float64", 3, vectors(&spheres.torque)),
    ];
    let mut cell_data = Vec::new();
    if let Some(fields) = fields {
        let consistent = fields.contacts.len() == n
            && fields.bond_force.len() == bonds.len()
            && fields.bond_tension.len() == bonds.len()
            && spheres.body.iter().all(|&b| (b as usize) < fields.body_stress.len());
        if !consistent {
            return Err(io::Error::other("snapshot fields do not match the spheres and bonds written"));
        }
        let stress = spheres.body.iter().map(|&b| fields.body_stress[b as usize]);
        point_data.push(array("contacts", "UInt32", 1, u32s(fields.contacts.iter().copied())));
        point_data.push(array("body_stress", "Float64", 9, tensors(stress)));
        let vertex_zeros = std::iter::repeat_n(Vec3::zeros(), n);
        let force: Vec<Vec3> = vertex_zeros.chain(fields.bond_force.iter().copied()).collect();
        let tension = std::iter::repeat_n(0.0, n).chain(fields.bond_tension.iter().copied());
        cell_data.push(array("bond_force", "Float64", 3, vectors(&force)));
        cell_data.push(array("bond_tension", "Float64", 1, f64s(tension)));
    }
    let wide = n.max(2 * bonds.len()) > i32::MAX as usize;
    let index_array = |name, (kind, bytes)| array(name, kind, 1, bytes);
    let verts =
        [index_array("connectivity", indices(0..n as u64, wide)), index_array("offsets", indices(1..=n as u64, wide))];
    let pairs = bonds.iter().flat_map(|&(i, j)| [u64::from(i), u64::from(j)]);
    let lines = [
        index_array("connectivity", indices(pairs, wide)),
        index_array("offsets", indices((1..=bonds.len() as u64).map(|k| 2 * k), wide)),
    ];
    let mut offset = 0usize;
    // Field data has no piece to take its length from: its arrays say how many tuples they hold (without it,
    // VTK's reader reads none).
    let mut tags = |arrays: &[Array], indent: &str, counted: bool| -> String {
        let mut text = String::new();
        for a in arrays {
            let tuples = if counted {
                format!(" NumberOfTuples=\"{}\"", a.bytes.len() / (8 * a.components))
            } else {
                String::new()
            };
            text += &format!(
                "{indent}<DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\"{tuples} format=\"appended\" offset=\"{offset}\"/>\n",
                a.kind, a.name, a.components
            );
            offset += 8 + a.bytes.len();
        }
        text
    };
    let mut xml = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" \
         header_type=\"UInt64\">\n  <PolyData>\n",
    );
    xml += "    <FieldData>\n";
    xml += &tags(&field, "      ", true);
    xml += "    </FieldData>\n";
    xml += &format!(
        "    <Piece NumberOfPoints=\"{n}\" NumberOfVerts=\"{n}\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" \
         NumberOfPolys=\"0\">\n",
        bonds.len()
    );
    xml += "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    xml += &tags(&point_data, "        ", false);
    xml += "      </PointData>\n";
    if !cell_data.is_empty() {
        xml += "      <CellData Vectors=\"bond_force\">\n";
        xml += &tags(&cell_data, "        ", false);
        xml += "      </CellData>\n";
    }
    xml += "      <Points>\n";
    xml += &tags(&points, "        ", false);
    xml += "      </Points>\n      <Verts>\n";
    xml += &tags(&verts, "        ", false);
    xml += "      </Verts>\n      <Lines>\n";
    xml += &tags(&lines, "        ", false);
    xml += "      </Lines>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
    out.write_all(xml.as_bytes())?;
    for a in field.iter().chain(&point_data).chain(&cell_data).chain(&points).chain(&verts).chain(&lines) {
        out.write_all(&(a.bytes.len() as u64).to_le_bytes())?;
        out.write_all(&a.bytes)?;
    }
    out.write_all(b"\n  </AppendedData>\n</VTKFile>\n")
}
