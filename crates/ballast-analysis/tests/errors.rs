//! Bad input reaches the user as an error naming file and line, through the entry points.

use std::path::{Path, PathBuf};

use ballast_analysis::{analyze_envelope, analyze_path, read_state, AnalyzeOptions};
use ballast_core::snapshot::{BODIES_HEADER, CONTACTS_HEADER};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "ballast-analysis-errors-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

const BODY: &str = "0,clump,ballast,0,0,0.1,1,0,0,0,0,0,0,0,0,0,1e-4";
const BODY1: &str = "1,clump,ballast,0,0,0.2,1,0,0,0,0,0,0,0,0,0,1e-4";

fn write_state(d: &Path, bodies: &str, contacts: &str) {
    std::fs::write(
        d.join("bodies.csv"),
        format!("{}\n{bodies}\n", BODIES_HEADER.join(",")),
    )
    .unwrap();
    std::fs::write(
        d.join("contacts.csv"),
        format!("{}\n{contacts}\n", CONTACTS_HEADER.join(",")),
    )
    .unwrap();
}

fn err(d: &Path) -> String {
    let e1 = read_state(d).unwrap_err().to_string();
    let e2 = analyze_path(d, &d.join("out"), &AnalyzeOptions::default())
        .unwrap_err()
        .to_string();
    assert_eq!(e1, e2);
    e1
}

#[test]
fn missing_column() {
    let d = dir("missing");
    write_state(
        &d,
        &format!("{BODY}\n{BODY1}"),
        "0,1,-1,0,0,0.15,0,0,1,10,0,0,0",
    );
    std::fs::write(d.join("contacts.csv"), "i,j,wall,cx_m\n0,1,-1,0\n").unwrap();
    let e = err(&d);
    assert!(
        e.contains("contacts.csv:1") && e.contains("missing column 'cy_m'"),
        "{e}"
    );
}

#[test]
fn non_numeric_value() {
    let d = dir("nonnumeric");
    write_state(
        &d,
        &format!("{BODY}\n{BODY1}"),
        "0,1,-1,0,0,0.15,0,0,1,ten,0,0,0",
    );
    let e = err(&d);
    assert!(
        e.contains("contacts.csv:2") && e.contains("fn_n") && e.contains("ten"),
        "{e}"
    );
}

#[test]
fn unknown_body() {
    let d = dir("unknown");
    write_state(
        &d,
        &format!("{BODY}\n{BODY1}"),
        "0,1,-1,0,0,0.15,0,0,1,10,0,0,0\n1,7,-1,0,0,0.15,0,0,1,10,0,0,0",
    );
    let e = err(&d);
    assert!(
        e.contains("contacts.csv:3") && e.contains("unknown body 7"),
        "{e}"
    );
}

#[test]
fn bad_curve_and_bad_run_dir() {
    let d = dir("curve");
    std::fs::write(d.join("curve.csv"), "shear_displacement_mm,shear_strain_percent,shear_stress_kpa,normal_stress_kpa,vertical_displacement_mm,vertical_strain_percent\n0,0,0,50,0,0\n1,0.2,x,50,0,0\n").unwrap();
    let e = analyze_path(&d, &d.join("out"), &AnalyzeOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("curve.csv:3") && e.contains("shear_stress_kpa"),
        "{e}"
    );
    let e = analyze_envelope(
        std::slice::from_ref(&d),
        &d.join("out"),
        None,
        &AnalyzeOptions::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("curve.csv:3"), "{e}");
    let empty = dir("empty");
    let e = analyze_path(&empty, &empty.join("out"), &AnalyzeOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("neither a state directory"), "{e}");
}
