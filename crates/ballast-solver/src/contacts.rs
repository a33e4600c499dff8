//! Contact storage aligned with the broad phase's candidate lists: history and this step's
//! force for every sphere pair and every sphere–wall pair, and per-body incidence lists (CSR)
//! so forces are summed per body in a fixed order (no atomics, bit-identical for any thread
//! count).

use ballast_contact::ContactHistory;
use ballast_core::Vec3;
use serde::{Deserialize, Serialize};

use crate::walls::Wall;

/// Marks the `j` side of a pair in an incidence list.
pub(crate) const SIDE_J: u32 = 1 << 31;

/// Flags of a sphere pair (`ContactSet::flags`): its `hist` or result may differ from the
/// default.
pub(crate) const LIVE: u8 = 1;
/// The pair touched at its last evaluation: its `PairForce` is that evaluation's result.
pub(crate) const TOUCHING: u8 = 2;
/// Its `PairExtra` holds that evaluation's moment and dashpot force (else both are zero and
/// the slot is stale).
pub(crate) const EXTRA: u8 = 4;

/// What the per-body sums read of a touching sphere pair: one cache line.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C, align(64))]
pub(crate) struct PairForce {
    /// Force on `j`, N.
    pub force: Vec3,
    /// Contact point, m.
    pub point: Vec3,
    /// Energy dissipated by slip in this contact this step, J.
    pub friction: f64,
    /// Overlap depth, m.
    pub depth: f64,
}

// `pair_lanes::stream` writes it as eight f64 in this order.
const _: () = assert!(std::mem::size_of::<PairForce>() == 64);

/// The parts of a sphere pair's result that the linear law without dashpots leaves at zero,
/// stored apart and only when one is not (flag `EXTRA`), so the common contact writes and
/// reads one cache line instead of two.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct PairExtra {
    /// Extra moment on `j`, N·m.
    pub moment: Vec3,
    /// Dashpot part of `force`, N.
    pub damp_force: Vec3,
}

/// This step's whole result for one candidate pair (zero when not touching): the record of
/// every sphere–wall pair, and of a touching sphere pair in a saved state.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
#[repr(align(128))]
pub(crate) struct PairOut {
    /// Force on `j` (on the wall for wall pairs), N.
    pub force: Vec3,
    /// Contact point, m.
    pub point: Vec3,
    /// Extra moment on `j`, N·m.
    pub moment: Vec3,
    /// Dashpot part of `force`, N.
    pub damp_force: Vec3,
    /// Energy dissipated by slip in this contact this step, J.
    pub friction: f64,
    /// Overlap depth, m.
    pub depth: f64,
    /// Whether the pair overlapped this step.
    pub active: bool,
}

impl PairOut {
    /// The whole record of sphere pair with result `f`, extra parts `x` and flags `flags`.
    pub fn of_sphere_pair(f: &PairForce, x: &PairExtra, flags: u8) -> Self {
        let x = if flags & EXTRA != 0 {
            *x
        } else {
            PairExtra::default()
        };
        PairOut {
            force: f.force,
            point: f.point,
            moment: x.moment,
            damp_force: x.damp_force,
            friction: f.friction,
            depth: f.depth,
            active: flags & TOUCHING != 0,
        }
    }

    /// Split into a sphere pair's result, extra parts and flags.
    pub fn into_sphere_pair(self) -> (PairForce, PairExtra, u8) {
        let f = PairForce {
            force: self.force,
            point: self.point,
            friction: self.friction,
            depth: self.depth,
        };
        let x = PairExtra {
            moment: self.moment,
            damp_force: self.damp_force,
        };
        let mut flags = if self.active { LIVE | TOUCHING } else { 0 };
        if x != PairExtra::default() {
            flags |= EXTRA;
        }
        (f, x, flags)
    }
}

