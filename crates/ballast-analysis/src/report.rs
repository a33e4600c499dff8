//! What `shear analyze` writes: JSON and CSV results and SVG/PNG pictures for a state directory,
//! a run directory, or a set of runs (strength envelope, series, comparison).

use std::path::{Path, PathBuf};

use ballast_core::curve::read_curve_csv;
use ballast_core::DataError;
use serde::Serialize;

use crate::compare::{compare_runs, ComparedRun};
use crate::curves::{analyze_curve, stress_ratio_at, CurveAnalysis, CurveOptions};
use crate::envelope::{fit_envelope, EnvelopePoint, StrengthEnvelope, DEFAULT_SIGMA_C_PA};
use crate::kinematics::{rotation_stats, shear_band, vertical_section, RotationStats, ShearBand};
use crate::micromechanics::{micromechanics, Micromechanics, MicromechanicsOptions};
use crate::plots::{self, Figure};
use crate::series::{group_series, read_series, SeriesRun};
use crate::state::{is_state_dir, order_states, read_state, run_state_dirs, State};

/// Choices of `shear analyze`.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalyzeOptions {
    /// Bins of the state analysis.
    pub micromechanics: MicromechanicsOptions,
    /// How curves are read.
    pub curve: CurveOptions,
    /// Bin of the rotation histogram, degrees.
    pub rotation_bin_deg: f64,
    /// Half thickness of the vertical section through the middle of the specimen, m.
    pub section_half_thickness_m: f64,
    /// Layer height used to find the shear band, m.
    pub shear_band_layer_m: f64,
    /// Force-chain pictures show only contacts above the mean force.
    pub strong_chains_only: bool,
    /// Draw pictures (SVG and PNG).
    pub pictures: bool,
    /// State to measure rotations and displacements from, for a single state.
    pub reference: Option<PathBuf>,
}

impl Default for AnalyzeOptions {
    fn default() -> Self {
        Self {
            micromechanics: MicromechanicsOptions::default(),
            curve: CurveOptions::default(),
            rotation_bin_deg: 1.0,
            section_half_thickness_m: 0.05,
            shear_band_layer_m: 0.02,
            strong_chains_only: false,
            pictures: true,
            reference: None,
        }
    }
}

/// Kinematics of a state relative to an earlier one (or from its velocities alone).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Kinematics {
    /// Label of the earlier state, if any.
    pub reference: Option<String>,
    /// Rotations since the earlier state.
    pub rotation: Option<RotationStats>,
    /// Shear band (from displacements when there is an earlier state, else from velocities).
    pub shear_band: Option<ShearBand>,
    /// Ballast bodies in the vertical section.
    pub section_bodies: usize,
}

fn io(path: &Path, e: impl std::fmt::Display) -> DataError {
    DataError::in_file(path, e.to_string())
}

fn write_json(
    path: &Path,
    value: &impl Serialize,
    written: &mut Vec<PathBuf>,
) -> Result<(), DataError> {
    let text = serde_json::to_string_pretty(value).map_err(|e| io(path, e))?;
    std::fs::write(path, text + "\n").map_err(|e| io(path, e))?;
    written.push(path.to_path_buf());
    Ok(())
}

fn write_csv(
    path: &Path,
    header: &str,
    rows: impl IntoIterator<Item = String>,
    written: &mut Vec<PathBuf>,
) -> Result<(), DataError> {
    let mut s = String::from(header);
    s.push('\n');
    for r in rows {
        s.push_str(&r);
        s.push('\n');
    }
    std::fs::write(path, s).map_err(|e| io(path, e))?;
    written.push(path.to_path_buf());
    Ok(())
}

fn picture(
    fig: &impl Figure,
    stem: &Path,
    opts: &AnalyzeOptions,
    written: &mut Vec<PathBuf>,
) -> Result<(), DataError> {
    if opts.pictures {
        plots::save(fig, stem, plots::text_available())?;
        written.push(stem.with_extension("svg"));
        written.push(stem.with_extension("png"));
    }
    Ok(())
}

