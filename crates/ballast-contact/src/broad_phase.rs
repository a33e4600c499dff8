//! Broad phase for strongly polydisperse sphere sets: a multilevel grid with a Verlet
//! neighbour list (Ogarko & Luding 2012, "A fast multilevel algorithm for contact detection of
//! arbitrarily polydisperse objects", Comput. Phys. Commun. 183).
//!
//! Why not one uniform grid: its cells must fit the largest sphere, so with 20 mm ballast and
//! 0.75 mm fines a cell holds dozens of fines and every fine is tested against all of them in
//! 27 cells. Here spheres are binned into levels by size, each level has cells sized to its own
//! largest sphere, and each pair is searched from the smaller sphere in the few cells of the
//! larger one's level that can hold a partner (details in `docs/broad-phase.md`).
//!
//! Guarantee: right after a build the list holds exactly the pairs `(i, j)`, `i < j`, of
//! different groups with `|x_i - x_j|² < (r_i + r_j + skin)²` (surface gap < skin). It is
//! rebuilt as soon as some sphere's drift since the build, `|Δx| + max(Δr, 0)`, exceeds
//! `skin / 2`; until then the gap of any unlisted pair is still >= 0, so no overlapping pair is
//! ever missing.

mod grid;
mod levels;
mod radix;

pub use levels::LevelInfo;

/// Default ratio of the cell sizes of consecutive levels (see [`BroadPhase::with_level_ratio`]).
pub const DEFAULT_LEVEL_RATIO: f64 = 2.0;

/// What the list was built against: the centres, radii and groups of the last build, and half
/// the skin. A caller that moves the spheres can test them as it writes them
/// ([`Reference::moved_too_far`], a chunk at a time with [`Reference::part`]) and pass the
/// verdict to [`BroadPhase::update_judged`], instead of the broad phase reading every centre
/// again.
#[derive(Debug, Clone, Copy)]
pub struct Reference<'a> {
    /// Centres at the last build, m.
    pub centers: &'a [[f64; 3]],
    /// Radii at the last build, m.
    pub radii: &'a [f64],
    /// Groups at the last build.
    pub group: &'a [u32],
    /// Half the Verlet skin, m.
    pub half_skin_m: f64,
}

impl Reference<'_> {
    /// Whether one of the spheres now at `centers`, `radii` and `group` (as many as the
    /// reference holds) asks for a rebuild: [`sphere_moved_too_far`] of one of them, exactly.
    /// Why not that test sphere by sphere: in the usual case, where no sphere grew, it is the
    /// largest drift against half the skin, a loop without a branch per sphere.
    #[inline]
    pub fn moved_too_far(&self, centers: &[[f64; 3]], radii: &[f64], group: &[u32]) -> bool {
        let n = centers.len();
        assert!(
            radii.len() == n
                && group.len() == n
                && self.centers.len() == n
                && self.radii.len() == n
                && self.group.len() == n,
            "spheres and reference of different lengths"
        );
        let (mut largest, mut odd, mut grew) = (0.0f64, false, false);
        for k in 0..n {
            let (c, c0) = (centers[k], self.centers[k]);
            // `sphere_moved_too_far`'s operations.
            let d = [c[0] - c0[0], c[1] - c0[1], c[2] - c0[2]];
            let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let grow = radii[k] - self.radii[k];
            largest = if d2 > largest { d2 } else { largest };
            odd |= d2.is_nan() | grow.is_nan() | (group[k] != self.group[k]);
            grew |= grow > 0.0;
        }
        let half = self.half_skin_m;
        if odd {
            true
        } else if grew {
            (0..n).any(|k| {
                sphere_moved_too_far(
                    (centers[k], radii[k], group[k]),
                    (self.centers[k], self.radii[k], self.group[k]),
                    half,
                )
            })
        } else {
            largest > half * half
        }
    }

    /// The reference of spheres `range` alone (its indices start at 0).
    pub fn part(&self, range: std::ops::Range<usize>) -> Self {
        Self {
            centers: &self.centers[range.clone()],
            radii: &self.radii[range.clone()],
            group: &self.group[range],
            half_skin_m: self.half_skin_m,
        }
    }
}

/// Whether a sphere now at (centre, radius, group) asks for a rebuild of a list built with it
/// at `then`: drift |Δx| + max(Δr, 0) beyond `half_skin_m`, a new group, or a NaN.
#[inline(always)]
pub fn sphere_moved_too_far(
    now: ([f64; 3], f64, u32),
    then: ([f64; 3], f64, u32),
    half_skin_m: f64,
) -> bool {
    let ((c, r, g), (c0, r0, g0)) = (now, then);
    let d = [c[0] - c0[0], c[1] - c0[1], c[2] - c0[2]];
    let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
    let grow = r - r0;
    let half = half_skin_m;
    // NaN (position or radius) also asks for a rebuild; the common no-growth case needs no
    // square root.
    d2.is_nan()
        | grow.is_nan()
        | (g != g0)
        | if grow > 0.0 {
            d2.sqrt() + grow > half
        } else {
            d2 > half * half
        }
}

/// Candidate sphere pairs for the narrow phase, kept as a Verlet list.
pub struct BroadPhase {
    skin: f64,
    level_ratio: f64,
    grid: grid::MultilevelGrid,
    ref_centers: Vec<[f64; 3]>,
    ref_radii: Vec<f64>,
    ref_group: Vec<u32>,
    pairs: Vec<(u32, u32)>,
    rebuilds: u64,
    built: bool,
}