/// Candidate pairs with their history and forces.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub(crate) struct ContactSet {
    /// Sphere pairs (i < j), sorted.
    pub pairs: Vec<(u32, u32)>,
    /// Per sphere pair: the shear spring force of its history
    /// ([`ContactHistory::shear_force_n`]), N.
    pub shear_n: Vec<Vec3>,
    /// Per sphere pair: the rolling moment of its history
    /// ([`ContactHistory::rolling_moment_n_m`]), N·m. Apart from the shear force so that the
    /// linear law's pair loop reads and writes 24 bytes of history, not 48; it stays zero
    /// (and unread) under that law.
    pub rolling_n_m: Vec<Vec3>,
    /// Per sphere pair: the result of its last evaluation (valid with flag `TOUCHING`).
    #[serde(skip)]
    pub out: Vec<PairForce>,
    /// Per sphere pair: moment and dashpot force of its last evaluation (valid with `EXTRA`).
    #[serde(skip)]
    pub extra: Vec<PairExtra>,
    /// Per sphere pair: `LIVE | TOUCHING | EXTRA` (after the pair loop of a step `LIVE` and
    /// `TOUCHING` are both set exactly for the pairs that touch). A dense byte array, so the
    /// loops skip the (many) pairs that do not touch without reading their results.
    #[serde(skip)]
    pub flags: Vec<u8>,
    /// Sphere–wall pairs (sphere, wall), sorted.
    pub wall_pairs: Vec<(u32, u32)>,
    pub wall_hist: Vec<ContactHistory>,
    #[serde(skip)]
    pub wall_out: Vec<PairOut>,
    /// First sphere of the slow bodies of multi-rate stepping (`u32::MAX`: none). Pairs with
    /// a slow sphere follow all the others: `pairs[..n_fast]` and `pairs[n_fast..]` are each
    /// sorted ([`ContactSet::order_key`]); sphere–wall pairs of slow spheres are the tail
    /// `wall_pairs[n_fast_wall..]` (sorted by sphere, they come last anyway).
    pub slow_sphere: u32,
    pub n_fast: usize,
    pub n_fast_wall: usize,
    /// CSR of body → sphere-pair incidences (pair index | SIDE_J).
    pub body_start: Vec<u32>,
    pub body_inc: Vec<u32>,
    /// CSR of body → wall-pair incidences.
    pub body_wall_start: Vec<u32>,
    pub body_wall_inc: Vec<u32>,
    /// Number of spheres every pair of `pairs` was checked to lie within when the list was
    /// adopted (`usize::MAX`: not checked, e.g. just deserialised).
    #[serde(skip, default = "unchecked_pairs")]
    pair_spheres: usize,
    /// Length of the pair list `body_inc` was built from: its entries index a list that long.
    /// Not saved (a restored set rebuilds its incidences), so 0 until then.
    #[serde(skip)]
    incidence_pairs: usize,
    /// How the pairs meet the body chunks, for one sweep over pairs and bodies (`sweep.rs`);
    /// built with the incidences, `None` where the lists are not in the order it needs.
    #[serde(skip)]
    pub sweep: Option<SweepPlan>,
    #[serde(skip)]
    scratch_hist: Vec<ContactHistory>,
    #[serde(skip)]
    scratch_vec: Vec<Vec3>,
    #[serde(skip)]
    scratch_pairs: Vec<(u32, u32)>,
    #[serde(skip)]
    scratch_out: Vec<PairOut>,
    #[serde(skip)]
    scratch_slots: Vec<Option<usize>>,
    #[serde(skip)]
    scratch_carry: Vec<(PairForce, PairExtra, u8)>,
}

impl Default for ContactSet {
    fn default() -> Self {
        Self {
            pairs: Vec::new(),
            shear_n: Vec::new(),
            rolling_n_m: Vec::new(),
            out: Vec::new(),
            extra: Vec::new(),
            flags: Vec::new(),
            wall_pairs: Vec::new(),
            wall_hist: Vec::new(),
            wall_out: Vec::new(),
            slow_sphere: u32::MAX,
            n_fast: 0,
            n_fast_wall: 0,
            body_start: Vec::new(),
            body_inc: Vec::new(),
            body_wall_start: Vec::new(),
            body_wall_inc: Vec::new(),
            pair_spheres: usize::MAX,
            incidence_pairs: 0,
            sweep: None,
            scratch_hist: Vec::new(),
            scratch_vec: Vec::new(),
            scratch_pairs: Vec::new(),
            scratch_out: Vec::new(),
            scratch_slots: Vec::new(),
            scratch_carry: Vec::new(),
        }
    }
}

