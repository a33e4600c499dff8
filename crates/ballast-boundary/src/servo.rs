//! PFC-style servo of the top plate: its velocity is proportional to the stress error,
//! v = G·(σ_measured − σ_target) (upward positive), capped at `max_speed_m_s`.
//!
//! Stability (Itasca PFC3D manual, servo of a wall): in one step the plate changes its force by
//! k_n·N_c·v·Δt, i.e. the stress by k_n·N_c·G·Δσ·Δt/A. To change the stress by at most a
//! fraction α of the error per step the gain must satisfy G ≤ α·A/(k_n·N_c·Δt).
//!
//! Contact dashpots on the plate add a force C·v at once, C = Σ 2ζ√(m·k_n) over the plate's
//! contacts, and feed the plate's own speed back into the measured stress: with
//! b = G·C/A and a = G·k_n·N_c·Δt/A the loop's characteristic polynomial is
//! λ² − (1 − a − b)·λ − b, stable only while a + 2b < 2. The bound therefore counts both,
//! G ≤ α·A/(k_n·N_c·Δt + C), which keeps a + b ≤ α. Without dashpots it is PFC's bound.
//!
//! A proportional servo follows a plate that must keep moving (a dilating specimen) only with
//! a lag error v/G. [`ServoPlate::pi_velocity_m_s`] adds an integral term, I ← I + β·G·Δσ per
//! step (β ≪ α, so the integral acts over ~1/β steps, far slower than the proportional loop),
//! which carries the steady plate speed and removes that error; it integrates only while the
//! plate touches the specimen, so the approach cannot wind it up.

/// What the servo's gain bound needs of the plate's contacts at the last step.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlateContacts {
    /// Contacts, each counted by its normal stiffness as a share of the servo's
    /// `contact_stiffness_n_m` (N_c of the bound; below 1 counts as 1).
    pub count: usize,
    /// Sum of their normal dashpot coefficients C, N·s/m (0 without dashpots).
    pub dashpot_n_s_m: f64,
}

#[cfg(test)]
impl PlateContacts {
    /// `count` contacts without dashpots.
    pub(crate) fn elastic(count: usize) -> Self {
        Self {
            count,
            dashpot_n_s_m: 0.0,
        }
    }
}

