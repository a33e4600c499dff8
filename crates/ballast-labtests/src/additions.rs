//! What a fouled or reinforced specimen adds to the ballast in the shear box: fines in the
//! voids and a geogrid at the shear plane, as bodies of the test's world.
//!
//! - **Fines** ([`SceneFines`]): placed in the voids of the prepared specimen (or of one
//!   loaded with `--specimen`) by [`crate::place_fines`] up to the scene's VCI, then added to
//!   the world as spheres of their own material (the kernel combines ballast–fine pairs in
//!   series). Placed smaller than full size (`placement_radius_factor` < 1), they are built
//!   with their full mass and inertia and grown to full radius in the box with the plate held
//!   ([`FinesInWorld::grow`]); consolidation under the servo then lets them settle.
//! - **Geogrid** ([`GridInWorld`]): rebuilt from the scene at the positions the preparation
//!   left it, bonded there, its clamped spheres fixed and moved with the half that holds them.

use ballast_core::{BodyKind, Vec3};
use ballast_solver::timestep::TimeStep;
use ballast_solver::{BodyDef, World};
use serde::{Deserialize, Serialize};

use crate::fines::{place_fines, FinesError, FinesPlacement};
use crate::geogrid::{ClampedTo, Geogrid, GeogridMaterial};
use crate::scene::{DirectShearScene, FinesSetup};
use crate::specimen::{Specimen, SpecimenParticle};

/// Fines placed for a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneFines {
    /// Material and placement options from `[fouling]`.
    pub setup: FinesSetup,
    /// The fines placed.
    pub placement: FinesPlacement,
}

impl SceneFines {
    /// Place the fines of `scene` (none unless `[fouling] model = "fines"`) in the voids of
    /// `specimen`; a geogrid the specimen holds counts as an obstacle. When the voids jam
    /// before the target, the error names the largest VCI reached.
    pub fn place(scene: &DirectShearScene, specimen: &Specimen) -> Result<Option<Self>, String> {
        let Some(setup) = scene.fines()? else {
            return Ok(None);
        };
        let mut host = specimen.clone();
        if let (Some(spec), Some(pos)) = (scene.geogrid_spec()?, &specimen.geogrid_positions_m) {
            let g = Geogrid::generate(&spec).map_err(|e| e.to_string())?;
            for (s, p) in g.spheres.iter().zip(pos) {
                host.particles.push(SpecimenParticle {
                    template: None,
                    scale: s.radius_m,
                    position_m: *p,
                    orientation: [1.0, 0.0, 0.0, 0.0],
                });
            }
        }
        let placement =
            place_fines(&host, setup.vci_percent, &setup.options).map_err(|e| match e {
                FinesError::Input(m) => format!("fouling: {m}"),
                e @ FinesError::Unreachable { .. } => format!("fouling.vci_percent (--vci): {e}"),
            })?;
        Ok(Some(Self { setup, placement }))
    }

    /// One body per fine at full radius (full mass and inertia), kind [`BodyKind::Fine`].
    pub fn full_size_body_defs(&self, material: usize) -> Vec<BodyDef> {
        let p = &self.placement;
        p.centres_m
            .iter()
            .zip(&p.radii_m)
            .map(|(c, &r)| {
                let mut d = BodyDef::sphere(r, material, Vec3::from(*c));
                d.kind = BodyKind::Fine;
                d
            })
            .collect()
    }
}

/// Fines in the world: bodies `first_body..first_body + count`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FinesInWorld {
    /// First body.
    pub first_body: usize,
    /// Number of fines.
    pub count: usize,
    /// Full radii still to be reached and the placement factor (none once grown).
    growth: Option<(Vec<f64>, f64)>,
    /// `[fouling] step_ratio` (0: automatic).
    pub step_ratio: u32,
}

/// Stages and steps per stage of the growth of fines placed smaller.
const FINES_GROWTH: (u64, u64) = (10, 200);

