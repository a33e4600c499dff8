//! Stable LSD radix sort of `(key, sphere)` entries by key.
//!
//! Entries come in sphere order, so stability makes the result equal to sorting by
//! `(key, sphere)`: deterministic, and independent of the thread count. Digit positions where
//! all keys agree (most of the 64 bits of a packed cell key) are skipped, so a build typically
//! costs five or six linear passes instead of a comparison sort.

const DIGIT_BITS: u32 = 8;
const BUCKETS: usize = 1 << DIGIT_BITS;
const DIGITS: usize = (64 / DIGIT_BITS) as usize;

/// Sorts `entries` by key, stably; `scratch` and `hist` are reused buffers.
pub(super) fn sort(
    entries: &mut Vec<(u64, u32)>,
    scratch: &mut Vec<(u64, u32)>,
    hist: &mut Vec<usize>,
) {
    let n = entries.len();
    hist.clear();
    hist.resize(DIGITS * BUCKETS, 0);
    for &(k, _) in entries.iter() {
        for d in 0..DIGITS {
            hist[d * BUCKETS + ((k >> (d as u32 * DIGIT_BITS)) as usize & (BUCKETS - 1))] += 1;
        }
    }
    scratch.clear();
    scratch.resize(n, (0, 0));
    for d in 0..DIGITS {
        let h = &mut hist[d * BUCKETS..(d + 1) * BUCKETS];
        if h.contains(&n) {
            continue; // every key has the same digit here
        }
        let mut sum = 0;
        for c in h.iter_mut() {
            let k = *c;
            *c = sum;
            sum += k;
        }
        let shift = d as u32 * DIGIT_BITS;
        for &e in entries.iter() {
            let b = (e.0 >> shift) as usize & (BUCKETS - 1);
            scratch[h[b]] = e;
            h[b] += 1;
        }
        std::mem::swap(entries, scratch);
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn equals_tuple_sort() {
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut e: Vec<(u64, u32)> = (0..5000u32)
            .map(|i| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                // Few distinct keys, spread over high and low digits, so ties are common.
                ((x % 37) << 3 | (x % 5) << 60 | (x % 3) << 22, i)
            })
            .collect();
        let mut want = e.clone();
        want.sort_unstable();
        super::sort(&mut e, &mut Vec::new(), &mut Vec::new());
        assert_eq!(e, want);
    }
}
