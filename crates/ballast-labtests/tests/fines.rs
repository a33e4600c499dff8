//! Fines placed in the voids of a ballast specimen: no overlap (checked by brute force against
//! the solver's own sphere positions), the VCI reached (seed 001 Eq. 1), determinism, the
//! jammed-voids error, and the overlap property on random packings.

use std::path::Path;

use ballast_core::{ClumpTemplate, Material, Rng, Vec3};
use ballast_labtests::fines::{place_fines, FinesError, FinesOptions, FinesPlacement};
use ballast_labtests::vci::COAL;
use ballast_labtests::{Specimen, SpecimenParticle};
use ballast_solver::timestep::TimeStep;
use ballast_solver::WorldBuilder;
use proptest::prelude::*;

fn templates() -> Vec<ClumpTemplate> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/templates/ballast9");
    (1..=3)
        .map(|k| ClumpTemplate::from_json_file(&dir.join(format!("rock0{k}.json"))).unwrap())
        .collect()
}

/// `n` clumps (15 spheres each) scaled to an equal-volume diameter of about `d_m`, at random
/// positions and orientations in an L × B × H box (they may overlap each other: the fines only
/// need the ballast's spheres).
fn clump_specimen(n: usize, d_m: f64, size_m: [f64; 3], seed: u64) -> Specimen {
    let templates = templates();
    let mut rng = Rng::new(seed);
    let particles = (0..n)
        .map(|k| {
            let t = k % templates.len();
            let v = std::f64::consts::PI / 6.0 * (d_m * rng.range(0.8, 1.2)).powi(3);
            let s = (v / templates[t].mass_properties().volume_m3).cbrt();
            let m = 0.5 * d_m;
            SpecimenParticle {
                template: Some(t),
                scale: s,
                position_m: [
                    rng.range(m, size_m[0] - m),
                    rng.range(m, size_m[1] - m),
                    rng.range(m, size_m[2] - m),
                ],
                orientation: rng.unit_quaternion(),
            }
        })
        .collect();
    finish(templates, particles, size_m)
}

fn finish(
    templates: Vec<ClumpTemplate>,
    particles: Vec<SpecimenParticle>,
    s: [f64; 3],
) -> Specimen {
    let mut sp = Specimen {
        length_m: s[0],
        width_m: s[1],
        height_m: s[2],
        plate_z_m: s[2],
        porosity: 0.0,
        templates,
        particles,
        geogrid_positions_m: None,
    };
    sp.porosity = 1.0 - sp.solid_volume_m3() / (s[0] * s[1] * s[2]);
    sp
}

/// World positions and radii of the ballast spheres as the solver places them.
fn solver_spheres(sp: &Specimen) -> Vec<(Vec3, f64)> {
    let w = WorldBuilder {
        materials: vec![Material {
            name: "ballast".into(),
            density_kg_m3: 2700.0,
            kn_n_m: 5.2e7,
            ks_n_m: 5.2e7,
            friction: 0.8,
            damping_ratio: 0.0,
            rolling_friction: 0.0,
            adhesion_j_m2: 0.0,
        }],
        bodies: sp.body_defs(),
        time_step: TimeStep::SafetyFactor(0.2),
        ..WorldBuilder::default()
    }
    .build()
    .unwrap();
    (0..w.spheres.len())
        .map(|k| (Vec3::from(w.spheres.pos[k]), w.spheres.radius[k]))
        .collect()
}

/// Largest overlaps (ballast, walls, fines) by checking every pair.
fn brute_force(sp: &Specimen, f: &FinesPlacement) -> (f64, f64, f64) {
    let ballast = solver_spheres(sp);
    let r = f.placed_radii_m();
    let c: Vec<Vec3> = f.centres_m.iter().map(|p| Vec3::from(*p)).collect();
    let ext = [sp.length_m, sp.width_m, sp.plate_z_m];
    let (mut ob, mut ow, mut of) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..c.len() {
        for (x, rb) in &ballast {
            ob = ob.max(rb + r[i] - (c[i] - x).norm());
        }
        for ax in 0..3 {
            ow = ow.max(r[i] - c[i][ax]).max(c[i][ax] + r[i] - ext[ax]);
        }
        for j in 0..i {
            of = of.max(r[i] + r[j] - (c[i] - c[j]).norm());
        }
    }
    (ob, ow, of)
}

