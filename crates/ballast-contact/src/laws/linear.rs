//! The linear contact law of PFC3D ("linear" model, Itasca PFC 5 manual, linear model section).
//!
//! - Normal: F_n = k_n·δ, plus the normal dashpot −c_n·v_n (dashpot mode 0: the total may
//!   briefly pull at separation, which keeps the closed-form restitution
//!   e = exp(−πζ/√(1−ζ²)) exact).
//! - Shear: incremental, F_s ← rot(F_s) − k_s·v_t·Δt, the old force first rotated into the
//!   current contact plane with its magnitude kept; slip when |F_s| > μ·F_n (spring part), then
//!   |F_s| = μ·F_n.
//! - Dashpots: c = 2ζ·√(m_eff·k) on normal and shear; the total shear force (spring plus dashpot)
//!   never exceeds μ·F_n.

use super::{ContactForce, ContactHistory, ContactKinematics, ContactLaw, PairParameters};
use crate::lanes::{F2, V2};
use ballast_core::Vec3;

/// PFC3D linear law (stateless; the shear force lives in [`ContactHistory`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct LinearLaw;

impl ContactLaw for LinearLaw {
    // Always inlined into the pair loop: as a call, the kinematics and the result travel
    // through memory, and the law's square roots cannot overlap with the loop's own work.
    #[inline(always)]
    fn force(
        &self,
        p: &PairParameters,
        k: &ContactKinematics,
        h: &mut ContactHistory,
    ) -> ContactForce {
        let n = k.normal;
        let fn_spring = p.kn_n_m * k.depth_m;
        let limit = p.friction * fn_spring;

        let mut fs = turn_into_plane(h.shear_force_n, n);
        let vn = k.relative_velocity_m_s.dot(&n);
        let vt = k.relative_velocity_m_s - n * vn;
        fs -= vt * (p.ks_n_m * k.dt_s);

        let mut out = ContactForce::default();
        let fs_mag = fs.norm();
        if fs_mag > limit {
            // Coulomb slip: the excess spring stretch is slip, dissipated at the limit force.
            out.friction_dissipated_j = if p.ks_n_m > 0.0 {
                limit * (fs_mag - limit) / p.ks_n_m
            } else {
                0.0
            };
            fs = if fs_mag > 0.0 {
                fs * (limit / fs_mag)
            } else {
                fs
            };
        }
        h.shear_force_n = fs;

        let (mut fdn, mut fds) = (0.0, Vec3::zeros());
        if p.damping_ratio > 0.0 {
            let two_zeta = 2.0 * p.damping_ratio;
            fdn = -two_zeta * (k.effective_mass_kg * p.kn_n_m).sqrt() * vn;
            fds = -vt * (two_zeta * (k.effective_mass_kg * p.ks_n_m).sqrt());
            let total = fs + fds;
            let tm = total.norm();
            if tm > limit {
                fds = total * (limit / tm) - fs;
            }
            out.damping_force_on_j_n = n * fdn + fds;
        }
        let fn_total = fn_spring + fdn;
        out.normal_force_n = fn_total;
        out.force_on_j_n = n * fn_total + fs + fds;
        out
    }

    fn strain_energy_j(
        &self,
        p: &PairParameters,
        depth_m: f64,
        _rolling_radius_m: f64,
        h: &ContactHistory,
    ) -> f64 {
        let shear = if p.ks_n_m > 0.0 {
            0.5 * h.shear_force_n.norm_squared() / p.ks_n_m
        } else {
            0.0
        };
        0.5 * p.kn_n_m * depth_m * depth_m + shear
    }
}

