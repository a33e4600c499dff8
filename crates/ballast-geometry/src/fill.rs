//! Greedy sphere filling of a voxelised solid.
//!
//! Candidates are interior voxel centres, each with the largest sphere centred there that stays
//! inside the surface (radius = exact distance to the surface, plus an optional allowance of at
//! most one voxel). Each step adds the candidate sphere that covers the most interior voxels not
//! yet covered. Coverage is submodular, so stale gains are upper bounds and the "lazy greedy"
//! (Minoux 1978) picks exactly the greedy choice while re-scoring only a few candidates a step.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use ballast_core::{DataError, Vec3};

use crate::distance::SurfaceDistance;
use crate::mesh::Mesh;
use crate::voxel::{voxelize, VoxelGrid};

/// How to fill.
#[derive(Debug, Clone, PartialEq)]
pub struct FillOptions {
    /// Voxel edge, m.
    pub voxel_size_m: f64,
    /// Stop after this many spheres.
    pub max_spheres: usize,
    /// Stop as soon as this fraction of the interior voxels is covered.
    pub target_coverage: Option<f64>,
    /// How far (in voxels, 0–1) a sphere may reach beyond the surface.
    pub protrusion_voxels: f64,
    /// Smallest sphere radius, in voxels.
    pub min_radius_voxels: f64,
}

impl FillOptions {
    /// Defaults for a particle whose longest dimension is `long_m`: 64 voxels along it.
    pub fn for_size(long_m: f64, max_spheres: usize) -> Self {
        Self {
            voxel_size_m: long_m / 64.0,
            max_spheres,
            target_coverage: None,
            protrusion_voxels: 0.5,
            min_radius_voxels: 1.0,
        }
    }
}

/// One placed sphere, mesh frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedSphere {
    /// Centre, m.
    pub center_m: Vec3,
    /// Radius, m.
    pub radius_m: f64,
    /// Exact distance from the centre to the surface, m (radius − depth = protrusion bound).
    pub depth_m: f64,
}

/// Result of a fill.
#[derive(Debug, Clone)]
pub struct Fill {
    /// Spheres in the order they were placed.
    pub spheres: Vec<PlacedSphere>,
    /// Covered fraction of the interior voxels after each sphere.
    pub coverage_history: Vec<f64>,
    /// The voxel grid.
    pub grid: VoxelGrid,
}

impl Fill {
    /// Covered fraction of the interior voxels (interior volume covered / volume).
    pub fn coverage(&self) -> f64 {
        self.coverage_history.last().copied().unwrap_or(0.0)
    }
    /// Largest distance a sphere can reach beyond the surface, m: a sphere of radius r whose
    /// centre lies at depth d has its ball of radius d inside, so no point of it is farther than
    /// r − d from the solid.
    pub fn max_protrusion_m(&self) -> f64 {
        self.spheres
            .iter()
            .map(|s| (s.radius_m - s.depth_m).max(0.0))
            .fold(0.0, f64::max)
    }
}

const OUTSIDE: u8 = 0;
const OPEN: u8 = 1;
const COVERED: u8 = 2;

struct Candidate {
    cell: [usize; 3],
    radius_m: f64,
    depth_m: f64,
}

/// Ball of `radius_m` at voxel `c`: visit every voxel index whose centre lies inside.
fn for_ball(grid: &VoxelGrid, c: [usize; 3], radius_m: f64, mut f: impl FnMut(usize)) {
    let h = grid.voxel_size_m;
    let r = radius_m / h;
    let ri = r.floor() as isize;
    let [nx, ny, nz] = grid.dims.map(|n| n as isize);
    let [cx, cy, cz] = c.map(|v| v as isize);
    for dx in -ri..=ri {
        let x = cx + dx;
        if x < 0 || x >= nx {
            continue;
        }
        let rx2 = r * r - (dx * dx) as f64;
        let ry = rx2.sqrt().floor() as isize;
        for dy in -ry..=ry {
            let y = cy + dy;
            if y < 0 || y >= ny {
                continue;
            }
            let rz = (rx2 - (dy * dy) as f64).max(0.0).sqrt().floor() as isize;
            let (z0, z1) = ((cz - rz).max(0), (cz + rz).min(nz - 1));
            let base = ((x * ny + y) * nz) as usize;
            for z in z0..=z1 {
                f(base + z as usize);
            }
        }
    }
}

