//! Direct shear on a small clump specimen: the servo holds σn, bad scenes give clear errors.

use std::path::{Path, PathBuf};

use ballast_labtests::prepare::plate_contacts;
use ballast_labtests::{prepare, DirectShearScene, DirectShearTest};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes")
}

fn quick_text() -> String {
    std::fs::read_to_string(scenes_dir().join("direct_shear_quick.toml")).unwrap()
}

/// The quick scene in a 100 mm box: about two hundred clumps.
fn small_scene() -> DirectShearScene {
    let text = quick_text()
        .replace("length_m = 0.15", "length_m = 0.1")
        .replace("width_m = 0.15", "width_m = 0.1")
        .replace("height_m = 0.1 ", "height_m = 0.07 ")
        .replace(
            "shear_displacement_m = 0.0185",
            "shear_displacement_m = 0.004",
        );
    DirectShearScene::parse(&text, scenes_dir()).unwrap()
}

/// The scene's specimen, prepared without progress output.
fn prepared(scene: &DirectShearScene) -> ballast_labtests::Preparation {
    let mut never = |_: &str, _: f64| true;
    prepare(scene, &mut never).unwrap()
}

#[test]
fn servo_holds_normal_stress_after_the_first_millimetre() {
    let scene = small_scene();
    let prep = prepared(&scene);
    assert!(prep.specimen.porosity > 0.3 && prep.specimen.porosity < 0.6);
    let mut test = DirectShearTest::new(&scene, &prep.specimen).unwrap();
    let steps = test.consolidate(40_000).unwrap();
    // At rest by the criterion (plate slower than 1 % of the shear velocity for 1000 steps),
    // so the plate's mean descent over the last 1000–2000 steps is below that too.
    assert!(steps < 40_000, "{steps}");
    let v = scene.test.shear_velocity_m_s;
    assert!(
        test.consolidation_creep_m_s.abs() < 0.01 * v,
        "creep {:.2e} m/s",
        test.consolidation_creep_m_s
    );
    // A consolidated specimen is a packing at rest: the floor carries the plate load and the
    // particles' weight. (A specimen still collapsing is partly held by local damping, which
    // acts on moving bodies only, and the floor then carries less; that state sheared with a
    // slow build-up of τ and a low strength.) 3 %: the residual unbalanced force allowed by the
    // consolidation criterion (1 % of the mean contact force) plus the plate's servo ripple.
    let w = &test.world;
    let floor_n = -w.walls[test.walls.lower[0]].force_n.z;
    let plate_n = w.walls[test.walls.plate].force_n.z;
    let weight_n: f64 = w.bodies.mass.iter().map(|m| m * 9.81).sum();
    assert!(
        (floor_n - plate_n - weight_n).abs() < 0.03 * (plate_n + weight_n),
        "floor {floor_n:.1} N, plate {plate_n:.1} N + weight {weight_n:.1} N"
    );
    let (worst, rows) = worst_normal_stress_error(&mut test, &scene);
    assert!(rows >= 8, "{rows}");
    assert!(worst < 0.02, "σn off its target by {:.2} %", worst * 100.0);
}

/// σn averaged over each 0.25 mm of shear past the first millimetre: the worst relative
/// error from the target, and the number of averages.
fn worst_normal_stress_error(test: &mut DirectShearTest, scene: &DirectShearScene) -> (f64, usize) {
    let target = scene.test.normal_stress_pa;
    let total = test.steps_for(scene.test.shear_displacement_m);
    let (mut sum, mut n, mut next) = (0.0, 0usize, 0.00125);
    let (mut worst, mut rows) = (0.0f64, 0);
    for _ in 0..total {
        let s = test.step(true).unwrap();
        if s.shear_displacement_m > 0.001 {
            sum += s.normal_stress_pa;
            n += 1;
        }
        if s.shear_displacement_m >= next {
            worst = worst.max((sum / n as f64 - target).abs() / target);
            rows += 1;
            (sum, n) = (0.0, 0);
            next += 0.00025;
        }
    }
    (worst, rows)
}

