//! The sphere pairs of one chunk, for a world whose every pair uses the linear law without
//! dashpots (the bench beds, the direct shear scenes, the work LIGGGHTS is compared on): first
//! the touching test
//! of every candidate, its outcome kept without a branch; then the touching pairs two at a
//! time in the SSE2 lanes of `ballast_contact::lanes`.
//!
//! Why: the scalar code holds a three-component vector in a pair of registers, and a third of
//! its instructions for a contact were copies, shuffles and spills; in lanes each operation
//! serves two contacts. Each lane does the operations of the scalar path in its order, so the
//! results are the bits of `accumulate::sphere_pairs` (tests here and in `ballast-contact`,
//! and the bench's fingerprints).

use ballast_contact::lanes::{F2, V2};
use ballast_contact::laws::linear::force_without_dashpots_x2;
use ballast_contact::narrow::sphere_sphere_x2;
use ballast_core::Vec3;

use crate::accumulate::{ChunkStats, PairInputs, CHUNK};
use crate::contacts::{PairForce, LIVE, TOUCHING};
use crate::scatter::ScatterTargets;

/// The slots of one chunk of pairs, all as long as `pairs`.
pub(crate) struct ChunkSlots<'a> {
    pub pairs: &'a [(u32, u32)],
    pub out: &'a mut [PairForce],
    pub shear: &'a mut [Vec3],
    pub flags: &'a mut [u8],
}

// A chunk's slots are numbered in `u16`.
const _: () = assert!(CHUNK <= u16::MAX as usize + 1);

/// Two touching pairs, lane by lane: their spheres' radii and centres, their bodies'
/// velocities, spins and centres of mass, their kn, ks and friction; and for each pair its
/// bodies and its smaller radius.
struct Gathered {
    ri: F2,
    rj: F2,
    xi: V2,
    xj: V2,
    vi: V2,
    vj: V2,
    wi: V2,
    wj: V2,
    pi: V2,
    pj: V2,
    kn: F2,
    ks: F2,
    mu: F2,
    bodies: [(usize, usize); 2],
    radii: [f64; 2],
}

/// The pairs `a` (lane 0) and `b` (lane 1), each value put in its lanes as it is read. Why:
/// read whole, pair after pair, the first pair's some twenty values waited in memory for the
/// second's (the registers do not hold them all).
#[inline(always)]
fn gather(w: &PairInputs, a: (u32, u32), b: (u32, u32)) -> Gathered {
    let s = w.spheres;
    let (ia, ja, ib, jb) = (a.0 as usize, a.1 as usize, b.0 as usize, b.1 as usize);
    // SAFETY: the spheres are below the sphere count, the length of every sphere array
    // (checked by the caller: the pair list against the spheres, the arrays against each
    // other); the bodies below `w.kin.len()`, the number of bodies it reads (asserted).
    unsafe {
        let body = |k: usize| *s.body.get_unchecked(k) as usize;
        let material = |k: usize| *s.material.get_unchecked(k) as usize;
        let radius = |k: usize| *s.radius.get_unchecked(k);
        let pos = |k: usize| Vec3::from(*s.pos.get_unchecked(k));
        let bodies = [(body(ia), body(ja)), (body(ib), body(jb))];
        let nb = w.kin.len();
        assert!(
            bodies.iter().all(|&(i, j)| i < nb && j < nb),
            "sphere of a body beyond the {nb} bodies"
        );
        let pa = &w.params[material(ia) * w.n_materials + material(ja)];
        let pb = &w.params[material(ib) * w.n_materials + material(jb)];
        let [(bia, bja), (bib, bjb)] = bodies;
        let k = &w.kin;
        Gathered {
            ri: F2::new(radius(ia), radius(ib)),
            rj: F2::new(radius(ja), radius(jb)),
            xi: V2::new(pos(ia), pos(ib)),
            xj: V2::new(pos(ja), pos(jb)),
            vi: V2::new(k.vel(bia), k.vel(bib)),
            vj: V2::new(k.vel(bja), k.vel(bjb)),
            wi: V2::new(k.omega(bia), k.omega(bib)),
            wj: V2::new(k.omega(bja), k.omega(bjb)),
            pi: V2::new(k.pos(bia), k.pos(bib)),
            pj: V2::new(k.pos(bja), k.pos(bjb)),
            kn: F2::new(pa.kn_n_m, pb.kn_n_m),
            ks: F2::new(pa.ks_n_m, pb.ks_n_m),
            mu: F2::new(pa.friction, pb.friction),
            bodies,
            radii: [radius(ia).min(radius(ja)), radius(ib).min(radius(jb))],
        }
    }
}

