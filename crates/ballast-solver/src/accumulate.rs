//! Contact forces for every candidate pair, then their sums per body and per wall.
//!
//! Each pair writes only its own slot; each body then sums its incidences in list order. No
//! atomics and no order that depends on the thread count, so the bits never change with it.
//! The per-body sum ([`body_load`]) is called from the body pass of `integrate.rs`, so a body's
//! load is summed and used while its state is in cache, in one sweep over the bodies.

use ballast_contact::laws::linear::LinearLaw;
use ballast_contact::narrow::sphere_sphere;
use ballast_contact::{ContactForce, ContactHistory, ContactKinematics, Law, Overlap};
use ballast_core::Vec3;
use rayon::prelude::*;

use crate::contacts::{ContactSet, PairExtra, PairForce, PairOut, EXTRA, LIVE, SIDE_J, TOUCHING};
use crate::integrate::BodyChunk;
use crate::pair_lanes::{linear_chunk_in_lanes, ChunkSlots};
use crate::{SolverError, World};

impl PairOut {
    /// The result of a sphere–wall contact that touches this step.
    #[inline]
    fn touching(f: &ContactForce, ov: &Overlap) -> Self {
        PairOut {
            force: f.force_on_j_n,
            point: ov.point_m,
            moment: f.moment_on_j_n_m,
            damp_force: f.damping_force_on_j_n,
            friction: f.friction_dissipated_j,
            depth: ov.depth_m,
            active: true,
        }
    }
}

/// Whether a law's result has a part beyond force, point, slip and depth.
#[inline(always)]
fn has_extra(f: &ContactForce) -> bool {
    f.damping_force_on_j_n != Vec3::zeros() || f.moment_on_j_n_m != Vec3::zeros()
}

/// Pairs per parallel work item; fixed, so chunk sums do not depend on the thread count.
pub(crate) const CHUNK: usize = 1024;

/// Bodies per parallel work item of the body pass: about 2048 spheres' work (a clump carries
/// the work of all its spheres), at most 256 bodies, and at least 16 items when the world has
/// that many bodies, so a test of a few hundred clumps still splits over the threads. It
/// depends on the world's size only, never on the thread count, so the chunk sums do not
/// either.
pub(crate) fn body_chunk(n_bodies: usize, n_spheres: usize) -> usize {
    let spheres_per_body = (n_spheres / n_bodies.max(1)).max(1);
    (2048 / spheres_per_body)
        .min(n_bodies.div_ceil(16))
        .clamp(8, 256)
}

/// Sphere–wall pairs per parallel work item.
const WALL_CHUNK: usize = 512;

/// Per-chunk results of the pair loop.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ChunkStats {
    worst_fraction: f64,
    worst_pair: u32,
    /// Some touching pair of the chunk carried a dashpot force or an extra moment.
    extras: bool,
    /// Touching pairs (counted by the two-lane loop alone, for a sweep's balance).
    pub touching: u32,
}

/// What the contacts (and gravity) of one body add up to this step.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BodyLoad {
    /// Unbalanced force, N.
    pub force: Vec3,
    /// Unbalanced torque about the centre of mass, N·m.
    pub torque: Vec3,
    /// Dashpot part of force and torque (zero unless summed with `EXTRAS`).
    pub dashpot: (Vec3, Vec3),
    /// Slip energy booked to the body: half of each body–body contact, all of a wall contact, J.
    pub slip: f64,
}

/// The sign of a pair's result on one of its bodies: the sign bit to flip (none on the `j`
/// side, whose force the pair stores; all on the `i` side).
#[derive(Clone, Copy)]
struct SideSign(u64);

/// The [`SideSign`] of incidence `e`. Flipping the sign bit is exactly IEEE negation; as a
/// mask it needs no branch, where a branch on the side (taken half the time, at random) was
/// mispredicted once per two touching incidences.
#[inline(always)]
fn side_sign(e: u32) -> SideSign {
    SideSign(u64::from(!e & SIDE_J) << 32)
}

impl SideSign {
    /// `v` on this side: `v` for `j`, `−v` for `i`.
    #[inline(always)]
    fn apply(self, v: Vec3) -> Vec3 {
        let flip = |x: f64| f64::from_bits(x.to_bits() ^ self.0);
        Vec3::new(flip(v.x), flip(v.y), flip(v.z))
    }
}

/// What the per-body sums read: the incidence lists, the sphere–wall results, and the
/// results of the sphere pairs from pair `first` on (all of them, or one block's in a sweep:
/// `sweep.rs`).
#[derive(Clone, Copy)]
pub(crate) struct LoadSources<'a> {
    pub body_start: &'a [u32],
    pub body_inc: &'a [u32],
    pub wall_start: &'a [u32],
    pub wall_inc: &'a [u32],
    pub wall_out: &'a [PairOut],
    /// The pair index of `flags[0]`, `out[0]` and `extra[0]`.
    pub first: usize,
    pub flags: &'a [u8],
    pub out: &'a [PairForce],
    pub extra: &'a [PairExtra],
}