/// Contact dashpots (ζ = 0.3) between the particles and no local damping.
/// - Walls without dashpots (`[walls] damping_ratio = 0`, PFC's own ball–facet model): the
///   plate has none, and the servo holds σn within 2 %, as with local damping.
/// - Walls with them: each plate contact answers the plate's speed at once with 2ζ√(m·k_n)·v.
///   A gain bounded from the stiffness alone then drives σn to several times its target; the
///   bound that counts the dashpots holds it, within the swings the dashpots add (10 %).
#[test]
fn servo_holds_normal_stress_with_contact_dashpots() {
    let mut scene = small_scene();
    scene.ballast.damping_ratio = 0.3;
    scene.test.local_damping = 0.0;
    let prep = prepared(&scene);
    for (walls_zeta, tolerance) in [(0.0, 0.02), (0.3, 0.10)] {
        scene.walls.damping_ratio = walls_zeta;
        let mut test = DirectShearTest::new(&scene, &prep.specimen).unwrap();
        test.consolidate(20_000).unwrap();
        let plate = plate_contacts(&test.world, &test.walls);
        assert!(plate.count > 0);
        assert_eq!(plate.dashpot_n_s_m > 0.0, walls_zeta > 0.0, "{plate:?}");
        let (worst, rows) = worst_normal_stress_error(&mut test, &scene);
        assert!(rows >= 8, "{rows}");
        assert!(
            worst < tolerance,
            "walls ζ {walls_zeta}: σn off its target by {:.2} %",
            worst * 100.0
        );
    }
}

#[test]
fn consolidation_creep_is_the_plate_descent_over_its_last_steps() {
    let scene = small_scene();
    let prep = prepared(&scene);
    // Two runs of the same consolidation, stopped at 1000 and 2500 steps (long before rest:
    // the criterion needs 1000 calm steps after the servo has caught the target). The window
    // of the longer one starts at step 1000, where the shorter one ended: the creep is the
    // plate's fall from there over 1500 steps, bit for bit the same steps.
    let mut short = DirectShearTest::new(&scene, &prep.specimen).unwrap();
    assert_eq!(short.consolidate(1000).unwrap(), 1000);
    let mut long = DirectShearTest::new(&scene, &prep.specimen).unwrap();
    assert_eq!(long.consolidate(2500).unwrap(), 2500);
    let fall_m = short.plate_start_z_m - long.plate_start_z_m;
    let expected = fall_m / (1500.0 * long.world.dt_s);
    assert_eq!(long.consolidation_creep_m_s, expected);
    // The grown specimen is still being compacted by the plate at this point.
    assert!(expected > 0.0, "{expected:e}");
    // Held longer, a copy is another state of the same specimen: σn still on target, the
    // vertical displacement measured from the new plate height.
    let mut held = long.copy();
    held.hold(300).unwrap();
    assert_ne!(held.world.bodies.pos, long.world.bodies.pos);
    let st = held.state();
    assert_eq!(st.vertical_displacement_m, 0.0);
    assert_eq!(held.specimen_height_m, held.plate_start_z_m);
    let target = scene.test.normal_stress_pa;
    assert!(
        (st.normal_stress_pa - target).abs() < 0.05 * target,
        "{st:?}"
    );
    // A copy (the rate check's) shears bit for bit as the original.
    let mut copy = long.copy();
    assert_eq!(copy.consolidation_creep_m_s, long.consolidation_creep_m_s);
    for _ in 0..500 {
        assert_eq!(copy.step(true).unwrap(), long.step(true).unwrap());
    }
    assert_eq!(copy.world.bodies.pos, long.world.bodies.pos);
    assert!(long.state().shear_displacement_m > 0.0);
}

