//! STL, ascii and binary. Binary is recognised by its exact size (84 + 50·n bytes), since
//! binary files may also begin with "solid". Identical corner coordinates are merged into one
//! vertex so the mesh is indexed and its edges can be checked.

use std::collections::HashMap;
use std::path::Path;

use ballast_core::DataError;

use crate::mesh::RawMesh;

/// Parse an STL file.
pub fn parse_stl(bytes: &[u8], path: &Path) -> Result<RawMesh, DataError> {
    let binary_count = (bytes.len() >= 84)
        .then(|| u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize);
    if let Some(n) = binary_count {
        if bytes.len() as u64 == 84 + 50 * n as u64 {
            return Ok(parse_binary(bytes, n));
        }
    }
    let looks_ascii =
        bytes.trim_ascii_start().starts_with(b"solid") && std::str::from_utf8(bytes).is_ok();
    if looks_ascii {
        return parse_ascii(std::str::from_utf8(bytes).unwrap_or_default(), path);
    }
    match binary_count {
        Some(n) => Err(DataError::in_file(
            path,
            format!(
                "truncated or padded binary STL: header declares {n} triangles ({} bytes) but the file has {} bytes",
                84 + 50 * n as u64,
                bytes.len()
            ),
        )),
        None => Err(DataError::in_file(
            path,
            format!("truncated binary STL: {} bytes, shorter than the 84-byte header", bytes.len()),
        )),
    }
}

#[derive(Default)]
struct Welder {
    mesh: RawMesh,
    index: HashMap<[u64; 3], u32>,
}

impl Welder {
    fn vertex(&mut self, p: [f64; 3]) -> u32 {
        // -0.0 and 0.0 are the same point
        let key = p.map(|c| (c + 0.0).to_bits());
        let next = self.mesh.vertices.len() as u32;
        *self.index.entry(key).or_insert_with(|| {
            self.mesh.vertices.push(p);
            next
        })
    }
    fn triangle(&mut self, t: [[f64; 3]; 3]) {
        let f = t.map(|p| self.vertex(p));
        self.mesh.faces.push(f);
    }
}

fn parse_binary(bytes: &[u8], n: usize) -> RawMesh {
    let mut w = Welder::default();
    for k in 0..n {
        let rec = &bytes[84 + 50 * k..84 + 50 * (k + 1)];
        let f = |o: usize| f32::from_le_bytes([rec[o], rec[o + 1], rec[o + 2], rec[o + 3]]) as f64;
        // 12 bytes of normal first (ignored: orientation comes from the winding)
        let t = [0, 1, 2].map(|c| [f(12 + 12 * c), f(16 + 12 * c), f(20 + 12 * c)]);
        w.triangle(t);
    }
    w.mesh
}

fn parse_ascii(text: &str, path: &Path) -> Result<RawMesh, DataError> {
    let mut w = Welder::default();
    let mut corners: Vec<[f64; 3]> = Vec::with_capacity(3);
    let mut in_facet = false;
    let mut facet_line = 0;
    for (ln, line) in text.lines().enumerate() {
        let ln = ln + 1;
        let mut tok = line.split_whitespace();
        match tok.next() {
            Some("facet") => {
                if in_facet {
                    return Err(DataError::at(path, ln, "'facet' before 'endfacet'"));
                }
                in_facet = true;
                facet_line = ln;
                corners.clear();
            }
            Some("vertex") => {
                if !in_facet {
                    return Err(DataError::at(path, ln, "'vertex' outside a facet"));
                }
                let mut p = [0.0; 3];
                for (c, v) in p.iter_mut().enumerate() {
                    let t = tok.next().ok_or_else(|| {
                        DataError::at(path, ln, format!("vertex: missing coordinate {}", c + 1))
                    })?;
                    *v = t.parse().map_err(|_| {
                        DataError::at(path, ln, format!("vertex: '{t}' is not a number"))
                    })?;
                }
                corners.push(p);
            }
            Some("endfacet") => {
                if corners.len() != 3 {
                    return Err(DataError::at(
                        path,
                        facet_line,
                        format!("facet with {} vertices (STL facets have 3)", corners.len()),
                    ));
                }
                w.triangle([corners[0], corners[1], corners[2]]);
                in_facet = false;
            }
            _ => {}
        }
    }
    if in_facet {
        return Err(DataError::at(
            path,
            facet_line,
            "file ends inside a facet (truncated)",
        ));
    }
    Ok(w.mesh)
}
