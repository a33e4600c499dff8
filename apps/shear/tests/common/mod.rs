//! The small direct shear scene of the end-to-end tests: the quick scene's physics in a
//! 100 × 100 × 70 mm box, sheared 2 mm.

use std::path::{Path, PathBuf};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

/// `text` (a scene of `fixtures/scenes`) cut to the 100 × 100 × 70 mm box sheared 2 mm, with
/// its relative paths made absolute, written into a fresh temporary directory `name`.
fn write_small(name: &str, text: &str, size: [&str; 3], sheared: &str) -> (PathBuf, PathBuf) {
    let f = fixtures();
    let text = text
        .replace(&format!("length_m = {}\n", size[0]), "length_m = 0.1\n")
        .replace(&format!("width_m = {}\n", size[1]), "width_m = 0.1\n")
        .replace(&format!("height_m = {} ", size[2]), "height_m = 0.07 ")
        .replace(
            &format!("shear_displacement_m = {sheared}"),
            "shear_displacement_m = 0.002",
        )
        .replace(
            "../gradations/wollongong_fresh.csv",
            f.join("gradations/wollongong_fresh.csv").to_str().unwrap(),
        )
        .replace(
            "../templates/ballast9",
            f.join("templates/ballast9").to_str().unwrap(),
        );
    assert!(
        text.contains("length_m = 0.1\n") && text.contains("height_m = 0.07 "),
        "the scene's box is not the expected one"
    );
    let dir = std::env::temp_dir().join(format!("ballast_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("small.toml");
    std::fs::write(&scene, text).unwrap();
    (dir, scene)
}

/// Write the small scene into a fresh temporary directory `name`; returns (dir, scene file).
#[allow(dead_code)]
pub fn small_scene(name: &str) -> (PathBuf, PathBuf) {
    let quick = std::fs::read_to_string(fixtures().join("scenes/direct_shear_quick.toml")).unwrap();
    write_small(name, &quick, ["0.15", "0.15", "0.1"], "0.0185")
}

/// A full-size scene of `fixtures/scenes` (300 × 300 × 200 mm, sheared 37 mm) cut down to the
/// small box (100 × 100 × 70 mm, sheared 2 mm), written into a fresh temporary directory
/// `name`; returns (dir, scene file).
#[allow(dead_code)]
pub fn small_of(name: &str, scene_file: &str) -> (PathBuf, PathBuf) {
    let full = std::fs::read_to_string(fixtures().join("scenes").join(scene_file)).unwrap();
    write_small(name, &full, ["0.3", "0.3", "0.2"], "0.037")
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
