//! The rolling-resistance linear law of PFC3D ("rrlinear", Itasca PFC 5 manual, rolling
//! resistance linear model): the [linear law](super::linear) plus a moment that resists the
//! relative rolling of the two surfaces.
//!
//! - Rolling stiffness k_r = k_s·R̄², R̄ = r_i·r_j/(r_i + r_j) (a sphere's own radius against
//!   a wall).
//! - Incremental: M_r ← rot(M_r) − k_r·Δθ_b, the old moment first turned into the current
//!   contact plane with its magnitude kept; Δθ_b = (ω_j − ω_i − ((ω_j − ω_i)·n)·n)·Δt is the
//!   bend part of the relative rotation (twist about the normal is not resisted).
//! - Limit |M_r| ≤ μ_r·R̄·F_n with F_n = k_n·δ the spring's normal force; the rotation beyond
//!   it is dissipated at the limit moment, μ_r·R̄·F_n·(|M_r*| − limit)/k_r, booked with the
//!   Coulomb slip.
//! - Stored energy |M_r|²/(2·k_r) on top of the linear law's.
//!
//! Spheres roll where angular grains would lock; μ_r is the usual stand-in for that shape
//! (seed 001 and seed 002 on the "excessive rolling" of spherical units).

use super::linear::{turn_into_plane, LinearLaw};
use super::{ContactForce, ContactHistory, ContactKinematics, ContactLaw, PairParameters};

/// PFC3D rrlinear law (stateless; shear force and rolling moment live in [`ContactHistory`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct RollingLinearLaw;

/// Rolling stiffness k_r = k_s·R̄², N·m/rad.
#[inline(always)]
pub fn rolling_stiffness_n_m_rad(p: &PairParameters, rolling_radius_m: f64) -> f64 {
    p.ks_n_m * rolling_radius_m * rolling_radius_m
}

impl ContactLaw for RollingLinearLaw {
    #[inline(always)]
    fn force(
        &self,
        p: &PairParameters,
        k: &ContactKinematics,
        h: &mut ContactHistory,
    ) -> ContactForce {
        let mut out = LinearLaw.force(p, k, h);
        let n = k.normal;
        let kr = rolling_stiffness_n_m_rad(p, k.rolling_radius_m);
        let limit = p.rolling_friction * k.rolling_radius_m * p.kn_n_m * k.depth_m;
        let w = k.relative_angular_velocity_rad_s;
        let bend = w - n * w.dot(&n);
        let mut m = turn_into_plane(h.rolling_moment_n_m, n) - bend * (kr * k.dt_s);
        let mag = m.norm();
        if mag > limit {
            if kr > 0.0 {
                out.friction_dissipated_j += limit * (mag - limit) / kr;
            }
            m = if mag > 0.0 { m * (limit / mag) } else { m };
        }
        h.rolling_moment_n_m = m;
        out.moment_on_j_n_m += m;
        out
    }

