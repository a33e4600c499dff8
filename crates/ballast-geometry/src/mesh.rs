//! The checked triangle mesh every other module works on, and the units of mesh files.

use std::fmt;
use std::str::FromStr;

use ballast_core::Vec3;

/// Length unit of a mesh file. Templates are always SI; scans usually come in millimetres.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Units {
    /// Millimetres.
    Millimetre,
    /// Metres.
    Metre,
}

impl Units {
    /// Metres per file unit.
    pub fn metres_per_unit(self) -> f64 {
        match self {
            Units::Millimetre => 1e-3,
            Units::Metre => 1.0,
        }
    }
    /// The short name written into templates ("mm" or "m").
    pub fn name(self) -> &'static str {
        match self {
            Units::Millimetre => "mm",
            Units::Metre => "m",
        }
    }
}

impl fmt::Display for Units {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Units {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "mm" => Ok(Units::Millimetre),
            "m" => Ok(Units::Metre),
            other => Err(format!("unknown units '{other}': expected mm or m")),
        }
    }
}

/// Vertices and triangles as read from a file, not yet checked.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RawMesh {
    /// Vertex coordinates in file units.
    pub vertices: Vec<[f64; 3]>,
    /// Triangles (polygons are fan-triangulated on reading).
    pub faces: Vec<[u32; 3]>,
}

/// A closed, consistently outward-oriented triangle mesh in metres (see [`crate::check`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Vertex positions, m.
    pub vertices_m: Vec<Vec3>,
    /// Triangles, counter-clockwise seen from outside.
    pub faces: Vec<[u32; 3]>,
}

impl Mesh {
    /// The three corners of face `f`.
    pub fn triangle(&self, f: usize) -> [Vec3; 3] {
        let [a, b, c] = self.faces[f];
        [
            self.vertices_m[a as usize],
            self.vertices_m[b as usize],
            self.vertices_m[c as usize],
        ]
    }

    /// Axis-aligned bounds (lo, hi), m.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        let mut lo = Vec3::repeat(f64::INFINITY);
        let mut hi = Vec3::repeat(f64::NEG_INFINITY);
        for v in &self.vertices_m {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        (lo, hi)
    }

    /// The same mesh moved by `f` (applied to every vertex). A rigid motion keeps it valid.
    pub fn map_vertices(&self, f: impl Fn(&Vec3) -> Vec3) -> Mesh {
        Mesh {
            vertices_m: self.vertices_m.iter().map(f).collect(),
            faces: self.faces.clone(),
        }
    }

    /// Split every triangle into four (edge midpoints shared), keeping the surface and closedness.
    pub fn subdivided(&self) -> Mesh {
        let mut vertices = self.vertices_m.clone();
        let mut mid = std::collections::HashMap::new();
        let mut midpoint = |a: u32, b: u32, vertices: &mut Vec<Vec3>| -> u32 {
            let key = (a.min(b), a.max(b));
            *mid.entry(key).or_insert_with(|| {
                vertices.push((vertices[a as usize] + vertices[b as usize]) * 0.5);
                (vertices.len() - 1) as u32
            })
        };
        let mut faces = Vec::with_capacity(self.faces.len() * 4);
        for &[a, b, c] in &self.faces {
            let ab = midpoint(a, b, &mut vertices);
            let bc = midpoint(b, c, &mut vertices);
            let ca = midpoint(c, a, &mut vertices);
            faces.extend_from_slice(&[[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
        }
        Mesh {
            vertices_m: vertices,
            faces,
        }
    }
}
