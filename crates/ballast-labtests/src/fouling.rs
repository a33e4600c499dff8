//! The two models of fouled ballast in the literature, selectable so they can be compared on
//! the same specimen.
//!
//! - [`FoulingModel::Fines`]: fines of a preset (coal, clay) in the voids up to the VCI
//!   (seed 001 "proposed method"; placement in [`crate::fines`]).
//! - [`FoulingModel::ReducedFriction`]: no fines; the ballast–ballast friction is lowered to
//!   stand for the lubrication by the fines (the approach of Huang et al. that seed 001
//!   discusses). The values are seed 001 Table 2's last column, "inter-particle coefficient of
//!   friction of fouled ballast assembly": 0.72 / 0.65 / 0.58 at VCI 20 / 40 / 70 %, with the
//!   fresh ballast's 0.8 of seed 001 Table 1 at VCI 0 (also in SPEC §4).
//!
//! Between the points μ is linear in VCI. Above 70 % the seeds give nothing: μ is held at
//! 0.58 rather than extrapolated. VCI outside [0, 100] % is an error.

use std::fmt;

use crate::vci::FinesPreset;

/// (VCI %, μ of the fouled assembly): seed 001 Table 1 (fresh) and Table 2 (fouled).
pub const FRICTION_BY_VCI: [(f64, f64); 4] = [(0.0, 0.8), (20.0, 0.72), (40.0, 0.65), (70.0, 0.58)];

/// A bad fouling input; the message names the field.
#[derive(Debug, Clone, PartialEq)]
pub struct FoulingError(pub String);

impl fmt::Display for FoulingError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for FoulingError {}

fn check_vci(vci_percent: f64) -> Result<f64, FoulingError> {
    if vci_percent.is_finite() && (0.0..=100.0).contains(&vci_percent) {
        Ok(vci_percent)
    } else {
        Err(FoulingError(format!(
            "vci_percent must be in [0, 100] (got {vci_percent})"
        )))
    }
}

/// Ballast–ballast friction of an assembly fouled to `vci_percent` (seed 001 Tables 1–2):
/// piecewise linear through [`FRICTION_BY_VCI`], 0.58 above 70 %.
pub fn ballast_friction_for_vci(vci_percent: f64) -> Result<f64, FoulingError> {
    let v = check_vci(vci_percent)?;
    let t = &FRICTION_BY_VCI;
    for w in t.windows(2) {
        let ((v0, m0), (v1, m1)) = (w[0], w[1]);
        if v <= v1 {
            return Ok(m0 + (m1 - m0) * (v - v0) / (v1 - v0));
        }
    }
    Ok(t[t.len() - 1].1)
}

/// The same reduction as a fraction of the fresh friction, μ(VCI)/0.8, for a ballast whose
/// fresh friction is not 0.8 (e.g. 0.85 of seed 003 Table 1).
pub fn friction_ratio_for_vci(vci_percent: f64) -> Result<f64, FoulingError> {
    Ok(ballast_friction_for_vci(vci_percent)? / FRICTION_BY_VCI[0].1)
}

/// How a fouled specimen is modelled.
#[derive(Debug, Clone, PartialEq)]
pub enum FoulingModel {
    /// Fines of `preset` placed in the voids up to `vci_percent`; the ballast keeps its
    /// friction, unless `coating`: then it is also lowered by VCI as with
    /// [`FoulingModel::ReducedFriction`] — seed 001's proposed method, fines in the voids and
    /// the fouled assembly's friction of its Table 2 (the fines coating the rock surfaces).
    Fines {
        /// Coal, clay or a user preset.
        preset: FinesPreset,
        /// Target VCI, %.
        vci_percent: f64,
        /// Also lower the ballast friction by VCI.
        coating: bool,
    },
    /// No fines; the ballast friction is lowered by VCI (seed 001 Table 2).
    ReducedFriction {
        /// VCI the friction stands for, %.
        vci_percent: f64,
    },
}

impl FoulingModel {
    /// Check the VCI (and the preset's grain).
    pub fn validate(&self) -> Result<(), FoulingError> {
        match self {
            FoulingModel::Fines {
                preset,
                vci_percent,
                ..
            } => {
                check_vci(*vci_percent)?;
                let r = preset.grain_radius_m;
                if !(r.is_finite() && r > 0.0) {
                    return Err(FoulingError(format!(
                        "fouling preset '{}': grain_radius_m must be > 0 (got {r})",
                        preset.name
                    )));
                }
                Ok(())
            }
            FoulingModel::ReducedFriction { vci_percent } => check_vci(*vci_percent).map(|_| ()),
        }
    }

    /// The VCI the model stands for, %.
    pub fn vci_percent(&self) -> f64 {
        match self {
            FoulingModel::Fines { vci_percent, .. }
            | FoulingModel::ReducedFriction { vci_percent } => *vci_percent,
        }
    }

