//! Triangle meshes from files: Wavefront OBJ and STL (ASCII or binary), and back.
//!
//! Coordinates are read as they are written (the engine's unit is the metre). OBJ faces with more than
//! three corners are split into a fan from their first corner; `v/vt/vn` corners keep the vertex index,
//! negative indices count back from the last vertex read. STL stores every triangle's corners apart, so
//! corners at bit-identical positions are merged into one vertex (a closed STL surface becomes a closed
//! mesh). A binary STL is recognised by its size, `84 + 50 n` bytes for the `n` of its header.

use dem_core::Vec3;
use std::collections::HashMap;
use std::path::Path;
use thiserror::Error;

/// Why a mesh cannot be read.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum MeshError {
    /// The file cannot be read.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// What the system said.
        message: String,
    },
    /// The extension is neither `.obj` nor `.stl`.
    #[error("{path}: a mesh file must end in .obj or .stl")]
    UnknownFormat {
        /// The file.
        path: String,
    },
    /// A line that cannot be understood.
    #[error("line {line}: {message}")]
    Parse {
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// No triangles.
    #[error("the mesh has no triangles")]
    Empty,
    /// parry refused the mesh.
    #[error("parry refused the mesh: {0}")]
    Rejected(String),
}

/// Vertices and triangles (indices into the vertices, counter-clockwise seen from outside).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions, m.
    pub vertices: Vec<Vec3>,
    /// Corner indices of each triangle.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// Reads `.obj` or `.stl` (ASCII or binary), by extension.
    pub fn read(path: &Path) -> Result<Self, MeshError> {
        let name = path.display().to_string();
        let io = |error: std::io::Error| MeshError::Io { path: name.clone(), message: error.to_string() };
        let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("obj") => Self::from_obj(&std::fs::read_to_string(path).map_err(io)?),
            Some("stl") => Self::from_stl(&std::fs::read(path).map_err(io)?),
            _ => Err(MeshError::UnknownFormat { path: name }),
        }
    }

    /// Parses Wavefront OBJ text (`v` and `f` lines; everything else is ignored).
    pub fn from_obj(text: &str) -> Result<Self, MeshError> {
        let mut mesh = Self::default();
        for (number, line) in text.lines().enumerate() {
            let fail = |message: String| MeshError::Parse { line: number + 1, message };
            let mut words = line.split_whitespace();
            match words.next() {
                Some("v") => {
                    let xyz: Vec<f64> =
                        words.take(3).map(str::parse).collect::<Result<_, _>>().map_err(|e| fail(format!("{e}")))?;
                    if xyz.len() != 3 {
                        return Err(fail("a vertex needs three coordinates".into()));
                    }
                    mesh.vertices.push(Vec3::new(xyz[0], xyz[1], xyz[2]));
                }
                Some("f") => {
                    let count = mesh.vertices.len() as i64;
                    let corners: Vec<u32> = words
                        .map(|word| {
                            let index: i64 = word
                                .split('/')
                                .next()
                                .unwrap_or("")
                                .parse()
                                .map_err(|e| fail(format!("`{word}`: {e}")))?;
                            let zero_based = if index < 0 { count + index } else { index - 1 };
                            if index == 0 || zero_based < 0 || zero_based >= count {
                                return Err(fail(format!("vertex {index} does not exist ({count} read so far)")));
                            }
                            Ok(zero_based as u32)
                        })
                        .collect::<Result<_, _>>()?;
                    if corners.len() < 3 {
                        return Err(fail("a face needs at least three corners".into()));
                    }
                    for k in 1..corners.len() - 1 {
                        mesh.triangles.push([corners[0], corners[k], corners[k + 1]]);
                    }
                }
                _ => {}
            }
        }
        mesh.checked()
    }

    /// Parses an STL file, binary or ASCII.
    pub fn from_stl(bytes: &[u8]) -> Result<Self, MeshError> {
        if bytes.len() >= 84 {
            let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
            if bytes.len() == 84 + 50 * count {
                return Self::from_binary_stl(&bytes[84..], count);
            }
        }
        let text = std::str::from_utf8(bytes)
            .map_err(|e| MeshError::Parse { line: 1, message: format!("neither binary STL nor text: {e}") })?;
        let mut corners = Vec::new();
        for (number, line) in text.lines().enumerate() {
            let mut words = line.split_whitespace();
            if words.next() == Some("vertex") {
                let xyz: Vec<f64> = words
                    .map(str::parse)
                    .collect::<Result<_, _>>()
                    .map_err(|e| MeshError::Parse { line: number + 1, message: format!("{e}") })?;
                if xyz.len() != 3 {
                    return Err(MeshError::Parse {
                        line: number + 1,
                        message: "a vertex needs three coordinates".into(),
                    });
                }
                corners.push(Vec3::new(xyz[0], xyz[1], xyz[2]));
            }
        }
        if corners.len() % 3 != 0 {
            return Err(MeshError::Parse {
                line: text.lines().count(),
                message: format!("{} corners do not make triangles", corners.len()),
            });
        }
        Self::welded(&corners)
    }

    fn from_binary_stl(records: &[u8], count: usize) -> Result<Self, MeshError> {
        let float =
            |at: usize| f32::from_le_bytes([records[at], records[at + 1], records[at + 2], records[at + 3]]) as f64;
        let mut corners = Vec::with_capacity(3 * count);
        for t in 0..count {
            // 12 bytes of normal, then three corners of three f32, then two attribute bytes.
            for c in 0..3 {
                let at = 50 * t + 12 + 12 * c;
                corners.push(Vec3::new(float(at), float(at + 4), float(at + 8)));
            }
        }
        Self::welded(&corners)
    }

    /// Triangles of consecutive corner triples, bit-identical corners merged.
    fn welded(corners: &[Vec3]) -> Result<Self, MeshError> {
        let mut mesh = Self::default();
        let mut index: HashMap<[u64; 3], u32> = HashMap::new();
        let mut corner_index = |p: &Vec3, vertices: &mut Vec<Vec3>| {
            *index.entry([p.x.to_bits(), p.y.to_bits(), p.z.to_bits()]).or_insert_with(|| {
                vertices.push(*p);
                vertices.len() as u32 - 1
            })
        };
        for triangle in corners.chunks_exact(3) {
            let t = [0, 1, 2].map(|k| corner_index(&triangle[k], &mut mesh.vertices));
            mesh.triangles.push(t);
        }
        mesh.checked()
    }

    fn checked(self) -> Result<Self, MeshError> {
        if self.triangles.is_empty() { Err(MeshError::Empty) } else { Ok(self) }
    }

    /// Whether every edge is shared by exactly two triangles, traversed in opposite directions: a closed,
    /// consistently oriented surface (what a container made of one mesh must be).
    pub fn is_closed(&self) -> bool {
        // Per undirected edge: how many triangles use it, and the balance of its two directions.
        let mut edges: HashMap<(u32, u32), (u32, i32)> = HashMap::new();
        for t in &self.triangles {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                let edge = edges.entry((a.min(b), a.max(b))).or_default();
                edge.0 += 1;
                edge.1 += if a < b { 1 } else { -1 };
            }
        }
        edges.values().all(|&(uses, balance)| uses == 2 && balance == 0)
    }

    /// The mesh as OBJ text (shortest round-trip decimal for every coordinate).
    pub fn to_obj(&self) -> String {
        let mut text = String::new();
        for v in &self.vertices {
            text += &format!("v {:?} {:?} {:?}\n", v.x, v.y, v.z);
        }
        for t in &self.triangles {
            text += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
        }
        text
    }

    /// The mesh as ASCII STL (normals from the corners' order).
    pub fn to_ascii_stl(&self, name: &str) -> String {
        let mut text = format!("solid {name}\n");
        for t in &self.triangles {
            let [a, b, c] = t.map(|k| self.vertices[k as usize]);
            let normal = (b - a).cross(&(c - a)).try_normalize(0.0).unwrap_or_else(Vec3::zeros);
            text += &format!("  facet normal {:?} {:?} {:?}\n    outer loop\n", normal.x, normal.y, normal.z);
            for p in [a, b, c] {
                text += &format!("      vertex {:?} {:?} {:?}\n", p.x, p.y, p.z);
            }
            text += "    endloop\n  endfacet\n";
        }
        text + &format!("endsolid {name}\n")
    }

    /// The mesh as binary STL (coordinates rounded to `f32`, as the format stores them).
    pub fn to_binary_stl(&self) -> Vec<u8> {
        let mut bytes = vec![0_u8; 80];
        bytes.extend_from_slice(&(self.triangles.len() as u32).to_le_bytes());
        for t in &self.triangles {
            let [a, b, c] = t.map(|k| self.vertices[k as usize]);
            let normal = (b - a).cross(&(c - a)).try_normalize(0.0).unwrap_or_else(Vec3::zeros);
            for p in [normal, a, b, c] {
                for x in [p.x, p.y, p.z] {
                    bytes.extend_from_slice(&(x as f32).to_le_bytes());
                }
            }
            bytes.extend_from_slice(&[0, 0]);
        }
        bytes
    }
}