    fn strain_energy_j(
        &self,
        p: &PairParameters,
        depth_m: f64,
        rolling_radius_m: f64,
        h: &ContactHistory,
    ) -> f64 {
        let kr = rolling_stiffness_n_m_rad(p, rolling_radius_m);
        let rolling = if kr > 0.0 {
            0.5 * h.rolling_moment_n_m.norm_squared() / kr
        } else {
            0.0
        };
        LinearLaw.strain_energy_j(p, depth_m, rolling_radius_m, h) + rolling
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ballast_core::Vec3;
    use nalgebra::{Rotation3, Unit};
    use proptest::prelude::*;

    const R_BAR: f64 = 0.004;

    fn pair(mu_r: f64) -> PairParameters {
        PairParameters {
            kn_n_m: 1e6,
            ks_n_m: 5e5,
            friction: 0.5,
            damping_ratio: 0.0,
            rolling_friction: mu_r,
            adhesion_j_m2: 0.0,
        }
    }
    fn kin(normal: Vec3, omega: Vec3) -> ContactKinematics {
        ContactKinematics {
            normal,
            depth_m: 1e-4,
            relative_velocity_m_s: Vec3::zeros(),
            relative_angular_velocity_rad_s: omega,
            effective_mass_kg: 0.01,
            rolling_radius_m: R_BAR,
            dt_s: 1e-5,
        }
    }

    #[test]
    fn rolling_moment_grows_by_kr_dtheta_then_holds_at_the_limit() {
        let p = pair(0.3);
        let kr = 5e5 * R_BAR * R_BAR; // 8 N·m/rad
        let limit = 0.3 * R_BAR * 100.0; // μ_r·R̄·k_n·δ = 0.12 N·m
        let omega = Vec3::new(2.0, 0.0, 0.0);
        let mut h = ContactHistory::default();
        let f = RollingLinearLaw.force(&p, &kin(Vec3::z(), omega), &mut h);
        // one step: −k_r·ω·Δt = −1.6e-4 N·m on j, opposing j's rolling
        assert!((f.moment_on_j_n_m.x + kr * 2.0 * 1e-5).abs() < 1e-15);
        assert_eq!(f.friction_dissipated_j, 0.0);
        // to the limit and beyond: the moment holds at μ_r·R̄·F_n, and what was stored plus
        // what was dissipated is the work of the limit moment less the triangle below yield
        let steps = 2000;
        let mut dissipated = 0.0;
        for _ in 1..steps {
            let f = RollingLinearLaw.force(&p, &kin(Vec3::z(), omega), &mut h);
            dissipated += f.friction_dissipated_j;
        }
        assert!((h.rolling_moment_n_m.norm() - limit).abs() < 1e-12);
        assert!(h.rolling_moment_n_m.x < 0.0);
        let theta = 2.0 * 1e-5 * steps as f64;
        let stored = RollingLinearLaw.strain_energy_j(&p, 1e-4, R_BAR, &h)
            - LinearLaw.strain_energy_j(&p, 1e-4, R_BAR, &h);
        assert!((stored - limit * limit / (2.0 * kr)).abs() < 1e-15);
        let expected = limit * theta - limit * limit / (2.0 * kr);
        assert!(
            ((stored + dissipated) - expected).abs() < 1e-12 * expected,
            "{} vs {expected}",
            stored + dissipated
        );
    }

    #[test]
    fn twist_about_the_normal_is_not_resisted() {
        let mut h = ContactHistory::default();
        let f = RollingLinearLaw.force(&pair(0.3), &kin(Vec3::z(), Vec3::z() * 50.0), &mut h);
        assert_eq!(f.moment_on_j_n_m, Vec3::zeros());
        assert_eq!(h.rolling_moment_n_m, Vec3::zeros());
    }

    #[test]
    fn without_rolling_friction_it_is_the_linear_law_with_no_moment() {
        let p = pair(0.0);
        let mut k = kin(Vec3::new(0.0, 0.6, 0.8), Vec3::new(3.0, -1.0, 2.0));
        k.relative_velocity_m_s = Vec3::new(0.2, 0.1, -0.3);
        let (mut h1, mut h2) = (ContactHistory::default(), ContactHistory::default());
        for _ in 0..100 {
            let a = RollingLinearLaw.force(&p, &k, &mut h1);
            let b = LinearLaw.force(&p, &k, &mut h2);
            assert_eq!(a.force_on_j_n, b.force_on_j_n);
            assert_eq!(a.friction_dissipated_j, b.friction_dissipated_j);
            assert_eq!(a.moment_on_j_n_m, Vec3::zeros());
        }
        assert_eq!(h1.shear_force_n, h2.shear_force_n);
    }

    fn unit(v: [f64; 3]) -> Option<Vec3> {
        let v = Vec3::from(v);
        (v.norm() > 1e-3).then(|| v.normalize())
    }

    proptest! {
        /// Any normal, any spin history: the moment stays in the contact plane, never exceeds
        /// μ_r·R̄·F_n, and the law is frame-invariant (rotating every input rotates the output).
        #[test]
        fn moment_in_plane_within_limit_and_frame_invariant(
            n in prop::array::uniform3(-1.0f64..1.0),
            spins in prop::collection::vec(prop::array::uniform3(-300.0f64..300.0), 1..40),
            turn in prop::array::uniform3(-1.0f64..1.0),
            angle in -3.0f64..3.0,
            mu_r in 0.0f64..1.0,
        ) {
            let (Some(n), Some(axis)) = (unit(n), unit(turn)) else { return Ok(()); };
            let rot = Rotation3::from_axis_angle(&Unit::new_normalize(axis), angle);
            let p = pair(mu_r);
            let limit = mu_r * R_BAR * 100.0;
            let (mut h, mut hr) = (ContactHistory::default(), ContactHistory::default());
            for w in &spins {
                let w = Vec3::from(*w);
                let f = RollingLinearLaw.force(&p, &kin(n, w), &mut h);
                let fr = RollingLinearLaw.force(&p, &kin(rot * n, rot * w), &mut hr);
                let m = f.moment_on_j_n_m;
                prop_assert!(m.dot(&n).abs() <= 1e-12 * (1.0 + m.norm()));
                prop_assert!(m.norm() <= limit * (1.0 + 1e-12) + 1e-18);
                prop_assert!(f.friction_dissipated_j >= 0.0);
                prop_assert!((rot * m - fr.moment_on_j_n_m).norm() <= 1e-9 * (limit + 1e-12));
            }
        }
    }
}
