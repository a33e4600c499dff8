//! Bad `[fouling]` and `[geogrid]` fields, and bad `--fouling` / `--vci`, are refused before
//! anything runs, with errors that name them.

mod common;

/// A change to the scene text.
type Edit = Box<dyn Fn(String) -> String>;

/// Run the scene text (with `edit` applied) and return the error.
fn error_of(
    name: &str,
    scene_file: &str,
    edit: &dyn Fn(String) -> String,
    extra: &[&str],
) -> String {
    let (dir, scene) = common::small_of(
        &format!("bad_{}_{name}", scene_file.replace('.', "_")),
        scene_file,
    );
    let text = edit(std::fs::read_to_string(&scene).unwrap());
    std::fs::write(&scene, text).unwrap();
    let mut args = vec!["run", scene.to_str().unwrap()];
    args.extend_from_slice(extra);
    let out = dir.join("out");
    args.extend(["--out", out.to_str().unwrap()]);
    let (ok, _, stderr) = common::shear(&args);
    assert!(!ok, "{name}: accepted");
    assert!(
        !out.join("specimen.json").exists(),
        "{name}: ran before refusing"
    );
    let _ = std::fs::remove_dir_all(&dir);
    stderr
}

#[test]
fn bad_fouling_fields_are_named() {
    let f = "direct_shear_fouled.toml";
    let cases: Vec<(&str, Edit, Vec<&str>, &str)> = vec![
        (
            "model",
            Box::new(|t| t.replace("model = \"fines\"", "model = \"dust\"")),
            vec![],
            "fouling.model",
        ),
        (
            "vci",
            Box::new(|t| t.replace("vci_percent = 40.0", "vci_percent = 120.0")),
            vec![],
            "fouling.vci_percent",
        ),
        (
            "preset",
            Box::new(|t| t.replace("preset = \"coal\"", "preset = \"sand\"")),
            vec![],
            "fouling.preset",
        ),
        (
            "unknown",
            Box::new(|t| t.replace("seed = 1  ", "colour = 1\nseed = 1  ")),
            vec![],
            "colour",
        ),
        (
            "clay_kn",
            Box::new(|t| t.replace("[fouling.clay]\nkn_n_m = 5.08e3\n", "[fouling.clay]\n")),
            vec!["--fouling", "clay"],
            "fouling.clay.kn_n_m",
        ),
        (
            "coal_radius",
            Box::new(|t| t.replace("void_ratio = 0.707", "radius_m = -0.001")),
            vec![],
            "fouling.coal.radius_m",
        ),
        (
            "cli_fouling",
            Box::new(|t| t),
            vec!["--fouling", "mud"],
            "--fouling",
        ),
        ("cli_vci", Box::new(|t| t), vec!["--vci", "150"], "--vci"),
        (
            "cli_coating",
            Box::new(|t| t),
            vec!["--fouling", "reduced-friction", "--coating"],
            "--coating",
        ),
        (
            "step_ratio",
            Box::new(|t| t.replace("step_ratio = 0 ", "step_ratio = -2 ")),
            vec![],
            "step_ratio",
        ),
        (
            "cli_step_ratio",
            Box::new(|t| t),
            vec!["--fouling", "reduced-friction", "--fines-step-ratio", "3"],
            "--fines-step-ratio",
        ),
        (
            "cli_rolling",
            Box::new(|t| t),
            vec![
                "--fouling",
                "reduced-friction",
                "--fines-rolling-friction",
                "0.3",
            ],
            "--fines-rolling-friction",
        ),
        (
            "cli_adhesion",
            Box::new(|t| t),
            vec!["--fouling", "reduced-friction", "--fines-adhesion", "18"],
            "--fines-adhesion",
        ),
        (
            "cli_friction",
            Box::new(|t| t),
            vec!["--fouling", "reduced-friction", "--fines-friction", "0.6"],
            "--fines-friction",
        ),
        (
            "cli_stiffness",
            Box::new(|t| t),
            vec!["--fouling", "reduced-friction", "--fines-stiffness", "1e4"],
            "--fines-stiffness",
        ),
        (
            "cli_stiffness_negative",
            Box::new(|t| t),
            vec!["--fines-stiffness", "-1e4"],
            "fouling.coal.kn_n_m",
        ),
        (
            "cli_friction_negative",
            Box::new(|t| t),
            vec!["--fines-friction", "-0.6"],
            "fouling.coal.friction",
        ),
        (
            "cli_adhesion_negative",
            Box::new(|t| t),
            vec!["--fines-adhesion", "-3"],
            "adhesion_j_m2",
        ),
        (
            "cli_rolling_negative",
            Box::new(|t| t),
            vec!["--fines-rolling-friction", "-0.2"],
            "rolling_friction",
        ),
        (
            "rolling_negative",
            Box::new(|t| {
                t.replace(
                    "void_ratio = 0.707",
                    "void_ratio = 0.707\nrolling_friction = -1",
                )
            }),
            vec![],
            "fouling.coal: material 'fines-coal': rolling_friction",
        ),
        (
            "coating_type",
            Box::new(|t| {
                t.replace(
                    "seed = 1                            # placement",
                    "coating = \"yes\"\nseed = 1 # placement",
                )
            }),
            vec![],
            "coating",
        ),
    ];
    for (name, edit, extra, field) in cases {
        let e = error_of(name, f, &*edit, &extra);
        assert!(
            e.contains(field),
            "{name}: error does not name {field}: {e}"
        );
    }
    // --vci without any fouling on a scene without [fouling] says what is missing.
    let e = error_of(
        "fresh_vci",
        "direct_shear_fresh.toml",
        &|t| t,
        &["--vci", "40"],
    );
    assert!(e.contains("--fouling"), "{e}");
    // A step ratio for fines on a scene without them.
    let e = error_of(
        "fresh_step_ratio",
        "direct_shear_fresh.toml",
        &|t| t,
        &["--fines-step-ratio", "2"],
    );
    assert!(e.contains("--fines-step-ratio needs fines"), "{e}");
}