fn create_dir(dir: &Path) -> Result<(), DataError> {
    std::fs::create_dir_all(dir).map_err(|e| io(dir, e))
}

/// Analyse `input` — a state directory (`bodies.csv` + `contacts.csv`) or a run directory
/// (`states/<label>/` and/or `curve.csv`) — into `out`. Returns the files written.
pub fn analyze_path(
    input: &Path,
    out: &Path,
    opts: &AnalyzeOptions,
) -> Result<Vec<PathBuf>, DataError> {
    let mut written = Vec::new();
    create_dir(out)?;
    if is_state_dir(input) {
        let state = read_state(input)?;
        let reference = opts.reference.as_deref().map(read_state).transpose()?;
        write_state(&state, reference.as_ref(), None, out, opts, &mut written)?;
        return Ok(written);
    }
    let curve_path = input.join("curve.csv");
    let has_states = input.join("states").is_dir();
    if !curve_path.is_file() && !has_states {
        return Err(DataError::in_file(
            input,
            "neither a state directory (bodies.csv + contacts.csv) nor a run directory (states/<label>/, curve.csv)",
        ));
    }
    let curve = if curve_path.is_file() {
        let points = read_curve_csv(&curve_path)?;
        let analysis = analyze_curve(&points, &opts.curve, &curve_path)?;
        write_curve(&analysis, out, opts, &mut written)?;
        Some(points)
    } else {
        None
    };
    if has_states {
        let mut states = run_state_dirs(input)?
            .iter()
            .map(|d| read_state(d))
            .collect::<Result<Vec<State>, DataError>>()?;
        order_states(&mut states);
        let mut evolution = Vec::new();
        for (k, s) in states.iter().enumerate() {
            let dir = out.join("states").join(&s.label);
            create_dir(&dir)?;
            let reference = (k > 0).then(|| &states[0]);
            let curve_ratio = curve
                .as_deref()
                .zip(s.info.shear_displacement_mm)
                .and_then(|(c, d)| stress_ratio_at(c, d));
            let m = write_state(s, reference, curve_ratio, &dir, opts, &mut written)?;
            evolution.push(evolution_row(s, &m));
        }
        write_csv(
            &out.join("evolution.csv"),
            "label,shear_displacement_mm,contacts,coordination_number,mechanical_coordination_number,mean_contact_force_n,max_contact_force_n,beta1,major_force_orientation_deg,a,theta_r_deg,a_n,a_t,predicted_stress_ratio,state_stress_ratio",
            evolution,
            &mut written,
        )?;
    }
    Ok(written)
}

fn num(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map_or(String::new(), |x| format!("{x:.6e}"))
}

fn evolution_row(s: &State, m: &Micromechanics) -> String {
    let an = m.anisotropy;
    let sff = m.stress_force_fabric;
    [
        s.label.clone(),
        num(s.info.shear_displacement_mm),
        m.contacts.to_string(),
        num(m.coordination_number),
        num(m.mechanical_coordination_number),
        num(Some(m.mean_contact_force_n)),
        num(Some(m.max_contact_force_n)),
        num(Some(m.beta1)),
        num(Some(m.major_force_orientation_deg)),
        num(an.map(|a| a.a)),
        num(m.rothenburg_bathurst.map(|r| r.theta_r_deg)),
        num(an.map(|a| a.a_n)),
        num(an.map(|a| a.a_t)),
        num(sff.map(|f| f.predicted_stress_ratio)),
        num(sff.and_then(|f| f.state_stress_ratio)),
    ]
    .join(",")
}

