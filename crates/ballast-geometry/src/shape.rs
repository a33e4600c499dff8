//! Shape descriptors: principal dimensions L ≥ I ≥ S (extents along the principal axes of
//! inertia), elongation I/L, flatness S/I, Wadell sphericity π^(1/3)(6V)^(2/3)/A (the surface
//! of the equal-volume sphere over the actual surface; Wadell 1935), convexity V/V_hull.

use ballast_core::template::ShapeDescriptors;
use ballast_core::{DataError, Vec3};
use parry3d_f64::math::Vector as PVec;

use crate::mass::{mesh_mass, principal_axes, surface_area_m2};
use crate::mesh::Mesh;

/// Convex hull of the mesh vertices (parry3d's quickhull), as a mesh.
///
/// Quickhull can fail on many exactly coplanar points (finely triangulated flat facets); it is
/// then retried with the points jittered by ~1e-9 of the mesh size, which changes the hull
/// volume by a relative ~1e-9.
pub fn convex_hull(mesh: &Mesh) -> Result<Mesh, DataError> {
    let (lo, hi) = mesh.bounds();
    let size = (hi - lo).norm();
    let mut rng = ballast_core::Rng::new(0x5eed);
    let mut last = String::new();
    for attempt in 0..4 {
        let amp = if attempt == 0 {
            0.0
        } else {
            size * 1e-9 * 10f64.powi(attempt - 1)
        };
        let pts: Vec<PVec> = mesh
            .vertices_m
            .iter()
            .map(|v| {
                let j = |r: &mut ballast_core::Rng| amp * r.range(-1.0, 1.0);
                PVec::new(v.x + j(&mut rng), v.y + j(&mut rng), v.z + j(&mut rng))
            })
            .collect();
        match parry3d_f64::transformation::try_convex_hull(&pts) {
            Ok((v, f)) => {
                return Ok(Mesh {
                    vertices_m: v.iter().map(|p| Vec3::new(p.x, p.y, p.z)).collect(),
                    faces: f,
                })
            }
            Err(e) => last = format!("{e:?}"),
        }
    }
    Err(DataError::new(format!("convex hull failed: {last}")))
}

/// Extents of the mesh along its principal axes of inertia, sorted descending (L, I, S), m.
pub fn principal_dimensions_m(mesh: &Mesh) -> [f64; 3] {
    let mass = mesh_mass(mesh);
    let axes = principal_axes(&mass.inertia_per_density_m5).axes;
    let mut ext = [0.0; 3];
    for (k, e) in ext.iter_mut().enumerate() {
        let a = axes.column(k);
        let (lo, hi) = mesh
            .vertices_m
            .iter()
            .map(|v| v.dot(&a))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), d| {
                (l.min(d), h.max(d))
            });
        *e = hi - lo;
    }
    ext.sort_by(|a, b| b.total_cmp(a));
    ext
}

/// All descriptors of a closed, outward-oriented mesh.
pub fn shape_descriptors(mesh: &Mesh) -> Result<ShapeDescriptors, DataError> {
    let [l, i, s] = principal_dimensions_m(mesh);
    let v = mesh_mass(mesh).volume_m3;
    let a = surface_area_m2(mesh);
    let hull = convex_hull(mesh)?;
    let v_hull = mesh_mass(&hull).volume_m3.abs();
    Ok(ShapeDescriptors {
        long_m: l,
        intermediate_m: i,
        short_m: s,
        elongation: i / l,
        flatness: s / i,
        sphericity: std::f64::consts::PI.cbrt() * (6.0 * v).powf(2.0 / 3.0) / a,
        convexity: (v / v_hull).min(1.0),
    })
}
