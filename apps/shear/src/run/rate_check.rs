//! `--rate-check`: the consolidated specimen sheared again at half the rate, in one or more
//! realizations, and the peaks compared.
//!
//! Realization k > 0 is the consolidated specimen held `k · HOLD_STEPS` steps longer under σn
//! ([`DirectShearTest::hold`]), then sheared at both rates. One full-size run's peak scatters by
//! about ±7 % between such realizations (docs/direct-shear.md), so a 3 % criterion needs the
//! mean over several: with more than one, the verdict compares the mean peaks.

use std::path::Path;

use ballast_analysis::compare_runs;
use ballast_labtests::DirectShearTest;
use serde_json::{json, Value};

/// Steps a further realization is held under σn, per realization index.
pub const HOLD_STEPS: u64 = 500;

/// Width of the strain bands compared, %.
pub const BAND_PERCENT: f64 = 2.0;

/// The criterion: the default rate's peak within this of the half rate's, %.
pub const CRITERION_PERCENT: f64 = 3.0;

/// One realization's two peaks, kPa.
#[derive(Debug, Clone, Copy)]
pub struct Pair {
    /// At the test's rate.
    pub full_kpa: f64,
    /// At half the rate.
    pub half_kpa: f64,
}

/// Difference of `a` from `b`, % of `b`.
fn percent(a: f64, b: f64) -> f64 {
    100.0 * (a - b) / b
}

