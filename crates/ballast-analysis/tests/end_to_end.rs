//! `analyze_path` and `analyze_envelope` on a small synthetic run: every promised file is
//! written and `micromechanics.json` carries what the issue lists.

mod common;

use std::path::{Path, PathBuf};

use ballast_analysis::{analyze_envelope, analyze_path, AnalyzeOptions};
use ballast_core::curve::write_curve_csv;
use ballast_core::snapshot::{write_bodies_csv, write_contacts_csv};
use ballast_core::{BodyKind, ContactRecord, CurvePoint, Rng, Vec3};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "ballast-analysis-e2e-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A cubic lattice of clumps 40 mm apart with neighbour contacts, shifted by `shift(z)` in x.
fn write_lattice(d: &Path, shift: impl Fn(f64) -> f64, rng: &mut Rng) {
    let n = 6;
    let idx = |i: usize, j: usize, k: usize| (i * n + j) * n + k;
    let mut bodies = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let z = 0.02 + 0.04 * k as f64;
                let kind = if (i + j + k) % 7 == 0 {
                    BodyKind::Fine
                } else {
                    BodyKind::Clump
                };
                let mut b = common::body(
                    idx(i, j, k),
                    kind,
                    [0.02 + 0.04 * i as f64 + shift(z), 0.02 + 0.04 * j as f64, z],
                );
                b.orientation = rng.unit_quaternion();
                b.velocity_m_s = Vec3::new(shift(z), 0.0, 0.0);
                bodies.push(b);
            }
        }
    }
    let mut contacts = Vec::new();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                for (di, dj, dk) in [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1)] {
                    let (a, b, c) = (i + di, j + dj, k + dk);
                    if a < n && b < n && c < n {
                        let (p, q) = (&bodies[idx(i, j, k)], &bodies[idx(a, b, c)]);
                        let nrm = (q.position_m - p.position_m).normalize();
                        contacts.push(ContactRecord {
                            i: p.id,
                            j: Some(q.id),
                            wall: None,
                            point_m: 0.5 * (p.position_m + q.position_m),
                            normal: nrm,
                            normal_force_n: 10.0 + 50.0 * nrm.z.abs() + rng.uniform(),
                            tangential_force_n: Vec3::zeros(),
                        });
                    }
                }
                if k == 0 {
                    contacts.push(common::wall_contact(idx(i, j, k), 0));
                }
            }
        }
    }
    std::fs::create_dir_all(d).unwrap();
    write_bodies_csv(&d.join("bodies.csv"), &bodies).unwrap();
    write_contacts_csv(&d.join("contacts.csv"), &contacts).unwrap();
}

fn write_curve(d: &Path, normal_kpa: f64, peak_kpa: f64) {
    let pts: Vec<CurvePoint> = (0..=100)
        .map(|k| {
            let e = 0.1 * k as f64;
            CurvePoint {
                shear_displacement_mm: 6.0 * e,
                shear_strain_percent: e,
                shear_stress_kpa: peak_kpa * (e / 8.0) * (2.0 - e / 8.0),
                normal_stress_kpa: normal_kpa,
                vertical_displacement_mm: 0.0,
                vertical_strain_percent: 0.02 * e * e - 0.1 * e,
            }
        })
        .collect();
    write_curve_csv(&d.join("curve.csv"), &pts).unwrap();
}