/// VCI of a placement recomputed from its fines (seed 001 Eq. 1 in volumes):
/// (1 + e_f)·ΣV_fine/(L·B·h − V_b)·100.
fn vci_of(sp: &Specimen, f: &FinesPlacement, e_f: f64) -> f64 {
    let v_void = sp.length_m * sp.width_m * sp.plate_z_m - sp.solid_volume_m3();
    let v_f: f64 = f
        .radii_m
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum();
    (1.0 + e_f) * v_f / v_void * 100.0
}

const BOX: [f64; 3] = [0.08, 0.08, 0.06];

fn small() -> Specimen {
    clump_specimen(40, 0.022, BOX, 11)
}

#[test]
fn fines_never_overlap_ballast_walls_or_each_other() {
    let sp = small();
    let o = FinesOptions::from_preset(&COAL, 1);
    let f = place_fines(&sp, 30.0, &o).unwrap();
    assert!(f.count > 1000, "a test of {} fines proves little", f.count);
    let (ob, ow, of) = brute_force(&sp, &f);
    // Tolerance 0: the acceptance test is d ≥ R + r; rounding of d (|d| ~ 0.02 m) is ~1e-17 m,
    // so 1e-15 m separates "touching" from "overlapping" by a factor of ~100.
    for (what, o) in [("ballast", ob), ("walls", ow), ("fines", of)] {
        assert!(o <= 1e-15, "fines overlap the {what} by {o} m");
    }
    // The placement's own report agrees with the brute force (same quantities, same rounding).
    assert!((f.max_overlap_with_ballast_m - ob.max(0.0)).abs() <= 1e-15);
    assert!((f.max_overlap_with_walls_m - ow.max(0.0)).abs() <= 1e-15);
    assert!((f.max_overlap_between_fines_m - of.max(0.0)).abs() <= 1e-15);
}

#[test]
fn vci_reached_is_within_1_percent_of_the_target() {
    let sp = small();
    let o = FinesOptions::from_preset(&COAL, 2);
    for target in [10.0, 20.0, 40.0] {
        let f = place_fines(&sp, target, &o).unwrap();
        assert_eq!(f.count, f.target_count);
        let vci = vci_of(&sp, &f, COAL.index.void_ratio);
        // Same formula, summed in another order: equal to ~1e-13.
        assert!((vci - f.vci_percent_reached).abs() < 1e-10 * vci);
        // Monodisperse: the count is rounded to the nearest fine, so the error is at most half
        // a fine out of f.count (≥ 700 here, < 0.08 %); acceptance asks for 1 % relative.
        let rel = (vci - target).abs() / target;
        assert!(
            rel <= 0.5 / f.count as f64 + 1e-12,
            "VCI {vci} for {target}"
        );
        assert!(rel < 0.01);
        // The amount is seed 001 Eq. 1 read backwards: V_f/V_b = VCI/100 · e_b/(1 + e_f).
        let ratio = f.volume_m3 / sp.solid_volume_m3();
        let expected = vci / 100.0 * f.ballast_void_ratio / (1.0 + f.fines_void_ratio);
        assert!((ratio - expected).abs() < 1e-12 * expected);
    }
}