/// While settling, the fines' step is at least this many test steps (by density scaling).
pub const SETTLE_STEP_RATIO: f64 = 10.0;

/// What [`FinesInWorld::settle`] came to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinesSettling {
    /// Steps taken (growth included).
    pub steps: u64,
    /// Mean speed of the fines at the end, m/s.
    pub mean_speed_m_s: f64,
    /// Their unbalanced forces over their weight at the end
    /// ([`FinesInWorld::unbalanced_weight_fraction`]).
    pub unbalanced_weight_fraction: f64,
    /// The step used, s.
    pub step_s: f64,
    /// The fines' mass scale while settling (1: none).
    pub mass_scale: f64,
    /// Stopped by the time cap rather than at rest.
    pub at_cap: bool,
}

/// The fines are settled when, besides being slow, their unbalanced forces sum to less than
/// this fraction of their weight. Speed alone does not tell a fine at rest from one that
/// has just begun to fall from where it was placed (under local damping 0.7 a fine reaches
/// the usual rest speed of 1 cm/s only after 3 ms of free fall); a falling fine's unbalanced
/// force is its whole weight, a resting one's nearly zero.
pub const SETTLED_UNBALANCED_FRACTION: f64 = 0.05;

impl FinesInWorld {
    /// Fines `f` built as bodies from `first_body`; placed smaller than full size, their
    /// spheres are shrunk to the placed radii now and grown by [`FinesInWorld::grow`].
    pub fn new(world: &mut World, first_body: usize, f: &SceneFines) -> Self {
        let p = &f.placement;
        let factor = p.placement_radius_factor;
        let mut growth = None;
        if factor < 1.0 {
            for (k, r) in p.radii_m.iter().enumerate() {
                let s = world.bodies.spheres[first_body + k].0 as usize;
                world.spheres.radius[s] = r * factor;
            }
            world.invalidate_contact_lists();
            growth = Some((p.radii_m.clone(), factor));
        }
        Self {
            first_body,
            count: p.count,
            growth,
            step_ratio: f.setup.step_ratio,
        }
    }

    /// Grow fines placed smaller to full size with the plate held (in stages, so the packing
    /// relaxes between them); returns the steps taken (0 when there was nothing to grow).
    pub fn grow(&mut self, world: &mut World) -> Result<u64, String> {
        let Some((radii, factor)) = self.growth.take() else {
            return Ok(0);
        };
        let (stages, per) = FINES_GROWTH;
        let mut n = 0;
        for k in 1..=stages {
            let g = factor + (1.0 - factor) * k as f64 / stages as f64;
            for (i, r) in radii.iter().enumerate() {
                let s = world.bodies.spheres[self.first_body + i].0 as usize;
                world.spheres.radius[s] = r * g;
            }
            world.invalidate_contact_lists();
            for _ in 0..per {
                world
                    .step()
                    .map_err(|e| format!("growing the fines: {e}"))?;
                n += 1;
            }
        }
        Ok(n)
    }