fn write_state(
    state: &State,
    reference: Option<&State>,
    curve_ratio: Option<f64>,
    out: &Path,
    opts: &AnalyzeOptions,
    written: &mut Vec<PathBuf>,
) -> Result<Micromechanics, DataError> {
    let m = micromechanics(state, &opts.micromechanics, curve_ratio);
    write_json(&out.join("micromechanics.json"), &m, written)?;
    write_csv(
        &out.join("polar_histogram.csv"),
        "from_deg,to_deg,contacts,fraction,density_per_rad,mean_normal_force_n,mean_shear_force_n",
        m.polar_histogram.bins.iter().map(|b| {
            format!(
                "{},{},{},{:.6e},{:.6e},{:.6e},{:.6e}",
                b.from_deg,
                b.to_deg,
                b.contacts,
                b.fraction,
                b.density_per_rad,
                b.mean_normal_force_n,
                b.mean_shear_force_n
            )
        }),
        written,
    )?;
    write_csv(
        &out.join("depth_profile.csv"),
        "depth_from_m,depth_to_m,contacts,mean_force_n",
        m.depth_profile.iter().map(|b| {
            format!(
                "{:.6},{:.6},{},{:.6e}",
                b.depth_from_m, b.depth_to_m, b.contacts, b.mean_force_n
            )
        }),
        written,
    )?;
    let section = vertical_section(reference, state, opts.section_half_thickness_m);
    write_csv(
        &out.join("section.csv"),
        "id,x_m,z_m,ux_m,uz_m,vx_m_s,vz_m_s",
        section.iter().map(|p| {
            format!(
                "{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
                p.id, p.x_m, p.z_m, p.ux_m, p.uz_m, p.vx_m_s, p.vz_m_s
            )
        }),
        written,
    )?;
    let rotation = reference.and_then(|r| rotation_stats(r, state, opts.rotation_bin_deg));
    let kin = Kinematics {
        reference: reference.map(|r| r.label.clone()),
        rotation: rotation.clone(),
        shear_band: shear_band(reference, state, opts.shear_band_layer_m),
        section_bodies: section.len(),
    };
    write_json(&out.join("kinematics.json"), &kin, written)?;
    picture(
        &plots::RoseFigure {
            histogram: &m.polar_histogram,
            fit: m.rothenburg_bathurst,
        },
        &out.join("rose"),
        opts,
        written,
    )?;
    picture(
        &plots::ForceChainFigure {
            state,
            above_mean_only: opts.strong_chains_only,
        },
        &out.join("force_chains"),
        opts,
        written,
    )?;
    picture(
        &plots::DepthFigure {
            profile: &m.depth_profile,
        },
        &out.join("depth_profile"),
        opts,
        written,
    )?;
    picture(
        &plots::DisplacementFigure {
            section: &section,
            velocity: reference.is_none(),
        },
        &out.join(if reference.is_some() {
            "displacement"
        } else {
            "velocity"
        }),
        opts,
        written,
    )?;
    if let Some(r) = &rotation {
        write_csv(
            &out.join("rotation_histogram.csv"),
            "from_deg,to_deg,bodies",
            r.histogram
                .iter()
                .map(|b| format!("{},{},{}", b.from, b.to, b.count)),
            written,
        )?;
        picture(
            &plots::HistogramFigure {
                bins: &r.histogram,
                caption: "Particle rotation since the reference state",
                x_label: "rotation, degrees",
            },
            &out.join("rotation_histogram"),
            opts,
            written,
        )?;
    }
    Ok(m)
}

fn write_curve(
    a: &CurveAnalysis,
    out: &Path,
    opts: &AnalyzeOptions,
    written: &mut Vec<PathBuf>,
) -> Result<(), DataError> {
    write_json(&out.join("curve_analysis.json"), a, written)?;
    write_csv(
        &out.join("stress_dilatancy.csv"),
        "shear_strain_percent,dilation_rate,dilatancy_ratio,stress_ratio,dilatancy_angle_deg",
        a.stress_dilatancy.iter().map(|d| {
            format!(
                "{:.6},{:.6e},{:.6e},{:.6e},{:.6e}",
                d.shear_strain_percent,
                d.dilation_rate,
                d.dilatancy_ratio,
                d.stress_ratio,
                d.dilatancy_angle_deg
            )
        }),
        written,
    )?;
    picture(
        &plots::StressDilatancyFigure { curve: a },
        &out.join("stress_dilatancy"),
        opts,
        written,
    )
}