impl ContactSet {
    /// Adopt a new sorted candidate list, carrying the history of pairs that persist. With
    /// slow spheres the list is split, fast pairs first, and the slow pairs also keep their
    /// last result: it acts on the fast bodies until the slow pairs are evaluated again.
    /// (Without, every pair is fast and the list keeps its order.)
    pub fn adopt_pairs(&mut self, new_pairs: &[(u32, u32)], n_spheres: usize) {
        assert!(
            new_pairs
                .iter()
                .all(|&(i, j)| (i as usize) < n_spheres && (j as usize) < n_spheres),
            "a candidate pair beyond the {n_spheres} spheres"
        );
        self.pair_spheres = n_spheres;
        let slow = self.slow_sphere;
        let key = |p: &(u32, u32)| Self::order_key(slow, p);
        let split = &mut self.scratch_pairs;
        split.clear();
        split.extend(new_pairs.iter().filter(|p| p.1 < slow));
        let n_fast = split.len();
        split.extend(new_pairs.iter().filter(|p| p.1 >= slow));
        let split = &self.scratch_pairs;
        for part in [&mut self.shear_n, &mut self.rolling_n_m] {
            merge_by_key(
                &self.pairs,
                part,
                split,
                key,
                Vec3::zeros(),
                &mut self.scratch_vec,
            );
            std::mem::swap(part, &mut self.scratch_vec);
        }
        // The slow pairs' results, extra parts and flags follow their pairs; the fast pairs
        // start the step with no result, flagged live when they carry a history.
        let old_fast = self.n_fast.min(self.pairs.len());
        carried_slots(
            &self.pairs[old_fast..],
            &split[n_fast..],
            key,
            &mut self.scratch_slots,
        );
        let carry = &mut self.scratch_carry;
        carry.clear();
        carry.extend(self.scratch_slots.iter().map(|&o| {
            let o = o.map(|o| o + old_fast);
            match o {
                Some(o) if o < self.out.len() && o < self.extra.len() && o < self.flags.len() => {
                    (self.out[o], self.extra[o], self.flags[o])
                }
                _ => (PairForce::default(), PairExtra::default(), 0),
            }
        }));
        // Fast slots are read only once the pair loop has flagged them (`TOUCHING`, `EXTRA`),
        // so their stale values are kept rather than cleared.
        self.out.resize(n_fast, PairForce::default());
        self.out.extend(carry.iter().map(|c| c.0));
        self.extra.resize(n_fast, PairExtra::default());
        self.extra.extend(carry.iter().map(|c| c.1));
        self.flags.clear();
        self.flags
            .extend((0..n_fast).map(|k| live_flag(self.shear_n[k], self.rolling_n_m[k])));
        self.flags.extend(carry.iter().map(|c| c.2));
        std::mem::swap(&mut self.pairs, &mut self.scratch_pairs);
        // A plan holds only for the list it was built from (`rebuild_incidence`).
        self.sweep = None;
        self.n_fast = n_fast;
    }

    /// The order of the pair list: fast pairs (no slow sphere) first, each part sorted.
    pub fn order_key(slow_sphere: u32, p: &(u32, u32)) -> (bool, u32, u32) {
        (p.1 >= slow_sphere, p.0, p.1)
    }

    /// Set the first slow sphere (`u32::MAX`: none) and put the lists in its order, keeping
    /// every history, result and flag. The incidence lists must be rebuilt after it.
    pub fn set_slow_sphere(&mut self, slow_sphere: u32) {
        if slow_sphere == self.slow_sphere {
            return;
        }
        self.ensure_live();
        let mut e: Vec<(usize, (u32, u32))> = self.pairs.iter().copied().enumerate().collect();
        e.sort_unstable_by_key(|x| Self::order_key(slow_sphere, &x.1));
        self.slow_sphere = slow_sphere;
        self.n_fast = e.partition_point(|x| x.1 .1 < slow_sphere);
        self.pairs = e.iter().map(|x| x.1).collect();
        self.sweep = None;
        self.shear_n = e.iter().map(|x| self.shear_n[x.0]).collect();
        self.rolling_n_m = e.iter().map(|x| self.rolling_n_m[x.0]).collect();
        self.out = e.iter().map(|x| self.out[x.0]).collect();
        self.extra = e.iter().map(|x| self.extra[x.0]).collect();
        self.flags = e.iter().map(|x| self.flags[x.0]).collect();
        self.n_fast_wall = self.wall_pairs.partition_point(|&(s, _)| s < slow_sphere);
    }

    /// After the body pass of an outer step: the slow contacts' slip energy has been booked
    /// by both bodies; it must not be booked again while their results stand.
    pub fn slip_booked(&mut self) {
        let n_fast = self.n_fast.min(self.out.len());
        for (o, &flags) in self.out[n_fast..].iter_mut().zip(&self.flags[n_fast..]) {
            if flags & TOUCHING != 0 {
                o.friction = 0.0;
            }
        }
    }

