//! One sweep over the sphere pairs and the bodies: the pairs of a chunk of bodies, then that
//! chunk's body pass, chunk after chunk, in place of the whole pair loop and then the whole
//! body pass.
//!
//! Why: a step's pair results and body states (about 40 MB on the 100 000-sphere bench bed)
//! do not stay in cache from the pair loop to the body pass, so each body's first read of its
//! pair results waited on memory. In the sweep a body sums results written a few hundred
//! pairs before (its own pairs) or about one layer of the packing before (the pairs of its
//! lower neighbours).
//!
//! What makes it exact: the pairs are sorted by their first sphere and the spheres by body,
//! so a pair's second body is never before its first. When the pairs of the chunks up to
//! chunk `c` are done, every pair of chunk `c`'s bodies is done, and no pair still to come
//! reads a body of chunk `c`: it can move. Every pair reads the bodies as they were at the
//! start of the step, every body sums its incidences in list order, and every chunk's sums
//! are summed in body order, so the bits are those of the two passes, for any number of
//! threads (tests below).
//!
//! In parallel the threads claim tasks from two queues in chunk order: a chunk's pairs, or a
//! chunk's bodies once the pairs of every chunk up to it are done (a watermark). No thread
//! waits until the last pairs are claimed, and a thread slowed down meanwhile holds back no
//! other: the others go on with the next chunks' pairs.

use std::sync::atomic::Ordering::SeqCst;
use std::sync::atomic::{AtomicBool, AtomicUsize};

use rayon::prelude::*;

use crate::accumulate::{
    pair_inputs, wall_pairs, BodyKinematics, ChunkStats, LoadSources, PairInputs, Span, CHUNK,
};
use crate::contacts::{PairForce, SweepPlan};
use crate::integrate::{advance_chunk, BodyChunk, ChunkState, PassInputs};
use crate::pair_lanes::{linear_chunk_in_lanes, ChunkSlots};
use crate::{SolverError, World};
use ballast_core::{Quat, Vec3};

/// The bodies' moving state, through pointers shared by the threads of a sweep: each body
/// task writes the bodies of its chunk, and the pair tasks read bodies no task writes
/// meanwhile (`Sweep::pairs_task`, `Sweep::bodies_task`).
#[derive(Clone, Copy)]
struct SharedBodies {
    pos: *mut Vec3,
    vel: *mut Vec3,
    omega: *mut Vec3,
    q: *mut Quat,
    force: *mut Vec3,
    torque: *mut Vec3,
    af: *mut Vec3,
    at: *mut Vec3,
    len: usize,
}

// SAFETY: see the type; `Sweep` keeps the writes and reads apart.
unsafe impl Send for SharedBodies {}
unsafe impl Sync for SharedBodies {}

impl SharedBodies {
    fn of(b: &mut crate::Bodies) -> Self {
        let len = b.len();
        assert!(
            [
                b.pos.len(),
                b.vel.len(),
                b.omega.len(),
                b.q_wp.len(),
                b.force.len(),
                b.torque.len(),
                b.applied_force.len(),
                b.applied_torque.len()
            ]
            .iter()
            .all(|&n| n == len),
            "body arrays of different lengths"
        );
        SharedBodies {
            pos: b.pos.as_mut_ptr(),
            vel: b.vel.as_mut_ptr(),
            omega: b.omega.as_mut_ptr(),
            q: b.q_wp.as_mut_ptr(),
            force: b.force.as_mut_ptr(),
            torque: b.torque.as_mut_ptr(),
            af: b.applied_force.as_mut_ptr(),
            at: b.applied_torque.as_mut_ptr(),
            len,
        }
    }

    /// What the pair loop reads.
    fn kinematics<'a>(&self) -> BodyKinematics<'a> {
        // SAFETY: the arrays hold `len` bodies for the sweep (the world is borrowed for it);
        // which bodies are read while others are written is the sweep's plan.
        unsafe { BodyKinematics::from_raw(self.vel, self.omega, self.pos, self.len) }
    }

