//! `[fouling]`: a fouled specimen, by fines in the voids or by reduced ballast friction.

use ballast_core::Material;
use serde::{Deserialize, Serialize};

use crate::fines::FinesOptions;
use crate::fouling::FoulingModel;
use crate::vci::{self, FinesContact, FinesPreset};

/// Contact constants and grain of one fines preset, each optional (the preset's value, where it
/// has one, is used otherwise).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FinesMaterialSection {
    /// Radius of one fine, m.
    pub radius_m: Option<f64>,
    /// Density of one fine, kg/m³.
    pub density_kg_m3: Option<f64>,
    /// Normal stiffness of one fine, N/m (the pair with ballast is in series).
    pub kn_n_m: Option<f64>,
    /// Shear stiffness, N/m.
    pub ks_n_m: Option<f64>,
    /// μ.
    pub friction: Option<f64>,
    /// Critical damping ratio of the contact dashpots.
    pub damping_ratio: Option<f64>,
    /// Rolling friction μ_r (PFC3D's rolling-resistance linear law on every contact of a
    /// fine; none by default, as in the seeds).
    pub rolling_friction: Option<f64>,
    /// Work of adhesion w, J/m² (the `adhesive` law on every contact of a fine: the DMT pull
    /// 2π·w·R̄; none by default, as in the seeds' DEM).
    pub adhesion_j_m2: Option<f64>,
    /// Void ratio e_f of the fouling material in the VCI.
    pub void_ratio: Option<f64>,
}

/// `[fouling]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FoulingSection {
    /// `fines` (fines of `preset` in the voids) or `reduced-friction` (ballast friction
    /// lowered by VCI, seed 001 Table 2).
    pub model: String,
    /// Target VCI, %.
    pub vci_percent: f64,
    /// `coal` or `clay` (model `fines`).
    #[serde(default = "coal")]
    pub preset: String,
    /// Random seed of the placement of the fines.
    #[serde(default = "one_u64")]
    pub seed: u64,
    /// Fines are placed at this fraction of their radius (0 < f ≤ 1) and grown to full size
    /// in the box before consolidation (f < 1 reaches VCIs that random placement jams below).
    #[serde(default = "one")]
    pub placement_radius_factor: f64,
    /// Model `fines`: also lower the ballast friction by VCI (seed 001's proposed method: the
    /// fines coat the rock surfaces, its Table 2's friction of the fouled assembly).
    #[serde(default)]
    pub coating: bool,
    /// Fines advanced once every this many test steps, by that many steps at once
    /// (multi-rate stepping, `ballast_solver::multirate`): 0 (default) takes the largest
    /// ratio whose step stays within `test.safety_factor` of the fines' own critical step
    /// (10 for coal in the Wollongong box); 1 advances them every step like the ballast.
    #[serde(default)]
    pub step_ratio: u32,
    /// Coal fines: overrides of the preset.
    #[serde(default)]
    pub coal: Option<FinesMaterialSection>,
    /// Clay fines: the contact constants (seed 004 does not print them) and overrides.
    #[serde(default)]
    pub clay: Option<FinesMaterialSection>,
}

fn coal() -> String {
    "coal".into()
}
fn one_u64() -> u64 {
    1
}
fn one() -> f64 {
    1.0
}

/// The model names of `[fouling] model`.
pub const FOULING_MODELS: [&str; 2] = ["fines", "reduced-friction"];

/// Fines of a fouled scene: their contact material, how they are placed and the target VCI.
#[derive(Debug, Clone, PartialEq)]
pub struct FinesSetup {
    /// Contact material (named `fines-<preset>`).
    pub material: Material,
    /// Placement options (radius, e_f, seed, placement factor).
    pub options: FinesOptions,
    /// Target VCI, %.
    pub vci_percent: f64,
    /// The preset with the scene's values.
    pub preset: FinesPreset,
    /// `step_ratio` of the section (0: automatic).
    pub step_ratio: u32,
}

impl FoulingSection {
    /// Check every value; the error names the field.
    pub fn validate(&self) -> Result<(), String> {
        self.model()?;
        if let Some(f) = self.fines()? {
            f.material
                .validate()
                .map_err(|e| format!("fouling.{}: {e}", self.preset))?;
        }
        Ok(())
    }

    /// The fouling model.
    pub fn model(&self) -> Result<FoulingModel, String> {
        let v = self.vci_percent;
        if !(v.is_finite() && (0.0..=100.0).contains(&v)) {
            return Err(format!("fouling.vci_percent must be in [0, 100] (got {v})"));
        }
        match self.model.as_str() {
            "fines" => Ok(FoulingModel::Fines {
                preset: self.preset_with_overrides()?,
                vci_percent: v,
                coating: self.coating,
            }),
            "reduced-friction" => Ok(FoulingModel::ReducedFriction { vci_percent: v }),
            m => Err(format!(
                "fouling.model '{m}' is not a fouling model ({})",
                FOULING_MODELS.join(", ")
            )),
        }
    }

