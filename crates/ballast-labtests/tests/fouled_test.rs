//! The fouling models in the direct shear test's world: fines placed smaller grow to full
//! size; reduced friction sets the ballast friction of seed 001 Table 2.

use std::path::{Path, PathBuf};

use ballast_core::BodyKind;
use ballast_labtests::additions::SETTLE_STEP_RATIO;
use ballast_labtests::{DirectShearScene, DirectShearTest, Specimen, SpecimenParticle};

fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes")
}

/// The fouled scene in a 100 × 100 × 70 mm box, with `edit` applied.
fn scene(edit: &dyn Fn(String) -> String) -> DirectShearScene {
    let text = std::fs::read_to_string(scenes_dir().join("direct_shear_fouled.toml"))
        .unwrap()
        .replace("length_m = 0.3\n", "length_m = 0.1\n")
        .replace("width_m = 0.3\n", "width_m = 0.1\n")
        .replace("height_m = 0.2 ", "height_m = 0.07 ");
    DirectShearScene::parse(&edit(text), scenes_dir()).unwrap()
}

/// 3 × 3 × 2 spheres of 12 mm radius resting in the box.
fn specimen() -> Specimen {
    let mut particles = Vec::new();
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..2 {
                particles.push(SpecimenParticle {
                    template: None,
                    scale: 0.012,
                    position_m: [
                        0.018 + 0.032 * i as f64,
                        0.018 + 0.032 * j as f64,
                        0.012 + 0.026 * k as f64,
                    ],
                    orientation: [1.0, 0.0, 0.0, 0.0],
                });
            }
        }
    }
    in_small_box(particles, 0.064)
}

/// Spheres `particles` in the 100 × 100 × 70 mm box under a plate at `plate_z_m`.
fn in_small_box(particles: Vec<SpecimenParticle>, plate_z_m: f64) -> Specimen {
    let mut s = Specimen {
        length_m: 0.1,
        width_m: 0.1,
        height_m: 0.07,
        plate_z_m,
        porosity: 0.0,
        templates: Vec::new(),
        particles,
        geogrid_positions_m: None,
    };
    s.porosity = 1.0 - s.solid_volume_m3() / (0.1 * 0.1 * plate_z_m);
    s
}

/// Four layers of 5 mm spheres stacked in each other's hollows (9 × 9, 8 × 8, 9 × 9, 8 × 8 at
/// a pitch of 10.5 mm): a stable packing of particles light enough that the test's step
/// (about 1.7e-6 s) is several times below the coal fines' own.
fn small_sphere_specimen() -> Specimen {
    let (r, pitch): (f64, f64) = (0.005, 0.0105);
    // Centre height above the layer below: the hollow of four at half the pitch.
    let rise = ((2.0 * r) * (2.0 * r) - 2.0 * (0.5 * pitch) * (0.5 * pitch)).sqrt() + 1e-5;
    let mut particles = Vec::new();
    for k in 0..4 {
        let (n, offset) = if k % 2 == 0 {
            (9, 0.0)
        } else {
            (8, 0.5 * pitch)
        };
        for i in 0..n {
            for j in 0..n {
                particles.push(SpecimenParticle {
                    template: None,
                    scale: r,
                    position_m: [
                        0.008 + offset + pitch * i as f64,
                        0.008 + offset + pitch * j as f64,
                        r + 1e-5 + rise * k as f64,
                    ],
                    orientation: [1.0, 0.0, 0.0, 0.0],
                });
            }
        }
    }
    in_small_box(particles, r + rise * 3.0 + r + 1e-4)
}

/// Mean height of the fines' centres, m.
fn mean_fines_height_m(t: &DirectShearTest, fines: &std::ops::Range<usize>) -> f64 {
    let p = &t.world.bodies.pos[fines.clone()];
    p.iter().map(|p| p.z).sum::<f64>() / p.len() as f64
}