    /// Name for outputs: `fines-<preset>`, `fines-<preset>-coated` or `reduced-friction`.
    pub fn name(&self) -> String {
        match self {
            FoulingModel::Fines {
                preset,
                coating: false,
                ..
            } => format!("fines-{}", preset.name),
            FoulingModel::Fines { preset, .. } => format!("fines-{}-coated", preset.name),
            FoulingModel::ReducedFriction { .. } => "reduced-friction".into(),
        }
    }

    /// The ballast–ballast friction to use, given the fresh ballast's: unchanged with fines;
    /// fresh·μ(VCI)/0.8 with reduced friction or coated fines (exactly seed 001's values for a fresh 0.8).
    pub fn ballast_friction(&self, fresh_friction: f64) -> Result<f64, FoulingError> {
        self.validate()?;
        if !(fresh_friction.is_finite() && fresh_friction >= 0.0) {
            return Err(FoulingError(format!(
                "fresh_friction must be a finite number ≥ 0 (got {fresh_friction})"
            )));
        }
        match self {
            FoulingModel::Fines { coating: false, .. } => Ok(fresh_friction),
            FoulingModel::Fines { vci_percent, .. }
            | FoulingModel::ReducedFriction { vci_percent } => {
                Ok(fresh_friction * friction_ratio_for_vci(*vci_percent)?)
            }
        }
    }

    /// The fines preset, when the model places fines.
    pub fn fines_preset(&self) -> Option<&FinesPreset> {
        match self {
            FoulingModel::Fines { preset, .. } => Some(preset),
            FoulingModel::ReducedFriction { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vci::COAL;

    #[test]
    fn friction_passes_through_seed_001_table_2() {
        // The table points themselves: exact up to one rounding of the interpolation.
        for (v, mu) in FRICTION_BY_VCI {
            assert!(
                (ballast_friction_for_vci(v).unwrap() - mu).abs() < 1e-15,
                "{v}"
            );
        }
        // Midpoints are the means of the neighbours (linear between points).
        assert!((ballast_friction_for_vci(10.0).unwrap() - 0.76).abs() < 1e-15);
        assert!((ballast_friction_for_vci(30.0).unwrap() - 0.685).abs() < 1e-15);
        assert!((ballast_friction_for_vci(55.0).unwrap() - 0.615).abs() < 1e-15);
        // Held above the last point.
        assert_eq!(ballast_friction_for_vci(100.0).unwrap(), 0.58);
    }

    #[test]
    fn friction_decreases_with_vci() {
        let mut prev = f64::INFINITY;
        for k in 0..=100 {
            let mu = ballast_friction_for_vci(k as f64).unwrap();
            assert!(mu <= prev, "μ rises at VCI {k} %");
            prev = mu;
        }
    }

    #[test]
    fn vci_outside_0_100_is_an_error_naming_the_field() {
        for v in [-1.0, 100.5, f64::NAN, f64::INFINITY] {
            let e = ballast_friction_for_vci(v).unwrap_err();
            assert!(e.0.contains("vci_percent"), "{e}");
        }
    }

    #[test]
    fn the_two_models_differ_only_where_they_should() {
        let fines = FoulingModel::Fines {
            preset: COAL,
            vci_percent: 40.0,
            coating: false,
        };
        let coated = FoulingModel::Fines {
            preset: COAL,
            vci_percent: 40.0,
            coating: true,
        };
        let friction = FoulingModel::ReducedFriction { vci_percent: 40.0 };
        assert_eq!(fines.ballast_friction(0.8).unwrap(), 0.8);
        // Coated fines: seed 001's method, the fines and the fouled assembly's friction.
        assert_eq!(
            coated.ballast_friction(0.8).unwrap(),
            friction.ballast_friction(0.8).unwrap()
        );
        assert_eq!(coated.name(), "fines-coal-coated");
        assert_eq!(coated.fines_preset().unwrap().name, "coal");
        assert!((friction.ballast_friction(0.8).unwrap() - 0.65).abs() < 1e-15);
        // A 0.85 ballast (seed 003) is lowered in the same proportion 0.65/0.8.
        assert!((friction.ballast_friction(0.85).unwrap() - 0.85 * 0.65 / 0.8).abs() < 1e-15);
        assert_eq!(fines.vci_percent(), friction.vci_percent());
        assert_eq!(fines.fines_preset().unwrap().name, "coal");
        assert!(friction.fines_preset().is_none());
        assert_eq!(fines.name(), "fines-coal");
        assert!(FoulingModel::ReducedFriction { vci_percent: 120.0 }
            .validate()
            .unwrap_err()
            .0
            .contains("vci_percent"));
        assert!(friction
            .ballast_friction(-0.1)
            .unwrap_err()
            .0
            .contains("fresh_friction"));
    }
}
