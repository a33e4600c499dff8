//! What a direct-shear curve says: peak and residual strength, dilation, peak dilatancy angle
//! and the stress–dilatancy relation with its second-order polynomial (seed 004).
//!
//! Sign convention of `curve.csv`: vertical strain positive = dilation. With ε_v positive in
//! compression (the papers' convention) the dilatancy angle is ψ = atan(−dε_v/dε_s) and the
//! dilatancy ratio 1 − dε_v/dε_s; written with the curve's dilation-positive strain ε_d = −ε_v
//! these are ψ = atan(dε_d/dε_s) and 1 + dε_d/dε_s.

use ballast_core::{CurvePoint, DataError};
use serde::{Deserialize, Serialize};

use crate::fit::{fit_polynomial, Polynomial};

/// How curves are read.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CurveOptions {
    /// Width of the shear-strain window of the local slope dε/dε_s, % strain.
    pub slope_window_percent: f64,
    /// Residual strength = mean shear stress over this last fraction of the shear-strain range.
    pub residual_fraction: f64,
}

impl Default for CurveOptions {
    fn default() -> Self {
        Self {
            slope_window_percent: 1.0,
            residual_fraction: 0.1,
        }
    }
}

/// One point of the stress–dilatancy relation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DilatancyPoint {
    /// Shear strain, %.
    pub shear_strain_percent: f64,
    /// Dilation rate dε_d/dε_s (dilation positive).
    pub dilation_rate: f64,
    /// Dilatancy ratio 1 − dε_v/dε_s = 1 + dε_d/dε_s.
    pub dilatancy_ratio: f64,
    /// Stress ratio τ/σn.
    pub stress_ratio: f64,
    /// Dilatancy angle ψ = atan(dε_d/dε_s), degrees.
    pub dilatancy_angle_deg: f64,
}

/// Summary of one curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurveAnalysis {
    /// Points of the curve.
    pub points: usize,
    /// Peak shear stress τp, kPa.
    pub peak_shear_stress_kpa: f64,
    /// Shear strain at the peak, %.
    pub shear_strain_at_peak_percent: f64,
    /// Normal stress at the peak, kPa.
    pub normal_stress_at_peak_kpa: f64,
    /// τp/σn at the peak.
    pub peak_stress_ratio: f64,
    /// Residual shear stress (mean over the end of the test), kPa.
    pub residual_shear_stress_kpa: f64,
    /// Residual τ/σn.
    pub residual_stress_ratio: f64,
    /// Largest vertical strain (dilation), %.
    pub max_dilation_percent: f64,
    /// Largest compression (−min vertical strain, ≥ 0), %.
    pub max_compression_percent: f64,
    /// Peak dilatancy angle ψ_max, degrees.
    pub peak_dilatancy_angle_deg: f64,
    /// Shear strain where ψ is largest, %.
    pub shear_strain_at_peak_dilatancy_percent: f64,
    /// Second-order fit τ/σn = c0 + c1·D + c2·D² of the stress ratio against the dilatancy
    /// ratio D (None with fewer than 3 usable points).
    pub stress_dilatancy_fit: Option<Polynomial>,
    /// The stress–dilatancy points.
    pub stress_dilatancy: Vec<DilatancyPoint>,
}

