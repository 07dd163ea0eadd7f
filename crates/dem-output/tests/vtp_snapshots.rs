//! `.vtp` snapshots and their `.pvd` collection read back by a small reader of their own (the XML tags and
//! the raw appended arrays), every array against the state it was written from, bit for bit.

use dem_core::{Mat3, Spheres, Vec3};
use dem_integrate::{Fields, GivenSample};
use dem_output::Snapshots;
use dem_output::pvd::Collection;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The arrays of a `.vtp` file by `(section, name)`: `type`, components and raw bytes; and the Piece's
/// counts.
struct Vtp {
    arrays: BTreeMap<(String, String), (String, usize, Vec<u8>)>,
    points: usize,
    verts: usize,
    lines: usize,
}

fn attribute(tag: &str, name: &str) -> String {
    let start = tag.find(&format!(" {name}=\"")).unwrap_or_else(|| panic!("no {name} in {tag}")) + name.len() + 3;
    let end = start + tag[start..].find('"').unwrap();
    tag[start..end].to_string()
}

fn read_vtp(bytes: &[u8]) -> Vtp {
    let marker = b"<AppendedData encoding=\"raw\">";
    let at = bytes.windows(marker.len()).position(|w| w == marker).expect("an appended block");
    let header = std::str::from_utf8(&bytes[..at]).expect("an XML header");
    let underscore = at + bytes[at..].iter().position(|&b| b == b'_').unwrap();
    let data = &bytes[underscore + 1..];
    assert!(header.contains("byte_order=\"LittleEndian\"") && header.contains("header_type=\"UInt64\""));
    let mut section = String::new();
    let mut arrays = BTreeMap::new();
    let (mut points, mut verts, mut lines) = (0, 0, 0);
    for line in header.lines().map(str::trim) {
        if line.starts_with("<Piece ") {
            points = attribute(line, "NumberOfPoints").parse().unwrap();
            verts = attribute(line, "NumberOfVerts").parse().unwrap();
            lines = attribute(line, "NumberOfLines").parse().unwrap();
        } else if line.starts_with("<DataArray ") {
            assert_eq!(attribute(line, "format"), "appended");
            let offset: usize = attribute(line, "offset").parse().unwrap();
            let length = u64::from_le_bytes(data[offset..offset + 8].try_into().unwrap()) as usize;
            let raw = data[offset + 8..offset + 8 + length].to_vec();
            let components = attribute(line, "NumberOfComponents").parse().unwrap();
            arrays.insert((section.clone(), attribute(line, "Name")), (attribute(line, "type"), components, raw));
        } else if let Some(name) = line.strip_prefix('<').filter(|l| !l.starts_with('/')) {
            section = name.split([' ', '>']).next().unwrap().to_string();
        }
    }
    assert!(bytes.ends_with(b"\n  </AppendedData>\n</VTKFile>\n"));
    Vtp { arrays, points, verts, lines }
}

impl Vtp {
    fn array(&self, section: &str, name: &str, kind: &str, components: usize) -> &[u8] {
        let (found_kind, found_components, raw) =
            self.arrays.get(&(section.to_string(), name.to_string())).unwrap_or_else(|| panic!("no {section}/{name}"));
        assert_eq!((found_kind.as_str(), *found_components), (kind, components), "{section}/{name}");
        raw
    }

    fn f64s(&self, section: &str, name: &str, components: usize) -> Vec<f64> {
        let raw = self.array(section, name, "Float64", components);
        raw.chunks_exact(8).map(|c| f64::from_le_bytes(c.try_into().unwrap())).collect()
    }

    /// Indices, written as `Int32` (every snapshot here is far from 2^31 spheres).
    fn i64s(&self, section: &str, name: &str) -> Vec<i64> {
        let raw = self.array(section, name, "Int32", 1);
        raw.chunks_exact(4).map(|c| i64::from(i32::from_le_bytes(c.try_into().unwrap()))).collect()
    }
}

fn flat(vectors: &[Vec3]) -> Vec<f64> {
    vectors.iter().flat_map(|v| [v.x, v.y, v.z]).collect()
}

/// Spheres whose every field differs from sphere to sphere (no value that a swapped or shifted array could
/// reproduce).
fn spheres(n: usize) -> Spheres {
    let mut spheres = Spheres::default();
    for i in 0..n {
        let x = i as f64;
        spheres.push(Vec3::new(x * 1.1, -x / 3.0, 0.25 + x), 0.5e-3 + x * 1e-6, 2500.0, (i / 3) as u32);
        spheres.velocity[i] = Vec3::new(0.1 * x, -1.0 / (x + 3.0), 7.0);
        spheres.angular_velocity[i] = Vec3::new(-x, 2.0 * x + 0.5, 1.0 / 7.0);
        spheres.force[i] = Vec3::new(1e-3 * x, -2e-3, x.sqrt());
        spheres.torque[i] = Vec3::new(-1e-6 * x, 3e-7, -x);
    }
    spheres
}