    fn overrides(&self) -> Option<&FinesMaterialSection> {
        match self.preset.as_str() {
            "coal" => self.coal.as_ref(),
            "clay" => self.clay.as_ref(),
            _ => None,
        }
    }

    /// The `[fouling.<preset>]` table of the preset in use, made empty where the scene has
    /// none; `None` for a preset that is not coal or clay.
    pub fn overrides_mut(&mut self) -> Option<&mut FinesMaterialSection> {
        match self.preset.as_str() {
            "coal" => Some(self.coal.get_or_insert_with(Default::default)),
            "clay" => Some(self.clay.get_or_insert_with(Default::default)),
            _ => None,
        }
    }

    /// The preset named by `preset` with the values of its `[fouling.<preset>]` table.
    pub fn preset_with_overrides(&self) -> Result<FinesPreset, String> {
        let mut p = vci::preset(&self.preset).map_err(|_| {
            format!(
                "fouling.preset '{}' is not a preset (coal, clay)",
                self.preset
            )
        })?;
        let Some(o) = self.overrides() else {
            return Ok(p);
        };
        let name = p.name;
        let check = |field: &str, v: Option<f64>, ok: fn(f64) -> bool, want: &str| match v {
            Some(x) if !(x.is_finite() && ok(x)) => {
                Err(format!("fouling.{name}.{field} must be {want} (got {x})"))
            }
            _ => Ok(v),
        };
        if let Some(r) = check("radius_m", o.radius_m, |x| x > 0.0, "> 0")? {
            p.grain_radius_m = r;
        }
        if let Some(d) = check("density_kg_m3", o.density_kg_m3, |x| x > 0.0, "> 0")? {
            p.particle_density_kg_m3 = d;
        }
        if let Some(e) = check("void_ratio", o.void_ratio, |x| x >= 0.0, "≥ 0")? {
            p.index.void_ratio = e;
        }
        let kn = check("kn_n_m", o.kn_n_m, |x| x > 0.0, "> 0")?;
        let ks = check("ks_n_m", o.ks_n_m, |x| x >= 0.0, "≥ 0")?;
        let mu = check("friction", o.friction, |x| x >= 0.0, "≥ 0")?;
        if kn.is_some() || ks.is_some() || mu.is_some() {
            let base = p.contact;
            let pick = |v: Option<f64>, f: fn(&FinesContact) -> f64, field: &str| {
                v.or(base.as_ref().map(f)).ok_or_else(|| {
                    format!(
                        "fouling.{name}.{field} is missing: the {name} preset has no contact \
                         constants, give kn_n_m, ks_n_m and friction"
                    )
                })
            };
            p.contact = Some(FinesContact {
                kn_n_m: pick(kn, |c| c.kn_n_m, "kn_n_m")?,
                ks_n_m: pick(ks, |c| c.ks_n_m, "ks_n_m")?,
                friction: pick(mu, |c| c.friction, "friction")?,
            });
        }
        Ok(p)
    }

    /// The fines to place, when the model is `fines`.
    pub fn fines(&self) -> Result<Option<FinesSetup>, String> {
        let FoulingModel::Fines {
            preset,
            vci_percent,
            ..
        } = self.model()?
        else {
            return Ok(None);
        };
        let name = preset.name;
        let c = preset.contact.ok_or_else(|| {
            format!(
                "fouling.{name}.kn_n_m is missing: the {name} preset has no contact constants \
                 (seed 004 does not print them); give [fouling.{name}] kn_n_m, ks_n_m and friction"
            )
        })?;
        let damping = self
            .overrides()
            .and_then(|o| o.damping_ratio)
            .unwrap_or(0.0);
        let rolling = self
            .overrides()
            .and_then(|o| o.rolling_friction)
            .unwrap_or(0.0);
        let adhesion = self
            .overrides()
            .and_then(|o| o.adhesion_j_m2)
            .unwrap_or(0.0);
        let material = Material {
            name: format!("fines-{name}"),
            density_kg_m3: preset.particle_density_kg_m3,
            kn_n_m: c.kn_n_m,
            ks_n_m: c.ks_n_m,
            friction: c.friction,
            damping_ratio: damping,
            rolling_friction: rolling,
            adhesion_j_m2: adhesion,
        };
        let f = self.placement_radius_factor;
        if !(f.is_finite() && f > 0.0 && f <= 1.0) {
            return Err(format!(
                "fouling.placement_radius_factor must be in (0, 1] (got {f})"
            ));
        }
        let mut options = FinesOptions::from_preset(&preset, self.seed);
        options.placement_radius_factor = f;
        Ok(Some(FinesSetup {
            material,
            options,
            vci_percent,
            preset,
            step_ratio: self.step_ratio,
        }))
    }
}