/// Slope of y against x by least squares over the points with x within ±half of `x[k]`.
fn local_slope(x: &[f64], y: &[f64], k: usize, half: f64) -> Option<f64> {
    // a hair of slack so that a window meant to be symmetric on a regular grid stays so
    let reach = half * (1.0 + 1e-9);
    let idx: Vec<usize> = (0..x.len())
        .filter(|&i| (x[i] - x[k]).abs() <= reach)
        .collect();
    let n = idx.len() as f64;
    if idx.len() < 2 {
        return None;
    }
    let mx = idx.iter().map(|&i| x[i]).sum::<f64>() / n;
    let my = idx.iter().map(|&i| y[i]).sum::<f64>() / n;
    let sxx: f64 = idx.iter().map(|&i| (x[i] - mx).powi(2)).sum();
    let sxy: f64 = idx.iter().map(|&i| (x[i] - mx) * (y[i] - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

/// Analyse a curve read from `file` (named in errors).
pub fn analyze_curve(
    points: &[CurvePoint],
    options: &CurveOptions,
    file: &std::path::Path,
) -> Result<CurveAnalysis, DataError> {
    if points.len() < 3 {
        return Err(DataError::in_file(
            file,
            format!("a curve needs at least 3 points, found {}", points.len()),
        ));
    }
    let peak = points
        .iter()
        .max_by(|a, b| a.shear_stress_kpa.total_cmp(&b.shear_stress_kpa))
        .copied()
        .unwrap_or_default();
    let ratio = |p: &CurvePoint| {
        if p.normal_stress_kpa > 0.0 {
            p.shear_stress_kpa / p.normal_stress_kpa
        } else {
            f64::NAN
        }
    };
    let es: Vec<f64> = points.iter().map(|p| p.shear_strain_percent).collect();
    let ed: Vec<f64> = points.iter().map(|p| p.vertical_strain_percent).collect();
    let (emin, emax) = es
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &e| {
            (lo.min(e), hi.max(e))
        });
    let cut = emax - options.residual_fraction.clamp(0.0, 1.0) * (emax - emin);
    let tail: Vec<&CurvePoint> = points
        .iter()
        .filter(|p| p.shear_strain_percent >= cut)
        .collect();
    let mean =
        |f: &dyn Fn(&CurvePoint) -> f64| tail.iter().map(|p| f(p)).sum::<f64>() / tail.len() as f64;
    let residual_tau = mean(&|p| p.shear_stress_kpa);
    let residual_sigma = mean(&|p| p.normal_stress_kpa);
    let half = 0.5 * options.slope_window_percent.max(0.0);
    let mut dil = Vec::new();
    for (k, p) in points.iter().enumerate() {
        if p.shear_strain_percent <= emin || p.normal_stress_kpa <= 0.0 {
            continue;
        }
        let Some(rate) = local_slope(&es, &ed, k, half) else {
            continue;
        };
        dil.push(DilatancyPoint {
            shear_strain_percent: p.shear_strain_percent,
            dilation_rate: rate,
            dilatancy_ratio: 1.0 + rate,
            stress_ratio: ratio(p),
            dilatancy_angle_deg: rate.atan().to_degrees(),
        });
    }
    let best = dil
        .iter()
        .max_by(|a, b| a.dilatancy_angle_deg.total_cmp(&b.dilatancy_angle_deg));
    let xs: Vec<f64> = dil.iter().map(|d| d.dilatancy_ratio).collect();
    let ys: Vec<f64> = dil.iter().map(|d| d.stress_ratio).collect();
    Ok(CurveAnalysis {
        points: points.len(),
        peak_shear_stress_kpa: peak.shear_stress_kpa,
        shear_strain_at_peak_percent: peak.shear_strain_percent,
        normal_stress_at_peak_kpa: peak.normal_stress_kpa,
        peak_stress_ratio: ratio(&peak),
        residual_shear_stress_kpa: residual_tau,
        residual_stress_ratio: if residual_sigma > 0.0 {
            residual_tau / residual_sigma
        } else {
            f64::NAN
        },
        max_dilation_percent: ed.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        max_compression_percent: (-ed.iter().copied().fold(f64::INFINITY, f64::min)).max(0.0),
        peak_dilatancy_angle_deg: best.map_or(f64::NAN, |b| b.dilatancy_angle_deg),
        shear_strain_at_peak_dilatancy_percent: best.map_or(f64::NAN, |b| b.shear_strain_percent),
        stress_dilatancy_fit: fit_polynomial(&xs, &ys, 2),
        stress_dilatancy: dil,
    })
}

/// Shear stress ratio τ/σn of the curve at `shear_displacement_mm` (linear interpolation;
/// clamped to the ends). `None` for an empty curve or σn ≤ 0 there.
pub fn stress_ratio_at(points: &[CurvePoint], shear_displacement_mm: f64) -> Option<f64> {
    let first = points.first()?;
    let mut prev = first;
    let mut value = (first.shear_stress_kpa, first.normal_stress_kpa);
    for p in points {
        if p.shear_displacement_mm >= shear_displacement_mm {
            let dx = p.shear_displacement_mm - prev.shear_displacement_mm;
            let t = if dx > 0.0 {
                ((shear_displacement_mm - prev.shear_displacement_mm) / dx).clamp(0.0, 1.0)
            } else {
                1.0
            };
            let lerp = |a: f64, b: f64| a + t * (b - a);
            value = (
                lerp(prev.shear_stress_kpa, p.shear_stress_kpa),
                lerp(prev.normal_stress_kpa, p.normal_stress_kpa),
            );
            break;
        }
        prev = p;
        value = (p.shear_stress_kpa, p.normal_stress_kpa);
    }
    (value.1 > 0.0).then(|| value.0 / value.1)
}
