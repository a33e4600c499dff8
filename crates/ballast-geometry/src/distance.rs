//! Distance from interior points to the mesh surface (parry3d's BVH point projection).

use ballast_core::{DataError, Vec3};
use parry3d_f64::math::Vector as PVec;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::TriMesh;

use crate::mesh::Mesh;

/// The mesh surface, ready for distance queries.
pub struct SurfaceDistance {
    surface: TriMesh,
}

impl SurfaceDistance {
    /// Build the bounding-volume hierarchy of `mesh`.
    pub fn new(mesh: &Mesh) -> Result<Self, DataError> {
        let v = mesh
            .vertices_m
            .iter()
            .map(|p| PVec::new(p.x, p.y, p.z))
            .collect();
        let surface = TriMesh::new(v, mesh.faces.clone())
            .map_err(|e| DataError::new(format!("cannot index the surface: {e:?}")))?;
        Ok(Self { surface })
    }

    /// Unsigned distance from `p` to the nearest point of the surface, m.
    pub fn distance_m(&self, p: &Vec3) -> f64 {
        let q = PVec::new(p.x, p.y, p.z);
        let proj = self.surface.project_local_point(q, false);
        (proj.point - q).length()
    }
}