#[test]
fn fines_placed_smaller_grow_to_full_size_before_consolidation() {
    let sc = scene(&|t| t.replace("vci_percent = 40.0", "vci_percent = 20.0"));
    let sp = specimen();
    let mut test = DirectShearTest::new(&sc, &sp).unwrap();
    let f = test.fines.clone().expect("no fines in a fines scene");
    assert!(f.count > 1000, "{} fines", f.count);
    assert_eq!(f.first_body, sp.particles.len());
    let w = &test.world;
    let radius =
        |w: &ballast_solver::World, b: usize| w.spheres.radius[w.bodies.spheres[b].0 as usize];
    for b in f.first_body..f.first_body + f.count {
        assert_eq!(w.bodies.kind[b], BodyKind::Fine);
        assert!(
            (radius(w, b) - 0.75 * 1.5e-3).abs() < 1e-15,
            "placed at 0.75 r"
        );
    }
    // Coal fines: their own material (index 2), the ballast keeps μ 0.8, and the time step is
    // still the ballast's (the fines' critical step is 4e-5 s).
    let m = &w.materials[w.bodies.material[f.first_body] as usize];
    assert_eq!(
        (m.kn_n_m, m.friction, m.density_kg_m3),
        (1.27e4, 0.2, 1280.0)
    );
    assert_eq!(w.materials[0].friction, 0.8);
    let pair = w.pair_parameters(0, w.bodies.material[f.first_body] as usize);
    assert!((pair.kn_n_m - 1.27e4 * 0.52e8 / (1.27e4 + 0.52e8)).abs() < 1e-6);
    let steps = test.consolidate(0).unwrap();
    assert_eq!(steps, 2000, "growth stages");
    // A saved test (a checkpoint, the rate check's copy) keeps its fines: a resumed run still
    // knows them (their step ratio in summary.json, their state).
    let copy = DirectShearTest::from_state(test.save_state());
    assert_eq!(copy.fines, test.fines);
    assert!(copy.fines.is_some());
    assert_eq!(copy.fines_step_ratio(), test.fines_step_ratio());
    let w = &test.world;
    for b in f.first_body..f.first_body + f.count {
        assert!(
            (radius(w, b) - 1.5e-3).abs() < 1e-15,
            "not grown to full size"
        );
    }
}

