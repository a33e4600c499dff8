//! Materials: the constants the contact laws read, per body.

use serde::{Deserialize, Serialize};

use crate::DataError;

/// One material, PFC3D-style: each body carries its own stiffnesses and the pair combines them
/// (stiffnesses in series, the smaller friction).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Name used by bodies and walls to refer to it.
    pub name: String,
    /// Particle density, kg/m³ (unused by walls).
    pub density_kg_m3: f64,
    /// Normal stiffness of one body, N/m.
    pub kn_n_m: f64,
    /// Shear stiffness of one body, N/m.
    pub ks_n_m: f64,
    /// Coulomb friction coefficient μ.
    pub friction: f64,
    /// Critical damping ratio ζ of the contact dashpots (0 = none).
    #[serde(default)]
    pub damping_ratio: f64,
    /// Rolling friction coefficient μ_r of PFC3D's rolling-resistance linear law (0 = none,
    /// the seeds' choice). A pair where either side has μ_r > 0 uses that law unless the scene
    /// names another.
    #[serde(default)]
    pub rolling_friction: f64,
    /// Work of adhesion w of the `adhesive` law, J/m² (0 = none): a pair where either side has
    /// w > 0 pulls with the DMT force 2π·w·R̄ while it touches (cohesive fines such as clay).
    #[serde(default)]
    pub adhesion_j_m2: f64,
}

impl Material {
    /// Check that every constant is physical; the error names the material and the field.
    pub fn validate(&self) -> Result<(), DataError> {
        let bad = |field: &str, why: &str| {
            Err(DataError::new(format!(
                "material '{}': {field} {why}",
                self.name
            )))
        };
        let fields = [
            ("density_kg_m3", self.density_kg_m3),
            ("kn_n_m", self.kn_n_m),
            ("ks_n_m", self.ks_n_m),
            ("friction", self.friction),
            ("damping_ratio", self.damping_ratio),
            ("rolling_friction", self.rolling_friction),
            ("adhesion_j_m2", self.adhesion_j_m2),
        ];
        for (f, v) in fields {
            if !v.is_finite() {
                return bad(f, "must be a finite number");
            }
        }
        if self.density_kg_m3 <= 0.0 {
            return bad(
                "density_kg_m3",
                &format!("must be > 0 (got {})", self.density_kg_m3),
            );
        }
        if self.kn_n_m <= 0.0 {
            return bad("kn_n_m", &format!("must be > 0 (got {})", self.kn_n_m));
        }
        if self.ks_n_m < 0.0 {
            return bad("ks_n_m", &format!("must be ≥ 0 (got {})", self.ks_n_m));
        }
        if self.friction < 0.0 {
            return bad("friction", &format!("must be ≥ 0 (got {})", self.friction));
        }
        if self.rolling_friction < 0.0 {
            return bad(
                "rolling_friction",
                &format!("must be ≥ 0 (got {})", self.rolling_friction),
            );
        }
        if self.adhesion_j_m2 < 0.0 {
            return bad(
                "adhesion_j_m2",
                &format!("must be ≥ 0 (got {})", self.adhesion_j_m2),
            );
        }
        if !(0.0..1.0).contains(&self.damping_ratio) {
            return bad(
                "damping_ratio",
                &format!("must be in [0, 1) (got {})", self.damping_ratio),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    fn glass() -> Material {
        Material {
            name: "glass".into(),
            density_kg_m3: 2500.0,
            kn_n_m: 1e6,
            ks_n_m: 1e6,
            friction: 0.5,
            damping_ratio: 0.0,
            rolling_friction: 0.0,
            adhesion_j_m2: 0.0,
        }
    }
    #[test]
    fn negative_stiffness_is_named() {
        let mut m = glass();
        assert!(m.validate().is_ok());
        m.kn_n_m = -1.0;
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("kn_n_m") && e.contains("glass"), "{e}");
        m.kn_n_m = 1e6;
        m.rolling_friction = -0.1;
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("rolling_friction") && e.contains("glass"), "{e}");
        m.rolling_friction = 0.0;
        m.adhesion_j_m2 = -2.0;
        let e = m.validate().unwrap_err().to_string();
        assert!(e.contains("adhesion_j_m2") && e.contains("glass"), "{e}");
    }
}
