//! PFC-style servo of the top plate: its velocity is proportional to the stress error,
//! v = G·(σ_measured − σ_target) (upward positive), capped at `max_speed_m_s`.
//!
//! Stability (Itasca PFC3D manual, servo of a wall): in one step the plate changes its force by
//! k_n·N_c·v·Δt, i.e. the stress by k_n·N_c·G·Δσ·Δt/A. To change the stress by at most a
//! fraction α of the error per step the gain must satisfy G ≤ α·A/(k_n·N_c·Δt).
//!
//! A proportional servo follows a plate that must keep moving (a dilating specimen) only with
//! a lag error v/G. [`ServoPlate::pi_velocity_m_s`] adds an integral term, I ← I + β·G·Δσ per
//! step (β ≪ α, so the integral acts over ~1/β steps, far slower than the proportional loop),
//! which carries the steady plate speed and removes that error; it integrates only while the
//! plate touches the specimen, so the approach cannot wind it up.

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
    /// Integral fraction β of [`ServoPlate::pi_velocity_m_s`] (0: proportional only).
    #[serde(default)]
    pub integral_fraction: f64,
    /// Integral term, m/s (servo state).
    #[serde(default)]
    pub integral_m_s: f64,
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
        self.proportional_m_s(measured_stress_pa, area_m2, contacts, dt_s)
            .clamp(-self.max_speed_m_s, self.max_speed_m_s)
    }

    /// G·(σ_measured − σ_target), uncapped.
    fn proportional_m_s(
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
        g * (measured_stress_pa - self.target_stress_pa)
    }
}

impl ServoPlate {
    /// Proportional-integral plate velocity, m/s, upward positive (see the module text);
    /// updates the integral, capped at ±`max_speed_m_s` like the total.
    pub fn pi_velocity_m_s(
        &mut self,
        measured_stress_pa: f64,
        area_m2: f64,
        contacts: usize,
        dt_s: f64,
    ) -> f64 {
        let p = self.proportional_m_s(measured_stress_pa, area_m2, contacts, dt_s);
        if contacts > 0 {
            let beta = self.integral_fraction / self.alpha.max(1e-12);
            self.integral_m_s =
                (self.integral_m_s + beta * p).clamp(-self.max_speed_m_s, self.max_speed_m_s);
        }
        (p + self.integral_m_s).clamp(-self.max_speed_m_s, self.max_speed_m_s)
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
            integral_fraction: 0.0,
            integral_m_s: 0.0,
        };
        // Too little stress: the plate moves down, at most at the cap.
        let v = s.velocity_m_s(0.0, 0.09, 0, 1e-6);
        assert_eq!(v, -0.1);
        // Too much: up.
        assert!(s.velocity_m_s(52e3, 0.09, 50, 1e-6) > 0.0);
        assert_eq!(s.velocity_m_s(51e3, 0.09, 50, 1e-6), 0.0);
    }
}

#[cfg(test)]
mod pi_tests {
    use super::*;

    /// A plate on a linear spring bed whose rest height rises at a steady rate (a dilating
    /// specimen): the proportional servo lags by v/G, the PI servo settles on the target.
    #[test]
    fn integral_term_removes_the_lag_of_a_dilating_specimen() {
        let (area, k, n, dt) = (0.01, 3.4e7, 20usize, 1e-6);
        let rise = 0.05; // m/s
        let run = |beta: f64| {
            let mut s = ServoPlate {
                target_stress_pa: 51e3,
                alpha: 0.5,
                max_speed_m_s: 1.0,
                contact_stiffness_n_m: k,
                integral_fraction: beta,
                integral_m_s: 0.0,
            };
            let (mut plate, mut rest) = (-51e3 * area / (k * n as f64), 0.0);
            let mut sigma = 0.0;
            for _ in 0..20_000 {
                sigma = (rest - plate).max(0.0) * k * n as f64 / area;
                plate += s.pi_velocity_m_s(sigma, area, n, dt) * dt;
                rest += rise * dt;
            }
            sigma
        };
        let lag = rise / servo_gain_bound(0.5, area, k, n, dt);
        let p_only = run(0.0);
        assert!(
            (p_only - 51e3 - lag).abs() < 0.01 * lag,
            "P lag {p_only} vs {}",
            51e3 + lag
        );
        let pi = run(0.01);
        assert!((pi - 51e3).abs() < 1e-3 * 51e3, "PI: {pi}");
    }
}
