//! The small direct shear scene of the end-to-end tests: the quick scene's physics in a
//! 100 × 100 × 70 mm box, sheared 2 mm.

use std::path::{Path, PathBuf};

/// Write the small scene into a fresh temporary directory `name`; returns (dir, scene file).
#[allow(dead_code)]
pub fn small_scene(name: &str) -> (PathBuf, PathBuf) {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
    let quick = std::fs::read_to_string(fixtures.join("scenes/direct_shear_quick.toml")).unwrap();
    let text = quick
        .replace("length_m = 0.15", "length_m = 0.1")
        .replace("width_m = 0.15", "width_m = 0.1")
        .replace("height_m = 0.1 ", "height_m = 0.07 ")
        .replace(
            "shear_displacement_m = 0.0185",
            "shear_displacement_m = 0.002",
        )
        .replace(
            "../gradations/wollongong_fresh.csv",
            fixtures
                .join("gradations/wollongong_fresh.csv")
                .to_str()
                .unwrap(),
        )
        .replace(
            "../templates/ballast9",
            fixtures.join("templates/ballast9").to_str().unwrap(),
        );
    let dir = std::env::temp_dir().join(format!("ballast_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("small.toml");
    std::fs::write(&scene, text).unwrap();
    (dir, scene)
}

/// A full-size scene of `fixtures/scenes` (300 × 300 × 200 mm, sheared 37 mm) cut down to the
/// small box (100 × 100 × 70 mm, sheared 2 mm), written into a fresh temporary directory
/// `name`; returns (dir, scene file).
#[allow(dead_code)]
pub fn small_of(name: &str, scene_file: &str) -> (PathBuf, PathBuf) {
    let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures");
    let full = std::fs::read_to_string(fixtures.join("scenes").join(scene_file)).unwrap();
    let text = full
        .replace("length_m = 0.3\n", "length_m = 0.1\n")
        .replace("width_m = 0.3\n", "width_m = 0.1\n")
        .replace("height_m = 0.2 ", "height_m = 0.07 ")
        .replace(
            "shear_displacement_m = 0.037",
            "shear_displacement_m = 0.002",
        )
        .replace(
            "../gradations/wollongong_fresh.csv",
            fixtures
                .join("gradations/wollongong_fresh.csv")
                .to_str()
                .unwrap(),
        )
        .replace(
            "../templates/ballast9",
            fixtures.join("templates/ballast9").to_str().unwrap(),
        );
    assert!(text.contains("length_m = 0.1\n") && text.contains("height_m = 0.07 "));
    let dir = std::env::temp_dir().join(format!("ballast_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("small.toml");
    std::fs::write(&scene, text).unwrap();
    (dir, scene)
}

/// Run `shear ARGS`; returns (success, stdout, stderr).
#[allow(dead_code)]
pub fn shear(args: &[&str]) -> (bool, String, String) {
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_shear"))
        .args(args)
        .output()
        .unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// `DIR/summary.json`.
#[allow(dead_code)]
pub fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}
