//! Wavefront OBJ: `v x y z` and `f i j k …` (`i/t/n` forms and negative indices allowed);
//! other statements are ignored.

use std::path::Path;

use ballast_core::DataError;

use super::ply::push_polygon;
use crate::mesh::RawMesh;

/// Parse an OBJ file.
pub fn parse_obj(bytes: &[u8], path: &Path) -> Result<RawMesh, DataError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|e| DataError::in_file(path, format!("OBJ is not UTF-8 text: {e}")))?;
    let mut mesh = RawMesh::default();
    let mut polygons: Vec<(usize, Vec<i64>)> = Vec::new();
    for (ln, line) in text.lines().enumerate() {
        let ln = ln + 1;
        let mut tok = line.split_whitespace();
        match tok.next() {
            Some("v") => {
                let mut p = [0.0; 3];
                for (c, v) in p.iter_mut().enumerate() {
                    let t = tok.next().ok_or_else(|| {
                        DataError::at(path, ln, format!("v: missing coordinate {}", c + 1))
                    })?;
                    *v = t.parse().map_err(|_| {
                        DataError::at(path, ln, format!("v: '{t}' is not a number"))
                    })?;
                }
                mesh.vertices.push(p);
            }
            Some("f") => {
                let n_now = mesh.vertices.len() as i64;
                let mut idx = Vec::new();
                for t in tok {
                    let first = t.split('/').next().unwrap_or("");
                    let i: i64 = first.parse().map_err(|_| {
                        DataError::at(path, ln, format!("f: '{t}' is not a vertex index"))
                    })?;
                    // 1-based; negative counts back from the latest vertex
                    let i0 = match i {
                        0 => {
                            return Err(DataError::at(
                                path,
                                ln,
                                "f: vertex index 0 (OBJ is 1-based)",
                            ))
                        }
                        i if i > 0 => i - 1,
                        i => n_now + i,
                    };
                    idx.push(i0);
                }
                polygons.push((ln, idx));
            }
            _ => {}
        }
    }
    let n = mesh.vertices.len();
    for (ln, idx) in polygons {
        push_polygon(&mut mesh, &idx, n).map_err(|m| DataError::at(path, ln, format!("f: {m}")))?;
    }
    Ok(mesh)
}
