//! `--fouling` and `--vci` of `shear run`: a fouled specimen, by fines in the voids (coal,
//! clay) or by the ballast friction reduced by VCI, chosen on the command line over the
//! scene's `[fouling]`.

use ballast_labtests::scene::FoulingSection;
use ballast_labtests::{DirectShearScene, SceneFines, Specimen};
use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

/// Names `--fouling` takes.
pub const FOULING_NAMES: [&str; 3] = ["coal", "clay", "reduced-friction"];

/// Apply `--fouling NAME` and `--vci PERCENT` to the scene's `[fouling]` (creating it when
/// both are given and the scene has none).
pub fn apply_overrides(
    scene: &mut DirectShearScene,
    fouling: Option<&str>,
    vci_percent: Option<f64>,
    coating: bool,
) -> Result<(), String> {
    apply_model(scene, fouling, vci_percent)?;
    if coating {
        match scene.fouling.as_mut() {
            Some(f) if f.model == "fines" => f.coating = true,
            _ => {
                return Err(
                    "--coating applies to fines in the voids (--fouling coal or clay)".into(),
                )
            }
        }
    }
    Ok(())
}

fn apply_model(
    scene: &mut DirectShearScene,
    fouling: Option<&str>,
    vci_percent: Option<f64>,
) -> Result<(), String> {
    if let Some(v) = vci_percent {
        if !(v.is_finite() && (0.0..=100.0).contains(&v)) {
            return Err(format!("--vci must be in [0, 100] % (got {v})"));
        }
    }
    let (model, preset) = match fouling {
        None => (None, None),
        Some("reduced-friction") => (Some("reduced-friction"), None),
        Some(p @ ("coal" | "clay")) => (Some("fines"), Some(p)),
        Some(other) => {
            return Err(format!(
                "--fouling '{other}' is not a fouling ({})",
                FOULING_NAMES.join(", ")
            ))
        }
    };
    if scene.fouling.is_none() {
        match (model, vci_percent) {
            (None, None) => return Ok(()),
            (Some(_), None) => {
                return Err("--fouling needs --vci (the scene has no [fouling] section)".into())
            }
            (None, Some(_)) => {
                return Err("--vci needs --fouling (the scene has no [fouling] section)".into())
            }
            (Some(m), Some(v)) => {
                scene.fouling = Some(FoulingSection {
                    model: m.into(),
                    vci_percent: v,
                    preset: preset.unwrap_or("coal").into(),
                    seed: scene.specimen.seed,
                    placement_radius_factor: 1.0,
                    coating: false,
                    step_ratio: 0,
                    coal: None,
                    clay: None,
                });
                return Ok(());
            }
        }
    }
    if let Some(f) = scene.fouling.as_mut() {
        if let Some(m) = model {
            f.model = m.into();
        }
        if let Some(p) = preset {
            f.preset = p.into();
        }
        if let Some(v) = vci_percent {
            f.vci_percent = v;
        }
    }
    Ok(())
}

/// What `summary.json` says about the fouling.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FoulingReport {
    /// `fines-coal`, `fines-clay` (`-coated` with the friction lowered too, `-adhesive` with
    /// adhesive fines) or `reduced-friction`.
    pub model: String,
    /// Fines placed (none with reduced friction).
    pub fines: Option<usize>,
    /// VCI reached by the fines, or the VCI the friction stands for, %.
    pub vci_percent: f64,
    /// Ballast–ballast friction of the test.
    pub ballast_friction: f64,
}

/// Place the fines of the scene in the specimen's voids and say what was placed.
pub fn place(
    scene: &DirectShearScene,
    specimen: &Specimen,
) -> Result<(Option<SceneFines>, Option<FoulingReport>), String> {
    let Some(model) = scene.fouling_model()? else {
        return Ok((None, None));
    };
    let friction = scene.test_ballast_friction()?;
    let t0 = std::time::Instant::now();
    let fines = SceneFines::place(scene, specimen)?;
    let report = match &fines {
        Some(f) => {
            let p = &f.placement;
            eprintln!(
                "fines ({}): {} placed in the voids, VCI {:.2} % (target {} %), solid {:.3e} m³, \
                 void ratio of the ballast {:.3}, {:.1} s",
                f.setup.preset.name,
                p.count,
                p.vci_percent_reached,
                p.target_vci_percent,
                p.volume_m3,
                p.ballast_void_ratio,
                t0.elapsed().as_secs_f64()
            );
            let (w, r) = (f.setup.material.adhesion_j_m2, f.setup.options.radius_m);
            if w > 0.0 {
                // DMT pull 2π·w·R̄: R̄ ≈ r on a ballast sphere (20 mm ≫ r), r/2 between fines
                let weight = f.setup.material.density_kg_m3 * 4.0 / 3.0 * PI * r.powi(3) * 9.81;
                eprintln!(
                    "fines adhesive: w = {w} J/m² (the adhesive law), pull-off 2π·w·R̄ = {:.2e} N \
                     on the ballast, {:.2e} N between two fines ({:.0} times a fine's weight)",
                    2.0 * PI * w * r,
                    PI * w * r,
                    2.0 * PI * w * r / weight
                );
            }
            FoulingReport {
                // adhesive fines are another model of the same material: series tell them apart
                model: if w > 0.0 {
                    format!("{}-adhesive", model.name())
                } else {
                    model.name()
                },
                fines: Some(p.count),
                vci_percent: p.vci_percent_reached,
                ballast_friction: friction,
            }
        }
        None => {
            eprintln!(
                "reduced friction: ballast μ {friction:.3} for VCI {} % (seed 001 Table 2)",
                model.vci_percent()
            );
            FoulingReport {
                model: model.name(),
                fines: None,
                vci_percent: model.vci_percent(),
                ballast_friction: friction,
            }
        }
    };
    Ok((fines, Some(report)))
}
