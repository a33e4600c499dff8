//! Fill fidelity on analytic solids.

mod common;

use ballast_core::Vec3;
use ballast_geometry::{
    build_template, fill_spheres, mesh_mass, surface_area_m2, voxel::voxelize, FillOptions, Units,
};
use common::*;

fn opts(h: f64, n: usize) -> FillOptions {
    FillOptions {
        voxel_size_m: h,
        max_spheres: n,
        target_coverage: None,
        protrusion_voxels: 0.5,
        min_radius_voxels: 1.0,
    }
}

/// Directions spread over the sphere (Fibonacci lattice) for sampling sphere surfaces.
fn directions(n: usize) -> Vec<Vec3> {
    let g = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|k| {
            let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
            let r = (1.0 - z * z).sqrt();
            Vec3::new(r * (g * k as f64).cos(), r * (g * k as f64).sin(), z)
        })
        .collect()
}

#[test]
fn voxel_volume_is_within_a_surface_shell() {
    // misclassified voxel centres lie within √3/2·h of the surface, so |N h³ − V| ≤ √3·A·h
    for (m, h, curved) in [
        (
            checked(&box_raw(0.03, 0.02, 0.01, [0.1, 0.2, 0.3])),
            0.0007,
            false,
        ),
        (
            icosphere(4).map_vertices(|p| Vec3::new(0.02 * p.x, 0.012 * p.y, 0.009 * p.z)),
            0.0005,
            true,
        ),
    ] {
        let g = voxelize(&m, h);
        let v = mesh_mass(&m).volume_m3;
        let err = (g.inside_count() as f64 * h.powi(3) - v).abs();
        let bound = 3f64.sqrt() * surface_area_m2(&m) * h;
        assert!(err <= bound, "voxel volume error {err} > {bound}");
        // on a curved surface the errors of the shell cancel: < 3 % here (a grid-aligned box
        // is biased by up to h/2 per face pair instead)
        if curved {
            assert!(err / v < 0.03, "{}", err / v);
        }
    }
}

#[test]
fn box_fill_protrudes_at_most_the_allowance_and_improves_with_spheres() {
    let (a, b, c) = (0.04, 0.02, 0.015);
    let m = checked(&box_raw(a, b, c, [0.0; 3]));
    let h = a / 64.0;
    let fill = fill_spheres(&m, &opts(h, 30)).unwrap();
    // coverage history never falls and rises with every sphere
    for w in fill.coverage_history.windows(2) {
        assert!(w[1] > w[0]);
    }
    // independent protrusion measure: the box's outside distance at points on each sphere
    let outside = |p: Vec3| {
        let q = Vec3::new(
            (p.x - a / 2.0).abs() - a / 2.0,
            (p.y - b / 2.0).abs() - b / 2.0,
            (p.z - c / 2.0).abs() - c / 2.0,
        );
        q.sup(&Vec3::zeros()).norm()
    };
    let dirs = directions(400);
    let mut worst = 0.0f64;
    for s in &fill.spheres {
        for d in &dirs {
            worst = worst.max(outside(s.center_m + d * s.radius_m));
        }
        // centre depth is the exact distance to the box surface
        let p = s.center_m;
        let depth = [p.x, a - p.x, p.y, b - p.y, p.z, c - p.z]
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        assert!((depth - s.depth_m).abs() < 1e-12);
    }
    assert!(
        worst <= fill.max_protrusion_m() + 1e-12,
        "{worst} > bound {}",
        fill.max_protrusion_m()
    );
    assert!(fill.max_protrusion_m() <= 0.5 * h + 1e-12 && fill.max_protrusion_m() <= h);
    // more spheres, more coverage (and 30 spheres cover most of a box)
    let cov: Vec<f64> = [1, 5, 10, 30]
        .iter()
        .map(|&n| fill_spheres(&m, &opts(h, n)).unwrap().coverage())
        .collect();
    for w in cov.windows(2) {
        assert!(w[1] > w[0], "{cov:?}");
    }
    assert!(cov[3] > 0.8, "{cov:?}");
}

#[test]
fn one_sphere_stands_for_a_sphere() {
    let r = 0.02;
    let m = icosphere(4).map_vertices(|p| p * r);
    let h = 2.0 * r / 64.0;
    let built = build_template(&m, "ball", "ball.ply", Units::Metre, &opts(h, 1)).unwrap();
    let t = &built.template;
    let f = t.fidelity.as_ref().unwrap();
    assert_eq!(t.spheres.len(), 1);
    // the sphere sits at the centre (within a voxel) with a radius within a voxel of R
    assert!(Vec3::from(t.spheres[0].center_m).norm() <= h);
    assert!((t.spheres[0].radius_m - r).abs() <= h);
    // the centre is off by ≤ √3/2·h and the faces sag: the radius is ≥ R − 0.37 h − δ, so the
    // ball covers ≥ (1 − 0.37 h/R − δ/R)³ ≈ 0.95 of the sphere
    assert!(f.volume_coverage > 0.95, "{}", f.volume_coverage);
    // moments ∝ r⁵: the same radius deficit bounds the inertia error (+1 % for the union grid)
    let rdef = (0.37 * h + max_circumradius(&m).powi(2) / r) / r;
    assert!(
        f.inertia_error < 1.0 - (1.0 - rdef).powi(5) + 0.01,
        "{}",
        f.inertia_error
    );
    assert!(f.max_protrusion_m <= h);
}

#[test]
fn ellipsoid_coverage_target_and_monotone_fidelity() {
    let m = icosphere(4).map_vertices(|p| Vec3::new(0.02 * p.x, 0.013 * p.y, 0.008 * p.z));
    let h = 0.04 / 64.0;
    let mut o = opts(h, 200);
    o.target_coverage = Some(0.9);
    let fill = fill_spheres(&m, &o).unwrap();
    assert!(fill.coverage() >= 0.9);
    // stopped as soon as the target was met
    let hist = &fill.coverage_history;
    assert!(hist.len() < 2 || hist[hist.len() - 2] < 0.9);
    let mut last_cov = 0.0;
    let mut errs = Vec::new();
    for n in [2, 8, 20] {
        let b = build_template(&m, "e", "e.ply", Units::Metre, &opts(h, n)).unwrap();
        let f = b.template.fidelity.unwrap();
        assert!(f.volume_coverage > last_cov);
        last_cov = f.volume_coverage;
        errs.push(f.inertia_error);
    }
    assert!(
        errs[2] < errs[0],
        "inertia error falls with more spheres: {errs:?}"
    );
}
