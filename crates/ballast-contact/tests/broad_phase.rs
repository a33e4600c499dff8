//! Broad phase against an O(n²) reference: exact pair sets, the skin criterion, groups, and
//! thread-count independence.

use ballast_contact::broad_phase::{sphere_moved_too_far, BroadPhase};
use ballast_core::Rng;
use proptest::prelude::*;

/// Every pair `i < j` of different groups with `|x_i - x_j|² < (r_i + r_j + skin)²`, sorted.
fn brute(c: &[[f64; 3]], r: &[f64], g: &[u32], skin: f64) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    for i in 0..c.len() {
        for j in i + 1..c.len() {
            let d = [c[j][0] - c[i][0], c[j][1] - c[i][1], c[j][2] - c[i][2]];
            let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let lim = r[i] + r[j] + skin;
            if d2 < lim * lim && g[i] != g[j] {
                out.push((i as u32, j as u32));
            }
        }
    }
    out
}

fn gap(c: &[[f64; 3]], r: &[f64], i: usize, j: usize) -> f64 {
    let d = [c[j][0] - c[i][0], c[j][1] - c[i][1], c[j][2] - c[i][2]];
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - r[i] - r[j]
}

fn check(c: &[[f64; 3]], r: &[f64], g: &[u32], skin: f64) -> BroadPhase {
    let mut bp = BroadPhase::new(skin);
    assert!(bp.update(c, r, g, false));
    assert_eq!(bp.pairs(), brute(c, r, g, skin).as_slice());
    bp
}

/// Polydisperse random set: radii log-uniform over `ratio`, positions uniform in a box holding
/// roughly the given solid fraction, or gathered around a few cluster centres.
fn random_set(
    seed: u64,
    n: usize,
    ratio: f64,
    fraction: f64,
    clustered: bool,
) -> (Vec<[f64; 3]>, Vec<f64>, Vec<u32>) {
    let mut rng = Rng::new(seed);
    let rmin = 0.75e-3;
    let r: Vec<f64> = (0..n).map(|_| rmin * ratio.powf(rng.uniform())).collect();
    let vol: f64 = r.iter().map(|r| 4.19 * r * r * r).sum();
    let side = (vol / fraction).cbrt().max(1e-3);
    let centres: Vec<[f64; 3]> = (0..4)
        .map(|_| [0.0; 3].map(|_: f64| rng.range(-side, side)))
        .collect();
    let c = (0..n)
        .map(|_| {
            if clustered {
                let o = centres[rng.below(centres.len())];
                let s = 0.1 * side;
                [
                    o[0] + s * rng.normal(),
                    o[1] + s * rng.normal(),
                    o[2] + s * rng.normal(),
                ]
            } else {
                [0.0; 3].map(|_: f64| rng.range(0.0, side))
            }
        })
        .collect();
    let ng = 1 + n as u64 / 3;
    let g = (0..n).map(|_| (rng.next_u64() % ng) as u32).collect();
    (c, r, g)
}

proptest! {
    // 300 cases by default; PROPTEST_CASES=n for a longer soak.
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(300)
    ))]

    #[test]
    fn equals_brute_force(
        seed in any::<u64>(),
        n in 0usize..300,
        ratio in 1.0f64..30.0,
        fraction in 0.05f64..0.8,
        clustered in any::<bool>(),
        skin_frac in 0.0f64..1.5,
        offset in prop_oneof![Just(0.0), -1e3f64..1e3],
    ) {
        let (mut c, r, g) = random_set(seed, n, ratio, fraction, clustered);
        for p in &mut c {
            p[0] += offset;
            p[2] -= offset;
        }
        let skin = skin_frac * 0.75e-3;
        let mut bp = BroadPhase::new(skin);
        bp.update(&c, &r, &g, false);
        let expected = brute(&c, &r, &g, skin);
        prop_assert_eq!(bp.pairs(), expected.as_slice());
    }

    /// Explicit sphere lists (shrinkable to a handful of spheres) with arbitrary radii.
    #[test]
    fn equals_brute_force_small(
        spheres in prop::collection::vec(
            ((-0.05f64..0.05, -0.05f64..0.05, -0.05f64..0.05), 0.0005f64..0.02, 0u32..4),
            0..40,
        ),
        skin in 0.0f64..0.002,
    ) {
        let c: Vec<[f64; 3]> = spheres.iter().map(|s| [s.0 .0, s.0 .1, s.0 .2]).collect();
        let r: Vec<f64> = spheres.iter().map(|s| s.1).collect();
        let g: Vec<u32> = spheres.iter().map(|s| s.2).collect();
        let mut bp = BroadPhase::new(skin);
        bp.update(&c, &r, &g, false);
        let expected = brute(&c, &r, &g, skin);
        prop_assert_eq!(bp.pairs(), expected.as_slice());
    }
}

