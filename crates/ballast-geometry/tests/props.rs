//! Property tests: mass properties under rigid motion; template JSON round trip.

mod common;

use ballast_core::template::{Fidelity, ShapeDescriptors, TemplateSource};
use ballast_core::{ClumpTemplate, Mat3, Quat, Rng, TemplateSphere, Vec3};
use ballast_geometry::{angular_rock, mesh_mass, RockSpec};
use proptest::prelude::*;

fn rock(seed: u64) -> ballast_geometry::Mesh {
    let spec = RockSpec {
        size_m: 0.02,
        elongation: 0.7,
        flatness: 0.6,
        hull_points: 20,
        cuts: 3,
    };
    angular_rock(&spec, &mut Rng::new(seed)).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn rigid_motion_moves_mass_properties_as_a_tensor(
        seed in 0u64..1000,
        axis in prop::array::uniform3(-1.0f64..1.0),
        angle in -3.2f64..3.2,
        shift in prop::array::uniform3(-0.5f64..0.5),
    ) {
        let m = rock(seed);
        let a = Vec3::from(axis);
        prop_assume!(a.norm() > 1e-3);
        let q = Quat::from_axis_angle(&nalgebra::Unit::new_normalize(a), angle);
        let r: Mat3 = q.to_rotation_matrix().into_inner();
        let t = Vec3::from(shift);
        let moved = m.map_vertices(|p| r * p + t);
        let (p0, p1) = (mesh_mass(&m), mesh_mass(&moved));
        prop_assert!((p1.volume_m3 / p0.volume_m3 - 1.0).abs() < 1e-9);
        prop_assert!((p1.centroid_m - (r * p0.centroid_m + t)).norm() < 1e-12 + 1e-9 * t.norm());
        let expect = r * p0.inertia_per_density_m5 * r.transpose();
        let scale = p0.inertia_per_density_m5.norm();
        // round-off grows with the offset from the origin relative to the rock size
        prop_assert!((p1.inertia_per_density_m5 - expect).norm() < 1e-7 * scale,
            "{}", (p1.inertia_per_density_m5 - expect).norm() / scale);
    }

    #[test]
    fn template_json_round_trips(
        spheres in prop::collection::vec((prop::array::uniform3(-0.05f64..0.05), 1e-4f64..0.03), 1..30),
        cov in 0.0f64..1.0,
        prot in 0.0f64..1e-3,
        ierr in 0.0f64..1.0,
        dims in prop::array::uniform3(1e-3f64..0.05),
        h in 1e-5f64..1e-3,
    ) {
        let t = ClumpTemplate {
            name: "rock".into(),
            spheres: spheres.iter().map(|&(c, r)| TemplateSphere { center_m: c, radius_m: r }).collect(),
            volume_m3: Some(dims[0] * dims[1] * dims[2]),
            centroid_m: Some([0.0; 3]),
            inertia_per_density_m5: Some([[dims[0], 0.0, 0.0], [0.0, dims[1], 0.0], [0.0, 0.0, dims[2]]]),
            frame: Some(ballast_geometry::FRAME.into()),
            fidelity: Some(Fidelity { volume_coverage: cov, max_protrusion_m: prot, inertia_error: ierr }),
            source: Some(TemplateSource { file: "rock.ply".into(), units: "mm".into(), voxel_size_m: h }),
            shape: Some(ShapeDescriptors {
                long_m: dims[0], intermediate_m: dims[1], short_m: dims[2],
                elongation: dims[1] / dims[0], flatness: dims[2] / dims[1],
                sphericity: cov, convexity: 1.0 - ierr,
            }),
        };
        let path = common::temp_path(&format!("rt-{}.json", spheres.len()));
        t.to_json_file(&path).unwrap();
        let back = ClumpTemplate::from_json_file(&path).unwrap();
        prop_assert_eq!(back, t);
    }
}

/// Shrunk proptest case: without correctly rounded float parsing this centre came back 1 ulp off.
#[test]
fn regression_centre_round_trips_bit_for_bit() {
    let x = -0.020017165868141798f64;
    let t = TemplateSphere {
        center_m: [0.0, 0.0, x],
        radius_m: 1e-4,
    };
    let back: TemplateSphere = serde_json::from_str(&serde_json::to_string(&t).unwrap()).unwrap();
    assert_eq!(back.center_m[2].to_bits(), x.to_bits());
}