/// Strength envelope of several runs (each a run directory with `curve.csv`, or a curve file
/// itself), written to `out` as `envelope.json`, `envelope.csv` and two pictures:
/// `envelope.svg`/`.png` (the fit) and `curves.svg`/`.png` (the runs' τ–ε and εv–ε curves on
/// common axes, a line per run). `sigma_c_pa` defaults to 130 MPa.
pub fn analyze_envelope(
    runs: &[PathBuf],
    out: &Path,
    sigma_c_pa: Option<f64>,
    opts: &AnalyzeOptions,
) -> Result<(StrengthEnvelope, Vec<PathBuf>), DataError> {
    let sigma_c = sigma_c_pa.unwrap_or(DEFAULT_SIGMA_C_PA);
    let mut points = Vec::new();
    let mut residuals_kpa = Vec::new();
    let mut curves = Vec::new();
    for run in runs {
        let path = if run.is_dir() {
            run.join("curve.csv")
        } else {
            run.clone()
        };
        let curve = read_curve_csv(&path)?;
        let a = analyze_curve(&curve, &opts.curve, &path)?;
        let name = if run.is_dir() {
            run
        } else {
            run.parent().unwrap_or(run)
        };
        points.push(EnvelopePoint {
            run: name.file_name().map_or_else(
                || name.display().to_string(),
                |s| s.to_string_lossy().into_owned(),
            ),
            normal_stress_pa: a.normal_stress_at_peak_kpa * 1e3,
            peak_shear_stress_pa: a.peak_shear_stress_kpa * 1e3,
        });
        residuals_kpa.push(a.residual_shear_stress_kpa);
        let label = format!(
            "{} ({:.0} kPa)",
            points.last().map_or("", |p| p.run.as_str()),
            a.normal_stress_at_peak_kpa
        );
        curves.push((label, curve));
    }
    let env = fit_envelope(points, sigma_c).ok_or_else(|| {
        DataError::new(format!(
            "strength envelope needs at least two runs at distinct positive normal stresses with positive peak shear stress (got {})",
            runs.len()
        ))
    })?;
    let mut written = Vec::new();
    create_dir(out)?;
    write_json(&out.join("envelope.json"), &env, &mut written)?;
    write_csv(
        &out.join("envelope.csv"),
        "run,normal_stress_kpa,peak_shear_stress_kpa,normalised_normal_stress,normalised_peak_shear_stress,fitted_peak_shear_stress_kpa,residual_shear_stress_kpa",
        env.points.iter().zip(&residuals_kpa).map(|(p, residual_kpa)| {
            format!(
                "{},{:.6},{:.6},{:.6e},{:.6e},{:.6},{:.6}",
                p.run,
                p.normal_stress_pa * 1e-3,
                p.peak_shear_stress_pa * 1e-3,
                p.normal_stress_pa / sigma_c,
                p.peak_shear_stress_pa / sigma_c,
                env.peak_shear_stress_pa(p.normal_stress_pa) * 1e-3,
                residual_kpa
            )
        }),
        &mut written,
    )?;
    picture(
        &plots::EnvelopeFigure { envelope: &env },
        &out.join("envelope"),
        opts,
        &mut written,
    )?;
    picture(
        &plots::CurvesFigure {
            runs: curves.iter().map(|(l, c)| (l.as_str(), &c[..])).collect(),
        },
        &out.join("curves"),
        opts,
        &mut written,
    )?;
    Ok((env, written))
}