/// Mean and sample standard deviation.
fn mean_sd(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let var = if x.len() > 1 {
        x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    (m, var.sqrt())
}

/// The comparison of all realizations: (mean peak, half-rate mean peak, difference %,
/// standard error of the difference %; 0 with one realization).
pub fn compare(pairs: &[Pair]) -> (f64, f64, f64, f64) {
    let full: Vec<f64> = pairs.iter().map(|p| p.full_kpa).collect();
    let half: Vec<f64> = pairs.iter().map(|p| p.half_kpa).collect();
    let ((m1, s1), (m2, s2)) = (mean_sd(&full), mean_sd(&half));
    let n = pairs.len() as f64;
    // Independent realizations at each rate: the variances of the two means add.
    let se = 100.0 * ((s1 * s1 + s2 * s2) / n).sqrt() / m2;
    (m1, m2, percent(m1, m2), se)
}

/// Mean τ per band of shear strain of the curves at both rates, with their difference
/// ([`compare_runs`] with the half-rate run as the reference).
pub fn bands(full: &Path, half: &Path) -> Result<Vec<Value>, String> {
    let runs = compare_runs(&[half.to_path_buf(), full.to_path_buf()], BAND_PERCENT)
        .map_err(|e| e.to_string())?;
    let (half, full) = (&runs[0], &runs[1]);
    Ok(full
        .bands
        .iter()
        .filter_map(|b| {
            let h = half
                .bands
                .iter()
                .find(|x| x.from_percent == b.from_percent)?;
            Some(json!({
                "from_percent": b.from_percent,
                "to_percent": b.to_percent,
                "shear_stress_kpa": b.shear_stress_kpa,
                "half_rate_shear_stress_kpa": h.shear_stress_kpa,
                "difference_percent": b.difference_percent?,
            }))
        })
        .collect())
}

/// The band means of several realizations averaged at each rate, band by band (those every
/// realization has), with the difference of the averages and, with several realizations, its
/// standard error (as for the peaks, [`compare`]): a difference that holds in every band and
/// stands clear of its error is the rate's, one that wanders in sign is scatter.
pub fn average_bands(per_realization: &[Vec<Value>]) -> Vec<Value> {
    let Some(first) = per_realization.first() else {
        return Vec::new();
    };
    let num = |b: &Value, key: &str| b[key].as_f64();
    first
        .iter()
        .filter_map(|b| {
            let from = num(b, "from_percent")?;
            let (mut full, mut half) = (Vec::new(), Vec::new());
            for bands in per_realization {
                let x = bands
                    .iter()
                    .find(|x| num(x, "from_percent") == Some(from))?;
                full.push(num(x, "shear_stress_kpa")?);
                half.push(num(x, "half_rate_shear_stress_kpa")?);
            }
            let pairs: Vec<Pair> = full
                .iter()
                .zip(&half)
                .map(|(&full_kpa, &half_kpa)| Pair { full_kpa, half_kpa })
                .collect();
            // The same estimate as for the peaks: a band difference within two standard errors
            // of zero is not resolved by these realizations.
            let (full, half, difference, se) = compare(&pairs);
            let mut band = json!({
                "from_percent": from,
                "to_percent": num(b, "to_percent")?,
                "shear_stress_kpa": full,
                "half_rate_shear_stress_kpa": half,
                "difference_percent": difference,
            });
            if pairs.len() > 1 {
                band["standard_error_percent"] = json!(se);
            }
            Some(band)
        })
        .collect()
}

/// "0–2 % +1.0 %, …": the band differences of a `bands` record for the printed verdict.
fn band_line(bands: &[Value]) -> String {
    bands
        .iter()
        .map(|b| {
            // Values of the JSON record: a `Value` prints all its digits whatever the
            // format asks for, so take the numbers out first.
            let num = |key: &str| b[key].as_f64().unwrap_or(f64::NAN);
            let se = match b["standard_error_percent"].as_f64() {
                Some(se) => format!(" ± {se:.1}"),
                None => String::new(),
            };
            format!(
                "{:.0}–{:.0} % {:+.1}{se} %",
                num("from_percent"),
                num("to_percent"),
                num("difference_percent")
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Print the verdict and write `rate_check.json` in `out`: the first realization's peaks and
/// bands (its runs are `out` and `out/half_rate`) and, with several, every pair, the means of
/// the peaks and the averaged bands ([`average_bands`]).
pub fn report(
    out: &Path,
    shear_velocity_m_s: f64,
    pairs: &[Pair],
    bands_per_realization: &[Vec<Value>],
) -> Result<(), String> {
    let first = pairs[0];
    let first_bands = bands_per_realization.first().cloned().unwrap_or_default();
    let diff = percent(first.full_kpa, first.half_kpa);
    println!(
        "rate check: peak {:.1} kPa at v = {shear_velocity_m_s} m/s, {:.1} kPa at half rate: {diff:+.1} % ({})",
        first.full_kpa,
        first.half_kpa,
        verdict(diff, 0.0)
    );
    println!(
        "rate check, mean τ per {BAND_PERCENT} % of shear strain: {}",
        band_line(&first_bands)
    );
    let mut j = json!({
        "shear_velocity_m_s": shear_velocity_m_s,
        "peak_shear_stress_kpa": first.full_kpa,
        "half_rate_peak_shear_stress_kpa": first.half_kpa,
        "difference_percent": diff,
        "within_3_percent": diff.abs() <= CRITERION_PERCENT,
        "bands": first_bands,
    });
    if pairs.len() > 1 {
        let (m1, m2, d, se) = compare(pairs);
        println!(
            "rate check over {} realizations: mean peak {m1:.1} kPa at v = {shear_velocity_m_s} m/s, {m2:.1} kPa at half rate: {d:+.1} % ± {se:.1} % (standard error; {})",
            pairs.len(),
            verdict(d, se)
        );
        j["realizations"] = pairs
            .iter()
            .map(|p| {
                json!({
                    "peak_shear_stress_kpa": p.full_kpa,
                    "half_rate_peak_shear_stress_kpa": p.half_kpa,
                    "difference_percent": percent(p.full_kpa, p.half_kpa),
                })
            })
            .collect();
        let mean_bands = average_bands(bands_per_realization);
        println!(
            "rate check over {} realizations, mean τ per {BAND_PERCENT} % of shear strain: {}",
            pairs.len(),
            band_line(&mean_bands)
        );
        j["mean_bands"] = json!(mean_bands);
        j["mean_peak_shear_stress_kpa"] = json!(m1);
        j["half_rate_mean_peak_shear_stress_kpa"] = json!(m2);
        j["mean_difference_percent"] = json!(d);
        j["standard_error_percent"] = json!(se);
        j["within_3_percent"] = json!(d.abs() <= CRITERION_PERCENT);
        j["standard_error_within_3_percent"] = json!(se <= CRITERION_PERCENT);
    }
    let p = out.join("rate_check.json");
    std::fs::write(&p, serde_json::to_string_pretty(&j).unwrap_or_default())
        .map_err(|e| format!("{}: {e}", p.display()))
}

/// The verdict on a difference `d` of peaks and its standard error `se` (both %; `se` 0 for a
/// single pair, which has no scatter to estimate): the means of realizations can agree within
/// the criterion while their scatter is too large to tell, and a difference can exceed it
/// while lying within the scatter.
fn verdict(d: f64, se: f64) -> String {
    let c = CRITERION_PERCENT;
    match (d.abs() <= c, se <= c) {
        (true, true) => format!("within {c} %"),
        (true, false) => format!(
            "within {c} % on the means, but the standard error exceeds {c} %: not resolved, more realizations needed"
        ),
        (false, _) if d.abs() <= 2.0 * se => format!(
            "NOT within {c} % on the means, but within two standard errors of zero: not resolved, more realizations needed"
        ),
        (false, _) => format!("NOT within {c} %"),
    }
}

/// Realization `k` of the consolidated `base`: a copy held `k · HOLD_STEPS` steps longer.
pub fn realization(base: &DirectShearTest, k: u64) -> Result<DirectShearTest, String> {
    let mut t = base.copy();
    t.hold(k * HOLD_STEPS)?;
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_verdict_on_realizations_weighs_the_scatter() {
        assert_eq!(verdict(1.0, 2.0), "within 3 %");
        // The quick box at 0.05 against 0.025 m/s: +0.2 % ± 4.6 %.
        let v = verdict(0.2, 4.6);
        assert!(
            v.starts_with("within 3 % on the means") && v.contains("not resolved"),
            "{v}"
        );
        // 0.1 against 0.05 m/s: −9.7 % ± 5.9 %, within two standard errors.
        let v = verdict(-9.7, 5.9);
        assert!(
            v.starts_with("NOT within 3 %") && v.contains("not resolved"),
            "{v}"
        );
        // 0.2 against 0.1 m/s: +35 % ± 12 %, a resolved rate effect.
        assert_eq!(verdict(35.0, 11.6), "NOT within 3 %");
        // A single pair: the plain criterion.
        assert_eq!(verdict(2.9, 0.0), "within 3 %");
        assert_eq!(verdict(-3.1, 0.0), "NOT within 3 %");
    }

    #[test]
    fn band_means_are_averaged_over_realizations_at_each_rate() {
        let band = |from: f64, full: f64, half: f64| {
            json!({"from_percent": from, "to_percent": from + 2.0, "shear_stress_kpa": full,
                   "half_rate_shear_stress_kpa": half, "difference_percent": percent(full, half)})
        };
        // Two realizations that differ in sign in the first band; the second lacks band 4–6 %.
        let per = [
            vec![
                band(0.0, 30.0, 20.0),
                band(2.0, 50.0, 40.0),
                band(4.0, 1.0, 1.0),
            ],
            vec![band(0.0, 10.0, 20.0), band(2.0, 70.0, 60.0)],
        ];
        let mean = average_bands(&per);
        assert_eq!(mean.len(), 2);
        assert_eq!(mean[0]["shear_stress_kpa"], 20.0);
        assert_eq!(mean[0]["difference_percent"], 0.0);
        assert_eq!(mean[1]["half_rate_shear_stress_kpa"], 50.0);
        let d = mean[1]["difference_percent"].as_f64().unwrap();
        assert!((d - 20.0).abs() < 1e-12, "{d}");
        // Each band's standard error as the peaks': sample variances 200 and 200 in 2–4 %.
        let se = mean[1]["standard_error_percent"].as_f64().unwrap();
        assert!((se - 100.0 * 200f64.sqrt() / 50.0).abs() < 1e-12, "{se}");
        assert_eq!(
            band_line(&mean),
            "0–2 % +0.0 ± 50.0 %, 2–4 % +20.0 ± 28.3 %"
        );
        // One realization: no spread to estimate, and none printed.
        let single = average_bands(&per[..1]);
        assert!(single[0].get("standard_error_percent").is_none());
        assert_eq!(band_line(&single[..1]), "0–2 % +50.0 %");
        assert!(average_bands(&[]).is_empty());
    }

    #[test]
    fn the_comparison_of_realizations_is_the_difference_of_the_mean_peaks() {
        let pairs = [
            Pair {
                full_kpa: 70.0,
                half_kpa: 64.0,
            },
            Pair {
                full_kpa: 72.0,
                half_kpa: 74.0,
            },
        ];
        let (m1, m2, d, se) = compare(&pairs);
        assert_eq!((m1, m2), (71.0, 69.0));
        assert!((d - 100.0 * 2.0 / 69.0).abs() < 1e-12);
        // Sample variances 2 and 50: se = √((2 + 50)/2) / 69.
        assert!((se - 100.0 * 26f64.sqrt() / 69.0).abs() < 1e-12, "{se}");
        // One realization: no spread to estimate.
        let (_, _, d1, se1) = compare(&pairs[..1]);
        assert!((d1 - 100.0 * 6.0 / 64.0).abs() < 1e-12);
        assert_eq!(se1, 0.0);
    }
}
