//! A series of runs that differ in one condition (fouling level, reinforcement, σn): peak
//! strength, dilation and the contact network of one state per run, side by side.
//!
//! Each run directory holds the `summary.json` of `shear run` and `states/<label>/`. Runs are
//! grouped by fouling model, the fines' contact constants and normal stress (clay grains of two
//! stiffnesses are two lines, not one zigzag); a run without fouling is VCI 0 of every model
//! at its normal stress, so each group's line starts at the fresh ballast.

use std::path::{Path, PathBuf};

use ballast_core::DataError;
use serde::{Deserialize, Serialize};

use crate::micromechanics::{micromechanics, MicromechanicsOptions};
use crate::state::read_state;

/// One run of the series.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesRun {
    /// Run directory name.
    pub run: String,
    /// `fresh`, `fines-coal`, `fines-clay`, `reduced-friction`, …
    pub fouling: String,
    /// The fines' contact constants as the summary records them (`μ 0.2; kn 5080 N/m;
    /// w 18 J/m²`; adhesion and rolling friction only when not 0); empty without fines.
    #[serde(default)]
    pub fines_variant: String,
    /// VCI, % (0 for fresh ballast).
    pub vci_percent: f64,
    /// Target normal stress, kPa.
    pub normal_stress_kpa: f64,
    /// Peak shear stress, kPa.
    pub peak_shear_stress_kpa: f64,
    /// τ/σn at the peak.
    pub peak_stress_ratio: f64,
    /// Largest dilation, %.
    pub max_dilation_percent: f64,
    /// Whether a geogrid was in the box (`broken_bonds` in the summary).
    pub geogrid: bool,
    /// Bonds broken in the test, when there was a grid.
    pub broken_bonds: Option<u64>,
    /// Body–body contacts of the state.
    pub contacts: usize,
    /// Ballast–ballast contacts of the state.
    pub ballast_contacts: usize,
    /// Ballast coordination number of the state (2·ballast contacts / ballast bodies).
    pub ballast_coordination_number: Option<f64>,
    /// Mean body–body contact force of the state, N.
    pub mean_contact_force_n: f64,
    /// Largest body–body contact force of the state, N.
    pub max_contact_force_n: f64,
}

/// [`SeriesRun::fines_variant`] of a summary.
fn fines_variant(v: &serde_json::Value) -> String {
    let num = |key: &str| v.get(key).and_then(|x| x.as_f64());
    let mut parts = Vec::new();
    if let Some(mu) = num("fines_friction") {
        parts.push(format!("μ {mu}"));
    }
    if let Some(kn) = num("fines_kn_n_m") {
        parts.push(format!("kn {kn} N/m"));
    }
    if let Some(w) = num("fines_adhesion_j_m2").filter(|&w| w != 0.0) {
        parts.push(format!("w {w} J/m²"));
    }
    if let Some(mu_r) = num("fines_rolling_friction").filter(|&m| m != 0.0) {
        parts.push(format!("μr {mu_r}"));
    }
    parts.join("; ")
}

fn field(v: &serde_json::Value, key: &str, path: &Path) -> Result<f64, DataError> {
    v.get(key)
        .and_then(|x| x.as_f64())
        .ok_or_else(|| DataError::in_file(path, format!("no number `{key}`")))
}

