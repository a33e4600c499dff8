//! `shear run` end to end on a small scene: the files and their columns.

use std::path::Path;
use std::process::{Command, Output};

mod common;

/// `shear run` with `args`, writing into `out`.
fn shear_run(args: &[&str], out: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shear"))
        .arg("run")
        .args(args)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn run_writes_curve_summary_and_states() {
    let (dir, scene) = common::small_scene("run_test");
    let out = dir.join("out");
    let st = shear_run(&[scene.to_str().unwrap(), "--normal-stress", "51kPa"], &out);
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let curve = std::fs::read_to_string(out.join("curve.csv")).unwrap();
    assert_eq!(
        curve.lines().next().unwrap(),
        "shear_displacement_mm,shear_strain_percent,shear_stress_kpa,normal_stress_kpa,vertical_displacement_mm,vertical_strain_percent"
    );
    assert!(curve.lines().count() > 5);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for k in [
        "peak_shear_stress_kpa",
        "shear_strain_at_peak_percent",
        "max_dilation_percent",
        "peak_stress_ratio",
        "porosity",
        "clumps",
        "spheres",
        "steps",
        "time_step_s",
        "wall_seconds",
        "inertial_number",
        "consolidation_creep_m_s",
        "normal_stress_kpa",
    ] {
        assert!(s.get(k).is_some(), "summary.json lacks {k}");
    }
    assert!((s["normal_stress_kpa"].as_f64().unwrap() - 51.0).abs() < 1e-9);
    // The sphere unions fill less than the rocks: their solid fraction over the true one is
    // the volume-weighted coverage of the templates, 0.808–0.897 for ballast9.
    let (n, n_union) = (
        s["porosity"].as_f64().unwrap(),
        s["porosity_sphere_union"].as_f64().unwrap(),
    );
    let coverage = (1.0 - n_union) / (1.0 - n);
    assert!((0.808..0.897).contains(&coverage), "{n} {n_union}");
    for label in ["strain_00pct", "end"] {
        let d = out.join("states").join(label);
        for f in ["bodies.csv", "contacts.csv", "state.json"] {
            assert!(d.join(f).is_file(), "{}", d.join(f).display());
        }
    }
    // The picture: the τ–ε and εv–ε lines of this run, one per panel.
    let svg = std::fs::read_to_string(out.join("curve.svg")).unwrap();
    assert!(svg.matches("<polyline").count() >= 2, "{svg:.200}");
    assert!(out.join("curve.png").is_file());
    assert!(out.join("specimen.json").is_file());
    // A bad field is named.
    std::fs::write(
        &scene,
        std::fs::read_to_string(&scene)
            .unwrap()
            .replace("[walls]\n", "[walls]\nstiffness = 1\n"),
    )
    .unwrap();
    let st = shear_run(&[scene.to_str().unwrap()], &out);
    assert!(!st.status.success());
    assert!(String::from_utf8_lossy(&st.stderr).contains("stiffness"));
    // A ballast rolling friction below zero is named with its material.
    std::fs::write(
        &scene,
        std::fs::read_to_string(&scene)
            .unwrap()
            .replace("[walls]\nstiffness = 1\n", "[walls]\n")
            .replace("[ballast]\n", "[ballast]\nrolling_friction = -0.1\n"),
    )
    .unwrap();
    let st = shear_run(&[scene.to_str().unwrap()], &out);
    assert!(!st.status.success());
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(
        err.contains("rolling_friction") && err.contains("ballast"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn rate_check_shears_one_consolidated_specimen_at_two_rates() {
    let (dir, scene) = common::small_scene("rate_check_test");
    let out = dir.join("out");
    let st = shear_run(
        &[
            scene.to_str().unwrap(),
            "--rate-check",
            "--realizations",
            "2",
        ],
        &out,
    );
    let err = String::from_utf8_lossy(&st.stderr);
    assert!(st.status.success(), "{err}");
    // One consolidation, shared: the half-rate runs and the second realization start from
    // the same state.
    assert_eq!(err.matches("consolidated under").count(), 1, "{err}");
    assert_eq!(err.matches("held 500 steps longer").count(), 1, "{err}");
    let read = |p: std::path::PathBuf| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
    };
    let (full, half) = (
        read(out.join("summary.json")),
        read(out.join("half_rate").join("summary.json")),
    );
    assert_eq!(
        full["consolidation_creep_m_s"],
        half["consolidation_creep_m_s"]
    );
    let v = full["shear_velocity_m_s"].as_f64().unwrap();
    assert_eq!(half["shear_velocity_m_s"].as_f64().unwrap(), 0.5 * v);
    // Same consolidation: the half rate's extra steps are the fast run's shear steps.
    let (s1, s2) = (
        full["steps"].as_u64().unwrap(),
        half["steps"].as_u64().unwrap(),
    );
    let consolidation = 2 * s1 - s2;
    assert!(consolidation > 0 && consolidation < s1, "{s1} {s2}");
    let rc = read(out.join("rate_check.json"));
    let (p1, p2) = (
        rc["peak_shear_stress_kpa"].as_f64().unwrap(),
        rc["half_rate_peak_shear_stress_kpa"].as_f64().unwrap(),
    );
    assert_eq!(p1, full["peak_shear_stress_kpa"].as_f64().unwrap());
    assert_eq!(p2, half["peak_shear_stress_kpa"].as_f64().unwrap());
    let d = rc["difference_percent"].as_f64().unwrap();
    assert!((d - 100.0 * (p1 - p2) / p2).abs() < 1e-9);
    // Two realizations: the first is the run above, the second sheared in realizations/1.
    let second = read(out.join("realizations/1/summary.json"));
    let second_half = read(out.join("realizations/1/half_rate/summary.json"));
    let r = rc["realizations"].as_array().unwrap();
    assert_eq!(r.len(), 2);
    assert_eq!(r[0]["peak_shear_stress_kpa"].as_f64().unwrap(), p1);
    let (q1, q2) = (
        second["peak_shear_stress_kpa"].as_f64().unwrap(),
        second_half["peak_shear_stress_kpa"].as_f64().unwrap(),
    );
    assert_eq!(r[1]["peak_shear_stress_kpa"].as_f64().unwrap(), q1);
    assert_eq!(
        r[1]["half_rate_peak_shear_stress_kpa"].as_f64().unwrap(),
        q2
    );
    // Held 500 steps longer, the steps of the second pair exceed the first's by as many.
    assert_eq!(second["steps"].as_u64().unwrap(), s1 + 500);
    assert_eq!(second_half["steps"].as_u64().unwrap(), s2 + 500);
    let (m1, m2) = (0.5 * (p1 + q1), 0.5 * (p2 + q2));
    assert!((rc["mean_peak_shear_stress_kpa"].as_f64().unwrap() - m1).abs() < 1e-9);
    assert!((rc["half_rate_mean_peak_shear_stress_kpa"].as_f64().unwrap() - m2).abs() < 1e-9);
    let md = rc["mean_difference_percent"].as_f64().unwrap();
    assert!((md - 100.0 * (m1 - m2) / m2).abs() < 1e-9);
    let se = rc["standard_error_percent"].as_f64().unwrap();
    assert!(se >= 0.0);
    assert_eq!(
        rc["standard_error_within_3_percent"].as_bool().unwrap(),
        se <= 3.0
    );
    // With realizations the verdict is that of the means.
    assert_eq!(rc["within_3_percent"].as_bool().unwrap(), md.abs() <= 3.0);
    // Mean τ per 2 % of strain: the small test shears 2 mm of a 100 mm box, one band.
    let bands = rc["bands"].as_array().unwrap();
    assert_eq!(bands.len(), 1, "{bands:?}");
    let b = &bands[0];
    assert_eq!(b["from_percent"].as_f64().unwrap(), 0.0);
    let (t1, t2) = (
        b["shear_stress_kpa"].as_f64().unwrap(),
        b["half_rate_shear_stress_kpa"].as_f64().unwrap(),
    );
    assert!(t1 > 0.0 && t1 < p1 && t2 > 0.0 && t2 < p2, "{t1} {t2}");
    assert!((b["difference_percent"].as_f64().unwrap() - 100.0 * (t1 - t2) / t2).abs() < 1e-9);
    // The printed band: whole percent of strain, the difference to one decimal.
    let stdout = String::from_utf8_lossy(&st.stdout);
    let line = stdout
        .lines()
        .find(|l| l.starts_with("rate check, mean τ per 2 % of shear strain: "))
        .unwrap_or_else(|| panic!("no band line in {stdout}"));
    let printed = format!("0–2 % {:+.1} %", b["difference_percent"].as_f64().unwrap());
    assert!(line.ends_with(&printed), "{line} (expected … {printed})");
    // The band averaged over both realizations at each rate: the second pair's band is read
    // back from its curves.
    let second_bands = ballast_analysis::compare_runs(
        &[
            out.join("realizations/1/half_rate"),
            out.join("realizations/1"),
        ],
        2.0,
    )
    .unwrap();
    let (u2, u1) = (
        second_bands[0].bands[0].shear_stress_kpa,
        second_bands[1].bands[0].shear_stress_kpa,
    );
    let mean = &rc["mean_bands"].as_array().unwrap()[0];
    let (a1, a2) = (0.5 * (t1 + u1), 0.5 * (t2 + u2));
    assert!((mean["shear_stress_kpa"].as_f64().unwrap() - a1).abs() < 1e-9);
    assert!((mean["half_rate_shear_stress_kpa"].as_f64().unwrap() - a2).abs() < 1e-9);
    assert!((mean["difference_percent"].as_f64().unwrap() - 100.0 * (a1 - a2) / a2).abs() < 1e-9);
    // Its standard error as the peaks': two samples at each rate, sample variance (x − y)²/2.
    let var = |x: f64, y: f64| (x - y).powi(2) / 2.0;
    let se = 100.0 * ((var(t1, u1) + var(t2, u2)) / 2.0).sqrt() / a2;
    assert!((mean["standard_error_percent"].as_f64().unwrap() - se).abs() < 1e-9);
    assert!(stdout.lines().any(
        |l| l.starts_with("rate check over 2 realizations, mean τ per 2 % of shear strain: 0–2 % ")
    ));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn realizations_need_the_rate_check_and_at_least_one() {
    let out = std::env::temp_dir().join(format!("ballast_realizations_{}", std::process::id()));
    for (args, named) in [
        (vec!["--realizations", "3"], "--rate-check"),
        (
            vec!["--rate-check", "--realizations", "0"],
            "--realizations",
        ),
    ] {
        let st = shear_run(&args, &out);
        assert!(!st.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&st.stderr);
        assert!(err.contains(named), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}
