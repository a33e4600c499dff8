//! Files of a direct shear run: state snapshots and `summary.json`.

use std::path::Path;

use ballast_core::snapshot::{write_bodies_csv, write_contacts_csv};
use ballast_core::CurvePoint;
use ballast_solver::World;
use serde::Serialize;

/// Shear strains (%) at which states are saved, with their labels; the end is saved as `end`.
pub const STATE_STRAINS: [(f64, &str); 4] = [
    (0.0, "strain_00pct"),
    (3.0, "strain_03pct"),
    (5.0, "strain_05pct"),
    (10.0, "strain_10pct"),
];

/// Write `dir/states/<label>/{bodies.csv, contacts.csv, state.json}`.
pub fn write_state(dir: &Path, label: &str, world: &World, at: &CurvePoint) -> Result<(), String> {
    let d = dir.join("states").join(label);
    std::fs::create_dir_all(&d).map_err(|e| format!("{}: {e}", d.display()))?;
    write_bodies_csv(&d.join("bodies.csv"), &world.snapshot_bodies()).map_err(|e| e.to_string())?;
    write_contacts_csv(&d.join("contacts.csv"), &world.snapshot_contacts())
        .map_err(|e| e.to_string())?;
    let info = serde_json::json!({
        "shear_displacement_mm": at.shear_displacement_mm,
        "shear_strain_percent": at.shear_strain_percent,
        "shear_stress_kpa": at.shear_stress_kpa,
        "normal_stress_kpa": at.normal_stress_kpa,
        "vertical_strain_percent": at.vertical_strain_percent,
    });
    let p = d.join("state.json");
    std::fs::write(&p, serde_json::to_string_pretty(&info).unwrap_or_default())
        .map_err(|e| format!("{}: {e}", p.display()))
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// kPa.
    pub peak_shear_stress_kpa: f64,
    /// %.
    pub shear_strain_at_peak_percent: f64,
    /// % (largest vertical strain, dilation positive).
    pub max_dilation_percent: f64,
    /// τ/σn at the peak.
    pub peak_stress_ratio: f64,
    /// Porosity of the specimen at the start of shearing.
    pub porosity: f64,
    /// The same with the clumps' sphere-union volumes instead of the templates' true volumes
    /// (what the DEM particles occupy; a porosity from pebble volumes).
    pub porosity_sphere_union: f64,
    /// Bodies.
    pub clumps: usize,
    /// Spheres of all bodies.
    pub spheres: usize,
    /// Steps of the shear stage (consolidation included).
    pub steps: u64,
    /// s.
    pub time_step_s: f64,
    /// Wall time of the whole run, s.
    pub wall_seconds: f64,
    /// I = γ̇·d50/√(σn/ρ).
    pub inertial_number: f64,
    /// Descent speed of the plate at the end of the consolidation, m/s (positive: the
    /// specimen still compacts under σn; above 1 % of the shear velocity a warning says so).
    pub consolidation_creep_m_s: f64,
    /// Target σn, kPa.
    pub normal_stress_kpa: f64,
    /// Particle shape.
    pub shape: String,
    /// Shear velocity, m/s.
    pub shear_velocity_m_s: f64,
    /// Whether the run reached its shear displacement (false when stopped).
    pub complete: bool,
    /// Why the run stopped early (an instability), when it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Fouling model (`fines-coal`, `fines-clay`, `reduced-friction`), when fouled.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fouling: Option<String>,
    /// Fines placed in the voids.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fines: Option<usize>,
    /// VCI of the fines placed, or the VCI the reduced friction stands for, %.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub vci_percent: Option<f64>,
    /// Test steps per step of the fines (multi-rate stepping; 1: every step), with fines.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fines_step_ratio: Option<u32>,
    /// Work of adhesion of the fines, J/m² (the `adhesive` law; 0 for none), with fines.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fines_adhesion_j_m2: Option<f64>,
    /// Friction coefficient of the fines' material (a fine against the rock gets
    /// min(μ_fines, μ_ballast)), with fines.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fines_friction: Option<f64>,
    /// Normal stiffness of the fines' material, N/m (kn = ks unless the scene says otherwise),
    /// with fines.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fines_kn_n_m: Option<f64>,
    /// Rolling friction μ_r of the fines' material (the `rrlinear` law; 0 for none), with
    /// fines.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fines_rolling_friction: Option<f64>,
    /// Ballast–ballast friction of the test.
    pub ballast_friction: f64,
    /// PFC local damping α while shearing.
    pub local_damping: f64,
    /// Critical damping ratio ζ of the dashpots between ballast particles.
    pub damping_ratio: f64,
    /// Which half of the box moved: `lower` or `upper`.
    pub moving_half: String,
    /// What local damping damped against while shearing: `world` or `box-halves`.
    pub local_damping_frame: String,
    /// Shear displacement over which the moving half accelerated from rest, m.
    pub shear_start_m: f64,
    /// Geogrid bonds broken during the test.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub broken_bonds: Option<u64>,
    /// Largest strain of the geogrid in the shear direction (x-ribs) at the end, %.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub geogrid_max_strain_percent: Option<f64>,
}

