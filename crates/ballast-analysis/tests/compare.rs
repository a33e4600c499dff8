//! `compare_runs` / `analyze_compare` on synthetic runs: band means and their differences from
//! the first run, peaks, labels from `summary.json`, the files written, and clear errors.

use std::path::{Path, PathBuf};

use ballast_analysis::{analyze_compare, compare_runs, AnalyzeOptions};
use ballast_core::curve::write_curve_csv;
use ballast_core::CurvePoint;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ballast-compare-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A run to 4 % shear strain in rows of 0.1 %: τ = `tau_a` kPa below 2 %, `tau_b` above, one
/// spike of `spike` kPa at 3 %; dilation `rate`·ε.
fn write_run(d: &Path, tau_a: f64, tau_b: f64, spike: f64, rate: f64) {
    let curve: Vec<CurvePoint> = (1..=40)
        .map(|k| {
            let e = k as f64 * 0.1;
            CurvePoint {
                shear_displacement_mm: 3.0 * e,
                shear_strain_percent: e,
                shear_stress_kpa: if k == 30 {
                    spike
                } else if e < 2.0 - 1e-9 {
                    tau_a
                } else {
                    tau_b
                },
                normal_stress_kpa: 51.0,
                vertical_displacement_mm: 2.0 * rate * e,
                vertical_strain_percent: rate * e,
            }
        })
        .collect();
    write_curve_csv(&d.join("curve.csv"), &curve).unwrap();
}

#[test]
fn bands_and_peaks_are_compared_with_the_first_run() {
    let root = dir("two");
    let (fast, slow) = (root.join("fast"), root.join("slow"));
    for d in [&fast, &slow] {
        std::fs::create_dir_all(d).unwrap();
    }
    write_run(&fast, 20.0, 50.0, 80.0, 0.5);
    // The slower run: 10 % weaker below 2 %, 20 % weaker above, a lower spike, less dilation.
    write_run(&slow, 18.0, 40.0, 60.0, 0.25);
    std::fs::write(
        slow.join("summary.json"),
        r#"{"shear_velocity_m_s": 0.1, "time_step_s": 9.8e-7, "inertial_number": 2.5e-3, "local_damping": 0.7, "damping_ratio": 0.3, "moving_half": "upper", "local_damping_frame": "box-halves"}"#,
    )
    .unwrap();
    let runs = compare_runs(&[fast.clone(), slow.clone()], 2.0).unwrap();
    assert_eq!(runs.len(), 2);
    let (a, b) = (&runs[0], &runs[1]);
    // The first run is the reference: no differences of its own, and no summary to read.
    assert_eq!(a.run, "fast");
    assert_eq!(a.label(), "fast");
    assert!(a.bands.iter().all(|x| x.difference_percent.is_none()));
    assert_eq!(a.peak_difference_percent, 0.0);
    assert_eq!(
        b.label(),
        "slow (0.1 m/s, Δt 9.80e-7 s, α 0.7 against the box halves, ζ 0.3, upper half moves)"
    );
    assert_eq!(b.inertial_number, Some(2.5e-3));
    // Bands [0, 2) and [2, 4): the second holds the 3 % spike, one row of 20.
    assert_eq!(a.bands.len(), 2);
    let mean_b = |tau: f64, spike: f64| (19.0 * tau + spike) / 20.0;
    assert!((a.bands[1].shear_stress_kpa - mean_b(50.0, 80.0)).abs() < 1e-9);
    let d0 = b.bands[0].difference_percent.unwrap();
    let d1 = b.bands[1].difference_percent.unwrap();
    assert!((d0 + 10.0).abs() < 1e-9, "{d0}");
    let expected = 100.0 * (mean_b(40.0, 60.0) - mean_b(50.0, 80.0)) / mean_b(50.0, 80.0);
    assert!((d1 - expected).abs() < 1e-9, "{d1} vs {expected}");
    // Peaks: the spikes, at 3 %.
    assert_eq!(a.peak_shear_stress_kpa, 80.0);
    assert!((a.shear_strain_at_peak_percent - 3.0).abs() < 1e-9);
    assert!((b.peak_difference_percent + 25.0).abs() < 1e-9);
    assert!((a.max_dilation_percent - 2.0).abs() < 1e-9);
    assert!((b.max_dilation_percent - 1.0).abs() < 1e-9);
    assert!((b.normal_stress_kpa - 51.0).abs() < 1e-9);

    // What `shear analyze compare` writes: a CSV row per run and band.
    let out = root.join("out");
    let opts = AnalyzeOptions {
        pictures: false,
        ..AnalyzeOptions::default()
    };
    let (_, written) = analyze_compare(&[fast, slow], &out, 2.0, &opts).unwrap();
    assert_eq!(written.len(), 2);
    let csv = std::fs::read_to_string(out.join("compare.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 4);
    assert!(lines[0].ends_with("from_percent,to_percent,shear_stress_kpa,difference_percent"));
    assert!(lines[1].starts_with("fast,,,,,,"), "{}", lines[1]);
    assert!(lines[1].ends_with(",0,2,20.0000,"), "{}", lines[1]);
    assert!(
        lines[3].starts_with("slow,1e-1,9.8e-7,2.5e-3,0.7,0.3,"),
        "{}",
        lines[3]
    );
    assert!(lines[3].ends_with(",-10.000"), "{}", lines[3]);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("compare.json")).unwrap()).unwrap();
    assert_eq!(json[1]["bands"][0]["shear_stress_kpa"], 18.0);
}

#[test]
fn bad_comparisons_are_named() {
    let root = dir("bad");
    let run = root.join("run");
    std::fs::create_dir_all(&run).unwrap();
    write_run(&run, 10.0, 10.0, 10.0, 0.1);
    let err = compare_runs(std::slice::from_ref(&run), 2.0).unwrap_err();
    assert!(err.to_string().contains("at least two runs"), "{err}");
    let missing = root.join("missing");
    let err = compare_runs(&[run.clone(), missing.clone()], 2.0).unwrap_err();
    assert!(
        err.to_string().contains(&missing.display().to_string())
            && err.to_string().contains("no such run directory"),
        "{err}"
    );
    // A run directory without its curve names the file it lacks.
    std::fs::create_dir_all(&missing).unwrap();
    let err = compare_runs(&[run.clone(), missing.clone()], 2.0).unwrap_err();
    assert!(
        err.to_string()
            .contains(&missing.join("curve.csv").display().to_string()),
        "{err}"
    );
    for w in [0.0, -1.0, f64::NAN] {
        let err = compare_runs(&[run.clone(), run.clone()], w).unwrap_err();
        assert!(err.to_string().contains("band width"), "{err}");
    }
    std::fs::write(run.join("summary.json"), "{ not json").unwrap();
    let err = compare_runs(&[run.clone(), run.clone()], 2.0).unwrap_err();
    assert!(err.to_string().contains("summary.json"), "{err}");
}
