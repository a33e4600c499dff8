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
//! so a pair's second body is never before its first. When the pairs of the bodies up to
//! chunk `c` are done, every pair of chunk `c`'s bodies is done, and no pair still to come
//! reads a body of chunk `c`: it can move. Every pair reads the bodies as they were at the
//! start of the step and adds its result to its bodies' sums as it comes (`scatter.rs`), which
//! is each body's incidence list order; every chunk's sums are summed in body order, so the
//! bits are those of the two passes, for any number of threads (tests below).
//!
//! In parallel the chunks split into one block per thread, in shares of the last step's work
//! that follow the speed each block was measured at (`balance.rs`), swept side by side: each thread then sums results its own core has
//! just written. A block's chunks that a pair of an earlier block reaches (its head: about one
//! layer of the packing) wait for the end of all the blocks, and go in a second, parallel
//! pass; no pair adds to a head's bodies, which gather their results from the pair slots
//! there. How many blocks there are changes no bit. (Threads that claim the chunks one at a
//! time from shared queues were tried: they share each chunk's results between the cores, and
//! were slower on two threads; docs/BENCHMARKS.md, *Sixteenth round*.)

use rayon::prelude::*;

use crate::accumulate::{
    pair_inputs, wall_pairs, BodyKinematics, ChunkStats, LoadSources, PairInputs, Span, CHUNK,
};
use crate::balance::{balance, block_costs};
use crate::centres::CentreWriter;
use crate::contacts::{PairForce, SweepPlan};
use crate::integrate::{advance_chunk, BodyChunk, ChunkState, PassInputs};
use crate::pair_lanes::{linear_chunk_scattering, ChunkSlots};
use crate::scatter::{ScatterTargets, Scattered};
use crate::{SolverError, World};
use ballast_core::{Quat, Vec3};

/// The bodies' moving state, through pointers shared by the threads of a sweep: each thread
/// writes the chunks of its block and reads (in its pair loop) bodies no thread writes
/// meanwhile.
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

// SAFETY: see the type; the sweep's plan keeps the threads' bodies apart (`sweep_block`).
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

/// The pair results of one block: pairs `first..first + out.len()`.
struct BlockSlots<'a> {
    first: usize,
    out: &'a mut [PairForce],
    shear: &'a mut [Vec3],
    flags: &'a mut [u8],
    /// The block's chunk sums (its head's are left to the second pass).
    sums: &'a mut [BodyChunk],
    /// The block's touching pairs per chunk, counted for the next step's balance.
    touching: &'a mut [u32],
    /// How long each of the blocks took, s.
    seconds: &'a mut [f64],
}

/// What every block reads.
struct Sweep<'a> {
    plan: &'a SweepPlan,
    pairs: &'a [(u32, u32)],
    inputs: PairInputs<'a>,
    pass: PassInputs<'a>,
    /// The incidence lists and wall results (`flags`, `out` and `extra` empty: each block
    /// brings its own).
    incidences: LoadSources<'a>,
    bodies: SharedBodies,
    /// Where the pairs add their results (to the bodies past the heads).
    targets: ScatterTargets,
    n_bodies: usize,
    dt: f64,
    /// Write the result record of every touching pair, not only of those the heads gather.
    keep_results: bool,
    /// Where the moved bodies' sphere centres go for the next step, if it is a run's.
    centres: Option<&'a CentreWriter<'a>>,
    /// The first chunk of each block, and the end of the last.
    bounds: &'a [usize],
}