#[test]
fn fines_settle_into_the_voids_with_the_ballast_held_still() {
    let sc = scene(&|t| t.replace("vci_percent = 40.0", "vci_percent = 20.0"));
    let mut test = DirectShearTest::new(&sc, &specimen()).unwrap();
    let f = test.fines.clone().unwrap();
    let fines = f.first_body..f.first_body + f.count;
    let ballast_before = test.world.bodies.pos[..f.first_body].to_vec();
    let (dt, critical) = (test.world.dt_s, test.world.critical_dt_s);
    let height = |t: &DirectShearTest| mean_fines_height_m(t, &fines);
    let z0 = height(&test);
    let (touching0, _) = test.fines_state().unwrap();
    let mass_before = test.world.bodies.mass.clone();
    let settled = test.settle_fines(0.4).unwrap().unwrap();
    let (steps, speed) = (settled.steps, settled.mean_speed_m_s);
    let (settle_dt, mass_scale) = (settled.step_s, settled.mass_scale);
    // The step is the fines' own: 0.25 of a coal fine's translational bound 2·√(m/k) with
    // k ≈ 1.27e4 N/m, m = 1280·(4/3)π(1.5 mm)³, unless that is under SETTLE_STEP_RATIO test
    // steps (here set by 12 mm spheres at kn 0.52e8 N/m): then the fines are made heavier
    // while they settle, to exactly that many test steps.
    let m = 1280.0 * 4.0 / 3.0 * std::f64::consts::PI * 1.5e-3f64.powi(3);
    let bound = 0.25 * 2.0 * (m / 1.27e4).sqrt();
    if mass_scale == 1.0 {
        assert!(settle_dt >= SETTLE_STEP_RATIO * dt && settle_dt <= bound);
    } else {
        assert!(mass_scale > 1.0 && settle_dt > bound);
        assert!((settle_dt / (SETTLE_STEP_RATIO * dt) - 1.0).abs() < 1e-9);
    }
    assert_eq!(test.world.bodies.mass, mass_before);
    assert!(steps > 100 && steps <= 2000 + (0.4 / settle_dt) as u64 + 1);
    assert!(
        speed < 0.05 * 0.2 || steps > (0.4 / settle_dt) as u64,
        "{speed}"
    );
    // Settled means carried too: their unbalanced forces under 5 % of their weight (a fine in
    // free fall carries its whole weight unbalanced).
    assert!(
        settled.at_cap || settled.unbalanced_weight_fraction < 0.05,
        "{settled:?}"
    );
    // The ballast was held: not a bit of it moved; the world's step is the test's again.
    assert_eq!(&test.world.bodies.pos[..f.first_body], &ballast_before[..]);
    assert_eq!((test.world.dt_s, test.world.critical_dt_s), (dt, critical));
    assert!(!test.world.bodies.fixed[..f.first_body].iter().any(|&x| x));
    // The fines fell onto the ballast and the floor, none through it: placed without
    // overlap none touches anything; settled, most rest on something (the rest still roll or
    // fall through the voids at the end, which the mean-speed criterion allows).
    let z1 = height(&test);
    assert!(z1 < z0 - 1e-3, "mean height {z0} -> {z1}");
    let (touching1, _) = test.fines_state().unwrap();
    assert!(
        touching0 < 0.01 && touching1 > 0.7,
        "{touching0} -> {touching1}"
    );
    for p in &test.world.bodies.pos[fines] {
        assert!(p.z > 1.5e-3 * 0.9 && (0.0..0.1).contains(&p.x) && (0.0..0.1).contains(&p.y));
    }
}

#[test]
fn reduced_friction_sets_the_table_value_in_the_world() {
    for (vci, mu) in [(20.0, 0.72), (40.0, 0.65), (70.0, 0.58)] {
        let sc = scene(&|t| {
            t.replace("model = \"fines\"", "model = \"reduced-friction\"")
                .replace("vci_percent = 40.0", &format!("vci_percent = {vci:.1}"))
        });
        let test = DirectShearTest::new(&sc, &specimen()).unwrap();
        assert!(test.fines.is_none());
        assert_eq!(
            test.world.bodies.len(),
            18,
            "reduced friction adds no bodies"
        );
        assert!(
            (test.world.materials[0].friction - mu).abs() < 1e-12,
            "VCI {vci}"
        );
    }
}

/// The small fouled scene with `line` added to `[fouling.coal]`, its test on the resting
/// specimen, and the material indices of a fine and of the rock.
fn coal_fines_with(line: &str) -> (DirectShearTest, usize, usize) {
    let sc = scene(&|t| t.replace("void_ratio = 0.707", &format!("void_ratio = 0.707\n{line}")));
    let test = DirectShearTest::new(&sc, &specimen()).unwrap();
    let f = test.fines.clone().unwrap();
    let fine = test.world.bodies.material[f.first_body] as usize;
    let rock = test.world.bodies.material[0] as usize;
    (test, fine, rock)
}

