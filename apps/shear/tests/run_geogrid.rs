//! `shear run` of the geogrid scene on the small box: the strain of every rib segment in the
//! shear direction as CSV (and picture), its maximum and the broken bonds in summary.json.

mod common;

fn column(head: &[&str], name: &str) -> usize {
    head.iter().position(|h| *h == name).unwrap()
}

#[test]
fn geogrid_run_writes_strain_field_max_strain_and_broken_bonds() {
    let (dir, scene) = common::small_of("geogrid", "direct_shear_geogrid.toml");
    let out = dir.join("out");
    let (ok, stdout, stderr) = common::shear(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(ok, "{stderr}");
    assert!(stdout.contains("broken bonds"), "{stdout}");
    let csv = std::fs::read_to_string(out.join("geogrid_strain.csv")).unwrap();
    let mut lines = csv.lines();
    let header = lines.next().unwrap();
    assert_eq!(
        header,
        "segment,rib,x_m,y_m,x_start_m,y_start_m,x_end_m,y_end_m,strain_x_percent,axial_strain_percent"
    );
    let head: Vec<&str> = header.split(',').collect();
    let (rib, ex) = (column(&head, "rib"), column(&head, "strain_x_percent"));
    // 100 mm box: 3 × 3 junction lines, 2 segments on each of 3 x-ribs and 3 y-ribs.
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 12);
    let max_x = rows
        .iter()
        .filter(|r| r[rib] == "x")
        .map(|r| r[ex].parse::<f64>().unwrap())
        .fold(f64::NEG_INFINITY, f64::max);
    let s = common::summary(&out);
    let reported = s["geogrid_max_strain_percent"]
        .as_f64()
        .expect("summary.json lacks geogrid_max_strain_percent");
    assert!((reported - max_x).abs() < 1e-9, "{reported} vs CSV {max_x}");
    assert!(
        reported > 0.0,
        "the grid did not stretch in the shear direction"
    );
    assert!(
        s["broken_bonds"].as_u64().is_some(),
        "summary.json lacks broken_bonds"
    );
    for f in ["geogrid_strain.svg", "geogrid_strain.png"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    for label in ["strain_00pct", "end"] {
        assert!(out
            .join("states")
            .join(label)
            .join("geogrid_strain.csv")
            .is_file());
    }
    // The grid is in the run: its spheres are bodies, and the clamped ones (the outer
    // junction lines in this box) stayed where they were laid, with the upper half.
    let bodies = std::fs::read_to_string(out.join("states/end/bodies.csv")).unwrap();
    let mut b = bodies.lines();
    let head: Vec<&str> = b.next().unwrap().split(',').collect();
    let (kind, x) = (column(&head, "kind"), column(&head, "x_m"));
    let grid_x: Vec<f64> = b
        .map(|l| l.split(',').collect::<Vec<_>>())
        .filter(|c| c[kind] == "grid")
        .map(|c| c[x].parse().unwrap())
        .collect();
    assert!(!grid_x.is_empty(), "no grid bodies");
    let first = grid_x[0];
    assert!(
        (first - 0.006).abs() < 1e-12,
        "clamped junction moved to x = {first}"
    );
    // The same specimen with its grid taken out: the unreinforced reference of the same ballast.
    let bare = dir.join("bare");
    let (ok, _, stderr) = common::shear(&[
        "run",
        scene.to_str().unwrap(),
        "--no-geogrid",
        "--specimen",
        out.join("specimen.json").to_str().unwrap(),
        "--out",
        bare.to_str().unwrap(),
    ]);
    assert!(ok && stderr.contains("grid is taken out"), "{stderr}");
    let sb = common::summary(&bare);
    assert!(sb["broken_bonds"].is_null(), "{sb}");
    assert_eq!(sb["clumps"], s["clumps"]);
    let bodies = std::fs::read_to_string(bare.join("states/end/bodies.csv")).unwrap();
    assert!(
        !bodies
            .lines()
            .any(|l| l.split(',').nth(kind) == Some("grid")),
        "grid bodies in the run without the grid"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