fn check_against(vtp: &Vtp, spheres: &Spheres, bonds: &[(u32, u32)], time: f64) {
    let n = spheres.len();
    assert_eq!((vtp.points, vtp.verts, vtp.lines), (n, n, bonds.len()));
    assert_eq!(vtp.f64s("FieldData", "TimeValue", 1), vec![time]);
    assert_eq!(vtp.f64s("Points", "Points", 3), flat(&spheres.position));
    assert_eq!(vtp.f64s("PointData", "radius", 1), spheres.radius);
    let body = vtp.array("PointData", "body", "UInt32", 1);
    let body: Vec<u32> = body.chunks_exact(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect();
    assert_eq!(body, spheres.body);
    assert_eq!(vtp.f64s("PointData", "velocity", 3), flat(&spheres.velocity));
    assert_eq!(vtp.f64s("PointData", "angular_velocity", 3), flat(&spheres.angular_velocity));
    assert_eq!(vtp.f64s("PointData", "force", 3), flat(&spheres.force));
    assert_eq!(vtp.f64s("PointData", "torque", 3), flat(&spheres.torque));
    assert_eq!(vtp.i64s("Verts", "connectivity"), (0..n as i64).collect::<Vec<_>>());
    assert_eq!(vtp.i64s("Verts", "offsets"), (1..=n as i64).collect::<Vec<_>>());
    let pairs: Vec<i64> = bonds.iter().flat_map(|&(i, j)| [i64::from(i), i64::from(j)]).collect();
    assert_eq!(vtp.i64s("Lines", "connectivity"), pairs);
    assert_eq!(vtp.i64s("Lines", "offsets"), (1..=bonds.len() as i64).map(|k| 2 * k).collect::<Vec<_>>());
    let with_fields = vtp.arrays.contains_key(&("PointData".to_string(), "contacts".to_string()));
    let expected = if with_fields { 16 } else { 12 };
    assert_eq!(vtp.arrays.len(), expected, "{:?}", vtp.arrays.keys().collect::<Vec<_>>());
}

/// The arrays of the run's fields: per sphere its contacts and its body's stress (row by row), per cell (the
/// vertices, then the lines) the bond force and tension, zero on the vertices.
fn check_fields(vtp: &Vtp, spheres: &Spheres, fields: &Fields) {
    let n = spheres.len();
    let contacts = vtp.array("PointData", "contacts", "UInt32", 1);
    let contacts: Vec<u32> = contacts.chunks_exact(4).map(|c| u32::from_le_bytes(c.try_into().unwrap())).collect();
    assert_eq!(contacts, fields.contacts);
    let stress: Vec<f64> = spheres
        .body
        .iter()
        .flat_map(|&b| {
            let m = fields.body_stress[b as usize];
            [0, 1, 2].into_iter().flat_map(move |r| [m[(r, 0)], m[(r, 1)], m[(r, 2)]])
        })
        .collect();
    assert_eq!(vtp.f64s("PointData", "body_stress", 9), stress);
    let mut force = vec![Vec3::zeros(); n];
    force.extend(&fields.bond_force);
    assert_eq!(vtp.f64s("CellData", "bond_force", 3), flat(&force));
    let mut tension = vec![0.0; n];
    tension.extend(&fields.bond_tension);
    assert_eq!(vtp.f64s("CellData", "bond_tension", 1), tension);
}

/// Fields whose every value differs (7 spheres in bodies of 3, so bodies 0, 1, 2; four bonds).
fn shown() -> GivenSample {
    let bonds = vec![(0, 1), (1, 2), (3, 4), (5, 6)];
    let stress = |b: f64| Mat3::from_fn(|r, c| b * 10.0 + r as f64 * 3.0 + c as f64 + 0.5);
    let fields = Fields {
        contacts: vec![0, 3, 1, 4, 1, 5, 9],
        bond_force: (0..4).map(|k| Vec3::new(k as f64, -2.0 * k as f64 - 1.0, 0.125)).collect(),
        bond_tension: vec![1.5, -2.5, 3.5, -4.5],
        body_stress: (0..3).map(|b| stress(b as f64)).collect(),
    };
    GivenSample { bonds, fields }
}

#[test]
fn the_fields_of_a_run_read_back_as_written_and_are_computed_only_for_a_vtp() {
    let spheres = spheres(7);
    let shown = shown();
    let folder = scratch("fields");
    let mut series = Snapshots::new(folder.clone(), "scene", 2);
    for _ in 0..3 {
        series.observe_sample(&spheres, &shown, 0.5);
    }
    series.finish().unwrap();
    for k in 0..2 {
        let vtp = read_vtp(&std::fs::read(folder.join(format!("scene_{k:05}.vtp"))).unwrap());
        check_against(&vtp, &spheres, &shown.bonds, 0.5);
        check_fields(&vtp, &spheres, &shown.fields);
    }
    std::fs::remove_dir_all(&folder).unwrap();
    // Fields that do not match the spheres or bonds are an error, not a file ParaView would misread.
    let mut wrong = shown.fields.clone();
    wrong.contacts.pop();
    let mut bytes = Vec::new();
    assert!(dem_output::vtp::write_snapshot(&mut bytes, &spheres, &shown.bonds, Some(&wrong), 0.0).is_err());
}

fn scratch(name: &str) -> PathBuf {
    let folder = std::env::temp_dir().join(format!("dem-output-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&folder);
    folder
}

#[test]
fn every_array_of_a_snapshot_reads_back_as_the_state_it_was_written_from() {
    let spheres = spheres(7);
    let bonds = [(0, 1), (1, 2), (3, 4), (5, 6)];
    let mut bytes = Vec::new();
    dem_output::vtp::write_snapshot(&mut bytes, &spheres, &bonds, None, 1.25e-3).unwrap();
    check_against(&read_vtp(&bytes), &spheres, &bonds, 1.25e-3);
}

#[test]
fn a_snapshot_without_spheres_or_bonds_is_a_valid_empty_piece() {
    let mut bytes = Vec::new();
    dem_output::vtp::write_snapshot(&mut bytes, &Spheres::default(), &[], None, 0.0).unwrap();
    check_against(&read_vtp(&bytes), &Spheres::default(), &[], 0.0);
}

fn collection(folder: &Path, name: &str) -> Collection {
    Collection::parse(&std::fs::read_to_string(folder.join(format!("{name}.pvd"))).unwrap())
}

#[test]
fn a_series_lists_every_snapshot_with_its_time_and_a_resumed_one_goes_on() {
    let folder = scratch("series");
    let bonds = [(0, 1)];
    let states: Vec<(Spheres, f64)> = (0..7).map(|k| (spheres(3 + k), 1e-4 * k as f64 + 1e-5)).collect();
    // Every second of seven samples: snapshots 0, 1, 2, 3 at samples 0, 2, 4, 6.
    let mut series = Snapshots::new(folder.clone(), "shear", 2);
    for (spheres, time) in &states[..5] {
        series.observe_spheres(spheres, &bonds, *time);
    }
    series.finish().unwrap();
    // Killed after sample 4 (snapshot 2 written), resumed from a checkpoint after sample 3: snapshot 2 is
    // written again, and the collection does not list it twice.
    let mut resumed = Snapshots::new(folder.clone(), "shear", 2).after(4);
    for (spheres, time) in &states[4..] {
        resumed.observe_spheres(spheres, &bonds, *time);
    }
    resumed.finish().unwrap();
    let listed = collection(&folder, "shear");
    let expected: Vec<(f64, String)> =
        [0, 2, 4, 6].iter().enumerate().map(|(k, &s)| (states[s].1, format!("shear_{k:05}.vtp"))).collect();
    assert_eq!(listed.entries, expected);
    for (k, &s) in [0, 2, 4, 6].iter().enumerate() {
        let bytes = std::fs::read(folder.join(format!("shear_{k:05}.vtp"))).unwrap();
        check_against(&read_vtp(&bytes), &states[s].0, &bonds, states[s].1);
    }
    std::fs::remove_dir_all(&folder).unwrap();
}

#[test]
fn the_legacy_format_writes_vtk_files_and_no_collection() {
    let folder = scratch("legacy");
    let mut series = Snapshots::new(folder.clone(), "scene", 1).format(dem_output::SnapshotFormat::Vtk);
    series.observe_spheres(&spheres(2), &[(0, 1)], 0.0);
    series.finish().unwrap();
    let text = std::fs::read_to_string(folder.join("scene_00000.vtk")).unwrap();
    assert!(text.starts_with("# vtk DataFile Version 3.0\n"), "{text}");
    assert!(!folder.join("scene.pvd").exists());
    std::fs::remove_dir_all(&folder).unwrap();
}