impl ContactSet {
    /// The per-body sums' sources over every pair.
    pub(crate) fn load_sources(&self) -> LoadSources<'_> {
        LoadSources {
            body_start: &self.body_start,
            body_inc: &self.body_inc,
            wall_start: &self.body_wall_start,
            wall_inc: &self.body_wall_inc,
            wall_out: &self.wall_out,
            first: 0,
            flags: &self.flags,
            out: &self.out,
            extra: &self.extra,
        }
    }
}

/// Sum the touching incidences of body `k` (centre of mass `x`, weight `weight`) in list
/// order, from its weight, then its wall contacts. With `EXTRAS = false` the moments and
/// dashpot parts are not read: the pair loop found none this step, so they are all zero.
///
/// A sweep sums the pairs' part as the pairs come, from the weight, in the same order (the
/// incidences are in pair order: `scatter.rs`), and finishes it with [`finish_load`]: the
/// same bits.
///
/// Slip energy is summed per body, then over bodies in fixed chunks: the total does not depend
/// on which non-touching candidates the neighbour list happens to hold (restarts stay exact).
///
/// The callers guarantee that every sphere-pair incidence of body `k` indexes a pair of
/// `src` (from `src.first` on, below `src.first + src.flags.len()`), and that `flags`, `out`
/// and `extra` are equally long: over every pair by asserting
/// `ContactSet::incidences_index_outputs`, over a block of a sweep by its plan (`sweep.rs`).
#[inline(always)]
pub(crate) fn body_load<const EXTRAS: bool>(
    src: &LoadSources,
    k: usize,
    x: Vec3,
    weight: Vec3,
) -> BodyLoad {
    let mut l = BodyLoad {
        force: weight,
        torque: Vec3::zeros(),
        dashpot: (Vec3::zeros(), Vec3::zeros()),
        slip: 0.0,
    };
    for &e in &src.body_inc[src.body_start[k] as usize..src.body_start[k + 1] as usize] {
        let p = (e & !SIDE_J) as usize - src.first;
        // SAFETY: `p` indexes `flags`, `out` and `extra`, as the callers guarantee (above).
        // `flags` is dense.
        let flags = unsafe { *src.flags.get_unchecked(p) };
        if flags & TOUCHING == 0 {
            continue;
        }
        let o = unsafe { src.out.get_unchecked(p) };
        let side = side_sign(e);
        let fk = side.apply(o.force);
        l.force += fk;
        if EXTRAS && flags & EXTRA != 0 {
            let xp = unsafe { src.extra.get_unchecked(p) };
            let (mk, dk) = (side.apply(xp.moment), side.apply(xp.damp_force));
            l.torque += (o.point - x).cross(&fk) + mk;
            l.dashpot.0 += dk;
            l.dashpot.1 += (o.point - x).cross(&dk);
        } else {
            l.torque += (o.point - x).cross(&fk);
        }
        l.slip += 0.5 * o.friction;
    }
    finish_load::<EXTRAS>(l, src, k, x)
}

/// Add to `l`, body `k`'s weight and the sum of its sphere pairs, its wall contacts.
#[inline(always)]
pub(crate) fn finish_load<const EXTRAS: bool>(
    mut l: BodyLoad,
    src: &LoadSources,
    k: usize,
    x: Vec3,
) -> BodyLoad {
    for &e in &src.wall_inc[src.wall_start[k] as usize..src.wall_start[k + 1] as usize] {
        let o = &src.wall_out[e as usize];
        if !o.active {
            continue;
        }
        let fk = -o.force;
        l.force += fk;
        l.torque += (o.point - x).cross(&fk) - o.moment;
        if EXTRAS {
            l.dashpot.0 -= o.damp_force;
            l.dashpot.1 -= (o.point - x).cross(&o.damp_force);
        }
        l.slip += o.friction;
    }
    l
}

/// The common length of the sphere arrays the pair loop reads unchecked.
fn sphere_arrays(s: &crate::Spheres) -> usize {
    let n = s.radius.len();
    assert!(
        s.pos.len() == n && s.body.len() == n && s.material.len() == n,
        "sphere arrays of different lengths"
    );
    n
}

/// The common length of the body arrays the pair loop reads unchecked.
fn body_arrays(b: &crate::Bodies) -> usize {
    let n = b.mass.len();
    assert!(
        b.vel.len() == n && b.omega.len() == n && b.pos.len() == n,
        "body arrays of different lengths"
    );
    n
}

/// The velocities, spins and centres of mass of the bodies, as the two-lane pair loop reads
/// them: through pointers, so that a sweep (`sweep.rs`) can advance other bodies meanwhile,
/// through the same pointers.
#[derive(Clone, Copy)]
pub(crate) struct BodyKinematics<'a> {
    vel: *const Vec3,
    omega: *const Vec3,
    pos: *const Vec3,
    len: usize,
    _bodies: std::marker::PhantomData<&'a [Vec3]>,
}

