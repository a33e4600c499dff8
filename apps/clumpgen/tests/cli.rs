//! The command line end to end: a template and a picture from a fixture mesh; clear failures.

use std::path::Path;
use std::process::Command;

use ballast_core::ClumpTemplate;

fn clumpgen(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_clumpgen"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn from_mesh_writes_a_valid_template_and_picture() {
    let dir = std::env::temp_dir().join(format!("clumpgen-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mesh =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/templates/ballast9/rock02.ply");
    let (json, svg) = (dir.join("t.json"), dir.join("t.svg"));
    let out = clumpgen(&[
        "from-mesh",
        mesh.to_str().unwrap(),
        "--units",
        "mm",
        "--spheres",
        "12",
        "--out",
        json.to_str().unwrap(),
        "--picture",
        svg.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let t = ClumpTemplate::from_json_file(&json).unwrap();
    assert_eq!(t.spheres.len(), 12);
    assert_eq!(t.centroid_m, Some([0.0; 3]));
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(
        picture.matches("<circle").count(),
        3 * 12,
        "every sphere in all three views"
    );

    let lib = clumpgen(&["library", dir.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&lib.stdout).contains("| rock02 | "));

    // an open mesh: non-zero exit, the file and the defect named
    let open = dir.join("open.obj");
    std::fs::write(
        &open,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n",
    )
    .unwrap();
    let out = clumpgen(&[
        "from-mesh",
        open.to_str().unwrap(),
        "--out",
        json.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("open.obj") && err.contains("open mesh: 3 boundary edges"),
        "{err}"
    );
}