    /// The state of bodies `range`.
    ///
    /// # Safety
    /// No other reference to these bodies lives while the result does, and no thread reads
    /// them meanwhile.
    unsafe fn chunk<'a>(&self, range: std::ops::Range<usize>) -> ChunkState<'a> {
        assert!(range.start <= range.end && range.end <= self.len);
        let (k, n) = (range.start, range.len());
        let part = |p: *mut Vec3| std::slice::from_raw_parts_mut(p.add(k), n);
        ChunkState {
            x: part(self.pos),
            v: part(self.vel),
            w: part(self.omega),
            q: std::slice::from_raw_parts_mut(self.q.add(k), n),
            force: part(self.force),
            torque: part(self.torque),
            af: part(self.af),
            at: part(self.at),
        }
    }
}

/// The sphere pairs' results and histories, through pointers shared by the threads of a
/// sweep: each pair task writes the pairs of its chunk, each body task reads those of done
/// chunks.
#[derive(Clone, Copy)]
struct SharedPairs {
    out: *mut PairForce,
    shear: *mut Vec3,
    flags: *mut u8,
    len: usize,
}

// SAFETY: see the type; `Sweep` keeps the writes and reads apart.
unsafe impl Send for SharedPairs {}
unsafe impl Sync for SharedPairs {}

/// One value per chunk, written by the task of that chunk alone.
#[derive(Clone, Copy)]
struct PerChunk<T>(*mut T, usize);

// SAFETY: each value is written by one task, and read after the sweep.
unsafe impl<T> Send for PerChunk<T> {}
unsafe impl<T> Sync for PerChunk<T> {}

impl<T> PerChunk<T> {
    fn of(v: &mut [T]) -> Self {
        PerChunk(v.as_mut_ptr(), v.len())
    }

    /// # Safety
    /// No other task writes or reads value `c` meanwhile.
    unsafe fn set(&self, c: usize, value: T) {
        assert!(c < self.1);
        *self.0.add(c) = value;
    }
}

/// Per chunk, whether its pair task is done (scratch: a clone starts all false).
#[derive(Debug, Default)]
pub(crate) struct DoneFlags(Vec<AtomicBool>);

impl Clone for DoneFlags {
    fn clone(&self) -> Self {
        DoneFlags((0..self.0.len()).map(|_| AtomicBool::new(false)).collect())
    }
}

/// How far the sweep has come: pair tasks are claimed in chunk order, body tasks too, and a
/// body task only below the watermark (every pair task before it done).
struct Progress<'a> {
    next_pairs: AtomicUsize,
    next_bodies: AtomicUsize,
    watermark: AtomicUsize,
    done: &'a [AtomicBool],
}

impl Progress<'_> {
    /// Mark pair task `c` done and raise the watermark over every done task in a row.
    ///
    /// Sequentially consistent: a task that finishes while another raises the watermark
    /// past its neighbour sees that, or is seen (the waiting threads also raise it).
    fn finish(&self, c: usize) {
        self.done[c].store(true, SeqCst);
        self.raise();
    }

    fn raise(&self) {
        loop {
            let w = self.watermark.load(SeqCst);
            if w >= self.done.len() || !self.done[w].load(SeqCst) {
                return;
            }
            let _ = self.watermark.compare_exchange(w, w + 1, SeqCst, SeqCst);
        }
    }
}

/// What every task reads.
struct Sweep<'a> {
    plan: &'a SweepPlan,
    pairs: &'a [(u32, u32)],
    inputs: PairInputs<'a>,
    pass: PassInputs<'a>,
    /// The incidence lists and wall results (`flags`, `out` and `extra` empty: each body
    /// task brings the span of pairs its bodies meet).
    incidences: LoadSources<'a>,
    bodies: SharedBodies,
    results: SharedPairs,
    stats: PerChunk<ChunkStats>,
    sums: PerChunk<BodyChunk>,
    progress: Progress<'a>,
    n_bodies: usize,
    dt: f64,
}