// SAFETY: the pointers are only read, and only at bodies no thread writes meanwhile (a
// shared borrow of the bodies, or a sweep's plan: `sweep.rs`).
unsafe impl Send for BodyKinematics<'_> {}
unsafe impl Sync for BodyKinematics<'_> {}

impl<'a> BodyKinematics<'a> {
    /// The bodies' arrays, borrowed.
    fn of(b: &'a crate::Bodies) -> Self {
        let n = body_arrays(b);
        BodyKinematics {
            vel: b.vel.as_ptr(),
            omega: b.omega.as_ptr(),
            pos: b.pos.as_ptr(),
            len: n,
            _bodies: std::marker::PhantomData,
        }
    }

    /// Arrays of `len` bodies at `vel`, `omega` and `pos`.
    ///
    /// # Safety
    /// The three point at `len` valid values each, for `'a`, and no body is written while
    /// a pair loop may read it.
    pub(crate) unsafe fn from_raw(
        vel: *const Vec3,
        omega: *const Vec3,
        pos: *const Vec3,
        len: usize,
    ) -> Self {
        BodyKinematics {
            vel,
            omega,
            pos,
            len,
            _bodies: std::marker::PhantomData,
        }
    }

    /// The number of bodies.
    #[inline(always)]
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// Velocity of body `k`.
    ///
    /// # Safety
    /// `k < self.len()`.
    #[inline(always)]
    pub(crate) unsafe fn vel(&self, k: usize) -> Vec3 {
        *self.vel.add(k)
    }

    /// Spin of body `k`.
    ///
    /// # Safety
    /// `k < self.len()`.
    #[inline(always)]
    pub(crate) unsafe fn omega(&self, k: usize) -> Vec3 {
        *self.omega.add(k)
    }

    /// Centre of mass of body `k`.
    ///
    /// # Safety
    /// `k < self.len()`.
    #[inline(always)]
    pub(crate) unsafe fn pos(&self, k: usize) -> Vec3 {
        *self.pos.add(k)
    }
}

/// [`PairInputs::new`] of a world's fields (a macro, so that the borrow is of those fields
/// alone and the caller can still write the contacts).
macro_rules! pair_inputs {
    ($w:expr) => {
        $crate::accumulate::PairInputs::new(
            &$w.bodies,
            &$w.spheres,
            &$w.pair_params,
            &$w.laws,
            $w.materials.len(),
        )
    };
}
pub(crate) use pair_inputs;

/// What the pair loops need of the world, borrowed once.
pub(crate) struct PairInputs<'a> {
    pub bodies: &'a crate::Bodies,
    /// What the two-lane loop reads of the bodies (`BodyKinematics::of(bodies)` unless a
    /// sweep's).
    pub kin: BodyKinematics<'a>,
    pub spheres: &'a crate::Spheres,
    pub params: &'a [ballast_contact::PairParameters],
    laws: &'a [ballast_contact::Law],
    pub n_materials: usize,
    /// Every material pair uses the linear law (the pair loop then holds that law alone).
    all_linear: bool,
    /// No material pair has a dashpot (with `all_linear`, the pairs go in lanes:
    /// `pair_lanes.rs`).
    no_dashpots: bool,
}

impl<'a> PairInputs<'a> {
    /// The pair inputs of a world, from the fields the pair loops read (borrowed apart from
    /// its contacts, which they write).
    pub(crate) fn new(
        bodies: &'a crate::Bodies,
        spheres: &'a crate::Spheres,
        params: &'a [ballast_contact::PairParameters],
        laws: &'a [Law],
        n_materials: usize,
    ) -> Self {
        PairInputs {
            bodies,
            kin: BodyKinematics::of(bodies),
            spheres,
            params,
            laws,
            n_materials,
            all_linear: laws.iter().all(|l| *l == Law::Linear),
            no_dashpots: params.iter().all(|p| p.damping_ratio == 0.0),
        }
    }

    /// A world's pair inputs, with the bodies read through `kin` (a sweep's pointers).
    pub(crate) fn with_kinematics(mut self, kin: BodyKinematics<'a>) -> Self {
        self.kin = kin;
        self
    }

    /// Whether the pairs go two at a time in lanes (`pair_lanes.rs`).
    pub(crate) fn in_lanes(&self) -> bool {
        self.all_linear && self.no_dashpots
    }

    /// A world's pair inputs (tests, which write no contacts meanwhile).
    #[cfg(test)]
    pub(crate) fn of(w: &'a World) -> Self {
        pair_inputs!(w)
    }
}

