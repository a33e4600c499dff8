//! The direct shear scene (TOML). Unknown fields are errors; every error names the field.
//!
//! See `fixtures/scenes/direct_shear_fresh.toml` for every field with its meaning, and
//! `direct_shear_fouled.toml`, `direct_shear_geogrid.toml` for the optional `[fouling]` and
//! `[geogrid]` sections.

mod fouling;
mod geogrid;

pub use fouling::{FinesMaterialSection, FinesSetup, FoulingSection, FOULING_MODELS};
pub use geogrid::GeogridSection;

use std::path::{Path, PathBuf};

use ballast_boundary::{DampingFrame, MovingHalf, ShearBox};
use ballast_core::Material;
use serde::{Deserialize, Serialize};

/// `[box]`: the two-half shear box.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoxSection {
    /// L, m.
    pub length_m: f64,
    /// B, m.
    pub width_m: f64,
    /// H of both halves together, m.
    pub height_m: f64,
}

/// Particle shape of the specimen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    /// Equal-volume clumps of the template library.
    Clumps,
    /// The equal-volume spheres themselves.
    Spheres,
}

/// `[specimen]`: how the specimen is prepared.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpecimenSection {
    /// Sieve file, relative to the scene file.
    pub gradation: PathBuf,
    /// All sizes of the gradation multiplied by this (1 = as given).
    #[serde(default = "one")]
    pub size_scale: f64,
    /// Directory of clump templates (`*.json`), relative to the scene file.
    pub templates: PathBuf,
    /// `clumps` or `spheres`.
    #[serde(default = "clumps")]
    pub shape: Shape,
    /// Target porosity of the specimen (templates' true volumes).
    pub porosity: f64,
    /// Random seed.
    #[serde(default = "one_u64")]
    pub seed: u64,
    /// Friction while packing (lower packs denser).
    #[serde(default)]
    pub packing_friction: f64,
    /// Stress of the top plate while compacting, Pa.
    pub precompaction_stress_pa: f64,
    /// Most steps of the pre-compaction (default: 0.1 s of steps, at most 60 000). It ends
    /// earlier once the packing is at rest; at the cap the run warns how far from rest it is.
    /// (Always serialized, as `test.consolidation_max_steps`.)
    #[serde(default)]
    pub precompaction_max_steps: Option<u64>,
}

/// A stage's step cap: `given`, else `default_s` of steps of `dt_s`, at most 60 000.
fn step_cap(given: Option<u64>, default_s: f64, dt_s: f64) -> u64 {
    given.unwrap_or(((default_s / dt_s) as u64).min(60_000))
}

impl SpecimenSection {
    /// The pre-compaction's step cap for time step `dt_s` (default 0.1 s of steps).
    pub fn precompaction_cap(&self, dt_s: f64) -> u64 {
        step_cap(self.precompaction_max_steps, 0.1, dt_s)
    }
}

/// `[ballast]` and `[walls]` contact constants (linear law, PFC-style per-body stiffness).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSection {
    /// kg/m³ (walls: ignored, default 1).
    #[serde(default = "one")]
    pub density_kg_m3: f64,
    /// N/m.
    pub kn_n_m: f64,
    /// N/m.
    pub ks_n_m: f64,
    /// μ.
    pub friction: f64,
    /// Critical damping ratio ζ of the contact dashpots. Between particles the larger of the
    /// two materials' ζ; `[walls]` sets the ζ of every wall contact on its own (PFC: ball–facet
    /// contacts have a model of their own), so ballast dashpots need not act on the plate.
    #[serde(default)]
    pub damping_ratio: f64,
    /// Rolling friction μ_r (PFC3D's rolling-resistance linear law; 0 = none).
    #[serde(default)]
    pub rolling_friction: f64,
    /// Work of adhesion w of the `adhesive` law, J/m² (0 = none).
    #[serde(default)]
    pub adhesion_j_m2: f64,
}

