//! Rebuild time of the multilevel broad phase against a single uniform grid sized to the
//! largest sphere, for (a) a continuous 1.5–20 mm radius spread and (b) 20 mm ballast with
//! 0.75 mm fines in its voids.
//!
//! `cargo bench -p ballast-contact --bench broad_phase` (plain `std::time`, no harness).

use ballast_contact::broad_phase::BroadPhase;
use ballast_core::Rng;
use rayon::prelude::*;
use std::time::Instant;

const SKIN: f64 = 0.2e-3;

struct Set {
    name: &'static str,
    c: Vec<[f64; 3]>,
    r: Vec<f64>,
    g: Vec<u32>,
    solid_fraction: f64,
}

/// Face-centred cubic sites of lattice constant `a` in the slab `[0, l)² × {z0, z0 + a/2}`.
fn fcc_slab(a: f64, l: f64, z0: f64, out: &mut Vec<[f64; 3]>) {
    let m = (l / a).floor() as usize;
    for (dz, offs) in [
        (0.0, [(0.0, 0.0), (0.5, 0.5)]),
        (0.5, [(0.5, 0.0), (0.0, 0.5)]),
    ] {
        for i in 0..m {
            for j in 0..m {
                for (ox, oy) in offs {
                    out.push([(i as f64 + ox) * a, (j as f64 + oy) * a, z0 + dz * a]);
                }
            }
        }
    }
}

/// (a) 100 000 radii uniform in 1.5–20 mm, sorted by size into FCC slabs 0.4 m wide whose
/// nearest neighbour distance is the slab's largest diameter plus half the skin, slightly
/// jittered.
fn graded(n: usize) -> Set {
    let mut rng = Rng::new(1);
    let mut radii: Vec<f64> = (0..n).map(|_| rng.range(1.5e-3, 20e-3)).collect();
    radii.sort_by(|a, b| b.total_cmp(a));
    let vol: f64 = radii
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum();
    // A narrow slab keeps the radius spread inside one slab below the lattice gap, so
    // neighbours are within the skin as in a dense packing (the column is tall instead).
    let l = 0.4;
    let gap = 0.5 * SKIN;
    let (mut c, mut r) = (Vec::with_capacity(n), Vec::with_capacity(n));
    let mut z0 = radii[0];
    let mut sites = Vec::new();
    while r.len() < n {
        let rmax = radii[r.len()];
        let a = std::f64::consts::SQRT_2 * (2.0 * rmax + gap);
        sites.clear();
        fcc_slab(a, l, z0, &mut sites);
        for s in &sites {
            if r.len() == n {
                break;
            }
            let j = 0.25 * gap;
            c.push([
                s[0] + rng.range(-j, j),
                s[1] + rng.range(-j, j),
                s[2] + rng.range(-j, j),
            ]);
            r.push(radii[r.len()]);
        }
        let next = radii.get(r.len()).copied().unwrap_or(0.0);
        z0 += 0.5 * a + rmax + next + gap;
    }
    let height = z0;
    let g = (0..n as u32).collect();
    Set {
        name: "(a) 100k, r uniform 1.5-20 mm",
        c,
        r,
        g,
        solid_fraction: vol / (l * l * height),
    }
}