/// The worst overlap of a set of chunks (fraction of the radius, pair index) and whether any
/// pair carried a dashpot force or an extra moment.
fn fold_stats(stats: &[ChunkStats]) -> (f64, u32, bool) {
    let mut worst = (0.0, 0u32, false);
    for st in stats {
        if st.worst_fraction > worst.0 {
            worst = (st.worst_fraction, st.worst_pair, worst.2);
        }
        worst.2 |= st.extras;
    }
    worst
}

/// Pairs `range` of a list, each evaluated over the time `dt` since its last evaluation.
pub(crate) struct Span {
    pub range: std::ops::Range<usize>,
    pub dt: f64,
}

impl Span {
    /// One default `ChunkStats` per chunk of `chunk` pairs of the span.
    fn reset_stats(&self, stats: &mut Vec<ChunkStats>, chunk: usize) {
        stats.clear();
        stats.resize(self.range.len().div_ceil(chunk), ChunkStats::default());
    }
}

impl PairInputs<'_> {
    /// The law of material pair `idx` for one contact; updates its history.
    #[inline(always)]
    fn force(
        &self,
        idx: usize,
        kin: &ContactKinematics,
        hist: &mut ContactHistory,
    ) -> ContactForce {
        self.laws[idx].force(&self.params[idx], kin, hist)
    }

    /// [`Self::force`] where every pair is known to use the linear law: the loop then holds
    /// that law alone (the dispatch over laws cost 2 % of a step's instructions).
    #[inline(always)]
    fn force_of<const ALL_LINEAR: bool>(
        &self,
        idx: usize,
        kin: &ContactKinematics,
        hist: &mut ContactHistory,
    ) -> ContactForce {
        if ALL_LINEAR {
            ballast_contact::ContactLaw::force(&LinearLaw, &self.params[idx], kin, hist)
        } else {
            self.force(idx, kin, hist)
        }
    }
}

impl ChunkStats {
    /// Fold in the stats of the chunks that follow this one's: the worst is the first pair of
    /// the largest fraction, as [`fold_stats`] finds it.
    #[inline]
    pub(crate) fn then(self, later: ChunkStats) -> ChunkStats {
        let mut st = if later.worst_fraction > self.worst_fraction {
            later
        } else {
            self
        };
        st.extras = self.extras | later.extras;
        st.touching = self.touching + later.touching;
        st
    }

    /// `(worst overlap fraction, its pair, extras)`, as [`fold_stats`] gives them.
    pub(crate) fn worst(&self) -> (f64, u32, bool) {
        (self.worst_fraction, self.worst_pair, self.extras)
    }

    /// Book touching pair `slot`: whether it has extra parts, and its overlap `depth` as a
    /// fraction of the radius `radius`. The fraction is divided out only for a pair that may
    /// beat the worst so far; the test before it errs on the side of dividing, so the result
    /// is that of dividing every time.
    #[inline(always)]
    pub(crate) fn note(&mut self, extra: bool, depth: f64, radius: f64, slot: usize) {
        self.extras |= extra;
        if depth >= self.worst_fraction * radius * (1.0 - 4.0 * f64::EPSILON) {
            let overlap_fraction = depth / radius;
            if overlap_fraction > self.worst_fraction {
                self.worst_fraction = overlap_fraction;
                self.worst_pair = slot as u32;
            }
        }
    }
}

/// The sphere pairs of `span`.
fn sphere_pairs(
    w: &PairInputs,
    c: &mut ContactSet,
    span: Span,
    stats: &mut Vec<ChunkStats>,
) -> (f64, u32, bool) {
    if w.all_linear {
        sphere_pairs_of::<true>(w, c, span, stats)
    } else {
        sphere_pairs_of::<false>(w, c, span, stats)
    }
}

