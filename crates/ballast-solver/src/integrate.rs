//! Central differences (leapfrog) for translation, and for rotation the symplectic splitting of
//! the free rigid body by Dullweber, Leimkuhler & McLachlan (J. Chem. Phys. 107, 5840, 1997):
//! the torque kicks the angular momentum, then the body turns by exact rotations about its
//! principal axes in the symmetric sequence 1(h/2) 2(h/2) 3(h) 2(h/2) 1(h/2). Each partial turn
//! keeps the world angular momentum exactly, so a torque-free clump conserves it to round-off.
//!
//! Local damping (PFC3D): each component of the force and moment is reduced by α·|F|·sign(v)
//! with v the current (half-step) velocity component, taken relative to the world's
//! [`crate::DampingReference`] where it has one.

use ballast_core::{Quat, Vec3};
use rayon::prelude::*;

use crate::accumulate::body_chunk;
use crate::scatter::BodyLoads;
use crate::{SolverError, World};

#[inline]
fn damp(f: Vec3, v: Vec3, alpha: f64) -> Vec3 {
    let sign = |x: f64| {
        if x > 0.0 {
            1.0
        } else if x < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    Vec3::new(
        f.x - alpha * f.x.abs() * sign(v.x),
        f.y - alpha * f.y.abs() * sign(v.y),
        f.z - alpha * f.z.abs() * sign(v.z),
    )
}

/// cos θ, sin θ, cos(θ/2) and sin(θ/2). For the tiny turns of a DEM step (|θ| < 1e-2) from
/// their Taylor series to θ⁴, as in [`turn_by`] (first omitted terms below 3e-17 relative), all
/// four from θ² at once instead of two calls to `sin_cos` (ten calls per clump per step): the
/// turns of a drift are a chain, each needs the last one's momentum, so its length is what
/// counts.
#[inline(always)]
fn turn_cos_sin(theta: f64) -> [f64; 4] {
    let t2 = theta * theta;
    if t2 < 1e-4 {
        [
            1.0 + t2 * (t2 * (1.0 / 24.0) - 0.5),
            theta + theta * t2 * (t2 * (1.0 / 120.0) - 1.0 / 6.0),
            1.0 + t2 * (t2 * (1.0 / 384.0) - 1.0 / 8.0),
            0.5 * theta + theta * t2 * (t2 * (1.0 / 3840.0) - 1.0 / 48.0),
        ]
    } else {
        let (s, c) = theta.sin_cos();
        let (sh, ch) = (0.5 * theta).sin_cos();
        [c, s, ch, sh]
    }
}

/// Turn a free body about its principal axis `AXIS` by θ = L_axis·`h_over_i` (`h` over the
/// moment of inertia about that axis): orientation and body-frame angular momentum change,
/// the world angular momentum does not (to round-off).
#[inline(always)]
fn principal_turn<const AXIS: usize>(q: &mut Quat, lb: &mut Vec3, h_over_i: f64) {
    let theta = lb[AXIS] * h_over_i;
    if theta == 0.0 {
        return;
    }
    let [c, s, ch, sh] = turn_cos_sin(theta);
    let (a, b) = ((AXIS + 1) % 3, (AXIS + 2) % 3);
    // Body axes turn by +θ, so components in the body frame turn by −θ.
    let (la, lb_) = (lb[a], lb[b]);
    lb[a] = c * la + s * lb_;
    lb[b] = -s * la + c * lb_;
    // q ← q ⊗ (cos θ/2, sin θ/2 · e_axis): w' = w·ch − sh·q_axis,
    // v' = ch·v + sh·w·e_axis + sh·(v × e_axis).
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    let r = match AXIS {
        0 => nalgebra::Quaternion::new(
            w * ch - sh * x,
            ch * x + sh * w,
            ch * y + sh * z,
            ch * z - sh * y,
        ),
        1 => nalgebra::Quaternion::new(
            w * ch - sh * y,
            ch * x - sh * z,
            ch * y + sh * w,
            ch * z + sh * x,
        ),
        _ => nalgebra::Quaternion::new(
            w * ch - sh * z,
            ch * x + sh * y,
            ch * y - sh * x,
            ch * z + sh * w,
        ),
    };
    *q = Quat::new_unchecked(r);
}

/// Turn `q` by the rotation vector `phi` (world frame): q ← exp(φ/2)·q, exactly. For the tiny
/// angles of a DEM step the half-angle sine and cosine come from their Taylor series, which
/// below |φ| = 1e-2 agree with the functions to machine precision (first omitted term
/// θ⁶/46080 < 2e-17) and cost a few multiplications instead of `sin_cos`. `q` must be a unit
/// quaternion to round-off (as every orientation of the world is).
// Always inlined: called once per body per step, and as a call it passes φ through memory.
#[inline(always)]
pub(crate) fn turn_by(q: &mut Quat, phi: Vec3) {
    let t2 = phi.norm_squared();
    if t2 == 0.0 {
        return;
    }
    let (c, s_over_t) = if t2 < 1e-4 {
        // cos(θ/2) and sin(θ/2)/θ to θ⁴
        // (Multiplications by the reciprocals: a division costs a sphere-step several ns.)
        (
            1.0 - t2 * 0.125 + t2 * t2 * (1.0 / 384.0),
            0.5 - t2 * (1.0 / 48.0) + t2 * t2 * (1.0 / 3840.0),
        )
    } else {
        let t = t2.sqrt();
        let (s, c) = (0.5 * t).sin_cos();
        (c, s / t)
    };
    let (dx, dy, dz) = (phi.x * s_over_t, phi.y * s_over_t, phi.z * s_over_t);
    let (w, x, y, z) = (q.w, q.i, q.j, q.k);
    // Hamilton product [c, d] ⊗ [w, v]
    let r = nalgebra::Quaternion::new(
        c * w - dx * x - dy * y - dz * z,
        c * x + dx * w + dy * z - dz * y,
        c * y - dx * z + dy * w + dz * x,
        c * z + dx * y - dy * x + dz * w,
    );
    // [c, d] is a unit quaternion to round-off, so |r|² = 1 + ε with ε ~ 1e-16: one Newton
    // step for 1/|r|, (3 − |r|²)/2, normalises as exactly as a square root and a division
    // (error O(ε²)), at the cost of a multiplication.
    *q = Quat::new_unchecked(r * (0.5 * (3.0 - r.norm_squared())));
}

/// One free-rotation drift of `dt` by the symmetric splitting.
// Always inlined: as a call it passes the orientation and momentum through memory.
#[inline(always)]
pub(crate) fn free_rotation(q: &mut Quat, lb: &mut Vec3, inertia: &Vec3, dt: f64) {
    let h = 0.5 * dt;
    let (h0, h1, d2) = (h / inertia.x, h / inertia.y, dt / inertia.z);
    principal_turn::<0>(q, lb, h0);
    principal_turn::<1>(q, lb, h1);
    principal_turn::<2>(q, lb, d2);
    principal_turn::<1>(q, lb, h1);
    principal_turn::<0>(q, lb, h0);
    q.renormalize_fast();
}

/// Per-chunk results of the body pass, summed in body order within the chunk (fixed chunks,
/// so the totals do not depend on the thread count).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct BodyChunk {
    /// Slip energy booked to the chunk's bodies this step, J.
    pub slip: f64,
    /// Work of local damping and dashpots on the chunk's bodies this step, J.
    pub dissipated: f64,
    /// First body of the chunk that is not finite or left the domain.
    pub bad: Option<u32>,
}

