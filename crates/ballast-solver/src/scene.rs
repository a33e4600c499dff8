//! The generic scene of `shear simulate`: a TOML file whose every field is named in SI units.
//! Unknown fields are errors; every error names the field (and the file, with line and column
//! for syntax errors).
//!
//! ```toml
//! [simulation]
//! duration_s = 0.05
//! time_step_s = 1e-6            # or: safety_factor = 0.2 (fraction of the critical step)
//! gravity_m_s2 = [0.0, 0.0, -9.81]
//! local_damping = 0.0
//! output_every_steps = 10
//! [[material]]
//! name = "glass"
//! density_kg_m3 = 2500.0
//! kn_n_m = 1e6
//! ks_n_m = 1e6
//! friction = 0.5
//! damping_ratio = 0.0
//! [[sphere]]
//! material = "glass"
//! radius_m = 0.01
//! position_m = [0.0, 0.0, 0.05]
//! [[clump]]
//! template = "rock.json"        # relative to the scene file
//! material = "glass"
//! position_m = [0.1, 0.0, 0.05] # centre of mass
//! orientation = [1.0, 0.0, 0.0, 0.0]
//! [[wall]]
//! kind = "plane"                # or "rectangle" (then centre_m, half_extents_m, u_axis,
//!                               # optional one_sided)
//! point_m = [0.0, 0.0, 0.0]
//! normal = [0.0, 0.0, 1.0]      # the side the bodies are on
//! material = "glass"
//! ```

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use ballast_contact::{Law, WallGeometry};
use ballast_core::{BodyKind, ClumpTemplate, Material, Quat, Vec3};
use nalgebra::Quaternion;
use serde::Deserialize;

use crate::timestep::TimeStep;
use crate::{BodyDef, BodyShape, WallDef, WorldBuilder};

/// `[simulation]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationSection {
    /// Simulated time, s.
    pub duration_s: f64,
    /// Fixed time step, s (exclusive with `safety_factor`).
    pub time_step_s: Option<f64>,
    /// Fraction of the critical time step (exclusive with `time_step_s`).
    pub safety_factor: Option<f64>,
    /// m/s².
    #[serde(default)]
    pub gravity_m_s2: [f64; 3],
    /// PFC local damping α.
    #[serde(default)]
    pub local_damping: f64,
    /// Write outputs every this many steps.
    #[serde(default = "default_output")]
    pub output_every_steps: u64,
    /// Verlet skin as a fraction of the smallest radius.
    #[serde(default = "default_skin")]
    pub skin_fraction: f64,
    /// Optional domain box, lower corner, m.
    pub domain_min_m: Option<[f64; 3]>,
    /// Optional domain box, upper corner, m.
    pub domain_max_m: Option<[f64; 3]>,
    /// Integrate the orientation of single spheres (`World::sphere_orientation`); `false`
    /// leaves their quaternions in `trace.csv` at their initial values.
    #[serde(default = "default_true")]
    pub sphere_orientation: bool,
}

fn default_true() -> bool {
    true
}
fn default_output() -> u64 {
    100
}
fn default_skin() -> f64 {
    0.5
}

/// `[[sphere]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SphereEntry {
    /// Material name.
    pub material: String,
    /// m.
    pub radius_m: f64,
    /// m.
    pub position_m: [f64; 3],
    /// m/s.
    #[serde(default)]
    pub velocity_m_s: [f64; 3],
    /// rad/s.
    #[serde(default)]
    pub angular_velocity_rad_s: [f64; 3],
    /// Prescribed velocity (never accelerated).
    #[serde(default)]
    pub fixed: bool,
}

/// `[[clump]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClumpEntry {
    /// Template JSON, relative to the scene file.
    pub template: PathBuf,
    /// Material name.
    pub material: String,
    /// Centre of mass, m.
    pub position_m: [f64; 3],
    /// `[w, x, y, z]`, template frame → world.
    #[serde(default = "identity")]
    pub orientation: [f64; 4],
    /// m/s.
    #[serde(default)]
    pub velocity_m_s: [f64; 3],
    /// rad/s.
    #[serde(default)]
    pub angular_velocity_rad_s: [f64; 3],
    /// Prescribed velocity.
    #[serde(default)]
    pub fixed: bool,
}

fn identity() -> [f64; 4] {
    [1.0, 0.0, 0.0, 0.0]
}