/// Fill the solid bounded by `mesh` with spheres.
pub fn fill_spheres(mesh: &Mesh, opts: &FillOptions) -> Result<Fill, DataError> {
    let h = opts.voxel_size_m;
    if !(h.is_finite() && h > 0.0) {
        return Err(DataError::new(format!(
            "voxel size must be > 0 (got {h} m)"
        )));
    }
    if !(0.0..=1.0).contains(&opts.protrusion_voxels) {
        return Err(DataError::new(format!(
            "protrusion allowance must be 0–1 voxel (got {})",
            opts.protrusion_voxels
        )));
    }
    let grid = voxelize(mesh, h);
    let total = grid.inside_count();
    if total == 0 {
        return Err(DataError::new(format!(
            "no voxel centre inside the mesh at voxel size {h} m: choose a smaller voxel"
        )));
    }
    let mut state: Vec<u8> = grid
        .inside
        .iter()
        .map(|&b| if b { OPEN } else { OUTSIDE })
        .collect();
    // large grids: candidates every other voxel, enough to place a sphere within a voxel
    let stride = if total > 40_000 { 2 } else { 1 };
    let surface = SurfaceDistance::new(mesh)?;
    let mut cands = Vec::new();
    for (i, &inside) in grid.inside.iter().enumerate() {
        let cell = grid.cell(i);
        if !inside || cell.iter().any(|&c| c % stride != 0) {
            continue;
        }
        let depth = surface.distance_m(&grid.center_m(cell[0], cell[1], cell[2]));
        if depth >= opts.min_radius_voxels * h {
            cands.push(Candidate {
                cell,
                radius_m: depth + opts.protrusion_voxels * h,
                depth_m: depth,
            });
        }
    }
    // voxel cubes centred in a ball of radius r lie in the ball of radius r + h√3/2
    let bound = |r: f64| (4.0 / 3.0 * std::f64::consts::PI * (r / h + 0.866).powi(3)).ceil() as u64;
    let mut heap: BinaryHeap<(u64, Reverse<usize>)> = cands
        .iter()
        .enumerate()
        .map(|(k, c)| (bound(c.radius_m), Reverse(k)))
        .collect();
    let mut covered = 0usize;
    let mut fill = Fill {
        spheres: Vec::new(),
        coverage_history: Vec::new(),
        grid,
    };
    while fill.spheres.len() < opts.max_spheres {
        if opts.target_coverage.is_some_and(|t| fill.coverage() >= t) {
            break;
        }
        // lazy greedy: re-score the top until it stays on top
        let chosen = loop {
            let Some((_, Reverse(k))) = heap.pop() else {
                break None;
            };
            let c = &cands[k];
            let mut gain = 0u64;
            for_ball(&fill.grid, c.cell, c.radius_m, |i| {
                gain += (state[i] == OPEN) as u64
            });
            if gain == 0 {
                continue;
            }
            match heap.peek() {
                Some(&(next, _)) if next > gain => heap.push((gain, Reverse(k))),
                _ => break Some(k),
            }
        };
        let Some(k) = chosen else { break };
        let c = &cands[k];
        for_ball(&fill.grid, c.cell, c.radius_m, |i| {
            if state[i] == OPEN {
                state[i] = COVERED;
                covered += 1;
            }
        });
        fill.spheres.push(PlacedSphere {
            center_m: fill.grid.center_m(c.cell[0], c.cell[1], c.cell[2]),
            radius_m: c.radius_m,
            depth_m: c.depth_m,
        });
        fill.coverage_history.push(covered as f64 / total as f64);
    }
    if fill.spheres.is_empty() {
        return Err(DataError::new(format!(
            "no sphere of radius ≥ {} voxels fits inside the mesh: choose a smaller voxel",
            opts.min_radius_voxels
        )));
    }
    Ok(fill)
}
