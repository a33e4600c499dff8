//! Fabric and force tensors: isotropy and invariance under a rotation of the whole state.

mod common;

use ballast_analysis::tensors::{fabric_tensor, force_tensor, Principal};
use ballast_core::{ContactRecord, Mat3, Quat, Rng, Vec3};
use common::{sample_contacts, Distribution};
use nalgebra::Quaternion;
use proptest::prelude::*;

#[test]
fn six_axis_directions_give_one_third_identity() {
    let dirs = [
        Vec3::x(),
        -Vec3::x(),
        Vec3::y(),
        -Vec3::y(),
        Vec3::z(),
        -Vec3::z(),
    ];
    let cs: Vec<ContactRecord> = dirs
        .iter()
        .enumerate()
        .map(|(k, &n)| common::contact(0, k + 1, n, 5.0))
        .collect();
    let phi = fabric_tensor(&cs);
    assert!((phi - Mat3::identity() / 3.0).abs().max() < 1e-15, "{phi}");
}

#[test]
fn uniform_random_normals_give_one_third_identity() {
    let mut rng = Rng::new(11);
    let n = 50_000;
    let cs: Vec<ContactRecord> = (0..n)
        .map(|k| {
            let v = Vec3::new(rng.normal(), rng.normal(), rng.normal());
            common::contact(0, k + 1, v, 1.0)
        })
        .collect();
    let phi = fabric_tensor(&cs);
    // Var(n_i n_j) ≤ E[n_x⁴] = 1/5
    let tol = 6.0 * (0.2f64 / n as f64).sqrt();
    assert!((phi - Mat3::identity() / 3.0).abs().max() < tol, "{phi}");
    assert!((phi.trace() - 1.0).abs() < 1e-12);
}

fn rotate(cs: &[ContactRecord], q: &Quat) -> Vec<ContactRecord> {
    cs.iter()
        .map(|c| ContactRecord {
            normal: q * c.normal,
            tangential_force_n: q * c.tangential_force_n,
            point_m: q * c.point_m,
            ..c.clone()
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn invariants_do_not_change_under_rotation(
        w in -1.0f64..1.0, x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0,
        a in 0.0f64..0.8, a_n in 0.0f64..0.8, a_t in 0.0f64..0.5, seed in any::<u64>(),
    ) {
        prop_assume!((w * w + x * x + y * y + z * z) > 1e-3);
        let q = Quat::from_quaternion(Quaternion::new(w, x, y, z));
        let d = Distribution { a, theta_r: 0.3, f0: 50.0, a_n, theta_n: 1.0, a_t, theta_t: 0.2, noise: 0.2 };
        let cs = sample_contacts(&mut Rng::new(seed), &d, 300);
        let rc = rotate(&cs, &q);
        for (t0, t1) in [(fabric_tensor(&cs), fabric_tensor(&rc)), (force_tensor(&cs), force_tensor(&rc))] {
            let (p0, p1) = (Principal::of(&t0), Principal::of(&t1));
            let scale = t0.norm().max(1e-300);
            for k in 0..3 {
                prop_assert!((p0.values[k] - p1.values[k]).abs() < 1e-10 * scale, "{:?} vs {:?}", p0.values, p1.values);
            }
            prop_assert!((t0.trace() - t1.trace()).abs() < 1e-10 * scale);
            prop_assert!((t0.determinant() - t1.determinant()).abs() < 1e-10 * scale.powi(3));
            prop_assert!((p0.deviator() - p1.deviator()).abs() < 1e-10 * scale);
            // the rotated major direction is the major direction of the rotated tensor
            let d0 = q * p0.directions[0];
            prop_assert!((d0.dot(&p1.directions[0]).abs() - 1.0).abs() < 1e-6 || (p0.values[0] - p0.values[1]).abs() < 1e-6 * scale);
        }
    }
}

#[test]
fn force_tensor_of_vertical_chain_points_up() {
    // compressive forces along z plus weak horizontal ones: major direction vertical, β1 > 0
    let mut cs = vec![
        common::contact(0, 1, Vec3::z(), 100.0),
        common::contact(1, 2, Vec3::z(), 80.0),
    ];
    cs.push(common::contact(2, 3, Vec3::x(), 10.0));
    let f = force_tensor(&cs);
    // Eq. 7: (1/(Nc·Ft)) Σ f⊗f with Ft = 190
    let zz = (100.0f64.powi(2) + 80.0f64.powi(2)) / (3.0 * 190.0);
    assert!((f[(2, 2)] - zz).abs() < 1e-12);
    let p = Principal::of(&f);
    assert!((p.major_orientation_deg() - 90.0).abs() < 1e-9);
    assert!((p.deviator() - (zz - 0.0)).abs() < 1e-12, "{:?}", p.values);
}
