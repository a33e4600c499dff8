//! Strength envelope over several runs: τp/σc = a·(σn/σc)^b (seed 004, Eq. 5), σc the
//! uniaxial compressive strength of the parent rock (130 MPa in seed 004).

use serde::{Deserialize, Serialize};

use crate::fit::{fit_power_law, PowerLaw};

/// σc used by seed 004 for moderately weathered igneous rock, Pa.
pub const DEFAULT_SIGMA_C_PA: f64 = 130.0e6;

/// Peak strength of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EnvelopePoint {
    /// Name of the run.
    pub run: String,
    /// Normal stress at the peak, Pa.
    pub normal_stress_pa: f64,
    /// Peak shear stress, Pa.
    pub peak_shear_stress_pa: f64,
}

/// Fitted envelope.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StrengthEnvelope {
    /// σc, Pa.
    pub sigma_c_pa: f64,
    /// Factor a.
    pub a: f64,
    /// Exponent b.
    pub b: f64,
    /// R² of τp/σc.
    pub r_squared: f64,
    /// The runs.
    pub points: Vec<EnvelopePoint>,
}

impl StrengthEnvelope {
    /// Peak shear stress the envelope gives at `normal_stress_pa`, Pa.
    pub fn peak_shear_stress_pa(&self, normal_stress_pa: f64) -> f64 {
        self.sigma_c_pa * self.a * (normal_stress_pa / self.sigma_c_pa).powf(self.b)
    }
}

/// Fit the envelope; `None` with fewer than two runs at distinct positive normal stresses.
pub fn fit_envelope(points: Vec<EnvelopePoint>, sigma_c_pa: f64) -> Option<StrengthEnvelope> {
    if !(sigma_c_pa > 0.0 && sigma_c_pa.is_finite()) {
        return None;
    }
    let x: Vec<f64> = points
        .iter()
        .map(|p| p.normal_stress_pa / sigma_c_pa)
        .collect();
    let y: Vec<f64> = points
        .iter()
        .map(|p| p.peak_shear_stress_pa / sigma_c_pa)
        .collect();
    let PowerLaw { a, b, r_squared } = fit_power_law(&x, &y)?;
    Some(StrengthEnvelope {
        sigma_c_pa,
        a,
        b,
        r_squared,
        points,
    })
}
