//! Runs of one test side by side (`shear analyze compare`): the same specimen sheared at two
//! rates or time steps, two seeds, two builds. Each run's peak, strain at the peak and largest
//! dilation, and its mean shear stress over bands of shear strain, with each band's difference
//! from the first run's. A stick–slip peak is one curve row; band means are steadier, so they
//! are what separates a systematic difference (rate, time step) from a chaotic one.

use std::path::{Path, PathBuf};

use ballast_core::curve::read_curve_csv;
use ballast_core::{CurvePoint, DataError};
use serde::{Deserialize, Serialize};

/// Mean τ over bands of shear strain `[k·w, (k+1)·w)` %, k = 0, 1, …: (from %, to %, mean τ
/// kPa) for each band with rows that the curve shears through (a last band only begun is
/// left out). Less noisy than the peak of a stick–slip curve, which is one row.
pub fn band_means(curve: &[CurvePoint], width_percent: f64) -> Vec<(f64, f64, f64)> {
    let reached = curve
        .iter()
        .map(|c| c.shear_strain_percent)
        .fold(0.0, f64::max);
    let mut sums: Vec<(f64, usize)> = Vec::new();
    for c in curve {
        if c.shear_strain_percent.is_nan() || c.shear_strain_percent < 0.0 {
            continue;
        }
        let k = (c.shear_strain_percent / width_percent) as usize;
        if sums.len() <= k {
            sums.resize(k + 1, (0.0, 0));
        }
        sums[k].0 += c.shear_stress_kpa;
        sums[k].1 += 1;
    }
    sums.iter()
        .enumerate()
        .filter(|(_, s)| s.1 > 0)
        .map(|(k, s)| {
            let lo = k as f64 * width_percent;
            (lo, lo + width_percent, s.0 / s.1 as f64)
        })
        // Rows are written at the end of each output interval: the last reaches the band's
        // end only to round-off.
        .filter(|b| reached >= b.1 * (1.0 - 1e-6))
        .collect()
}

/// One band of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComparedBand {
    /// Band start, % shear strain.
    pub from_percent: f64,
    /// Band end, % shear strain.
    pub to_percent: f64,
    /// Mean shear stress over the band, kPa.
    pub shear_stress_kpa: f64,
    /// (this − first run) / first run, %, where the first run has this band.
    pub difference_percent: Option<f64>,
}

/// One run of a comparison.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ComparedRun {
    /// The run directory's name.
    pub run: String,
    /// From `summary.json` when the run has one.
    pub shear_velocity_m_s: Option<f64>,
    /// From `summary.json`, s.
    pub time_step_s: Option<f64>,
    /// From `summary.json`.
    pub inertial_number: Option<f64>,
    /// PFC local damping α of the test, from `summary.json`.
    pub local_damping: Option<f64>,
    /// Critical damping ratio ζ of the dashpots between particles, from `summary.json`.
    pub damping_ratio: Option<f64>,
    /// Which half of the box moved (`lower`, `upper`), from `summary.json`.
    pub moving_half: Option<String>,
    /// What local damping damped against (`world`, `box-halves`), from `summary.json`.
    pub local_damping_frame: Option<String>,
    /// Mean σn of the curve, kPa.
    pub normal_stress_kpa: f64,
    /// Largest τ of the curve, kPa.
    pub peak_shear_stress_kpa: f64,
    /// Shear strain at that row, %.
    pub shear_strain_at_peak_percent: f64,
    /// (this − first run) / first run of the peaks, %.
    pub peak_difference_percent: f64,
    /// Largest vertical strain (dilation positive), %.
    pub max_dilation_percent: f64,
    /// Mean τ per band of shear strain.
    pub bands: Vec<ComparedBand>,
    /// The curve itself (for the picture; not written to `compare.json`).
    #[serde(skip)]
    pub curve: Vec<CurvePoint>,
}

impl ComparedRun {
    /// The legend of its curves: the run, and its rate, step, local damping and (when not 0)
    /// dashpot ratio where known.
    pub fn label(&self) -> String {
        let mut parts = Vec::new();
        if let Some(v) = self.shear_velocity_m_s {
            parts.push(format!("{v} m/s"));
        }
        if let Some(dt) = self.time_step_s {
            parts.push(format!("Δt {dt:.2e} s"));
        }
        if let Some(a) = self.local_damping {
            if self.local_damping_frame.as_deref() == Some("box-halves") {
                parts.push(format!("α {a} against the box halves"));
            } else {
                parts.push(format!("α {a}"));
            }
        }
        if let Some(z) = self.damping_ratio.filter(|&z| z > 0.0) {
            parts.push(format!("ζ {z}"));
        }
        if self.moving_half.as_deref() == Some("upper") {
            parts.push("upper half moves".into());
        }
        if parts.is_empty() {
            self.run.clone()
        } else {
            format!("{} ({})", self.run, parts.join(", "))
        }
    }
}

fn percent(x: f64, reference: f64) -> f64 {
    100.0 * (x - reference) / reference
}

