//! `shear analyze`: micromechanics of saved states, curve analysis, strength envelope.
//!
//! - `shear analyze STATE_OR_RUNDIR --out DIR`
//! - `shear analyze envelope RUNDIR... --out DIR [--sigma-c-mpa 130]`
//! - `shear analyze series RUNDIR... --out DIR [--state strain_10pct]`
//! - `shear analyze compare RUNDIR... --out DIR [--band-percent 2]`
//!
//! The work is done by `ballast-analysis`; this file only reads the arguments.

use std::path::PathBuf;

use ballast_analysis::{
    analyze_compare, analyze_envelope, analyze_path, analyze_series, AnalyzeOptions,
};
use clap::Args;

/// Arguments of `shear analyze`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    /// A state directory (bodies.csv + contacts.csv) or a run directory (states/<label>/ +
    /// curve.csv); or the word `envelope`, `series` or `compare` followed by run directories.
    #[arg(
        required = true,
        num_args = 1..,
        value_name = "STATE_OR_RUNDIR | envelope RUNDIR... | series RUNDIR... | compare RUNDIR..."
    )]
    pub inputs: Vec<PathBuf>,
    /// Output directory.
    #[arg(long)]
    pub out: PathBuf,
    /// For a single state: the earlier state that rotations and displacements are measured from.
    #[arg(long, value_name = "STATE_DIR")]
    pub reference: Option<PathBuf>,
    /// Polar histogram bin width, degrees.
    #[arg(long, default_value_t = 10.0)]
    pub polar_bin_deg: f64,
    /// Depth bin of the contact-force profile, mm.
    #[arg(long, default_value_t = 10.0)]
    pub depth_bin_mm: f64,
    /// Rotation histogram bin, degrees.
    #[arg(long, default_value_t = 1.0)]
    pub rotation_bin_deg: f64,
    /// Half thickness of the vertical section through the middle of the specimen, mm.
    #[arg(long, default_value_t = 50.0)]
    pub section_half_thickness_mm: f64,
    /// Layer height used to locate the shear band, mm.
    #[arg(long, default_value_t = 20.0)]
    pub shear_band_layer_mm: f64,
    /// Shear-strain window of the dilation-rate slope, % strain.
    #[arg(long, default_value_t = 1.0)]
    pub slope_window_percent: f64,
    /// Residual shear stress = the mean τ over this last fraction of the shear-strain range
    /// (0–1; 0.5: the second half of the test, a strength less noisy than the peak).
    #[arg(long, default_value_t = 0.1)]
    pub residual_fraction: f64,
    /// Force-chain pictures show only contacts above the mean force.
    #[arg(long)]
    pub strong_chains_only: bool,
    /// Write no pictures.
    #[arg(long)]
    pub no_pictures: bool,
    /// For `series`: the state whose contacts are compared (a `states/` label of each run).
    #[arg(long, default_value = "strain_10pct")]
    pub state: String,
    /// Uniaxial compressive strength of the parent rock σc for the envelope, MPa.
    #[arg(long, default_value_t = 130.0)]
    pub sigma_c_mpa: f64,
    /// For `compare`: width of the bands of shear strain whose mean τ is compared, %.
    #[arg(long, default_value_t = 2.0)]
    pub band_percent: f64,
}

fn check(name: &str, v: f64) -> Result<f64, String> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("--{name} must be a positive number (got {v})"))
    }
}

/// `--residual-fraction`: a share of the test, in (0, 1].
fn residual_fraction(v: f64) -> Result<f64, String> {
    let f = check("residual-fraction", v)?;
    if f > 1.0 {
        return Err(format!(
            "--residual-fraction must be at most 1, the whole test (got {v})"
        ));
    }
    Ok(f)
}