/// Evaluate a chunk whose first pair is pair `base` of the list, over the time `dt`. The caller
/// has checked the pair list against the sphere arrays (`ContactSet::pairs_within`).
///
/// On a processor with AVX the same code runs compiled for it: its three-operand instructions
/// spare the register copies that SSE2's two-operand ones need. The operations, and so the
/// bits, are the same (no fused multiply-add is enabled).
pub(crate) fn linear_chunk_in_lanes(
    w: &PairInputs,
    slots: ChunkSlots,
    base: usize,
    dt: f64,
) -> ChunkStats {
    let job = Job {
        w,
        slots,
        base,
        dt,
        targets: ScatterTargets::NONE,
        keep_results: true,
    };
    // SAFETY: nothing is added to sums.
    unsafe { dispatch::<false>(job) }
}

/// [`linear_chunk_in_lanes`], each touching pair's result also added to its bodies' sums in
/// `targets` (`scatter.rs`: a sweep's); without `keep_results`, its result record written only
/// where a body of the pair gathers (a head's), the one reader within the step.
///
/// # Safety
/// The sums of the bodies this chunk adds to are this thread's alone meanwhile (a sweep's
/// plan).
pub(crate) unsafe fn linear_chunk_scattering(
    w: &PairInputs,
    slots: ChunkSlots,
    base: usize,
    dt: f64,
    targets: ScatterTargets,
    keep_results: bool,
) -> ChunkStats {
    assert_eq!(targets.len(), w.kin.len(), "pair sums of other bodies");
    let job = Job {
        w,
        slots,
        base,
        dt,
        targets,
        keep_results,
    };
    // SAFETY: the targets hold every body `w` reads; the rest as the caller guarantees.
    unsafe { dispatch::<true>(job) }
}

/// One chunk's work: the pairs of `slots`, the first of them pair `base` of the list, over
/// the time `dt`, adding to `targets` where the loop scatters.
struct Job<'a, 'b> {
    w: &'b PairInputs<'a>,
    slots: ChunkSlots<'b>,
    base: usize,
    dt: f64,
    targets: ScatterTargets,
    /// With `SCATTER`: write every touching pair's result record.
    keep_results: bool,
}

/// [`chunk`], compiled for AVX where the processor has it.
///
/// # Safety
/// With `SCATTER`, as [`linear_chunk_scattering`], and targets of every body of `w.kin`.
#[inline(always)]
unsafe fn dispatch<const SCATTER: bool>(job: Job) -> ChunkStats {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the processor has AVX, just checked; the targets as the caller guarantees.
        return unsafe { chunk_with_avx::<SCATTER>(job) };
    }
    // SAFETY: as the caller guarantees.
    unsafe { chunk::<SCATTER>(job) }
}

/// [`chunk`] compiled for AVX.
///
/// # Safety
/// The processor has AVX; with `SCATTER`, as [`dispatch`].
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn chunk_with_avx<const SCATTER: bool>(job: Job) -> ChunkStats {
    unsafe { chunk::<SCATTER>(job) }
}