/// `[test]`: the shear stage.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TestSection {
    /// σn target, Pa.
    pub normal_stress_pa: f64,
    /// Shear to this displacement, m.
    pub shear_displacement_m: f64,
    /// Velocity of the lower half, m/s.
    pub shear_velocity_m_s: f64,
    /// Fraction of the critical time step.
    pub safety_factor: f64,
    /// PFC local damping α of the consolidation and, unless `shear_local_damping` says
    /// otherwise, of the shearing.
    pub local_damping: f64,
    /// PFC local damping α while shearing (default: `local_damping`). Local damping acts on
    /// velocities in the world frame, so in a test where half the box moves it is not frame
    /// invariant (docs/direct-shear.md); 0 shears with friction alone after a damped
    /// consolidation. (Always serialized, as `consolidation_max_steps`.)
    #[serde(default)]
    pub shear_local_damping: Option<f64>,
    /// What local damping damps against: `world` (PFC3D, default) or `box-halves` (each
    /// particle's velocity relative to the half of the box holding its centre, so the moving
    /// half's particles are not dragged; `ballast_boundary::DampingFrame`).
    #[serde(default)]
    pub local_damping_frame: DampingFrame,
    /// Servo: fraction of the stress error corrected per step.
    #[serde(default = "half")]
    pub servo_alpha: f64,
    /// Servo: largest plate speed, m/s.
    pub servo_max_speed_m_s: f64,
    /// Servo: integral fraction β (0 = proportional only; default 0.01, an integral time of
    /// about 1/β steps), which removes the lag of a proportional servo behind dilation.
    #[serde(default = "servo_integral")]
    pub servo_integral_fraction: f64,
    /// Mass of the top plate, kg (its weight adds to σn, seed 001 Eq. 3).
    #[serde(default)]
    pub plate_mass_kg: f64,
    /// A curve row every this much shear displacement, m.
    pub output_every_m: f64,
    /// Most steps of the consolidation before shearing starts (default: 0.06 s of steps, at
    /// most 60 000). A loose specimen that reaches the cap is still compacting: the run prints
    /// its plate creep. (Always serialized: checkpoints hold the scene in a format that is
    /// not self-describing.)
    #[serde(default)]
    pub consolidation_max_steps: Option<u64>,
    /// The consolidation is at rest once the plate is slower than this, m/s (default: 1 % of
    /// `shear_velocity_m_s`). A rate check consolidates once, at the test's rate; a value
    /// that does not scale with the rate lets it start from a fully rested specimen.
    /// (Always serialized, as `consolidation_max_steps`.)
    #[serde(default)]
    pub consolidation_rest_speed_m_s: Option<f64>,
    /// Which half moves while shearing: `lower` (the laboratory test, default) or `upper`
    /// (the upper half and plate at −v). The same test in another frame; only local damping
    /// tells them apart (docs/direct-shear.md).
    #[serde(default)]
    pub moving_half: MovingHalf,
    /// Shear displacement over which the moving half accelerates uniformly from rest to the
    /// shear velocity, m (default 0: at full speed from the first step). A half started at
    /// full speed in one step sends a compression wave of about ρ·c·v into the specimen
    /// (`ballast_boundary::shear_start_velocity_m_s`).
    #[serde(default)]
    pub shear_start_m: f64,
}

impl TestSection {
    /// Plate speed below which the consolidation is at rest, m/s (default 1 % of the shear
    /// velocity).
    pub fn consolidation_rest_speed(&self) -> f64 {
        self.consolidation_rest_speed_m_s
            .unwrap_or(0.01 * self.shear_velocity_m_s)
    }

    /// The consolidation's step cap for time step `dt_s` (default 0.06 s of steps).
    pub fn consolidation_cap(&self, dt_s: f64) -> u64 {
        step_cap(self.consolidation_max_steps, 0.06, dt_s)
    }
}

/// A direct shear scene.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DirectShearScene {
    /// Box.
    #[serde(rename = "box")]
    pub shear_box: BoxSection,
    /// Specimen.
    pub specimen: SpecimenSection,
    /// Particles.
    pub ballast: MaterialSection,
    /// Walls.
    pub walls: MaterialSection,
    /// Shear stage.
    pub test: TestSection,
    /// Fouling (fines in the voids or reduced ballast friction); none: fresh ballast.
    #[serde(default)]
    pub fouling: Option<FoulingSection>,
    /// A geogrid at the shear plane.
    #[serde(default)]
    pub geogrid: Option<GeogridSection>,
    /// Directory that relative paths are taken from (not in the file).
    #[serde(skip)]
    pub base_dir: PathBuf,
}

fn one() -> f64 {
    1.0
}
fn one_u64() -> u64 {
    1
}
fn servo_integral() -> f64 {
    0.01
}

