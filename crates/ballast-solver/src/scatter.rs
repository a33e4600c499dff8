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

/// Where the pair loop of a sweep adds its results: each body's force and torque (the
/// bodies' own arrays, which the body pass then finishes in place), its slip energy, and
/// whether pairs add to it there (`false`: it gathers in its body pass).
///
/// Why the bodies' own arrays: the body pass writes them anyway, so a sum kept there costs no
/// cache line of its own (a separate 64-byte sum per body was one more stream of the step).
#[derive(Clone, Copy)]
pub(crate) struct ScatterTargets {
    force: *mut Vec3,
    torque: *mut Vec3,
    slip: *mut f64,
    adds: *const bool,
    len: usize,
}

// SAFETY: the sweep's plan gives each body's sums to one thread at a time (`sweep.rs`).
unsafe impl Send for ScatterTargets {}
unsafe impl Sync for ScatterTargets {}

impl ScatterTargets {
    /// No bodies (for a pair loop that adds to no sums).
    pub(crate) const NONE: ScatterTargets = ScatterTargets {
        force: std::ptr::null_mut(),
        torque: std::ptr::null_mut(),
        slip: std::ptr::null_mut(),
        adds: std::ptr::null(),
        len: 0,
    };

    /// The force and torque arrays `force` and `torque`, the slip sums `slip` and the choice
    /// `adds` of the same bodies.
    ///
    /// # Safety
    /// `force` and `torque` point to `slip.len()` elements each, valid while the targets are
    /// used, and read or written otherwise only as [`ScatterTargets::start`] and
    /// [`ScatterTargets::add_pair`] require.
    pub(crate) unsafe fn new(
        force: *mut Vec3,
        torque: *mut Vec3,
        slip: &mut [f64],
        adds: &[bool],
    ) -> Self {
        assert_eq!(
            slip.len(),
            adds.len(),
            "slip sums and targets of different lengths"
        );
        ScatterTargets {
            force,
            torque,
            slip: slip.as_mut_ptr(),
            adds: adds.as_ptr(),
            len: slip.len(),
        }
    }

    /// The number of bodies.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// Start body `k`'s sums: its force from its weight `weight`, its torque and slip from
    /// zero.
    ///
    /// # Safety
    /// `k < self.len()`, and no other thread reads or writes body `k`'s sums meanwhile.
    #[inline(always)]
    pub(crate) unsafe fn start(&self, k: usize, weight: Vec3) {
        *self.force.add(k) = weight;
        *self.torque.add(k) = Vec3::zeros();
        *self.slip.add(k) = 0.0;
    }

    /// Body `k`'s slip sum.
    ///
    /// # Safety
    /// `k < self.len()`, and no other thread writes it meanwhile.
    #[inline(always)]
    pub(crate) unsafe fn slip(&self, k: usize) -> f64 {
        *self.slip.add(k)
    }

    /// Set body `k`'s slip sum.
    ///
    /// # Safety
    /// `k < self.len()`, and no other thread reads or writes it meanwhile.
    #[inline(always)]
    unsafe fn set_slip(&self, k: usize, slip: f64) {
        *self.slip.add(k) = slip;
    }

    /// Whether the pairs add to the sums of both `bi` and `bj` (neither gathers).
    ///
    /// # Safety
    /// `bi, bj < self.len()`.
    #[inline(always)]
    pub(crate) unsafe fn both_add(&self, (bi, bj): (usize, usize)) -> bool {
        *self.adds.add(bi) & *self.adds.add(bj)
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
            *self.force.add(bi) += -force;
            *self.torque.add(bi) -= ti;
            *self.slip.add(bi) += half;
        }
        if *self.adds.add(bj) {
            *self.force.add(bj) += force;
            *self.torque.add(bj) += tj;
            *self.slip.add(bj) += half;
        }
    }
}

/// How the body pass gets a body's load.
pub(crate) trait BodyLoads {
    /// The load of body `k` (centre of mass `x`, weight `weight`; `summed`: its force and
    /// torque arrays' values now, which hold its pair sums where the pairs added to them).
    fn load<const EXTRAS: bool>(
        &self,
        k: usize,
        x: Vec3,
        weight: Vec3,
        summed: (Vec3, Vec3),
    ) -> BodyLoad;

    /// Where the pair sums are already in the bodies' force and torque arrays and in slip
    /// sums ([`Scattered`]): a chunk can add its few wall contacts apart, then read the sums
    /// as they stand.
    fn scattered(&self) -> Option<&Scattered<'_>> {
        None
    }
}

impl BodyLoads for LoadSources<'_> {
    #[inline(always)]
    fn load<const EXTRAS: bool>(
        &self,
        k: usize,
        x: Vec3,
        weight: Vec3,
        _: (Vec3, Vec3),
    ) -> BodyLoad {
        body_load::<EXTRAS>(self, k, x, weight)
    }
}

/// The loads of bodies whose pairs added to their force and torque (started from their
/// weights) and slip sums, finished with the body's walls.
pub(crate) struct Scattered<'a> {
    pub targets: ScatterTargets,
    /// The wall results and incidences (the pair ones are not read).
    pub walls: LoadSources<'a>,
}

impl Scattered<'_> {
    /// Add their wall contacts to the sums of the bodies `base..` of one chunk (centres of mass
    /// `x`, force and torque sums `force` and `torque`, as long as `x`): [`BodyLoads::load`]
    /// of each body that has any, so the sums are those the body pass would take. Why apart:
    /// few bodies touch a wall (1 895 of 100 000 on the bench bed), and a chunk without any is
    /// told by one comparison instead of a look at each body's list.
    ///
    /// # Safety
    /// The bodies' sums are this thread's alone meanwhile (a sweep's plan).
    #[inline(always)]
    pub(crate) unsafe fn add_walls(
        &self,
        base: usize,
        x: &[Vec3],
        force: &mut [Vec3],
        torque: &mut [Vec3],
    ) {
        let n = x.len();
        assert!(
            base + n <= self.targets.len && force.len() == n && torque.len() == n,
            "wall sums beyond the chunk"
        );
        let starts = &self.walls.wall_start[base..=base + n];
        if starts[0] == starts[n] {
            return;
        }
        for i in 0..n {
            if starts[i] == starts[i + 1] {
                continue;
            }
            let k = base + i;
            // The weight is already in the force sum (`start`).
            let l = self.load::<false>(k, x[i], Vec3::zeros(), (force[i], torque[i]));
            force[i] = l.force;
            torque[i] = l.torque;
            // SAFETY: k < len (asserted); the sums are this thread's, as the caller guarantees.
            unsafe { self.targets.set_slip(k, l.slip) };
        }
    }
}

impl BodyLoads for Scattered<'_> {
    #[inline(always)]
    fn scattered(&self) -> Option<&Scattered<'_>> {
        Some(self)
    }

    #[inline(always)]
    fn load<const EXTRAS: bool>(
        &self,
        k: usize,
        x: Vec3,
        _weight: Vec3,
        (force, torque): (Vec3, Vec3),
    ) -> BodyLoad {
        assert!(!EXTRAS, "pairs with extra parts do not scatter");
        assert!(k < self.targets.len, "body {k} beyond the pair sums");
        // SAFETY: k < len; the sweep's plan gives body k's sums to this thread alone now.
        let slip = unsafe { self.targets.slip(k) };
        let l = BodyLoad {
            force,
            torque,
            dashpot: (Vec3::zeros(), Vec3::zeros()),
            slip,
        };
        finish_load::<false>(l, &self.walls, k, x)
    }
}