impl Sweep<'_> {
    fn n_chunks(&self) -> usize {
        self.plan.first_pair.len() - 1
    }

    /// Bodies of chunk `c`.
    fn bodies_of(&self, c: usize) -> std::ops::Range<usize> {
        let len = self.plan.chunk_len;
        c * len..((c + 1) * len).min(self.n_bodies)
    }

    /// Pairs whose first body is in chunk `c`.
    fn pairs_of(&self, c: usize) -> std::ops::Range<usize> {
        self.plan.first_pair[c] as usize..self.plan.first_pair[c + 1] as usize
    }

    /// Claim and run tasks until none is left: the body task of the next chunk when every
    /// pair task before it is done, else the next pair task, else wait for one of those.
    fn work(&self) {
        let n = self.n_chunks();
        let p = &self.progress;
        let mut spins = 0u32;
        loop {
            let a = p.next_bodies.load(SeqCst);
            if a >= n {
                return;
            }
            if a < p.watermark.load(SeqCst) {
                if p.next_bodies
                    .compare_exchange(a, a + 1, SeqCst, SeqCst)
                    .is_ok()
                {
                    self.bodies_task(a);
                }
                continue;
            }
            if p.next_pairs.load(SeqCst) < n {
                let c = p.next_pairs.fetch_add(1, SeqCst);
                if c < n {
                    self.pairs_task(c);
                    p.finish(c);
                }
                continue;
            }
            // Every pair task is claimed, and the next body task waits for one of them.
            p.raise();
            spins += 1;
            if spins.is_multiple_of(64) {
                std::thread::yield_now();
            } else {
                std::hint::spin_loop();
            }
        }
    }

    /// The pairs of chunk `c`.
    ///
    /// Why no task reads what another writes: this task writes the results of its own pairs
    /// (no body task reads them before it is done, below) and reads the bodies from chunk `c`
    /// on (a pair's second body is never before its first), which no body task moves yet:
    /// those run below the watermark, which this task holds at `c` or lower.
    fn pairs_task(&self, c: usize) {
        let r = self.pairs_of(c);
        assert!(r.end <= self.results.len);
        // SAFETY: this task alone touches the results of pairs `r` until it is done (above).
        let (out, shear, flags) = unsafe {
            let at = |k| {
                (
                    self.results.out.add(k),
                    self.results.shear.add(k),
                    self.results.flags.add(k),
                )
            };
            let (o, s, f) = at(r.start);
            (
                std::slice::from_raw_parts_mut(o, r.len()),
                std::slice::from_raw_parts_mut(s, r.len()),
                std::slice::from_raw_parts_mut(f, r.len()),
            )
        };
        let mut stats = ChunkStats::default();
        let mut lo = 0;
        while lo < r.len() {
            let hi = (lo + CHUNK).min(r.len());
            let slots = ChunkSlots {
                pairs: &self.pairs[r.start + lo..r.start + hi],
                out: &mut out[lo..hi],
                shear: &mut shear[lo..hi],
                flags: &mut flags[lo..hi],
            };
            stats = stats.then(linear_chunk_in_lanes(
                &self.inputs,
                slots,
                r.start + lo,
                self.dt,
            ));
            lo = hi;
        }
        // SAFETY: the stats of chunk `c` are this task's alone.
        unsafe { self.stats.set(c, stats) };
    }

    /// The body pass of chunk `a`, every pair task up to `a` done.
    ///
    /// Why no task reads what another writes: this task moves the bodies of chunk `a`, which
    /// only the pairs of chunks up to `a` read (all done), and reads the results of the pairs
    /// its bodies meet: from the chunk of the earliest body that reaches chunk `a` up to `a`
    /// itself, all done and written by no one any more this step.
    fn bodies_task(&self, a: usize) {
        let range = self.bodies_of(a);
        let earliest = (self.plan.earliest_reach[a] as usize).min(range.start);
        let pairs = self.plan.first_pair[earliest / self.plan.chunk_len] as usize
            ..self.plan.first_pair[a + 1] as usize;
        assert!(pairs.end <= self.results.len);
        // SAFETY: as above, these results are done and no task writes them meanwhile.
        let (flags, out) = unsafe {
            (
                std::slice::from_raw_parts(self.results.flags.add(pairs.start), pairs.len()),
                std::slice::from_raw_parts(self.results.out.add(pairs.start), pairs.len()),
            )
        };
        let src = LoadSources {
            first: pairs.start,
            flags,
            out,
            extra: &[],
            ..self.incidences
        };
        let base = range.start;
        // SAFETY: this task alone moves chunk `a`, and no pair task reads it any more (above).
        let state = unsafe { self.bodies.chunk(range) };
        let sums = advance_chunk::<true, false>(&self.pass, &src, base, state);
        // SAFETY: the sums of chunk `a` are this task's alone.
        unsafe { self.sums.set(a, sums) };
    }
}

