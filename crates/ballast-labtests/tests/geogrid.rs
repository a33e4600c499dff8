//! The biaxial geogrid of seed 003: geometry, bonds, clamps, the strain of its ribs, and its
//! stiffness and breaking in a small DEM pull test.

use std::collections::HashSet;

use ballast_core::Vec3;
use ballast_labtests::geogrid::{Edge, Geogrid, GeogridMaterial, GeogridSpec, GridRole};
use ballast_solver::timestep::TimeStep;
use ballast_solver::{World, WorldBuilder};
use std::f64::consts::PI;

fn full_size() -> Geogrid {
    Geogrid::generate(&GeogridSpec::seed_003(0.3, 0.3, 0.1)).unwrap()
}

#[test]
fn seed_003_grid_in_the_300_mm_box() {
    let g = full_size();
    // Pitch 44 mm (40 mm aperture + 4 mm rib): 7 junction lines each way fit in 300 mm with
    // the 4 mm junctions inside (6·44 = 264 ≤ 292 < 7·44).
    assert_eq!(g.spec.pitch_m(), 0.044);
    assert_eq!(g.junction_lines, [7, 7]);
    assert_eq!(g.apertures(), 36);
    let junctions = g
        .spheres
        .iter()
        .filter(|s| matches!(s.role, GridRole::Junction(..)))
        .count();
    assert_eq!(junctions, 49);
    // 36 mm between junction surfaces hold exactly 9 touching 4 mm rib spheres.
    assert_eq!(g.spheres_per_segment, 9);
    assert_eq!(g.segments.len(), 2 * 7 * 6);
    let ribs = g.spheres.iter().filter(|s| s.role == GridRole::Rib).count();
    assert_eq!(ribs, 84 * 9);
    // Outer junctions 18 mm from each wall: 3 tail spheres (centres 12, 8, 4 mm) per rib end.
    let tails = g.clamped.len();
    assert_eq!(tails, 14 * 2 * 3);
    assert_eq!(g.spheres.len(), 49 + 756 + 84);
    // Every sphere in the plane, inside the box.
    for s in &g.spheres {
        let [x, y, z] = s.position_m;
        assert_eq!(z, 0.1);
        assert!(x - s.radius_m >= -1e-12 && x + s.radius_m <= 0.3 + 1e-12);
        assert!(y - s.radius_m >= -1e-12 && y + s.radius_m <= 0.3 + 1e-12);
    }
    // Clear opening between neighbouring x-ribs: pitch − rib width = 40 mm.
    let ys: Vec<f64> = {
        let mut v: Vec<f64> = g
            .spheres
            .iter()
            .filter_map(|s| match s.role {
                GridRole::Junction(0, _) => Some(s.position_m[1]),
                _ => None,
            })
            .collect();
        v.sort_by(f64::total_cmp);
        v
    };
    for w in ys.windows(2) {
        let opening = (w[1] - 0.002) - (w[0] + 0.002);
        assert!((opening - 0.040).abs() < 1e-12, "{opening}");
    }
    // Clamped spheres are exactly the tails, and are fixed bodies.
    let defs = g.body_defs(3);
    for (k, d) in defs.iter().enumerate() {
        assert_eq!(d.fixed, matches!(g.spheres[k].role, GridRole::Tail(_)));
        assert_eq!(d.material, 3);
        assert_eq!(d.kind, ballast_core::BodyKind::Grid);
    }
}

#[test]
fn bonds_join_exactly_the_touching_neighbours() {
    let g = full_size();
    let s = &g.spheres;
    let bonded: HashSet<(usize, usize)> =
        g.bonds.iter().map(|&(a, b)| (a.min(b), a.max(b))).collect();
    assert_eq!(bonded.len(), g.bonds.len(), "no bond twice");
    // Each rib chain of 67 spheres has 66 bonds; 14 ribs.
    assert_eq!(g.bonds.len(), 14 * 66);
    for i in 0..s.len() {
        for j in i + 1..s.len() {
            let d = (Vec3::from(s[i].position_m) - Vec3::from(s[j].position_m)).norm();
            let gap = d - s[i].radius_m - s[j].radius_m;
            // Positions are sums of a few mm-sized terms: rounding ~1e-17 m; 1e-12 m tells
            // touching from apart (the next sphere is ≥ 4 mm away).
            assert!(gap > -1e-12, "spheres {i} and {j} overlap by {}", -gap);
            let touching = gap.abs() < 1e-12;
            assert_eq!(
                touching,
                bonded.contains(&(i, j)),
                "pair {i}, {j}: gap {gap}"
            );
        }
    }
}

