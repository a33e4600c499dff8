//! The small direct shear scene of the end-to-end tests: the quick scene's physics in a
//! 100 × 100 × 70 mm box, sheared 2 mm.

use std::path::{Path, PathBuf};

/// Write the small scene into a fresh temporary directory `name`; returns (dir, scene file).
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
