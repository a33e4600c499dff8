//! `shear run` checkpoints: a shear stage resumed from a checkpoint ends bit-identical to the
//! uninterrupted run, and `--record` writes the curve channels next to the scene.

use std::process::Command;

mod common;

#[test]
fn resumed_direct_shear_is_bit_identical_and_recorded() {
    let (dir, scene) = common::small_scene("run_restart");
    let (full, cut) = (dir.join("full"), dir.join("cut"));
    let out = Command::new(env!("CARGO_BIN_EXE_shear"))
        .arg("run")
        .arg(&scene)
        .arg("--out")
        .arg(&full)
        .args(["--checkpoint-every", "3000", "--record"])
        .arg(dir.join("shear.mcap"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let ckpt = full.join("checkpoints/step_3000.ckpt");
    assert!(ckpt.exists(), "no checkpoint at step 3000");
    let out = Command::new(env!("CARGO_BIN_EXE_shear"))
        .arg("resume")
        .arg(&ckpt)
        .arg("--out")
        .arg(&cut)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let a = std::fs::read_to_string(full.join("curve.csv")).unwrap();
    let b = std::fs::read_to_string(cut.join("curve.csv")).unwrap();
    assert!(a.lines().count() > 10);
    assert_eq!(a, b, "curve after resume differs");
    for f in ["bodies.csv", "contacts.csv"] {
        let a = std::fs::read_to_string(full.join("states/end").join(f)).unwrap();
        let b = std::fs::read_to_string(cut.join("states/end").join(f)).unwrap();
        assert_eq!(a, b, "end state {f} differs");
    }
    let mcap = std::fs::read(dir.join("shear.mcap")).unwrap();
    assert!(mcap.ends_with(b"\x89MCAP0\r\n"), "finished MCAP");
    let text = String::from_utf8_lossy(&mcap);
    for channel in [
        "/scene",
        "/curve",
        "servo_error_percent",
        "shear_stress_kpa",
    ] {
        assert!(text.contains(channel), "MCAP lacks {channel}");
    }
}
