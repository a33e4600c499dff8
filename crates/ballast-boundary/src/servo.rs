//! PFC-style servo of the top plate: its velocity is proportional to the stress error,
//! v = G·(σ_measured − σ_target) (upward positive), capped at `max_speed_m_s`.
//!
//! Stability (Itasca PFC3D manual, servo of a wall): in one step the plate changes its force by
//! k_n·N_c·v·Δt, i.e. the stress by k_n·N_c·G·Δσ·Δt/A. To change the stress by at most a
//! fraction α of the error per step the gain must satisfy G ≤ α·A/(k_n·N_c·Δt).

/// Largest stable servo gain, m/(s·Pa): G = α·A/(k_n·N_c·Δt) (see the module text).
/// `contacts` below 1 counts as 1.
pub fn servo_gain_bound(
    alpha: f64,
    area_m2: f64,
    contact_stiffness_n_m: f64,
    contacts: usize,
    dt_s: f64,
) -> f64 {
    alpha * area_m2 / (contact_stiffness_n_m * contacts.max(1) as f64 * dt_s)
}

/// The servo of one plate.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ServoPlate {
    /// Target stress, Pa.
    pub target_stress_pa: f64,
    /// Fraction α of the error the servo may correct per step (0.5 is a safe default).
    pub alpha: f64,
    /// Largest plate speed, m/s.
    pub max_speed_m_s: f64,
    /// Normal stiffness of one plate–body contact, N/m.
    pub contact_stiffness_n_m: f64,
}

impl ServoPlate {
    /// Plate velocity, m/s, upward positive: G·(σ_measured − σ_target), G from
    /// [`servo_gain_bound`], capped at ±`max_speed_m_s`.
    pub fn velocity_m_s(
        &self,
        measured_stress_pa: f64,
        area_m2: f64,
        contacts: usize,
        dt_s: f64,
    ) -> f64 {
        let g = servo_gain_bound(
            self.alpha,
            area_m2,
            self.contact_stiffness_n_m,
            contacts,
            dt_s,
        );
        (g * (measured_stress_pa - self.target_stress_pa))
            .clamp(-self.max_speed_m_s, self.max_speed_m_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn gain_bound_corrects_alpha_of_the_error_per_step() {
        let (a, k, n, dt) = (0.09, 5e7, 40, 2e-6);
        let g = servo_gain_bound(0.5, a, k, n, dt);
        // Stress change in one step at this gain, per unit error:
        let dsigma = k * n as f64 * g * dt / a;
        assert!((dsigma - 0.5).abs() < 1e-12);
        // No contacts counts as one.
        assert_eq!(
            servo_gain_bound(0.5, a, k, 0, dt),
            servo_gain_bound(0.5, a, k, 1, dt)
        );
    }
    #[test]
    fn velocity_sign_and_cap() {
        let s = ServoPlate {
            target_stress_pa: 51e3,
            alpha: 0.5,
            max_speed_m_s: 0.1,
            contact_stiffness_n_m: 5e7,
        };
        // Too little stress: the plate moves down, at most at the cap.
        let v = s.velocity_m_s(0.0, 0.09, 0, 1e-6);
        assert_eq!(v, -0.1);
        // Too much: up.
        assert!(s.velocity_m_s(52e3, 0.09, 50, 1e-6) > 0.0);
        assert_eq!(s.velocity_m_s(51e3, 0.09, 50, 1e-6), 0.0);
    }
}
