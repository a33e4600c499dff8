//! Solid voxel fill by rays along z through every column of voxel centres.
//!
//! Each ray collects its crossings with the faces, signed by the face normal (entering −z-facing
//! faces +1, leaving −1); a voxel centre is inside where the running winding number is positive.
//! The winding number, unlike parity, is not fooled by a crossing counted twice on a shared
//! edge; columns are nudged by a tiny irrational offset so rays almost never graze an edge.

use ballast_core::Vec3;

use crate::mesh::Mesh;

/// A regular grid of voxels over the mesh bounds with an inside flag per voxel.
#[derive(Debug, Clone)]
pub struct VoxelGrid {
    /// Centre of voxel (0, 0, 0), m.
    pub origin_m: Vec3,
    /// Voxel edge, m.
    pub voxel_size_m: f64,
    /// Voxels along x, y, z.
    pub dims: [usize; 3],
    /// Inside flag, index `(ix·ny + iy)·nz + iz`.
    pub inside: Vec<bool>,
}

impl VoxelGrid {
    /// Flat index of voxel (ix, iy, iz).
    pub fn index(&self, ix: usize, iy: usize, iz: usize) -> usize {
        (ix * self.dims[1] + iy) * self.dims[2] + iz
    }
    /// Centre of voxel (ix, iy, iz), m.
    pub fn center_m(&self, ix: usize, iy: usize, iz: usize) -> Vec3 {
        self.origin_m + Vec3::new(ix as f64, iy as f64, iz as f64) * self.voxel_size_m
    }
    /// (ix, iy, iz) of a flat index.
    pub fn cell(&self, i: usize) -> [usize; 3] {
        let nz = self.dims[2];
        let ny = self.dims[1];
        [i / (ny * nz), (i / nz) % ny, i % nz]
    }
    /// Number of inside voxels.
    pub fn inside_count(&self) -> usize {
        self.inside.iter().filter(|&&b| b).count()
    }
}

/// Voxelise the solid bounded by `mesh` with voxels of edge `voxel_size_m`.
pub fn voxelize(mesh: &Mesh, voxel_size_m: f64) -> VoxelGrid {
    let h = voxel_size_m;
    let (lo, hi) = mesh.bounds();
    let ext = hi - lo;
    let dims = [0, 1, 2].map(|k| ((ext[k] / h).ceil() as usize).max(1));
    // centre the grid on the bounds
    let origin = Vec3::from_fn(|k, _| lo[k] + 0.5 * (ext[k] - dims[k] as f64 * h) + 0.5 * h);
    let (nx, ny, nz) = (dims[0], dims[1], dims[2]);
    let nudge = (h * 1.234_567e-7, h * 7.654_321e-8);
    let mut hits: Vec<Vec<(f64, i32)>> = vec![Vec::new(); nx * ny];
    for f in 0..mesh.faces.len() {
        let [a, b, c] = mesh.triangle(f);
        let d = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
        if d == 0.0 {
            continue; // vertical face: a z-ray never crosses it
        }
        let sign = if d > 0.0 { -1 } else { 1 }; // d > 0 ⇔ normal has +z ⇔ ray leaves
        let x0 = ((a.x.min(b.x).min(c.x) - origin.x) / h).ceil().max(0.0) as usize;
        let x1 = ((a.x.max(b.x).max(c.x) - origin.x) / h).floor();
        let y0 = ((a.y.min(b.y).min(c.y) - origin.y) / h).ceil().max(0.0) as usize;
        let y1 = ((a.y.max(b.y).max(c.y) - origin.y) / h).floor();
        if x1 < 0.0 || y1 < 0.0 {
            continue;
        }
        let (x1, y1) = ((x1 as usize).min(nx - 1), (y1 as usize).min(ny - 1));
        for ix in x0..=x1 {
            let px = origin.x + ix as f64 * h + nudge.0;
            for iy in y0..=y1 {
                let py = origin.y + iy as f64 * h + nudge.1;
                // barycentric coordinates of (px, py) in the projected triangle
                let w1 = ((px - a.x) * (c.y - a.y) - (c.x - a.x) * (py - a.y)) / d;
                let w2 = ((b.x - a.x) * (py - a.y) - (px - a.x) * (b.y - a.y)) / d;
                let w0 = 1.0 - w1 - w2;
                if w0 >= 0.0 && w1 >= 0.0 && w2 >= 0.0 {
                    let z = w0 * a.z + w1 * b.z + w2 * c.z;
                    hits[ix * ny + iy].push((z, sign));
                }
            }
        }
    }
    let mut inside = vec![false; nx * ny * nz];
    for (col, h_col) in hits.iter_mut().enumerate() {
        if h_col.is_empty() {
            continue;
        }
        h_col.sort_by(|p, q| p.0.total_cmp(&q.0));
        let mut winding = 0;
        for k in 0..h_col.len() {
            winding += h_col[k].1;
            if winding > 0 && k + 1 < h_col.len() {
                let (z_in, z_out) = (h_col[k].0, h_col[k + 1].0);
                let i0 = ((z_in - origin.z) / h).ceil().max(0.0) as usize;
                let i1 = ((z_out - origin.z) / h).floor();
                if i1 < 0.0 {
                    continue;
                }
                for iz in i0..=(i1 as usize).min(nz - 1) {
                    let zc = origin.z + iz as f64 * h;
                    if zc >= z_in && zc <= z_out {
                        inside[col * nz + iz] = true;
                    }
                }
            }
        }
    }
    VoxelGrid {
        origin_m: origin,
        voxel_size_m: h,
        dims,
        inside,
    }
}