#[test]
fn run_directory_is_analysed() {
    let run = dir("run");
    let mut rng = Rng::new(5);
    write_lattice(&run.join("states/step2"), |_| 0.0, &mut rng);
    write_lattice(
        &run.join("states/step10"),
        |z| if z > 0.12 { 0.01 } else { 0.0 },
        &mut rng,
    );
    std::fs::write(
        run.join("states/step10/state.json"),
        r#"{"shear_displacement_mm": 30.0}"#,
    )
    .unwrap();
    write_curve(&run, 55.0, 70.0);
    let out = run.join("out");
    let written = analyze_path(&run, &out, &AnalyzeOptions::default()).unwrap();
    for f in [
        "curve_analysis.json",
        "stress_dilatancy.csv",
        "stress_dilatancy.svg",
        "stress_dilatancy.png",
        "evolution.csv",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    for f in [
        "micromechanics.json",
        "polar_histogram.csv",
        "depth_profile.csv",
        "section.csv",
        "kinematics.json",
        "rose.svg",
        "rose.png",
        "force_chains.svg",
        "force_chains.png",
        "depth_profile.svg",
        "depth_profile.png",
        "displacement.svg",
        "displacement.png",
        "rotation_histogram.csv",
        "rotation_histogram.svg",
        "rotation_histogram.png",
    ] {
        assert!(out.join("states/step10").join(f).is_file(), "step10/{f}");
    }
    assert!(out.join("states/step2/velocity.svg").is_file());
    assert!(written.len() > 30);
    let m: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("states/step10/micromechanics.json")).unwrap(),
    )
    .unwrap();
    for key in [
        "contacts",
        "coordination_number",
        "mechanical_coordination_number",
        "mean_contact_force_n",
        "max_contact_force_n",
        "fabric_tensor",
        "force_tensor",
        "force_principal_values",
        "beta1",
        "major_force_orientation_deg",
        "rothenburg_bathurst",
        "anisotropy",
        "contact_counts",
        "stress_force_fabric",
        "polar_histogram",
        "depth_profile",
    ] {
        assert!(!m[key].is_null(), "{key}");
    }
    // lattice: 216 bodies, 3·180 + 150 = 690 body–body contacts
    assert_eq!(m["contacts"], 690);
    assert!((m["coordination_number"].as_f64().unwrap() - 2.0 * 690.0 / 216.0).abs() < 1e-12);
    assert_eq!(m["contact_counts"]["walls"], 36);
    // vertical contacts carry the most force, diagonal ones lean towards +x: θf in (45°, 90°)
    let theta_f = m["major_force_orientation_deg"].as_f64().unwrap();
    assert!(theta_f > 45.0 && theta_f < 90.0, "{theta_f}");
    // the curve ratio at 30 mm (5 % strain) was looked up: τ = 70·(5/8)(2 − 5/8) kPa over 55 kPa
    let want = 70.0 * (5.0 / 8.0) * (2.0 - 5.0 / 8.0) / 55.0;
    assert!(
        (m["stress_force_fabric"]["curve_stress_ratio"]
            .as_f64()
            .unwrap()
            - want)
            .abs()
            < 1e-6
    );
    let k: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("states/step10/kinematics.json")).unwrap(),
    )
    .unwrap();
    assert!(
        (k["shear_band"]["z_m"].as_f64().unwrap() - 0.12).abs() < 0.021,
        "{k}"
    );
    let c: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("curve_analysis.json")).unwrap())
            .unwrap();
    assert!((c["peak_shear_stress_kpa"].as_f64().unwrap() - 70.0).abs() < 1e-9);
}

#[test]
fn envelope_over_runs() {
    let base = dir("envelope");
    let (a, b, sc): (f64, f64, f64) = (0.25, 0.7, 130e6);
    let mut runs = Vec::new();
    for s in [15.0f64, 35.0, 55.0] {
        let r = base.join(format!("sn{s}"));
        std::fs::create_dir_all(&r).unwrap();
        let peak_kpa = sc * a * (s * 1e3 / sc).powf(b) * 1e-3;
        write_curve(&r, s, peak_kpa);
        runs.push(r);
    }
    let out = base.join("out");
    let mut opts = AnalyzeOptions::default();
    opts.curve.residual_fraction = 0.5;
    let (env, _) = analyze_envelope(&runs, &out, None, &opts).unwrap();
    assert!(
        (env.a / a - 1.0).abs() < 1e-6 && (env.b - b).abs() < 1e-6,
        "{env:?}"
    );
    for f in [
        "envelope.json",
        "envelope.csv",
        "envelope.svg",
        "envelope.png",
        "curves.svg",
        "curves.png",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // The residual column: the mean τ over the second half of the strain range (0–10 %),
    // the curve's points 50..=100, for each run in the order given.
    let csv = std::fs::read_to_string(out.join("envelope.csv")).unwrap();
    let mut lines = csv.lines();
    assert!(lines
        .next()
        .unwrap()
        .ends_with(",residual_shear_stress_kpa"));
    for (line, s) in lines.zip([15.0f64, 35.0, 55.0]) {
        let peak_kpa = sc * a * (s * 1e3 / sc).powf(b) * 1e-3;
        let tau = |k: u32| {
            let e = 0.1 * k as f64;
            peak_kpa * (e / 8.0) * (2.0 - e / 8.0)
        };
        let expected = (50..=100).map(tau).sum::<f64>() / 51.0;
        let got: f64 = line.rsplit(',').next().unwrap().parse().unwrap();
        assert!(
            (got - expected).abs() < 1e-5,
            "{line}: {got} against {expected}"
        );
        // below the peak, above the end: neither the peak nor the last point
        assert!(got < peak_kpa && got > tau(100), "{line}");
    }
    // The curves side by side: a line per run in each of the two panels.
    let svg = std::fs::read_to_string(out.join("curves.svg")).unwrap();
    assert!(
        svg.matches("<polyline").count() >= 2 * runs.len(),
        "{} lines",
        svg.matches("<polyline").count()
    );
    for run in ["sn15", "sn35", "sn55"] {
        assert!(
            !ballast_analysis::plots::text_available() || svg.contains(run),
            "no legend entry for {run}"
        );
    }
}

#[test]
fn pictures_draw_without_text() {
    let d = dir("notext");
    let mut rng = Rng::new(1);
    write_lattice(&d.join("s"), |_| 0.0, &mut rng);
    let state = ballast_analysis::read_state(&d.join("s")).unwrap();
    let fig = ballast_analysis::plots::ForceChainFigure {
        state: &state,
        above_mean_only: true,
    };
    ballast_analysis::plots::save(&fig, &d.join("chains"), false).unwrap();
    let svg = std::fs::read_to_string(d.join("chains.svg")).unwrap();
    assert!(svg.contains("<polygon") && !svg.contains("<text"));
}