/// Run `shear analyze`.
pub fn run(args: AnalyzeArgs) -> Result<(), String> {
    let mut opts = AnalyzeOptions {
        rotation_bin_deg: check("rotation-bin-deg", args.rotation_bin_deg)?,
        section_half_thickness_m: check(
            "section-half-thickness-mm",
            args.section_half_thickness_mm,
        )? * 1e-3,
        shear_band_layer_m: check("shear-band-layer-mm", args.shear_band_layer_mm)? * 1e-3,
        strong_chains_only: args.strong_chains_only,
        pictures: !args.no_pictures,
        reference: args.reference.clone(),
        ..AnalyzeOptions::default()
    };
    opts.micromechanics.polar_bin_deg = check("polar-bin-deg", args.polar_bin_deg)?;
    opts.micromechanics.depth_bin_m = check("depth-bin-mm", args.depth_bin_mm)? * 1e-3;
    opts.curve.slope_window_percent = check("slope-window-percent", args.slope_window_percent)?;
    opts.curve.residual_fraction = residual_fraction(args.residual_fraction)?;
    let written = if args.inputs[0].as_os_str() == "envelope" && !args.inputs[0].exists() {
        let runs = &args.inputs[1..];
        if runs.is_empty() {
            return Err("shear analyze envelope needs at least two run directories".into());
        }
        let sigma_c_pa = check("sigma-c-mpa", args.sigma_c_mpa)? * 1e6;
        let (env, written) = analyze_envelope(runs, &args.out, Some(sigma_c_pa), &opts)
            .map_err(|e| e.to_string())?;
        println!(
            "strength envelope τp/σc = {:.4}·(σn/σc)^{:.4} (σc = {} MPa, R² = {:.4}, {} runs)",
            env.a,
            env.b,
            env.sigma_c_pa * 1e-6,
            env.r_squared,
            env.points.len()
        );
        written
    } else if args.inputs[0].as_os_str() == "series" && !args.inputs[0].exists() {
        let (series, written) = analyze_series(&args.inputs[1..], &args.out, &args.state, &opts)
            .map_err(|e| e.to_string())?;
        for r in &series {
            println!(
                "{:<24} {:<17} VCI {:>5.1} %  σn {:>5.1} kPa  τp {:>6.1} kPa  dilation {:>5.2} %  contacts {:>6}  max force {:>7.1} N  {}",
                r.run,
                r.fouling,
                r.vci_percent,
                r.normal_stress_kpa,
                r.peak_shear_stress_kpa,
                r.max_dilation_percent,
                r.contacts,
                r.max_contact_force_n,
                r.fines_variant
            );
        }
        written
    } else if args.inputs[0].as_os_str() == "compare" && !args.inputs[0].exists() {
        let band = check("band-percent", args.band_percent)?;
        let (runs, written) = analyze_compare(&args.inputs[1..], &args.out, band, &opts)
            .map_err(|e| e.to_string())?;
        for r in &runs {
            let bands: Vec<String> = r
                .bands
                .iter()
                .map(|b| match b.difference_percent {
                    Some(d) => format!("{:.1} ({d:+.1} %)", b.shear_stress_kpa),
                    None => format!("{:.1}", b.shear_stress_kpa),
                })
                .collect();
            println!(
                "{:<48} τp {:>6.1} kPa ({:+.1} %) at {:>5.2} %  dilation {:>5.2} %  band means {}",
                r.label(),
                r.peak_shear_stress_kpa,
                r.peak_difference_percent,
                r.shear_strain_at_peak_percent,
                r.max_dilation_percent,
                bands.join(", ")
            );
        }
        written
    } else {
        if args.inputs.len() > 1 {
            return Err(format!(
                "shear analyze takes one state or run directory (got {}); use `shear analyze envelope|series|compare RUNDIR...` for several runs",
                args.inputs.len()
            ));
        }
        analyze_path(&args.inputs[0], &args.out, &opts).map_err(|e| e.to_string())?
    };
    println!("wrote {} files to {}", written.len(), args.out.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::residual_fraction;

    #[test]
    fn the_residual_fraction_is_a_share_of_the_test() {
        assert_eq!(residual_fraction(0.5), Ok(0.5));
        assert_eq!(residual_fraction(1.0), Ok(1.0));
        for bad in [0.0, -0.1, 1.5, f64::NAN] {
            let e = residual_fraction(bad).unwrap_err();
            assert!(e.contains("--residual-fraction"), "{e}");
        }
    }
}