impl World {
    /// Whether the next step sweeps the pairs and the bodies together ([`World::sweep`] on,
    /// and the world one that can: no bonds, one rate, the linear law without dashpots).
    pub fn sweeps(&self) -> bool {
        self.sweep && self.can_sweep()
    }

    /// Whether this step can sweep: no bonds (they add to the loads between the two passes),
    /// one rate, every pair of the linear law without dashpots (no result has extra parts),
    /// and the lists in the sweep's order.
    pub(crate) fn can_sweep(&self) -> bool {
        let c = &self.contacts;
        self.bonds.is_empty()
            && self.multirate.is_none()
            && self.laws.iter().all(|l| *l == ballast_contact::Law::Linear)
            && self.pair_params.iter().all(|p| p.damping_ratio == 0.0)
            && c.incidences_index_outputs()
            && c.sweep.as_ref().is_some_and(|p| {
                p.pairs == c.pairs.len()
                    && p.chunk_len
                        == crate::accumulate::body_chunk(self.bodies.len(), self.spheres.len())
                    && p.first_pair.len() == self.bodies.len().div_ceil(p.chunk_len) + 1
            })
    }

    /// The contact forces and the body pass of a step ([`World::can_sweep`]) in one sweep.
    /// A pair that overlaps too far stops the run after the step's motion.
    pub(crate) fn sweep_step(&mut self) -> Result<(), SolverError> {
        self.contacts.ensure_live();
        let dt = self.dt_s;
        self.scratch.extras = false;
        let (motion, slow_motion) = self.motions();
        let stores_applied = motion.alpha > 0.0;
        self.applied_is_unbalanced = !stores_applied;
        let plan = self
            .contacts
            .sweep
            .take()
            .expect("a sweep plan (can_sweep)");
        let n_bodies = self.bodies.len();
        let n_chunks = plan.first_pair.len() - 1;
        let bodies = SharedBodies::of(&mut self.bodies);
        let inputs = pair_inputs!(self).with_kinematics(bodies.kinematics());
        let c = &mut self.contacts;
        let walls = Span {
            range: 0..c.wall_pairs.len(),
            dt,
        };
        let wall_worst = wall_pairs(
            &inputs,
            &self.walls,
            c,
            walls,
            &mut self.scratch.wall_chunk_stats,
        );
        let b = &self.bodies;
        let c = &mut self.contacts;
        let scratch = &mut self.scratch;
        scratch.body_chunks.clear();
        scratch.body_chunks.resize(n_chunks, BodyChunk::default());
        scratch.chunk_stats.clear();
        scratch.chunk_stats.resize(n_chunks, ChunkStats::default());
        let done = &mut scratch.sweep_done.0;
        if done.len() != n_chunks {
            *done = (0..n_chunks).map(|_| AtomicBool::new(false)).collect();
        }
        for d in done.iter_mut() {
            *d.get_mut() = false;
        }
        assert!(
            c.out.len() == c.pairs.len()
                && c.shear_n.len() == c.pairs.len()
                && c.flags.len() == c.pairs.len(),
            "pair results out of step with the pair list"
        );
        let results = SharedPairs {
            out: c.out.as_mut_ptr(),
            shear: c.shear_n.as_mut_ptr(),
            flags: c.flags.as_mut_ptr(),
            len: c.pairs.len(),
        };
        let sweep = Sweep {
            plan: &plan,
            pairs: &c.pairs,
            inputs,
            pass: PassInputs {
                motion,
                slow_motion,
                first_slow: n_bodies,
                g: self.gravity_m_s2,
                mass: &b.mass,
                inertia: &b.inertia,
                iso: &b.isotropic,
                fixed: &b.fixed,
                damp: &[],
            },
            incidences: LoadSources {
                body_start: &c.body_start,
                body_inc: &c.body_inc,
                wall_start: &c.body_wall_start,
                wall_inc: &c.body_wall_inc,
                wall_out: &c.wall_out,
                first: 0,
                flags: &[],
                out: &[],
                extra: &[],
            },
            bodies,
            results,
            stats: PerChunk::of(&mut scratch.chunk_stats),
            sums: PerChunk::of(&mut scratch.body_chunks),
            progress: Progress {
                next_pairs: AtomicUsize::new(0),
                next_bodies: AtomicUsize::new(0),
                watermark: AtomicUsize::new(0),
                done: &scratch.sweep_done.0,
            },
            n_bodies,
            dt,
        };
        assert!(
            sweep.inputs.in_lanes(),
            "a sweep needs the two-lane pair loop"
        );
        let workers = rayon::current_num_threads().clamp(1, n_chunks.max(1));
        (0..workers)
            .into_par_iter()
            .with_max_len(1)
            .for_each(|_| sweep.work());
        let stats = scratch
            .chunk_stats
            .iter()
            .fold(ChunkStats::default(), |a, &b| a.then(b));
        self.contacts.sweep = Some(plan);
        // After the sweep, before the body pass's sums are booked: the ledger's order of the
        // two passes.
        self.sum_wall_forces();
        debug_assert!(!wall_worst.2, "a wall contact with extra parts in a sweep");
        let mut worst = (stats.worst().0, stats.worst().1, false);
        if wall_worst.0 > worst.0 {
            worst = (wall_worst.0, wall_worst.1, true);
        }
        self.check_overlap(worst)?;
        self.finish_body_pass(true)
    }
}

