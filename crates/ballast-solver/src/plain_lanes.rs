//! A chunk of free spheres without local damping moved two at a time: the six components of
//! two bodies' position, velocity or spin in three two-lane registers.
//!
//! Why: moved one at a time, each vector operation of a body was three scalar instructions
//! (some 40 of the 80 a body took in a sweep); in lanes each serves two components. Each lane
//! does, on its component, the scalar operations of `integrate::advance` for a free sphere
//! without local damping, so the bits are the same (tests below, and the sweep's test against
//! the general body update).

use ballast_contact::lanes::F2;
use ballast_core::Vec3;

/// The components of two vectors, in the order they lie in memory.
#[inline(always)]
fn flat(a: &[Vec3]) -> [F2; 3] {
    [
        F2::new(a[0].x, a[0].y),
        F2::new(a[0].z, a[1].x),
        F2::new(a[1].y, a[1].z),
    ]
}

/// Write `f` back as two vectors.
#[inline(always)]
fn unflat(f: [F2; 3], a: &mut [Vec3]) {
    let [p, q, r] = f.map(F2::lanes);
    a[0] = Vec3::new(p[0], p[1], q[0]);
    a[1] = Vec3::new(q[1], r[0], r[1]);
}

/// Lanes that hold `[a, a], [a, b], [b, b]`: per component, the scalar of its body.
#[inline(always)]
fn per_component(ab: F2) -> [F2; 3] {
    let [a, b] = ab.lanes();
    [F2::splat(a), ab, F2::splat(b)]
}

/// Move free spheres `x`, `v`, `w` (masses `mass`, moments of inertia `inertia`, loads
/// `force` and `torque`, all as long) over `dt`, as `integrate::advance` moves each:
/// `v += f·(dt/m)`, `x += v·dt`, `w += t·(dt/I)`. Returns the sum of every moved state (finite
/// exactly when every state is; in no particular order).
#[inline(always)]
pub(crate) fn move_free_spheres(
    dt: f64,
    (mass, inertia): (&[f64], &[Vec3]),
    (x, v, w): (&mut [Vec3], &mut [Vec3], &mut [Vec3]),
    (force, torque): (&[Vec3], &[Vec3]),
) -> Vec3 {
    let n = x.len();
    assert!(
        [
            mass.len(),
            inertia.len(),
            v.len(),
            w.len(),
            force.len(),
            torque.len()
        ]
        .iter()
        .all(|&m| m == n),
        "free sphere arrays of different lengths"
    );
    let dtv = F2::splat(dt);
    let mut probe = [F2::splat(0.0); 3];
    let pairs = n / 2;
    for p in 0..pairs {
        let r = 2 * p..2 * p + 2;
        // `dt / m` and `dt / I` two bodies at a time: the quotients of single divisions, in
        // half the divider's time (which held a fifth of a chunk's samples when divided one by
        // one).
        let over_m = per_component(dtv / F2::new(mass[r.start], mass[r.start + 1]));
        let over_i = per_component(dtv / F2::new(inertia[r.start].x, inertia[r.start + 1].x));
        let (f, t) = (flat(&force[r.clone()]), flat(&torque[r.clone()]));
        let (mut xs, mut vs, mut ws) = (
            flat(&x[r.clone()]),
            flat(&v[r.clone()]),
            flat(&w[r.clone()]),
        );
        for c in 0..3 {
            vs[c] = vs[c] + f[c] * over_m[c];
            xs[c] = xs[c] + vs[c] * dtv;
            ws[c] = ws[c] + t[c] * over_i[c];
            probe[c] = probe[c] + (xs[c] + vs[c] + ws[c]);
        }
        unflat(xs, &mut x[r.clone()]);
        unflat(vs, &mut v[r.clone()]);
        unflat(ws, &mut w[r]);
    }
    let [a, b, c] = probe.map(F2::lanes);
    let mut sum = Vec3::new(a[0] + a[1], b[0] + b[1], c[0] + c[1]);
    if n % 2 == 1 {
        let k = n - 1;
        // One body: `dt / m` and `dt / I` in the two lanes.
        let [over_m, over_i] = (dtv / F2::new(mass[k], inertia[k].x)).lanes();
        v[k] += force[k] * over_m;
        x[k] += v[k] * dt;
        w[k] += torque[k] * over_i;
        sum += x[k] + v[k] + w[k];
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use ballast_core::Rng;

    /// `integrate::advance`'s operations for a free sphere without damping, one at a time.
    fn one_by_one(
        dt: f64,
        (mass, inertia): (&[f64], &[Vec3]),
        (x, v, w): (&mut [Vec3], &mut [Vec3], &mut [Vec3]),
        (force, torque): (&[Vec3], &[Vec3]),
    ) {
        for i in 0..x.len() {
            let [dt_over_m, dt_over_i] = (F2::splat(dt) / F2::new(mass[i], inertia[i].x)).lanes();
            v[i] += force[i] * dt_over_m;
            x[i] += v[i] * dt;
            w[i] += torque[i] * dt_over_i;
        }
    }

    /// Two at a time gives the bits of one at a time, for even and odd counts and any
    /// values; the sum is finite exactly when every state is.
    #[test]
    fn two_at_a_time_gives_the_bits_of_one_at_a_time() {
        let mut rng = Rng::new(3);
        let mut vec = |s: f64| Vec3::new(rng.normal(), rng.normal(), rng.normal()) * s;
        for n in [0, 1, 2, 3, 7, 64, 101] {
            let mass: Vec<f64> = (0..n).map(|k| 1e-3 * (1.0 + k as f64)).collect();
            let inertia: Vec<Vec3> = mass.iter().map(|m| Vec3::repeat(m * 1e-5)).collect();
            let force: Vec<Vec3> = (0..n).map(|_| vec(3.0)).collect();
            let torque: Vec<Vec3> = (0..n).map(|_| vec(1e-3)).collect();
            let x0: Vec<Vec3> = (0..n).map(|_| vec(0.1)).collect();
            let v0: Vec<Vec3> = (0..n).map(|_| vec(0.5)).collect();
            let w0: Vec<Vec3> = (0..n).map(|_| vec(20.0)).collect();
            let dt = 4.1e-7;
            let (mut xa, mut va, mut wa) = (x0.clone(), v0.clone(), w0.clone());
            one_by_one(
                dt,
                (&mass, &inertia),
                (&mut xa, &mut va, &mut wa),
                (&force, &torque),
            );
            let (mut xb, mut vb, mut wb) = (x0.clone(), v0.clone(), w0.clone());
            let sum = move_free_spheres(
                dt,
                (&mass, &inertia),
                (&mut xb, &mut vb, &mut wb),
                (&force, &torque),
            );
            let bits = |a: &[Vec3]| {
                a.iter()
                    .flat_map(|v| v.iter().map(|c| c.to_bits()))
                    .collect::<Vec<_>>()
            };
            assert_eq!(bits(&xa), bits(&xb), "{n} positions");
            assert_eq!(bits(&va), bits(&vb), "{n} velocities");
            assert_eq!(bits(&wa), bits(&wb), "{n} spins");
            assert!(sum.iter().all(|c| c.is_finite()));
            if n > 0 {
                let mut bad = force.clone();
                bad[n - 1].y = f64::NAN;
                let (mut x, mut v, mut w) = (x0.clone(), v0.clone(), w0.clone());
                let sum = move_free_spheres(
                    dt,
                    (&mass, &inertia),
                    (&mut x, &mut v, &mut w),
                    (&bad, &torque),
                );
                assert!(!sum.iter().all(|c| c.is_finite()), "{n}: a NaN is seen");
            }
        }
    }
}
