//! A template library: a directory of template JSON files, and its table.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use ballast_core::{ClumpTemplate, DataError};

/// Every `*.json` template in `dir`, sorted by file name, each validated.
pub fn load_library(dir: &Path) -> Result<Vec<(PathBuf, ClumpTemplate)>, DataError> {
    let entries = std::fs::read_dir(dir)
        .map_err(|e| DataError::in_file(dir, format!("cannot read template directory: {e}")))?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(DataError::in_file(dir, "no template (*.json) in directory"));
    }
    paths
        .into_iter()
        .map(|p| ClumpTemplate::from_json_file(&p).map(|t| (p, t)))
        .collect()
}

/// A Markdown table of the templates: sizes (mm), descriptors, sphere count, fidelity.
pub fn library_table(templates: &[(PathBuf, ClumpTemplate)]) -> String {
    let mut s = String::from(
        "| template | L mm | I mm | S mm | I/L | S/I | sphericity | convexity | volume mm³ | spheres | coverage | max protrusion mm | inertia error |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let dash = "–".to_string();
    for (_, t) in templates {
        let shape = t.shape.as_ref();
        let mm = |f: fn(&ballast_core::template::ShapeDescriptors) -> f64| {
            shape.map_or(dash.clone(), |d| format!("{:.1}", 1e3 * f(d)))
        };
        let ratio = |f: fn(&ballast_core::template::ShapeDescriptors) -> f64| {
            shape.map_or(dash.clone(), |d| format!("{:.2}", f(d)))
        };
        let fid = t.fidelity.as_ref();
        let volume = t.mass_properties().volume_m3 * 1e9;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {:.0} | {} | {} | {} | {} |",
            t.name,
            mm(|d| d.long_m),
            mm(|d| d.intermediate_m),
            mm(|d| d.short_m),
            ratio(|d| d.elongation),
            ratio(|d| d.flatness),
            ratio(|d| d.sphericity),
            ratio(|d| d.convexity),
            volume,
            t.spheres.len(),
            fid.map_or(dash.clone(), |f| format!(
                "{:.1} %",
                100.0 * f.volume_coverage
            )),
            fid.map_or(dash.clone(), |f| format!("{:.2}", 1e3 * f.max_protrusion_m)),
            fid.map_or(dash.clone(), |f| format!(
                "{:.1} %",
                100.0 * f.inertia_error
            )),
        );
    }
    s
}