/// Two contacts of the linear law without dashpots (`damping_ratio` 0 for both) at once, lane
/// by lane the operations of [`LinearLaw::force`] (so the same bits): pair constants `kn`,
/// `ks`, `friction`, unit normals `n`, overlaps `depth`, relative velocities `v` of `j`
/// against `i` at the contact points, time step `dt_s`. Updates the shear forces `shear` and
/// returns the forces on `j` and the energies dissipated by slip.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn force_without_dashpots_x2(
    kn: F2,
    ks: F2,
    friction: F2,
    n: V2,
    depth: F2,
    v: V2,
    dt_s: f64,
    shear: &mut V2,
) -> (V2, F2) {
    let zero = F2::splat(0.0);
    let fn_spring = kn * depth;
    let limit = friction * fn_spring;
    let mut fs = turn_into_plane_x2(*shear, n);
    let vn = v.dot(n);
    let vt = v - n.scale(vn);
    fs = fs - vt.scale(ks * F2::splat(dt_s));
    let fs_mag = fs.norm_squared().sqrt();
    let slips = fs_mag.gt(limit);
    let slip_energy = F2::select(slips.and(ks.gt(zero)), limit * (fs_mag - limit) / ks, zero);
    fs = V2::select(slips.and(fs_mag.gt(zero)), fs.scale(limit / fs_mag), fs);
    *shear = fs;
    // `fn_spring + fdn` and `+ fds` of the scalar law, with its zero dashpot parts: adding
    // zero can turn a −0 into +0, so it is done here too.
    let fn_total = fn_spring + zero;
    let force = n.scale(fn_total) + fs + V2::splat(Vec3::zeros());
    (force, slip_energy)
}

/// [`turn_into_plane`] for two contacts.
#[inline(always)]
fn turn_into_plane_x2(old: V2, n: V2) -> V2 {
    let zero = F2::splat(0.0);
    let old_mag2 = old.norm_squared();
    let v = old - n.scale(old.dot(n));
    let m2 = v.norm_squared();
    V2::select(
        old_mag2.gt(zero).and(m2.gt(zero)),
        v.scale((old_mag2 / m2).sqrt()),
        v,
    )
}