#[cfg(test)]
mod tests {
    use ballast_contact::WallGeometry;
    use ballast_core::{Quat, Rng, Vec3};

    use super::*;
    use crate::test_scenes::{jitter, sphere_pair, undamped};
    use crate::{BodyDef, WallDef, World, WorldBuilder};

    /// About 4 000 spheres of radii 1.5–6 mm (and a clump in every 25 bodies) on a jittered
    /// lattice closer than their diameters, moving at random, under gravity in a box of planes
    /// with a lid moving down; every pair of the linear law without dashpots.
    fn scene(local_damping: f64) -> WorldBuilder {
        let mut rng = Rng::new(5);
        let mut b = WorldBuilder::default();
        let rock = b.material(undamped("rock", 2e6, 1e6, 0.5));
        let steel = b.material(undamped("steel", 4e6, 2e6, 0.3));
        let template = sphere_pair(2e-3, 3e-3);
        let (nx, ny, nz) = (16, 16, 16);
        let pitch = 9e-3;
        for k in 0..nx * ny * nz {
            let c = Vec3::new(
                (k % nx) as f64 + 0.5,
                ((k / nx) % ny) as f64 + 0.5,
                (k / (nx * ny)) as f64 + 0.5,
            ) * pitch
                + jitter(&mut rng, 5e-4);
            let mut def = if k % 25 == 7 {
                let q = Quat::from_euler_angles(rng.range(0.0, 3.0), rng.range(0.0, 3.0), 0.0);
                BodyDef::clump(template.clone(), rock, c, q)
            } else {
                // A few big ones among many small: pairs reach far in the body order.
                let r = if k % 9 == 0 {
                    6e-3
                } else {
                    rng.range(1.5e-3, 4.8e-3)
                };
                BodyDef::sphere(r, rock, c)
            };
            def.velocity_m_s = Vec3::new(rng.normal(), rng.normal(), rng.normal()) * 0.3;
            def.angular_velocity_rad_s = Vec3::new(rng.normal(), rng.normal(), rng.normal()) * 20.0;
            b.bodies.push(def);
        }
        // The floor, the four sides, and a lid coming down.
        let l = 16.0 * pitch;
        let faces = [
            (Vec3::zeros(), Vec3::z(), 0.0),
            (Vec3::zeros(), Vec3::x(), 0.0),
            (Vec3::zeros(), Vec3::y(), 0.0),
            (Vec3::repeat(l), -Vec3::x(), 0.0),
            (Vec3::repeat(l), -Vec3::y(), 0.0),
            (Vec3::repeat(l), -Vec3::z(), -0.3),
        ];
        b.walls = faces
            .into_iter()
            .map(|(point, normal, speed)| WallDef {
                geometry: WallGeometry::Plane { point, normal },
                material: steel,
                velocity_m_s: Vec3::new(0.0, 0.0, speed),
            })
            .collect();
        b.gravity_m_s2 = Vec3::new(0.0, 0.0, -9.81);
        b.local_damping = local_damping;
        b.max_overlap_fraction = 1.0;
        b
    }