#[test]
fn bimodal_uses_two_levels_and_matches() {
    let mut rng = Rng::new(7);
    let mut c = Vec::new();
    let mut r = Vec::new();
    for _ in 0..60 {
        c.push([0.0; 3].map(|_: f64| rng.range(0.0, 0.2)));
        r.push(0.02);
    }
    for _ in 0..2000 {
        c.push([0.0; 3].map(|_: f64| rng.range(0.0, 0.2)));
        r.push(0.00075);
    }
    let g: Vec<u32> = (0..c.len() as u32).collect();
    let bp = check(&c, &r, &g, 0.2e-3);
    assert_eq!(bp.levels().len(), 2);
    assert!(!bp.pairs().is_empty());
}

#[test]
fn wide_spread_uses_several_levels_and_matches() {
    let (c, r, g) = random_set(11, 3000, 30.0, 0.5, false);
    let bp = check(&c, &r, &g, 0.3e-3);
    assert!(bp.levels().len() >= 4, "{:?}", bp.levels());
    assert!(bp.pairs().len() > 1000);
}

#[test]
fn touching_exactly_at_skin_is_not_listed() {
    // gap == skin exactly (all values exact in binary): not < skin, so not a pair.
    let c = [[0.0, 0.0, 0.0], [3.5, 0.0, 0.0], [0.0, 3.25, 0.0]];
    let r = [1.0, 2.0, 2.0];
    let bp = check(&c, &r, &[0, 1, 2], 0.5);
    assert_eq!(bp.pairs(), &[(0, 2)]);
}

#[test]
fn empty_single_and_coincident() {
    check(&[], &[], &[], 0.1);
    check(&[[1.0, 2.0, 3.0]], &[0.5], &[0], 0.1);
    // All centres equal, zero skin and zero radii: degenerate sizes must not break the grid.
    let c = vec![[0.25; 3]; 10];
    check(&c, &[0.0; 10], &(0..10).collect::<Vec<_>>(), 0.0);
    check(&c, &[0.1; 10], &(0..10).collect::<Vec<_>>(), 0.0);
}

#[test]
fn far_outlier_does_not_hide_pairs() {
    // One sphere kilometres away stretches the box far beyond 2^20 fine cells per axis, so the
    // cell coordinates clamp; the result must stay exact.
    let (mut c, mut r, mut g) = random_set(3, 500, 25.0, 0.4, true);
    c.push([5.0e3, -4.0e3, 1.0e4]);
    r.push(0.02);
    g.push(u32::MAX);
    check(&c, &r, &g, 0.2e-3);
}

#[test]
fn groups_are_never_paired() {
    // A compact cluster of overlapping spheres: all in one group → no pairs at all.
    let (c, r, _) = random_set(5, 400, 20.0, 2.0, true);
    let bp = check(&c, &r, &vec![9; c.len()], 1e-3);
    assert!(bp.pairs().is_empty());
    // Two groups: only cross pairs.
    let g: Vec<u32> = (0..c.len()).map(|k| (k % 2) as u32).collect();
    let bp = check(&c, &r, &g, 1e-3);
    assert!(!bp.pairs().is_empty());
    assert!(bp
        .pairs()
        .iter()
        .all(|&(i, j)| g[i as usize] != g[j as usize]));
}