/// [`sphere_pairs`], for worlds of the linear law alone or not.
fn sphere_pairs_of<const ALL_LINEAR: bool>(
    w: &PairInputs,
    c: &mut ContactSet,
    span: Span,
    stats: &mut Vec<ChunkStats>,
) -> (f64, u32, bool) {
    let (b, s, nm) = (w.bodies, w.spheres, w.n_materials);
    let (ns, nb) = (sphere_arrays(s), body_arrays(b));
    assert!(
        c.pairs_within(ns),
        "candidate pairs not checked against the spheres"
    );
    assert!(
        c.shear_n.len() == c.pairs.len() && c.rolling_n_m.len() == c.pairs.len(),
        "contact histories out of step with the pair list"
    );
    span.reset_stats(stats, CHUNK);
    let Span { range, dt } = span;
    let lo = range.start;
    let pairs = &c.pairs;
    let histories = c.shear_n[range.clone()]
        .par_chunks_mut(CHUNK)
        .zip(c.rolling_n_m[range.clone()].par_chunks_mut(CHUNK));
    c.out[range.clone()]
        .par_chunks_mut(CHUNK)
        .zip(c.extra[range.clone()].par_chunks_mut(CHUNK))
        .zip(histories)
        .zip(c.flags[range].par_chunks_mut(CHUNK))
        .zip(stats.par_iter_mut())
        .enumerate()
        .for_each(
            |(chunk, ((((out, extra), (shear, rolling)), flags), stats_out))| {
                let base = lo + chunk * CHUNK;
                let pairs = &pairs[base..base + out.len()];
                if ALL_LINEAR && w.no_dashpots {
                    let slots = ChunkSlots {
                        pairs,
                        out,
                        shear,
                        flags,
                    };
                    *stats_out = linear_chunk_in_lanes(w, slots, base, dt);
                    return;
                }
                // Kept local and stored once: neighbouring chunks' stats share cache lines.
                let mut st = ChunkStats::default();
                // The arrays as local slices: read through the closure's captures, their
                // addresses were loaded again for every candidate (the loop's stores might
                // have changed them, as far as the compiler could tell).
                let (radius, pos, body, material) = (
                    s.radius.as_slice(),
                    s.pos.as_slice(),
                    s.body.as_slice(),
                    s.material.as_slice(),
                );
                let (vel, omega, body_pos, mass) = (
                    b.vel.as_slice(),
                    b.omega.as_slice(),
                    b.pos.as_slice(),
                    b.mass.as_slice(),
                );
                for (k, ((((&(i, j), out), extra), (shear, rolling)), flags)) in pairs
                    .iter()
                    .zip(out.iter_mut())
                    .zip(extra.iter_mut())
                    .zip(shear.iter_mut().zip(rolling.iter_mut()))
                    .zip(flags.iter_mut())
                    .enumerate()
                {
                    let (i, j) = (i as usize, j as usize);
                    // SAFETY: i, j < ns, the length of every sphere array: the pair list was
                    // checked against it when adopted (asserted before the loop). A check per
                    // read was a tenth of the instructions of a step.
                    let (ri, rj, xi, xj) = unsafe {
                        (
                            *radius.get_unchecked(i),
                            *radius.get_unchecked(j),
                            *pos.get_unchecked(i),
                            *pos.get_unchecked(j),
                        )
                    };
                    let Some(ov) = sphere_sphere(Vec3::from(xi), ri, Vec3::from(xj), rj) else {
                        // Not touching: no result (its slots are not read without a flag), and
                        // the next touch starts from rest.
                        if *flags != 0 {
                            *shear = Vec3::zeros();
                            if !ALL_LINEAR {
                                *rolling = Vec3::zeros();
                            }
                            *flags = 0;
                        }
                        continue;
                    };
                    // SAFETY: as above.
                    let (bi, bj, mat_i, mat_j) = unsafe {
                        (
                            *body.get_unchecked(i) as usize,
                            *body.get_unchecked(j) as usize,
                            *material.get_unchecked(i) as usize,
                            *material.get_unchecked(j) as usize,
                        )
                    };
                    assert!(
                        bi < nb && bj < nb,
                        "sphere of a body beyond the {nb} bodies"
                    );
                    // SAFETY: bi, bj < nb, the length of every body array (`body_arrays`).
                    let (vel_i, vel_j, omega_i, omega_j, pos_i, pos_j, mi, mj) = unsafe {
                        (
                            *vel.get_unchecked(bi),
                            *vel.get_unchecked(bj),
                            *omega.get_unchecked(bi),
                            *omega.get_unchecked(bj),
                            *body_pos.get_unchecked(bi),
                            *body_pos.get_unchecked(bj),
                            *mass.get_unchecked(bi),
                            *mass.get_unchecked(bj),
                        )
                    };
                    let vi = vel_i + omega_i.cross(&(ov.point_m - pos_i));
                    let vj = vel_j + omega_j.cross(&(ov.point_m - pos_j));
                    let kin = ContactKinematics {
                        normal: ov.normal,
                        depth_m: ov.depth_m,
                        relative_velocity_m_s: vj - vi,
                        relative_angular_velocity_rad_s: omega_j - omega_i,
                        effective_mass_kg: mi * mj / (mi + mj),
                        rolling_radius_m: ri * rj / (ri + rj),
                        dt_s: dt,
                    };
                    // The linear law has no rolling moment: its loop neither reads nor writes one.
                    let mut hist = ContactHistory {
                        shear_force_n: *shear,
                        rolling_moment_n_m: if ALL_LINEAR { Vec3::zeros() } else { *rolling },
                    };
                    let f = w.force_of::<ALL_LINEAR>(mat_i * nm + mat_j, &kin, &mut hist);
                    *shear = hist.shear_force_n;
                    if !ALL_LINEAR {
                        *rolling = hist.rolling_moment_n_m;
                    }
                    let with_extra = has_extra(&f);
                    st.note(with_extra, ov.depth_m, ri.min(rj), base + k);
                    *out = PairForce {
                        force: f.force_on_j_n,
                        point: ov.point_m,
                        friction: f.friction_dissipated_j,
                        depth: ov.depth_m,
                    };
                    *flags = if with_extra {
                        *extra = PairExtra {
                            moment: f.moment_on_j_n_m,
                            damp_force: f.damping_force_on_j_n,
                        };
                        LIVE | TOUCHING | EXTRA
                    } else {
                        LIVE | TOUCHING
                    };
                }
                *stats_out = st;
            },
        );
    fold_stats(stats)
}

