//! `analyze_series` on synthetic runs: values come from each run's summary and state, runs are
//! grouped by fouling model and normal stress with the fresh run starting every line, and a
//! missing summary is an error naming the file.

mod common;

use std::path::{Path, PathBuf};

use ballast_analysis::{analyze_series, group_series, read_series, AnalyzeOptions};
use ballast_core::snapshot::{write_bodies_csv, write_contacts_csv};
use ballast_core::{BodyKind, Vec3};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("ballast-series-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A run: two ballast bodies and `fines` fines in a chain, the largest force `max_n`.
fn write_run(d: &Path, summary: serde_json::Value, fines: usize, max_n: f64) {
    let s = d.join("states/strain_10pct");
    std::fs::create_dir_all(&s).unwrap();
    let mut bodies = vec![
        common::body(0, BodyKind::Clump, [0.0, 0.0, 0.0]),
        common::body(1, BodyKind::Clump, [0.04, 0.0, 0.0]),
    ];
    let mut contacts = vec![common::contact(0, 1, Vec3::x(), max_n)];
    for k in 0..fines {
        bodies.push(common::body(
            2 + k,
            BodyKind::Fine,
            [0.0, 0.0, 0.01 * (k + 1) as f64],
        ));
        contacts.push(common::contact(1 + k, 2 + k, Vec3::z(), 0.5 * max_n));
    }
    write_bodies_csv(&s.join("bodies.csv"), &bodies).unwrap();
    write_contacts_csv(&s.join("contacts.csv"), &contacts).unwrap();
    std::fs::write(d.join("summary.json"), summary.to_string()).unwrap();
}

fn summary(fouling: Option<&str>, vci: Option<f64>, sn: f64, peak: f64) -> serde_json::Value {
    serde_json::json!({
        "fouling": fouling, "vci_percent": vci, "normal_stress_kpa": sn,
        "peak_shear_stress_kpa": peak, "peak_stress_ratio": peak / sn,
        "max_dilation_percent": 3.0, "broken_bonds": null,
    })
}

/// Name, fouling, VCI, σn, peak, fines, largest force.
type RunSpec = (
    &'static str,
    Option<&'static str>,
    Option<f64>,
    f64,
    f64,
    usize,
    f64,
);

#[test]
fn series_reads_runs_and_groups_them_by_model_and_stress() {
    let base = dir("groups");
    let specs: [RunSpec; 6] = [
        (
            "coal_40_51",
            Some("fines-coal"),
            Some(40.0),
            51.0,
            80.0,
            3,
            200.0,
        ),
        ("fresh_51", None, None, 51.0, 100.0, 0, 400.0),
        (
            "coal_20_51",
            Some("fines-coal"),
            Some(20.0),
            51.0,
            90.0,
            2,
            300.0,
        ),
        (
            "mu_40_51",
            Some("reduced-friction"),
            Some(40.0),
            51.0,
            85.0,
            0,
            350.0,
        ),
        (
            "coal_40_27",
            Some("fines-coal"),
            Some(40.0),
            27.0,
            40.0,
            3,
            100.0,
        ),
        ("fresh_27", None, None, 27.0, 50.0, 0, 150.0),
    ];
    let mut runs = Vec::new();
    for (name, f, v, sn, peak, fines, max_n) in specs {
        let d = base.join(name);
        write_run(&d, summary(f, v, sn, peak), fines, max_n);
        runs.push(d);
    }
    let series = read_series(&runs, "strain_10pct").unwrap();
    let coal = &series[0];
    assert_eq!(
        (coal.fouling.as_str(), coal.vci_percent),
        ("fines-coal", 40.0)
    );
    assert_eq!((coal.contacts, coal.ballast_contacts), (4, 1));
    assert_eq!(coal.max_contact_force_n, 200.0);
    assert_eq!(series[1].fouling, "fresh");
    assert_eq!(series[1].vci_percent, 0.0);
    let groups = group_series(&series);
    let lines: Vec<(String, f64, Vec<usize>)> = groups
        .iter()
        .map(|g| (g.fouling.clone(), g.normal_stress_kpa, g.runs.clone()))
        .collect();
    assert_eq!(
        lines,
        vec![
            ("fines-coal".into(), 27.0, vec![5, 4]),
            ("fines-coal".into(), 51.0, vec![1, 2, 0]),
            ("reduced-friction".into(), 51.0, vec![1, 3]),
        ]
    );
    let out = base.join("out");
    let (_, written) =
        analyze_series(&runs, &out, "strain_10pct", &AnalyzeOptions::default()).unwrap();
    for f in ["series.json", "series.csv", "series.svg", "series.png"] {
        assert!(written.contains(&out.join(f)), "{f} not written");
    }
    let csv = std::fs::read_to_string(out.join("series.csv")).unwrap();
    assert_eq!(csv.lines().count(), 7);
    assert!(csv
        .lines()
        .nth(1)
        .unwrap()
        .starts_with("coal_40_51,fines-coal,40.000,51.000,80.000"));
}

#[test]
fn series_names_the_missing_summary() {
    let base = dir("missing");
    let d = base.join("run");
    write_run(&d, summary(None, None, 51.0, 100.0), 0, 10.0);
    std::fs::remove_file(d.join("summary.json")).unwrap();
    let e = read_series(std::slice::from_ref(&d), "strain_10pct")
        .unwrap_err()
        .to_string();
    assert!(e.contains("summary.json"), "{e}");
    write_run(&d, serde_json::json!({"normal_stress_kpa": 51.0}), 0, 10.0);
    let e = read_series(&[d], "strain_10pct").unwrap_err().to_string();
    assert!(e.contains("peak_shear_stress_kpa"), "{e}");
}

/// A fouled run's summary with its fines' constants.
fn fines_summary(
    preset: &str,
    vci: f64,
    peak: f64,
    kn: f64,
    w: f64,
    mu_r: f64,
) -> serde_json::Value {
    let mut s = summary(Some(preset), Some(vci), 51.0, peak);
    let m = s.as_object_mut().unwrap();
    m.insert("fines_friction".into(), 0.2.into());
    m.insert("fines_kn_n_m".into(), kn.into());
    m.insert("fines_adhesion_j_m2".into(), w.into());
    m.insert("fines_rolling_friction".into(), mu_r.into());
    s
}

#[test]
fn runs_whose_fines_differ_are_separate_lines() {
    let base = dir("variants");
    let runs: Vec<(&str, serde_json::Value)> = vec![
        ("fresh_51", summary(None, None, 51.0, 100.0)),
        (
            "clay_stiff_20",
            fines_summary("fines-clay", 20.0, 90.0, 12700.0, 18.0, 0.0),
        ),
        (
            "clay_soft_20",
            fines_summary("fines-clay", 20.0, 95.0, 5080.0, 18.0, 0.0),
        ),
        (
            "clay_soft_40",
            fines_summary("fines-clay", 40.0, 85.0, 5080.0, 18.0, 0.0),
        ),
        (
            "coal_20",
            fines_summary("fines-coal", 20.0, 92.0, 12700.0, 0.0, 0.3),
        ),
    ];
    let mut dirs = Vec::new();
    for (name, s) in runs {
        let d = base.join(name);
        write_run(&d, s, 1, 100.0);
        dirs.push(d);
    }
    let series = read_series(&dirs, "strain_10pct").unwrap();
    assert_eq!(series[0].fines_variant, "", "fresh ballast has no fines");
    assert_eq!(series[2].fines_variant, "μ 0.2; kn 5080 N/m; w 18 J/m²");
    // No adhesion is not written; a rolling friction is.
    assert_eq!(series[4].fines_variant, "μ 0.2; kn 12700 N/m; μr 0.3");
    let lines: Vec<(String, String, Vec<usize>)> = group_series(&series)
        .iter()
        .map(|g| (g.fouling.clone(), g.fines_variant.clone(), g.runs.clone()))
        .collect();
    // The two clays are two lines, each starting at the fresh run: merged, the stiff clay's
    // point would sit beside the soft one's at VCI 20 % on one line.
    assert_eq!(
        lines,
        vec![
            (
                "fines-clay".into(),
                "μ 0.2; kn 12700 N/m; w 18 J/m²".into(),
                vec![0, 1]
            ),
            (
                "fines-clay".into(),
                "μ 0.2; kn 5080 N/m; w 18 J/m²".into(),
                vec![0, 2, 3]
            ),
            (
                "fines-coal".into(),
                "μ 0.2; kn 12700 N/m; μr 0.3".into(),
                vec![0, 4]
            ),
        ]
    );
    let out = base.join("out");
    analyze_series(&dirs, &out, "strain_10pct", &AnalyzeOptions::default()).unwrap();
    let csv = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let head = csv.lines().next().unwrap();
    assert!(head.ends_with(",fines_variant"), "{head}");
    assert!(
        csv.lines()
            .nth(3)
            .unwrap()
            .ends_with(",μ 0.2; kn 5080 N/m; w 18 J/m²"),
        "{csv}"
    );
}
