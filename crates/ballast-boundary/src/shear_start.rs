//! A smooth start of shearing: the moving half accelerates uniformly from rest to the shear
//! velocity over a set shear displacement.
//!
//! Why: a box half set moving at v in one step hits the particles it carries as a rigid wall
//! would. The compression wave it sends into the specimen carries a stress of about ρ·c·v
//! (ρ the bulk density, c = d·√(k_n/m) the wave speed of the packing), for ballast at 0.2 m/s
//! several times σn, and it scales with v, so a rate check would compare two different
//! shocks. A laboratory box starts from rest under a motor; accelerating over a start
//! displacement δ_s at a = v²/(2δ_s) leaves only the rigid inertia of the half, ρ·h·a, which
//! is small once δ_s is a millimetre or so.

/// Velocity of the moving half at shear displacement `displacement_m` when it accelerates
/// uniformly from rest to `full_m_s` over `start_m` (0: at full speed from the first step),
/// for a step of `dt_s`.
///
/// Stepped at a = v²/(2δ_s), the half moves at u_k = a·Δt·(k + 1) in step k, having covered
/// δ_k = a·Δt²·k(k + 1)/2, so u_k² = 2a·δ_k + a·Δt·u_k: the velocity is the positive root of
/// that, read from the displacement alone (a restart needs no other state). It never exceeds
/// `full_m_s` and reaches it within a step of δ = δ_s.
pub fn shear_start_velocity_m_s(
    full_m_s: f64,
    start_m: f64,
    displacement_m: f64,
    dt_s: f64,
) -> f64 {
    if start_m <= 0.0 {
        return full_m_s;
    }
    let v = full_m_s.abs();
    let a = v * v / (2.0 * start_m);
    let b = a * dt_s;
    let ramp = 0.5 * (b + (b * b + 8.0 * a * displacement_m.abs()).sqrt());
    ramp.min(v).copysign(full_m_s)
}

#[cfg(test)]
mod tests {
    use super::shear_start_velocity_m_s as start;

    #[test]
    fn without_a_start_the_half_moves_at_full_speed_at_once() {
        assert_eq!(start(0.2, 0.0, 0.0, 1e-6), 0.2);
        assert_eq!(start(-0.2, 0.0, 0.0, 1e-6), -0.2);
    }

    /// Stepped as the test steps it (displacement += v·Δt), the half accelerates at
    /// a = v²/(2δ_s): it reaches v after a time 2δ_s/v, within a step, having covered δ_s
    /// to within one step's travel, and never goes faster than v.
    #[test]
    fn the_half_accelerates_uniformly_over_the_start_displacement() {
        let (v, start_m, dt) = (0.2, 1e-3, 1e-6);
        let a = v * v / (2.0 * start_m);
        let (mut x, mut t, mut last) = (0.0, 0.0, 0.0);
        let mut reached = None;
        for _ in 0..20_000 {
            let u = start(v, start_m, x, dt);
            assert!(u > 0.0 && u <= v && u >= last, "{u} after {last}");
            if reached.is_none() && u == v {
                reached = Some((t, x));
            }
            // a·(t + Δt): uniform acceleration, to round-off
            if reached.is_none() {
                assert!((u - a * (t + dt)).abs() < 1e-9 * v, "{u} at {t}");
            }
            last = u;
            x += u * dt;
            t += dt;
        }
        let (t_full, x_full) = reached.expect("full speed reached");
        assert!((t_full - 2.0 * start_m / v).abs() <= 2.0 * dt, "{t_full}");
        assert!((x_full - start_m).abs() <= 2.0 * v * dt, "{x_full}");
        // Backwards (the upper half at −v) is the mirror image.
        assert_eq!(start(-v, start_m, -5e-4, dt), -start(v, start_m, 5e-4, dt));
    }
}
