//! The rock generator: deterministic, closed, on target; the shipped library agrees with its meshes.

mod common;

use std::path::Path;

use ballast_geometry::{
    check_mesh, load_library, load_mesh, mesh_mass, rock_series, shape_descriptors, Orientation,
    RockRanges, Units,
};

#[test]
fn rocks_are_seeded_closed_angular_and_on_target() {
    let ranges = RockRanges::default();
    let a = rock_series(9, 7, (0.0095, 0.04), &ranges).unwrap();
    let b = rock_series(9, 7, (0.0095, 0.04), &ranges).unwrap();
    assert_eq!(
        a.iter().map(|r| &r.1).collect::<Vec<_>>(),
        b.iter().map(|r| &r.1).collect::<Vec<_>>()
    );
    for (k, (spec, mesh)) in a.iter().enumerate() {
        let (_, rep) =
            check_mesh(&common::to_raw(mesh), Units::Metre, Orientation::Refuse).unwrap();
        assert_eq!(rep.components, 1);
        let d = shape_descriptors(mesh).unwrap();
        // log-spaced sizes, I hit within 2 %
        let want = 0.0095 * (0.04f64 / 0.0095).powf(k as f64 / 8.0);
        assert!((spec.size_m / want - 1.0).abs() < 1e-12);
        assert!(
            (d.intermediate_m / spec.size_m - 1.0).abs() < 0.02,
            "{k}: I {}",
            d.intermediate_m
        );
        assert!(
            (d.elongation / spec.elongation - 1.0).abs() < 0.03,
            "{k}: {} vs {}",
            d.elongation,
            spec.elongation
        );
        assert!(
            (d.flatness / spec.flatness - 1.0).abs() < 0.03,
            "{k}: {} vs {}",
            d.flatness,
            spec.flatness
        );
        // faceted and angular: far from a sphere, few faces
        assert!(d.sphericity < 0.95 && mesh.faces.len() < 200);
        assert!(mesh_mass(mesh).centroid_m.norm() < 1e-12);
    }
}

#[test]
fn ballast9_library_matches_its_meshes() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/templates/ballast9");
    let lib = load_library(&dir).unwrap();
    assert_eq!(lib.len(), 9);
    let mut sizes = Vec::new();
    for (path, t) in &lib {
        let src = t.source.as_ref().unwrap();
        let (mesh, _) =
            load_mesh(&dir.join(&src.file), Units::Millimetre, Orientation::Refuse).unwrap();
        let m = mesh_mass(&mesh);
        // ascii PLY keeps 9 decimals of a millimetre
        assert!(
            (m.volume_m3 / t.volume_m3.unwrap() - 1.0).abs() < 1e-6,
            "{}",
            path.display()
        );
        let s = t.shape.as_ref().unwrap();
        assert!(s.long_m >= s.intermediate_m && s.intermediate_m >= s.short_m);
        let f = t.fidelity.as_ref().unwrap();
        assert!(f.volume_coverage > 0.75 && f.max_protrusion_m <= src.voxel_size_m);
        sizes.push(s.intermediate_m);
    }
    assert!(
        (sizes[0] - 0.0095).abs() < 2e-4 && (sizes[8] - 0.040).abs() < 1e-3,
        "{sizes:?}"
    );
}
