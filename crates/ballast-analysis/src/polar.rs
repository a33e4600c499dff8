//! Polar histogram of contact orientations in the x–z plane (the shear plane of the box).
//!
//! A normal is projected on the x–z plane and its angle θ is measured from +x towards +z, then
//! folded to [0°, 180°) since n and −n describe the same contact.

use ballast_core::{ContactRecord, Vec3};
use serde::{Deserialize, Serialize};

/// Angle of `n` projected on the x–z plane, from +x towards +z, radians in (−π, π]; `None` when
/// the normal is (numerically) along y.
pub fn xz_angle_rad(n: &Vec3) -> Option<f64> {
    (n.x.hypot(n.z) > 1e-9).then(|| n.z.atan2(n.x))
}

/// Fold an angle to [0, π).
pub fn fold_rad(theta: f64) -> f64 {
    let r = theta.rem_euclid(std::f64::consts::PI);
    if r >= std::f64::consts::PI {
        0.0
    } else {
        r
    }
}

/// Unit tangent of direction θ in the x–z plane: n rotated by +90° (from +x towards +z).
pub fn xz_tangent(theta: f64) -> Vec3 {
    Vec3::new(-theta.sin(), 0.0, theta.cos())
}

/// One contact seen in the x–z plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarContact {
    /// Folded orientation, radians in [0, π).
    pub theta_rad: f64,
    /// Normal force, N.
    pub normal_force_n: f64,
    /// Signed shear force along the in-plane tangent, N. It does not depend on which body is
    /// called i: swapping i and j flips both the tangential force and the tangent.
    pub shear_force_n: f64,
}

/// Project a contact on the x–z plane (`None` when its normal is along y).
pub fn planar_contact(c: &ContactRecord) -> Option<PlanarContact> {
    let theta = xz_angle_rad(&c.normal)?;
    Some(PlanarContact {
        theta_rad: fold_rad(theta),
        normal_force_n: c.normal_force_n,
        shear_force_n: c.tangential_force_n.dot(&xz_tangent(theta)),
    })
}

/// One angular bin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PolarBin {
    /// Lower edge, degrees.
    pub from_deg: f64,
    /// Upper edge, degrees.
    pub to_deg: f64,
    /// Contacts whose folded orientation falls in the bin.
    pub contacts: usize,
    /// contacts / all contacts.
    pub fraction: f64,
    /// Density over the full circle, E(θ) of seed 003 Eq. 13 (∫₀^{2π} E dθ = 1), 1/rad:
    /// fraction / (2·bin width).
    pub density_per_rad: f64,
    /// Mean normal force of the bin's contacts, N (0 when empty).
    pub mean_normal_force_n: f64,
    /// Mean signed shear force of the bin's contacts, N (0 when empty).
    pub mean_shear_force_n: f64,
}

/// Polar histogram of contact orientations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PolarHistogram {
    /// Bin width, degrees.
    pub bin_width_deg: f64,
    /// Contacts counted.
    pub contacts: usize,
    /// Bins covering [0°, 180°).
    pub bins: Vec<PolarBin>,
}

/// Histogram of `contacts` with bins of `bin_width_deg` (180 / bin width is rounded to a whole
/// number of bins, at least 2).
pub fn polar_histogram(contacts: &[PlanarContact], bin_width_deg: f64) -> PolarHistogram {
    let nbins = if bin_width_deg.is_finite() && bin_width_deg > 0.0 {
        ((180.0 / bin_width_deg).round() as usize).clamp(2, 3600)
    } else {
        18
    };
    let w = 180.0 / nbins as f64;
    let mut count = vec![0usize; nbins];
    let mut fn_sum = vec![0.0; nbins];
    let mut ft_sum = vec![0.0; nbins];
    for c in contacts {
        let k = ((c.theta_rad.to_degrees() / w) as usize).min(nbins - 1);
        count[k] += 1;
        fn_sum[k] += c.normal_force_n;
        ft_sum[k] += c.shear_force_n;
    }
    let total = contacts.len();
    let bins = (0..nbins)
        .map(|k| {
            let fraction = if total > 0 {
                count[k] as f64 / total as f64
            } else {
                0.0
            };
            let mean = |s: f64| {
                if count[k] > 0 {
                    s / count[k] as f64
                } else {
                    0.0
                }
            };
            PolarBin {
                from_deg: k as f64 * w,
                to_deg: (k + 1) as f64 * w,
                contacts: count[k],
                fraction,
                density_per_rad: fraction / (2.0 * w.to_radians()),
                mean_normal_force_n: mean(fn_sum[k]),
                mean_shear_force_n: mean(ft_sum[k]),
            }
        })
        .collect();
    PolarHistogram {
        bin_width_deg: w,
        contacts: total,
        bins,
    }
}
