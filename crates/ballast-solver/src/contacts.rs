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

/// This step's result for one candidate pair (zero when not touching).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct PairOut {
    /// Force on `j` (on the wall for wall pairs), N.
    pub force: Vec3,
    /// Contact point, m.
    pub point: Vec3,
    /// Extra moment on `j`, N·m.
    pub moment: Vec3,
    /// Normal force, N; 0 when not in contact.
    pub normal_force: f64,
    /// Dashpot part of `force`, N.
    pub damp_force: Vec3,
    /// Energy dissipated by slip in this contact this step, J.
    pub friction: f64,
    /// Overlap depth, m.
    pub depth: f64,
    /// Whether the pair overlapped this step.
    pub active: bool,
}

/// Candidate pairs with their history and forces.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub(crate) struct ContactSet {
    /// Sphere pairs (i < j), sorted.
    pub pairs: Vec<(u32, u32)>,
    pub hist: Vec<ContactHistory>,
    #[serde(skip)]
    pub out: Vec<PairOut>,
    /// Per sphere pair: `out` or `hist` may differ from the default (after the pair loop of a
    /// step: exactly `out[k].active`). A dense byte array, so the loops skip the (many) pairs
    /// that do not touch without reading or writing their large `PairOut`.
    #[serde(skip)]
    pub live: Vec<bool>,
    /// Sphere–wall pairs (sphere, wall), sorted.
    pub wall_pairs: Vec<(u32, u32)>,
    pub wall_hist: Vec<ContactHistory>,
    #[serde(skip)]
    pub wall_out: Vec<PairOut>,
    /// CSR of body → sphere-pair incidences (pair index | SIDE_J).
    pub body_start: Vec<u32>,
    pub body_inc: Vec<u32>,
    /// CSR of body → wall-pair incidences.
    pub body_wall_start: Vec<u32>,
    pub body_wall_inc: Vec<u32>,
    #[serde(skip)]
    scratch_hist: Vec<ContactHistory>,
}

impl ContactSet {
    /// Adopt a new sorted candidate list, carrying the history of pairs that persist.
    pub fn adopt_pairs(&mut self, new_pairs: &[(u32, u32)]) {
        merge_history(&self.pairs, &self.hist, new_pairs, &mut self.scratch_hist);
        std::mem::swap(&mut self.hist, &mut self.scratch_hist);
        self.pairs.clear();
        self.pairs.extend_from_slice(new_pairs);
        self.out.clear();
        self.out.resize(self.pairs.len(), PairOut::default());
        self.live.clear();
        self.live
            .extend(self.hist.iter().map(|h| *h != ContactHistory::default()));
    }

    /// Make `out` and `live` match `pairs` (after a restore that did not set them).
    pub fn ensure_live(&mut self) {
        if self.out.len() != self.pairs.len() {
            self.out.clear();
            self.out.resize(self.pairs.len(), PairOut::default());
            self.live.clear();
        }
        if self.live.len() != self.pairs.len() {
            self.live.clear();
            self.live.extend(
                self.out
                    .iter()
                    .zip(&self.hist)
                    .map(|(o, h)| o.active || *h != ContactHistory::default()),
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
        self.wall_pairs = new_pairs;
        self.wall_out.clear();
        self.wall_out
            .resize(self.wall_pairs.len(), PairOut::default());
    }

    /// Rebuild both incidence lists from the pair lists.
    pub fn rebuild_incidence(&mut self, sphere_body: &[u32], n_bodies: usize) {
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
    out.clear();
    out.reserve(new.len());
    let mut o = 0;
    for key in new {
        while o < old.len() && old[o] < *key {
            o += 1;
        }
        if o < old.len() && old[o] == *key {
            out.push(old_hist[o]);
        } else {
            out.push(ContactHistory::default());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_follows_its_pair() {
        let mut c = ContactSet::default();
        c.adopt_pairs(&[(0, 1), (0, 2), (1, 2)]);
        c.hist[1].shear_force_n = Vec3::x();
        c.hist[2].shear_force_n = Vec3::y();
        c.adopt_pairs(&[(0, 2), (0, 3), (1, 2)]);
        assert_eq!(c.hist[0].shear_force_n, Vec3::x());
        assert_eq!(c.hist[1].shear_force_n, Vec3::zeros());
        assert_eq!(c.hist[2].shear_force_n, Vec3::y());
    }

    #[test]
    fn incidence_lists_every_pair_twice_in_order() {
        let mut c = ContactSet::default();
        c.adopt_pairs(&[(0, 1), (0, 2), (1, 2)]);
        c.rebuild_incidence(&[0, 1, 1], 2);
        assert_eq!(c.body_start, vec![0, 2, 6]);
        assert_eq!(c.body_inc, vec![0, 1, SIDE_J, 1 | SIDE_J, 2, 2 | SIDE_J]);
    }
}
