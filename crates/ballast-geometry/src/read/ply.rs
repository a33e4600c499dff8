//! PLY via ply-rs-bw: any scalar type for x/y/z, `vertex_indices` (or `vertex_index`) lists.

use std::path::Path;

use ballast_core::DataError;
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::{DefaultElement, Property};

use crate::mesh::RawMesh;

fn scalar(p: &Property) -> Option<f64> {
    Some(match *p {
        Property::Char(v) => v as f64,
        Property::UChar(v) => v as f64,
        Property::Short(v) => v as f64,
        Property::UShort(v) => v as f64,
        Property::Int(v) => v as f64,
        Property::UInt(v) => v as f64,
        Property::Float(v) => v as f64,
        Property::Double(v) => v,
        _ => return None,
    })
}

fn index_list(p: &Property) -> Option<Vec<i64>> {
    Some(match p {
        Property::ListChar(v) => v.iter().map(|&i| i as i64).collect(),
        Property::ListUChar(v) => v.iter().map(|&i| i as i64).collect(),
        Property::ListShort(v) => v.iter().map(|&i| i as i64).collect(),
        Property::ListUShort(v) => v.iter().map(|&i| i as i64).collect(),
        Property::ListInt(v) => v.iter().map(|&i| i as i64).collect(),
        Property::ListUInt(v) => v.iter().map(|&i| i as i64).collect(),
        _ => return None,
    })
}

/// Parse a PLY file (ascii, binary_little_endian or binary_big_endian).
pub fn parse_ply(bytes: &[u8], path: &Path) -> Result<RawMesh, DataError> {
    let parser = Parser::<DefaultElement>::new();
    let mut src = bytes;
    let ply = parser.read_ply(&mut src).map_err(|e| match e.line() {
        Some(l) => DataError::at(path, l, format!("invalid PLY: {e}")),
        None => DataError::in_file(
            path,
            format!("invalid PLY (truncated, or element counts do not match the data): {e}"),
        ),
    })?;
    let declared = |name: &str| ply.header.elements.get(name).map(|e| e.count).unwrap_or(0);
    let verts = ply.payload.get("vertex").map(Vec::as_slice).unwrap_or(&[]);
    let faces = ply.payload.get("face").map(Vec::as_slice).unwrap_or(&[]);
    for (name, got) in [("vertex", verts.len()), ("face", faces.len())] {
        if declared(name) != got {
            return Err(DataError::in_file(
                path,
                format!(
                    "PLY header declares {} {name} elements but the file holds {got}",
                    declared(name)
                ),
            ));
        }
    }
    let mut mesh = RawMesh::default();
    for (k, v) in verts.iter().enumerate() {
        let mut xyz = [0.0; 3];
        for (c, axis) in ["x", "y", "z"].iter().enumerate() {
            xyz[c] = v.get(*axis).and_then(scalar).ok_or_else(|| {
                DataError::in_file(
                    path,
                    format!("vertex {k}: missing scalar property '{axis}'"),
                )
            })?;
        }
        mesh.vertices.push(xyz);
    }
    for (k, f) in faces.iter().enumerate() {
        let list = f
            .get("vertex_indices")
            .or_else(|| f.get("vertex_index"))
            .and_then(index_list)
            .ok_or_else(|| {
                DataError::in_file(
                    path,
                    format!("face {k}: missing integer list property 'vertex_indices'"),
                )
            })?;
        let n = mesh.vertices.len();
        push_polygon(&mut mesh, &list, n)
            .map_err(|m| DataError::in_file(path, format!("face {k}: {m}")))?;
    }
    Ok(mesh)
}

/// Fan-triangulate a polygon of 0-based indices into `mesh`, checking the indices.
pub(crate) fn push_polygon(
    mesh: &mut RawMesh,
    idx: &[i64],
    n_vertices: usize,
) -> Result<(), String> {
    if idx.len() < 3 {
        return Err(format!(
            "polygon with {} vertices (need at least 3)",
            idx.len()
        ));
    }
    for &i in idx {
        if i < 0 || i as usize >= n_vertices {
            return Err(format!(
                "vertex index {i} out of range (the mesh has {n_vertices} vertices)"
            ));
        }
    }
    for k in 1..idx.len() - 1 {
        mesh.faces
            .push([idx[0] as u32, idx[k] as u32, idx[k + 1] as u32]);
    }
    Ok(())
}