    /// Let the fines settle into the voids with everything else held still: the ballast (and
    /// a grid) fixed, the step that of the fines alone (`safety_factor` of their critical
    /// step, 12 times the ballast's for coal; fines lighter than that, such as clay, are
    /// density-scaled to at least [`SETTLE_STEP_RATIO`] test steps), grown first when placed smaller, then
    /// cycled until their mean speed is below `rest_speed_m_s` and their unbalanced forces
    /// below [`SETTLED_UNBALANCED_FRACTION`] of their weight (checked every 100 steps, at most
    /// `max_steps`). Placed in the middle of a void a fine falls at 0.3 g under local
    /// damping 0.7: at the ballast's step this takes longer than the whole shear stage.
    /// Returns what the settling came to ([`FinesSettling`]); the fines' masses, the world's
    /// step, critical step and fixed bodies are restored.
    pub fn settle(
        &mut self,
        world: &mut World,
        safety_factor: f64,
        max_time_s: f64,
        rest_speed_m_s: f64,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<FinesSettling, String> {
        let fines = self.first_body..self.first_body + self.count;
        let was_fixed = world.bodies.fixed.clone();
        for (k, f) in world.bodies.fixed.iter_mut().enumerate() {
            *f |= !fines.contains(&k);
        }
        let (dt, critical) = (world.dt_s, world.critical_dt_s);
        // Density scaling (PFC's way for a quasi-static stage): fines whose own step would be
        // under SETTLE_STEP_RATIO test steps are made heavier while they settle. Gravity and
        // local damping act in proportion to the mass, so they fall as before; only the
        // stiffness-limited step grows. Coal's step is already 12 test steps (unscaled).
        let own = world.critical_time_step_of(0);
        let mass_scale = (SETTLE_STEP_RATIO * dt / (safety_factor * own))
            .powi(2)
            .max(1.0);
        let saved_mass: Vec<(f64, Vec3)> = fines
            .clone()
            .map(|k| (world.bodies.mass[k], world.bodies.inertia[k]))
            .collect();
        if mass_scale > 1.0 {
            for k in fines.clone() {
                world.bodies.mass[k] *= mass_scale;
                world.bodies.inertia[k] *= mass_scale;
            }
        }
        world.critical_dt_s = world.critical_time_step_of(0);
        let settled = world
            .set_time_step(TimeStep::SafetyFactor(safety_factor))
            .map_err(|e| format!("settling the fines: {e}"))
            .and_then(|_| {
                let mut n = self.grow(world)?;
                let max_steps = n + ((max_time_s / world.dt_s) as u64).min(100_000);
                let mut speed = self.mean_speed_m_s(world);
                let mut unbalanced = self.unbalanced_weight_fraction(world);
                while n < max_steps {
                    world
                        .step()
                        .map_err(|e| format!("settling the fines: {e}"))?;
                    n += 1;
                    if n.is_multiple_of(100) {
                        progress(n, max_steps);
                        speed = self.mean_speed_m_s(world);
                        // Weighed with the masses of the settling (force and weight scale alike).
                        unbalanced = self.unbalanced_weight_fraction(world);
                        if speed < rest_speed_m_s && unbalanced < SETTLED_UNBALANCED_FRACTION {
                            break;
                        }
                    }
                }
                Ok(FinesSettling {
                    steps: n,
                    mean_speed_m_s: speed,
                    unbalanced_weight_fraction: unbalanced,
                    step_s: world.dt_s,
                    mass_scale,
                    at_cap: n >= max_steps,
                })
            });
        world.bodies.fixed = was_fixed;
        for (k, (m, i)) in fines.zip(saved_mass) {
            world.bodies.mass[k] = m;
            world.bodies.inertia[k] = i;
        }
        world.critical_dt_s = critical;
        world.dt_s = dt;
        settled
    }

    /// The fines' unbalanced forces (contacts and weight, last step) summed in magnitude, over
    /// their weight: 1 for fines in free fall, near 0 for fines at rest on something.
    pub fn unbalanced_weight_fraction(&self, world: &World) -> f64 {
        let fines = self.first_body..self.first_body + self.count;
        let g = world.gravity_m_s2.norm();
        let unbalanced: f64 = world.bodies.force[fines.clone()]
            .iter()
            .map(|f| f.norm())
            .sum();
        let weight: f64 = world.bodies.mass[fines].iter().map(|m| m * g).sum();
        if weight > 0.0 {
            unbalanced / weight
        } else {
            0.0
        }
    }

    /// Mean speed of the fines, m/s.
    pub fn mean_speed_m_s(&self, world: &World) -> f64 {
        let v = &world.bodies.vel[self.first_body..self.first_body + self.count];
        v.iter().map(|v| v.norm()).sum::<f64>() / self.count.max(1) as f64
    }

    /// Fraction of the fines whose centre is below `z_m` (e.g. the shear plane).
    pub fn fraction_below(&self, world: &World, z_m: f64) -> f64 {
        let p = &world.bodies.pos[self.first_body..self.first_body + self.count];
        p.iter().filter(|p| p.z < z_m).count() as f64 / self.count.max(1) as f64
    }
}

/// The geogrid of a scene where the specimen's preparation left it.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneGrid {
    /// The grid as generated (its rest state).
    pub grid: Geogrid,
    /// Material and bond.
    pub material: GeogridMaterial,
    /// Positions of its spheres in the specimen, m.
    pub positions_m: Vec<[f64; 3]>,
}

