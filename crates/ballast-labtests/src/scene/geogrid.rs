//! `[geogrid]`: a biaxial geogrid at the shear plane (seed 003), with its material and bond.

use serde::{Deserialize, Serialize};

use crate::geogrid::{ClampedTo, GeogridMaterial, GeogridSpec};

/// `[geogrid]`; every value but `enabled` and `clamped_to` defaults to seed 003's.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeogridSection {
    /// false: the scene runs without the grid.
    #[serde(default = "yes")]
    pub enabled: bool,
    /// `upper` (held with the stationary upper half, seed 003) or `lower` (moves with the
    /// lower half).
    #[serde(default = "upper")]
    pub clamped_to: String,
    /// Clear opening between ribs, m.
    pub aperture_m: Option<f64>,
    /// Radius of the rib spheres, m.
    pub rib_radius_m: Option<f64>,
    /// Radius of the junction spheres, m.
    pub junction_radius_m: Option<f64>,
    /// kg/m³.
    pub density_kg_m3: Option<f64>,
    /// Ball normal stiffness, N/m.
    pub kn_n_m: Option<f64>,
    /// Ball shear stiffness, N/m.
    pub ks_n_m: Option<f64>,
    /// μ.
    pub friction: Option<f64>,
    /// Parallel bond radius multiplier λ.
    pub bond_radius_multiplier: Option<f64>,
    /// k̄n, Pa/m.
    pub bond_normal_stiffness_pa_m: Option<f64>,
    /// k̄s, Pa/m.
    pub bond_shear_stiffness_pa_m: Option<f64>,
    /// σ̄c, Pa.
    pub bond_normal_strength_pa: Option<f64>,
    /// τ̄c, Pa.
    pub bond_shear_strength_pa: Option<f64>,
}

fn yes() -> bool {
    true
}
fn upper() -> String {
    "upper".into()
}

impl GeogridSection {
    /// Which half holds the clamps.
    pub fn clamped(&self) -> Result<ClampedTo, String> {
        match self.clamped_to.as_str() {
            "upper" => Ok(ClampedTo::UpperHalf),
            "lower" => Ok(ClampedTo::LowerHalf),
            c => Err(format!(
                "geogrid.clamped_to '{c}' is not a half of the box (upper, lower)"
            )),
        }
    }

    /// The grid in an L × B box at height `z_m`.
    pub fn spec(&self, length_m: f64, width_m: f64, z_m: f64) -> Result<GeogridSpec, String> {
        let mut s = GeogridSpec::seed_003(length_m, width_m, z_m);
        s.clamped_to = self.clamped()?;
        if let Some(v) = positive("aperture_m", self.aperture_m)? {
            s.aperture_m = v;
        }
        if let Some(v) = positive("rib_radius_m", self.rib_radius_m)? {
            s.rib_radius_m = v;
        }
        if let Some(v) = positive("junction_radius_m", self.junction_radius_m)? {
            s.junction_radius_m = v;
        }
        Ok(s)
    }

    /// Material and bond.
    pub fn material(&self) -> Result<GeogridMaterial, String> {
        let mut g = GeogridMaterial::seed_003();
        let m = &mut g.material;
        if let Some(v) = positive("density_kg_m3", self.density_kg_m3)? {
            m.density_kg_m3 = v;
        }
        if let Some(v) = positive("kn_n_m", self.kn_n_m)? {
            m.kn_n_m = v;
        }
        if let Some(v) = non_negative("ks_n_m", self.ks_n_m)? {
            m.ks_n_m = v;
        }
        if let Some(v) = non_negative("friction", self.friction)? {
            m.friction = v;
        }
        let b = &mut g.bond;
        if let Some(v) = positive("bond_radius_multiplier", self.bond_radius_multiplier)? {
            b.radius_multiplier = v;
        }
        if let Some(v) = positive(
            "bond_normal_stiffness_pa_m",
            self.bond_normal_stiffness_pa_m,
        )? {
            b.normal_stiffness_pa_m = v;
        }
        if let Some(v) = non_negative("bond_shear_stiffness_pa_m", self.bond_shear_stiffness_pa_m)?
        {
            b.shear_stiffness_pa_m = v;
        }
        if let Some(v) = positive("bond_normal_strength_pa", self.bond_normal_strength_pa)? {
            b.normal_strength_pa = v;
        }
        if let Some(v) = positive("bond_shear_strength_pa", self.bond_shear_strength_pa)? {
            b.shear_strength_pa = v;
        }
        g.bond
            .validate()
            .map_err(|e| format!("geogrid: bond: {e}"))?;
        Ok(g)
    }

    /// Check every value against a box L × B; the error names the field.
    pub fn validate(&self, length_m: f64, width_m: f64) -> Result<(), String> {
        self.material()?;
        let spec = self.spec(length_m, width_m, 0.0)?;
        crate::geogrid::Geogrid::generate(&spec).map_err(|e| {
            let m = e.to_string();
            if m.starts_with("geogrid ") {
                m.replacen("geogrid ", "geogrid.", 1)
            } else {
                m
            }
        })?;
        Ok(())
    }
}

fn positive(field: &str, v: Option<f64>) -> Result<Option<f64>, String> {
    match v {
        Some(x) if !(x.is_finite() && x > 0.0) => Err(format!(
            "geogrid.{field} must be a finite number > 0 (got {x})"
        )),
        _ => Ok(v),
    }
}

fn non_negative(field: &str, v: Option<f64>) -> Result<Option<f64>, String> {
    match v {
        Some(x) if !(x.is_finite() && x >= 0.0) => Err(format!(
            "geogrid.{field} must be a finite number ≥ 0 (got {x})"
        )),
        _ => Ok(v),
    }
}
