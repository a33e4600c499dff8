//! Direct-shear curves: one row of `curve.csv`.
//!
//! Columns: `shear_displacement_mm,shear_strain_percent,shear_stress_kpa,normal_stress_kpa,vertical_displacement_mm,vertical_strain_percent`.
//! Shear strain = shear displacement / box length; vertical strain = vertical displacement of
//! the top plate / specimen height; vertical positive = dilation.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::snapshot::CsvTable;
use crate::DataError;

/// Header of `curve.csv`.
pub const CURVE_HEADER: [&str; 6] = [
    "shear_displacement_mm",
    "shear_strain_percent",
    "shear_stress_kpa",
    "normal_stress_kpa",
    "vertical_displacement_mm",
    "vertical_strain_percent",
];

/// One point of a direct-shear curve.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct CurvePoint {
    /// mm.
    pub shear_displacement_mm: f64,
    /// %.
    pub shear_strain_percent: f64,
    /// kPa.
    pub shear_stress_kpa: f64,
    /// kPa.
    pub normal_stress_kpa: f64,
    /// mm, positive = dilation.
    pub vertical_displacement_mm: f64,
    /// %, positive = dilation.
    pub vertical_strain_percent: f64,
}

impl CurvePoint {
    /// The row as written in `curve.csv`.
    pub fn csv_row(&self) -> String {
        format!(
            "{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}",
            self.shear_displacement_mm,
            self.shear_strain_percent,
            self.shear_stress_kpa,
            self.normal_stress_kpa,
            self.vertical_displacement_mm,
            self.vertical_strain_percent
        )
    }
}

/// Read a `curve.csv`.
pub fn read_curve_csv(path: &Path) -> Result<Vec<CurvePoint>, DataError> {
    let t = CsvTable::read(path, &CURVE_HEADER)?;
    let mut out = Vec::with_capacity(t.len());
    for r in 0..t.len() {
        let f = |c: usize| -> Result<f64, DataError> {
            let v: f64 = t.parse(r, c, CURVE_HEADER[c])?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(t.error(r, format!("column '{}': not finite", CURVE_HEADER[c])))
            }
        };
        out.push(CurvePoint {
            shear_displacement_mm: f(0)?,
            shear_strain_percent: f(1)?,
            shear_stress_kpa: f(2)?,
            normal_stress_kpa: f(3)?,
            vertical_displacement_mm: f(4)?,
            vertical_strain_percent: f(5)?,
        });
    }
    Ok(out)
}

/// Write a `curve.csv` (to a temporary file renamed into place, so a run killed while
/// writing leaves the previous complete file, never a cut one).
pub fn write_curve_csv(path: &Path, points: &[CurvePoint]) -> Result<(), DataError> {
    let mut s = CURVE_HEADER.join(",");
    s.push('\n');
    for p in points {
        s.push_str(&p.csv_row());
        s.push('\n');
    }
    let tmp = path.with_extension("csv.tmp");
    std::fs::write(&tmp, s)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| DataError::in_file(path, e.to_string()))
}
