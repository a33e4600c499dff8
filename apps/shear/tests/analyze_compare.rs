//! `shear analyze compare`: two runs side by side from the command line, the band
//! differences printed, and a bad band width refused with the option's name.

mod common;

use std::path::Path;

use ballast_core::curve::write_curve_csv;
use ballast_core::CurvePoint;

/// A run to 4 % strain with τ = `tau` kPa throughout.
fn write_run(d: &Path, tau: f64) {
    std::fs::create_dir_all(d).unwrap();
    let curve: Vec<CurvePoint> = (1..=40)
        .map(|k| CurvePoint {
            shear_strain_percent: k as f64 * 0.1,
            shear_stress_kpa: tau,
            normal_stress_kpa: 51.0,
            ..Default::default()
        })
        .collect();
    write_curve_csv(&d.join("curve.csv"), &curve).unwrap();
}

#[test]
fn compare_prints_band_differences_and_refuses_a_bad_band() {
    let root = std::env::temp_dir().join(format!("ballast_compare_cli_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    let (a, b, out) = (root.join("a"), root.join("b"), root.join("out"));
    write_run(&a, 50.0);
    write_run(&b, 40.0);
    let (a, b, out) = (
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        out.to_str().unwrap(),
    );
    let (ok, stdout, stderr) =
        common::shear(&["analyze", "compare", a, b, "--out", out, "--no-pictures"]);
    assert!(ok, "{stderr}");
    // Both bands of the second run are 20 % below the first's.
    assert_eq!(stdout.matches("40.0 (-20.0 %)").count(), 2, "{stdout}");
    assert!(stdout.contains("(-20.0 %) at"), "{stdout}");
    assert!(Path::new(out).join("compare.csv").is_file());

    let (ok, _, stderr) = common::shear(&[
        "analyze",
        "compare",
        a,
        b,
        "--out",
        out,
        "--band-percent",
        "0",
    ]);
    assert!(!ok);
    assert!(stderr.contains("--band-percent"), "{stderr}");
    let (ok, _, stderr) = common::shear(&["analyze", "compare", a, "--out", out]);
    assert!(!ok);
    assert!(stderr.contains("at least two runs"), "{stderr}");
}
