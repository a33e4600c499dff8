//! The multilevel grid itself: spheres sorted by (level, cell), and the pair search
//! (Ogarko & Luding 2012, §3).
//!
//! Every sphere is stored in exactly one cell, of its own level. A pair is searched from the
//! sphere of the finer (or equal) level: sphere `i` of level `l` looks, for each level
//! `L >= l`, at the cells of `L` overlapping the box of half-width `r_i + R_L + skin` around
//! its centre (`R_L`: largest radius of level `L`). Because `r_i <= R_L`, that box is at most
//! one cell of `L` wide on each side, so at most 3×3×3 cells are visited per level. Pairs of
//! one level are found from both spheres; only the one earlier in cell order keeps it.
//!
//! Cells are not looked up in a hash table (as Ogarko & Luding do) but in the sorted sphere
//! array itself: the cells of one x-row of the box are consecutive keys, hence one contiguous
//! run of the array. Spheres are searched in array order, so successive searches hit nearby
//! runs; a cursor per (level, row of the box) remembers where the last search found its run
//! and gallops from there. That keeps the memory traffic sequential, where hashing a sparse
//! grid of 10^5 fine cells costs a cache miss per visited cell.

use super::levels::{self, LevelInfo};
use super::radix;
use rayon::prelude::*;

/// Bits per axis of a packed cell key; coordinates are clamped to `0..=COORD_MAX`.
const COORD_BITS: u32 = 20;
const COORD_MAX: u64 = (1 << COORD_BITS) - 1;
/// Spheres per unit of parallel work. Fixed, so the work split (and hence every intermediate
/// buffer) does not depend on the number of threads.
const CHUNK: usize = 1024;

/// Position and radius of a sphere, copied in cell order so the inner loop reads memory
/// sequentially.
#[derive(Clone, Copy, Default)]
struct Body {
    x: [f64; 3],
    r: f64,
}

/// What the pair search reads; rebuilt in place at every rebuild.
#[derive(Default)]
struct Index {
    skin: f64,
    origin: [f64; 3],
    levels: Vec<LevelInfo>,
    inv_cell: Vec<f64>,
    /// `(packed cell key, sphere)`, sorted.
    entries: Vec<(u64, u32)>,
    bodies: Vec<Body>,
    groups: Vec<u32>,
}

/// Reusable state of the multilevel grid.
#[derive(Default)]
pub(super) struct MultilevelGrid {
    index: Index,
    raw_level: Vec<u8>,
    chunks: Vec<Vec<(u32, u32)>>,
    row_end: Vec<usize>,
    scratch: Vec<(u64, u32)>,
    hist: Vec<usize>,
}

/// Cell coordinate along one axis. Monotone in `x` (subtraction, multiplication by a positive
/// constant, floor and clamp all are), which is all the search needs: a centre inside a search
/// interval always lands in a cell inside the interval's cell range, clamped or not. NaN maps
/// to 0 instead of panicking; the solver reports NaN itself.
#[inline]
fn coord(x: f64, origin: f64, inv_cell: f64) -> u64 {
    let f = ((x - origin) * inv_cell).floor();
    if f >= COORD_MAX as f64 {
        COORD_MAX
    } else if f > 0.0 {
        f as u64
    } else {
        0
    }
}

#[inline]
fn pack(level: usize, c: [u64; 3]) -> u64 {
    ((level as u64) << (3 * COORD_BITS)) | (c[2] << (2 * COORD_BITS)) | (c[1] << COORD_BITS) | c[0]
}

#[inline]
fn level_of(key: u64) -> usize {
    (key >> (3 * COORD_BITS)) as usize
}

impl MultilevelGrid {
    pub(super) fn levels(&self) -> &[LevelInfo] {
        &self.index.levels
    }