impl Sweep<'_> {
    /// Bodies of chunk `c`.
    fn bodies_of(&self, c: usize) -> std::ops::Range<usize> {
        let len = self.plan.chunk_len;
        c * len..((c + 1) * len).min(self.n_bodies)
    }

    /// Write and judge the sphere centres of bodies `range`, just moved, for the next step.
    ///
    /// # Safety
    /// The bodies are this thread's alone now, and their spheres.
    unsafe fn place_centres(&self, range: std::ops::Range<usize>) {
        if let Some(writer) = self.centres {
            // SAFETY: as the caller guarantees.
            unsafe {
                let state = self.bodies.chunk(range.clone());
                writer.place(range.start, state.x, state.q);
            }
        }
    }

    /// Whether chunk `c` of a block that starts at chunk `block_start` is in its head: a
    /// pair of an earlier block reaches it.
    fn in_head(&self, c: usize, block_start: usize) -> bool {
        (self.plan.earliest_reach[c] as usize) < block_start * self.plan.chunk_len
    }

    /// The chunks of block `k`.
    fn chunks_of(&self, k: usize) -> std::ops::Range<usize> {
        self.bounds[k]..self.bounds[k + 1]
    }

    /// Whether chunk `c` is in the head of its block.
    fn is_head(&self, c: usize) -> bool {
        let k = self.bounds.partition_point(|&start| start <= c) - 1;
        self.in_head(c, self.bounds[k])
    }

    /// Blocks `blocks`, with their pair results, sums and counts: split in two halves, swept
    /// side by side. Returns the blocks' stats, folded in order.
    fn blocks(&self, blocks: std::ops::Range<usize>, mut slots: BlockSlots) -> ChunkStats {
        if blocks.len() == 1 {
            let start = std::time::Instant::now();
            let seconds = std::mem::take(&mut slots.seconds);
            let stats = self.block(self.chunks_of(blocks.start), slots);
            seconds[0] = start.elapsed().as_secs_f64();
            return stats;
        }
        let mid = blocks.start + blocks.len() / 2;
        let (c0, cm) = (self.bounds[blocks.start], self.bounds[mid]);
        let split = self.plan.first_pair[cm] as usize - slots.first;
        let (out_a, out_b) = slots.out.split_at_mut(split);
        let (shear_a, shear_b) = slots.shear.split_at_mut(split);
        let (flags_a, flags_b) = slots.flags.split_at_mut(split);
        let (sums_a, sums_b) = slots.sums.split_at_mut(cm - c0);
        let (touching_a, touching_b) = slots.touching.split_at_mut(cm - c0);
        let (seconds_a, seconds_b) = slots.seconds.split_at_mut(mid - blocks.start);
        let a = BlockSlots {
            first: slots.first,
            out: out_a,
            shear: shear_a,
            flags: flags_a,
            sums: sums_a,
            touching: touching_a,
            seconds: seconds_a,
        };
        let b = BlockSlots {
            first: slots.first + split,
            out: out_b,
            shear: shear_b,
            flags: flags_b,
            sums: sums_b,
            touching: touching_b,
            seconds: seconds_b,
        };
        let (sa, sb) = rayon::join(
            || self.blocks(blocks.start..mid, a),
            || self.blocks(mid..blocks.end, b),
        );
        sa.then(sb)
    }

    /// Sweep the block of chunks `chunks`: each chunk's pairs, then (past the head) its bodies.
    ///
    /// Why no thread reads a body another writes: this block writes its chunks past its head.
    /// A pair of this block reads bodies from its first body on: its own (each moved only
    /// after every pair of this block that reads it, as in the sweep of one block), and, of
    /// later blocks, only their heads (a head reaches as far as any earlier pair), which
    /// nobody writes before the second pass. This block's bodies past its head have no pair
    /// in an earlier block, so only this block's pairs add to their sums (`mark_adds`), and
    /// the pairs add to no head's.
    fn block(&self, chunks: std::ops::Range<usize>, slots: BlockSlots) -> ChunkStats {
        let BlockSlots {
            first,
            out,
            shear,
            flags,
            sums,
            touching,
            ..
        } = slots;
        let mut stats = ChunkStats::default();
        // The chunks before `started` have their bodies' sums started from their weights.
        let mut started = chunks.start;
        for c in chunks.clone() {
            let reach = (self.plan.reach_end[c] as usize).min(chunks.end);
            for s in started..reach {
                if !self.in_head(s, chunks.start) {
                    for k in self.bodies_of(s) {
                        // SAFETY: body k is this block's, past its head: no other thread
                        // reads or writes its sum during the blocks.
                        unsafe { self.targets.start(k, self.pass.g * self.pass.mass[k]) };
                    }
                }
            }
            started = started.max(reach);
            let (p0, p1) = (
                self.plan.first_pair[c] as usize,
                self.plan.first_pair[c + 1] as usize,
            );
            let mut lo = p0;
            let before = stats.touching;
            while lo < p1 {
                let hi = (lo + CHUNK).min(p1);
                let r = lo - first..hi - first;
                let chunk_slots = ChunkSlots {
                    pairs: &self.pairs[lo..hi],
                    out: &mut out[r.clone()],
                    shear: &mut shear[r.clone()],
                    flags: &mut flags[r],
                };
                // SAFETY: the pairs add only to this block's bodies past its head (`adds`),
                // which no other thread reads or writes during the blocks: see above.
                stats = stats.then(unsafe {
                    linear_chunk_scattering(
                        &self.inputs,
                        chunk_slots,
                        lo,
                        self.dt,
                        self.targets,
                        self.keep_results,
                    )
                });
                lo = hi;
            }
            touching[c - chunks.start] = stats.touching - before;
            if !self.in_head(c, chunks.start) {
                let src = Scattered {
                    targets: self.targets,
                    walls: self.incidences,
                };
                let range = self.bodies_of(c);
                let base = range.start;
                // SAFETY: the chunk is this block's, past its head: see above.
                let state = unsafe { self.bodies.chunk(range.clone()) };
                sums[c - chunks.start] =
                    advance_chunk::<true, false>(&self.pass, &src, base, state);
                // SAFETY: as above.
                unsafe { self.place_centres(range) };
            }
        }
        stats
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
        let centre_ptr = self.spheres.pos.as_mut_ptr();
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
        let s = &self.spheres;
        let reference = self
            .broad
            .reference()
            .filter(|r| self.scratch.more_steps_follow && r.centers.len() == s.pos.len());
        // SAFETY: `centre_ptr` holds the sphere centres, which the sweep writes only through
        // the writer, a moved chunk's bodies' at a time (`Sweep::place_centres`), as it moves
        // their bodies: no pair still to come reads them.
        let centres = reference.map(|r| unsafe {
            CentreWriter::new(
                centre_ptr,
                (&s.offset, &s.radius, &s.body),
                (&b.spheres, &b.isotropic),
                r,
            )
        });
        let c = &mut self.contacts;
        let scratch = &mut self.scratch;
        let sums = &mut scratch.body_chunks;
        sums.clear();
        sums.resize(n_chunks, BodyChunk::default());
        let touching = &mut scratch.sweep_touching;
        if touching.len() != n_chunks {
            touching.clear();
            touching.resize(n_chunks, 0);
        }
        let n_blocks = rayon::current_num_threads().clamp(1, n_chunks.max(1));
        scratch
            .block_rates
            .weights(n_blocks, &mut scratch.block_weights);
        balance(
            &plan,
            n_bodies,
            touching,
            &scratch.block_weights,
            &mut scratch.sweep_bounds,
        );
        scratch.block_seconds.clear();
        scratch.block_seconds.resize(n_blocks, 0.0);
        // Each sum is started in the sweep (`Sweep::block`) before any pair adds to it.
        scratch.sweep_slip.resize(n_bodies, 0.0);
        mark_adds(
            &plan,
            n_bodies,
            &scratch.sweep_bounds,
            &mut scratch.sweep_adds,
        );
        // SAFETY: the body arrays hold `n_bodies` each (`SharedBodies::of`); the pairs add to
        // a body's force and torque, and its chunk is moved, as the sweep's plan says (below).
        let targets = unsafe {
            ScatterTargets::new(
                bodies.force,
                bodies.torque,
                &mut scratch.sweep_slip,
                &scratch.sweep_adds,
            )
        };
        let incidences = LoadSources {
            body_start: &c.body_start,
            body_inc: &c.body_inc,
            wall_start: &c.body_wall_start,
            wall_inc: &c.body_wall_inc,
            wall_out: &c.wall_out,
            first: 0,
            flags: &[],
            out: &[],
            extra: &[],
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
                plain_chunks: !scratch.no_plain_chunks,
            },
            incidences,
            bodies,
            targets,
            n_bodies,
            dt,
            keep_results: !scratch.more_steps_follow,
            centres: centres.as_ref(),
            bounds: &scratch.sweep_bounds,
        };
        scratch.pair_results_stale = scratch.more_steps_follow;
        assert!(
            sweep.inputs.in_lanes(),
            "a sweep needs the two-lane pair loop"
        );
        let slots = BlockSlots {
            first: 0,
            out: &mut c.out,
            shear: &mut c.shear_n,
            flags: &mut c.flags,
            sums,
            touching,
            seconds: &mut scratch.block_seconds,
        };
        let stats = if n_chunks == 0 {
            ChunkStats::default()
        } else {
            sweep.blocks(0..n_blocks, slots)
        };
        // The heads, now that every pair is done, side by side.
        let all = LoadSources {
            flags: &c.flags,
            out: &c.out,
            extra: &c.extra,
            ..incidences
        };
        // One work item per head chunk: a block's head is a run of neighbouring chunks, which
        // a split of all the chunks would leave to one thread.
        let heads = &mut scratch.sweep_heads;
        heads.clear();
        heads.extend(
            (0..n_chunks)
                .filter(|&c| sweep.is_head(c))
                .map(|c| (c, BodyChunk::default())),
        );
        heads
            .par_iter_mut()
            .with_max_len(1)
            .for_each(|(chunk, sums)| {
                let range = sweep.bodies_of(*chunk);
                let base = range.start;
                // SAFETY: every block is done; each head chunk is written by one item alone.
                let state = unsafe { sweep.bodies.chunk(range.clone()) };
                *sums = advance_chunk::<true, false>(&sweep.pass, &all, base, state);
                // SAFETY: as above.
                unsafe { sweep.place_centres(range) };
            });
        for &(chunk, sums) in heads.iter() {
            scratch.body_chunks[chunk] = sums;
        }
        block_costs(
            &plan,
            n_bodies,
            &scratch.sweep_touching,
            &scratch.sweep_bounds,
            &mut scratch.block_costs,
        );
        scratch
            .block_rates
            .record(&scratch.block_costs, &scratch.block_seconds);
        let centres_stale = centres.map(|w| w.stale());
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
        self.finish_body_pass(true)?;
        self.scratch.centres_written = centres_stale;
        Ok(())
    }
}

