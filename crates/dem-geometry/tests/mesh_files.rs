//! The OBJ and STL readers: the shipped files read as written, and every format round-trips.

use approx::assert_relative_eq;
use dem_core::Vec3;
use dem_geometry::{MeshError, TriangleMesh, Wall, WallPose};
use std::path::Path;

fn data(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

/// The corners of every triangle, as positions (independent of how the vertices are numbered).
fn corners(mesh: &TriangleMesh) -> Vec<[Vec3; 3]> {
    mesh.triangles.iter().map(|t| t.map(|k| mesh.vertices[k as usize])).collect()
}

#[test]
fn the_square_reads_the_same_from_obj_and_ascii_stl() {
    let obj = TriangleMesh::read(&data("square.obj")).unwrap();
    assert_eq!(obj.vertices.len(), 4);
    assert_eq!(obj.triangles, vec![[0, 1, 2], [0, 2, 3]]);
    let stl = TriangleMesh::read(&data("square.stl")).unwrap();
    // The STL's six corners are welded into the four vertices of the OBJ, in order of appearance.
    assert_eq!(stl, obj);
    assert!(!obj.is_closed(), "a square has a boundary");
    // The same square as one quadrilateral face: split into the fan from its first corner.
    let quad =
        TriangleMesh::from_obj("v -0.01 -0.01 0.0\nv 0.01 -0.01 0.0\nv 0.01 0.01 0.0\nv -0.01 0.01 0.0\nf 1 2 3 4\n");
    assert_eq!(quad.unwrap(), obj);
}

#[test]
fn every_format_round_trips() {
    let tetrahedron = TriangleMesh::read(&data("tetrahedron.obj")).unwrap();
    assert!(tetrahedron.is_closed());
    // The shortest round-trip decimal writes every f64 back exactly.
    assert_eq!(TriangleMesh::from_obj(&tetrahedron.to_obj()).unwrap(), tetrahedron);
    // STL numbers the welded vertices in order of appearance: compare the triangles' corners.
    let ascii = TriangleMesh::from_stl(tetrahedron.to_ascii_stl("t").as_bytes()).unwrap();
    assert_eq!(corners(&ascii), corners(&tetrahedron));
    assert_eq!(ascii.vertices.len(), 4);
    assert!(ascii.is_closed());
    // Binary STL stores f32: the tetrahedron's coordinates (0 and 1) are exact in f32.
    assert_eq!(corners(&TriangleMesh::from_stl(&tetrahedron.to_binary_stl()).unwrap()), corners(&tetrahedron));
    let square = TriangleMesh::read(&data("square.obj")).unwrap();
    let back = TriangleMesh::from_stl(&square.to_binary_stl()).unwrap();
    // 0.01 is not exact in f32: the positions come back to f32 rounding, 2^-24 relative.
    for (a, b) in corners(&back).iter().zip(corners(&square)) {
        for k in 0..3 {
            assert_relative_eq!(a[k], b[k], max_relative = 1e-7);
        }
    }
}

#[test]
fn bad_files_say_where_and_what() {
    let error = TriangleMesh::from_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n").unwrap_err();
    assert_eq!(error.to_string(), "line 4: vertex 4 does not exist (3 read so far)");
    assert_eq!(TriangleMesh::from_obj("v 0 0 0\n").unwrap_err(), MeshError::Empty);
    let unknown = TriangleMesh::read(Path::new("drum.ply")).unwrap_err();
    assert_eq!(unknown.to_string(), "drum.ply: a mesh file must end in .obj or .stl");
    assert!(matches!(TriangleMesh::read(&data("missing.stl")), Err(MeshError::Io { .. })));
}

#[test]
fn a_sphere_on_the_square_mesh_touches_it_like_the_plane() {
    let mesh = Wall::mesh(&TriangleMesh::read(&data("square.obj")).unwrap(), WallPose::at(Vec3::zeros())).unwrap();
    let plane = Wall::plane(Vec3::zeros(), Vec3::z()).unwrap();
    // Over the diagonal both triangles are nearest: still one contact, the plane's.
    for centre in [Vec3::new(0.0, 0.0, 4.9e-4), Vec3::new(3e-3, -2e-3, 4.5e-4), Vec3::new(-7e-3, 7e-3, 4.99e-4)] {
        let (m, p) = (mesh.contact(&centre, 5e-4).unwrap(), plane.contact(&centre, 5e-4).unwrap());
        // Both subtract a height of ~5e-4 m from the radius: agreement to rounding, 1e-19 m. parry's
        // projection onto a triangle goes through barycentric coordinates of points ~1e-2 m from the
        // origin, whose ulp is 1.7e-18 m: the contact point agrees to a few of those.
        assert_relative_eq!(m.overlap, p.overlap, epsilon = 1e-18);
        assert_relative_eq!(m.normal, p.normal, epsilon = 1e-12);
        assert_relative_eq!(m.contact_point, p.contact_point, epsilon = 1e-17);
    }
    assert!(mesh.contact(&Vec3::new(0.0, 0.0, 5.1e-4), 5e-4).is_none());
    // Beyond the square's edge the mesh ends and the plane does not.
    assert!(mesh.contact(&Vec3::new(0.02, 0.0, 4.9e-4), 5e-4).is_none());
}