/// What is the same for every body in one step.
#[derive(Clone, Copy)]
pub(crate) struct Motion {
    dt: f64,
    pub alpha: f64,
    /// The motion local damping damps against (`None`: the world frame).
    reference: Option<crate::DampingReference>,
    domain: Option<(Vec3, Vec3)>,
    /// Turn single-sphere bodies' orientations ([`World::sphere_orientation`]).
    sphere_turn: bool,
}

/// One body's state in the step.
struct BodyState<'a> {
    x: &'a mut Vec3,
    v: &'a mut Vec3,
    w: &'a mut Vec3,
    q: &'a mut Quat,
    applied_f: &'a mut Vec3,
    applied_t: &'a mut Vec3,
}

/// Advance one body by a leapfrog step under its unbalanced `force` and `torque` (`dashpot`:
/// their dashpot parts, `None` when there are none). Returns the energy removed by local
/// damping and dashpots (whether the body is still finite and in the domain is
/// [`left_the_run`]'s, asked by the chunk).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn advance(
    m: &Motion,
    s: BodyState,
    mass: f64,
    inertia: &Vec3,
    isotropic: bool,
    fixed: bool,
    force: &Vec3,
    torque: &Vec3,
    dashpot: Option<(Vec3, Vec3)>,
) -> f64 {
    let (dt, alpha) = (m.dt, m.alpha);
    let BodyState {
        x,
        v,
        w,
        q,
        applied_f,
        applied_t,
    } = s;
    if fixed {
        *x += *v * dt;
        turn_by(q, *w * dt);
        return 0.0;
    }
    let mut dissipated = 0.0;
    // Translation.
    let f = if alpha > 0.0 {
        let v_rel = match &m.reference {
            Some(r) => *v - r.velocity_at(x),
            None => *v,
        };
        damp(*force, v_rel, alpha)
    } else {
        *force
    };
    let v_old = *v;
    *v += f * (dt / mass);
    if alpha > 0.0 {
        let fd = *force - f;
        dissipated += fd.dot(&(0.5 * (v_old + *v))) * dt;
    }
    *x += *v * dt;
    // Rotation.
    let t = if alpha > 0.0 {
        damp(*torque, *w, alpha)
    } else {
        *torque
    };
    let w_old = *w;
    if isotropic {
        *w += t * (dt / inertia.x);
        if m.sphere_turn {
            turn_by(q, *w * dt);
        }
    } else {
        let i = *inertia;
        // Body-frame angular momentum after the torque kick: I·(q⁻¹ω) + q⁻¹(T·Δt).
        let mut lb =
            q.inverse_transform_vector(w).component_mul(&i) + q.inverse_transform_vector(&(t * dt));
        free_rotation(q, &mut lb, &i, dt);
        *w = q.transform_vector(&lb.component_div(&i));
    }
    if alpha > 0.0 {
        let tdamp = *torque - t;
        dissipated += tdamp.dot(&(0.5 * (w_old + *w))) * dt;
    }
    // Dashpot work with the motion the step really made (mean of the half-step velocities), so
    // the booked dissipation equals the kinetic energy removed.
    if let Some((fd, td)) = dashpot {
        dissipated -= (fd.dot(&(0.5 * (v_old + *v))) + td.dot(&(0.5 * (w_old + *w)))) * dt;
    }
    // Without local damping the applied load is the unbalanced one: not stored again (see
    // `World::applied_force`).
    if alpha > 0.0 {
        *applied_f = f;
        *applied_t = t;
    }
    dissipated
}