#[test]
fn skin_criterion() {
    let skin = 0.4e-3;
    let (c0, r, g) = random_set(21, 3000, 25.0, 0.55, false);
    let mut bp = BroadPhase::new(skin);
    assert!(bp.update(&c0, &r, &g, false));
    assert_eq!(bp.rebuilds(), 1);
    let listed = bp.pairs().to_vec();

    // Nothing moved: no rebuild.
    assert!(!bp.update(&c0, &r, &g, false));
    // Every sphere moves by just under skin/2 in a random direction (opposite directions for
    // neighbours are the worst case): no rebuild, and every overlapping pair is listed.
    let mut rng = Rng::new(99);
    let moved: Vec<[f64; 3]> = c0
        .iter()
        .map(|p| {
            let v = [rng.normal(), rng.normal(), rng.normal()];
            let l = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            let s = 0.499 * skin / l;
            [p[0] + s * v[0], p[1] + s * v[1], p[2] + s * v[2]]
        })
        .collect();
    assert!(!bp.update(&moved, &r, &g, false));
    assert_eq!(bp.rebuilds(), 1);
    assert_eq!(bp.pairs(), listed.as_slice());
    let mut overlaps = 0;
    for (i, j) in brute(&moved, &r, &g, 0.0) {
        assert!(gap(&moved, &r, i as usize, j as usize) < 0.0);
        assert!(
            listed.binary_search(&(i, j)).is_ok(),
            "missed contact {i}-{j}"
        );
        overlaps += 1;
    }
    assert!(overlaps > 0, "test set has no contacts");

    // One sphere moves by a bit more than skin/2: rebuild, and exact again.
    let mut far = moved.clone();
    far[17][1] += 0.51 * skin;
    assert!(bp.update(&far, &r, &g, false));
    assert_eq!(bp.rebuilds(), 2);
    assert_eq!(bp.pairs(), brute(&far, &r, &g, skin).as_slice());

    // Growth counts as drift; so do forced rebuilds, count and group changes.
    let mut grown = r.clone();
    grown[3] += 0.6 * skin;
    assert!(bp.update(&far, &grown, &g, false));
    assert!(bp.update(&far, &grown, &g, true));
    let mut g2 = g.clone();
    g2[0] = u32::MAX;
    assert!(bp.update(&far, &grown, &g2, false));
    assert!(bp.update(&far[1..], &grown[1..], &g2[1..], false));
    assert_eq!(bp.rebuilds(), 6);
    assert_eq!(
        bp.pairs(),
        brute(&far[1..], &grown[1..], &g2[1..], skin).as_slice()
    );
}

#[test]
fn nan_position_forces_rebuild_without_panic() {
    let (mut c, r, g) = random_set(8, 200, 10.0, 0.5, false);
    let mut bp = BroadPhase::new(1e-4);
    bp.update(&c, &r, &g, false);
    c[5][0] = f64::NAN;
    assert!(bp.update(&c, &r, &g, false));
    assert!(bp.pairs().iter().all(|&(i, j)| i != 5 && j != 5));
}

#[test]
fn same_pairs_for_one_two_and_three_threads() {
    // Large enough for many work chunks; clustered so chunks carry very different loads.
    let (c, r, g) = random_set(42, 40_000, 27.0, 0.6, true);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let mut bp = BroadPhase::new(0.3e-3);
                bp.update(&c, &r, &g, false);
                bp.pairs().to_vec()
            })
    };
    let one = run(1);
    assert!(one.len() > 10_000);
    assert!(one.windows(2).all(|w| w[0] < w[1]), "not strictly sorted");
    assert_eq!(one, run(2));
    assert_eq!(one, run(3));
}

#[test]
fn buffers_are_reused_and_results_stable_across_rebuilds() {
    let (c, r, g) = random_set(4, 5000, 25.0, 0.5, false);
    let mut bp = BroadPhase::new(0.2e-3);
    bp.update(&c, &r, &g, true);
    let first = bp.pairs().to_vec();
    let ptr = bp.pairs().as_ptr();
    for _ in 0..3 {
        bp.update(&c, &r, &g, true);
        assert_eq!(bp.pairs(), first.as_slice());
    }
    assert_eq!(bp.pairs().as_ptr(), ptr, "pair buffer was reallocated");
}

