//! PLY out: ascii (diffable fixtures) or binary little endian (large meshes).

use std::io::Write;
use std::path::Path;

use ballast_core::DataError;

use crate::mesh::{Mesh, Units};

/// Write `mesh` as PLY with coordinates in `units`.
pub fn write_ply(mesh: &Mesh, path: &Path, units: Units, binary: bool) -> Result<(), DataError> {
    let s = 1.0 / units.metres_per_unit();
    let mut out = Vec::new();
    let enc = if binary {
        "binary_little_endian"
    } else {
        "ascii"
    };
    let header = format!(
        "ply\nformat {enc} 1.0\ncomment units {}\nelement vertex {}\nproperty double x\nproperty double y\nproperty double z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        units.name(),
        mesh.vertices_m.len(),
        mesh.faces.len()
    );
    out.extend_from_slice(header.as_bytes());
    for v in &mesh.vertices_m {
        if binary {
            for c in v.iter() {
                out.extend_from_slice(&(c * s).to_le_bytes());
            }
        } else {
            writeln!(out, "{:.9} {:.9} {:.9}", v.x * s, v.y * s, v.z * s).ok();
        }
    }
    for f in &mesh.faces {
        if binary {
            out.push(3);
            for &i in f {
                out.extend_from_slice(&(i as i32).to_le_bytes());
            }
        } else {
            writeln!(out, "3 {} {} {}", f[0], f[1], f[2]).ok();
        }
    }
    std::fs::write(path, out)
        .map_err(|e| DataError::in_file(path, format!("cannot write PLY: {e}")))
}