/// Read one run: its summary and the state `label`.
pub fn read_series_run(dir: &Path, label: &str) -> Result<SeriesRun, DataError> {
    let path = dir.join("summary.json");
    let text =
        std::fs::read_to_string(&path).map_err(|e| DataError::in_file(&path, e.to_string()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| DataError::in_file(&path, e.to_string()))?;
    let fouling = v
        .get("fouling")
        .and_then(|f| f.as_str())
        .unwrap_or("fresh")
        .to_string();
    let vci_percent = v.get("vci_percent").and_then(|x| x.as_f64()).unwrap_or(0.0);
    let state_dir = dir.join("states").join(label);
    let state = read_state(&state_dir)?;
    let m = micromechanics(&state, &MicromechanicsOptions::default(), None);
    Ok(SeriesRun {
        run: dir.file_name().map_or_else(
            || dir.display().to_string(),
            |s| s.to_string_lossy().into_owned(),
        ),
        fouling,
        fines_variant: fines_variant(&v),
        vci_percent,
        normal_stress_kpa: field(&v, "normal_stress_kpa", &path)?,
        peak_shear_stress_kpa: field(&v, "peak_shear_stress_kpa", &path)?,
        peak_stress_ratio: field(&v, "peak_stress_ratio", &path)?,
        max_dilation_percent: field(&v, "max_dilation_percent", &path)?,
        geogrid: v.get("broken_bonds").is_some_and(|b| !b.is_null()),
        broken_bonds: v.get("broken_bonds").and_then(|b| b.as_u64()),
        contacts: m.contact_counts.body_body,
        ballast_contacts: m.contact_counts.ballast_ballast,
        ballast_coordination_number: m.ballast_coordination_number,
        mean_contact_force_n: m.mean_contact_force_n,
        max_contact_force_n: m.max_contact_force_n,
    })
}

/// A line of the series: one fouling model with one set of fines constants at one normal
/// stress, by rising VCI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesGroup {
    /// Fouling model (`fresh` when the series has no fouled run at this stress).
    pub fouling: String,
    /// The fines' constants of the line's fouled runs ([`SeriesRun::fines_variant`]).
    pub fines_variant: String,
    /// Normal stress, kPa.
    pub normal_stress_kpa: f64,
    /// Indices into the runs, by rising VCI.
    pub runs: Vec<usize>,
}

/// Group `runs` by (fouling model, fines constants, normal stress to 0.1 kPa), fresh runs
/// joining every line at their stress; each group by rising VCI.
pub fn group_series(runs: &[SeriesRun]) -> Vec<SeriesGroup> {
    let same = |a: f64, b: f64| (a - b).abs() < 0.05;
    let mut groups: Vec<SeriesGroup> = Vec::new();
    for (k, r) in runs.iter().enumerate() {
        if r.fouling == "fresh" || r.geogrid {
            continue;
        }
        match groups.iter_mut().find(|g| {
            g.fouling == r.fouling
                && g.fines_variant == r.fines_variant
                && same(g.normal_stress_kpa, r.normal_stress_kpa)
        }) {
            Some(g) => g.runs.push(k),
            None => groups.push(SeriesGroup {
                fouling: r.fouling.clone(),
                fines_variant: r.fines_variant.clone(),
                normal_stress_kpa: r.normal_stress_kpa,
                runs: vec![k],
            }),
        }
    }
    for (k, r) in runs.iter().enumerate() {
        if r.fouling != "fresh" || r.geogrid {
            continue;
        }
        let mut joined = false;
        for g in groups
            .iter_mut()
            .filter(|g| same(g.normal_stress_kpa, r.normal_stress_kpa))
        {
            g.runs.push(k);
            joined = true;
        }
        if !joined {
            groups.push(SeriesGroup {
                fouling: "fresh".into(),
                fines_variant: String::new(),
                normal_stress_kpa: r.normal_stress_kpa,
                runs: vec![k],
            });
        }
    }
    for g in &mut groups {
        g.runs
            .sort_by(|&a, &b| runs[a].vci_percent.total_cmp(&runs[b].vci_percent));
    }
    groups.sort_by(|a, b| {
        a.fouling
            .cmp(&b.fouling)
            .then(a.fines_variant.cmp(&b.fines_variant))
            .then(a.normal_stress_kpa.total_cmp(&b.normal_stress_kpa))
    });
    groups
}

/// Read every run of `dirs` at state `label`.
pub fn read_series(dirs: &[PathBuf], label: &str) -> Result<Vec<SeriesRun>, DataError> {
    dirs.iter().map(|d| read_series_run(d, label)).collect()
}