/// Per body, whether the pairs of a sweep in blocks `bounds` add to its sum: the bodies past
/// the heads (a head chunk's bodies gather after the blocks).
fn mark_adds(plan: &SweepPlan, n_bodies: usize, bounds: &[usize], adds: &mut Vec<bool>) {
    adds.clear();
    adds.resize(n_bodies, false);
    let len = plan.chunk_len;
    for block in bounds.windows(2) {
        for c in block[0]..block[1] {
            let head = (plan.earliest_reach[c] as usize) < block[0] * len;
            adds[c * len..((c + 1) * len).min(n_bodies)].fill(!head);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::test_scenes::swept_box as scene;
    use crate::{World, WorldBuilder};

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

    /// Run `steps` steps in a pool of `threads`, sweeping or not, moving chunks of free spheres
    /// at once (`plain`) or not; the bits after every tenth.
    fn run(
        b: &WorldBuilder,
        threads: usize,
        sweep: bool,
        plain: bool,
        steps: usize,
    ) -> (Vec<Vec<u64>>, u64) {
        run_shared(b, threads, sweep, plain, steps, None)
    }

    /// [`run`], the blocks' shares of the work at step `s` fixed to `shares(s)` if given.
    fn run_shared(
        b: &WorldBuilder,
        threads: usize,
        sweep: bool,
        plain: bool,
        steps: usize,
        shares: Option<&(dyn Fn(usize) -> Vec<u64> + Sync)>,
    ) -> (Vec<Vec<u64>>, u64) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut w = b.build().unwrap();
            w.sweep = sweep;
            w.scratch.no_plain_chunks = !plain;
            if plain {
                // Both kinds of chunk occur.
                let len = crate::accumulate::body_chunk(w.bodies.len(), w.spheres.len());
                let b = &w.bodies;
                let free_spheres = |c: &[bool], f: &[bool]| c.iter().zip(f).all(|(&i, &f)| i & !f);
                let kinds: Vec<bool> = b
                    .isotropic
                    .chunks(len)
                    .zip(b.fixed.chunks(len))
                    .map(|(i, f)| free_spheres(i, f))
                    .collect();
                assert!(kinds.contains(&true) && kinds.contains(&false), "{kinds:?}");
            }
            let mut out = Vec::new();
            for s in 0..steps {
                if sweep {
                    assert!(w.can_sweep() || s == 0, "the scene must sweep");
                }
                if let Some(f) = shares {
                    w.scratch.block_rates.pin(f(s));
                }
                w.step().unwrap();
                if s % 10 == 9 {
                    out.push(bits(&w));
                }
            }
            if sweep {
                // With more than one block, some chunk of a later block waited for the
                // second pass: the heads were exercised.
                let plan = w.contacts.sweep.as_ref().unwrap();
                let bounds = &w.scratch.sweep_bounds;
                let heads = (bounds[1]..plan.first_pair.len() - 1)
                    .filter(|&c| {
                        let k = bounds.partition_point(|&s| s <= c) - 1;
                        (plan.earliest_reach[c] as usize) < bounds[k] * plan.chunk_len
                    })
                    .count();
                assert!(
                    threads == 1 || heads > 0,
                    "no head chunk with {threads} threads"
                );
            }
            (out, w.rebuilds())
        })
    }

    /// The sweep gives the bits of the pair loop and then the body pass, with and without
    /// local damping, for any number of blocks (threads), across neighbour-list rebuilds; and
    /// chunks of free spheres moved at once give the bits of each body moved by `advance`.
    #[test]
    fn a_sweep_gives_the_bits_of_the_two_passes() {
        // Chunks of free spheres move at once without local damping and turns of spheres.
        for (damping, turns) in [(0.0, false), (0.0, true), (0.3, false)] {
            let mut b = scene(damping);
            b.sphere_orientation = turns;
            let (two_pass, rebuilds) = run(&b, 2, false, false, 120);
            assert!(rebuilds > 2, "the run must rebuild its lists ({rebuilds})");
            let runs = [(2, false), (1, true), (2, true), (3, true), (5, true)];
            for (threads, sweep) in runs {
                let (swept, r) = run(&b, threads, sweep, true, 120);
                assert_eq!(r, rebuilds);
                for (k, (a, s)) in two_pass.iter().zip(&swept).enumerate() {
                    assert!(
                        a == s,
                        "damping {damping}, turns {turns}, {threads} threads, sweep {sweep}: bits differ \
                         after step {}",
                        10 * k + 9
                    );
                }
            }
        }
    }

    /// However the work is shared between the blocks, fixed or changed every step (as the
    /// measured rates change it), the bits are the same; a sweep on two threads times both blocks and books
    /// their modelled work.
    #[test]
    fn any_shares_of_the_blocks_give_the_same_bits() {
        let b = scene(0.0);
        let (two_pass, rebuilds) = run(&b, 2, false, false, 120);
        let shares: [&[u64]; 4] = [&[1, 9], &[9, 1], &[1, 3, 1], &[5, 1, 1]];
        for s in shares {
            let (swept, r) = run_shared(&b, s.len(), true, true, 120, Some(&|_| s.to_vec()));
            assert_eq!(r, rebuilds);
            assert!(two_pass == swept, "shares {s:?}: bits differ");
        }
        // Shares that change every step, as measured ones do.
        for threads in [2, 3] {
            let every_step = |step: usize| {
                (0..threads)
                    .map(|k| 1 + ((step * 7 + k * 3) % 10) as u64)
                    .collect()
            };
            let (swept, r) = run_shared(&b, threads, true, true, 120, Some(&every_step));
            assert_eq!(r, rebuilds);
            assert!(
                two_pass == swept,
                "{threads} threads, shares of every step: bits differ"
            );
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        pool.install(|| {
            let mut w = b.build().unwrap();
            w.sweep = true;
            for _ in 0..3 {
                w.step().unwrap();
            }
            assert!(w.sweeps());
            let sc = &w.scratch;
            assert_eq!(sc.block_seconds.len(), 2);
            assert!(
                sc.block_seconds.iter().all(|&t| t > 0.0),
                "{:?}",
                sc.block_seconds
            );
            let plan = w.contacts.sweep.as_ref().unwrap();
            let mut all = Vec::new();
            let n_chunks = plan.first_pair.len() - 1;
            crate::balance::block_costs(
                plan,
                w.bodies.len(),
                &sc.sweep_touching,
                &[0, n_chunks],
                &mut all,
            );
            assert_eq!(sc.block_costs.iter().sum::<u64>(), all[0]);
            // The pinned shares of the first runs split the chunks elsewhere.
            let first_block = |s: &[u64]| {
                let mut w = b.build().unwrap();
                w.sweep = true;
                w.scratch.block_rates.pin(s.to_vec());
                w.step().unwrap();
                w.step().unwrap();
                w.scratch.sweep_bounds[1]
            };
            let (small, large) = (first_block(&[1, 9]), first_block(&[9, 1]));
            assert!(
                0 < small && small < large && large < n_chunks,
                "{small} {large}"
            );
        });
    }
}