/// A geogrid in the world: bodies `first_body..first_body + count`, some clamped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GridInWorld {
    /// First body.
    pub first_body: usize,
    /// Number of grid spheres.
    pub count: usize,
    /// Bodies of the clamped spheres (fixed).
    pub clamped_bodies: Vec<usize>,
    /// The clamps move with the lower half (else they stay with the upper half).
    pub clamped_to_lower: bool,
}

impl GridInWorld {
    /// The scene's grid, its material and the positions the specimen's preparation left it at
    /// (none when the scene has no grid). A specimen prepared without the grid (or with one the
    /// scene lacks) is an error: the ballast was packed around the grid.
    pub fn for_scene(
        scene: &DirectShearScene,
        specimen: &Specimen,
    ) -> Result<Option<SceneGrid>, String> {
        let spec = scene.geogrid_spec()?;
        match (spec, &specimen.geogrid_positions_m) {
            (None, None) => Ok(None),
            (None, Some(_)) => Err(
                "the specimen was prepared around a geogrid but the scene has no [geogrid] \
                 (or geogrid.enabled = false); prepare the specimen again"
                    .into(),
            ),
            (Some(_), None) => Err(
                "[geogrid]: the specimen was prepared without a geogrid; prepare it with this \
                 scene (leave out --specimen)"
                    .into(),
            ),
            (Some(spec), Some(pos)) => {
                let g = Geogrid::generate(&spec).map_err(|e| e.to_string())?;
                if pos.len() != g.spheres.len() {
                    return Err(format!(
                        "[geogrid]: the specimen holds {} grid spheres, this scene's grid has {}; \
                         prepare the specimen again",
                        pos.len(),
                        g.spheres.len()
                    ));
                }
                let m = scene
                    .geogrid()
                    .map(|s| s.material())
                    .transpose()?
                    .unwrap_or_else(GeogridMaterial::seed_003);
                Ok(Some(SceneGrid {
                    grid: g,
                    material: m,
                    positions_m: pos.clone(),
                }))
            }
        }
    }

    /// The grid `g` as bodies from `first_body`.
    pub fn new(g: &Geogrid, first_body: usize) -> Self {
        Self {
            first_body,
            count: g.spheres.len(),
            clamped_bodies: g.clamped.iter().map(|k| first_body + k).collect(),
            clamped_to_lower: g.spec.clamped_to == ClampedTo::LowerHalf,
        }
    }

    /// Give the clamps the velocity of their half (the lower half moves at `vx_m_s`).
    pub fn move_clamps(&self, world: &mut World, vx_m_s: f64) {
        let v = if self.clamped_to_lower {
            Vec3::new(vx_m_s, 0.0, 0.0)
        } else {
            Vec3::zeros()
        };
        for &b in &self.clamped_bodies {
            world.bodies.vel[b] = v;
        }
    }

    /// Force along x on the clamped spheres from the grid and the ballast at the last step, N
    /// (what the clamps pass to the half that holds them).
    pub fn clamp_force_x_n(&self, world: &World) -> f64 {
        self.clamped_bodies
            .iter()
            .map(|&b| world.bodies.force[b].x)
            .sum()
    }

    /// Current positions of the grid's spheres, m.
    pub fn positions_m(&self, world: &World) -> Vec<[f64; 3]> {
        (self.first_body..self.first_body + self.count)
            .map(|b| world.bodies.pos[b].into())
            .collect()
    }
}