    /// Rebuilds the grid for the given spheres and writes every pair with surface gap < `skin`
    /// (and different groups) into `pairs`, as `(i, j)` with `i < j`, sorted.
    pub(super) fn build(
        &mut self,
        centers: &[[f64; 3]],
        radii: &[f64],
        group: &[u32],
        skin: f64,
        ratio: f64,
        pairs: &mut Vec<(u32, u32)>,
    ) {
        let n = centers.len();
        pairs.clear();
        let ix = &mut self.index;
        ix.skin = skin;
        if n == 0 {
            ix.levels.clear();
            ix.entries.clear();
            return;
        }
        ix.origin = centers
            .par_iter()
            .with_min_len(4096)
            .fold(
                || [f64::INFINITY; 3],
                |m, c| [m[0].min(c[0]), m[1].min(c[1]), m[2].min(c[2])],
            )
            .reduce(
                || [f64::INFINITY; 3],
                |a, b| [a[0].min(b[0]), a[1].min(b[1]), a[2].min(b[2])],
            );
        for o in &mut ix.origin {
            if !o.is_finite() {
                *o = 0.0;
            }
        }
        let compact = levels::bin(radii, skin, ratio, &mut self.raw_level, &mut ix.levels);
        ix.inv_cell.clear();
        ix.inv_cell.extend(ix.levels.iter().map(|l| 1.0 / l.cell_m));

        // Key every sphere by (level, cell) and sort: spheres of one cell become contiguous.
        let (origin, inv_cell, raw) = (ix.origin, &ix.inv_cell, &self.raw_level);
        ix.entries.resize(n, (0, 0));
        ix.entries
            .par_iter_mut()
            .with_min_len(4096)
            .enumerate()
            .for_each(|(i, e)| {
                let l = compact[raw[i] as usize] as usize;
                let c = centers[i];
                let inv = inv_cell[l];
                let cc = [0, 1, 2].map(|a| coord(c[a], origin[a], inv));
                *e = (pack(l, cc), i as u32);
            });
        radix::sort(&mut ix.entries, &mut self.scratch, &mut self.hist);

        ix.bodies.resize(n, Body::default());
        ix.groups.resize(n, 0);
        ix.bodies
            .par_iter_mut()
            .with_min_len(4096)
            .zip(ix.groups.par_iter_mut())
            .zip(ix.entries.par_iter())
            .for_each(|((b, g), &(_, i))| {
                *b = Body {
                    x: centers[i as usize],
                    r: radii[i as usize],
                };
                *g = group[i as usize];
            });

        let nchunks = n.div_ceil(CHUNK);
        if self.chunks.len() < nchunks {
            self.chunks.resize_with(nchunks, Vec::new);
        }
        let index = &self.index;
        self.chunks[..nchunks]
            .par_iter_mut()
            .enumerate()
            .for_each(|(c, out)| {
                out.clear();
                let mut cursors = [[0usize; 9]; levels::MAX_LEVELS];
                for k in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    index.search(k, &mut cursors, out);
                }
            });
        sort_pairs(&self.chunks[..nchunks], n, &mut self.row_end, pairs);
    }
}

impl Index {
    /// Appends the pairs of cell-ordered sphere `k` with spheres of its own level later in
    /// cell order and with all spheres of coarser levels. `cursors[level][row]` are hints only
    /// (any value gives the same result).
    fn search(
        &self,
        k: usize,
        cursors: &mut [[usize; 9]; levels::MAX_LEVELS],
        out: &mut Vec<(u32, u32)>,
    ) {
        let (key_k, i) = self.entries[k];
        let own = level_of(key_k);
        let b = self.bodies[k];
        let g = self.groups[k];
        for (lev, level_cursors) in cursors
            .iter_mut()
            .enumerate()
            .take(self.levels.len())
            .skip(own)
        {
            let h = b.r + self.levels[lev].max_radius_m + self.skin;
            let inv = self.inv_cell[lev];
            let mut lo = [0u64; 3];
            let mut hi = [0u64; 3];
            for a in 0..3 {
                // Margin far above rounding of the box ends, far below any physical length.
                let hq = h + 1e-9 * (h + b.x[a].abs());
                lo[a] = coord(b.x[a] - hq, self.origin[a], inv);
                hi[a] = coord(b.x[a] + hq, self.origin[a], inv);
            }
            for cz in lo[2]..=hi[2] {
                for cy in lo[1]..=hi[1] {
                    let first = pack(lev, [lo[0], cy, cz]);
                    let last = pack(lev, [hi[0], cy, cz]);
                    if lev == own && last < key_k {
                        continue;
                    }
                    // At most 3 rows per axis (see `levels::bin`); more only in degenerate
                    // cases, which then share a cursor.
                    let slot = (((cz - lo[2]) * 3 + (cy - lo[1])) as usize).min(8);
                    let cur = &mut level_cursors[slot];
                    *cur = seek(&self.entries, *cur, first);
                    let mut m = *cur;
                    if lev == own {
                        m = m.max(k + 1);
                    }
                    let end = self.run_end(m, last);
                    self.test_range(b, g, i, m..end, out);
                }
            }
        }
    }

    /// First index at or after `m` whose key exceeds `last`.
    #[inline]
    fn run_end(&self, mut m: usize, last: u64) -> usize {
        while m < self.entries.len() && self.entries[m].0 <= last {
            m += 1;
        }
        m
    }

