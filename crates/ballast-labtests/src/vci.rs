//! The Void Contaminant Index (VCI) of fouled ballast, its inverse (how much fines a target VCI
//! needs) and presets for coal and clay fines.
//!
//! VCI is the bulk volume of the fines over the volume of the ballast voids, in percent. By
//! masses (seed 001 Eq. 1):
//!
//!   VCI = (1 + e_f)/e_b · G_sb/G_sf · M_f/M_b · 100
//!
//! and, since M = G_s·ρ_w·V_solid, equivalently VCI = (1 + e_f)·V_f/(e_b·V_b) · 100 with V_f,
//! V_b the solid volumes. By volume fractions of a total volume V_T (seed 002 Eq. 2):
//!
//!   VCI = (1 + e_f)·F_f/(1 − F_b) · 100,   F_f = V_f/V_T,  F_b = V_b/V_T.
//!
//! Seed 001 Table 2 lists V_fines/V_ballast = 0.107 / 0.214 / 0.370 at VCI 20 / 40 / 70 %.
//! With V_f/V_b = VCI/100 · e_b/(1 + e_f) the first two rows need e_b/(1 + e_f) = 0.535,
//! e.g. the specimen's e_b = 0.82 (porosity 0.45, seed 001) with e_f = 0.533 for the fines;
//! the 70 % row is 1.2 % below that line (0.370 instead of 0.3745), and its fines count
//! follows the printed 0.370.

use std::f64::consts::PI;
use std::fmt;

/// A bad VCI input; the message names the parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct VciError(pub String);

impl fmt::Display for VciError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for VciError {}

fn positive(name: &str, v: f64) -> Result<f64, VciError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(VciError(format!(
            "{name} must be a finite number > 0 (got {v})"
        )))
    }
}

fn non_negative(name: &str, v: f64) -> Result<f64, VciError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(VciError(format!(
            "{name} must be a finite number ≥ 0 (got {v})"
        )))
    }
}

/// Index properties of a granular material (seed 004 Table 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IndexProperties {
    /// Specific gravity of the solids G_s.
    pub specific_gravity: f64,
    /// Dry bulk density, kg/m³.
    pub bulk_density_kg_m3: f64,
    /// Void ratio e (voids over solids).
    pub void_ratio: f64,
}

impl IndexProperties {
    /// Dry bulk density from G_s and e: G_s·ρ_w/(1 + e), kg/m³ (ρ_w = 1000 kg/m³).
    pub fn bulk_density_from_void_ratio_kg_m3(&self) -> f64 {
        self.specific_gravity * 1000.0 / (1.0 + self.void_ratio)
    }
}

/// Contact constants of a fines preset for the linear law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinesContact {
    /// Normal stiffness, N/m.
    pub kn_n_m: f64,
    /// Shear stiffness, N/m.
    pub ks_n_m: f64,
    /// Friction coefficient μ.
    pub friction: f64,
}

/// A fouling material: the grain that stands for it in the model and its index properties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinesPreset {
    /// Name used in scenes and on the command line.
    pub name: &'static str,
    /// Radius of one fines sphere, m.
    pub grain_radius_m: f64,
    /// Density of one fines sphere, kg/m³.
    pub particle_density_kg_m3: f64,
    /// Contact constants, where the source gives them.
    pub contact: Option<FinesContact>,
    /// Specific gravity, bulk density and void ratio (seed 004 Table 1).
    pub index: IndexProperties,
}

/// Coal fines: spheres of 1.5 mm radius (d50), 1280 kg/m³, kn = ks = 1.27e4 N/m, μ = 0.2
/// (seed 001 Table 2); G_s 1.22, 715 kg/m³, e 0.707 (seed 004 Table 1).
pub const COAL: FinesPreset = FinesPreset {
    name: "coal",
    grain_radius_m: 1.5e-3,
    particle_density_kg_m3: 1280.0,
    contact: Some(FinesContact {
        kn_n_m: 1.27e4,
        ks_n_m: 1.27e4,
        friction: 0.2,
    }),
    index: IndexProperties {
        specific_gravity: 1.22,
        bulk_density_kg_m3: 715.0,
        void_ratio: 0.707,
    },
};

/// Clay fines: flocculated grains of 1.2 mm diameter (seed 004), solids of G_s 2.70 (so
/// 2700 kg/m³ per grain), 1178 kg/m³ bulk, e 1.207 (seed 004 Table 1). Seed 004's contact
/// constants are not in its text: give them as a material in the scene.
pub const CLAY: FinesPreset = FinesPreset {
    name: "clay",
    grain_radius_m: 0.6e-3,
    particle_density_kg_m3: 2700.0,
    contact: None,
    index: IndexProperties {
        specific_gravity: 2.70,
        bulk_density_kg_m3: 1178.0,
        void_ratio: 1.207,
    },
};

/// Granite ballast of seed 004 Table 1: G_s 2.66, 1432 kg/m³, e 0.858.
pub const BALLAST_SEED_004: IndexProperties = IndexProperties {
    specific_gravity: 2.66,
    bulk_density_kg_m3: 1432.0,
    void_ratio: 0.858,
};

/// The presets by name.
pub fn preset(name: &str) -> Result<FinesPreset, VciError> {
    match name {
        "coal" => Ok(COAL),
        "clay" => Ok(CLAY),
        _ => Err(VciError(format!(
            "fouling '{name}' is not a preset (coal, clay)"
        ))),
    }
}