/// `[[wall]]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallEntry {
    /// "plane" or "rectangle".
    pub kind: String,
    /// A point of the plane (planes), m.
    pub point_m: Option<[f64; 3]>,
    /// Centre (rectangles), m.
    pub centre_m: Option<[f64; 3]>,
    /// Half extents along `u_axis` and `normal × u_axis` (rectangles), m.
    pub half_extents_m: Option<[f64; 2]>,
    /// In-plane axis (rectangles).
    pub u_axis: Option<[f64; 3]>,
    /// Rectangles: the face of a solid, pushing a sphere pressed past it back to the front
    /// (default false: a thin two-sided plate).
    #[serde(default)]
    pub one_sided: bool,
    /// Unit normal toward the bodies.
    pub normal: [f64; 3],
    /// Material name.
    pub material: String,
    /// m/s.
    #[serde(default)]
    pub velocity_m_s: [f64; 3],
}

/// `[[law]]`: a contact law for one material pair (default: `adhesive` where either material
/// has `adhesion_j_m2` > 0, else `rrlinear` where either has `rolling_friction` > 0, else
/// `linear`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LawEntry {
    /// The two material names.
    pub materials: [String; 2],
    /// Law name.
    pub law: String,
}

/// A whole scene file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// `[simulation]`.
    pub simulation: SimulationSection,
    /// `[[material]]`.
    #[serde(default)]
    pub material: Vec<Material>,
    /// `[[sphere]]`.
    #[serde(default)]
    pub sphere: Vec<SphereEntry>,
    /// `[[clump]]`.
    #[serde(default)]
    pub clump: Vec<ClumpEntry>,
    /// `[[wall]]`.
    #[serde(default)]
    pub wall: Vec<WallEntry>,
    /// `[[law]]`.
    #[serde(default)]
    pub law: Vec<LawEntry>,
    /// Directory the scene came from (template paths are relative to it).
    #[serde(skip)]
    pub base_dir: PathBuf,
}

/// A scene error: the file and what is wrong, naming the field.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError(pub String);

impl std::fmt::Display for SceneError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}
impl std::error::Error for SceneError {}

