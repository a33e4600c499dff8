//! How a sweep (`sweep.rs`) splits its chunks into one block per thread: by the work each chunk
//! did at the last step (its candidate pairs, touching pairs and bodies, weighed in about the
//! instructions of a candidate pair), in shares that follow the speed each block was measured
//! to sweep at.
//!
//! Why measured speeds: the weights miss part of the work (on the bench bed the second block
//! took a tenth longer than the first at the same modelled work), and a core that another job
//! shares sweeps slower; either way the step waits for the slowest block. Each step times its
//! blocks; a block's next share is its rate (modelled work per second), smoothed over steps.
//! The split changes which thread does which chunks, never a bit (`sweep.rs`, tests there).

use crate::contacts::SweepPlan;

/// Costs of a candidate pair, a touching pair and a body, in about the instructions of a
/// candidate pair (from cachegrind on the bench bed: about 35, 370 and 270 instructions).
const PAIR_COST: u64 = 1;
const TOUCHING_COST: u64 = 10;
const BODY_COST: u64 = 8;

/// A block's share of the work when all sweep at the same rate, in the units of
/// [`BlockRates::weights`].
pub(crate) const EQUAL_SHARE: u64 = 1 << 16;

/// The modelled work of chunk `c`, which had `touching[c]` touching pairs.
fn chunk_cost(plan: &SweepPlan, n_bodies: usize, touching: &[u32], c: usize) -> u64 {
    let pairs = u64::from(plan.first_pair[c + 1] - plan.first_pair[c]);
    let bodies = (((c + 1) * plan.chunk_len).min(n_bodies) - c * plan.chunk_len) as u64;
    PAIR_COST * pairs + TOUCHING_COST * u64::from(touching[c]) + BODY_COST * bodies
}

/// The modelled work of each block `bounds` gives (first chunk of each, and the end).
pub(crate) fn block_costs(
    plan: &SweepPlan,
    n_bodies: usize,
    touching: &[u32],
    bounds: &[usize],
    costs: &mut Vec<u64>,
) {
    costs.clear();
    costs.extend(bounds.windows(2).map(|b| {
        (b[0]..b[1])
            .map(|c| chunk_cost(plan, n_bodies, touching, c))
            .sum::<u64>()
    }));
}

/// Split the chunks into `weights.len()` blocks, block `k` getting about `weights[k]` parts of
/// the work by the touching pairs of the last step (`touching`): the packing's loaded bottom
/// has many more than its top. Writes the first chunk of each block, and the end, to `bounds`.
pub(crate) fn balance(
    plan: &SweepPlan,
    n_bodies: usize,
    touching: &[u32],
    weights: &[u64],
    bounds: &mut Vec<usize>,
) {
    let n_blocks = weights.len();
    let n_chunks = plan.first_pair.len() - 1;
    let total: u64 = (0..n_chunks)
        .map(|c| chunk_cost(plan, n_bodies, touching, c))
        .sum();
    let all: u64 = weights.iter().sum();
    bounds.clear();
    bounds.push(0);
    // The work before block `bounds.len()`, in parts of `all`.
    let mut before = weights.first().copied().unwrap_or(0);
    let mut done = 0;
    for c in 0..n_chunks {
        // Block `bounds.len()` starts at the first chunk past the work of the blocks before it.
        while bounds.len() < n_blocks
            && u128::from(done) * u128::from(all) >= u128::from(total) * u128::from(before)
        {
            before += weights[bounds.len()];
            bounds.push(c);
        }
        done += chunk_cost(plan, n_bodies, touching, c);
    }
    while bounds.len() < n_blocks {
        bounds.push(n_chunks);
    }
    bounds.push(n_chunks);
}

/// Each block's measured rate of work, smoothed over steps.
#[derive(Debug, Clone, Default)]
pub(crate) struct BlockRates {
    /// Modelled work per second, per block (empty: none measured yet).
    rates: Vec<f64>,
    /// Shares fixed by a test; measurements are then ignored.
    pinned: Option<Vec<u64>>,
}

/// How much of a new measurement enters the smoothed rate: a block slowed once (the thread
/// held back for a while) moves its share by a fraction of that.
const SMOOTHING: f64 = 0.25;

/// No block's share leaves `[1/LIMIT, LIMIT]` times the equal one.
const LIMIT: f64 = 2.0;

impl BlockRates {
    /// The shares of `n_blocks` blocks for the next sweep: proportional to their rates, equal
    /// (`EQUAL_SHARE` each) until measured.
    pub(crate) fn weights(&self, n_blocks: usize, out: &mut Vec<u64>) {
        out.clear();
        if let Some(p) = self.pinned.as_ref().filter(|p| p.len() == n_blocks) {
            out.extend_from_slice(p);
        } else if self.rates.len() != n_blocks {
            out.resize(n_blocks, EQUAL_SHARE);
        } else {
            let mean = self.rates.iter().sum::<f64>() / n_blocks as f64;
            out.extend(self.rates.iter().map(|&r| {
                let share = (r / mean).clamp(1.0 / LIMIT, LIMIT);
                (share * EQUAL_SHARE as f64).round() as u64
            }));
        }
    }

