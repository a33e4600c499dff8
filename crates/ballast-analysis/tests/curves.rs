//! Curve analysis: peak, residual, dilatancy angle and stress–dilatancy on synthetic curves.

use std::path::Path;

use ballast_analysis::curves::stress_ratio_at;
use ballast_analysis::{analyze_curve, CurveOptions};
use ballast_core::CurvePoint;

fn curve(n: usize, tau: impl Fn(f64) -> f64, dilation: impl Fn(f64) -> f64) -> Vec<CurvePoint> {
    (0..=n)
        .map(|k| {
            let es = 10.0 * k as f64 / n as f64;
            CurvePoint {
                shear_displacement_mm: es * 6.0,
                shear_strain_percent: es,
                shear_stress_kpa: tau(es),
                normal_stress_kpa: 50.0,
                vertical_displacement_mm: dilation(es) * 5.0,
                vertical_strain_percent: dilation(es),
            }
        })
        .collect()
}

#[test]
fn peak_residual_and_linear_dilation() {
    // τ rises to 80 kPa at 6 % then falls to 60 kPa; dilation at a constant rate 0.25
    let c = curve(
        200,
        |e| {
            if e <= 6.0 {
                80.0 * e / 6.0
            } else {
                80.0 - 5.0 * (e - 6.0)
            }
        },
        |e| 0.25 * e - 0.5,
    );
    let a = analyze_curve(&c, &CurveOptions::default(), Path::new("curve.csv")).unwrap();
    assert!((a.peak_shear_stress_kpa - 80.0).abs() < 1e-9);
    assert!((a.shear_strain_at_peak_percent - 6.0).abs() < 1e-9);
    assert!((a.peak_stress_ratio - 1.6).abs() < 1e-12);
    // residual: mean over the last 10 % of strain (9–10 %): 80 − 5·(3.5) = 62.5
    assert!(
        (a.residual_shear_stress_kpa - 62.5).abs() < 1e-9,
        "{}",
        a.residual_shear_stress_kpa
    );
    assert!((a.peak_dilatancy_angle_deg - 0.25f64.atan().to_degrees()).abs() < 1e-9);
    assert!(
        (a.max_dilation_percent - 2.0).abs() < 1e-12
            && (a.max_compression_percent - 0.5).abs() < 1e-12
    );
    for d in &a.stress_dilatancy {
        assert!((d.dilatancy_ratio - 1.25).abs() < 1e-9);
    }
}

#[test]
fn stress_dilatancy_polynomial_is_recovered() {
    // dilation ε_d = α ε_s²/2: the dilation rate is α ε_s, exact for a centred window
    let alpha = 0.04;
    let (c0, c1, c2) = (0.3, 0.9, -0.2);
    let ratio = |es: f64| {
        let d = 1.0 + alpha * es;
        c0 + c1 * d + c2 * d * d
    };
    let c = curve(400, |e| 50.0 * ratio(e), |e| 0.5 * alpha * e * e);
    let opts = CurveOptions {
        slope_window_percent: 0.5,
        ..Default::default()
    };
    let a = analyze_curve(&c, &opts, Path::new("curve.csv")).unwrap();
    // interior points (window inside the curve) have the exact rate
    let interior: Vec<_> = a
        .stress_dilatancy
        .iter()
        .filter(|d| d.shear_strain_percent > 0.3 && d.shear_strain_percent < 9.7)
        .collect();
    assert!(interior.len() > 300);
    for d in &interior {
        assert!(
            (d.dilation_rate - alpha * d.shear_strain_percent).abs() < 1e-9,
            "{d:?}"
        );
    }
    let x: Vec<f64> = interior.iter().map(|d| d.dilatancy_ratio).collect();
    let y: Vec<f64> = interior.iter().map(|d| d.stress_ratio).collect();
    let p = ballast_analysis::fit::fit_polynomial(&x, &y, 2).unwrap();
    for (got, want) in p.coefficients.iter().zip([c0, c1, c2]) {
        assert!((got - want).abs() < 1e-6, "{:?}", p.coefficients);
    }
    let whole = a.stress_dilatancy_fit.unwrap();
    assert!(whole.r_squared > 0.99, "{whole:?}");
}

#[test]
fn curve_stress_ratio_is_interpolated() {
    let c = curve(10, |e| 10.0 * e, |_| 0.0);
    // at 9 mm shear displacement: strain 1.5 %, τ = 15 kPa, σn = 50 kPa
    assert!((stress_ratio_at(&c, 9.0).unwrap() - 0.3).abs() < 1e-12);
    assert!((stress_ratio_at(&c, 1e9).unwrap() - 2.0).abs() < 1e-12);
    assert!(
        analyze_curve(&c[..2], &CurveOptions::default(), Path::new("x/curve.csv"))
            .unwrap_err()
            .to_string()
            .contains("x/curve.csv")
    );
}
