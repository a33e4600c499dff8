//! Analytic test solids as checked meshes, and file helpers.
#![allow(dead_code)]

use std::path::PathBuf;

use ballast_core::Vec3;
use ballast_geometry::{check_mesh, Mesh, Orientation, RawMesh, Units};

/// Box [0,a]×[0,b]×[0,c] shifted by `o`, 12 outward triangles.
pub fn box_raw(a: f64, b: f64, c: f64, o: [f64; 3]) -> RawMesh {
    let mut vertices = Vec::new();
    for k in 0..8 {
        let (x, y, z) = (
            (k & 1) as f64 * a,
            ((k >> 1) & 1) as f64 * b,
            ((k >> 2) & 1) as f64 * c,
        );
        vertices.push([x + o[0], y + o[1], z + o[2]]);
    }
    // quads counter-clockwise seen from outside
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let mut faces = Vec::new();
    for q in quads {
        faces.push([q[0], q[1], q[2]]);
        faces.push([q[0], q[2], q[3]]);
    }
    RawMesh { vertices, faces }
}

pub fn checked(raw: &RawMesh) -> Mesh {
    check_mesh(raw, Units::Metre, Orientation::Refuse)
        .expect("valid test mesh")
        .0
}

/// Tetrahedron (0, e1, e2, e3) scaled by `s`.
pub fn tetra_raw(s: f64) -> RawMesh {
    RawMesh {
        vertices: vec![[0.0; 3], [s, 0.0, 0.0], [0.0, s, 0.0], [0.0, 0.0, s]],
        faces: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
    }
}

/// Icosphere of radius 1 after `level` 4-fold subdivisions, vertices pushed onto the sphere.
pub fn icosphere(level: usize) -> Mesh {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let v = [
        [-1.0, t, 0.0],
        [1.0, t, 0.0],
        [-1.0, -t, 0.0],
        [1.0, -t, 0.0],
        [0.0, -1.0, t],
        [0.0, 1.0, t],
        [0.0, -1.0, -t],
        [0.0, 1.0, -t],
        [t, 0.0, -1.0],
        [t, 0.0, 1.0],
        [-t, 0.0, -1.0],
        [-t, 0.0, 1.0],
    ];
    let f = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let mut m = Mesh {
        vertices_m: v
            .iter()
            .map(|p| Vec3::new(p[0], p[1], p[2]).normalize())
            .collect(),
        faces: f.to_vec(),
    };
    for _ in 0..level {
        m = m.subdivided();
        m = m.map_vertices(|p| p.normalize());
    }
    m
}

/// Largest circumradius of the faces of a mesh (the sag bound of an inscribed polyhedron).
pub fn max_circumradius(m: &Mesh) -> f64 {
    (0..m.faces.len())
        .map(|f| {
            let [a, b, c] = m.triangle(f);
            let (x, y, z) = ((b - c).norm(), (c - a).norm(), (a - b).norm());
            let area2 = (b - a).cross(&(c - a)).norm();
            x * y * z / (2.0 * area2)
        })
        .fold(0.0, f64::max)
}

pub fn to_raw(m: &Mesh) -> RawMesh {
    RawMesh {
        vertices: m.vertices_m.iter().map(|v| [v.x, v.y, v.z]).collect(),
        faces: m.faces.clone(),
    }
}

/// A fresh path in the temp dir for one test file.
pub fn temp_path(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ballast-geometry-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}
