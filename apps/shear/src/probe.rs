//! What the machine gives at the moment a bench runs, measured beside the kernel: the memory
//! bandwidth of a streaming loop, the latency of reads at random in a working set the size of
//! a kernel step's (which lives or dies by the last-level cache that the machine's other jobs
//! share), and the rate of independent floating-point multiply-adds (which a job on the other
//! hardware thread of a core halves), with each thread count of the bench.
//!
//! Why: on a shared or virtual machine the same binary's kernel speed drifts with what other
//! jobs take of the cores and of the memory (up to 2× within an hour on the machine of
//! docs/BENCHMARKS.md). A figure printed with these two numbers says in which state the
//! machine was, so figures of different hours can be compared, and a slow figure can be told
//! from a slow kernel.

use std::hint::black_box;
use std::time::Instant;

use rayon::prelude::*;

/// Doubles in each streamed array: 64 MiB each, two arrays, larger than any last-level cache of
/// a laptop or a small server, so the loop measures the memory.
const STREAM_LEN: usize = 8 << 20;
/// Steps of each thread's chains (about 0.1 s at 3 GHz).
const CHAIN_STEPS: u64 = 10_000_000;
/// Independent chains of multiply-adds per thread: enough to keep a core's two multipliers
/// and two adders busy in two lanes each (each step of a chain waits about six cycles on the last).
const CHAINS: usize = 24;
/// Indices in each thread's random cycle: 16 MiB each, two threads' together the last-level
/// cache of the bench machine (32 MiB), as the 100 000-sphere bed's step state about fills it.
const CHASE_LEN: usize = 4 << 20;
/// Reads of each thread's chase.
const CHASE_STEPS: usize = 1 << 20;

/// The machine's state with one thread count.
#[derive(Debug, Clone, Copy)]
pub struct MachineProbe {
    pub threads: usize,
    /// `b[i] += a[i]·c` over two arrays: bytes read and written per second, best of three
    /// passes, GB/s (1e9 bytes).
    pub stream_gb_s: f64,
    /// Steps `x ← x·a + b` (a multiplication and an addition) of 24 independent chains on
    /// every thread at once: the slowest thread's rate, per ns.
    pub multiply_adds_per_ns: f64,
    /// One read at random in a 16 MiB cycle of indices, each read waiting on the last, on
    /// every thread at once (each its own cycle): the slowest thread's time per read, ns.
    pub random_read_ns: f64,
}

impl std::fmt::Display for MachineProbe {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} thread(s): memory stream {:.1} GB/s, random read in 16 MiB {:.1} ns, {:.2} multiply-adds per ns",
            self.threads, self.stream_gb_s, self.random_read_ns, self.multiply_adds_per_ns
        )
    }
}

/// Measure the machine with `threads` threads (a rayon pool of that size).
pub fn probe(threads: usize) -> Result<MachineProbe, String> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| e.to_string())?;
    pool.install(|| {
        let a = vec![1.0f64; STREAM_LEN];
        let mut b = vec![2.0f64; STREAM_LEN];
        let chunk = STREAM_LEN.div_ceil(threads);
        let mut best = f64::INFINITY;
        for _ in 0..3 {
            let t0 = Instant::now();
            b.par_chunks_mut(chunk)
                .zip(a.par_chunks(chunk))
                .for_each(|(b, a)| {
                    for (b, a) in b.iter_mut().zip(a) {
                        *b += a * 1.000_000_1;
                    }
                });
            black_box(&mut b);
            best = best.min(t0.elapsed().as_secs_f64());
        }
        let stream_gb_s = 3.0 * 8.0 * STREAM_LEN as f64 / best / 1e9;
        let slowest = (0..threads)
            .into_par_iter()
            .map(|_| {
                let (a, c) = (black_box(0.999_999_9), black_box(1e-7));
                let mut x = black_box([1.0f64; CHAINS]);
                let t0 = Instant::now();
                for _ in 0..CHAIN_STEPS {
                    for x in &mut x {
                        *x = *x * a + c;
                    }
                }
                black_box(x);
                t0.elapsed().as_secs_f64()
            })
            .reduce(|| 0.0, f64::max);
        let cycles: Vec<Vec<u32>> = (0..threads)
            .into_par_iter()
            .map(|t| random_cycle(CHASE_LEN, t as u64 + 1))
            .collect();
        let slowest_chase = cycles
            .par_iter()
            .map(|next| {
                let mut k = 0u32;
                let t0 = Instant::now();
                for _ in 0..CHASE_STEPS {
                    k = next[k as usize];
                }
                black_box(k);
                t0.elapsed().as_secs_f64()
            })
            .reduce(|| 0.0, f64::max);
        Ok(MachineProbe {
            threads,
            stream_gb_s,
            multiply_adds_per_ns: (CHAINS as u64 * CHAIN_STEPS) as f64 / (slowest * 1e9),
            random_read_ns: slowest_chase / CHASE_STEPS as f64 * 1e9,
        })
    })
}

/// One cycle through all `n` indices in random order (Sattolo's shuffle): `next[k]` is the
/// index after `k`.
fn random_cycle(n: usize, seed: u64) -> Vec<u32> {
    let mut order: Vec<u32> = (0..n as u32).collect();
    let mut rng = ballast_core::Rng::new(seed);
    for i in (1..n).rev() {
        order.swap(i, rng.below(i));
    }
    let mut next = vec![0u32; n];
    for w in 0..n {
        next[order[w] as usize] = order[(w + 1) % n];
    }
    next
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The chase visits every index once before it comes back.
    #[test]
    fn a_random_cycle_is_one_cycle() {
        let next = random_cycle(1000, 3);
        let (mut k, mut seen) = (0usize, vec![false; 1000]);
        for _ in 0..1000 {
            assert!(!seen[k], "index {k} twice");
            seen[k] = true;
            k = next[k] as usize;
        }
        assert_eq!(k, 0);
        assert!(seen.iter().all(|&s| s));
    }

    /// The probe measures something finite and positive, with no more than 100 multiply-adds a
    /// nanosecond on one thread (a loop the compiler folded away would take no time at all).
    #[test]
    fn the_probe_measures_a_real_loop() {
        let p = probe(1).expect("a pool of one thread");
        assert!(p.stream_gb_s.is_finite() && p.stream_gb_s > 0.0, "{p}");
        assert!(
            p.multiply_adds_per_ns < 100.0 && p.random_read_ns > 0.1,
            "{p}"
        );
        assert_eq!(p.threads, 1);
    }
}