    /// Every bit a step leaves: the bodies' state and loads, the walls' forces, the ledger.
    fn bits(w: &World) -> Vec<u64> {
        let b = &w.bodies;
        let mut v = Vec::new();
        for k in 0..b.len() {
            for x in [b.pos[k], b.vel[k], b.omega[k], b.force[k], b.torque[k]] {
                v.extend(x.iter().map(|c| c.to_bits()));
            }
            v.extend(b.q_wp[k].coords.iter().map(|c| c.to_bits()));
            v.extend(b.applied_force[k].iter().map(|c| c.to_bits()));
        }
        for wall in &w.walls {
            v.extend(wall.force_n.iter().map(|c| c.to_bits()));
        }
        let e = &w.ledger;
        v.extend(
            [e.friction_dissipated_j, e.damping_dissipated_j]
                .iter()
                .map(|c| c.to_bits()),
        );
        v
    }

    /// Run `steps` steps in a pool of `threads`, sweeping or not; the bits after every tenth.
    fn run(b: &WorldBuilder, threads: usize, sweep: bool, steps: usize) -> (Vec<Vec<u64>>, u64) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut w = b.build().unwrap();
            w.sweep = sweep;
            let mut out = Vec::new();
            for s in 0..steps {
                if sweep {
                    assert!(w.can_sweep() || s == 0, "the scene must sweep");
                }
                w.step().unwrap();
                if s % 10 == 9 {
                    out.push(bits(&w));
                }
            }
            (out, w.rebuilds())
        })
    }

    /// The sweep gives the bits of the pair loop and then the body pass, with and without
    /// local damping, for any number of blocks (threads), across neighbour-list rebuilds.
    #[test]
    fn a_sweep_gives_the_bits_of_the_two_passes() {
        for damping in [0.0, 0.3] {
            let b = scene(damping);
            let (two_pass, rebuilds) = run(&b, 2, false, 120);
            assert!(rebuilds > 2, "the run must rebuild its lists ({rebuilds})");
            for threads in [1, 2, 3, 5] {
                let (swept, r) = run(&b, threads, true, 120);
                assert_eq!(r, rebuilds);
                for (k, (a, s)) in two_pass.iter().zip(&swept).enumerate() {
                    assert!(
                        a == s,
                        "damping {damping}, {threads} threads: bits differ after step {}",
                        10 * k + 9
                    );
                }
            }
        }
    }

    /// The watermark rises over the done pair tasks in a row from the first, whatever order
    /// they finish in, and no further.
    #[test]
    fn the_watermark_rises_over_done_tasks_in_a_row() {
        let done: Vec<AtomicBool> = (0..5).map(|_| AtomicBool::new(false)).collect();
        let p = Progress {
            next_pairs: AtomicUsize::new(0),
            next_bodies: AtomicUsize::new(0),
            watermark: AtomicUsize::new(0),
            done: &done,
        };
        let w = || p.watermark.load(SeqCst);
        p.finish(1);
        p.finish(3);
        assert_eq!(w(), 0);
        p.finish(0);
        assert_eq!(w(), 2);
        p.finish(2);
        assert_eq!(w(), 4);
        p.finish(4);
        assert_eq!(w(), 5);
        p.raise();
        assert_eq!(w(), 5);
    }
}
