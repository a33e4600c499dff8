//! The critical time step of central differences.
//!
//! For one body on one spring the scheme is stable for Δt < 2/ω, ω = √(k/m), and a dashpot of
//! ratio ζ lowers the limit to (2/ω)(√(1+ζ²) − ζ). A contact force off the centre of mass
//! also turns the body: the point it acts on then has the effective mass
//! 1/m_eff = 1/m + ℓ²/I_min (ℓ the lever arm: a sphere's radius, a clump's farthest sphere
//! surface from its centre of mass). The estimate is the smallest over bodies of
//! (2/ω)(√(1+ζ²) − ζ) with ω² = k/m and ω² = k/m_eff, k the largest pair stiffness (normal or
//! shear) and ζ the largest damping ratio the body can meet. For a sphere the rotational
//! branch gives 2·√(m/(3.5k)) ≈ 1.07·√(m/k). A packed body feels several springs at once, so
//! runs use a fraction of it (`safety_factor`, 0.2 is the usual choice); a step of one fifth
//! of 2·√(m/k) for the lightest body is always accepted.
//!
//! The rolling-resistance law adds a rotational stiffness k_s·R̄² per contact; R̄ is at most
//! the sphere's radius (against a wall), so a body that can meet such a contact counts
//! k_θ = k_s·r_max² ([`contact_critical_time_step`]). For a sphere on a wall this lowers the
//! estimate by √(6/3.5) ≈ 1.31.
//!
//! Parallel bonds add stiffness that is always there: a body's bonds add Σ max(k̄n, k̄s)·A to
//! its translational stiffness k (they act at the bond centre, off the centre of mass, so
//! through the same m_eff) and Σ max(k̄n·I, k̄s·J) as a rotational stiffness k_θ, giving
//! ω² = (k + Σk̄A)/m_eff + k_θ/I_min ([`body_critical_time_step`]). Bonds are made after the
//! world is built, so [`crate::World::bond`] lowers the world's critical step and a step then
//! above it is refused (by [`crate::World::step`] and [`crate::World::set_time_step`]).

use ballast_contact::PairParameters;
use ballast_core::Material;

use crate::{Bodies, SolverError, Spheres};

/// How the step is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeStep {
    /// A fixed step, s; refused when above the critical estimate.
    Fixed(f64),
    /// This fraction of the critical estimate.
    SafetyFactor(f64),
}

/// The stiffest contact a material can meet among the materials in use.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ContactStiffnessBound {
    /// Largest normal or shear pair stiffness, N/m.
    pub k_n_m: f64,
    /// Largest shear pair stiffness among pairs that resist rolling (μ_r > 0), N/m; 0 when
    /// none does.
    pub rolling_ks_n_m: f64,
    /// Largest damping ratio.
    pub zeta: f64,
}

/// [`ContactStiffnessBound`] of material `m` among `used` materials.
pub fn largest_pair_stiffness(
    materials: &[Material],
    used: &[bool],
    m: usize,
) -> ContactStiffnessBound {
    materials.iter().zip(used).filter(|(_, &u)| u).fold(
        ContactStiffnessBound::default(),
        |b, (other, _)| {
            let p = PairParameters::combine(&materials[m], other);
            ContactStiffnessBound {
                k_n_m: b.k_n_m.max(p.kn_n_m.max(p.ks_n_m)),
                rolling_ks_n_m: if p.rolling_friction > 0.0 {
                    b.rolling_ks_n_m.max(p.ks_n_m)
                } else {
                    b.rolling_ks_n_m
                },
                zeta: b.zeta.max(p.damping_ratio),
            }
        },
    )
}

/// Critical step of body `b` on its stiffest contact ([`body_critical_time_step`]), with the
/// rolling stiffness k_s·R̄² of the rolling-resistance law (`ballast_contact::laws::rrlinear`)
/// as a rotational stiffness; R̄ is at most the body's largest sphere radius (against a wall).
/// `extra_k_n_m` and `extra_k_rot_n_m_rad` add what bonds hold.
pub fn contact_critical_time_step(
    bodies: &Bodies,
    spheres: &Spheres,
    b: usize,
    bound: &ContactStiffnessBound,
    extra_k_n_m: f64,
    extra_k_rot_n_m_rad: f64,
) -> f64 {
    let rolling = if bound.rolling_ks_n_m > 0.0 {
        let (first, count) = bodies.spheres[b];
        let r = (first..first + count)
            .map(|s| spheres.radius[s as usize])
            .fold(0.0, f64::max);
        bound.rolling_ks_n_m * r * r
    } else {
        0.0
    };
    body_critical_time_step(
        bodies,
        spheres,
        b,
        bound.k_n_m + extra_k_n_m,
        rolling + extra_k_rot_n_m_rad,
        bound.zeta,
    )
}

/// Critical time step estimate, s (infinite when nothing can touch).
pub fn critical_time_step(
    bodies: &Bodies,
    spheres: &Spheres,
    materials: &[Material],
    used: &[bool],
) -> f64 {
    let kmax: Vec<ContactStiffnessBound> = (0..materials.len())
        .map(|m| largest_pair_stiffness(materials, used, m))
        .collect();
    let mut dt = f64::INFINITY;
    for b in 0..bodies.len() {
        let bound = &kmax[bodies.material[b] as usize];
        dt = dt.min(contact_critical_time_step(
            bodies, spheres, b, bound, 0.0, 0.0,
        ));
    }
    dt
}

/// Critical step of body `b` on a translational stiffness `k_n_m` (N/m, acting at its
/// spheres' surfaces) and a rotational stiffness `k_rot_n_m_rad` (N·m/rad), with damping
/// ratio `zeta`: (2/ω)(√(1+ζ²) − ζ), ω² = k/m_eff + k_θ/I_min (infinite when both are zero).
pub fn body_critical_time_step(
    bodies: &Bodies,
    spheres: &Spheres,
    b: usize,
    k_n_m: f64,
    k_rot_n_m_rad: f64,
    zeta: f64,
) -> f64 {
    if k_n_m <= 0.0 && k_rot_n_m_rad <= 0.0 {
        return f64::INFINITY;
    }
    let m = bodies.mass[b];
    let (first, count) = bodies.spheres[b];
    let lever = (first..first + count)
        .map(|s| spheres.offset[s as usize].norm() + spheres.radius[s as usize])
        .fold(0.0, f64::max);
    let i_min = bodies.inertia[b].min();
    let inv_m_eff = 1.0 / m + lever * lever / i_min;
    let omega = (k_n_m * inv_m_eff + k_rot_n_m_rad / i_min).sqrt();
    2.0 / omega * ((1.0 + zeta * zeta).sqrt() - zeta)
}

/// Resolve the requested step against the critical estimate.
pub fn resolve(request: TimeStep, critical_s: f64) -> Result<f64, SolverError> {
    match request {
        TimeStep::Fixed(dt) => {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(SolverError::Setup(format!(
                    "time_step_s must be > 0 (got {dt})"
                )));
            }
            if dt > critical_s {
                return Err(SolverError::TimeStepTooLarge {
                    requested_s: dt,
                    critical_s,
                });
            }
            Ok(dt)
        }
        TimeStep::SafetyFactor(f) => {
            if !(f > 0.0 && f <= 1.0) {
                return Err(SolverError::Setup(format!(
                    "safety_factor must be in (0, 1] (got {f})"
                )));
            }
            if !critical_s.is_finite() {
                return Err(SolverError::Setup(
                    "safety_factor needs at least one body that can touch something; give time_step_s".into(),
                ));
            }
            Ok(f * critical_s)
        }
    }
}
