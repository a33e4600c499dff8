//! `shear run` of the fouled scene with coal fines on the small box: the fines are placed to
//! the VCI, stay in the run, and are reported; a VCI the voids cannot take fails naming the
//! largest reachable.

mod common;

#[test]
fn coal_fines_at_vci_20_are_placed_reported_and_sheared() {
    let (dir, scene) = common::small_of("fouled_coal", "direct_shear_fouled.toml");
    let out = dir.join("out");
    let (ok, stdout, stderr) = common::shear(&[
        "run",
        scene.to_str().unwrap(),
        "--fouling",
        "coal",
        "--vci",
        "20",
        // Not the preset's 0.2: the flag must reach the fines' material.
        "--fines-friction",
        "0.35",
        // Nor the preset's 1.27e4 N/m.
        "--fines-stiffness",
        "1.0e4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("fines:"), "{stdout}");
    let s = common::summary(&out);
    assert_eq!(s["fouling"], "fines-coal");
    let fines = s["fines"].as_u64().expect("summary.json lacks fines") as usize;
    let vci = s["vci_percent"]
        .as_f64()
        .expect("summary.json lacks vci_percent");
    assert!(
        (vci - 20.0).abs() <= 0.2,
        "VCI {vci} % is not within 1 % of 20 %"
    );
    assert!(fines > 1000, "{fines} fines");
    assert!(
        stderr.contains("fines at the start of shearing")
            && stderr.contains("with the ballast held")
            && stderr.contains("% of their weight"),
        "{stderr}"
    );
    assert_eq!(s["ballast_friction"].as_f64().unwrap(), 0.8, "fines keep μ");
    assert_eq!(
        s["fines_adhesion_j_m2"].as_f64(),
        Some(0.0),
        "coal fines are not adhesive"
    );
    assert!(!stderr.contains("fines adhesive"), "{stderr}");
    assert_eq!(s["fines_friction"].as_f64(), Some(0.35), "--fines-friction");
    assert_eq!(s["fines_kn_n_m"].as_f64(), Some(1.0e4), "--fines-stiffness");
    assert_eq!(
        s["fines_rolling_friction"].as_f64(),
        Some(0.0),
        "coal fines roll freely by default"
    );
    // The fines on their own step: the ratio is reported and printed.
    let ratio = s["fines_step_ratio"]
        .as_u64()
        .expect("summary.json lacks fines_step_ratio");
    assert!(ratio >= 1, "{ratio}");
    assert!(
        stderr.contains(&format!("once every {ratio} test steps")),
        "{stderr}"
    );
    // The fines are bodies of the run to its end, still inside the box.
    let bodies = std::fs::read_to_string(out.join("states/end/bodies.csv")).unwrap();
    let mut rows = bodies.lines();
    let head: Vec<&str> = rows.next().unwrap().split(',').collect();
    let (kind, z) = (
        head.iter().position(|h| *h == "kind").unwrap(),
        head.iter().position(|h| *h == "z_m").unwrap(),
    );
    let fine_z: Vec<f64> = rows
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|c| c[kind] == "fine")
        .map(|c| c[z].parse().unwrap())
        .collect();
    assert_eq!(fine_z.len(), fines);
    assert!(
        fine_z.iter().all(|&z| z > 0.0 && z < 0.07),
        "a fine left the box"
    );
    // Placed at full size (random sequential addition jams near VCI 40 % in these voids) the
    // same specimen cannot take a VCI of 100 %: the error names the largest reachable.
    let text = std::fs::read_to_string(&scene).unwrap();
    assert!(text.contains("placement_radius_factor = 0.75"));
    let full_size = dir.join("full_size.toml");
    std::fs::write(
        &full_size,
        text.replace(
            "placement_radius_factor = 0.75",
            "placement_radius_factor = 1.0",
        ),
    )
    .unwrap();
    let (ok, _, stderr) = common::shear(&[
        "run",
        full_size.to_str().unwrap(),
        "--fouling",
        "coal",
        "--vci",
        "100",
        "--specimen",
        out.join("specimen.json").to_str().unwrap(),
        "--out",
        dir.join("out100").to_str().unwrap(),
    ]);
    assert!(!ok);
    assert!(
        stderr.contains("largest reachable") && stderr.contains("vci_percent"),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