/// Whether a free body now at `x`, moving at `v` and `w`, is not finite or left the domain.
#[inline(always)]
fn left_the_run(m: &Motion, x: &Vec3, v: &Vec3, w: &Vec3) -> bool {
    let outside = m.domain.is_some_and(|(lo, hi)| {
        x.x < lo.x || x.y < lo.y || x.z < lo.z || x.x > hi.x || x.y > hi.y || x.z > hi.z
    });
    let finite = x
        .iter()
        .chain(v.iter())
        .chain(w.iter())
        .all(|c| c.is_finite());
    !finite || outside
}

impl World {
    /// Sum each body's contact load and advance it, in one sweep over the bodies (steps
    /// without bonds: nothing else adds to a body's force between the two).
    /// Between the outer steps of a multi-rate world (`outer` false) only the fast bodies.
    pub(crate) fn accumulate_and_integrate(&mut self, outer: bool) -> Result<(), SolverError> {
        let (active, first_slow) = self.moving_bodies(outer);
        if self.scratch.extras {
            self.body_pass::<true, true>(active, first_slow)
        } else {
            self.body_pass::<true, false>(active, first_slow)
        }
    }

    /// The bodies a step advances: `..active`, those from `first_slow` on by the slow step.
    /// Between the outer steps of a multi-rate world (`outer` false) only the fast bodies.
    pub(crate) fn moving_bodies(&self, outer: bool) -> (usize, usize) {
        let n = self.bodies.len();
        match self.multirate {
            Some(mr) if outer => (n, mr.first_slow_body as usize),
            Some(mr) => (mr.first_slow_body as usize, n),
            None => (n, n),
        }
    }

    /// Advance the bodies of this step ([`World::moving_bodies`]) under `bodies.force`/
    /// `torque` as summed by `accumulate_forces` (and added to by bonds).
    pub(crate) fn integrate(&mut self, outer: bool) -> Result<(), SolverError> {
        let (active, first_slow) = self.moving_bodies(outer);
        if self.scratch.extras {
            self.body_pass::<false, true>(active, first_slow)
        } else {
            self.body_pass::<false, false>(active, first_slow)
        }
    }