fn half() -> f64 {
    0.5
}
fn clumps() -> Shape {
    Shape::Clumps
}

/// Porosities a packing of ballast can reach by gravity and compaction.
pub const REACHABLE_POROSITY: (f64, f64) = (0.30, 0.60);

impl DirectShearScene {
    /// Read and check a scene file; errors name the file, line and field.
    pub fn from_file(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("{}: cannot read scene: {e}", path.display()))?;
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        Self::parse(&text, base).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Parse and check scene text; relative paths are taken from `base_dir`.
    pub fn parse(text: &str, base_dir: PathBuf) -> Result<Self, String> {
        let mut s: Self = toml::from_str(text).map_err(|e| e.to_string())?;
        s.base_dir = base_dir;
        s.validate()?;
        Ok(s)
    }

    /// Check every value; the error names the field.
    pub fn validate(&self) -> Result<(), String> {
        self.shear_box().validate()?;
        self.ballast_material()
            .validate()
            .map_err(|e| e.to_string())?;
        self.wall_material().validate().map_err(|e| e.to_string())?;
        let sp = &self.specimen;
        let (lo, hi) = REACHABLE_POROSITY;
        if !(sp.porosity.is_finite() && sp.porosity > lo && sp.porosity < hi) {
            return Err(format!(
                "specimen.porosity {} cannot be reached: a packing of ballast by gravity and compaction lies in ({lo}, {hi})",
                sp.porosity
            ));
        }
        let pos = |name: &str, v: f64| -> Result<(), String> {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(format!("{name} must be > 0 (got {v})"))
            }
        };
        pos("specimen.size_scale", sp.size_scale)?;
        if !(sp.precompaction_stress_pa.is_finite() && sp.precompaction_stress_pa >= 0.0) {
            return Err(format!(
                "specimen.precompaction_stress_pa must be ≥ 0 (0: none; got {})",
                sp.precompaction_stress_pa
            ));
        }
        if !(sp.packing_friction.is_finite() && sp.packing_friction >= 0.0) {
            return Err(format!(
                "specimen.packing_friction must be ≥ 0 (got {})",
                sp.packing_friction
            ));
        }
        let t = &self.test;
        pos("test.normal_stress_pa", t.normal_stress_pa)?;
        pos("test.shear_displacement_m", t.shear_displacement_m)?;
        pos("test.shear_velocity_m_s", t.shear_velocity_m_s)?;
        pos("test.servo_max_speed_m_s", t.servo_max_speed_m_s)?;
        pos("test.output_every_m", t.output_every_m)?;
        if !(t.safety_factor > 0.0 && t.safety_factor <= 1.0) {
            return Err(format!(
                "test.safety_factor must be in (0, 1] (got {})",
                t.safety_factor
            ));
        }
        if !(0.0..1.0).contains(&t.local_damping) {
            return Err(format!(
                "test.local_damping must be in [0, 1) (got {})",
                t.local_damping
            ));
        }
        if let Some(a) = t.shear_local_damping.filter(|a| !(0.0..1.0).contains(a)) {
            return Err(format!(
                "test.shear_local_damping must be in [0, 1) (got {a})"
            ));
        }
        if !(t.servo_alpha > 0.0 && t.servo_alpha <= 1.0) {
            return Err(format!(
                "test.servo_alpha must be in (0, 1] (got {})",
                t.servo_alpha
            ));
        }
        if !(0.0..=0.1).contains(&t.servo_integral_fraction) {
            return Err(format!(
                "test.servo_integral_fraction must be in [0, 0.1] (got {})",
                t.servo_integral_fraction
            ));
        }
        if !(t.shear_start_m.is_finite()
            && t.shear_start_m >= 0.0
            && t.shear_start_m < t.shear_displacement_m)
        {
            return Err(format!(
                "test.shear_start_m must be ≥ 0 and less than test.shear_displacement_m = {} m (got {})",
                t.shear_displacement_m, t.shear_start_m
            ));
        }
        if let Some(v) = t
            .consolidation_rest_speed_m_s
            .filter(|v| !(v.is_finite() && *v > 0.0))
        {
            return Err(format!(
                "test.consolidation_rest_speed_m_s must be > 0 (got {v})"
            ));
        }
        for (name, cap) in [
            (
                "specimen.precompaction_max_steps",
                self.specimen.precompaction_max_steps,
            ),
            ("test.consolidation_max_steps", t.consolidation_max_steps),
        ] {
            if cap == Some(0) {
                return Err(format!("{name} must be ≥ 1 (got 0)"));
            }
        }
        if !(t.plate_mass_kg.is_finite() && t.plate_mass_kg >= 0.0) {
            return Err(format!(
                "test.plate_mass_kg must be ≥ 0 (got {})",
                t.plate_mass_kg
            ));
        }
        if let Some(f) = &self.fouling {
            f.validate()?;
        }
        if let Some(g) = self.geogrid() {
            g.validate(self.shear_box.length_m, self.shear_box.width_m)?;
            if t.moving_half != MovingHalf::Lower {
                return Err(
                    "test.moving_half = \"upper\" is not supported with a [geogrid] (its clamps follow the lower half or the frame)"
                        .into(),
                );
            }
        }
        Ok(())
    }

    /// The fouling model, when the scene has a `[fouling]` section.
    pub fn fouling_model(&self) -> Result<Option<crate::FoulingModel>, String> {
        self.fouling.as_ref().map(|f| f.model()).transpose()
    }

    /// The fines to place, when the fouling model is `fines`.
    pub fn fines(&self) -> Result<Option<FinesSetup>, String> {
        match &self.fouling {
            Some(f) => f.fines(),
            None => Ok(None),
        }
    }

    /// The ballast friction of the test: the scene's, lowered by VCI with the
    /// `reduced-friction` fouling model (seed 001 Table 2).
    pub fn test_ballast_friction(&self) -> Result<f64, String> {
        let fresh = self.ballast.friction;
        match self.fouling_model()? {
            Some(m) => m
                .ballast_friction(fresh)
                .map_err(|e| format!("fouling: {e}")),
            None => Ok(fresh),
        }
    }

    /// The `[geogrid]` section when the grid is enabled.
    pub fn geogrid(&self) -> Option<&GeogridSection> {
        self.geogrid.as_ref().filter(|g| g.enabled)
    }

    /// The geogrid of the scene, when enabled. It lies on the shear plane z = H/2 on the side
    /// of the half that holds it: centres at H/2 + r_junction when clamped to the upper half,
    /// H/2 − r_junction when clamped to the lower half, so the moving walls of the other half
    /// slide past the clamped ends without meeting them.
    pub fn geogrid_spec(&self) -> Result<Option<crate::geogrid::GeogridSpec>, String> {
        let Some(g) = self.geogrid() else {
            return Ok(None);
        };
        let b = &self.shear_box;
        let mut spec = g.spec(b.length_m, b.width_m, 0.5 * b.height_m)?;
        spec.z_m += match spec.clamped_to {
            crate::geogrid::ClampedTo::UpperHalf => spec.junction_radius_m,
            crate::geogrid::ClampedTo::LowerHalf => -spec.junction_radius_m,
        };
        Ok(Some(spec))
    }

    /// The box geometry.
    pub fn shear_box(&self) -> ShearBox {
        let b = &self.shear_box;
        ShearBox {
            length_m: b.length_m,
            width_m: b.width_m,
            height_m: b.height_m,
            max_shear_m: self.test.shear_displacement_m,
            headroom_m: b.height_m,
        }
    }

    /// Material of the particles (index 0).
    pub fn ballast_material(&self) -> Material {
        material("ballast", &self.ballast)
    }

    /// Material of the walls (index 1).
    pub fn wall_material(&self) -> Material {
        material("walls", &self.walls)
    }

    /// Path of the gradation file.
    pub fn gradation_path(&self) -> PathBuf {
        self.base_dir.join(&self.specimen.gradation)
    }

    /// Path of the template directory.
    pub fn templates_dir(&self) -> PathBuf {
        self.base_dir.join(&self.specimen.templates)
    }
}

fn material(name: &str, m: &MaterialSection) -> Material {
    Material {
        name: name.into(),
        density_kg_m3: m.density_kg_m3,
        kn_n_m: m.kn_n_m,
        ks_n_m: m.ks_n_m,
        friction: m.friction,
        damping_ratio: m.damping_ratio,
        rolling_friction: m.rolling_friction,
        adhesion_j_m2: m.adhesion_j_m2,
    }
}