    /// Book a sweep whose blocks did `costs` of modelled work in `seconds`. A sweep with a
    /// block that did no work, or a time that is not positive and finite, teaches nothing.
    pub(crate) fn record(&mut self, costs: &[u64], seconds: &[f64]) {
        assert_eq!(costs.len(), seconds.len(), "a time per block");
        let usable = costs.len() > 1
            && costs.iter().all(|&c| c > 0)
            && seconds.iter().all(|&s| s.is_finite() && s > 0.0);
        if !usable || self.pinned.is_some() {
            return;
        }
        let measured = costs.iter().zip(seconds).map(|(&c, &s)| c as f64 / s);
        if self.rates.len() != costs.len() {
            self.rates = measured.collect();
        } else {
            for (r, m) in self.rates.iter_mut().zip(measured) {
                *r += SMOOTHING * (m - *r);
            }
        }
    }

    /// Fix the shares (a test of the split's freedom).
    #[cfg(test)]
    pub(crate) fn pin(&mut self, weights: Vec<u64>) {
        self.pinned = Some(weights);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan() -> SweepPlan {
        SweepPlan {
            chunk_len: 10,
            first_pair: (0..=8).map(|c| c * 20).collect(),
            earliest_reach: vec![u32::MAX; 8],
            reach_end: (1..=8).collect(),
            pairs: 160,
        }
    }

    /// The blocks split the work by the last step's touching pairs: a chunk heavy with
    /// contacts gets a block of its own, and every block boundary is a chunk index in order.
    #[test]
    fn blocks_balance_the_touching_pairs() {
        let plan = plan();
        let mut bounds = Vec::new();
        let equal = |n| vec![EQUAL_SHARE; n];
        // Equal chunks: equal blocks.
        balance(&plan, 80, &[0; 8], &equal(2), &mut bounds);
        assert_eq!(bounds, [0, 4, 8]);
        balance(&plan, 80, &[0; 8], &equal(4), &mut bounds);
        assert_eq!(bounds, [0, 2, 4, 6, 8]);
        // The first chunk carries most of the contacts: the first block is that chunk alone.
        balance(
            &plan,
            80,
            &[200, 0, 0, 0, 0, 0, 0, 0],
            &equal(2),
            &mut bounds,
        );
        assert_eq!(bounds, [0, 1, 8]);
        // Work the first chunk's share covers twice over: the block after it is empty.
        balance(
            &plan,
            80,
            &[5000, 0, 0, 0, 0, 0, 0, 0],
            &equal(3),
            &mut bounds,
        );
        assert_eq!(bounds, [0, 1, 1, 8]);
    }

    /// Unequal shares: a block with three times the share of the other gets three quarters
    /// of equal chunks, and its modelled work is counted as the chunks' sum.
    #[test]
    fn shares_split_the_work_in_proportion() {
        let plan = plan();
        let mut bounds = Vec::new();
        balance(&plan, 80, &[0; 8], &[3, 1], &mut bounds);
        assert_eq!(bounds, [0, 6, 8]);
        balance(&plan, 80, &[0; 8], &[1, 3], &mut bounds);
        assert_eq!(bounds, [0, 2, 8]);
        balance(&plan, 80, &[0; 8], &[1, 2, 1], &mut bounds);
        assert_eq!(bounds, [0, 2, 6, 8]);
        let mut costs = Vec::new();
        block_costs(&plan, 80, &[1, 0, 0, 0, 0, 0, 0, 2], &bounds, &mut costs);
        // Per chunk 20 candidates and 10 bodies: 20 + 80, and 10 per touching pair.
        assert_eq!(costs, [210, 400, 220]);
    }

    /// Two blocks whose threads sweep at 3 and 1 units a second: the shares go to three to one
    /// and their times become equal; the share stays within its limit for a thread stalled
    /// for good; times that cannot be used change nothing.
    #[test]
    fn rates_even_out_the_blocks_times() {
        let mut rates = BlockRates::default();
        let mut weights = Vec::new();
        rates.weights(2, &mut weights);
        assert_eq!(weights, [EQUAL_SHARE; 2]);
        let speed = [3.0, 1.0];
        let total = 4000.0;
        for _ in 0..60 {
            rates.weights(2, &mut weights);
            let all = (weights[0] + weights[1]) as f64;
            let costs: Vec<u64> = weights
                .iter()
                .map(|&w| (total * w as f64 / all) as u64)
                .collect();
            let seconds: Vec<f64> = costs
                .iter()
                .zip(speed)
                .map(|(&c, v)| c as f64 / v)
                .collect();
            rates.record(&costs, &seconds);
        }
        rates.weights(2, &mut weights);
        let share = weights[0] as f64 / (weights[0] + weights[1]) as f64;
        assert!((share - 0.75).abs() < 1e-3, "share {share}");
        let before = weights.clone();
        rates.record(&[1000, 0], &[1.0, 1.0]);
        rates.record(&[1000, 1000], &[f64::NAN, 1.0]);
        rates.record(&[1000, 1000], &[0.0, 1.0]);
        rates.weights(2, &mut weights);
        assert_eq!(weights, before);
        for _ in 0..100 {
            rates.record(&[1000, 1000], &[1.0, 1e6]);
        }
        rates.weights(2, &mut weights);
        assert_eq!(weights[1], (EQUAL_SHARE as f64 / LIMIT).round() as u64);
        // Another number of blocks: equal shares again until measured.
        rates.weights(3, &mut weights);
        assert_eq!(weights, [EQUAL_SHARE; 3]);
    }
}