/// A vector of the last contact plane turned into the plane normal to `n`, its magnitude kept
/// (PFC3D's update of the shear force and of the rolling moment).
#[inline(always)]
pub(crate) fn turn_into_plane(old: Vec3, n: Vec3) -> Vec3 {
    let old_mag2 = old.norm_squared();
    let mut v = old - n * old.dot(&n);
    if old_mag2 > 0.0 {
        let m2 = v.norm_squared();
        if m2 > 0.0 {
            v *= (old_mag2 / m2).sqrt();
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pair(mu: f64, zeta: f64) -> PairParameters {
        PairParameters {
            kn_n_m: 1e6,
            ks_n_m: 5e5,
            friction: mu,
            damping_ratio: zeta,
            rolling_friction: 0.0,
            adhesion_j_m2: 0.0,
        }
    }
    fn kin(v: Vec3) -> ContactKinematics {
        ContactKinematics {
            normal: Vec3::z(),
            depth_m: 1e-4,
            relative_velocity_m_s: v,
            relative_angular_velocity_rad_s: Vec3::zeros(),
            effective_mass_kg: 0.01,
            rolling_radius_m: 0.005,
            dt_s: 1e-5,
        }
    }

    #[test]
    fn normal_force_is_k_delta_and_shear_accumulates_then_slips() {
        let law = LinearLaw;
        let p = pair(0.5, 0.0);
        let mut h = ContactHistory::default();
        let f = law.force(&p, &kin(Vec3::new(0.1, 0.0, 0.0)), &mut h);
        assert!((f.normal_force_n - 100.0).abs() < 1e-9);
        // one increment: −ks·v·dt = −0.5 N on j (opposes j's motion)
        assert!((f.force_on_j_n.x + 0.5).abs() < 1e-12);
        for _ in 0..1000 {
            law.force(&p, &kin(Vec3::new(0.1, 0.0, 0.0)), &mut h);
        }
        // capped at μ·Fn = 50 N
        assert!((h.shear_force_n.norm() - 50.0).abs() < 1e-9);
    }

    proptest::proptest! {
        /// Two contacts in lanes give, bit for bit, what the law gives each alone: sticking,
        /// slipping, fresh (no shear yet) and zero-stiffness shear included.
        #[test]
        fn two_lanes_give_the_bits_of_the_law(
            contacts in proptest::collection::vec((
                (1e4f64..1e8, 0usize..4, 0.0f64..1.0),
                (-1.0f64..1.0, -1.0f64..1.0, 0.2f64..1.0),
                (1e-9f64..1e-3, -10.0f64..10.0, -10.0f64..10.0, -10.0f64..10.0),
                (0usize..3, -50.0f64..50.0, -50.0f64..50.0, -50.0f64..50.0),
            ), 2..3),
        ) {
            let mut lanes = Vec::new();
            for ((kn, ks_kind, mu), (nx, ny, nz), (depth, vx, vy, vz), (sh, sx, sy, sz)) in contacts {
                let ks = [0.0, 0.1 * kn, kn, 2.0 * kn][ks_kind];
                let p = PairParameters { kn_n_m: kn, ks_n_m: ks, friction: mu, damping_ratio: 0.0, rolling_friction: 0.0, adhesion_j_m2: 0.0 };
                let n = Vec3::new(nx, ny, nz).normalize();
                let shear = [Vec3::zeros(), Vec3::new(sx, sy, sz), Vec3::new(sx, 0.0, 0.0)][sh];
                lanes.push((p, n, depth, Vec3::new(vx, vy, vz), shear));
            }
            let dt = 1e-6;
            let mut shear = V2::new(lanes[0].4, lanes[1].4);
            let (f, slip) = force_without_dashpots_x2(
                F2::new(lanes[0].0.kn_n_m, lanes[1].0.kn_n_m),
                F2::new(lanes[0].0.ks_n_m, lanes[1].0.ks_n_m),
                F2::new(lanes[0].0.friction, lanes[1].0.friction),
                V2::new(lanes[0].1, lanes[1].1),
                F2::new(lanes[0].2, lanes[1].2),
                V2::new(lanes[0].3, lanes[1].3),
                dt,
                &mut shear,
            );
            let (f, slip, shear) = (f.lanes(), slip.lanes(), shear.lanes());
            for (l, (p, n, depth, v, old)) in lanes.iter().enumerate() {
                let mut h = ContactHistory { shear_force_n: *old, rolling_moment_n_m: Vec3::zeros() };
                let k = ContactKinematics {
                    normal: *n, depth_m: *depth, relative_velocity_m_s: *v,
                    relative_angular_velocity_rad_s: Vec3::zeros(),
                    effective_mass_kg: 1.0, rolling_radius_m: 1.0, dt_s: dt,
                };
                let one = LinearLaw.force(p, &k, &mut h);
                for c in 0..3 {
                    proptest::prop_assert_eq!(f[l][c].to_bits(), one.force_on_j_n[c].to_bits());
                    proptest::prop_assert_eq!(shear[l][c].to_bits(), h.shear_force_n[c].to_bits());
                }
                proptest::prop_assert_eq!(slip[l].to_bits(), one.friction_dissipated_j.to_bits());
            }
        }
    }

    #[test]
    fn damped_total_shear_never_exceeds_coulomb() {
        let law = LinearLaw;
        let p = pair(0.3, 0.8);
        let mut h = ContactHistory::default();
        for _ in 0..50 {
            let f = law.force(&p, &kin(Vec3::new(3.0, 1.0, -0.2)), &mut h);
            let t = f.force_on_j_n - Vec3::z() * f.force_on_j_n.z;
            assert!(t.norm() <= 0.3 * 100.0 * (1.0 + 1e-12));
            // a dashpot opposes the relative motion
            assert!(f.damping_force_on_j_n.dot(&Vec3::new(3.0, 1.0, -0.2)) <= 0.0);
        }
    }
}