#[test]
fn rolling_friction_of_the_fines_reaches_their_contacts_only() {
    use ballast_contact::Law;
    let (test, fine, rock) = coal_fines_with("rolling_friction = 0.3");
    let w = &test.world;
    let f = test.fines.clone().unwrap();
    assert_eq!(w.materials[fine].rolling_friction, 0.3);
    assert_eq!(w.materials[rock].rolling_friction, 0.0);
    assert_eq!(w.pair_law(fine, fine), Law::RollingLinear);
    assert_eq!(w.pair_law(fine, rock), Law::RollingLinear);
    assert_eq!(w.pair_parameters(rock, fine).rolling_friction, 0.3);
    assert_eq!(w.pair_law(rock, rock), Law::Linear);
    // the rolling stiffness shortens the fines' own critical step, by at most √(6/3.5)
    // (a sphere against a wall, docs/physics.md)
    let plain = DirectShearTest::new(&scene(&|t| t), &specimen()).unwrap();
    let own = |t: &DirectShearTest| t.world.critical_time_step_of(f.first_body);
    let ratio = own(&plain) / own(&test);
    assert!(
        ratio > 1.01 && ratio <= (6.0f64 / 3.5).sqrt() + 1e-12,
        "{ratio}"
    );
}

#[test]
fn adhesion_of_the_fines_reaches_their_contacts_only() {
    use ballast_contact::Law;
    let (test, fine, rock) = coal_fines_with("adhesion_j_m2 = 18.0");
    let w = &test.world;
    assert_eq!(w.materials[fine].adhesion_j_m2, 18.0);
    assert_eq!(w.materials[rock].adhesion_j_m2, 0.0);
    assert_eq!(w.pair_law(fine, fine), Law::Adhesive);
    assert_eq!(w.pair_law(fine, rock), Law::Adhesive);
    assert_eq!(w.pair_parameters(rock, fine).adhesion_j_m2, 18.0);
    assert_eq!(w.pair_law(rock, rock), Law::Linear);
    // adhesion leaves the stiffnesses, so the time step, as they were
    let plain = DirectShearTest::new(&scene(&|t| t), &specimen()).unwrap();
    assert_eq!(plain.world.dt_s, test.world.dt_s);
    // a negative work of adhesion is refused, naming the field
    let text = std::fs::read_to_string(scenes_dir().join("direct_shear_fouled.toml"))
        .unwrap()
        .replace(
            "void_ratio = 0.707",
            "void_ratio = 0.707\nadhesion_j_m2 = -1.0",
        );
    let err = DirectShearScene::parse(&text, scenes_dir()).unwrap_err();
    assert!(
        err.contains("fouling.coal") && err.contains("adhesion_j_m2"),
        "{err}"
    );
}

#[test]
fn light_clay_fines_settle_density_scaled_and_keep_their_mass() {
    let sc = scene(&|t| {
        t.replace("vci_percent = 40.0", "vci_percent = 5.0")
            .replace("preset = \"coal\"", "preset = \"clay\"")
    });
    let mut test = DirectShearTest::new(&sc, &specimen()).unwrap();
    let f = test.fines.clone().unwrap();
    let fines = f.first_body..f.first_body + f.count;
    let mass_before = test.world.bodies.mass.clone();
    let inertia_before = test.world.bodies.inertia.clone();
    let dt = test.world.dt_s;
    let z = |t: &DirectShearTest| mean_fines_height_m(t, &fines);
    let z0 = z(&test);
    let settled = test.settle_fines(0.05).unwrap().unwrap();
    let (steps, settle_dt, mass_scale) = (settled.steps, settled.step_s, settled.mass_scale);
    // A clay grain (0.6 mm, 2700 kg/m³) on kn 5.08e3 N/m has its own step under 10 test
    // steps: it is made heavier so that the settling step is 10 test steps (to round-off).
    assert!(mass_scale > 1.0, "{mass_scale}");
    assert!(
        (settle_dt / (SETTLE_STEP_RATIO * dt) - 1.0).abs() < 1e-9,
        "{settle_dt:e} vs {dt:e}"
    );
    assert!(steps > 100);
    // Afterwards every body has its own mass and inertia again, to the bit.
    assert_eq!(test.world.bodies.mass, mass_before);
    assert_eq!(test.world.bodies.inertia, inertia_before);
    assert_eq!(test.world.dt_s, dt);
    // Heavier or not, the fines fell under gravity (0.05 s at 0.3 g is 3.7 mm).
    assert!(z(&test) < z0 - 1e-3, "{z0} -> {}", z(&test));
}