#[test]
fn bad_geogrid_fields_are_named() {
    let g = "direct_shear_geogrid.toml";
    let cases: Vec<(&str, Edit, &str)> = vec![
        (
            "clamp",
            Box::new(|t| t.replace("clamped_to = \"upper\"", "clamped_to = \"middle\"")),
            "geogrid.clamped_to",
        ),
        (
            "aperture",
            Box::new(|t| t.replace("enabled = true", "enabled = true\naperture_m = -0.04")),
            "geogrid.aperture_m",
        ),
        (
            "bond",
            Box::new(|t| {
                t.replace(
                    "enabled = true",
                    "enabled = true\nbond_normal_strength_pa = 0.0",
                )
            }),
            "geogrid.bond_normal_strength_pa",
        ),
        (
            "unknown",
            Box::new(|t| t.replace("enabled = true", "enabled = true\nspacing_m = 0.04")),
            "spacing_m",
        ),
        (
            "too_small",
            Box::new(|t| t.replace("enabled = true", "enabled = true\naperture_m = 0.2")),
            "geogrid",
        ),
    ];
    for (name, edit, field) in cases {
        let e = error_of(name, g, &*edit, &[]);
        assert!(
            e.contains(field),
            "{name}: error does not name {field}: {e}"
        );
    }
}

#[test]
fn no_geogrid_on_a_scene_without_one_is_refused() {
    // Nothing to take out: the flag would be a silent no-op, so it is an error naming it.
    let e = error_of(
        "no_grid",
        "direct_shear_fresh.toml",
        &|t| t,
        &["--no-geogrid"],
    );
    assert!(e.contains("--no-geogrid") && e.contains("[geogrid]"), "{e}");
    let e = error_of(
        "grid_off",
        "direct_shear_geogrid.toml",
        &|t| t.replace("enabled = true", "enabled = false"),
        &["--no-geogrid"],
    );
    assert!(e.contains("--no-geogrid"), "{e}");
}
