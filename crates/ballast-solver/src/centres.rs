//! The spheres' world centres written, and judged for the neighbour list, in a sweep right
//! after a chunk's bodies move, for the next step of a [`crate::World::run_steps`] (which then
//! skips `World::update_sphere_positions_of`, the pass over every sphere at the start of a
//! step).
//!
//! Why in the sweep: the bodies a chunk just moved, and the centres its pairs just read, are
//! still in cache; the pass at the start of the next step read them all again from memory
//! (about a twelfth of a step's time on the bench bed). Inside a run nothing moves the bodies
//! between two steps, so the centres written then are the ones the pass would write, with the
//! same operations (to the bit), judged as it judges them.

use std::sync::atomic::{AtomicBool, Ordering};

use ballast_contact::broad_phase::Reference;
use ballast_core::{Quat, Vec3};

/// Writes the sphere centres of the bodies a sweep moves, and judges them.
pub(crate) struct CentreWriter<'a> {
    pos: *mut [f64; 3],
    n_spheres: usize,
    offset: &'a [Vec3],
    radius: &'a [f64],
    body: &'a [u32],
    spheres_of: &'a [(u32, u32)],
    isotropic: &'a [bool],
    reference: Reference<'a>,
    stale: AtomicBool,
}

// SAFETY: each body's spheres are written by the one thread that moves the body (a sweep's
// plan), and read by no other meanwhile.
unsafe impl Send for CentreWriter<'_> {}
unsafe impl Sync for CentreWriter<'_> {}

impl<'a> CentreWriter<'a> {
    /// A writer of the centres `pos` of spheres with offsets `offset`, radii `radius` and
    /// bodies `body`, of bodies whose spheres are `spheres_of` and single spheres
    /// `isotropic`, judged against `reference` (of every sphere).
    ///
    /// # Safety
    /// `pos` points to `radius.len()` centres, valid while the writer is used, and read or
    /// written otherwise only as [`CentreWriter::place`] requires.
    pub(crate) unsafe fn new(
        pos: *mut [f64; 3],
        (offset, radius, body): (&'a [Vec3], &'a [f64], &'a [u32]),
        (spheres_of, isotropic): (&'a [(u32, u32)], &'a [bool]),
        reference: Reference<'a>,
    ) -> Self {
        let n = radius.len();
        assert!(
            offset.len() == n
                && body.len() == n
                && reference.centers.len() == n
                && reference.radii.len() == n
                && reference.group.len() == n
                && isotropic.len() == spheres_of.len(),
            "sphere arrays of different lengths"
        );
        CentreWriter {
            pos,
            n_spheres: n,
            offset,
            radius,
            body,
            spheres_of,
            isotropic,
            reference,
            stale: AtomicBool::new(false),
        }
    }

    /// Place the spheres of bodies `first..` (their centres of mass `x`, orientations `q`)
    /// and judge them, with `World::update_sphere_positions_of`'s operations.
    ///
    /// # Safety
    /// No other thread reads or writes these bodies' sphere centres meanwhile.
    pub(crate) unsafe fn place(&self, first: usize, x: &[Vec3], q: &[Quat]) {
        let n = x.len();
        if n == 0 {
            return;
        }
        assert!(q.len() == n && first + n <= self.spheres_of.len());
        // A body's spheres follow the last body's: the chunk's are one run.
        let s0 = self.spheres_of[first].0 as usize;
        let (sl, nl) = self.spheres_of[first + n - 1];
        let range = s0..(sl + nl) as usize;
        assert!(range.end <= self.n_spheres, "spheres beyond the arrays");
        // SAFETY: within the centres (asserted); this thread's alone, as the caller
        // guarantees.
        let out = unsafe { std::slice::from_raw_parts_mut(self.pos.add(s0), range.len()) };
        let iso = &self.isotropic[first..first + n];
        if range.len() == n && iso.iter().fold(true, |a, &b| a & b) {
            // Single spheres, one per body.
            for (p, x) in out.iter_mut().zip(x) {
                *p = (*x).into();
            }
        } else {
            for (i, (x, q)) in x.iter().zip(q).enumerate() {
                let (b0, nb) = self.spheres_of[first + i];
                let own = b0 as usize - s0..(b0 + nb) as usize - s0;
                let offset = &self.offset[b0 as usize..(b0 + nb) as usize];
                if iso[i] {
                    for p in &mut out[own] {
                        *p = (*x).into();
                    }
                } else {
                    let rot = *q.to_rotation_matrix().matrix();
                    for (p, off) in out[own].iter_mut().zip(offset) {
                        *p = (x + rot * off).into();
                    }
                }
            }
        }
        let then = self.reference.part(range.clone());
        if then.moved_too_far(out, &self.radius[range.clone()], &self.body[range]) {
            self.stale.store(true, Ordering::Relaxed);
        }
    }

    /// Whether a sphere placed so far asks for a rebuild of the neighbour list.
    pub(crate) fn stale(&self) -> bool {
        self.stale.load(Ordering::Relaxed)
    }
}