/// VCI in percent from masses, void ratios and specific gravities (seed 001 Eq. 1):
/// (1 + e_f)/e_b · G_sb/G_sf · M_f/M_b · 100.
pub fn vci_percent_from_masses(
    fines: &IndexProperties,
    ballast: &IndexProperties,
    fines_mass_kg: f64,
    ballast_mass_kg: f64,
) -> Result<f64, VciError> {
    let e_f = non_negative("fines void_ratio", fines.void_ratio)?;
    let e_b = positive("ballast void_ratio", ballast.void_ratio)?;
    let g_f = positive("fines specific_gravity", fines.specific_gravity)?;
    let g_b = positive("ballast specific_gravity", ballast.specific_gravity)?;
    let m_f = non_negative("fines_mass_kg", fines_mass_kg)?;
    let m_b = positive("ballast_mass_kg", ballast_mass_kg)?;
    Ok((1.0 + e_f) / e_b * (g_b / g_f) * (m_f / m_b) * 100.0)
}

/// VCI in percent from volume fractions of the total volume (seed 002 Eq. 2):
/// (1 + e_f)·F_f/(1 − F_b) · 100, with F_f, F_b the solid volumes of fines and ballast over
/// the total.
pub fn vci_percent_from_volume_fractions(
    fines_void_ratio: f64,
    fines_volume_fraction: f64,
    ballast_volume_fraction: f64,
) -> Result<f64, VciError> {
    let e_f = non_negative("fines_void_ratio", fines_void_ratio)?;
    let f_f = non_negative("fines_volume_fraction", fines_volume_fraction)?;
    let f_b = non_negative("ballast_volume_fraction", ballast_volume_fraction)?;
    if f_b >= 1.0 {
        return Err(VciError(format!(
            "ballast_volume_fraction must be < 1: the ballast leaves no voids (got {f_b})"
        )));
    }
    if f_f + f_b > 1.0 {
        return Err(VciError(format!(
            "fines_volume_fraction + ballast_volume_fraction must be ≤ 1 (got {f_f} + {f_b})"
        )));
    }
    Ok((1.0 + e_f) * f_f / (1.0 - f_b) * 100.0)
}

/// The ballast of a prepared specimen: solid volume and void ratio.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BallastSpecimen {
    /// Solid volume of the ballast, m³.
    pub solid_volume_m3: f64,
    /// Void ratio e_b (void volume over solid volume).
    pub void_ratio: f64,
}

impl BallastSpecimen {
    /// A specimen from its solid volume and void ratio.
    pub fn from_void_ratio(solid_volume_m3: f64, void_ratio: f64) -> Result<Self, VciError> {
        Ok(Self {
            solid_volume_m3: positive("solid_volume_m3", solid_volume_m3)?,
            void_ratio: positive("void_ratio", void_ratio)?,
        })
    }

    /// A specimen from its solid volume and porosity n (e = n/(1 − n)).
    pub fn from_porosity(solid_volume_m3: f64, porosity: f64) -> Result<Self, VciError> {
        if !(porosity.is_finite() && porosity > 0.0 && porosity < 1.0) {
            return Err(VciError(format!(
                "porosity must be in (0, 1) (got {porosity})"
            )));
        }
        Self::from_void_ratio(solid_volume_m3, porosity / (1.0 - porosity))
    }

    /// Volume of the ballast voids e_b·V_b, m³.
    pub fn void_volume_m3(&self) -> f64 {
        self.void_ratio * self.solid_volume_m3
    }
}

/// How much fines a target VCI takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinesAmount {
    /// Bulk volume of the fines VCI/100 · e_b·V_b, m³.
    pub bulk_volume_m3: f64,
    /// Solid volume of the fines: bulk/(1 + e_f), m³.
    pub solid_volume_m3: f64,
    /// Solid volume of the fines over that of the ballast (seed 001 Table 2's
    /// V_fines/V_ballast).
    pub solid_volume_ratio: f64,
}

/// The inverse of seed 001 Eq. 1: the bulk and solid volume of fines of void ratio
/// `fines_void_ratio` that give `target_vci_percent` in `specimen`.
pub fn fines_for_vci(
    target_vci_percent: f64,
    specimen: &BallastSpecimen,
    fines_void_ratio: f64,
) -> Result<FinesAmount, VciError> {
    let vci = non_negative("target_vci_percent", target_vci_percent)?;
    if vci > 100.0 {
        return Err(VciError(format!(
            "target_vci_percent must be ≤ 100: above it the fines' bulk volume exceeds the \
             ballast voids (got {vci})"
        )));
    }
    let e_f = non_negative("fines_void_ratio", fines_void_ratio)?;
    let v_b = positive("specimen solid_volume_m3", specimen.solid_volume_m3)?;
    positive("specimen void_ratio", specimen.void_ratio)?;
    let bulk = vci / 100.0 * specimen.void_volume_m3();
    let solid = bulk / (1.0 + e_f);
    Ok(FinesAmount {
        bulk_volume_m3: bulk,
        solid_volume_m3: solid,
        solid_volume_ratio: solid / v_b,
    })
}

/// Number of spheres of radius `grain_radius_m` whose volumes add up to `solid_volume_m3`,
/// rounded to the nearest whole sphere.
pub fn fines_count(solid_volume_m3: f64, grain_radius_m: f64) -> Result<u64, VciError> {
    let v = non_negative("solid_volume_m3", solid_volume_m3)?;
    let r = positive("grain_radius_m", grain_radius_m)?;
    Ok((v / (4.0 / 3.0 * PI * r * r * r)).round() as u64)
}

/// Fines of a preset for a target VCI: the amount (with the preset's void ratio) and the
/// number of its spheres.
pub fn fines_count_for_vci(
    target_vci_percent: f64,
    specimen: &BallastSpecimen,
    fines: &FinesPreset,
) -> Result<(FinesAmount, u64), VciError> {
    let amount = fines_for_vci(target_vci_percent, specimen, fines.index.void_ratio)?;
    let n = fines_count(amount.solid_volume_m3, fines.grain_radius_m)?;
    Ok((amount, n))
}