impl Scene {
    /// Read and parse a scene file.
    pub fn from_file(path: &Path) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError(format!("{}: cannot read scene: {e}", path.display())))?;
        let mut scene = Self::from_toml(&text)
            .map_err(|e| SceneError(format!("{}: {}", path.display(), e.0)))?;
        scene.base_dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Ok(scene)
    }

    /// Parse TOML text.
    pub fn from_toml(text: &str) -> Result<Self, SceneError> {
        toml::from_str(text).map_err(|e| SceneError(e.to_string()))
    }

    /// Turn the scene into a world builder (templates read here); errors name the field.
    pub fn to_builder(&self) -> Result<WorldBuilder, SceneError> {
        let sim = &self.simulation;
        let err = |m: String| Err(SceneError(m));
        let time_step = match (sim.time_step_s, sim.safety_factor) {
            (Some(dt), None) => TimeStep::Fixed(dt),
            (None, Some(f)) => TimeStep::SafetyFactor(f),
            (Some(_), Some(_)) => {
                return err("simulation: give time_step_s or safety_factor, not both".into())
            }
            (None, None) => return err("simulation: missing time_step_s (or safety_factor)".into()),
        };
        if !(sim.duration_s.is_finite() && sim.duration_s > 0.0) {
            return err(format!(
                "simulation.duration_s must be > 0 (got {})",
                sim.duration_s
            ));
        }
        if sim.output_every_steps == 0 {
            return err("simulation.output_every_steps must be ≥ 1".into());
        }
        if sim.skin_fraction.is_nan() || sim.skin_fraction <= 0.0 {
            return err(format!(
                "simulation.skin_fraction must be > 0 (got {})",
                sim.skin_fraction
            ));
        }
        let mut by_name = HashMap::new();
        for (k, m) in self.material.iter().enumerate() {
            if by_name.insert(m.name.clone(), k).is_some() {
                return err(format!("material[{k}].name: '{}' is defined twice", m.name));
            }
            m.validate()
                .map_err(|e| SceneError(format!("material[{k}]: {e}")))?;
        }
        let material = |field: String, name: &str| -> Result<usize, SceneError> {
            by_name.get(name).copied().ok_or_else(|| {
                let known: Vec<&str> = self.material.iter().map(|m| m.name.as_str()).collect();
                SceneError(format!(
                    "{field}: unknown material '{name}' (defined: {})",
                    known.join(", ")
                ))
            })
        };
        let mut b = WorldBuilder {
            materials: self.material.clone(),
            gravity_m_s2: Vec3::from(sim.gravity_m_s2),
            local_damping: sim.local_damping,
            time_step,
            skin_fraction: sim.skin_fraction,
            sphere_orientation: sim.sphere_orientation,
            ..WorldBuilder::default()
        };
        b.domain_m = match (sim.domain_min_m, sim.domain_max_m) {
            (Some(lo), Some(hi)) => Some((Vec3::from(lo), Vec3::from(hi))),
            (None, None) => None,
            _ => return err("simulation: give both domain_min_m and domain_max_m".into()),
        };
        for (k, s) in self.sphere.iter().enumerate() {
            let m = material(format!("sphere[{k}].material"), &s.material)?;
            if !(s.radius_m.is_finite() && s.radius_m > 0.0) {
                return err(format!(
                    "sphere[{k}].radius_m must be > 0 (got {})",
                    s.radius_m
                ));
            }
            b.bodies.push(BodyDef {
                shape: BodyShape::Sphere {
                    radius_m: s.radius_m,
                },
                kind: BodyKind::Sphere,
                material: m,
                position_m: Vec3::from(s.position_m),
                orientation: Quat::identity(),
                velocity_m_s: Vec3::from(s.velocity_m_s),
                angular_velocity_rad_s: Vec3::from(s.angular_velocity_rad_s),
                fixed: s.fixed,
            });
        }
        let mut templates: HashMap<PathBuf, Arc<ClumpTemplate>> = HashMap::new();
        for (k, c) in self.clump.iter().enumerate() {
            let m = material(format!("clump[{k}].material"), &c.material)?;
            let path = self.base_dir.join(&c.template);
            let t = match templates.get(&path) {
                Some(t) => t.clone(),
                None => {
                    let t = Arc::new(
                        ClumpTemplate::from_json_file(&path)
                            .map_err(|e| SceneError(format!("clump[{k}].template: {e}")))?,
                    );
                    templates.insert(path.clone(), t.clone());
                    t
                }
            };
            let q = c.orientation;
            let norm = q.iter().map(|x| x * x).sum::<f64>().sqrt();
            if !(norm.is_finite() && (norm - 1.0).abs() < 1e-6) {
                return err(format!(
                    "clump[{k}].orientation must be a unit quaternion [w, x, y, z] (|q| = {norm})"
                ));
            }
            b.bodies.push(BodyDef {
                shape: BodyShape::Clump(t),
                kind: BodyKind::Clump,
                material: m,
                position_m: Vec3::from(c.position_m),
                orientation: Quat::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
                velocity_m_s: Vec3::from(c.velocity_m_s),
                angular_velocity_rad_s: Vec3::from(c.angular_velocity_rad_s),
                fixed: c.fixed,
            });
        }
        for (k, w) in self.wall.iter().enumerate() {
            let m = material(format!("wall[{k}].material"), &w.material)?;
            let n = Vec3::from(w.normal);
            if !(n.norm() > 0.0 && n.norm().is_finite()) {
                return err(format!("wall[{k}].normal must be a non-zero vector"));
            }
            let n = n.normalize();
            let geometry = match w.kind.as_str() {
                "plane" => {
                    let p = w
                        .point_m
                        .ok_or_else(|| SceneError(format!("wall[{k}]: a plane needs point_m")))?;
                    WallGeometry::Plane {
                        point: Vec3::from(p),
                        normal: n,
                    }
                }
                "rectangle" => {
                    let missing = |f: &str| SceneError(format!("wall[{k}]: a rectangle needs {f}"));
                    let c = w.centre_m.ok_or_else(|| missing("centre_m"))?;
                    let h = w.half_extents_m.ok_or_else(|| missing("half_extents_m"))?;
                    let u = Vec3::from(w.u_axis.ok_or_else(|| missing("u_axis"))?);
                    if u.norm() == 0.0 || u.normalize().dot(&n).abs() > 1e-9 {
                        return err(format!(
                            "wall[{k}].u_axis must be non-zero and perpendicular to normal"
                        ));
                    }
                    WallGeometry::Rectangle {
                        center: Vec3::from(c),
                        normal: n,
                        u: u.normalize(),
                        half_extents: h,
                        one_sided: w.one_sided,
                    }
                }
                other => {
                    return err(format!(
                        "wall[{k}].kind: unknown kind '{other}' (plane, rectangle)"
                    ))
                }
            };
            b.walls.push(WallDef {
                geometry,
                material: m,
                velocity_m_s: Vec3::from(w.velocity_m_s),
            });
        }
        for (k, l) in self.law.iter().enumerate() {
            let a = material(format!("law[{k}].materials"), &l.materials[0])?;
            let c = material(format!("law[{k}].materials"), &l.materials[1])?;
            let law = Law::from_name(&l.law).ok_or_else(|| {
                SceneError(format!(
                    "law[{k}].law: unknown law '{}' (known: {})",
                    l.law,
                    Law::names().join(", ")
                ))
            })?;
            b.laws.push(((a, c), law));
        }
        Ok(b)
    }
}