    /// The motions of a step: of the fast bodies, and of the slow ones of a multi-rate world.
    pub(crate) fn motions(&self) -> (Motion, Motion) {
        let motion = Motion {
            dt: self.dt_s,
            alpha: self.local_damping,
            reference: self.damping_reference,
            domain: self.domain_m,
            sphere_turn: self.sphere_orientation,
        };
        let slow_motion = Motion {
            dt: self.multirate.map_or(self.dt_s, |m| m.slow_dt_s(self.dt_s)),
            ..motion
        };
        (motion, slow_motion)
    }

    /// The body pass. `SUM_LOADS`: sum each body's load here (and store it in
    /// `bodies.force`/`torque`) instead of reading it from there. `DASHPOTS`: some contact
    /// carried a dashpot force or an extra moment this step, so both are summed and the
    /// dashpots' work is booked. Bodies `..active` are
    /// advanced, those from `first_slow` on by the slow step of a multi-rate world.
    fn body_pass<const SUM_LOADS: bool, const DASHPOTS: bool>(
        &mut self,
        active: usize,
        first_slow: usize,
    ) -> Result<(), SolverError> {
        let (motion, slow_motion) = self.motions();
        // `advance` stores the applied load exactly when it damps.
        let stores_applied = motion.alpha > 0.0;
        self.applied_is_unbalanced = !stores_applied;
        let c = &self.contacts;
        // `body_load` reads the pair outputs unchecked; this is what makes that sound.
        assert!(
            !SUM_LOADS || c.incidences_index_outputs(),
            "contact lists out of step"
        );
        let src = c.load_sources();
        let n = self.bodies.len();
        let chunk_len = body_chunk(n, self.spheres.len());
        let b = &mut self.bodies;
        let sums = &mut self.scratch.body_chunks;
        sums.clear();
        sums.resize(active.div_ceil(chunk_len), BodyChunk::default());
        let pass = PassInputs {
            motion,
            slow_motion,
            first_slow,
            g: self.gravity_m_s2,
            mass: &b.mass,
            inertia: &b.inertia,
            iso: &b.isotropic,
            fixed: &b.fixed,
            damp: &self.scratch.damp,
            plain_chunks: !self.scratch.no_plain_chunks,
        };
        (
            b.pos[..active].par_chunks_mut(chunk_len),
            b.vel[..active].par_chunks_mut(chunk_len),
            b.omega[..active].par_chunks_mut(chunk_len),
            b.q_wp[..active].par_chunks_mut(chunk_len),
            b.force[..active].par_chunks_mut(chunk_len),
            b.torque[..active].par_chunks_mut(chunk_len),
            b.applied_force[..active].par_chunks_mut(chunk_len),
            b.applied_torque[..active].par_chunks_mut(chunk_len),
            sums.par_iter_mut(),
        )
            .into_par_iter()
            .enumerate()
            .for_each(|(chunk, (x, v, w, q, force, torque, af, at, sums_out))| {
                let state = ChunkState {
                    x,
                    v,
                    w,
                    q,
                    force,
                    torque,
                    af,
                    at,
                };
                *sums_out =
                    advance_chunk::<SUM_LOADS, DASHPOTS>(&pass, &src, chunk * chunk_len, state);
            });
        self.finish_body_pass(SUM_LOADS)
    }

    /// Book the body pass's chunk sums (`scratch.body_chunks`: the slip energy with
    /// `book_slip`, and the damping work), or stop on the first bad body.
    pub(crate) fn finish_body_pass(&mut self, book_slip: bool) -> Result<(), SolverError> {
        let sums = &self.scratch.body_chunks;
        let (mut slip, mut dissipated, mut bad) = (0.0, 0.0, None);
        for s in sums.iter() {
            slip += s.slip;
            dissipated += s.dissipated;
            bad = bad.or(s.bad);
        }
        if book_slip {
            self.ledger.friction_dissipated_j += slip;
        }
        if bad.is_some() || dissipated.is_nan() {
            let k = bad.unwrap_or(0) as usize;
            let (x, v) = (self.bodies.pos[k], self.bodies.vel[k]);
            let what = if x.iter().chain(v.iter()).all(|c| c.is_finite()) {
                format!(
                    "body {k} left the domain at x = ({:.4}, {:.4}, {:.4}) m",
                    x.x, x.y, x.z
                )
            } else {
                format!("body {k} has a non-finite position or velocity (NaN/Inf)")
            };
            return Err(SolverError::Unstable {
                step: self.step,
                time_s: self.time_s,
                message: what,
            });
        }
        self.ledger.damping_dissipated_j += dissipated;
        Ok(())
    }
}

