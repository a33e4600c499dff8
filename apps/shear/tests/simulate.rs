//! `shear simulate` and `shear resume` end to end: outputs, clear errors, bit-identical restart.

use std::path::{Path, PathBuf};
use std::process::Command;

fn shear() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shear"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("shear-sim-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run and return (success, stderr).
fn run(cmd: &mut Command) -> (bool, String) {
    let out = cmd.output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

const BASE: &str = r#"
[simulation]
duration_s = 0.001
safety_factor = 0.2
output_every_steps = 10
[[material]]
name = "glass"
density_kg_m3 = 2500.0
kn_n_m = 1e6
ks_n_m = 1e6
friction = 0.5
[[sphere]]
material = "glass"
radius_m = 0.01
position_m = [0.0, 0.0, 0.05]
"#;

/// Write `text` as a scene and run `shear simulate` on it: (success, stderr, output folder).
fn simulate_text(name: &str, text: &str) -> (bool, String, PathBuf) {
    let d = tmp(name);
    let p = d.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    let (ok, err) = run(shear()
        .arg("simulate")
        .arg(&p)
        .arg("--out")
        .arg(d.join("out")));
    (ok, err, d.join("out"))
}

fn scene_error(name: &str, text: &str) -> String {
    let (ok, err, _) = simulate_text(name, text);
    assert!(!ok, "{name}: must fail");
    assert!(!err.contains("panicked"), "{name}: {err}");
    err
}

#[test]
fn bad_scenes_name_the_field() {
    let clump = format!(
        "{BASE}\n[[clump]]\ntemplate = \"missing.json\"\nmaterial = \"glass\"\nposition_m = [0.0, 0.0, 0.2]\n"
    );
    let one_sided = format!(
        "{BASE}\n[[wall]]\nkind = \"rectangle\"\ncentre_m = [0.0, 0.0, 0.0]\nhalf_extents_m = [0.1, 0.1]\nu_axis = [1.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"glass\"\none_sided = \"yes\"\n"
    );
    // (case, scene text, what the error must name)
    let cases: Vec<(&str, String, &[&str])> = vec![
        (
            "unknown",
            BASE.replace("friction = 0.5", "friction = 0.5\ncolour = 3"),
            &["colour", "scene.toml"],
        ),
        (
            "material",
            BASE.replace(
                "material = \"glass\"\nradius",
                "material = \"steel\"\nradius",
            ),
            &["sphere[0].material", "steel"],
        ),
        (
            "stiffness",
            BASE.replace("kn_n_m = 1e6", "kn_n_m = -1e6"),
            &["kn_n_m", "glass"],
        ),
        (
            "rolling",
            BASE.replace("friction = 0.5", "friction = 0.5\nrolling_friction = -0.2"),
            &["rolling_friction", "glass"],
        ),
        (
            "adhesion",
            BASE.replace("friction = 0.5", "friction = 0.5\nadhesion_j_m2 = -1.0"),
            &["adhesion_j_m2", "glass"],
        ),
        (
            "dt",
            BASE.replace("safety_factor = 0.2", "time_step_s = 1.0"),
            &["critical time step", "1e0"],
        ),
        ("template", clump, &["clump[0].template", "missing.json"]),
        ("one_sided", one_sided, &["one_sided", "line"]),
        (
            "sphere_orientation",
            BASE.replace(
                "output_every_steps = 10",
                "output_every_steps = 10\nsphere_orientation = \"no\"",
            ),
            &["sphere_orientation", "line"],
        ),
    ];
    for (name, text, needles) in cases {
        let e = scene_error(name, &text);
        for n in needles {
            assert!(e.contains(n), "{name}: does not name {n}: {e}");
        }
    }
    let e = scene_error("syntax", "[simulation\nduration_s = 1");
    assert!(e.contains("line 1") || e.contains("1:"), "{e}");
}

/// `sphere_orientation = false`: a spinning sphere keeps its quaternion in `trace.csv` (and
/// its spin); by default it turns.
#[test]
fn sphere_orientation_can_be_left_untracked() {
    let qw_at_end = |track: &str| {
        let text = BASE
            .replace(
                "output_every_steps = 10",
                &format!("output_every_steps = 10\nsphere_orientation = {track}"),
            )
            .replace(
                "position_m = [0.0, 0.0, 0.05]",
                "position_m = [0.0, 0.0, 0.05]\nangular_velocity_rad_s = [0.0, 0.0, 100.0]",
            );
        let (ok, err, out) = simulate_text(&format!("orientation-{track}"), &text);
        assert!(ok, "{err}");
        let trace = std::fs::read_to_string(out.join("trace.csv")).unwrap();
        let last: Vec<f64> = trace
            .lines()
            .last()
            .unwrap()
            .split(',')
            .map(|f| f.parse().unwrap())
            .collect();
        // qw and the spin wz (columns 6 and 15)
        (last[6], last[15])
    };
    let (on, off) = (qw_at_end("true"), qw_at_end("false"));
    assert_eq!(off, (1.0, 100.0));
    // 100 rad/s for 1 ms: turned by 0.1 rad about z, qw = cos(0.05)
    assert!((on.0 - 0.05f64.cos()).abs() < 1e-3, "qw = {}", on.0);
    assert_eq!(on.1, 100.0);
}

fn rows_after(path: &Path, step: u64) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .filter(|l| l.split(',').next().unwrap().parse::<u64>().unwrap() > step)
        .map(str::to_string)
        .collect()
}