#[test]
fn uniform_stretch_of_one_percent_reads_one_percent_on_every_x_rib() {
    let g = full_size();
    let x0 = 0.15;
    let moved: Vec<[f64; 3]> = g
        .rest_positions_m()
        .iter()
        .map(|p| [x0 + 1.01 * (p[0] - x0), p[1], p[2]])
        .collect();
    let st = g.strain(&moved).unwrap();
    assert_eq!(st.segments.len(), 84);
    for r in &st.segments {
        if r.along_x {
            // 1.01·Δx − Δx over Δx = 0.01 up to rounding of 44 mm differences (~1e-15).
            assert!((r.strain_x - 0.01).abs() < 1e-12, "{}", r.strain_x);
            assert!((r.axial_strain - 0.01).abs() < 1e-12);
        } else {
            // A y-rib keeps its junctions' x-distance (zero) and its length.
            assert!(r.strain_x.abs() < 1e-12 && r.axial_strain.abs() < 1e-12);
        }
    }
    assert!((st.max_strain_percent - 1.0).abs() < 1e-10);
    // The CSV has its header with units and one row per segment.
    let dir = std::env::temp_dir().join(format!("ballast-geogrid-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("geogrid_strain.csv");
    st.write_csv(&path).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "segment,rib,x_m,y_m,x_start_m,y_start_m,x_end_m,y_end_m,strain_x_percent,axial_strain_percent"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 84);
    let first_x = rows
        .iter()
        .find(|r| r.split(',').nth(1) == Some("x"))
        .unwrap();
    let pct: f64 = first_x.split(',').nth(8).unwrap().parse().unwrap();
    assert!((pct - 1.0).abs() < 1e-10);
    // Wrong input is refused, naming it.
    assert!(g.strain(&moved[1..]).unwrap_err().0.contains("positions_m"));
}

/// A 2 × 1 aperture grid (3 × 2 junction lines) with two tail spheres per rib end; the x-wall
/// tails are clamped (XMin still, XMax pulled), the y-wall tails are left free.
fn pull_world(strength_pa: f64) -> (Geogrid, World, f64) {
    let spec = GeogridSpec::seed_003(0.112, 0.068, 0.0);
    let g = Geogrid::generate(&spec).unwrap();
    let mat = GeogridMaterial::seed_003();
    let mut defs = g.body_defs(0);
    for (k, s) in g.spheres.iter().enumerate() {
        defs[k].fixed = matches!(s.role, GridRole::Tail(Edge::XMin | Edge::XMax));
    }
    let mut w = WorldBuilder {
        materials: vec![mat.material.clone()],
        bodies: defs,
        local_damping: 0.7,
        time_step: TimeStep::SafetyFactor(0.2),
        ..WorldBuilder::default()
    }
    .build()
    .unwrap();
    let mut bond = mat.bond;
    bond.normal_strength_pa = strength_pa;
    bond.shear_strength_pa = strength_pa;
    assert_eq!(g.bond_in_world(&mut w, 0, bond).unwrap(), 0);
    // The bonds lowered the critical step below the one chosen at build: choose again.
    w.set_time_step(TimeStep::SafetyFactor(0.2)).unwrap();
    let ka = bond.normal_stiffness_pa_m * PI * 1e-3f64.powi(2); // R̄ = 0.5·2 mm for every bond
    (g, w, ka)
}

fn ends(g: &Geogrid, edge: Edge) -> Vec<usize> {
    (0..g.spheres.len())
        .filter(|&k| g.spheres[k].role == GridRole::Tail(edge))
        .collect()
}

fn run(w: &mut World, steps: usize) {
    for _ in 0..steps {
        w.step().unwrap();
    }
}

#[test]
fn pulled_grid_has_the_stiffness_of_its_x_ribs_in_parallel() {
    let (g, mut w, ka) = pull_world(f64::INFINITY);
    assert_eq!(g.junction_lines, [3, 2]);
    let (lo, hi) = (ends(&g, Edge::XMin), ends(&g, Edge::XMax));
    assert_eq!(
        (lo.len(), hi.len()),
        (4, 4),
        "two tails per end of two x-ribs"
    );
    let v = 1e-3;
    let (pull, settle) = (20_000, 60_000);
    let stage = |w: &mut World| {
        for &k in &hi {
            w.bodies.vel[k] = Vec3::x() * v;
        }
        run(w, pull);
        for &k in &hi {
            w.bodies.vel[k] = Vec3::zeros();
        }
        run(w, settle);
        let f: f64 = lo.iter().map(|&k| w.bodies.force[k].x).sum();
        (w.bodies.pos[hi[0]].x, f)
    };
    let (x1, f1) = stage(&mut w);
    let (x2, f2) = stage(&mut w);
    let stiffness = (f2 - f1) / (x2 - x1);
    // Each x-rib is a chain of 24 bonds of stiffness k̄n·A, of which the two between clamped
    // tails (at either end) do not stretch: 22 springs in series, k̄nA/22 (= E·A/L with
    // E = k̄n·ℓ_bond, L = Σℓ_bond); two ribs in parallel. The y-ribs move rigidly with
    // their junctions and carry nothing.
    let expected = 2.0 * ka / 22.0;
    // At rest every bond of a rib carries the same force; 60 000 steps are ~40 periods of the
    // grid's lowest axial mode, which local damping (α = 0.7) brings far below 1e-6.
    assert!(
        (stiffness - expected).abs() <= 1e-6 * expected,
        "grid stiffness {stiffness} N/m, 2·k̄nA/22 = {expected} N/m"
    );
    assert_eq!(w.broken_bonds(), 0);
    // The strain read from the world: each junction-to-junction segment of an x-rib is 10
    // bonds carrying the rib force f2/2, so its stretch is 10·(f2/2)/(k̄nA) over 44 mm.
    let st = g.strain(&g.positions_in_world(&w, 0)).unwrap();
    let seg_strain = 10.0 * (0.5 * f2) / ka / 0.044;
    for r in &st.segments {
        if r.along_x {
            assert!(
                (r.strain_x - seg_strain).abs() <= 1e-5 * seg_strain,
                "{} vs {seg_strain}",
                r.strain_x
            );
        } else {
            // Both junctions of a y-rib move alike (by symmetry): nothing beyond rounding of
            // positions ~0.1 m (1e-17) over 44 mm.
            assert!(r.strain_x.abs() < 1e-12, "{}", r.strain_x);
        }
    }
    assert!((st.max_strain_percent - 100.0 * seg_strain).abs() <= 1e-3 * seg_strain);
}

#[test]
fn bonds_break_only_when_pulled_past_their_strength() {
    // Strength 1 MPa: a bond breaks in pure tension at Δu = σ̄c/k̄n = 0.22 µm, a rib of 22
    // deforming bonds at about 4.9 µm of pull.
    let strength = 1.0e6;
    let kn = GeogridMaterial::seed_003().bond.normal_stiffness_pa_m;
    let rib_break_m = 22.0 * strength / kn;
    for (pull_m, should_break) in [(0.5 * rib_break_m, false), (3.0 * rib_break_m, true)] {
        let (g, mut w, _) = pull_world(strength);
        let (lo, hi) = (ends(&g, Edge::XMin), ends(&g, Edge::XMax));
        let v = 1e-3;
        let steps = (pull_m / v / w.dt_s).ceil() as usize;
        for &k in &hi {
            w.bodies.vel[k] = Vec3::x() * v;
        }
        run(&mut w, steps);
        for &k in &hi {
            w.bodies.vel[k] = Vec3::zeros();
        }
        run(&mut w, 30_000);
        let f: f64 = lo.iter().map(|&k| w.bodies.force[k].x).sum();
        let broken = w.broken_bonds();
        let recorded = w.snapshot_bonds().iter().filter(|b| b.broken).count() as u64;
        assert_eq!(broken, recorded, "each break counted once");
        if should_break {
            // Each of the two x-ribs must break to let go; after that the clamp at x = 0
            // feels nothing (a broken rib carries no force; rounding only).
            assert!(broken >= 2, "{broken} broken");
            assert!(f.abs() < 1e-9, "clamp still pulled by {f} N");
        } else {
            // Half the breaking pull, held: the quasi-static bond stress is half the strength
            // and the pull is slow (v = 1 mm/s against a wave speed of ~km/s), so no bond
            // reaches it.
            assert_eq!(broken, 0);
            assert!(f > 0.0);
        }
    }
}

#[test]
fn bad_specs_name_the_field() {
    let mut s = GeogridSpec::seed_003(0.3, 0.3, 0.1);
    s.aperture_m = -1.0;
    assert!(Geogrid::generate(&s).unwrap_err().0.contains("aperture_m"));
    let mut s = GeogridSpec::seed_003(0.3, 0.3, 0.1);
    s.junction_radius_m = 0.001;
    assert!(Geogrid::generate(&s)
        .unwrap_err()
        .0
        .contains("junction_radius_m"));
    let s = GeogridSpec::seed_003(0.03, 0.3, 0.1);
    assert!(Geogrid::generate(&s).unwrap_err().0.contains("length_m"));
    let s = GeogridSpec::seed_003(0.3, 0.3, f64::NAN);
    assert!(Geogrid::generate(&s).unwrap_err().0.contains("z_m"));
}