/// Largest stable servo gain, m/(s·Pa): G = α·A/(k_n·N_c·Δt + C) (see the module text).
/// A count below 1 counts as 1.
pub fn servo_gain_bound(
    alpha: f64,
    area_m2: f64,
    contact_stiffness_n_m: f64,
    contacts: PlateContacts,
    dt_s: f64,
) -> f64 {
    alpha * area_m2
        / (contact_stiffness_n_m * contacts.count.max(1) as f64 * dt_s + contacts.dashpot_n_s_m)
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
        contacts: PlateContacts,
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
        contacts: PlateContacts,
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
        contacts: PlateContacts,
        dt_s: f64,
    ) -> f64 {
        let p = self.proportional_m_s(measured_stress_pa, area_m2, contacts, dt_s);
        if contacts.count > 0 {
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

    /// A servo holding 51 kPa with α = 0.5.
    pub(super) fn servo_51kpa(stiffness_n_m: f64, max_speed_m_s: f64, beta: f64) -> ServoPlate {
        ServoPlate {
            target_stress_pa: 51e3,
            alpha: 0.5,
            max_speed_m_s,
            contact_stiffness_n_m: stiffness_n_m,
            integral_fraction: beta,
            integral_m_s: 0.0,
        }
    }
    #[test]
    fn gain_bound_corrects_alpha_of_the_error_per_step() {
        let (a, k, n, dt) = (0.09, 5e7, 40, 2e-6);
        let g = servo_gain_bound(0.5, a, k, PlateContacts::elastic(n), dt);
        // Stress change in one step at this gain, per unit error:
        let dsigma = k * n as f64 * g * dt / a;
        assert!((dsigma - 0.5).abs() < 1e-12);
        // No contacts counts as one.
        assert_eq!(
            servo_gain_bound(0.5, a, k, PlateContacts::elastic(0), dt),
            servo_gain_bound(0.5, a, k, PlateContacts::elastic(1), dt)
        );
    }
    #[test]
    fn velocity_sign_and_cap() {
        let s = servo_51kpa(5e7, 0.1, 0.0);
        // Too little stress: the plate moves down, at most at the cap.
        let v = s.velocity_m_s(0.0, 0.09, PlateContacts::elastic(0), 1e-6);
        assert_eq!(v, -0.1);
        // Too much: up.
        assert!(s.velocity_m_s(52e3, 0.09, PlateContacts::elastic(50), 1e-6) > 0.0);
        assert_eq!(
            s.velocity_m_s(51e3, 0.09, PlateContacts::elastic(50), 1e-6),
            0.0
        );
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
            let mut s = tests::servo_51kpa(k, 1.0, beta);
            let (mut plate, mut rest) = (-51e3 * area / (k * n as f64), 0.0);
            let mut sigma = 0.0;
            for _ in 0..20_000 {
                sigma = (rest - plate).max(0.0) * k * n as f64 / area;
                plate += s.pi_velocity_m_s(sigma, area, PlateContacts::elastic(n), dt) * dt;
                rest += rise * dt;
            }
            sigma
        };
        let lag = rise / servo_gain_bound(0.5, area, k, PlateContacts::elastic(n), dt);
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

#[cfg(test)]
mod dashpot_tests {
    use super::*;

    /// A plate on a bed of spring–dashpot contacts (ζ = 0.3, body mass 0.2 kg, the PFC values
    /// of the quick box): the dashpot force C·v answers the plate's own speed at once. A gain
    /// bounded from the stiffness alone feeds that back with b = G·C/A ≈ 1.9 > 1 and the
    /// stress swings without end; the bound that counts C settles on the target.
    #[test]
    fn gain_bound_with_dashpots_keeps_the_servo_stable() {
        let (area, k, n, dt, mass, zeta) = (0.01, 5.2e7f64, 20usize, 1e-5, 0.2, 0.3);
        let c = 2.0 * zeta * (mass * k).sqrt();
        let bed = PlateContacts {
            count: n,
            dashpot_n_s_m: n as f64 * c,
        };
        let run = |seen: PlateContacts| {
            let mut s = tests::servo_51kpa(k, 1.0, 0.01);
            let (mut plate, mut v, mut worst) = (0.0f64, 0.0f64, 0.0f64);
            for step in 0..20_000 {
                let spring = (-plate).max(0.0) * k * n as f64;
                let dashpot = if plate < 0.0 { -c * n as f64 * v } else { 0.0 };
                let sigma = (spring + dashpot).max(0.0) / area;
                v = s.pi_velocity_m_s(sigma, area, seen, dt);
                plate += v * dt;
                if step >= 19_000 {
                    worst = worst.max((sigma - 51e3).abs());
                }
            }
            worst
        };
        let b = servo_gain_bound(0.5, area, k, PlateContacts::elastic(n), dt) * n as f64 * c / area;
        assert!(
            b > 1.0,
            "the case must be one the old bound gets wrong: b = {b}"
        );
        let stiffness_only = run(PlateContacts::elastic(n));
        assert!(
            stiffness_only > 0.5 * 51e3,
            "stiffness-only bound: {stiffness_only} Pa"
        );
        let with_dashpots = run(bed);
        assert!(
            with_dashpots < 1e-3 * 51e3,
            "bound with dashpots: {with_dashpots} Pa"
        );
        // Without dashpots the bound is PFC's, to the bit.
        assert_eq!(
            servo_gain_bound(0.5, area, k, PlateContacts::elastic(n), dt),
            0.5 * area / (k * n as f64 * dt)
        );
    }
}