/// The rest criterion's plate speed: by default 1 % of the shear velocity; a far smaller one
/// keeps the same specimen consolidating to the cap, and it ends slower.
#[test]
fn consolidation_rest_speed_sets_when_the_specimen_is_at_rest() {
    let mut scene = small_scene();
    assert_eq!(
        scene.test.consolidation_rest_speed(),
        0.01 * scene.test.shear_velocity_m_s
    );
    let prep = prepared(&scene);
    let mut default = DirectShearTest::new(&scene, &prep.specimen).unwrap();
    let n = default.consolidate(40_000).unwrap();
    assert!(n < 40_000, "{n}");
    scene.test.consolidation_rest_speed_m_s = Some(1e-12);
    let mut strict = DirectShearTest::new(&scene, &prep.specimen).unwrap();
    assert_eq!(strict.rest_speed_m_s, 1e-12);
    let cap = n + 3000;
    assert_eq!(strict.consolidate(cap).unwrap(), cap);
    // The same steps up to n, then 3000 more under σn: the specimen settles further.
    assert!(
        strict.plate_start_z_m <= default.plate_start_z_m,
        "{} > {}",
        strict.plate_start_z_m,
        default.plate_start_z_m
    );
}

fn parse_err(text: &str) -> String {
    DirectShearScene::parse(text, scenes_dir()).unwrap_err()
}

#[test]
fn bad_scene_fields_are_named() {
    let q = quick_text();
    let e = parse_err(&q.replace("[test]\n", "[test]\nshear_speed = 1.0\n"));
    assert!(e.contains("shear_speed"), "{e}");
    let e = parse_err(&q.replace("kn_n_m = 0.52e8", "kn_n_m = -0.52e8"));
    assert!(e.contains("kn_n_m"), "{e}");
    let e = parse_err(&q.replace("porosity = 0.45", "porosity = 0.1"));
    assert!(
        e.contains("porosity") && e.contains("cannot be reached"),
        "{e}"
    );
    let e = parse_err(&q.replace("normal_stress_pa = 51000.0", "normal_stress_pa = 0.0"));
    assert!(e.contains("test.normal_stress_pa"), "{e}");
    let e = parse_err(&q.replace("[test]\n", "[test]\nmoving_half = \"top\"\n"));
    assert!(e.contains("moving_half") && e.contains("upper"), "{e}");
    let e = parse_err(&q.replace("[test]\n", "[test]\nlocal_damping_frame = \"halves\"\n"));
    assert!(
        e.contains("local_damping_frame") && e.contains("box-halves"),
        "{e}"
    );
    let e = parse_err(&q.replace("[test]\n", "[test]\nshear_local_damping = 1.5\n"));
    assert!(e.contains("test.shear_local_damping"), "{e}");
    for bad in ["-1e-3", "nan", "0.0185"] {
        let field = format!("[test]\nshear_start_m = {bad}\n");
        let e = parse_err(&q.replace("[test]\n", &field));
        assert!(e.contains("test.shear_start_m"), "{bad}: {e}");
    }
    for bad in ["0.0", "-1e-3", "nan"] {
        let field = format!("[test]\nconsolidation_rest_speed_m_s = {bad}\n");
        let e = parse_err(&q.replace("[test]\n", &field));
        assert!(
            e.contains("test.consolidation_rest_speed_m_s"),
            "{bad}: {e}"
        );
    }
    // The geogrid's clamps follow the lower half: the other frame is refused, named.
    let g = std::fs::read_to_string(scenes_dir().join("direct_shear_geogrid.toml")).unwrap();
    let e = parse_err(&g.replace("[test]\n", "[test]\nmoving_half = \"upper\"\n"));
    assert!(
        e.contains("test.moving_half") && e.contains("geogrid"),
        "{e}"
    );
    // Absent: 0.06 s (consolidation) or 0.1 s (pre-compaction) of steps, at most 60 000;
    // given: exactly that many; 0, negative or fractional: refused, naming the field.
    let consolidation = |s: &DirectShearScene, dt| s.test.consolidation_cap(dt);
    let precompaction = |s: &DirectShearScene, dt| s.specimen.precompaction_cap(dt);
    step_cap_field(&q, "[test]", "consolidation_max_steps", consolidation, 0.06);
    step_cap_field(
        &q,
        "[specimen]",
        "precompaction_max_steps",
        precompaction,
        0.1,
    );
}