/// The sphere–wall pairs of `span`, against `walls`.
pub(crate) fn wall_pairs(
    w: &PairInputs,
    walls: &[crate::Wall],
    c: &mut ContactSet,
    span: Span,
    stats: &mut Vec<ChunkStats>,
) -> (f64, u32, bool) {
    let (b, s, nm) = (w.bodies, w.spheres, w.n_materials);
    span.reset_stats(stats, WALL_CHUNK);
    let Span { range, dt } = span;
    let lo = range.start;
    let wall_pairs = &c.wall_pairs;
    c.wall_out[range.clone()]
        .par_chunks_mut(WALL_CHUNK)
        .zip(c.wall_hist[range].par_chunks_mut(WALL_CHUNK))
        .zip(stats.par_iter_mut())
        .enumerate()
        .for_each(|(chunk, ((out, hist), stats_out))| {
            let base = lo + chunk * WALL_CHUNK;
            let mut st = ChunkStats::default();
            for k in 0..out.len() {
                let (si, wi) = wall_pairs[base + k];
                let (si, wi) = (si as usize, wi as usize);
                let wall = &walls[wi];
                let r = s.radius[si];
                let Some(ov) = wall.geometry.overlap(Vec3::from(s.pos[si]), r) else {
                    out[k] = PairOut::default();
                    hist[k] = ContactHistory::default();
                    continue;
                };
                let bi = s.body[si] as usize;
                let vi = b.vel[bi] + b.omega[bi].cross(&(ov.point_m - b.pos[bi]));
                let kin = ContactKinematics {
                    normal: ov.normal,
                    depth_m: ov.depth_m,
                    relative_velocity_m_s: wall.velocity_m_s - vi,
                    relative_angular_velocity_rad_s: -b.omega[bi],
                    effective_mass_kg: b.mass[bi],
                    rolling_radius_m: r,
                    dt_s: dt,
                };
                let idx = s.material[si] as usize * nm + wall.material as usize;
                let f = w.force(idx, &kin, &mut hist[k]);
                st.note(has_extra(&f), ov.depth_m, r, base + k);
                out[k] = PairOut::touching(&f, &ov);
            }
            *stats_out = st;
        });
    fold_stats(stats)
}

impl World {
    /// Forces of the candidate pairs this step: all of them on an `outer` step, else (between
    /// the outer steps of a multi-rate world) only those between fast bodies; the slow
    /// contacts' last results stand.
    pub(crate) fn compute_contact_forces(&mut self, outer: bool) -> Result<(), SolverError> {
        let dt = self.dt_s;
        let slow_dt = self.multirate.map_or(dt, |m| m.slow_dt_s(dt));
        let inputs = pair_inputs!(self);
        let c = &mut self.contacts;
        c.ensure_live();
        let (n, n_fast) = (c.pairs.len(), c.n_fast.min(c.pairs.len()));
        let (nw, nw_fast) = (c.wall_pairs.len(), c.n_fast_wall.min(c.wall_pairs.len()));
        let scratch = &mut self.scratch;
        let mut worst = (0.0, 0u32, false);
        let mut extras = false;
        let mut take = |r: (f64, u32, bool), wall: bool| {
            if r.0 > worst.0 {
                worst = (r.0, r.1, wall);
            }
            r.2
        };
        let (pair_stats, wall_stats) = (&mut scratch.chunk_stats, &mut scratch.wall_chunk_stats);
        let fast = Span {
            range: 0..n_fast,
            dt,
        };
        extras |= take(sphere_pairs(&inputs, c, fast, pair_stats), false);
        let fast = Span {
            range: 0..nw_fast,
            dt,
        };
        extras |= take(wall_pairs(&inputs, &self.walls, c, fast, wall_stats), true);
        if outer && (n_fast < n || nw_fast < nw) {
            let slow = Span {
                range: n_fast..n,
                dt: slow_dt,
            };
            let slow = take(sphere_pairs(&inputs, c, slow, pair_stats), false);
            let slow_walls = Span {
                range: nw_fast..nw,
                dt: slow_dt,
            };
            let slow = slow
                | take(
                    wall_pairs(&inputs, &self.walls, c, slow_walls, wall_stats),
                    true,
                );
            scratch.slow_extras = slow;
        } else if outer {
            scratch.slow_extras = false;
        }
        // The slow contacts' dashpot forces and moments act until they are evaluated again.
        extras |= scratch.slow_extras;
        self.scratch.extras = extras;
        self.check_overlap(worst)
    }