/// (b) 5 000 spheres of 20 mm on an FCC lattice plus 145 000 fines of 0.75 mm placed at random
/// in the voids (clear of the big spheres by half the skin).
fn bimodal() -> Set {
    let (big_r, fine_r, n_big, n_fine) = (20e-3, 0.75e-3, 5000, 145_000);
    let gap = 0.5 * SKIN;
    let a = std::f64::consts::SQRT_2 * (2.0 * big_r + gap);
    let (nx, nz) = (10usize, 13usize);
    let mut c = Vec::new();
    for k in 0..nz {
        fcc_slab(a, nx as f64 * a, k as f64 * a, &mut c);
    }
    c.truncate(n_big);
    let mut r = vec![big_r; n_big];
    let lo = [-big_r; 3];
    let top = c.iter().map(|p| p[2]).fold(0.0, f64::max) + big_r;
    let hi = [nx as f64 * a, nx as f64 * a, top];
    // Coarse lookup of big spheres for the rejection test.
    let h = 2.0 * big_r + gap;
    let dims = [0, 1, 2].map(|d| ((hi[d] - lo[d]) / h).ceil() as usize + 1);
    let cell = |p: &[f64; 3]| [0, 1, 2].map(|d| ((p[d] - lo[d]) / h) as usize);
    let mut bins = vec![Vec::new(); dims[0] * dims[1] * dims[2]];
    for (k, p) in c.iter().enumerate() {
        let q = cell(p);
        bins[q[0] + dims[0] * (q[1] + dims[1] * q[2])].push(k);
    }
    let mut rng = Rng::new(2);
    while c.len() < n_big + n_fine {
        let p = [0, 1, 2].map(|d| rng.range(lo[d] + fine_r, hi[d] - fine_r));
        let q = cell(&p);
        let clear = (0..27).all(|s| {
            let o = [s % 3, (s / 3) % 3, s / 9];
            let b = [0, 1, 2].map(|d| (q[d] + o[d]).wrapping_sub(1));
            if (0..3).any(|d| b[d] >= dims[d]) {
                return true;
            }
            bins[b[0] + dims[0] * (b[1] + dims[1] * b[2])]
                .iter()
                .all(|&k| {
                    let d2: f64 = (0..3).map(|d| (p[d] - c[k][d]).powi(2)).sum();
                    d2 >= (big_r + fine_r + gap).powi(2)
                })
        });
        if clear {
            c.push(p);
            r.push(fine_r);
        }
    }
    let vol: f64 = r
        .iter()
        .map(|r| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3))
        .sum();
    let box_vol = (0..3).map(|d| hi[d] - lo[d]).product::<f64>();
    let g = (0..c.len() as u32).collect();
    Set {
        name: "(b) 5k x 20 mm + 145k x 0.75 mm",
        c,
        r,
        g,
        solid_fraction: vol / box_vol,
    }
}

/// The baseline: one dense uniform grid with cells of the largest diameter plus skin, each
/// sphere tested against the later spheres of its 27 neighbouring cells. Same output (sorted,
/// exact), same rayon parallelism, no hashing.
#[derive(Default)]
struct UniformGrid {
    cell_of: Vec<usize>,
    start: Vec<usize>,
    order: Vec<u32>,
    rows: Vec<Vec<(u32, u32)>>,
    pairs: Vec<(u32, u32)>,
}

impl UniformGrid {
    fn build(&mut self, c: &[[f64; 3]], r: &[f64], g: &[u32], skin: f64) {
        let n = c.len();
        let rmax = r.iter().copied().fold(0.0, f64::max);
        let h = 2.0 * rmax + skin;
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in c {
            for d in 0..3 {
                lo[d] = lo[d].min(p[d]);
                hi[d] = hi[d].max(p[d]);
            }
        }
        let dims = [0, 1, 2].map(|d| ((hi[d] - lo[d]) / h) as usize + 1);
        let idx = |p: &[f64; 3]| [0, 1, 2].map(|d| ((p[d] - lo[d]) / h) as usize);
        let flat = |q: [usize; 3]| q[0] + dims[0] * (q[1] + dims[1] * q[2]);
        self.cell_of.clear();
        self.cell_of.extend(c.iter().map(|p| flat(idx(p))));
        self.start.clear();
        self.start.resize(dims[0] * dims[1] * dims[2] + 1, 0);
        for &k in &self.cell_of {
            self.start[k + 1] += 1;
        }
        for k in 1..self.start.len() {
            self.start[k] += self.start[k - 1];
        }
        self.order.resize(n, 0);
        let mut fill = self.start.clone();
        for (i, &k) in self.cell_of.iter().enumerate() {
            self.order[fill[k]] = i as u32;
            fill[k] += 1;
        }
        const CHUNK: usize = 1024;
        let nchunks = n.div_ceil(CHUNK);
        self.rows.resize_with(nchunks, Vec::new);
        let (start, order) = (&self.start, &self.order);
        self.rows.par_iter_mut().enumerate().for_each(|(ci, out)| {
            out.clear();
            for i in ci * CHUNK..((ci + 1) * CHUNK).min(n) {
                let q = idx(&c[i]);
                let row = out.len();
                for s in 0..27 {
                    let o = [s % 3, (s / 3) % 3, s / 9];
                    let b = [0, 1, 2].map(|d| (q[d] + o[d]).wrapping_sub(1));
                    if (0..3).any(|d| b[d] >= dims[d]) {
                        continue;
                    }
                    let k = flat(b);
                    for &j in &order[start[k]..start[k + 1]] {
                        let j = j as usize;
                        if j <= i || g[i] == g[j] {
                            continue;
                        }
                        let d2: f64 = (0..3).map(|d| (c[j][d] - c[i][d]).powi(2)).sum();
                        let lim = r[i] + r[j] + skin;
                        if d2 < lim * lim {
                            out.push((i as u32, j as u32));
                        }
                    }
                }
                out[row..].sort_unstable();
            }
        });
        self.pairs.clear();
        for row in &self.rows {
            self.pairs.extend_from_slice(row);
        }
    }
}