/// The fines on their own step (multi-rate, the default) consolidate the fouled specimen as
/// the fines on the test's step do: after the same 40 000 steps the floor carries the same
/// share of the plate load and weight, and the fines move as fast (the two runs are two
/// realizations of a chaotic packing, so they agree in the mean, not in the bits; the test
/// prints both). The ratio is the largest within the
/// test's safety factor of the fines' critical step; `step_ratio = 1` switches it off.
#[test]
fn fines_on_their_own_step_consolidate_as_on_the_test_step() {
    let run = |ratio: &str| {
        let sc = scene(&|t| {
            t.replace("vci_percent = 40.0", "vci_percent = 20.0")
                .replace("step_ratio = 0 ", &format!("step_ratio = {ratio} "))
        });
        assert_eq!(sc.fouling.as_ref().unwrap().step_ratio.to_string(), ratio);
        let mut test = DirectShearTest::new(&sc, &small_sphere_specimen()).unwrap();
        test.settle_fines(0.4).unwrap();
        assert_eq!(test.fines_step_ratio(), 1, "not split before consolidation");
        test.consolidate(40_000).unwrap();
        let w = &test.world;
        let floor_n = -w.walls[test.walls.lower[0]].force_n.z;
        let plate_n = w.walls[test.walls.plate].force_n.z;
        let weight_n: f64 = w.bodies.mass.iter().map(|m| m * 9.81).sum();
        let (_, speed) = test.fines_state().unwrap();
        let f = test.fines.as_ref().unwrap();
        let largest = w.largest_multirate_ratio(f.first_body, sc.test.safety_factor);
        (
            test.fines_step_ratio(),
            largest,
            floor_n / (plate_n + weight_n),
            speed,
        )
    };
    let (one, _, share_1, speed_1) = run("1");
    let (auto, largest, share_auto, speed_auto) = run("0");
    eprintln!(
        "floor share {share_1:.3} / {share_auto:.3}, fines' mean speed {speed_1:.2e} / {speed_auto:.2e} m/s (every step / ratio {auto})"
    );
    assert_eq!(one, 1);
    // Coal among 5 mm spheres: 0.25 of 2·√(m/(3.5k)) is five test steps.
    assert!(largest >= 5, "{largest}");
    assert_eq!(auto, largest);
    assert!(
        (share_auto - share_1).abs() < 0.03,
        "floor share {share_1:.3} (every step) against {share_auto:.3} (ratio {auto})"
    );
    assert!(
        (speed_auto / speed_1 - 1.0).abs() < 0.5,
        "fines' mean speed {speed_1:.2e} against {speed_auto:.2e} m/s"
    );
}

/// A ratio above what the fines' critical step allows is refused, naming the field.
#[test]
fn a_fines_step_ratio_above_their_critical_step_is_refused() {
    let sc = scene(&|t| {
        t.replace("vci_percent = 40.0", "vci_percent = 20.0")
            .replace("step_ratio = 0 ", "step_ratio = 500 ")
    });
    let mut test = DirectShearTest::new(&sc, &small_sphere_specimen()).unwrap();
    assert_eq!(sc.fouling.as_ref().unwrap().step_ratio, 500);
    let e = test.consolidate(100).unwrap_err();
    assert!(
        e.contains("fouling.step_ratio = 500") && e.contains("critical time step"),
        "{e}"
    );
}