proptest! {
    /// A caller that judges each sphere against `reference()` as it moves it, and passes the
    /// verdict to `update_judged`, rebuilds exactly when `update` would: for any moves, growth
    /// and change of group since the build.
    #[test]
    fn judging_each_sphere_rebuilds_as_update_does(
        spheres in prop::collection::vec(
            ((-0.05f64..0.05, -0.05f64..0.05, -0.05f64..0.05), 0.0005f64..0.02, 0u32..4),
            1..40,
        ),
        moves in prop::collection::vec(
            ((-1e-3f64..1e-3, -1e-3f64..1e-3, -1e-3f64..1e-3), -1e-4f64..3e-4, 0u32..20),
            1..40,
        ),
        skin in 1e-4f64..0.002,
        scale in prop_oneof![Just(0.0), 0.0f64..1.0],
    ) {
        let mut c: Vec<[f64; 3]> = spheres.iter().map(|s| [s.0 .0, s.0 .1, s.0 .2]).collect();
        let mut r: Vec<f64> = spheres.iter().map(|s| s.1).collect();
        let mut g: Vec<u32> = spheres.iter().map(|s| s.2).collect();
        let (c0, r0, g0) = (c.clone(), r.clone(), g.clone());
        let (mut judged, mut plain) = (BroadPhase::new(skin), BroadPhase::new(skin));
        judged.update(&c, &r, &g, false);
        plain.update(&c, &r, &g, false);
        // one move per sphere (cycling through the moves), scaled down to none at all so that a
        // change of group alone is tried too
        for (k, m) in moves.iter().cycle().take(c.len()).enumerate() {
            c[k] = [
                c[k][0] + scale * m.0 .0,
                c[k][1] + scale * m.0 .1,
                c[k][2] + scale * m.0 .2,
            ];
            r[k] = (r[k] + scale * m.1).max(1e-4);
            if m.2 == 0 {
                g[k] += 1;
            }
        }
        let reference = judged.reference().expect("built");
        let stale = (0..c.len()).any(|k| {
            sphere_moved_too_far(
                (c[k], r[k], g[k]),
                (reference.centers[k], reference.radii[k], reference.group[k]),
                reference.half_skin_m,
            )
        });
        let rebuilt = judged.update_judged(&c, &r, &g, stale);
        prop_assert_eq!(rebuilt, plain.update(&c, &r, &g, false));
        prop_assert_eq!(judged.pairs(), plain.pairs());
        // and both rebuild exactly on the documented criterion
        let expected = (0..c.len()).any(|k| {
            let drift = ((c[k][0] - c0[k][0]).powi(2)
                + (c[k][1] - c0[k][1]).powi(2)
                + (c[k][2] - c0[k][2]).powi(2))
            .sqrt()
                + (r[k] - r0[k]).max(0.0);
            drift > 0.5 * skin || g[k] != g0[k]
        });
        prop_assert_eq!(rebuilt, expected);
    }

    /// The test of a whole reference part gives the verdict of the test of each sphere, for
    /// any drift, growth or shrinking, change of group and NaN, in any of its branches (no
    /// growth, some growth, something odd).
    #[test]
    fn a_part_is_judged_as_its_spheres(
        spheres in prop::collection::vec(
            (
                (-0.05f64..0.05, -0.05f64..0.05, -0.05f64..0.05),
                0.0005f64..0.02,
                (-6e-4f64..6e-4, -6e-4f64..6e-4, -6e-4f64..6e-4),
                prop_oneof![Just(0.0), -1e-4f64..0.0, -1e-4f64..3e-4],
                prop_oneof![8 => Just(0u32), 1 => 1u32..3],
                prop_oneof![20 => Just(false), 1 => Just(true)],
            ),
            1..60,
        ),
        skin in 1e-4f64..0.002,
        range in (0usize..60, 0usize..60),
    ) {
        let mut bp = BroadPhase::new(skin);
        let c0: Vec<[f64; 3]> = spheres.iter().map(|s| [s.0 .0, s.0 .1, s.0 .2]).collect();
        let r0: Vec<f64> = spheres.iter().map(|s| s.1).collect();
        let g0: Vec<u32> = (0..spheres.len() as u32).collect();
        bp.update(&c0, &r0, &g0, true);
        let reference = bp.reference().expect("built");
        let c: Vec<[f64; 3]> = spheres
            .iter()
            .map(|s| {
                let x = [s.0 .0 + s.2 .0, s.0 .1 + s.2 .1, s.0 .2 + s.2 .2];
                if s.5 { [f64::NAN, x[1], x[2]] } else { x }
            })
            .collect();
        let r: Vec<f64> = spheres.iter().map(|s| s.1 + s.3).collect();
        let g: Vec<u32> = spheres.iter().enumerate().map(|(k, s)| k as u32 + s.4).collect();
        let n = spheres.len();
        let (a, b) = (range.0 % (n + 1), range.1 % (n + 1));
        let part = a.min(b)..a.max(b);
        let then = reference.part(part.clone());
        let each = part.clone().any(|k| {
            sphere_moved_too_far((c[k], r[k], g[k]), (c0[k], r0[k], g0[k]), reference.half_skin_m)
        });
        prop_assert_eq!(
            then.moved_too_far(&c[part.clone()], &r[part.clone()], &g[part]),
            each
        );
    }
}
