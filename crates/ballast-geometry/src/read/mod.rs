//! Mesh files in: PLY (ascii, binary little/big endian), STL (ascii, binary), OBJ.
//!
//! Readers only parse; [`load_mesh`] then scales to metres and runs [`crate::check`].

mod obj;
mod ply;
mod stl;

use std::path::Path;

use ballast_core::DataError;

use crate::check::{check_mesh, MeshReport, Orientation};
use crate::mesh::{Mesh, RawMesh, Units};

pub use obj::parse_obj;
pub use ply::parse_ply;
pub use stl::parse_stl;

/// Mesh file formats, chosen by extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// Stanford PLY.
    Ply,
    /// STL, ascii or binary.
    Stl,
    /// Wavefront OBJ.
    Obj,
}

impl MeshFormat {
    /// The format of `path` from its extension.
    pub fn from_path(path: &Path) -> Result<Self, DataError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        match ext.as_deref() {
            Some("ply") => Ok(MeshFormat::Ply),
            Some("stl") => Ok(MeshFormat::Stl),
            Some("obj") => Ok(MeshFormat::Obj),
            _ => Err(DataError::in_file(
                path,
                "unknown mesh format: expected extension .ply, .stl or .obj",
            )),
        }
    }
}

/// Parse mesh bytes of a known format; `path` only names the source in errors.
pub fn parse_mesh(bytes: &[u8], format: MeshFormat, path: &Path) -> Result<RawMesh, DataError> {
    if bytes.is_empty() {
        return Err(DataError::in_file(path, "empty file"));
    }
    match format {
        MeshFormat::Ply => parse_ply(bytes, path),
        MeshFormat::Stl => parse_stl(bytes, path),
        MeshFormat::Obj => parse_obj(bytes, path),
    }
}

/// Read a mesh file without checking it.
pub fn read_raw_mesh(path: &Path) -> Result<RawMesh, DataError> {
    let format = MeshFormat::from_path(path)?;
    let bytes = std::fs::read(path)
        .map_err(|e| DataError::in_file(path, format!("cannot read mesh: {e}")))?;
    parse_mesh(&bytes, format, path)
}

/// Read, scale to metres and check a mesh file (closed, oriented, no degenerate faces, no NaN).
pub fn load_mesh(
    path: &Path,
    units: Units,
    orientation: Orientation,
) -> Result<(Mesh, MeshReport), DataError> {
    let raw = read_raw_mesh(path)?;
    check_mesh(&raw, units, orientation).map_err(|e| e.with_file(path))
}