#[test]
fn the_adhesive_sphere_hangs_and_the_plain_one_falls() {
    // fixtures/scenes/adhesive_ceiling.toml: F_a = 2π·w·r = 0.0314 N against a weight of
    // 0.0103 N; the hanging overlap (F_a − m·g)/k = 4.2e-7 m (sphere and ceiling in series).
    let d = tmp("ceiling");
    let (ok, err) = run(shear()
        .arg("simulate")
        .arg(root().join("fixtures/scenes/adhesive_ceiling.toml"))
        .arg("--out")
        .arg(&d));
    assert!(ok, "{err}");
    let trace = std::fs::read_to_string(d.join("trace.csv")).unwrap();
    let last = |body: &str| -> f64 {
        let row = trace
            .lines()
            .rev()
            .find(|l| l.split(',').nth(2) == Some(body))
            .unwrap()
            .to_string();
        row.split(',').nth(5).unwrap().parse().unwrap()
    };
    let r = 0.005;
    let m_g = 2000.0 * 4.0 / 3.0 * std::f64::consts::PI * r * r * r * 9.81;
    let pull = 2.0 * std::f64::consts::PI * 1.0 * r;
    let delta = last("0") + r;
    let expected = (pull - m_g) / 5e4;
    assert!(
        (delta - expected).abs() < 1e-3 * expected,
        "δ = {delta:e}, expected {expected:e}"
    );
    assert!(last("1") < -0.01, "the sand sphere fell: z = {}", last("1"));
}

#[test]
fn resumed_clump_run_is_bit_identical() {
    let scene = root().join("fixtures/scenes/mixed_box.toml");
    let d = tmp("resume");
    let (full, cut) = (d.join("full"), d.join("cut"));
    let (ok, err) = run(shear()
        .arg("simulate")
        .arg(&scene)
        .arg("--out")
        .arg(&full)
        .args(["--checkpoint-every", "10000"]));
    assert!(ok, "{err}");
    let ckpt = full.join("checkpoints/step_20000.ckpt");
    assert!(ckpt.exists());
    // a run that died after its checkpoint: its files hold rows beyond step 20000
    std::fs::create_dir_all(&cut).unwrap();
    for f in ["trace.csv", "walls.csv", "energy.csv"] {
        std::fs::copy(full.join(f), cut.join(f)).unwrap();
    }
    let (ok, err) = run(shear().arg("resume").arg(&ckpt).arg("--out").arg(&cut));
    assert!(ok, "{err}");
    for f in ["trace.csv", "walls.csv", "energy.csv"] {
        let a = std::fs::read_to_string(full.join(f)).unwrap();
        let b = std::fs::read_to_string(cut.join(f)).unwrap();
        assert_eq!(a, b, "{f} differs after resume");
    }
    assert!(!rows_after(&full.join("trace.csv"), 20000).is_empty());
}

#[test]
fn recordings_and_bad_checkpoints() {
    let scene = root().join("fixtures/scenes/sphere_drop.toml");
    let d = tmp("record");
    let (ok, err) = run(shear()
        .arg("simulate")
        .arg(&scene)
        .arg("--out")
        .arg(d.join("out"))
        .arg("--record")
        .arg(d.join("run.mcap"))
        .arg("--vtk")
        .arg(d.join("vtk")));
    assert!(ok, "{err}");
    let mcap = std::fs::read(d.join("run.mcap")).unwrap();
    assert!(
        mcap.starts_with(b"\x89MCAP0\r\n") && mcap.ends_with(b"\x89MCAP0\r\n"),
        "finished MCAP"
    );
    assert!(d.join("vtk/spheres.pvd").exists());
    // foreign and truncated checkpoints are refused with a message
    let bad = d.join("bad.ckpt");
    std::fs::write(&bad, b"not a checkpoint at all").unwrap();
    let (ok, err) = run(shear()
        .arg("resume")
        .arg(&bad)
        .arg("--out")
        .arg(d.join("r")));
    assert!(
        !ok && err.contains("bad.ckpt") && !err.contains("panicked"),
        "{err}"
    );
    let (ok, err) = run(shear()
        .arg("simulate")
        .arg(&scene)
        .arg("--out")
        .arg(d.join("c"))
        .args(["--checkpoint-every", "1000"]));
    assert!(ok, "{err}");
    let good = std::fs::read(d.join("c/checkpoints/step_1000.ckpt")).unwrap();
    std::fs::write(&bad, &good[..good.len() / 2]).unwrap();
    let (ok, err) = run(shear()
        .arg("resume")
        .arg(&bad)
        .arg("--out")
        .arg(d.join("r")));
    assert!(
        !ok && err.to_lowercase().contains("truncated") && !err.contains("panicked"),
        "{err}"
    );
}

#[test]
fn an_unreadable_thread_count_is_named() {
    let (ok, err) = run(shear()
        .env("RAYON_NUM_THREADS", "two")
        .args(["simulate", "no-such-scene.toml", "--out"])
        .arg(tmp("threads")));
    assert!(!ok);
    assert!(
        err.contains("RAYON_NUM_THREADS") && err.contains("\"two\""),
        "{err}"
    );
}
