//! Particle kinematics between two states: accumulated rotation, displacement and velocity
//! fields in a vertical section, and the location of the shear band.

use ballast_core::{BodyRecord, Quat, Vec3};
use nalgebra::Quaternion;
use serde::{Deserialize, Serialize};

use crate::state::State;

/// Angle of the rotation taking orientation `q1` to `q2` (both `[w, x, y, z]`), degrees in
/// [0, 180]: the angle of q2·q1⁻¹. `None` for a zero quaternion.
pub fn relative_rotation_deg(q1: [f64; 4], q2: [f64; 4]) -> Option<f64> {
    let unit = |q: [f64; 4]| {
        let q = Quaternion::new(q[0], q[1], q[2], q[3]);
        (q.norm() > 1e-12 && q.norm().is_finite()).then(|| Quat::from_quaternion(q))
    };
    let r = unit(q2)? * unit(q1)?.inverse();
    Some(2.0 * r.vector().norm().atan2(r.scalar().abs()).to_degrees())
}

/// One bin of a histogram.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HistogramBin {
    /// Lower edge.
    pub from: f64,
    /// Upper edge.
    pub to: f64,
    /// Items in [from, to).
    pub count: usize,
}

/// Rotation of each body between two states, with its statistics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RotationStats {
    /// Bodies found in both states.
    pub bodies: usize,
    /// Mean rotation, degrees.
    pub mean_deg: f64,
    /// Standard deviation, degrees.
    pub std_deg: f64,
    /// Largest rotation, degrees.
    pub max_deg: f64,
    /// Histogram of rotation angles, edges in degrees.
    pub histogram: Vec<HistogramBin>,
}

/// Rotations of the ballast bodies (sphere or clump) of `later` since `earlier`, matched by id,
/// binned by `bin_deg`. `None` when no ballast body is in both.
pub fn rotation_stats(earlier: &State, later: &State, bin_deg: f64) -> Option<RotationStats> {
    let angles: Vec<f64> = later
        .bodies
        .iter()
        .filter(|b| b.kind.is_ballast())
        .filter_map(|b| relative_rotation_deg(earlier.body(b.id)?.orientation, b.orientation))
        .collect();
    if angles.is_empty() {
        return None;
    }
    let n = angles.len() as f64;
    let mean = angles.iter().sum::<f64>() / n;
    let var = angles.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / n;
    let max = angles.iter().copied().fold(0.0, f64::max);
    let bin = if bin_deg.is_finite() && bin_deg > 0.0 {
        bin_deg
    } else {
        1.0
    };
    let nbins = ((max / bin).floor() as usize + 1).min(100_000);
    let mut histogram: Vec<HistogramBin> = (0..nbins)
        .map(|k| HistogramBin {
            from: k as f64 * bin,
            to: (k + 1) as f64 * bin,
            count: 0,
        })
        .collect();
    for a in &angles {
        histogram[((a / bin) as usize).min(nbins - 1)].count += 1;
    }
    Some(RotationStats {
        bodies: angles.len(),
        mean_deg: mean,
        std_deg: var.sqrt(),
        max_deg: max,
        histogram,
    })
}

/// A ballast body in the vertical section.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SectionPoint {
    /// Body id.
    pub id: usize,
    /// Position in the later state, m.
    pub x_m: f64,
    /// m.
    pub z_m: f64,
    /// Displacement since the earlier state, m (0 without one).
    pub ux_m: f64,
    /// m.
    pub uz_m: f64,
    /// Velocity in the later state, m/s.
    pub vx_m_s: f64,
    /// m/s.
    pub vz_m_s: f64,
}

