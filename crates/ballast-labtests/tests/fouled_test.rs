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
    let mut s = Specimen {
        length_m: 0.1,
        width_m: 0.1,
        height_m: 0.07,
        plate_z_m: 0.064,
        porosity: 0.0,
        templates: Vec::new(),
        particles,
        geogrid_positions_m: None,
    };
    s.porosity = 1.0 - s.solid_volume_m3() / (0.1 * 0.1 * 0.064);
    s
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
    let (steps, speed, settle_dt, mass_scale) = test.settle_fines(0.4).unwrap().unwrap();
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
    let (steps, _, settle_dt, mass_scale) = test.settle_fines(0.05).unwrap().unwrap();
    // A clay grain (0.6 mm, 2700 kg/m³) on kn 1.27e4 N/m has its own step under 10 test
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