/// The state of the bodies of one chunk of the body pass, all as long as `x`.
pub(crate) struct ChunkState<'a> {
    pub x: &'a mut [Vec3],
    pub v: &'a mut [Vec3],
    pub w: &'a mut [Vec3],
    pub q: &'a mut [Quat],
    pub force: &'a mut [Vec3],
    pub torque: &'a mut [Vec3],
    pub af: &'a mut [Vec3],
    pub at: &'a mut [Vec3],
}

/// What every chunk of one body pass reads besides its state (the per-body arrays whole).
pub(crate) struct PassInputs<'a> {
    pub motion: Motion,
    pub slow_motion: Motion,
    /// The first body moved by `slow_motion`.
    pub first_slow: usize,
    pub g: Vec3,
    pub mass: &'a [f64],
    pub inertia: &'a [Vec3],
    pub iso: &'a [bool],
    pub fixed: &'a [bool],
    /// Dashpot parts summed before the pass (read with `DASHPOTS` and not `SUM_LOADS`).
    pub damp: &'a [(Vec3, Vec3)],
    /// Move a chunk of free spheres at once where the motion allows ([`PassInputs::plain`]).
    pub plain_chunks: bool,
}

impl PassInputs<'_> {
    /// Whether the chunk of bodies `base..` (their `iso` and `fixed` flags) holds free spheres
    /// alone, moved by a motion without local damping or turns of spheres: `advance` then
    /// takes the same branches for each, and the chunk takes them once.
    #[inline(always)]
    fn plain(&self, base: usize, iso: &[bool], fixed: &[bool]) -> bool {
        let m = &self.motion;
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        let undamped = !(m.alpha > 0.0);
        self.plain_chunks
            && undamped
            && !m.sphere_turn
            && base + iso.len() <= self.first_slow
            // A fold without early exit, which the compiler turns into wide instructions (the
            // chunks that qualify, which are most, read every flag anyway).
            && iso
                .iter()
                .zip(fixed)
                .fold(true, |all, (&i, &f)| all & i & !f)
    }
}

/// Advance the bodies `base..` of one chunk (see `World::body_pass` for `SUM_LOADS` and
/// `DASHPOTS`; with `SUM_LOADS` their loads come from `src`). Returns the chunk's sums, in
/// body order.
#[inline(always)]
pub(crate) fn advance_chunk<const SUM_LOADS: bool, const DASHPOTS: bool>(
    pass: &PassInputs,
    src: &impl BodyLoads,
    base: usize,
    state: ChunkState,
) -> BodyChunk {
    let ChunkState {
        x,
        v,
        w,
        q,
        force,
        torque,
        af,
        at,
    } = state;
    // The chunk's slices of the per-body constants, as long as `x`: indexed by `i` below
    // without a bounds check each.
    let n = x.len();
    let (mass, inertia) = (&pass.mass[base..][..n], &pass.inertia[base..][..n]);
    let (iso, fixed) = (&pass.iso[base..][..n], &pass.fixed[base..][..n]);
    let (v, w, q) = (&mut v[..n], &mut w[..n], &mut q[..n]);
    let (force, torque) = (&mut force[..n], &mut torque[..n]);
    let (af, at) = (&mut af[..n], &mut at[..n]);
    let g = pass.g;
    if !DASHPOTS && pass.plain(base, iso, fixed) {
        let dt = pass.motion.dt;
        let mut sums = BodyChunk::default();
        // The loads first (each reads its own body's centre before it moves), then the moves:
        // `advance`'s operations for a free sphere without local damping, in its order (its
        // dissipation, +0 each, leaves the chunk's sum at +0).
        match src.scattered().filter(|_| SUM_LOADS) {
            Some(sc) => {
                // SAFETY: a `Scattered` source is a sweep's, whose plan gives these bodies'
                // sums to this thread alone now.
                unsafe { sc.add_walls(base, x, force, torque) };
                for i in 0..n {
                    // SAFETY: as above; `add_walls` checked `base + n` against the sums.
                    sums.slip += unsafe { sc.targets.slip(base + i) };
                }
            }
            None if SUM_LOADS => {
                for i in 0..n {
                    let l = src.load::<false>(base + i, x[i], g * mass[i], (force[i], torque[i]));
                    force[i] = l.force;
                    torque[i] = l.torque;
                    sums.slip += l.slip;
                }
            }
            None => {}
        }
        let probe =
            crate::plain_lanes::move_free_spheres(dt, (mass, inertia), (x, v, w), (force, torque));
        return look_for_bad(pass, base, sums, probe, fixed, x, v, w);
    }
    // Kept local and stored once: neighbouring chunks' sums share cache lines.
    let mut sums = BodyChunk::default();
    // The sum of every moved state: finite exactly when every state is (the states of a run
    // are far below 1e300, so a sum of them does not overflow; if one did, the check below
    // would only look again).
    let mut probe = Vec3::zeros();
    for i in 0..n {
        let k = base + i;
        let dashpot = if SUM_LOADS {
            let l = src.load::<DASHPOTS>(k, x[i], g * mass[i], (force[i], torque[i]));
            force[i] = l.force;
            torque[i] = l.torque;
            sums.slip += l.slip;
            DASHPOTS.then_some(l.dashpot)
        } else {
            DASHPOTS.then(|| pass.damp[k])
        };
        let state = BodyState {
            x: &mut x[i],
            v: &mut v[i],
            w: &mut w[i],
            q: &mut q[i],
            applied_f: &mut af[i],
            applied_t: &mut at[i],
        };
        let d = advance(
            if k < pass.first_slow {
                &pass.motion
            } else {
                &pass.slow_motion
            },
            state,
            mass[i],
            &inertia[i],
            iso[i],
            fixed[i],
            &force[i],
            &torque[i],
            dashpot,
        );
        probe += x[i] + v[i] + w[i];
        // A bad body poisons the chunk's sum; remember the first one for the message.
        if d.is_nan() && sums.bad.is_none() {
            sums.bad = Some(k as u32);
        }
        sums.dissipated += d;
    }
    look_for_bad(pass, base, sums, probe, fixed, x, v, w)
}