/// A run directory (`curve.csv`, `summary.json` if present) or a curve file.
fn read_one(run: &Path) -> Result<(String, Vec<CurvePoint>, Option<serde_json::Value>), DataError> {
    if !run.exists() {
        return Err(DataError::in_file(
            run,
            "no such run directory (with curve.csv) or curve file",
        ));
    }
    let (curve_path, dir) = if run.is_dir() {
        (run.join("curve.csv"), run.to_path_buf())
    } else {
        (
            run.to_path_buf(),
            run.parent().map_or_else(PathBuf::new, Path::to_path_buf),
        )
    };
    let curve = read_curve_csv(&curve_path)?;
    if curve.is_empty() {
        return Err(DataError::in_file(&curve_path, "the curve has no rows"));
    }
    let summary_path = dir.join("summary.json");
    let summary = match std::fs::read_to_string(&summary_path) {
        Ok(text) => Some(
            serde_json::from_str(&text)
                .map_err(|e| DataError::in_file(&summary_path, e.to_string()))?,
        ),
        Err(_) => None,
    };
    let name = dir.file_name().map_or_else(
        || dir.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    );
    Ok((name, curve, summary))
}

/// Compare `runs` (run directories or curve files) with bands `band_percent` wide; the first
/// run is the reference of every difference.
pub fn compare_runs(runs: &[PathBuf], band_percent: f64) -> Result<Vec<ComparedRun>, DataError> {
    if runs.len() < 2 {
        return Err(DataError::new(format!(
            "a comparison needs at least two runs (got {})",
            runs.len()
        )));
    }
    if !(band_percent.is_finite() && band_percent > 0.0) {
        return Err(DataError::new(format!(
            "the band width must be a positive shear strain in % (got {band_percent})"
        )));
    }
    let mut out: Vec<ComparedRun> = Vec::new();
    for run in runs {
        let (name, curve, summary) = read_one(run)?;
        let num = |key: &str| summary.as_ref()?.get(key)?.as_f64();
        let text = |key: &str| Some(summary.as_ref()?.get(key)?.as_str()?.to_string());
        let peak = curve.iter().copied().fold(curve[0], |best, c| {
            if c.shear_stress_kpa > best.shear_stress_kpa {
                c
            } else {
                best
            }
        });
        let first = out.first();
        let bands = band_means(&curve, band_percent)
            .into_iter()
            .map(|(lo, hi, tau)| ComparedBand {
                from_percent: lo,
                to_percent: hi,
                shear_stress_kpa: tau,
                difference_percent: first.and_then(|f| {
                    f.bands
                        .iter()
                        .find(|b| b.from_percent == lo)
                        .map(|b| percent(tau, b.shear_stress_kpa))
                }),
            })
            .collect();
        out.push(ComparedRun {
            run: name,
            shear_velocity_m_s: num("shear_velocity_m_s"),
            time_step_s: num("time_step_s"),
            inertial_number: num("inertial_number"),
            local_damping: num("local_damping"),
            damping_ratio: num("damping_ratio"),
            moving_half: text("moving_half"),
            local_damping_frame: text("local_damping_frame"),
            normal_stress_kpa: curve.iter().map(|c| c.normal_stress_kpa).sum::<f64>()
                / curve.len() as f64,
            peak_shear_stress_kpa: peak.shear_stress_kpa,
            shear_strain_at_peak_percent: peak.shear_strain_percent,
            peak_difference_percent: first.map_or(0.0, |f| {
                percent(peak.shear_stress_kpa, f.peak_shear_stress_kpa)
            }),
            max_dilation_percent: curve
                .iter()
                .map(|c| c.vertical_strain_percent)
                .fold(f64::NEG_INFINITY, f64::max),
            bands,
            curve,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn band_means_average_the_rows_of_each_band() {
        // τ = 10·ε at ε = 0.0, 0.1, …, 4.5 %: rows 0.0–1.9 in the first band (mean 9.5 kPa),
        // 2.0–3.9 in the second (29.5 kPa); 4.0–4.5 only begin the third, which is left out.
        let curve: Vec<CurvePoint> = (0..=45)
            .map(|k| CurvePoint {
                shear_strain_percent: k as f64 * 0.1 + 1e-9,
                shear_stress_kpa: k as f64,
                ..Default::default()
            })
            .collect();
        let b = band_means(&curve, 2.0);
        assert_eq!(b.len(), 2);
        for ((lo, hi, mean), (elo, emean)) in b.iter().zip([(0.0, 9.5), (2.0, 29.5)]) {
            assert_eq!((*lo, *hi), (elo, elo + 2.0));
            assert!((mean - emean).abs() < 1e-9, "{lo}: {mean}");
        }
        // A band without rows is left out, not reported as zero.
        let sparse = [curve[0], curve[45]];
        let b = band_means(&sparse, 2.0);
        assert_eq!(b.iter().map(|x| x.0).collect::<Vec<_>>(), vec![0.0]);
        // The last row ends its band to round-off: the band counts.
        let mut to_two = curve[..21].to_vec();
        to_two[20].shear_strain_percent = 2.0 - 1e-12;
        assert_eq!(band_means(&to_two, 2.0).len(), 1);
    }
}
