//! `--moving-half upper`: the same test seen from the lower half. Without local damping the
//! contact mechanics cannot tell the frames apart, so the curve is the lower-half curve until
//! the chaos of the packing amplifies round-off; the specimen itself has moved the other way.

mod common;

use std::path::{Path, PathBuf};

use ballast_core::curve::read_curve_csv;

/// Mean x of the bodies of a state, m.
fn mean_x_m(state: &Path) -> f64 {
    let text = std::fs::read_to_string(state.join("bodies.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header.iter().position(|&h| h == "x_m").unwrap();
    let xs: Vec<f64> = lines
        .map(|l| l.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// The small specimen, prepared once in a fresh directory `name`: (dir, scene, specimen).
fn small_specimen(name: &str) -> (PathBuf, PathBuf, PathBuf) {
    let (dir, scene) = common::small_scene(name);
    let prepared = dir.join("prepared");
    let (ok, _, err) = common::shear(&[
        "run",
        scene.to_str().unwrap(),
        "--out",
        prepared.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    (dir, scene, prepared.join("specimen.json"))
}

/// That specimen sheared with either half moving and `extra` arguments, into `dir/TAG_lower`
/// and `dir/TAG_upper`; returns those directories.
fn both_frames(
    (dir, scene, specimen): &(PathBuf, PathBuf, PathBuf),
    tag: &str,
    extra: &[&str],
) -> (PathBuf, PathBuf) {
    let run = |half: &str| {
        let out = dir.join(format!("{tag}_{half}"));
        let mut args = vec![
            "run",
            scene.to_str().unwrap(),
            "--specimen",
            specimen.to_str().unwrap(),
            "--moving-half",
            half,
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let (ok, _, err) = common::shear(&args);
        assert!(ok, "{tag} {half}: {err}");
        out
    };
    (run("lower"), run("upper"))
}

/// Largest |τ_upper − τ_lower| over the rows up to 0.2 mm, relative to σn.
fn early_shear_gap(lower: &Path, upper: &Path) -> f64 {
    let a = read_curve_csv(&lower.join("curve.csv")).unwrap();
    let b = read_curve_csv(&upper.join("curve.csv")).unwrap();
    a.iter()
        .zip(&b)
        .filter(|(p, _)| p.shear_displacement_mm <= 0.2)
        .map(|(p, q)| (p.shear_stress_kpa - q.shear_stress_kpa).abs() / p.normal_stress_kpa)
        .fold(0.0, f64::max)
}

/// Local damping measured against the half of the box that holds each particle is the same
/// damping in both frames: over the first 0.2 mm the curves agree, where world-frame damping
/// (PFC3D's) puts the drag of the moving half on different walls and they part at once.
/// Measured on this specimen: box halves 0 (the rows agree to every printed digit), world
/// frame 0.64 of σn. Later the box-halves curves part too, as realizations do: the frames'
/// positions differ by a shift whose round-off can turn the sign of a spin near zero, and
/// PFC's damping jumps with that sign.
#[test]
fn damping_against_the_box_halves_is_the_same_in_both_frames() {
    let small = small_specimen("moving_half_damped_test");
    let (lower, upper) = both_frames(&small, "halves", &["--local-damping-frame", "box-halves"]);
    assert_eq!(common::summary(&lower)["local_damping_frame"], "box-halves");
    assert_eq!(common::summary(&lower)["local_damping"], 0.7);
    let halves = early_shear_gap(&lower, &upper);
    let (lower, upper) = both_frames(&small, "world", &[]);
    assert_eq!(common::summary(&lower)["local_damping_frame"], "world");
    let world_gap = early_shear_gap(&lower, &upper);
    assert!(halves < 1e-4, "box halves: τ parts by {halves} of σn");
    assert!(
        world_gap > 0.05,
        "world frame: τ parts by {world_gap} of σn"
    );
}

#[test]
fn the_upper_frame_gives_the_lower_frame_curve_without_local_damping() {
    let small = small_specimen("moving_half_test");
    let (lower, upper) = both_frames(&small, "undamped", &["--local-damping", "0"]);
    assert_eq!(common::summary(&upper)["moving_half"], "upper");
    assert_eq!(common::summary(&lower)["moving_half"], "lower");
    let a = read_curve_csv(&lower.join("curve.csv")).unwrap();
    let b = read_curve_csv(&upper.join("curve.csv")).unwrap();
    assert_eq!(a.len(), b.len());
    // The shear displacement is relative: the same rows.
    for (p, q) in a.iter().zip(&b) {
        assert!(
            (p.shear_displacement_mm - q.shear_displacement_mm).abs() < 1e-9,
            "{} vs {} mm",
            p.shear_displacement_mm,
            q.shear_displacement_mm
        );
    }
    // Over the first 0.2 mm the two frames differ only by round-off (the positions differ by a
    // uniform shift), which has not yet grown: τ, σn and the plate agree to 1e-6 of their
    // scale. A frame change done wrong (the specimen left at rest while the walls move, the
    // displacement of one half alone) differs here by orders of magnitude more.
    for (p, q) in a
        .iter()
        .zip(&b)
        .filter(|(p, _)| p.shear_displacement_mm <= 0.2)
    {
        let tol = 1e-6 * (p.normal_stress_kpa.abs() + 1.0);
        assert!(
            (p.shear_stress_kpa - q.shear_stress_kpa).abs() < tol
                && (p.normal_stress_kpa - q.normal_stress_kpa).abs() < tol,
            "at {} mm: τ {} vs {}, σn {} vs {}",
            p.shear_displacement_mm,
            p.shear_stress_kpa,
            q.shear_stress_kpa,
            p.normal_stress_kpa,
            q.normal_stress_kpa
        );
        assert!((p.vertical_displacement_mm - q.vertical_displacement_mm).abs() < 1e-6);
    }
    // And the frames are really different: the lower half moved +δ in one, the upper half −δ
    // in the other, so the mean position of the specimen differs by about δ.
    let delta_m = a.last().unwrap().shear_displacement_mm * 1e-3;
    let shift = mean_x_m(&lower.join("states/end")) - mean_x_m(&upper.join("states/end"));
    assert!(
        (shift - delta_m).abs() < 0.2 * delta_m,
        "mean x differs by {shift} m, δ = {delta_m} m"
    );
}