#[test]
fn same_seed_same_fines_and_another_seed_other_fines() {
    let sp = small();
    let o = FinesOptions::from_preset(&COAL, 5);
    let a = place_fines(&sp, 25.0, &o).unwrap();
    let b = place_fines(&sp, 25.0, &o).unwrap();
    assert_eq!(a, b);
    let bits = |f: &FinesPlacement| -> Vec<u64> {
        f.centres_m.iter().flatten().map(|x| x.to_bits()).collect()
    };
    assert_eq!(bits(&a), bits(&b));
    let c = place_fines(&sp, 25.0, &FinesOptions { seed: 6, ..o }).unwrap();
    assert_eq!(c.count, a.count);
    assert_ne!(bits(&a), bits(&c));
}

#[test]
fn an_impossible_target_says_the_largest_vci_reached_and_that_is_reachable() {
    let sp = small();
    let o = FinesOptions::from_preset(&COAL, 3);
    // VCI 100 % of coal needs a solid fraction of the voids of 1/(1 + 0.707) = 0.59, far above
    // the jamming of random sequential addition (0.38 in open space).
    let err = place_fines(&sp, 100.0, &o).unwrap_err();
    let FinesError::Unreachable {
        reached_vci_percent,
        ref placement,
        ..
    } = err
    else {
        panic!("expected Unreachable, got {err}");
    };
    let msg = err.to_string();
    assert!(msg.contains("target_vci_percent"), "{msg}");
    assert!(msg.contains(&format!("{reached_vci_percent:.2}")), "{msg}");
    assert!(reached_vci_percent > 20.0 && reached_vci_percent < 100.0);
    // The jammed packing itself is free of overlap.
    let (ob, ow, of) = brute_force(&sp, placement);
    assert!(ob.max(ow).max(of) <= 1e-15);
    // Asking for 0.5 % less than what was reached succeeds: with the same seed the process is
    // the same up to the smaller count, so its fines are some of the jammed packing's (both
    // lists are in space-filling order, not in the order of placement).
    let f = place_fines(&sp, reached_vci_percent * 0.995, &o).unwrap();
    let bits = |c: &[f64; 3]| c.map(f64::to_bits);
    let jammed: std::collections::HashSet<[u64; 3]> =
        placement.centres_m.iter().map(bits).collect();
    assert!(f.count < placement.count);
    assert!(f.centres_m.iter().all(|c| jammed.contains(&bits(c))));
}

#[test]
fn a_tolerance_bounds_the_overlaps_and_a_spread_keeps_the_vci() {
    let sp = small();
    let mut o = FinesOptions::from_preset(&COAL, 4);
    o.overlap_tolerance_m = 0.05 * COAL.grain_radius_m;
    o.radius_spread = 0.2;
    let f = place_fines(&sp, 30.0, &o).unwrap();
    let (ob, ow, of) = brute_force(&sp, &f);
    // Overlaps up to the tolerance are allowed, never more (plus rounding, see above).
    for o2 in [ob, ow, of] {
        assert!(o2 <= o.overlap_tolerance_m + 1e-15, "{o2}");
    }
    let r = &f.radii_m;
    assert!(r.iter().all(|&x| (1.2e-3..=1.8e-3).contains(&x)));
    // Fines are added until the next would overshoot by more than half its volume: within
    // half the largest fine's volume of the target, i.e. well under 1 % for ~1000 fines.
    let vci = vci_of(&sp, &f, COAL.index.void_ratio);
    assert!((vci - 30.0).abs() / 30.0 < 0.01, "VCI {vci}");
}

#[test]
fn fines_placed_small_count_at_full_size() {
    let sp = small();
    let mut o = FinesOptions::from_preset(&COAL, 8);
    o.placement_radius_factor = 0.8;
    let f = place_fines(&sp, 30.0, &o).unwrap();
    assert!(f.placed_radii_m().iter().all(|&r| r == 0.8 * 1.5e-3));
    let (ob, ow, of) = brute_force(&sp, &f);
    assert!(ob.max(ow).max(of) <= 1e-15);
    let vci = vci_of(&sp, &f, COAL.index.void_ratio);
    assert!((vci - 30.0).abs() / 30.0 < 0.01);
    let defs = f.body_defs(2);
    assert_eq!(defs.len(), f.count);
    assert_eq!(defs[0].kind, ballast_core::BodyKind::Fine);
    assert_eq!(defs[0].material, 2);
}