/// A chunk's `sums`, with the first free body that is not finite or left the domain if it
/// comes before the first with a NaN dissipation: looked for only when some state is not
/// finite (`probe`, the sum of the chunk's moved states), or the world has a domain.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn look_for_bad(
    pass: &PassInputs,
    base: usize,
    mut sums: BodyChunk,
    probe: Vec3,
    fixed: &[bool],
    x: &[Vec3],
    v: &[Vec3],
    w: &[Vec3],
) -> BodyChunk {
    let n = x.len();
    let first_slow = pass.first_slow;
    if !probe.iter().all(|c| c.is_finite()) || pass.motion.domain.is_some() {
        let before = sums.bad.map_or(n, |k| k as usize - base);
        let m = |k: usize| {
            if k < first_slow {
                &pass.motion
            } else {
                &pass.slow_motion
            }
        };
        if let Some(i) =
            (0..before).find(|&i| !fixed[i] && left_the_run(m(base + i), &x[i], &v[i], &w[i]))
        {
            sums.bad = Some((base + i) as u32);
        }
    }
    sums
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Unit, Vector3};

    #[test]
    fn principal_turn_matches_the_exact_rotation() {
        let q0 = Quat::from_euler_angles(0.3, -1.1, 2.0);
        for axis in 0..3 {
            for theta in [1e-9, -3e-4, 7e-3, 0.3] {
                let mut lb = Vec3::new(0.4, -0.7, 1.1);
                let h_over_i = theta / lb[axis];
                let mut q = q0;
                let world_l = q0 * lb;
                match axis {
                    0 => principal_turn::<0>(&mut q, &mut lb, h_over_i),
                    1 => principal_turn::<1>(&mut q, &mut lb, h_over_i),
                    _ => principal_turn::<2>(&mut q, &mut lb, h_over_i),
                }
                let mut e = Vector3::zeros();
                e[axis] = 1.0;
                let exact = q0 * Quat::from_axis_angle(&Unit::new_unchecked(e), theta);
                assert!(q.angle_to(&exact) < 1e-15, "axis {axis}, θ {theta}");
                // The world angular momentum does not change.
                assert!((q * lb - world_l).norm() < 1e-15 * world_l.norm());
            }
        }
    }

    #[test]
    fn turn_by_matches_the_exact_rotation() {
        let q0 = Quat::from_euler_angles(0.3, -1.1, 2.0);
        for phi in [
            Vec3::new(1e-9, -2e-8, 3e-9),
            Vec3::new(3e-3, 4e-3, -5e-3),
            Vec3::new(0.2, -0.1, 0.05),
        ] {
            let mut q = q0;
            turn_by(&mut q, phi);
            let exact = Quat::from_scaled_axis(phi) * q0;
            assert!(
                q.angle_to(&exact) < 1e-15,
                "{phi:?}: {}",
                q.angle_to(&exact)
            );
        }
    }
}
