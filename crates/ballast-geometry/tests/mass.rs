//! Mass properties of analytic solids.

mod common;

use ballast_core::Vec3;
use ballast_geometry::{mesh_mass, principal_axes, shape_descriptors, surface_area_m2};
use common::*;
use std::f64::consts::PI;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

#[test]
fn box_is_exact() {
    let (a, b, c) = (0.03, 0.02, 0.01);
    let m = checked(&box_raw(a, b, c, [1.0, -2.0, 0.5]));
    let mp = mesh_mass(&m);
    let v = a * b * c;
    // polyhedral integration is exact: only round-off (far-off origin: ~1e-12 relative)
    assert!(rel(mp.volume_m3, v) < 1e-10);
    assert!(
        (mp.centroid_m - Vec3::new(1.0 + a / 2.0, -2.0 + b / 2.0, 0.5 + c / 2.0)).norm() < 1e-12
    );
    let i = mp.inertia_per_density_m5;
    assert!(rel(i[(0, 0)], v * (b * b + c * c) / 12.0) < 1e-8);
    assert!(rel(i[(1, 1)], v * (a * a + c * c) / 12.0) < 1e-8);
    assert!(rel(i[(2, 2)], v * (a * a + b * b) / 12.0) < 1e-8);
    assert!(i[(0, 1)].abs() < 1e-8 * i[(2, 2)]);
    assert!(rel(surface_area_m2(&m), 2.0 * (a * b + b * c + a * c)) < 1e-12);
    let d = shape_descriptors(&m).unwrap();
    assert!(rel(d.long_m, a) < 1e-9 && rel(d.intermediate_m, b) < 1e-9 && rel(d.short_m, c) < 1e-9);
    assert!(rel(d.convexity, 1.0) < 1e-9);
    assert!(rel(d.elongation, b / a) < 1e-9 && rel(d.flatness, c / b) < 1e-9);
}

#[test]
fn tetrahedron_is_exact() {
    let s = 0.02;
    let mp = mesh_mass(&checked(&tetra_raw(s)));
    // unit tetra: V = 1/6, centroid 1/4, I_xx = 1/80, I_xy = 1/480 (about the centroid);
    // lengths scale by s: V ∝ s³, I ∝ s⁵
    assert!(rel(mp.volume_m3, s.powi(3) / 6.0) < 1e-12);
    assert!((mp.centroid_m - Vec3::repeat(s / 4.0)).norm() < 1e-15);
    let i = mp.inertia_per_density_m5;
    for k in 0..3 {
        assert!(rel(i[(k, k)], s.powi(5) / 80.0) < 1e-10);
    }
    assert!(rel(i[(0, 1)], s.powi(5) / 480.0) < 1e-9);
    assert!(rel(i[(1, 2)], s.powi(5) / 480.0) < 1e-9);
}

/// An inscribed polyhedron of a ball of radius R whose faces have circumradius ≤ ρ contains the
/// ball of radius R − δ, δ = ρ²/R (a face plane lies √(R²−ρ²) ≥ R − ρ²/R from the centre). So
/// V and every ∫x² lie between their ball values at R − δ and R: relative deficits in (0, 3δ/R]
/// for V and (0, 5δ/R] for second moments; affine maps carry both bounds to the ellipsoid.
#[test]
fn sphere_and_ellipsoid_converge_with_bounded_error() {
    let mut deficits = Vec::new();
    for level in 2..=5 {
        let s = icosphere(level);
        let delta = max_circumradius(&s).powi(2);
        let mp = mesh_mass(&s);
        let v = 4.0 / 3.0 * PI;
        let def = 1.0 - mp.volume_m3 / v;
        assert!(
            def > 0.0 && def <= 3.0 * delta,
            "level {level}: deficit {def}, bound {}",
            3.0 * delta
        );
        assert!(mp.centroid_m.norm() < 1e-12);
        let i0 = 0.4 * v;
        for k in 0..3 {
            let d = 1.0 - mp.inertia_per_density_m5[(k, k)] / i0;
            assert!(d > 0.0 && d <= 5.0 * delta);
        }
        deficits.push(def);

        let (a, b, c) = (0.02, 0.015, 0.01);
        let e = s.map_vertices(|p| Vec3::new(a * p.x, b * p.y, c * p.z));
        let me = mesh_mass(&e);
        let ve = 4.0 / 3.0 * PI * a * b * c;
        assert!(
            rel(1.0 - me.volume_m3 / ve, def) < 1e-9,
            "affine map keeps the volume ratio"
        );
        let ie = [b * b + c * c, a * a + c * c, a * a + b * b].map(|q| ve * q / 5.0);
        for (k, ik) in ie.iter().enumerate() {
            let d = 1.0 - me.inertia_per_density_m5[(k, k)] / ik;
            assert!(d > 0.0 && d <= 5.0 * delta, "ellipsoid I[{k}] deficit {d}");
        }
        let pa = principal_axes(&me.inertia_per_density_m5);
        // smallest moment about the long (x) axis
        assert!(pa.axes.column(0).x.abs() > 0.999);
    }
    // second-order convergence: each subdivision halves the edge, the deficit falls ~4×
    for w in deficits.windows(2) {
        let ratio = w[0] / w[1];
        assert!((3.5..4.5).contains(&ratio), "convergence ratio {ratio}");
    }
}

#[test]
fn sphericity_of_a_fine_sphere_tends_to_one() {
    let d = shape_descriptors(&icosphere(5)).unwrap();
    assert!(d.sphericity < 1.0 && d.sphericity > 0.999);
    let b = shape_descriptors(&checked(&box_raw(1.0, 1.0, 1.0, [0.0; 3]))).unwrap();
    // cube: (π/6)^(1/3) ≈ 0.806
    assert!(rel(b.sphericity, (PI / 6.0).cbrt()) < 1e-9);
}