/// [`linear_chunk_in_lanes`], for any processor; with `SCATTER`, adding to the job's targets.
///
/// # Safety
/// With `SCATTER`, as [`dispatch`].
#[inline(always)]
unsafe fn chunk<const SCATTER: bool>(job: Job) -> ChunkStats {
    let Job {
        w,
        slots,
        base,
        dt,
        targets,
        keep_results,
    } = job;
    let ChunkSlots {
        pairs,
        out,
        shear,
        flags,
    } = slots;
    let n = pairs.len();
    assert!(
        n <= CHUNK && out.len() == n && shear.len() == n && flags.len() == n,
        "chunk slots of different lengths"
    );
    let s = w.spheres;
    let (radius, pos) = (s.radius.as_slice(), s.pos.as_slice());
    let mut touching = [0u16; CHUNK];
    let mut n_touching = 0;
    for k in 0..n {
        let (i, j) = pairs[k];
        // SAFETY: i, j < the sphere count, the length of `radius` and `pos`: the pair list was
        // checked against it (`ContactSet::pairs_within`, asserted by the caller).
        let (ri, rj, xi, xj) = unsafe {
            (
                *radius.get_unchecked(i as usize),
                *radius.get_unchecked(j as usize),
                *pos.get_unchecked(i as usize),
                *pos.get_unchecked(j as usize),
            )
        };
        let rsum = ri + rj;
        let dist2 = (Vec3::from(xj) - Vec3::from(xi)).norm_squared();
        // `sphere_sphere`'s test, negated as written: NaN centres count as touching, as
        // there (the body pass then stops on them).
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        let touches = !(dist2 >= rsum * rsum);
        // SAFETY: `n_touching <= k < n <= CHUNK`, the length of `touching` (asserted above);
        // `CHUNK <= u16::MAX + 1`.
        unsafe { *touching.get_unchecked_mut(n_touching) = k as u16 };
        n_touching += usize::from(touches);
        // Not touching, but touched at its last evaluation: no result (its slots are not read
        // without a flag), and the next touch starts from rest.
        if !touches & (flags[k] != 0) {
            shear[k] = Vec3::zeros();
            flags[k] = 0;
        }
    }
    assert!(
        s.body.len() == radius.len() && s.material.len() == radius.len(),
        "sphere arrays of different lengths"
    );
    let mut st = ChunkStats::default();
    let mut t = 0;
    while t < n_touching {
        // An odd last pair goes in both lanes; the second copy is not stored.
        let ka = usize::from(touching[t]);
        let kb = usize::from(touching[(t + 1).min(n_touching - 1)]);
        let two = t + 1 < n_touching;
        let g = gather(w, pairs[ka], pairs[kb]);
        let (depth, normal, point) = sphere_sphere_x2(g.xi, g.ri, g.xj, g.rj);
        // The contact point from each body's centre of mass.
        let (arm_i, arm_j) = (point - g.pi, point - g.pj);
        let vi = g.vi + g.wi.cross(arm_i);
        let vj = g.vj + g.wj.cross(arm_j);
        let mut fs = V2::new(shear[ka], shear[kb]);
        let (force, slip) =
            force_without_dashpots_x2(g.kn, g.ks, g.mu, normal, depth, vj - vi, dt, &mut fs);
        // The torques of `force` about the two centres (on `i` it is the negative of the
        // first), for the sums where the loop scatters.
        let torques = SCATTER.then(|| (arm_i.cross(force).lanes(), arm_j.cross(force).lanes()));
        let (fs, force, point) = (fs.lanes(), force.lanes(), point.lanes());
        let (depth, slip) = (depth.lanes(), slip.lanes());
        let (radii, bodies) = (g.radii, g.bodies);
        for (l, k) in [ka, kb].into_iter().enumerate().take(1 + usize::from(two)) {
            st.note(false, depth[l], radii[l], base + k);
            shear[k] = fs[l];
            let result = PairForce {
                force: force[l],
                point: point[l],
                friction: slip[l],
                depth: depth[l],
            };
            if SCATTER {
                // SAFETY: the bodies are below `w.kin.len()` (`gather`), the targets' length.
                if keep_results || unsafe { !targets.both_add(bodies[l]) } {
                    stream(&mut out[k], result);
                }
            } else {
                out[k] = result;
            }
            flags[k] = LIVE | TOUCHING;
            if let Some((ti, tj)) = torques {
                // SAFETY: the bodies are below `w.kin.len()` (`gather`), the targets' length;
                // the rest as the caller guarantees.
                unsafe { targets.add_pair(bodies[l], force[l], (ti[l], tj[l]), slip[l]) };
            }
        }
        t += 2;
    }
    if SCATTER {
        fence_streams();
    }
    st.touching = n_touching as u32;
    st
}

/// Store `r` into `slot` past the caches (one whole line: `PairForce` is 64 bytes, aligned
/// to 64), where the processor has SSE2. Why: in a sweep the bodies get a pair's result from
/// their sums, and only the heads (and readers after the step) read the slot, so an ordinary
/// store's read of the line it overwrites was one more stream of the step. Visible to other
/// threads after [`fence_streams`].
#[inline(always)]
fn stream(slot: &mut PairForce, r: PairForce) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_set_pd, _mm_stream_pd};
        let p = (slot as *mut PairForce).cast::<f64>();
        // SAFETY: `slot` is a valid, 64-byte aligned PairForce of eight f64 (four aligned
        // 16-byte halves); SSE2 is part of the x86-64 baseline.
        unsafe {
            _mm_stream_pd(p, _mm_set_pd(r.force.y, r.force.x));
            _mm_stream_pd(p.add(2), _mm_set_pd(r.point.x, r.force.z));
            _mm_stream_pd(p.add(4), _mm_set_pd(r.point.z, r.point.y));
            _mm_stream_pd(p.add(6), _mm_set_pd(r.depth, r.friction));
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        *slot = r;
    }
}