/// Fines beside a geogrid (seed 003: the grid–ballast interface in fouled ballast) take their
/// own step too: the grid's bodies come before the fines, its bonds join grid spheres only,
/// and the split world keeps every bond through settling and consolidation.
#[test]
fn fines_beside_a_geogrid_take_their_own_step() {
    let grid_section = std::fs::read_to_string(scenes_dir().join("direct_shear_geogrid.toml"))
        .unwrap()
        .split("\n[geogrid]\n")
        .nth(1)
        .map(|s| format!("\n[geogrid]\n{s}"))
        .unwrap();
    let sc = scene(&|t| t.replace("vci_percent = 40.0", "vci_percent = 20.0") + &grid_section);
    let spec = sc.geogrid_spec().unwrap().expect("the scene has a grid");
    let grid = ballast_labtests::geogrid::Geogrid::generate(&spec).unwrap();
    // The four layers of 5 mm spheres below the grid (at 39 mm, spheres up to 4 mm), the
    // plate above it.
    let mut specimen = small_sphere_specimen();
    let top = grid
        .spheres
        .iter()
        .map(|s| s.position_m[2] + s.radius_m)
        .fold(0.0, f64::max);
    assert!(top < 0.045, "grid top {top}");
    specimen.plate_z_m = 0.046;
    specimen.geogrid_positions_m = Some(grid.spheres.iter().map(|s| s.position_m).collect());
    let mut test = DirectShearTest::new(&sc, &specimen).unwrap();
    let (f, g) = (test.fines.clone().unwrap(), test.geogrid.clone().unwrap());
    assert!(f.count > 100, "{} fines", f.count);
    assert_eq!(
        g.first_body + g.count,
        f.first_body,
        "the grid before the fines"
    );
    assert_eq!(
        f.first_body + f.count,
        test.world.bodies.len(),
        "the fines last"
    );
    assert_eq!(
        test.world.bodies.kind[f.first_body..]
            .iter()
            .filter(|k| **k != BodyKind::Fine)
            .count(),
        0
    );
    let bonds = test.world.bond_set().len();
    assert!(bonds > 100, "{bonds} bonds");
    test.settle_fines(0.02).unwrap();
    test.consolidate(3000).unwrap();
    let largest = test
        .world
        .largest_multirate_ratio(f.first_body, sc.test.safety_factor);
    assert!(largest >= 2, "{largest}");
    assert_eq!(test.fines_step_ratio(), largest, "split beside the grid");
    assert_eq!(test.world.broken_bonds(), 0);
    assert_eq!(test.world.bond_set().len(), bonds);
}

#[test]
fn soft_fines_on_the_plate_barely_slow_its_servo() {
    use ballast_labtests::prepare::{pair_kn, plate_contacts};
    // Fines pressed against the plate (as adhesive clay sticks to it) must lower the servo's
    // gain bound α·A/(k_n·N_c·Δt) by their stiffness, not by their number: counted by
    // stiffness, the soft coal fines (k_n 1.27e4 against the ballast's 3.4e7 N/m on the plate)
    // add less than one contact between them.
    let (mut test, fine, _) = coal_fines_with("");
    let f = test.fines.clone().unwrap();
    let plate_z = test.walls.plate_z_m(&test.world);
    let r = test.world.spheres.radius[test.world.bodies.spheres[f.first_body].0 as usize];
    let on_plate = 8;
    for k in 0..on_plate {
        let b = f.first_body + k;
        test.world.bodies.pos[b] =
            ballast_core::Vec3::new(0.01 + 0.01 * k as f64, 0.05, plate_z - r + 1e-6);
    }
    test.world.invalidate_contact_lists();
    test.world.step().unwrap();
    let w = &test.world;
    let plate = test.walls.plate;
    let fines_on_plate = w
        .snapshot_contacts()
        .iter()
        .filter(|c| c.wall == Some(plate) && w.bodies.material[c.i] as usize == fine)
        .count();
    assert!(
        fines_on_plate >= on_plate,
        "{fines_on_plate} fines on the plate"
    );
    let raw = w.wall_contact_count(plate);
    let ballast_on_plate = raw - fines_on_plate;
    assert_eq!(
        plate_contacts(w, &test.walls).count,
        ballast_on_plate + 1,
        "the plate's contacts counted by stiffness (k_n {} N/m for one)",
        pair_kn(w)
    );
}
