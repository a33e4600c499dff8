//! Second-order Fourier (Rothenburg–Bathurst) fits of contact orientation and contact forces
//! in the x–z plane, and the stress–force–fabric relation.
//!
//! - orientation: E(θ) = (1/2π)[1 + a cos 2(θ − θr)] (seed 003, Eq. 13);
//! - mean normal force by direction: f̄n(θ) = f0 [1 + a_n cos 2(θ − θn)];
//! - mean shear force by direction: f̄t(θ) = −f0 a_t sin 2(θ − θt);
//! - stress–force–fabric: τ/σ ≈ (a + a_n + a_t)/2 when the three directions coincide.

use serde::{Deserialize, Serialize};

use crate::fit::least_squares;
use crate::polar::{PlanarContact, PolarHistogram};
use crate::tensors::fold_deg;

/// Fit of the orientation distribution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrientationFit {
    /// Anisotropy coefficient a.
    pub a: f64,
    /// Major direction of contact orientation θr, degrees in [0, 180).
    pub theta_r_deg: f64,
    /// Root-mean-square misfit over the bins of 2π·E(θ) (relative to the isotropic density).
    pub residual: f64,
}

/// Least-squares fit of E(θ) to a polar histogram. Each bin's share is modelled exactly as the
/// integral of the folded density over the bin, (1/π)∫[1 + A cos 2θ + B sin 2θ] dθ with
/// A = a cos 2θr, B = a sin 2θr, so the bin width does not bias a. `None` without contacts.
pub fn fit_orientation(h: &PolarHistogram) -> Option<OrientationFit> {
    if h.contacts == 0 || h.bins.is_empty() {
        return None;
    }
    let pi = std::f64::consts::PI;
    let mut rows = Vec::with_capacity(h.bins.len());
    let mut rhs = Vec::with_capacity(h.bins.len());
    for b in &h.bins {
        let (lo, hi) = (b.from_deg.to_radians(), b.to_deg.to_radians());
        let ic = ((2.0 * hi).sin() - (2.0 * lo).sin()) / 2.0;
        let is = ((2.0 * lo).cos() - (2.0 * hi).cos()) / 2.0;
        rows.push(vec![ic / pi, is / pi]);
        rhs.push(b.fraction - (hi - lo) / pi);
    }
    let p = least_squares(&rows, &rhs)?;
    let (ca, cb) = (p[0], p[1]);
    let a = ca.hypot(cb);
    let theta_r = 0.5 * cb.atan2(ca);
    let mut ss = 0.0;
    for (b, row) in h.bins.iter().zip(&rows) {
        let w = (b.to_deg - b.from_deg).to_radians();
        let fit_share = w / pi + row[0] * ca + row[1] * cb;
        // 2πE = 2π·share/(2w) = π·share/w
        let d = pi * (b.fraction - fit_share) / w;
        ss += d * d;
    }
    Some(OrientationFit {
        a,
        theta_r_deg: fold_deg(theta_r.to_degrees()),
        residual: (ss / h.bins.len() as f64).sqrt(),
    })
}

/// Fit of the directional mean normal and shear forces.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ForceFit {
    /// Average normal force over directions f0, N.
    pub mean_normal_force_n: f64,
    /// Normal force anisotropy a_n.
    pub a_n: f64,
    /// Its major direction θn, degrees in [0, 180).
    pub theta_n_deg: f64,
    /// Shear force anisotropy a_t.
    pub a_t: f64,
    /// Its major direction θt, degrees in [0, 180).
    pub theta_t_deg: f64,
}

/// Least-squares fit, over the individual contacts, of f̄n(θ) = f0 + P cos 2θ + Q sin 2θ and
/// f̄t(θ) = U cos 2θ + V sin 2θ; then a_n = √(P²+Q²)/f0, θn = ½·atan2(Q, P),
/// a_t = √(U²+V²)/f0, θt = ½·atan2(U, −V). Fitting contact by contact estimates the
/// directional mean without a bias from how many contacts each direction holds.
/// `None` with fewer than 3 contacts or f0 ≤ 0.
pub fn fit_forces(contacts: &[PlanarContact]) -> Option<ForceFit> {
    if contacts.len() < 3 {
        return None;
    }
    let basis = |t: f64| ((2.0 * t).cos(), (2.0 * t).sin());
    let rows_n: Vec<Vec<f64>> = contacts
        .iter()
        .map(|c| {
            let (c2, s2) = basis(c.theta_rad);
            vec![1.0, c2, s2]
        })
        .collect();
    let fnv: Vec<f64> = contacts.iter().map(|c| c.normal_force_n).collect();
    let pn = least_squares(&rows_n, &fnv)?;
    let f0 = pn[0];
    if f0.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let rows_t: Vec<Vec<f64>> = rows_n.iter().map(|r| vec![r[1], r[2]]).collect();
    let ftv: Vec<f64> = contacts.iter().map(|c| c.shear_force_n).collect();
    let pt = least_squares(&rows_t, &ftv)?;
    Some(ForceFit {
        mean_normal_force_n: f0,
        a_n: pn[1].hypot(pn[2]) / f0,
        theta_n_deg: fold_deg((0.5 * pn[2].atan2(pn[1])).to_degrees()),
        a_t: pt[0].hypot(pt[1]) / f0,
        theta_t_deg: fold_deg((0.5 * pt[0].atan2(-pt[1])).to_degrees()),
    })
}

/// Stress ratio predicted by the stress–force–fabric relation, (a + a_n + a_t)/2.
pub fn predicted_stress_ratio(a: f64, a_n: f64, a_t: f64) -> f64 {
    0.5 * (a + a_n + a_t)
}