/// Order the streamed stores before any later store (and so before the pool's handing over of
/// the work to another thread).
#[inline(always)]
fn fence_streams() {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: SSE is part of the x86-64 baseline.
    unsafe {
        std::arch::x86_64::_mm_sfence();
    }
}

#[cfg(test)]
mod tests {

    use ballast_contact::laws::linear::LinearLaw;
    use ballast_contact::narrow::sphere_sphere;
    use ballast_contact::{ContactHistory, ContactKinematics, ContactLaw};
    use ballast_core::{Quat, Rng, Vec3};

    use super::*;
    use crate::test_scenes::{jitter, sphere_pair, undamped};
    use crate::{BodyDef, World, WorldBuilder};

    /// Spheres of two materials and a few clumps, packed closer than their diameters so that
    /// about a third of the candidate pairs touch, moving and spinning at random.
    fn world() -> World {
        let mut rng = Rng::new(11);
        let mut b = WorldBuilder::default();
        let rock = b.material(undamped("rock", 2e7, 1e7, 0.5));
        let soft = b.material(undamped("soft", 3e6, 0.0, 0.3));
        let template = sphere_pair(3e-3, 4e-3);
        for k in 0..1500 {
            let c = Vec3::new((k % 12) as f64, ((k / 12) % 12) as f64, (k / 144) as f64) * 9e-3
                + jitter(&mut rng, 1e-3);
            let mut def = if k % 10 == 3 {
                let q = Quat::from_euler_angles(rng.range(0.0, 3.0), rng.range(0.0, 3.0), 0.0);
                BodyDef::clump(template.clone(), rock, c, q)
            } else {
                BodyDef::sphere(
                    rng.range(4e-3, 5.5e-3),
                    if k % 3 == 0 { soft } else { rock },
                    c,
                )
            };
            def.velocity_m_s = Vec3::new(
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
                rng.range(-1.0, 1.0),
            );
            def.angular_velocity_rad_s = Vec3::new(
                rng.range(-50.0, 50.0),
                rng.range(-50.0, 50.0),
                rng.range(-50.0, 50.0),
            );
            b.bodies.push(def);
        }
        b.gravity_m_s2 = Vec3::zeros();
        b.max_overlap_fraction = 1.0;
        b.build().expect("the test world builds")
    }

    /// The scalar pair loop's result for one candidate: shear force, result and flags after.
    fn scalar(
        w: &World,
        (i, j): (u32, u32),
        shear: Vec3,
        flags: u8,
        dt: f64,
    ) -> (Vec3, Option<PairForce>, u8) {
        let (s, b) = (&w.spheres, &w.bodies);
        let (i, j) = (i as usize, j as usize);
        let Some(ov) = sphere_sphere(
            Vec3::from(s.pos[i]),
            s.radius[i],
            Vec3::from(s.pos[j]),
            s.radius[j],
        ) else {
            return if flags != 0 {
                (Vec3::zeros(), None, 0)
            } else {
                (shear, None, flags)
            };
        };
        let (bi, bj) = (s.body[i] as usize, s.body[j] as usize);
        let vi = b.vel[bi] + b.omega[bi].cross(&(ov.point_m - b.pos[bi]));
        let vj = b.vel[bj] + b.omega[bj].cross(&(ov.point_m - b.pos[bj]));
        let kin = ContactKinematics {
            normal: ov.normal,
            depth_m: ov.depth_m,
            relative_velocity_m_s: vj - vi,
            relative_angular_velocity_rad_s: Vec3::zeros(),
            effective_mass_kg: 1.0,
            rolling_radius_m: 1.0,
            dt_s: dt,
        };
        let p = w.pair_parameters(s.material[i] as usize, s.material[j] as usize);
        let mut h = ContactHistory {
            shear_force_n: shear,
            rolling_moment_n_m: Vec3::zeros(),
        };
        let f = LinearLaw.force(&p, &kin, &mut h);
        let out = PairForce {
            force: f.force_on_j_n,
            point: ov.point_m,
            friction: f.friction_dissipated_j,
            depth: ov.depth_m,
        };
        (h.shear_force_n, Some(out), LIVE | TOUCHING)
    }