    /// No sphere pair has a result record any more (a run that stopped after a step that left
    /// some out, [`crate::World::run_steps`]); histories stay.
    pub fn forget_results(&mut self) {
        for f in &mut self.flags {
            *f &= !TOUCHING;
        }
    }

    /// Make `out`, `extra` and `flags` match `pairs` (after a restore that did not set them):
    /// no results, live where a history is carried.
    pub fn ensure_live(&mut self) {
        let n = self.pairs.len();
        if self.out.len() != n || self.extra.len() != n || self.flags.len() != n {
            self.out.clear();
            self.out.resize(n, PairForce::default());
            self.extra.clear();
            self.extra.resize(n, PairExtra::default());
            self.flags.clear();
            self.flags.extend(
                self.shear_n
                    .iter()
                    .zip(&self.rolling_n_m)
                    .map(|(&f, &m)| live_flag(f, m)),
            );
        }
    }

    /// Rebuild the sphere–wall candidates (gap < skin), carrying history.
    pub fn rebuild_wall_pairs(
        &mut self,
        pos: &[[f64; 3]],
        radius: &[f64],
        walls: &[Wall],
        skin: f64,
    ) {
        let mut new_pairs = Vec::with_capacity(self.wall_pairs.len() + 16);
        for (s, (p, &r)) in pos.iter().zip(radius).enumerate() {
            for (w, wall) in walls.iter().enumerate() {
                if wall.geometry.gap(Vec3::from(*p), r) < skin {
                    new_pairs.push((s as u32, w as u32));
                }
            }
        }
        merge_history(
            &self.wall_pairs,
            &self.wall_hist,
            &new_pairs,
            &mut self.scratch_hist,
        );
        std::mem::swap(&mut self.wall_hist, &mut self.scratch_hist);
        // Slow spheres' wall contacts keep acting until they are evaluated again.
        let n_fast = new_pairs.partition_point(|&(s, _)| s < self.slow_sphere);
        let old_fast = self.n_fast_wall.min(self.wall_pairs.len());
        merge_by_key(
            &self.wall_pairs[old_fast..],
            &self.wall_out[old_fast.min(self.wall_out.len())..],
            &new_pairs[n_fast..],
            |p: &(u32, u32)| *p,
            PairOut::default(),
            &mut self.scratch_out,
        );
        self.wall_out.clear();
        self.wall_out.resize(n_fast, PairOut::default());
        self.wall_out.extend_from_slice(&self.scratch_out);
        self.wall_pairs = new_pairs;
        self.n_fast_wall = n_fast;
    }

    /// The history of sphere pair `k`, whole.
    pub fn history(&self, k: usize) -> ContactHistory {
        ContactHistory {
            shear_force_n: self.shear_n[k],
            rolling_moment_n_m: self.rolling_n_m[k],
        }
    }

    /// Whether every pair's spheres index arrays of `n_spheres` spheres.
    pub fn pairs_within(&self, n_spheres: usize) -> bool {
        self.pair_spheres == n_spheres
    }

    /// Whether every sphere-pair incidence indexes `flags`, `out` and `extra`: the incidences
    /// were built from the current pair list and all three are as long as it. The per-body
    /// sums read them unchecked after asserting this once.
    pub fn incidences_index_outputs(&self) -> bool {
        let n = self.pairs.len();
        self.incidence_pairs == n
            && self.flags.len() == n
            && self.out.len() == n
            && self.extra.len() == n
    }

    /// Rebuild both incidence lists from the pair lists.
    pub fn rebuild_incidence(&mut self, sphere_body: &[u32], n_bodies: usize) {
        self.incidence_pairs = self.pairs.len();
        self.sweep = SweepPlan::new(&self.pairs, sphere_body, n_bodies);
        build_csr(
            n_bodies,
            self.pairs.iter().enumerate().flat_map(|(k, &(a, b))| {
                [
                    (sphere_body[a as usize], k as u32),
                    (sphere_body[b as usize], k as u32 | SIDE_J),
                ]
            }),
            &mut self.body_start,
            &mut self.body_inc,
        );
        build_csr(
            n_bodies,
            self.wall_pairs
                .iter()
                .enumerate()
                .map(|(k, &(s, _))| (sphere_body[s as usize], k as u32)),
            &mut self.body_wall_start,
            &mut self.body_wall_inc,
        );
    }
}

