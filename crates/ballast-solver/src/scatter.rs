//! A sweep's pair results added to their bodies as the pairs come, instead of each body
//! gathering them from its incidence list in its body pass.
//!
//! Why: a body's incidence list holds every candidate pair of its spheres (about six per
//! sphere on the bench bed, a third of them touching); the gather read each one's flag at
//! random and branched on it, and read each touching result back from memory. Added as they
//! come, the results go to bodies whose sums are in cache (the pair's first body is the
//! chunk's own, its second about one layer of the packing later).
//!
//! What keeps the bits: a body's incidences are in pair order, and the pairs come in pair
//! order, so each body adds the same terms in the same order as `accumulate::body_load`, from
//! the same start, its weight (set just before the first pair that adds to it: `sweep.rs`);
//! `finish_load` then adds its wall contacts as there. The pairs add only to bodies of their
//! own block (a sweep's plan); a body that pairs of two blocks reach (in a head) keeps
//! gathering after all the blocks are done.

use ballast_core::Vec3;

use crate::accumulate::{body_load, finish_load, BodyLoad, LoadSources};

/// One body's weight and the sum of its sphere pairs this step, summed as the pairs come. One
/// cache line per body.
#[repr(C, align(64))]
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct PairSum {
    /// The body's weight and the sum of the pairs' forces on it, N.
    pub force: Vec3,
    /// Sum of their torques about the body's centre of mass, N·m.
    pub torque: Vec3,
    /// Half of each pair's slip energy, J.
    pub slip: f64,
}

/// Where the pair loop of a sweep adds its results: each body's [`PairSum`], and whether
/// pairs add to it there (`false`: it gathers in its body pass).
#[derive(Clone, Copy)]
pub(crate) struct ScatterTargets {
    sums: *mut PairSum,
    adds: *const bool,
    len: usize,
}

// SAFETY: the sweep's plan gives each body's sum to one thread at a time (`sweep.rs`).
unsafe impl Send for ScatterTargets {}
unsafe impl Sync for ScatterTargets {}

impl ScatterTargets {
    /// No bodies (for a pair loop that adds to no sums).
    pub(crate) const NONE: ScatterTargets = ScatterTargets {
        sums: std::ptr::null_mut(),
        adds: std::ptr::null(),
        len: 0,
    };

    /// The sums `sums` and the choice `adds` of the same bodies.
    pub(crate) fn new(sums: &mut [PairSum], adds: &[bool]) -> Self {
        assert_eq!(
            sums.len(),
            adds.len(),
            "pair sums and targets of different lengths"
        );
        ScatterTargets {
            sums: sums.as_mut_ptr(),
            adds: adds.as_ptr(),
            len: sums.len(),
        }
    }

    /// The number of bodies.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// Start body `k`'s sum from its weight `weight`.
    ///
    /// # Safety
    /// `k < self.len()`, and no other thread reads or writes body `k`'s sum meanwhile.
    #[inline(always)]
    pub(crate) unsafe fn start(&self, k: usize, weight: Vec3) {
        *self.sums.add(k) = PairSum {
            force: weight,
            torque: Vec3::zeros(),
            slip: 0.0,
        };
    }

    /// Add the result of a touching pair of bodies `bi` and `bj`: `force` on `j`, its torques
    /// `(ti, tj)` about the centres of mass of `i` and `j` (`(point − x) × force` each), slip
    /// energy `friction`.
    ///
    /// `body_load` adds `(point − x_i) × (−force)` on the `i` side; subtracting `ti` instead
    /// gives a term that differs from it at most in the sign of a zero, which changes no bit of
    /// a sum that starts from +0 (a sum of such terms is never −0).
    ///
    /// # Safety
    /// `bi, bj < self.len()`, and no other thread reads or writes the sums of the bodies that
    /// pairs add to meanwhile.
    #[inline(always)]
    pub(crate) unsafe fn add_pair(
        &self,
        (bi, bj): (usize, usize),
        force: Vec3,
        (ti, tj): (Vec3, Vec3),
        friction: f64,
    ) {
        let half = 0.5 * friction;
        if *self.adds.add(bi) {
            let s = &mut *self.sums.add(bi);
            s.force += -force;
            s.torque -= ti;
            s.slip += half;
        }
        if *self.adds.add(bj) {
            let s = &mut *self.sums.add(bj);
            s.force += force;
            s.torque += tj;
            s.slip += half;
        }
    }
}

/// How the body pass gets a body's load.
pub(crate) trait BodyLoads {
    /// The load of body `k` (centre of mass `x`, weight `weight`).
    fn load<const EXTRAS: bool>(&self, k: usize, x: Vec3, weight: Vec3) -> BodyLoad;
}

impl BodyLoads for LoadSources<'_> {
    #[inline(always)]
    fn load<const EXTRAS: bool>(&self, k: usize, x: Vec3, weight: Vec3) -> BodyLoad {
        body_load::<EXTRAS>(self, k, x, weight)
    }
}

/// The loads of bodies whose pairs added to their [`PairSum`]s (started from their weights),
/// finished with the body's walls.
pub(crate) struct Scattered<'a> {
    pub targets: ScatterTargets,
    /// The wall results and incidences (the pair ones are not read).
    pub walls: LoadSources<'a>,
}

impl BodyLoads for Scattered<'_> {
    #[inline(always)]
    fn load<const EXTRAS: bool>(&self, k: usize, x: Vec3, _weight: Vec3) -> BodyLoad {
        assert!(!EXTRAS, "pairs with extra parts do not scatter");
        assert!(k < self.targets.len, "body {k} beyond the pair sums");
        // SAFETY: k < len; the sweep's plan gives body k's sum to this thread alone now.
        let s = unsafe { *self.targets.sums.add(k) };
        let l = BodyLoad {
            force: s.force,
            torque: s.torque,
            dashpot: (Vec3::zeros(), Vec3::zeros()),
            slip: s.slip,
        };
        finish_load::<false>(l, &self.walls, k, x)
    }
}