/// The ballast bodies whose centre lies within `half_thickness_m` of the mid-plane y = mean y
/// of the ballast, with their displacement since `earlier` (when given) and their velocity.
pub fn vertical_section(
    earlier: Option<&State>,
    later: &State,
    half_thickness_m: f64,
) -> Vec<SectionPoint> {
    let ballast: Vec<&BodyRecord> = later
        .bodies
        .iter()
        .filter(|b| b.kind.is_ballast())
        .collect();
    if ballast.is_empty() {
        return Vec::new();
    }
    let y_mid = ballast.iter().map(|b| b.position_m.y).sum::<f64>() / ballast.len() as f64;
    ballast
        .into_iter()
        .filter(|b| (b.position_m.y - y_mid).abs() <= half_thickness_m)
        .map(|b| {
            let u = displacement(earlier, b);
            SectionPoint {
                id: b.id,
                x_m: b.position_m.x,
                z_m: b.position_m.z,
                ux_m: u.x,
                uz_m: u.z,
                vx_m_s: b.velocity_m_s.x,
                vz_m_s: b.velocity_m_s.z,
            }
        })
        .collect()
}

fn displacement(earlier: Option<&State>, b: &BodyRecord) -> Vec3 {
    earlier
        .and_then(|e| e.body(b.id))
        .map_or(Vec3::zeros(), |p| b.position_m - p.position_m)
}

/// Where the horizontal motion changes fastest with height.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShearBand {
    /// Height of the band centre, m.
    pub z_m: f64,
    /// Height range where the gradient is at least half its largest value, m.
    pub thickness_m: f64,
    /// Largest |d(ux)/dz| (displacement, 1) or |d(vx)/dz| (velocity, 1/s).
    pub max_gradient: f64,
    /// "displacement" or "velocity".
    pub field: String,
}

/// Shear band from the ballast bodies of `later`: layers of `layer_m` in z, mean x-displacement
/// since `earlier` per layer (or mean x-velocity without `earlier`), and the steepest change
/// between neighbouring layers. `None` with fewer than two occupied layers.
pub fn shear_band(earlier: Option<&State>, later: &State, layer_m: f64) -> Option<ShearBand> {
    let layer_m = if layer_m.is_finite() && layer_m > 0.0 {
        layer_m
    } else {
        0.02
    };
    let samples: Vec<(f64, f64)> = later
        .bodies
        .iter()
        .filter(|b| b.kind.is_ballast())
        .filter_map(|b| match earlier {
            Some(e) => e
                .body(b.id)
                .map(|p| (b.position_m.z, b.position_m.x - p.position_m.x)),
            None => Some((b.position_m.z, b.velocity_m_s.x)),
        })
        .collect();
    let z0 = samples.iter().map(|s| s.0).reduce(f64::min)?;
    let mut layers: std::collections::BTreeMap<usize, (f64, f64, usize)> = Default::default();
    for (z, u) in samples {
        let e = layers.entry(((z - z0) / layer_m) as usize).or_default();
        e.0 += z;
        e.1 += u;
        e.2 += 1;
    }
    let means: Vec<(f64, f64)> = layers
        .values()
        .map(|&(z, u, n)| (z / n as f64, u / n as f64))
        .collect();
    if means.len() < 2 {
        return None;
    }
    let grads: Vec<(f64, f64, f64)> = means
        .windows(2)
        .map(|w| {
            let g = ((w[1].1 - w[0].1) / (w[1].0 - w[0].0)).abs();
            (w[0].0, w[1].0, if g.is_finite() { g } else { 0.0 })
        })
        .collect();
    let (kmax, &(lo, hi, gmax)) = grads
        .iter()
        .enumerate()
        .max_by(|a, b| a.1 .2.total_cmp(&b.1 .2))?;
    let (mut first, mut last) = (kmax, kmax);
    while first > 0 && grads[first - 1].2 >= 0.5 * gmax {
        first -= 1;
    }
    while last + 1 < grads.len() && grads[last + 1].2 >= 0.5 * gmax {
        last += 1;
    }
    Some(ShearBand {
        z_m: 0.5 * (lo + hi),
        thickness_m: grads[last].1 - grads[first].0,
        max_gradient: gmax,
        field: if earlier.is_some() {
            "displacement"
        } else {
            "velocity"
        }
        .into(),
    })
}
