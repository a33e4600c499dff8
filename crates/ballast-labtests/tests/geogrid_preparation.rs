//! Growth around a fixed geogrid: the particles grow in small increments, so none is thrown
//! through the grid's 2 mm rib spheres.

use std::path::{Path, PathBuf};

use ballast_labtests::{prepare, DirectShearScene};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes")
}

/// Regression: with `seed = 2` the quick geogrid scene (the box halved, as `--quick` does)
/// used to stop at growth step 9235, a clump sphere pressed 50 % into a fixed grid sphere,
/// because each growth stage was applied at once and threw particles at 50–100 m/s.
#[test]
fn quick_geogrid_seed_2_grows_to_full_size() {
    let text = std::fs::read_to_string(scenes_dir().join("direct_shear_geogrid.toml")).unwrap();
    assert!(text.contains("\nseed = 1\n"));
    let mut scene =
        DirectShearScene::parse(&text.replace("\nseed = 1\n", "\nseed = 2\n"), scenes_dir())
            .unwrap();
    scene.shear_box.length_m *= 0.5;
    scene.shear_box.width_m *= 0.5;
    scene.shear_box.height_m *= 0.5;
    let mut grown = 0.0;
    // Stop as soon as the growth is over (the next stage reports its progress at once).
    let mut until_grown = |stage: &str, f: f64| {
        if stage == "growing particles" {
            grown = f;
            return true;
        }
        grown < 1.0
    };
    let err = prepare(&scene, &mut until_grown).unwrap_err();
    assert_eq!(err, "stopped", "growth failed: {err}");
    assert_eq!(grown, 1.0);
}