/// How the sphere pairs fall on the chunks of the body pass (`accumulate::body_chunk`), where
/// the pairs are sorted by their first sphere and the spheres by body: the pairs whose first
/// body is in chunk `c` are then `first_pair[c]..first_pair[c + 1]`, and every pair of them
/// has its second body at or after its first.
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct SweepPlan {
    /// Bodies per chunk.
    pub chunk_len: usize,
    /// Per chunk, and one past the last: the first pair whose first body is in that chunk or
    /// later.
    pub first_pair: Vec<u32>,
    /// Per chunk: the first body of the pairs whose second body is in it, the earliest
    /// (`u32::MAX` where none). A block of chunks that starts after it cannot move that chunk
    /// before an earlier block's pairs are done (`sweep.rs`).
    pub earliest_reach: Vec<u32>,
    /// Per chunk: one past the last chunk that a pair whose first body is in it reaches (at
    /// least one past itself). A sweep starts the sums of the bodies up to there before the
    /// chunk's pairs add to them (`sweep.rs`).
    pub reach_end: Vec<u32>,
    /// The length of the pair list it was built for.
    pub pairs: usize,
}

impl SweepPlan {
    /// The plan of `pairs` over the bodies of `sphere_body`, or `None` when the lists are not
    /// in its order (multi-rate stepping sorts its slow pairs last).
    fn new(pairs: &[(u32, u32)], sphere_body: &[u32], n_bodies: usize) -> Option<Self> {
        let body = |s: u32| sphere_body[s as usize];
        let ordered = sphere_body.windows(2).all(|w| w[0] <= w[1])
            && pairs.windows(2).all(|w| w[0].0 <= w[1].0)
            && pairs.iter().all(|&(i, j)| i < j);
        if !ordered || n_bodies == 0 {
            return None;
        }
        let chunk_len = crate::accumulate::body_chunk(n_bodies, sphere_body.len());
        let n_chunks = n_bodies.div_ceil(chunk_len);
        if pairs.iter().any(|&(_, j)| body(j) as usize >= n_bodies) {
            return None;
        }
        let mut first_pair = Vec::with_capacity(n_chunks + 1);
        let mut p = 0;
        for c in 0..n_chunks {
            first_pair.push(p as u32);
            let end = ((c + 1) * chunk_len).min(n_bodies) as u32;
            p += pairs[p..].partition_point(|&(i, _)| body(i) < end);
        }
        first_pair.push(p as u32);
        let mut earliest_reach = vec![u32::MAX; n_chunks];
        let mut reach_end: Vec<u32> = (1..=n_chunks as u32).collect();
        for &(i, j) in pairs {
            let c = body(j) as usize / chunk_len;
            earliest_reach[c] = earliest_reach[c].min(body(i));
            let from = body(i) as usize / chunk_len;
            reach_end[from] = reach_end[from].max(c as u32 + 1);
        }
        Some(SweepPlan {
            chunk_len,
            first_pair,
            earliest_reach,
            reach_end,
            pairs: pairs.len(),
        })
    }
}

fn unchecked_pairs() -> usize {
    usize::MAX
}

/// `LIVE` for a pair that carries a history.
fn live_flag(shear_n: Vec3, rolling_n_m: Vec3) -> u8 {
    if shear_n != Vec3::zeros() || rolling_n_m != Vec3::zeros() {
        LIVE
    } else {
        0
    }
}

/// Counting sort of (body, entry) by body, keeping entry order within a body.
fn build_csr(
    n: usize,
    items: impl Iterator<Item = (u32, u32)> + Clone,
    start: &mut Vec<u32>,
    inc: &mut Vec<u32>,
) {
    start.clear();
    start.resize(n + 1, 0);
    for (b, _) in items.clone() {
        start[b as usize + 1] += 1;
    }
    for k in 0..n {
        start[k + 1] += start[k];
    }
    inc.clear();
    inc.resize(start[n] as usize, 0);
    let mut fill: Vec<u32> = start[..n].to_vec();
    for (b, e) in items {
        inc[fill[b as usize] as usize] = e;
        fill[b as usize] += 1;
    }
}

/// Carry the history of `old` keys into the order of `new` keys (both sorted); new pairs start
/// from rest.
fn merge_history<K: Ord + Copy>(
    old: &[K],
    old_hist: &[ContactHistory],
    new: &[K],
    out: &mut Vec<ContactHistory>,
) {
    merge_by_key(old, old_hist, new, |k| *k, ContactHistory::default(), out);
}