/// Peak and max dilation of a curve: (τ_peak kPa, strain at peak %, ratio, max εv %).
pub fn peak(curve: &[CurvePoint]) -> (f64, f64, f64, f64) {
    let p = curve
        .iter()
        .max_by(|a, b| a.shear_stress_kpa.total_cmp(&b.shear_stress_kpa))
        .copied()
        .unwrap_or_default();
    let dil = curve
        .iter()
        .map(|c| c.vertical_strain_percent)
        .fold(f64::NEG_INFINITY, f64::max);
    let ratio = if p.normal_stress_kpa > 0.0 {
        p.shear_stress_kpa / p.normal_stress_kpa
    } else {
        0.0
    };
    (
        p.shear_stress_kpa,
        p.shear_strain_percent,
        ratio,
        if dil.is_finite() { dil } else { 0.0 },
    )
}

/// Write `summary.json`.
pub fn write_summary(dir: &Path, s: &Summary) -> Result<(), String> {
    let p = dir.join("summary.json");
    std::fs::write(
        &p,
        serde_json::to_string_pretty(s).unwrap_or_default() + "\n",
    )
    .map_err(|e| format!("{}: {e}", p.display()))
}

/// The optional MCAP recording and ParaView series of a shear stage: one frame per curve row.
pub struct Recorders {
    mcap: Option<ballast_io::McapRecorder>,
    vtk: Option<ballast_io::VtkWriter>,
    frame: ballast_io::Frame,
}

impl Recorders {
    /// Open what `opts` asks for.
    pub fn open(opts: &crate::outputs::Recording) -> Result<Self, String> {
        let mcap = match &opts.record {
            Some(p) => Some(ballast_io::McapRecorder::create(p).map_err(|e| e.to_string())?),
            None => None,
        };
        let vtk = match &opts.vtk {
            Some(p) => Some(ballast_io::VtkWriter::new(p).map_err(|e| e.to_string())?),
            None => None,
        };
        Ok(Self {
            mcap,
            vtk,
            frame: ballast_io::Frame::default(),
        })
    }

    /// One frame: the world and the curve row; `servo_error_percent` is (σn − target)/target.
    pub fn write(&mut self, world: &World, p: &CurvePoint, target_kpa: f64) -> Result<(), String> {
        if self.mcap.is_none() && self.vtk.is_none() {
            return Ok(());
        }
        crate::outputs::frame_of(world, &mut self.frame);
        let f = &mut self.frame;
        f.set_scalar("shear_displacement_mm", p.shear_displacement_mm);
        f.set_scalar("shear_strain_percent", p.shear_strain_percent);
        f.set_scalar("shear_stress_kpa", p.shear_stress_kpa);
        f.set_scalar("normal_stress_kpa", p.normal_stress_kpa);
        f.set_scalar("vertical_strain_percent", p.vertical_strain_percent);
        f.set_scalar(
            "servo_error_percent",
            100.0 * (p.normal_stress_kpa - target_kpa) / target_kpa,
        );
        if let Some(r) = &mut self.mcap {
            r.write_frame(f).map_err(|e| e.to_string())?;
        }
        if let Some(v) = &mut self.vtk {
            v.write_frame(f).map_err(|e| e.to_string())?;
        }
        Ok(())
    }

    /// Close the files properly (also on Ctrl-C).
    pub fn finish(&mut self) -> Result<(), String> {
        if let Some(r) = &mut self.mcap {
            r.finish().map_err(|e| e.to_string())?;
        }
        if let Some(v) = &mut self.vtk {
            v.finish().map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}
