//! Seeded angular "blasted rock" polyhedra for when no scans exist.
//!
//! A rock is the convex hull of random points near the surface of an ellipsoid with the target
//! axis ratios, then a few random plane cuts (fracture faces: the vertices beyond a plane are
//! pressed onto it), then a stretch along its principal axes so that L, I, S hit the targets.
//! The result is faceted and angular but convex (convexity 1): concavities come only from scans.

use ballast_core::{DataError, Rng, Vec3};

use crate::check::{check_mesh, Orientation};
use crate::mass::{mesh_mass, principal_axes};
use crate::mesh::{Mesh, RawMesh, Units};
use crate::shape::{convex_hull, principal_dimensions_m};

/// Target shape of one rock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RockSpec {
    /// Intermediate principal dimension I (≈ the sieve size), m.
    pub size_m: f64,
    /// I/L.
    pub elongation: f64,
    /// S/I.
    pub flatness: f64,
    /// Points on the ellipsoid before the hull (more: rounder).
    pub hull_points: usize,
    /// Fracture planes.
    pub cuts: usize,
}

/// Ranges a rock series draws from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RockRanges {
    /// I/L range; blasted ballast is typically 0.6–0.9.
    pub elongation: (f64, f64),
    /// S/I range; typically 0.5–0.85.
    pub flatness: (f64, f64),
}

impl Default for RockRanges {
    fn default() -> Self {
        Self {
            elongation: (0.6, 0.9),
            flatness: (0.5, 0.85),
        }
    }
}

fn hull_mesh(points: &[Vec3]) -> Option<Mesh> {
    let cloud = Mesh {
        vertices_m: points.to_vec(),
        faces: Vec::new(),
    };
    let hull = convex_hull(&cloud).ok()?;
    let raw = RawMesh {
        vertices: hull.vertices_m.iter().map(|v| [v.x, v.y, v.z]).collect(),
        faces: hull.faces,
    };
    // the hull must pass the same checks as a scan (rejects sliver faces)
    check_mesh(&raw, Units::Metre, Orientation::Repair)
        .ok()
        .map(|(m, _)| m)
}

fn random_unit(rng: &mut Rng) -> Vec3 {
    loop {
        let v = Vec3::new(rng.normal(), rng.normal(), rng.normal());
        if v.norm() > 1e-6 {
            return v.normalize();
        }
    }
}

/// Stretch `mesh` along its principal axes so that its principal dimensions become `target`.
fn fit_dimensions(mesh: &Mesh, target: [f64; 3]) -> Mesh {
    let mut m = mesh.clone();
    for _ in 0..4 {
        let mass = mesh_mass(&m);
        let axes = principal_axes(&mass.inertia_per_density_m5).axes;
        let ext: Vec<f64> = (0..3)
            .map(|k| {
                let a = axes.column(k);
                let d: Vec<f64> = m.vertices_m.iter().map(|v| v.dot(&a)).collect();
                d.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                    - d.iter().cloned().fold(f64::INFINITY, f64::min)
            })
            .collect();
        let mut order = [0usize, 1, 2];
        order.sort_by(|&i, &j| ext[j].total_cmp(&ext[i]));
        let mut scale = Vec3::zeros();
        for (rank, &k) in order.iter().enumerate() {
            scale[k] = target[rank] / ext[k];
        }
        let stretch = axes * nalgebra::Matrix3::from_diagonal(&scale) * axes.transpose();
        let c = mass.centroid_m;
        m = m.map_vertices(|v| c + stretch * (v - c));
    }
    m
}

/// One rock to `spec`, drawn from `rng`, centroid at the origin.
pub fn angular_rock(spec: &RockSpec, rng: &mut Rng) -> Result<Mesh, DataError> {
    let i = spec.size_m;
    let valid = |x: f64| x.is_finite() && x > 0.0;
    if !(valid(i)
        && valid(spec.elongation)
        && spec.elongation <= 1.0
        && valid(spec.flatness)
        && spec.flatness <= 1.0)
    {
        return Err(DataError::new(format!(
            "rock spec: need size > 0 and 0 < elongation, flatness ≤ 1 (got {spec:?})"
        )));
    }
    let target = [i / spec.elongation, i, i * spec.flatness];
    let semi = Vec3::new(target[0], target[1], target[2]) * 0.5;
    // a draw is redrawn when a hull comes out with sliver faces
    for _ in 0..100 {
        let pts: Vec<Vec3> = (0..spec.hull_points.max(8))
            .map(|_| random_unit(rng).component_mul(&semi) * rng.range(0.85, 1.0))
            .collect();
        let Some(mut rock) = hull_mesh(&pts) else {
            continue;
        };
        let mut ok = true;
        for _ in 0..spec.cuts {
            let n = random_unit(rng);
            let d: Vec<f64> = rock.vertices_m.iter().map(|v| v.dot(&n)).collect();
            let (lo, hi) = d
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &x| {
                    (l.min(x), h.max(x))
                });
            let plane = hi - rng.range(0.06, 0.2) * (hi - lo);
            let pressed: Vec<Vec3> = rock
                .vertices_m
                .iter()
                .zip(&d)
                .map(|(v, &dv)| if dv > plane { v - n * (dv - plane) } else { *v })
                .collect();
            match hull_mesh(&pressed) {
                Some(m) => rock = m,
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok {
            continue;
        }
        let fitted = fit_dimensions(&rock, target);
        let c = mesh_mass(&fitted).centroid_m;
        let out = fitted.map_vertices(|v| v - c);
        let dims = principal_dimensions_m(&out);
        if dims.iter().all(|d| d.is_finite() && *d > 0.0) {
            return Ok(out);
        }
    }
    Err(DataError::new(format!(
        "no valid rock for {spec:?} in 100 draws"
    )))
}

/// `count` rocks with sizes log-spaced over `size_range_m` and shapes drawn from `ranges`.
pub fn rock_series(
    count: usize,
    seed: u64,
    size_range_m: (f64, f64),
    ranges: &RockRanges,
) -> Result<Vec<(RockSpec, Mesh)>, DataError> {
    let mut rng = Rng::new(seed);
    (0..count)
        .map(|k| {
            let t = if count > 1 {
                k as f64 / (count - 1) as f64
            } else {
                0.5
            };
            let size_m = size_range_m.0 * (size_range_m.1 / size_range_m.0).powf(t);
            let spec = RockSpec {
                size_m,
                elongation: rng.range(ranges.elongation.0, ranges.elongation.1),
                flatness: rng.range(ranges.flatness.0, ranges.flatness.1),
                hull_points: 24 + rng.below(24),
                cuts: 3 + rng.below(4),
            };
            angular_rock(&spec, &mut rng).map(|mesh| (spec, mesh))
        })
        .collect()
}
