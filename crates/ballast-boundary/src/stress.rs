//! Shear-plane stresses of the direct shear test (Indraratna et al., seed 001, Eq. 2–6).
//!
//! F_S = Σ over the upper-box walls of their horizontal force (Eq. 2); F_N = N + W_b + W_p, the
//! servo load plus the weight of the ballast in the upper half and of the top plate (Eq. 3);
//! both act on the current contact area A = (L − δ)·B, δ the shear displacement (Eq. 4–5);
//! the stress ratio τ/σn = F_S/F_N (Eq. 6).

/// Current contact area of the two halves, m²: (L − δ)·B (seed 001, Eq. 4–5). Never below
/// 1 % of L·B, so stresses stay finite if δ → L.
pub fn contact_area_m2(length_m: f64, width_m: f64, shear_displacement_m: f64) -> f64 {
    ((length_m - shear_displacement_m.abs()).max(0.01 * length_m)) * width_m
}

/// Normal force on the shear plane, N: F_N = N + W_b + W_p (seed 001, Eq. 3).
pub fn normal_force_n(servo_load_n: f64, upper_ballast_weight_n: f64, plate_weight_n: f64) -> f64 {
    servo_load_n + upper_ballast_weight_n + plate_weight_n
}

/// Stress on the contact area, Pa (seed 001, Eq. 4 and 5).
pub fn stress_pa(force_n: f64, length_m: f64, width_m: f64, shear_displacement_m: f64) -> f64 {
    force_n / contact_area_m2(length_m, width_m, shear_displacement_m)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn area_shrinks_with_shear_displacement() {
        assert!((contact_area_m2(0.3, 0.3, 0.0) - 0.09).abs() < 1e-15);
        assert!((contact_area_m2(0.3, 0.3, 0.03) - 0.081).abs() < 1e-15);
        // 51 kPa on the full box is 4590 N; the same force at δ = 30 mm is 56.7 kPa.
        let f = 51e3 * 0.09;
        assert!((stress_pa(f, 0.3, 0.3, 0.03) - 56_666.666).abs() < 1e-2);
        assert!(contact_area_m2(0.3, 0.3, 1.0) > 0.0);
    }
    #[test]
    fn normal_force_adds_weights() {
        assert_eq!(normal_force_n(100.0, 20.0, 5.0), 125.0);
    }
}
