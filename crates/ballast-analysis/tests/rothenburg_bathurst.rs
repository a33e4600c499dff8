//! The Fourier fits recover the parameters of contact sets sampled from known distributions.

mod common;

use ballast_analysis::polar::{planar_contact, polar_histogram, PlanarContact};
use ballast_analysis::rothenburg_bathurst::{fit_forces, fit_orientation};
use ballast_core::Rng;
use common::{axial_diff, sample_contacts, Distribution};
use proptest::prelude::*;

fn planar(cs: &[ballast_core::ContactRecord]) -> Vec<PlanarContact> {
    cs.iter().filter_map(planar_contact).collect()
}

/// Standard deviation bound of a Fourier coefficient A = a cos 2θr estimated from n samples:
/// A ≈ (2/n) Σ cos 2θ with Var(cos 2θ) ≤ 3/4.
fn coefficient_sigma(n: usize) -> f64 {
    2.0 * (0.75 / n as f64).sqrt()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn orientation_fit_recovers_a_and_theta_r(
        a in 0.2f64..0.9, theta_r_deg in 0.0f64..180.0, seed in any::<u64>(), bin in prop::sample::select(vec![5.0, 10.0, 15.0]),
    ) {
        let n = 40_000;
        let d = Distribution { a, theta_r: theta_r_deg.to_radians(), f0: 100.0, a_n: 0.0, theta_n: 0.0, a_t: 0.0, theta_t: 0.0, noise: 0.1 };
        let cs = sample_contacts(&mut Rng::new(seed), &d, n);
        let h = polar_histogram(&planar(&cs), bin);
        let fit = fit_orientation(&h).unwrap();
        let tol = 5.0 * coefficient_sigma(n);
        prop_assert!((fit.a - a).abs() < tol, "a = {} fitted {} (tol {tol})", a, fit.a);
        let dt = axial_diff(fit.theta_r_deg.to_radians(), d.theta_r);
        prop_assert!(dt < tol / (2.0 * a) * 1.5, "θr = {theta_r_deg} fitted {}", fit.theta_r_deg);
        prop_assert!(fit.residual < 6.0 * (bin / 180.0 * n as f64).powf(-0.5) * 2.0 + 0.01, "residual {}", fit.residual);
    }

    #[test]
    fn force_fit_recovers_a_n_and_a_t(
        a in 0.0f64..0.6, theta_r_deg in 0.0f64..180.0,
        a_n in 0.05f64..0.8, theta_n_deg in 0.0f64..180.0,
        a_t in 0.05f64..0.5, theta_t_deg in 0.0f64..180.0,
        seed in any::<u64>(),
    ) {
        let n = 20_000;
        let noise = 0.3;
        let d = Distribution {
            a, theta_r: theta_r_deg.to_radians(), f0: 250.0,
            a_n, theta_n: theta_n_deg.to_radians(), a_t, theta_t: theta_t_deg.to_radians(), noise,
        };
        let cs = sample_contacts(&mut Rng::new(seed), &d, n);
        let f = fit_forces(&planar(&cs)).unwrap();
        // coefficient error ≈ noise·f0·√(2/n), inflated by the uneven spread of directions (≤ 1/(1 − a))
        let tol = 6.0 * noise * (2.0 / n as f64).sqrt() / (1.0 - a);
        prop_assert!((f.mean_normal_force_n / 250.0 - 1.0).abs() < tol);
        prop_assert!((f.a_n - a_n).abs() < tol, "a_n {a_n} fitted {}", f.a_n);
        prop_assert!((f.a_t - a_t).abs() < tol, "a_t {a_t} fitted {}", f.a_t);
        prop_assert!(axial_diff(f.theta_n_deg.to_radians(), d.theta_n) < 2.0 * tol / a_n, "θn {theta_n_deg} fitted {}", f.theta_n_deg);
        prop_assert!(axial_diff(f.theta_t_deg.to_radians(), d.theta_t) < 2.0 * tol / a_t, "θt {theta_t_deg} fitted {}", f.theta_t_deg);
    }
}

#[test]
fn noiseless_forces_are_fitted_exactly() {
    let d = Distribution {
        a: 0.4,
        theta_r: 0.5,
        f0: 80.0,
        a_n: 0.55,
        theta_n: 1.1,
        a_t: 0.2,
        theta_t: 0.7,
        noise: 0.0,
    };
    let cs = sample_contacts(&mut Rng::new(7), &d, 500);
    let f = fit_forces(&planar(&cs)).unwrap();
    assert!((f.mean_normal_force_n - 80.0).abs() < 1e-9);
    assert!((f.a_n - 0.55).abs() < 1e-12, "{f:?}");
    assert!((f.a_t - 0.2).abs() < 1e-12, "{f:?}");
    assert!((f.theta_n_deg - 1.1f64.to_degrees()).abs() < 1e-9, "{f:?}");
    assert!((f.theta_t_deg - 0.7f64.to_degrees()).abs() < 1e-9, "{f:?}");
}

#[test]
fn isotropic_orientation_has_no_anisotropy() {
    let d = Distribution {
        a: 0.0,
        theta_r: 0.0,
        f0: 1.0,
        a_n: 0.0,
        theta_n: 0.0,
        a_t: 0.0,
        theta_t: 0.0,
        noise: 0.0,
    };
    let n = 40_000;
    let cs = sample_contacts(&mut Rng::new(3), &d, n);
    let fit = fit_orientation(&polar_histogram(&planar(&cs), 10.0)).unwrap();
    assert!(fit.a < 5.0 * coefficient_sigma(n), "{fit:?}");
}