/// Compare runs (`shear analyze series RUNDIR...`): `series.json`, `series.csv` and
/// `series.svg`/`.png` (peak shear stress and largest contact force against VCI, a line per
/// fouling model and normal stress), the contact network read at state `label`.
pub fn analyze_series(
    runs: &[PathBuf],
    out: &Path,
    label: &str,
    opts: &AnalyzeOptions,
) -> Result<(Vec<SeriesRun>, Vec<PathBuf>), DataError> {
    if runs.is_empty() {
        return Err(DataError::new("a series needs at least one run directory"));
    }
    let series = read_series(runs, label)?;
    let groups = group_series(&series);
    let mut written = Vec::new();
    create_dir(out)?;
    write_json(&out.join("series.json"), &series, &mut written)?;
    write_csv(
        &out.join("series.csv"),
        "run,fouling,vci_percent,normal_stress_kpa,peak_shear_stress_kpa,peak_stress_ratio,max_dilation_percent,geogrid,broken_bonds,contacts,ballast_contacts,ballast_coordination_number,mean_contact_force_n,max_contact_force_n,fines_variant",
        series.iter().map(|r| {
            format!(
                "{},{},{:.3},{:.3},{:.3},{:.4},{:.3},{},{},{},{},{},{:.4},{:.3},{}",
                r.run,
                r.fouling,
                r.vci_percent,
                r.normal_stress_kpa,
                r.peak_shear_stress_kpa,
                r.peak_stress_ratio,
                r.max_dilation_percent,
                r.geogrid,
                r.broken_bonds.map_or(String::new(), |b| b.to_string()),
                r.contacts,
                r.ballast_contacts,
                r.ballast_coordination_number
                    .map_or(String::new(), |c| format!("{c:.4}")),
                r.mean_contact_force_n,
                r.max_contact_force_n,
                r.fines_variant
            )
        }),
        &mut written,
    )?;
    picture(
        &plots::SeriesFigure {
            runs: &series,
            groups: &groups,
        },
        &out.join("series"),
        opts,
        &mut written,
    )?;
    Ok((series, written))
}

/// Compare runs of one test (`shear analyze compare RUNDIR...`): `compare.json`, `compare.csv`
/// (a row per run and band of shear strain `band_percent` wide, with its difference from the
/// first run) and `compare.svg`/`.png` (the runs' τ–ε and εv–ε curves, a line per run).
pub fn analyze_compare(
    runs: &[PathBuf],
    out: &Path,
    band_percent: f64,
    opts: &AnalyzeOptions,
) -> Result<(Vec<ComparedRun>, Vec<PathBuf>), DataError> {
    let compared = compare_runs(runs, band_percent)?;
    let mut written = Vec::new();
    create_dir(out)?;
    write_json(&out.join("compare.json"), &compared, &mut written)?;
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:e}"));
    write_csv(
        &out.join("compare.csv"),
        "run,shear_velocity_m_s,time_step_s,inertial_number,local_damping,damping_ratio,peak_shear_stress_kpa,peak_difference_percent,max_dilation_percent,from_percent,to_percent,shear_stress_kpa,difference_percent",
        compared.iter().flat_map(|r| {
            r.bands.iter().map(move |b| {
                format!(
                    "{},{},{},{},{},{},{:.4},{:.3},{:.4},{},{},{:.4},{}",
                    r.run,
                    opt(r.shear_velocity_m_s),
                    opt(r.time_step_s),
                    opt(r.inertial_number),
                    r.local_damping.map_or(String::new(), |a| a.to_string()),
                    r.damping_ratio.map_or(String::new(), |z| z.to_string()),
                    r.peak_shear_stress_kpa,
                    r.peak_difference_percent,
                    r.max_dilation_percent,
                    b.from_percent,
                    b.to_percent,
                    b.shear_stress_kpa,
                    b.difference_percent
                        .map_or(String::new(), |d| format!("{d:.3}"))
                )
            })
        }),
        &mut written,
    )?;
    let labels: Vec<String> = compared.iter().map(ComparedRun::label).collect();
    picture(
        &plots::CurvesFigure {
            runs: labels
                .iter()
                .zip(&compared)
                .map(|(l, r)| (l.as_str(), &r.curve[..]))
                .collect(),
        },
        &out.join("compare"),
        opts,
        &mut written,
    )?;
    Ok((compared, written))
}