/// A stage's step cap `field` in `section` of scene `q`: refused when bad, the default
/// `default_s` of steps (at most 60 000) when absent, the value when given.
fn step_cap_field(
    q: &str,
    section: &str,
    field: &str,
    cap: impl Fn(&DirectShearScene, f64) -> u64,
    default_s: f64,
) {
    let with = |v: &str| {
        q.replace(
            &format!("{section}\n"),
            &format!("{section}\n{field} = {v}\n"),
        )
    };
    for bad in ["0", "-5", "1.5"] {
        let e = parse_err(&with(bad));
        assert!(e.contains(field), "{bad}: {e}");
    }
    let s = DirectShearScene::parse(q, scenes_dir()).unwrap();
    assert_eq!(cap(&s, 1e-6), 60_000, "{field}: capped at 60 000");
    let dt = default_s / 25_000.0;
    assert_eq!(cap(&s, dt), 25_000, "{field}: {default_s} s of steps");
    let s = DirectShearScene::parse(&with("250000"), scenes_dir()).unwrap();
    assert_eq!(cap(&s, 1e-6), 250_000, "{field}: as given");
}

#[test]
fn both_scenes_parse() {
    for f in ["direct_shear_fresh.toml", "direct_shear_quick.toml"] {
        DirectShearScene::from_file(&scenes_dir().join(f)).unwrap();
    }
}

/// Largest x force of the bodies on the lower half's walls over the steps that shear `test`
/// to `until_m`, N.
fn largest_lower_wall_force_n(test: &mut DirectShearTest, until_m: f64) -> f64 {
    let mut largest = 0.0f64;
    while test.state().shear_displacement_m < until_m {
        test.step(true).unwrap();
        let walls = &test.world.walls;
        let f: f64 = test
            .walls
            .lower
            .iter()
            .map(|&k| walls[k].force_n.x.abs())
            .sum();
        largest = largest.max(f);
    }
    largest
}

/// A lower half set moving at full speed in one step hits the specimen: a compression wave of
/// about ρ·c·v, here twice the force that the same first 0.25 mm of shear builds when the half
/// accelerates over 1 mm (measured 1501 N against 754 N, 472 N at rest). With the start, the
/// half moves at a·Δt in the first step, a = v²/(2δ_s), and `steps_for` still shears to the
/// end (accelerating over δ_s takes as long as 2δ_s at full speed).
#[test]
fn a_start_displacement_spares_the_specimen_the_start_shock() {
    let scene = small_scene();
    let prep = prepared(&scene);
    let mut base = DirectShearTest::new(&scene, &prep.specimen).unwrap();
    base.consolidate(20_000).unwrap();
    let v = scene.test.shear_velocity_m_s;
    let sudden = largest_lower_wall_force_n(&mut base.copy(), 2.5e-4);
    let mut smooth = base.copy();
    smooth.shear_start_m = 1e-3;
    smooth.step(true).unwrap();
    let a = v * v / (2.0 * 1e-3);
    let first = smooth.world.walls[smooth.walls.lower[0]].velocity_m_s.x;
    assert!((first - a * smooth.world.dt_s).abs() < 1e-12 * v, "{first}");
    let eased = largest_lower_wall_force_n(&mut smooth, 2.5e-4);
    assert!(
        sudden > 1.5 * eased,
        "sudden start {sudden} N, over 1 mm {eased} N"
    );
    // The whole shear, start included, in `steps_for` steps: full speed once past δ_s.
    let mut whole = base.copy();
    whole.shear_start_m = 1e-3;
    let total = whole.steps_for(scene.test.shear_displacement_m);
    for _ in 0..total {
        whole.step(true).unwrap();
    }
    let end = whole.state().shear_displacement_m;
    let d = scene.test.shear_displacement_m;
    assert!(end >= d && end < d + v * whole.world.dt_s * 1.001, "{end}");
    assert_eq!(whole.world.walls[whole.walls.lower[0]].velocity_m_s.x, v);
}
