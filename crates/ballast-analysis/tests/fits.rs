//! Power-law and polynomial fits recover exact parameters from exact data.

use ballast_analysis::envelope::{fit_envelope, EnvelopePoint, DEFAULT_SIGMA_C_PA};
use ballast_analysis::fit::{fit_polynomial, fit_power_law};
use proptest::prelude::*;

proptest! {
    #[test]
    fn power_law_from_exact_data(a in 0.01f64..10.0, b in 0.2f64..1.5, x0 in 1e-7f64..1e-3, n in 2usize..8) {
        let x: Vec<f64> = (0..n).map(|k| x0 * (1.0 + 0.7 * k as f64)).collect();
        let y: Vec<f64> = x.iter().map(|v| a * v.powf(b)).collect();
        let p = fit_power_law(&x, &y).unwrap();
        prop_assert!((p.a / a - 1.0).abs() < 1e-8, "a {a} fitted {}", p.a);
        prop_assert!((p.b - b).abs() < 1e-9, "b {b} fitted {}", p.b);
        prop_assert!((p.r_squared - 1.0).abs() < 1e-9);
    }

    #[test]
    fn polynomial_from_exact_data(c0 in -5.0f64..5.0, c1 in -5.0f64..5.0, c2 in -5.0f64..5.0, n in 3usize..30) {
        let x: Vec<f64> = (0..n).map(|k| 0.8 + 0.05 * k as f64).collect();
        let y: Vec<f64> = x.iter().map(|v| c0 + c1 * v + c2 * v * v).collect();
        let p = fit_polynomial(&x, &y, 2).unwrap();
        for (got, want) in p.coefficients.iter().zip([c0, c1, c2]) {
            prop_assert!((got - want).abs() < 1e-7 * (1.0 + want.abs()), "{:?} vs {:?}", p.coefficients, [c0, c1, c2]);
        }
    }
}

#[test]
fn power_law_minimises_misfit_in_linear_space() {
    // with noise, Gauss–Newton must do no worse than the log–log start
    let x = [1e-4, 2e-4, 3e-4, 4.2e-4];
    let y = [2.1e-3, 3.1e-3, 4.3e-3, 5.0e-3];
    let p = fit_power_law(&x, &y).unwrap();
    let sse = |a: f64, b: f64| {
        x.iter()
            .zip(&y)
            .map(|(xi, yi)| (yi - a * xi.powf(b)).powi(2))
            .sum::<f64>()
    };
    let best = sse(p.a, p.b);
    for (da, db) in [(1.001, 0.0), (0.999, 0.0), (1.0, 1e-3), (1.0, -1e-3)] {
        assert!(best <= sse(p.a * da, p.b + db));
    }
}

#[test]
fn envelope_recovers_a_and_b() {
    let (a, b) = (0.31, 0.72);
    let points = [15e3, 35e3, 55e3, 75e3]
        .iter()
        .enumerate()
        .map(|(k, &s)| EnvelopePoint {
            run: format!("run{k}"),
            normal_stress_pa: s,
            peak_shear_stress_pa: DEFAULT_SIGMA_C_PA * a * (s / DEFAULT_SIGMA_C_PA).powf(b),
        })
        .collect();
    let e = fit_envelope(points, DEFAULT_SIGMA_C_PA).unwrap();
    assert!(
        (e.a / a - 1.0).abs() < 1e-8 && (e.b - b).abs() < 1e-9,
        "{e:?}"
    );
    let one = vec![EnvelopePoint {
        run: "x".into(),
        normal_stress_pa: 1e4,
        peak_shear_stress_pa: 1e4,
    }];
    assert!(fit_envelope(one, DEFAULT_SIGMA_C_PA).is_none());
}