    fn same(a: Vec3, b: Vec3) -> bool {
        a.iter()
            .zip(b.iter())
            .all(|(x, y)| x.to_bits() == y.to_bits())
    }

    /// Every chunk in lanes (and compiled for AVX, where the processor has it) gives the bits
    /// of the scalar pair loop, for touching and parted pairs, fresh and loaded histories,
    /// sticking and slipping, single spheres and clumps, odd and even touching counts.
    #[test]
    fn lanes_give_the_bits_of_the_scalar_pair_loop() {
        let w = world();
        let inputs = PairInputs::of(&w);
        assert!(w.pair_params.iter().all(|p| p.damping_ratio == 0.0));
        let pairs = w.contacts.pairs.clone();
        assert!(pairs.len() > 3 * CHUNK, "{} candidate pairs", pairs.len());
        let mut rng = Rng::new(5);
        let shear0: Vec<Vec3> = pairs
            .iter()
            .map(|_| match rng.next_u64() % 3 {
                0 => Vec3::zeros(),
                1 => Vec3::new(
                    rng.range(-5.0, 5.0),
                    rng.range(-5.0, 5.0),
                    rng.range(-5.0, 5.0),
                ),
                _ => Vec3::new(rng.range(-500.0, 500.0), 0.0, rng.range(-500.0, 500.0)),
            })
            .collect();
        let flags0: Vec<u8> = pairs
            .iter()
            .map(|_| {
                if rng.next_u64().is_multiple_of(2) {
                    0
                } else {
                    LIVE | TOUCHING
                }
            })
            .collect();
        let dt = 1e-6;
        let expected: Vec<_> = pairs
            .iter()
            .zip(&shear0)
            .zip(&flags0)
            .map(|((&p, &sh), &fl)| scalar(&w, p, sh, fl, dt))
            .collect();
        let (mut touching, mut slipping) = (0, 0);
        for &(_, out, _) in &expected {
            if let Some(o) = out {
                touching += 1;
                slipping += usize::from(o.friction > 0.0);
            }
        }
        assert!(
            touching > pairs.len() / 5 && slipping > 10,
            "{touching} touching, {slipping} slipping"
        );
        // 0: compiled for the baseline (SSE2); 1: compiled for AVX (the path taken where the
        // processor has it).
        let run = |path: u8| {
            let (mut shear, mut flags) = (shear0.clone(), flags0.clone());
            let mut out = vec![PairForce::default(); pairs.len()];
            for (c, ((p, o), (sh, fl))) in pairs
                .chunks(CHUNK)
                .zip(out.chunks_mut(CHUNK))
                .zip(shear.chunks_mut(CHUNK).zip(flags.chunks_mut(CHUNK)))
                .enumerate()
            {
                let slots = ChunkSlots {
                    pairs: p,
                    out: o,
                    shear: sh,
                    flags: fl,
                };
                let job = Job {
                    w: &inputs,
                    slots,
                    base: c * CHUNK,
                    dt,
                    targets: ScatterTargets::NONE,
                    keep_results: true,
                };
                match path {
                    // SAFETY: nothing is added to sums.
                    0 => unsafe { chunk::<false>(job) },
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: called only where the processor has AVX.
                    _ => unsafe { chunk_with_avx::<false>(job) },
                    #[cfg(not(target_arch = "x86_64"))]
                    _ => unreachable!("AVX is x86-64's"),
                };
            }
            (shear, out, flags)
        };
        let mut paths = vec![0];
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            paths.push(1);
        }
        for path in paths {
            let (shear, out, flags) = run(path);
            for (k, (sh, o, fl)) in expected.iter().enumerate() {
                assert!(
                    same(shear[k], *sh),
                    "pair {k} (path {path}): shear {} against {}",
                    shear[k],
                    sh
                );
                assert_eq!(flags[k], *fl, "pair {k}: flags");
                if let Some(o) = o {
                    let got = out[k];
                    assert!(
                        same(got.force, o.force) && same(got.point, o.point),
                        "pair {k}: result"
                    );
                    assert_eq!(
                        got.friction.to_bits(),
                        o.friction.to_bits(),
                        "pair {k}: slip energy"
                    );
                    assert_eq!(got.depth.to_bits(), o.depth.to_bits(), "pair {k}: depth");
                }
            }
        }
    }
}