    /// Stop when the worst overlap of the step, `(fraction of the radius, pair, whether a
    /// wall pair)`, passes `max_overlap_fraction`, naming the pair.
    pub(crate) fn check_overlap(&self, worst: (f64, u32, bool)) -> Result<(), SolverError> {
        let (s, c) = (&self.spheres, &self.contacts);
        if worst.0 > self.max_overlap_fraction {
            let message = if worst.2 {
                let (si, w) = c.wall_pairs[worst.1 as usize];
                format!(
                    "sphere {si} of body {} overlaps wall {w} by {:.1} % of its radius (limit {:.0} %): \
                     time step too large, stiffness too low or a wall moving too fast",
                    s.body[si as usize],
                    100.0 * worst.0,
                    100.0 * self.max_overlap_fraction
                )
            } else {
                let (i, j) = c.pairs[worst.1 as usize];
                format!(
                    "spheres {i} (body {}) and {j} (body {}) overlap by {:.1} % of the smaller radius \
                     (limit {:.0} %): time step too large or stiffness too low",
                    s.body[i as usize],
                    s.body[j as usize],
                    100.0 * worst.0,
                    100.0 * self.max_overlap_fraction
                )
            };
            return Err(SolverError::Unstable {
                step: self.step,
                time_s: self.time_s,
                message,
            });
        }
        Ok(())
    }

    /// Sum every body's load into `bodies.force`/`torque` (and the dashpot parts into the
    /// scratch), for steps where bonds add their forces before the body pass; books the slip
    /// energy.
    /// Only the bodies that move this step ([`World::moving_bodies`]); the others keep the
    /// load of their last step.
    pub(crate) fn accumulate_forces(&mut self, outer: bool) {
        let (active, _) = self.moving_bodies(outer);
        if self.scratch.extras {
            self.accumulate_forces_with::<true>(active);
        } else {
            self.accumulate_forces_with::<false>(active);
        }
    }

