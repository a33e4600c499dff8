//! The adhesive law: the [rolling-resistance linear law](super::rrlinear) (the plain
//! [linear law](super::linear) where μ_r = 0) with a constant DMT adhesion, for cohesive fines
//! such as clay (seed 004: clay fines adhere to the ballast surface, which its DEM leaves out).
//!
//! - Pull-off force F_a = 2π·w·R̄, the Derjaguin–Muller–Toporov adhesion of two spheres of
//!   effective radius R̄ = r_i·r_j/(r_i + r_j) (a sphere's own radius against a wall) whose
//!   surfaces have work of adhesion w, J/m² (Derjaguin, Muller & Toporov 1975, J. Colloid
//!   Interface Sci. 53, Eq. 1).
//! - Normal: F_n = k_n·δ − F_a (plus the dashpot) while the surfaces overlap (δ > 0); the
//!   contact and its adhesion end when they part. A pair at rest under no load sits at
//!   δ₀ = F_a/k_n, and pulling it apart takes F_a.
//! - Shear and rolling as in the rrlinear law, limited by μ·k_n·δ = μ·(F_n + F_a) and
//!   μ_r·R̄·k_n·δ: friction grows with the load plus the adhesion (DMT), so an adhesive pair
//!   resists sliding under zero or tensile load, which gives an adhesive packing its cohesion.
//! - Stored energy ½·k_n·δ² − F_a·δ plus the springs of the rrlinear law: the adhesion's
//!   potential is zero at first touch, so the jump of the force there neither makes nor loses
//!   energy, and an undamped pair leaves with the speed it came in with.

use super::rrlinear::RollingLinearLaw;
use super::{ContactForce, ContactHistory, ContactKinematics, ContactLaw, PairParameters};

/// Adhesive linear law (stateless; the springs live in [`ContactHistory`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct AdhesiveLaw;

/// DMT pull-off force F_a = 2π·w·R̄ of a pair of effective radius `rolling_radius_m`, N.
#[inline(always)]
pub fn pull_off_force_n(p: &PairParameters, rolling_radius_m: f64) -> f64 {
    2.0 * std::f64::consts::PI * p.adhesion_j_m2 * rolling_radius_m
}

impl ContactLaw for AdhesiveLaw {
    #[inline(always)]
    fn force(
        &self,
        p: &PairParameters,
        k: &ContactKinematics,
        h: &mut ContactHistory,
    ) -> ContactForce {
        let mut out = RollingLinearLaw.force(p, k, h);
        let pull = pull_off_force_n(p, k.rolling_radius_m);
        out.normal_force_n -= pull;
        out.force_on_j_n -= k.normal * pull;
        out
    }

    fn strain_energy_j(
        &self,
        p: &PairParameters,
        depth_m: f64,
        rolling_radius_m: f64,
        h: &ContactHistory,
    ) -> f64 {
        RollingLinearLaw.strain_energy_j(p, depth_m, rolling_radius_m, h)
            - pull_off_force_n(p, rolling_radius_m) * depth_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::laws::linear::LinearLaw;
    use ballast_core::Vec3;
    use proptest::prelude::*;

    const R_BAR: f64 = 5e-4;

    fn pair(w: f64, mu: f64) -> PairParameters {
        PairParameters {
            kn_n_m: 1e4,
            ks_n_m: 1e4,
            friction: mu,
            damping_ratio: 0.0,
            rolling_friction: 0.0,
            adhesion_j_m2: w,
        }
    }
    fn kin(depth: f64, v: Vec3) -> ContactKinematics {
        ContactKinematics {
            normal: Vec3::z(),
            depth_m: depth,
            relative_velocity_m_s: v,
            relative_angular_velocity_rad_s: Vec3::zeros(),
            effective_mass_kg: 1e-6,
            rolling_radius_m: R_BAR,
            dt_s: 1e-6,
        }
    }

    #[test]
    fn normal_force_is_k_delta_less_the_dmt_pull_off() {
        let p = pair(20.0, 0.5);
        let pull = 2.0 * std::f64::consts::PI * 20.0 * R_BAR; // 0.0628 N
        assert!((pull_off_force_n(&p, R_BAR) - pull).abs() < 1e-15);
        for depth in [1e-9, 1e-6, pull / 1e4, 1e-5] {
            let f = AdhesiveLaw.force(&p, &kin(depth, Vec3::zeros()), &mut Default::default());
            let expected = 1e4 * depth - pull;
            assert!((f.normal_force_n - expected).abs() < 1e-15, "{depth}");
            assert!((f.force_on_j_n - Vec3::z() * expected).norm() < 1e-15);
        }
        // the most a touching pair can pull is F_a, approached at first touch
        let f = AdhesiveLaw.force(&p, &kin(1e-12, Vec3::zeros()), &mut Default::default());
        assert!(f.normal_force_n > -pull && f.normal_force_n < -pull * (1.0 - 1e-6));
    }

    #[test]
    fn under_no_net_load_the_pair_still_resists_sliding_by_mu_f_a() {
        // δ₀ = F_a/k_n: no net normal force, yet the Coulomb limit is μ·F_a (DMT friction)
        let p = pair(20.0, 0.5);
        let pull = pull_off_force_n(&p, R_BAR);
        let k = kin(pull / 1e4, Vec3::new(0.3, 0.0, 0.0));
        let mut h = ContactHistory::default();
        let mut last = ContactForce::default();
        for _ in 0..10_000 {
            last = AdhesiveLaw.force(&p, &k, &mut h);
        }
        assert!(last.normal_force_n.abs() < 1e-15);
        assert!((h.shear_force_n.norm() - 0.5 * pull).abs() < 1e-12);
        assert!(last.friction_dissipated_j > 0.0);
    }

    #[test]
    fn without_adhesion_it_is_the_linear_law_to_the_bit() {
        let p = pair(0.0, 0.4);
        let k = kin(2e-6, Vec3::new(0.2, -0.1, 0.05));
        let (mut h1, mut h2) = (ContactHistory::default(), ContactHistory::default());
        for _ in 0..100 {
            let a = AdhesiveLaw.force(&p, &k, &mut h1);
            let b = LinearLaw.force(&p, &k, &mut h2);
            assert_eq!(a.force_on_j_n, b.force_on_j_n);
            assert_eq!(a.normal_force_n, b.normal_force_n);
        }
        assert_eq!(h1, h2);
    }

    proptest! {
        /// The stored energy is the potential of the normal force: −dU/d(separation) = F_n, so
        /// the work of the force over an approach equals the energy stored, for any w and δ.
        #[test]
        fn stored_energy_is_the_potential_of_the_normal_force(
            w in 0.0f64..100.0,
            d1 in 0.0f64..2e-5,
            d2 in 0.0f64..2e-5,
        ) {
            let p = pair(w, 0.5);
            let h = ContactHistory::default();
            let u = |d: f64| AdhesiveLaw.strain_energy_j(&p, d, R_BAR, &h);
            // F_n is affine in δ: the trapezoid rule integrates it exactly
            let f = |d: f64| AdhesiveLaw.force(&p, &kin(d, Vec3::zeros()), &mut Default::default()).normal_force_n;
            let work = 0.5 * (f(d1) + f(d2)) * (d2 - d1);
            let scale = 1e4 * 4e-10 + pull_off_force_n(&p, R_BAR) * 2e-5;
            prop_assert!(((u(d2) - u(d1)) - work).abs() <= 1e-12 * scale);
            prop_assert_eq!(u(0.0), 0.0);
        }
    }
}