    /// Exact test of sphere `i` against the cell-ordered spheres `range`: gap < skin, evaluated
    /// as `|x_i - x_j|² < (r_i + r_j + skin)²`, and different groups.
    #[inline]
    fn test_range(
        &self,
        b: Body,
        g: u32,
        i: u32,
        range: std::ops::Range<usize>,
        out: &mut Vec<(u32, u32)>,
    ) {
        for m in range {
            let q = self.bodies[m];
            let d = [q.x[0] - b.x[0], q.x[1] - b.x[1], q.x[2] - b.x[2]];
            let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
            let lim = b.r + q.r + self.skin;
            if d2 < lim * lim && self.groups[m] != g {
                let j = self.entries[m].1;
                out.push((i.min(j), i.max(j)));
            }
        }
    }
}

/// First index `p` with `entries[p].0 >= key`, found by galloping from the hint `from` in
/// whichever direction it lies (O(log distance)).
#[inline]
fn seek(entries: &[(u64, u32)], from: usize, key: u64) -> usize {
    let n = entries.len();
    let from = from.min(n);
    if from < n && entries[from].0 < key {
        // Answer is in (from, n]: double the step until past it, then bisect.
        let mut lo = from; // entries[lo] < key
        let mut step = 1;
        let hi = loop {
            let probe = lo + step;
            if probe >= n {
                break n;
            }
            if entries[probe].0 >= key {
                break probe;
            }
            lo = probe;
            step *= 2;
        };
        lo + 1 + entries[lo + 1..hi].partition_point(|e| e.0 < key)
    } else {
        // Answer is in [0, from]: entries[hi] >= key (or hi == n).
        let mut hi = from;
        let mut step = 1;
        let lo = loop {
            if hi < step {
                break 0;
            }
            let probe = hi - step;
            if entries[probe].0 < key {
                break probe + 1;
            }
            hi = probe;
            step *= 2;
        };
        lo + entries[lo..hi].partition_point(|e| e.0 < key)
    }
}

/// Concatenates the per-chunk pairs into `pairs`, sorted lexicographically: a counting sort on
/// the first index (O(pairs), no comparison sort of the whole list), then a sort of each
/// (short) row. Pairs are unique, so the result is independent of the work split.
fn sort_pairs(
    chunks: &[Vec<(u32, u32)>],
    n: usize,
    row_end: &mut Vec<usize>,
    pairs: &mut Vec<(u32, u32)>,
) {
    row_end.clear();
    row_end.resize(n + 1, 0);
    for &(a, _) in chunks.iter().flatten() {
        row_end[a as usize + 1] += 1;
    }
    for a in 0..n {
        row_end[a + 1] += row_end[a];
    }
    // row_end[a] is now the start of row a; it is advanced to the row's end while scattering.
    pairs.clear();
    pairs.resize(row_end[n], (0, 0));
    for &p in chunks.iter().flatten() {
        let slot = &mut row_end[p.0 as usize];
        pairs[*slot] = p;
        *slot += 1;
    }
    pairs
        .par_chunk_by_mut(|x, y| x.0 == y.0)
        .for_each(|row| row.sort_unstable());
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seek_matches_partition_point_from_any_hint() {
        let keys = [1u64, 1, 3, 3, 3, 4, 9, 9, 12, 20, 20, 21];
        let entries: Vec<(u64, u32)> = keys
            .iter()
            .enumerate()
            .map(|(i, &k)| (k, i as u32))
            .collect();
        for key in 0..23 {
            let want = entries.partition_point(|e| e.0 < key);
            for from in 0..=entries.len() + 2 {
                assert_eq!(seek(&entries, from, key), want, "key {key} from {from}");
            }
        }
        assert_eq!(seek(&[], 0, 5), 0);
    }

    #[test]
    fn coord_is_clamped_and_monotone() {
        assert_eq!(coord(-1.0, 0.0, 1.0), 0);
        assert_eq!(coord(f64::NAN, 0.0, 1.0), 0);
        assert_eq!(coord(1e300, 0.0, 1.0), COORD_MAX);
        assert_eq!(coord(2.5, 0.0, 1.0), 2);
        let xs = [-3.0, -0.1, 0.0, 0.3, 0.99, 1.0, 7.5, 1e7, f64::INFINITY];
        for w in xs.windows(2) {
            assert!(coord(w[0], -0.5, 3.0) <= coord(w[1], -0.5, 3.0));
        }
    }
}
