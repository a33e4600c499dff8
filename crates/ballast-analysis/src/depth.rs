//! Mean contact force against depth below the top of the specimen.

use serde::{Deserialize, Serialize};

use crate::state::State;

/// One depth bin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DepthBin {
    /// Top of the bin, depth below the specimen top, m.
    pub depth_from_m: f64,
    /// Bottom of the bin, m.
    pub depth_to_m: f64,
    /// Body–body contacts whose point lies in the bin.
    pub contacts: usize,
    /// Their mean force magnitude |fn·n + ft|, N (0 when empty).
    pub mean_force_n: f64,
}

/// Mean contact force in bins of `bin_m` (10 mm in the papers) of depth below the highest
/// contact point or body centre of the state. Empty when there is no body–body contact.
pub fn depth_profile(state: &State, bin_m: f64) -> Vec<DepthBin> {
    let bin_m = if bin_m.is_finite() && bin_m > 0.0 {
        bin_m
    } else {
        0.01
    };
    let top = state
        .contacts
        .iter()
        .map(|c| c.point_m.z)
        .chain(state.bodies.iter().map(|b| b.position_m.z))
        .fold(f64::NEG_INFINITY, f64::max);
    let points: Vec<(f64, f64)> = state
        .body_contacts()
        .map(|c| ((top - c.point_m.z).max(0.0), c.force_n().norm()))
        .collect();
    let Some(deepest) = points.iter().map(|p| p.0).reduce(f64::max) else {
        return Vec::new();
    };
    let nbins = ((deepest / bin_m).floor() as usize + 1).min(100_000);
    let mut count = vec![0usize; nbins];
    let mut sum = vec![0.0; nbins];
    for (d, f) in points {
        let k = ((d / bin_m) as usize).min(nbins - 1);
        count[k] += 1;
        sum[k] += f;
    }
    (0..nbins)
        .map(|k| DepthBin {
            depth_from_m: k as f64 * bin_m,
            depth_to_m: (k + 1) as f64 * bin_m,
            contacts: count[k],
            mean_force_n: if count[k] > 0 {
                sum[k] / count[k] as f64
            } else {
                0.0
            },
        })
        .collect()
}
