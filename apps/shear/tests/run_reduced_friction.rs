//! `shear run --fouling reduced-friction`: no fines, the ballast friction of the test is seed
//! 001 Table 2's value for the VCI.

mod common;

#[test]
fn reduced_friction_sets_the_table_value_and_places_no_fines() {
    let (dir, scene) = common::small_of("fouled_friction", "direct_shear_fouled.toml");
    for (vci, mu) in [("40", 0.65), ("20", 0.72)] {
        let out = dir.join(format!("out{vci}"));
        let specimen = dir.join("specimen.json");
        let mut args = vec![
            "run".to_string(),
            scene.to_str().unwrap().into(),
            "--fouling".into(),
            "reduced-friction".into(),
            "--vci".into(),
            vci.into(),
            "--out".into(),
            out.to_str().unwrap().into(),
        ];
        if specimen.is_file() {
            args.extend(["--specimen".into(), specimen.to_str().unwrap().into()]);
        }
        let args: Vec<&str> = args.iter().map(|a| a.as_str()).collect();
        let (ok, _, stderr) = common::shear(&args);
        assert!(ok, "{stderr}");
        let s = common::summary(&out);
        assert_eq!(s["fouling"], "reduced-friction");
        let got = s["ballast_friction"].as_f64().unwrap();
        assert!((got - mu).abs() < 1e-12, "VCI {vci}: μ {got}, table {mu}");
        assert!(s.get("fines").is_none(), "reduced friction placed fines");
        assert_eq!(
            s["vci_percent"].as_f64().unwrap(),
            vci.parse::<f64>().unwrap()
        );
        let bodies = std::fs::read_to_string(out.join("states/end/bodies.csv")).unwrap();
        assert!(
            !bodies.contains(",fine,"),
            "a fine in a reduced-friction run"
        );
        if vci == "40" {
            // The second VCI shears the same specimen.
            std::fs::copy(out.join("specimen.json"), dir.join("specimen.json")).unwrap();
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
