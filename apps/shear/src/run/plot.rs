//! `curve.svg`: shear stress and vertical strain against shear strain, one panel each (the
//! curves figure of `ballast-analysis` with this run alone).

use std::path::Path;

use ballast_analysis::plots::{save, text_available, CurvesFigure};
use ballast_core::CurvePoint;

/// Write `<dir>/curve.svg` (and `.png`); `caption` names the run in the legend.
pub fn write_curve_picture(dir: &Path, curve: &[CurvePoint], caption: &str) -> Result<(), String> {
    let fig = CurvesFigure {
        runs: vec![(caption, curve)],
    };
    save(&fig, &dir.join("curve"), text_available()).map_err(|e| e.to_string())
}