/// CPU time of the whole process so far (user + system, all threads), ms; Linux only, 0
/// elsewhere. Less sensitive than wall time to other load on a shared machine.
fn cpu_ms() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = after.split_whitespace().collect();
    // Fields 14 and 15 of stat (utime, stime; field 3 is the first after the name), in ticks of
    // 10 ms on Linux.
    let tick = |k: usize| f.get(k).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) * 10.0
}

/// Median and minimum of `reps` timed runs, ms.
fn time(reps: usize, mut f: impl FnMut()) -> (f64, f64) {
    f();
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    (t[t.len() / 2], t[0])
}

fn bench(set: &Set, threads: usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut uni = UniformGrid::default();
        let (u_med, u_min) = time(5, || uni.build(&set.c, &set.r, &set.g, SKIN));
        for ratio in [2.0, 3.0, 4.0] {
            let mut bp = BroadPhase::with_level_ratio(SKIN, ratio);
            let cpu0 = cpu_ms();
            let (m_med, m_min) = time(19, || {
                bp.update(&set.c, &set.r, &set.g, true);
            });
            let cpu = (cpu_ms() - cpu0) / 20.0;
            assert_eq!(bp.pairs(), uni.pairs.as_slice(), "multilevel and uniform grid differ");
            let (chk, _) = time(9, || {
                assert!(!bp.update(&set.c, &set.r, &set.g, false));
            });
            println!(
                "| {} | {threads} | {ratio} | {} | {} | {m_med:.1} ({m_min:.1}) | {cpu:.0} | {u_med:.1} ({u_min:.1}) | {:.1}x | {chk:.3} |",
                set.name,
                bp.levels().len(),
                bp.pairs().len(),
                u_med / m_med,
            );
        }
    });
}

fn main() {
    let sets = [graded(100_000), bimodal()];
    for s in &sets {
        let rmin = s.r.iter().copied().fold(f64::INFINITY, f64::min);
        let rmax = s.r.iter().copied().fold(0.0, f64::max);
        println!(
            "{}: {} spheres, r {:.2}-{:.2} mm, solid fraction {:.2}, skin {} mm",
            s.name,
            s.c.len(),
            rmin * 1e3,
            rmax * 1e3,
            s.solid_fraction,
            SKIN * 1e3
        );
    }
    println!();
    println!("| set | threads | level ratio | levels | pairs | multilevel rebuild ms, median (min) | multilevel CPU ms per rebuild | uniform grid ms, median (min) | speed-up | no-rebuild update ms |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for s in &sets {
        for threads in [1, 2] {
            bench(s, threads);
        }
    }
}