/// Carry the values of `old` entries into the order of `new` entries, both sorted by `key`;
/// entries not in `old` get `fresh` (so does an old entry past the end of `old_values`).
fn merge_by_key<E: Copy, O: Ord, V: Copy>(
    old: &[E],
    old_values: &[V],
    new: &[E],
    key: impl Fn(&E) -> O,
    fresh: V,
    out: &mut Vec<V>,
) {
    out.clear();
    out.reserve(new.len());
    let mut o = 0;
    for e in new {
        let k = key(e);
        while o < old.len() && key(&old[o]) < k {
            o += 1;
        }
        if o < old.len() && o < old_values.len() && key(&old[o]) == k {
            out.push(old_values[o]);
        } else {
            out.push(fresh);
        }
    }
}

/// For each entry of `new`, the index of the same entry in `old` (both sorted by `key`), if
/// it is there.
fn carried_slots<E, O: Ord>(
    old: &[E],
    new: &[E],
    key: impl Fn(&E) -> O,
    out: &mut Vec<Option<usize>>,
) {
    out.clear();
    let mut o = 0;
    for e in new {
        let k = key(e);
        while o < old.len() && key(&old[o]) < k {
            o += 1;
        }
        out.push((o < old.len() && key(&old[o]) == k).then_some(o));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The plan of a small list: which pairs each body chunk starts, and how early a pair
    /// reaching each chunk starts; none for lists out of its order.
    #[test]
    fn sweep_plan_of_a_small_list() {
        // 40 spheres; spheres 30 and 31 make one body (clump), so 39 bodies in chunks of 8.
        let sphere_body: Vec<u32> = (0..40u32)
            .map(|s| if s <= 30 { s } else { s - 1 })
            .collect();
        assert_eq!(crate::accumulate::body_chunk(39, 40), 8);
        let pairs = [
            (0, 1),
            (0, 20),
            (3, 9),
            (9, 10),
            (12, 38),
            (17, 18),
            (31, 39),
        ];
        let plan = SweepPlan::new(&pairs, &sphere_body, 39).expect("ordered lists");
        assert_eq!(plan.chunk_len, 8);
        // Chunks 0..8, 8..16, 16..24, 24..32, 32..39 (bodies); pair (31, 39) is of body 30.
        assert_eq!(plan.first_pair, [0, 3, 5, 6, 7, 7]);
        // Body 20 (chunk 2) is reached from body 0, body 9 (chunk 1) from 3, body 37 (sphere
        // 38, chunk 4) from 12 and body 38 from body 30 (sphere 31).
        assert_eq!(plan.earliest_reach, [0, 3, 0, u32::MAX, 12]);
        // Chunk 0's pairs reach chunk 2 (body 20), chunk 1's chunk 4 (body 37), chunk 3's
        // chunk 4 (body 38); chunks 2 and 4 reach only themselves.
        assert_eq!(plan.reach_end, [3, 5, 3, 5, 5]);
        assert_eq!(plan.pairs, pairs.len());
        // Out of order: pairs not sorted by first sphere, or spheres not sorted by body.
        assert!(SweepPlan::new(&[(3, 4), (1, 2)], &sphere_body, 39).is_none());
        let mut shuffled = sphere_body.clone();
        shuffled.swap(4, 5);
        assert!(SweepPlan::new(&pairs, &shuffled, 39).is_none());
    }

    #[test]
    fn history_follows_its_pair() {
        let mut c = ContactSet::default();
        c.adopt_pairs(&[(0, 1), (0, 2), (1, 2)], 3);
        c.shear_n[1] = Vec3::x();
        c.shear_n[2] = Vec3::y();
        c.rolling_n_m[2] = Vec3::z();
        c.adopt_pairs(&[(0, 2), (0, 3), (1, 2)], 4);
        assert_eq!(c.shear_n, vec![Vec3::x(), Vec3::zeros(), Vec3::y()]);
        assert_eq!(c.rolling_n_m, vec![Vec3::zeros(), Vec3::zeros(), Vec3::z()]);
        assert_eq!(c.flags, vec![LIVE, 0, LIVE]);
    }

    #[test]
    fn incidence_lists_every_pair_twice_in_order() {
        let mut c = ContactSet::default();
        c.adopt_pairs(&[(0, 1), (0, 2), (1, 2)], 3);
        c.rebuild_incidence(&[0, 1, 1], 2);
        assert_eq!(c.body_start, vec![0, 2, 6]);
        assert_eq!(c.body_inc, vec![0, 1, SIDE_J, 1 | SIDE_J, 2, 2 | SIDE_J]);
    }
}