#[test]
fn bad_inputs_name_the_field() {
    let sp = small();
    let base = FinesOptions::from_preset(&COAL, 1);
    let cases: Vec<(FinesOptions, f64, &str)> = vec![
        (
            FinesOptions {
                radius_m: 0.0,
                ..base.clone()
            },
            20.0,
            "radius_m",
        ),
        (
            FinesOptions {
                radius_spread: 0.7,
                ..base.clone()
            },
            20.0,
            "radius_spread",
        ),
        (
            FinesOptions {
                overlap_tolerance_m: 1e-3,
                ..base.clone()
            },
            20.0,
            "overlap_tolerance_m",
        ),
        (
            FinesOptions {
                placement_radius_factor: 1.5,
                ..base.clone()
            },
            20.0,
            "placement_radius_factor",
        ),
        (
            FinesOptions {
                fines_void_ratio: -1.0,
                ..base.clone()
            },
            20.0,
            "fines_void_ratio",
        ),
        (
            FinesOptions {
                max_failures_per_cell: 0,
                ..base.clone()
            },
            20.0,
            "max_failures_per_cell",
        ),
        (base.clone(), -5.0, "target_vci_percent"),
        (base.clone(), 120.0, "target_vci_percent"),
        (base.clone(), f64::NAN, "target_vci_percent"),
    ];
    for (o, vci, field) in cases {
        match place_fines(&sp, vci, &o) {
            Err(FinesError::Input(m)) => assert!(m.contains(field), "{field}: {m}"),
            other => panic!("{field}: expected an input error, got {other:?}"),
        }
    }
    let mut bad = sp.clone();
    bad.particles[3].template = Some(99);
    assert!(place_fines(&bad, 20.0, &base)
        .unwrap_err()
        .to_string()
        .contains("particles[3]"));
    let mut full = sp.clone();
    full.plate_z_m = 0.0;
    assert!(place_fines(&full, 20.0, &base)
        .unwrap_err()
        .to_string()
        .contains("plate_z_m"));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, .. ProptestConfig::default() })]

    /// Random packings of single spheres of very different sizes: whatever the placement
    /// returns (done or jammed), no fine overlaps anything.
    #[test]
    fn fines_never_overlap_on_random_packings(
        seed in 0u64..1_000_000,
        n in 1usize..25,
        vci in 5.0f64..60.0,
        r_fine in 0.8e-3f64..2.0e-3,
        tol_frac in prop_oneof![Just(0.0), 0.0f64..0.1],
    ) {
        let size = [0.05, 0.04, 0.035];
        let mut rng = Rng::new(seed);
        let particles = (0..n).map(|_| {
            let r = rng.range(2e-3, 12e-3);
            SpecimenParticle {
                template: None,
                scale: r,
                position_m: [rng.range(0.0, size[0]), rng.range(0.0, size[1]), rng.range(0.0, size[2])],
                orientation: [1.0, 0.0, 0.0, 0.0],
            }
        }).collect();
        let sp = finish(Vec::new(), particles, size);
        prop_assume!(sp.porosity > 0.05);
        let o = FinesOptions {
            radius_m: r_fine,
            overlap_tolerance_m: tol_frac * r_fine,
            seed,
            ..FinesOptions::from_preset(&COAL, seed)
        };
        let f = match place_fines(&sp, vci, &o) {
            Ok(f) => f,
            Err(FinesError::Unreachable { placement, .. }) => *placement,
            Err(e) => return Err(TestCaseError::fail(e.to_string())),
        };
        let (ob, ow, of) = brute_force(&sp, &f);
        let tol = o.overlap_tolerance_m + 1e-15;
        prop_assert!(ob <= tol && ow <= tol && of <= tol, "{ob} {ow} {of} > {tol}");
    }
}