impl BroadPhase {
    /// `skin_m`: Verlet skin; pairs are listed when the gap between sphere surfaces < skin_m.
    pub fn new(skin_m: f64) -> Self {
        Self::with_level_ratio(skin_m, DEFAULT_LEVEL_RATIO)
    }

    /// As [`new`](Self::new), with the ratio `q > 1` of the search sizes (`2r + skin`) bounding
    /// consecutive grid levels. Smaller `q` means more levels to visit per sphere, larger `q`
    /// more small spheres per cell of a level; `benches/broad_phase.rs` compares 2, 3 and 4.
    pub fn with_level_ratio(skin_m: f64, level_ratio: f64) -> Self {
        assert!(
            skin_m.is_finite() && skin_m >= 0.0,
            "broad phase: skin must be finite and >= 0, got {skin_m}"
        );
        assert!(
            level_ratio.is_finite() && level_ratio > 1.0,
            "broad phase: level ratio must be > 1, got {level_ratio}"
        );
        Self {
            skin: skin_m,
            level_ratio,
            grid: grid::MultilevelGrid::default(),
            ref_centers: Vec::new(),
            ref_radii: Vec::new(),
            ref_group: Vec::new(),
            pairs: Vec::new(),
            rebuilds: 0,
            built: false,
        }
    }

    /// Bring the list up to date for the current sphere centres; rebuilds only when some sphere
    /// moved more than skin/2 since the last build (or the sphere count changed, or `force`).
    /// `group[k]`: spheres with equal group (same rigid clump) are never paired.
    /// Returns true when it rebuilt (the pair list changed).
    ///
    /// A sphere's growth counts as movement (radius expansion during packing), and a change of
    /// `group` also triggers a rebuild.
    pub fn update(
        &mut self,
        centers: &[[f64; 3]],
        radii: &[f64],
        group: &[u32],
        force: bool,
    ) -> bool {
        check_lengths(centers, radii, group);
        let stale = force
            || !self.built
            || centers.len() != self.ref_centers.len()
            || self.drift_exceeded(centers, radii, group);
        self.update_judged(centers, radii, group, stale)
    }

    /// What the list was built against; `None` before the first build.
    pub fn reference(&self) -> Option<Reference<'_>> {
        self.built.then_some(Reference {
            centers: &self.ref_centers,
            radii: &self.ref_radii,
            group: &self.ref_group,
            half_skin_m: 0.5 * self.skin,
        })
    }

    /// As [`update`](Self::update), with the drift, growth and group test already made by the
    /// caller for every sphere against [`reference`](Self::reference): `stale` is its verdict
    /// (or `force`). Still rebuilds when the list was never built or the sphere count changed.
    pub fn update_judged(
        &mut self,
        centers: &[[f64; 3]],
        radii: &[f64],
        group: &[u32],
        stale: bool,
    ) -> bool {
        check_lengths(centers, radii, group);
        if !(stale || !self.built || centers.len() != self.ref_centers.len()) {
            return false;
        }
        self.rebuild(centers, radii, group);
        true
    }

    /// Candidate pairs (i < j), sorted lexicographically, deterministic whatever the thread count.
    pub fn pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }

    /// Number of rebuilds so far.
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// The Verlet skin, m.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    /// The grid levels of the last build, fine to coarse.
    pub fn levels(&self) -> &[LevelInfo] {
        self.grid.levels()
    }

    /// True when some sphere drifted more than skin/2 since the last build (NaN counts as
    /// drifted, so a broken state is rebuilt rather than trusted).
    fn drift_exceeded(&self, centers: &[[f64; 3]], radii: &[f64], group: &[u32]) -> bool {
        use rayon::prelude::*;
        let Some(reference) = self.reference() else {
            return true;
        };
        // Plain loops over fixed chunks, no early exit: the compiler keeps them branch-free
        // (an element-wise parallel iterator called a closure per sphere).
        const CHUNK: usize = 2048;
        centers.par_chunks(CHUNK).enumerate().any(|(chunk, c)| {
            let base = chunk * CHUNK;
            let range = base..base + c.len();
            reference
                .part(range.clone())
                .moved_too_far(c, &radii[range.clone()], &group[range])
        })
    }

    fn rebuild(&mut self, centers: &[[f64; 3]], radii: &[f64], group: &[u32]) {
        assert!(
            radii.iter().all(|r| r.is_finite() && *r >= 0.0),
            "broad phase: radii must be finite and >= 0"
        );
        self.ref_centers.clear();
        self.ref_centers.extend_from_slice(centers);
        self.ref_radii.clear();
        self.ref_radii.extend_from_slice(radii);
        self.ref_group.clear();
        self.ref_group.extend_from_slice(group);
        self.grid.build(
            centers,
            radii,
            group,
            self.skin,
            self.level_ratio,
            &mut self.pairs,
        );
        self.rebuilds += 1;
        self.built = true;
    }
}

/// One radius and one group per centre, and sphere indices that fit the pair list's `u32`.
fn check_lengths(centers: &[[f64; 3]], radii: &[f64], group: &[u32]) {
    let n = centers.len();
    assert!(
        radii.len() == n && group.len() == n,
        "broad phase: {n} centres but {} radii and {} groups",
        radii.len(),
        group.len()
    );
    assert!(
        n <= u32::MAX as usize,
        "broad phase: more than 2^32 spheres"
    );
}

impl std::fmt::Debug for BroadPhase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BroadPhase")
            .field("skin", &self.skin)
            .field("level_ratio", &self.level_ratio)
            .field("spheres", &self.ref_centers.len())
            .field("pairs", &self.pairs.len())
            .field("rebuilds", &self.rebuilds)
            .field("levels", &self.levels())
            .finish()
    }
}