    fn accumulate_forces_with<const EXTRAS: bool>(&mut self, active: usize) {
        let g = self.gravity_m_s2;
        let c = &self.contacts;
        assert!(c.incidences_index_outputs(), "contact lists out of step");
        let src = c.load_sources();
        let b = &mut self.bodies;
        let (pos, mass) = (&b.pos, &b.mass);
        let n = b.len();
        let chunk_len = body_chunk(n, self.spheres.len());
        let damp = &mut self.scratch.damp;
        damp.clear();
        damp.resize(n, (Vec3::zeros(), Vec3::zeros()));
        let sums = &mut self.scratch.body_chunks;
        sums.clear();
        sums.resize(active.div_ceil(chunk_len), BodyChunk::default());
        (
            b.force[..active].par_chunks_mut(chunk_len),
            b.torque[..active].par_chunks_mut(chunk_len),
            damp[..active].par_chunks_mut(chunk_len),
            sums.par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .for_each(|(chunk, (force, torque, damp, sums_out))| {
                let base = chunk * chunk_len;
                let mut slip = 0.0;
                for i in 0..force.len() {
                    let k = base + i;
                    let l = body_load::<EXTRAS>(&src, k, pos[k], g * mass[k]);
                    force[i] = l.force;
                    torque[i] = l.torque;
                    damp[i] = l.dashpot;
                    slip += l.slip;
                }
                sums_out.slip = slip;
            });
        let mut slip = 0.0;
        for s in sums.iter() {
            slip += s.slip;
        }
        self.ledger.friction_dissipated_j += slip;
    }

    /// Forces of the bodies on the walls, and the walls' side of the dashpot work (the bodies'
    /// side is booked in the body pass).
    pub(crate) fn sum_wall_forces(&mut self) {
        let c = &self.contacts;
        for w in &mut self.walls {
            w.force_n = Vec3::zeros();
        }
        let dt = self.dt_s;
        for (k, &(_, w)) in c.wall_pairs.iter().enumerate() {
            let o = &c.wall_out[k];
            if o.active {
                let wall = &mut self.walls[w as usize];
                wall.force_n += o.force;
                self.ledger.damping_dissipated_j -= o.damp_force.dot(&wall.velocity_m_s) * dt;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{body_chunk, body_load};
    use crate::contacts::{ContactSet, PairExtra, PairForce, EXTRA, LIVE, TOUCHING};
    use ballast_core::Vec3;

    /// The extra parts of a pair (moment, dashpot) are read only when flagged: a slot left
    /// from an earlier evaluation must not reach the sums, a flagged one must, with opposite
    /// signs on the two bodies.
    #[test]
    fn extra_parts_count_only_when_flagged() {
        let mut c = ContactSet::default();
        c.adopt_pairs(&[(0, 1)], 2);
        c.ensure_live();
        c.rebuild_incidence(&[0, 1], 2);
        assert!(c.incidences_index_outputs());
        let (f, point) = (Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 0.0, 1.0));
        c.out[0] = PairForce {
            force: f,
            point,
            friction: 2.0,
            depth: 1e-3,
        };
        c.extra[0] = PairExtra {
            moment: Vec3::new(5.0, 6.0, 7.0),
            damp_force: Vec3::new(0.5, 0.0, 0.0),
        };
        c.flags[0] = LIVE | TOUCHING;
        let on_j = body_load::<true>(&c.load_sources(), 1, Vec3::zeros(), Vec3::zeros());
        assert_eq!(on_j.force, f);
        assert_eq!(on_j.torque, point.cross(&f));
        assert_eq!(on_j.dashpot, (Vec3::zeros(), Vec3::zeros()));
        assert_eq!(on_j.slip, 1.0);
        c.flags[0] |= EXTRA;
        let on_j = body_load::<true>(&c.load_sources(), 1, Vec3::zeros(), Vec3::zeros());
        let on_i = body_load::<true>(&c.load_sources(), 0, Vec3::zeros(), Vec3::zeros());
        assert_eq!(on_j.torque, point.cross(&f) + Vec3::new(5.0, 6.0, 7.0));
        assert_eq!(on_j.dashpot.0, Vec3::new(0.5, 0.0, 0.0));
        assert_eq!(on_i.force, -f);
        assert_eq!(on_i.torque, -(point.cross(&f) + Vec3::new(5.0, 6.0, 7.0)));
        assert_eq!(on_i.dashpot.0, Vec3::new(-0.5, 0.0, 0.0));
        // Without `EXTRAS` (no pair had extra parts this step) they are not read at all.
        let plain = body_load::<false>(&c.load_sources(), 1, Vec3::zeros(), Vec3::zeros());
        assert_eq!(plain.torque, point.cross(&f));
        // A pair that no longer touches adds nothing, whatever its slots hold.
        c.flags[0] = LIVE;
        let gone = body_load::<true>(&c.load_sources(), 1, Vec3::zeros(), Vec3::zeros());
        assert_eq!(gone.force, Vec3::zeros());
        assert_eq!(gone.slip, 0.0);
    }

    /// The side's sign is IEEE negation on the `i` side and nothing on the `j` side, bit for
    /// bit (zeros, infinities and subnormals included).
    #[test]
    fn side_sign_is_negation_on_the_i_side() {
        use super::{side_sign, SIDE_J};
        let values = [0.0, -0.0, 1.5, -2.25e-310, f64::INFINITY, -f64::MAX, 3e-12];
        for &a in &values {
            for &b in &values {
                let v = Vec3::new(a, b, -a);
                let on_i = side_sign(7).apply(v);
                let on_j = side_sign(7 | SIDE_J).apply(v);
                for k in 0..3 {
                    assert_eq!(on_i[k].to_bits(), (-v[k]).to_bits());
                    assert_eq!(on_j[k].to_bits(), v[k].to_bits());
                }
            }
        }
    }

    proptest::proptest! {
        /// The worst overlap booked without a division per contact is the one booked with it:
        /// same fraction, same pair, for any sequence of contacts.
        #[test]
        fn worst_overlap_is_that_of_dividing_every_contact(
            contacts in proptest::collection::vec((1e-9f64..1e-2, 1e-4f64..5e-2), 1..64),
            ties in proptest::collection::vec(0usize..64, 0..8),
        ) {
            let mut contacts = contacts;
            // Repeat some contacts exactly (and scaled), so that near ties are tried.
            for &t in &ties {
                let (d, r) = contacts[t % contacts.len()];
                contacts.push((d, r));
                contacts.push((d * 3.0, r * 3.0));
            }
            let mut st = super::ChunkStats::default();
            let (mut worst, mut pair) = (0.0f64, 0u32);
            for (k, &(depth, radius)) in contacts.iter().enumerate() {
                st.note(false, depth, radius, k);
                let f = depth / radius;
                if f > worst {
                    (worst, pair) = (f, k as u32);
                }
            }
            proptest::prop_assert_eq!(st.worst_fraction.to_bits(), worst.to_bits());
            proptest::prop_assert_eq!(st.worst_pair, pair);
        }
    }

    #[test]
    fn body_chunks_split_small_tests_and_keep_large_worlds_coarse() {
        // The quick direct shear test: 597 clumps of 15 spheres must give both threads work.
        let quick = body_chunk(597, 8955);
        assert!(597usize.div_ceil(quick) >= 16, "{quick}");
        // A bed of single spheres: the largest chunk.
        assert_eq!(body_chunk(100_000, 100_000), 256);
        // About 2048 spheres of work per chunk for clumps in a large world.
        assert_eq!(body_chunk(10_000, 100_000), 204);
        // Degenerate worlds still get a valid chunk.
        assert_eq!(body_chunk(0, 0), 8);
        assert_eq!(body_chunk(3, 3), 8);
    }
}
