//! The shear stage: consolidation under the servo, then the lower half moves at constant
//! velocity while the servo holds σn (seed 001, Eq. 2–6, on the contact area (L − δ)·B).

use ballast_boundary::stress::{contact_area_m2, normal_force_n};
use ballast_boundary::{
    shear_start_velocity_m_s, DampingFrame, MovingHalf, PlateContacts, ServoPlate, ShearBox,
    ShearBoxWalls,
};
use ballast_core::{CurvePoint, Vec3};
use ballast_solver::timestep::TimeStep;
use ballast_solver::{World, WorldState};
use serde::{Deserialize, Serialize};

use crate::additions::{FinesInWorld, FinesSettling, GridInWorld, SceneFines};
use crate::prepare::{pair_kn, plate_contacts};
use crate::scene::DirectShearScene;
use crate::specimen::{BoxWorld, Specimen};

/// Standard gravity, m/s².
const G: f64 = 9.81;

/// A direct shear test in progress.
pub struct DirectShearTest {
    /// The world.
    pub world: World,
    /// Box walls.
    pub walls: ShearBoxWalls,
    /// Box geometry.
    pub shear_box: ShearBox,
    /// The servo of the top plate.
    pub servo: ServoPlate,
    /// Velocity of the lower half, m/s.
    pub shear_velocity_m_s: f64,
    /// Weight of the plate, N.
    pub plate_weight_n: f64,
    /// Plate height when shearing started (reference of the vertical displacement), m.
    pub plate_start_z_m: f64,
    /// Specimen height when shearing started, m.
    pub specimen_height_m: f64,
    /// d50 of the specimen by mass, m.
    pub d50_m: f64,
    /// Particle density, kg/m³.
    pub density_kg_m3: f64,
    /// Bodies `0..ballast_bodies` are the ballast.
    pub ballast_bodies: usize,
    /// The fines, when the specimen is fouled by fines.
    pub fines: Option<FinesInWorld>,
    /// The geogrid, when there is one.
    pub geogrid: Option<GridInWorld>,
    /// Mean descent speed of the plate over the last 1000–2000 steps of the consolidation,
    /// m/s (positive: the specimen still compacts under σn). 0 before consolidating.
    pub consolidation_creep_m_s: f64,
    /// Which half moves while shearing.
    pub moving_half: MovingHalf,
    /// What local damping damps against while shearing.
    pub damping_frame: DampingFrame,
    /// Plate speed below which the consolidation is at rest, m/s.
    pub rest_speed_m_s: f64,
    /// Shear displacement over which the moving half accelerates from rest, m (0: none).
    pub shear_start_m: f64,
    contacts: PlateContacts,
    upper_weight_n: f64,
    steps: u64,
}

/// One step's measurement.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ShearState {
    /// δ, m.
    pub shear_displacement_m: f64,
    /// τ, Pa.
    pub shear_stress_pa: f64,
    /// σn, Pa.
    pub normal_stress_pa: f64,
    /// Plate rise since shearing started, m (dilation positive).
    pub vertical_displacement_m: f64,
}

impl ShearState {
    /// As a curve row (strains on box length L and specimen height h).
    pub fn curve_point(&self, length_m: f64, height_m: f64) -> CurvePoint {
        CurvePoint {
            shear_displacement_mm: self.shear_displacement_m * 1e3,
            shear_strain_percent: 100.0 * self.shear_displacement_m / length_m,
            shear_stress_kpa: self.shear_stress_pa * 1e-3,
            normal_stress_kpa: self.normal_stress_pa * 1e-3,
            vertical_displacement_mm: self.vertical_displacement_m * 1e3,
            vertical_strain_percent: 100.0 * self.vertical_displacement_m / height_m,
        }
    }
}

/// d50 by mass of the specimen's equal-volume spheres, m.
pub fn d50_m(specimen: &Specimen) -> f64 {
    let mut d: Vec<(f64, f64)> = specimen
        .particles
        .iter()
        .map(|p| {
            let v = match p.template {
                Some(t) => specimen.templates[t].mass_properties().volume_m3 * p.scale.powi(3),
                None => 4.0 / 3.0 * std::f64::consts::PI * p.scale.powi(3),
            };
            ((6.0 * v / std::f64::consts::PI).cbrt(), v)
        })
        .collect();
    d.sort_by(|a, b| a.0.total_cmp(&b.0));
    let total: f64 = d.iter().map(|x| x.1).sum();
    let mut acc = 0.0;
    for (di, v) in d {
        acc += v;
        if acc >= 0.5 * total {
            return di;
        }
    }
    0.0
}

/// Inertial number I = γ̇·d50/√(σn/ρ), with γ̇ = v/h (shear velocity over specimen height).
pub fn inertial_number(
    shear_velocity_m_s: f64,
    height_m: f64,
    d50_m: f64,
    normal_stress_pa: f64,
    density_kg_m3: f64,
) -> f64 {
    shear_velocity_m_s / height_m * d50_m / (normal_stress_pa / density_kg_m3).sqrt()
}

impl DirectShearTest {
    /// Build the test of `scene` on `specimen` (its own friction, damping and time step). With
    /// `[fouling] model = "fines"` the fines are placed here ([`SceneFines::place`]); the
    /// `reduced-friction` model lowers the ballast friction; a `[geogrid]` is rebuilt where
    /// the specimen's preparation left it.
    pub fn new(scene: &DirectShearScene, specimen: &Specimen) -> Result<Self, String> {
        let fines = SceneFines::place(scene, specimen)?;
        Self::with_fines(scene, specimen, fines.as_ref())
    }

    /// As [`DirectShearTest::new`] with fines already placed (`None`: no fines).
    pub fn with_fines(
        scene: &DirectShearScene,
        specimen: &Specimen,
        fines: Option<&SceneFines>,
    ) -> Result<Self, String> {
        let bx = scene.shear_box();
        let t = &scene.test;
        let mut ballast = scene.ballast_material();
        ballast.friction = scene.test_ballast_friction()?;
        let mut extra = Vec::new();
        let mut defs = specimen.body_defs();
        let ballast_bodies = defs.len();
        // The grid before the fines: multi-rate stepping needs the fines to be the last
        // bodies. Materials keep their order (fines, then the grid).
        let grid = GridInWorld::for_scene(scene, specimen)?;
        let fines_material = fines.map(|f| {
            extra.push(f.setup.material.clone());
            extra.len()
        });
        let mut grid_at = None;
        if let Some(sg) = &grid {
            extra.push(sg.material.material.clone());
            let first = defs.len();
            let mut gd = sg.grid.body_defs(1 + extra.len());
            for (d, p) in gd.iter_mut().zip(&sg.positions_m) {
                d.position_m = Vec3::from(*p);
            }
            defs.extend(gd);
            grid_at = Some(first);
        }
        let mut fines_at = None;
        if let (Some(f), Some(material)) = (fines, fines_material) {
            let first = defs.len();
            defs.extend(f.full_size_body_defs(1 + material));
            fines_at = Some((first, f));
        }
        let bw = BoxWorld {
            ballast,
            walls: scene.wall_material(),
            shear_box: bx,
            local_damping: t.local_damping,
            safety_factor: t.safety_factor,
            extra_materials: extra,
        };
        let (mut world, walls) = bw.build(defs, specimen.plate_z_m)?;
        let fines_in = fines_at.map(|(first, f)| FinesInWorld::new(&mut world, first, f));
        if fines_in.is_some() {
            // Soft fines (coal: kn 1.27e4 N/m) pinched between ballast particles: 19 N
            // already presses one by its whole radius, and ballast contacts carry 10–1000 N.
            // The linear law allows it; a run is stopped as unstable only once a fine is
            // wholly inside another sphere.
            world.max_overlap_fraction = world.max_overlap_fraction.max(2.0);
        }
        let mut geogrid = None;
        if let (Some(sg), Some(first)) = (&grid, grid_at) {
            let (g, m) = (&sg.grid, &sg.material);
            // Bonded at the positions the preparation left, so the bonds start unstressed
            // there; the strain is measured from the grid as generated.
            g.bond_in_world(&mut world, first, m.bond)
                .map_err(|e| format!("geogrid: {e}"))?;
            world
                .set_time_step(TimeStep::SafetyFactor(t.safety_factor))
                .map_err(|e| format!("geogrid: {e}"))?;
            geogrid = Some(GridInWorld::new(g, first));
        }
        let servo = ServoPlate {
            target_stress_pa: t.normal_stress_pa,
            alpha: t.servo_alpha,
            max_speed_m_s: t.servo_max_speed_m_s,
            contact_stiffness_n_m: pair_kn(&world),
            integral_fraction: t.servo_integral_fraction,
            integral_m_s: 0.0,
        };
        let mut s = Self {
            world,
            walls,
            shear_box: bx,
            servo,
            shear_velocity_m_s: t.shear_velocity_m_s,
            plate_weight_n: t.plate_mass_kg * G,
            plate_start_z_m: specimen.plate_z_m,
            specimen_height_m: specimen.plate_z_m,
            d50_m: d50_m(specimen),
            density_kg_m3: scene.ballast.density_kg_m3,
            ballast_bodies,
            fines: fines_in,
            geogrid,
            consolidation_creep_m_s: 0.0,
            moving_half: t.moving_half,
            damping_frame: t.local_damping_frame,
            rest_speed_m_s: t.consolidation_rest_speed(),
            shear_start_m: t.shear_start_m,
            contacts: PlateContacts::default(),
            upper_weight_n: 0.0,
            steps: 0,
        };
        s.update_slow();
        Ok(s)
    }

    fn update_slow(&mut self) {
        self.contacts = plate_contacts(&self.world, &self.walls);
        let plane = 0.5 * self.shear_box.height_m;
        let b = &self.world.bodies;
        // Clamped geogrid spheres are held by the frame: their weight is not on the plane.
        self.upper_weight_n = (0..b.len())
            .filter(|&k| b.pos[k].z > plane && !b.fixed[k])
            .map(|k| b.mass[k] * G)
            .sum();
    }

    /// Measurement at the last step.
    pub fn state(&self) -> ShearState {
        let f = self.walls.measure(&self.world, &self.shear_box);
        let bx = &self.shear_box;
        let area = contact_area_m2(bx.length_m, bx.width_m, f.shear_displacement_m);
        let fnorm = normal_force_n(f.plate_load_n, self.upper_weight_n, self.plate_weight_n);
        // A geogrid clamped to the stationary frame passes its pull to it, as the upper walls do.
        let clamp_n = match &self.geogrid {
            Some(g) if !g.clamped_to_lower => g.clamp_force_x_n(&self.world),
            _ => 0.0,
        };
        ShearState {
            shear_displacement_m: f.shear_displacement_m,
            shear_stress_pa: (f.shear_force_n + clamp_n) / area,
            normal_stress_pa: fnorm / area,
            vertical_displacement_m: f.plate_z_m - self.plate_start_z_m,
        }
    }

    /// One step: servo update of the plate, lower half at `shear_velocity` (0 while
    /// consolidating), or the upper half and plate at −`shear_velocity` with
    /// [`MovingHalf::Upper`].
    pub fn step(&mut self, shearing: bool) -> Result<ShearState, String> {
        if self.steps.is_multiple_of(50) {
            self.update_slow();
        }
        let st = self.state();
        let bx = &self.shear_box;
        let area = contact_area_m2(bx.length_m, bx.width_m, st.shear_displacement_m);
        let v =
            self.servo
                .pi_velocity_m_s(st.normal_stress_pa, area, self.contacts, self.world.dt_s);
        self.walls.set_plate_velocity(&mut self.world, v);
        let vx = if shearing {
            shear_start_velocity_m_s(
                self.shear_velocity_m_s,
                self.shear_start_m,
                st.shear_displacement_m,
                self.world.dt_s,
            )
        } else {
            0.0
        };
        let (lower, upper) = self.moving_half.velocities_m_s(vx);
        if upper != 0.0 && st.shear_displacement_m == 0.0 && self.shear_start_m == 0.0 {
            // The first step of shearing with the upper half moving: the specimen, at rest
            // in the lower half's frame until now, is seen from it, so every body gets the
            // upper half's velocity too (the same test in that frame). With a start
            // displacement the halves start from rest in either frame: no jump to mirror.
            for k in 0..self.world.bodies.len() {
                if !self.world.bodies.fixed[k] {
                    self.world.bodies.vel[k].x += upper;
                }
            }
        }
        self.walls.set_lower_velocity(&mut self.world, lower);
        self.walls.set_upper_velocity(&mut self.world, upper);
        self.world.damping_reference = self.damping_frame.reference(bx, lower, upper);
        if let Some(g) = &self.geogrid {
            g.move_clamps(&mut self.world, vx);
        }
        self.world.step().map_err(|e| e.to_string())?;
        self.steps += 1;
        Ok(self.state())
    }

    /// Consolidate under the servo until the specimen is in equilibrium under σn: for 1000
    /// steps σn within 1 % of the target and the plate slower than `rest_speed_m_s` (default
    /// 1 % of the shear velocity, `[test] consolidation_rest_speed_m_s`),
    /// and PFC's mean unbalanced-force ratio below 1 % (at most `max_steps`); with fines, also
    /// their mean speed below 1 % of the shear velocity (the ratio alone is ruled by the
    /// ballast's forces and passes while fines still fall through the voids). Fines placed
    /// smaller are first grown to full size ([`FinesInWorld::grow`], steps not counted in
    /// `max_steps`). The plate height then becomes the reference of the vertical displacement,
    /// and [`DirectShearTest::consolidation_creep_m_s`] says how fast the plate still
    /// descended at the end: a loose specimen that reaches the step cap keeps compacting
    /// while it is sheared, and a slower test gives it more time to (docs/direct-shear.md).
    /// Returns the steps taken.
    pub fn consolidate(&mut self, max_steps: u64) -> Result<u64, String> {
        self.consolidate_with_progress(max_steps, &mut |_, _| {})
    }

    /// [`DirectShearTest::consolidate`], calling `progress(steps, most steps)` every 500 steps.
    pub fn consolidate_with_progress(
        &mut self,
        max_steps: u64,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<u64, String> {
        let mut n = 0;
        if let Some(f) = self.fines.as_mut() {
            n += f.grow(&mut self.world)?;
        }
        self.split_fines_step()?;
        let target = self.servo.target_stress_pa;
        let slow = self.rest_speed_m_s;
        let mut calm = 0;
        let max_steps = max_steps + n;
        // Plate heights at the last two multiples of 1000 steps: the creep window.
        let z0 = self.walls.plate_z_m(&self.world);
        let (mut mark, mut prev_mark) = ((n, z0), (n, z0));
        while n < max_steps {
            let s = self.step(false)?;
            n += 1;
            if n.is_multiple_of(1000) {
                prev_mark = mark;
                mark = (n, self.walls.plate_z_m(&self.world));
            }
            if n.is_multiple_of(500) {
                progress(n, max_steps);
            }
            let v = self.world.walls[self.walls.plate].velocity_m_s.z;
            if (s.normal_stress_pa - target).abs() < 0.01 * target && v.abs() < slow {
                calm += 1;
            } else {
                calm = 0;
            }
            // The ratio sweeps every contact: checked every 50 steps, not in each.
            if calm >= 1000
                && n.is_multiple_of(50)
                && self.world.unbalanced_force_ratio() < 0.01
                && self.fines_mean_speed_m_s().is_none_or(|v| v < slow)
            {
                break;
            }
        }
        self.plate_start_z_m = self.walls.plate_z_m(&self.world);
        self.specimen_height_m = self.plate_start_z_m;
        let (n_prev, z_prev) = prev_mark;
        self.consolidation_creep_m_s = if n > n_prev {
            (z_prev - self.plate_start_z_m) / ((n - n_prev) as f64 * self.world.dt_s)
        } else {
            0.0
        };
        Ok(n)
    }

    /// From now on advance the fines on their own longer step (multi-rate stepping,
    /// [`ballast_solver::multirate`]): once every `[fouling] step_ratio` test steps, or with 0
    /// the largest ratio within the test's safety factor of their critical step. With a
    /// geogrid too: its bonds join grid spheres only, and its bodies come before the fines.
    /// Returns the ratio in use (1: every step; none without fines).
    pub fn split_fines_step(&mut self) -> Result<Option<u32>, String> {
        let Some(f) = self.fines.as_ref() else {
            return Ok(None);
        };
        if let Some(m) = self.world.multirate() {
            return Ok(Some(m.ratio));
        }
        if f.first_body + f.count != self.world.bodies.len() {
            return Err(format!(
                "fouling: the fines are bodies {}..{} of {}, not the last ones: they cannot \
                 take their own step",
                f.first_body,
                f.first_body + f.count,
                self.world.bodies.len()
            ));
        }
        let ratio = match f.step_ratio {
            0 => {
                let safety = self.world.dt_s / self.world.critical_dt_s;
                self.world.largest_multirate_ratio(f.first_body, safety)
            }
            r => r,
        };
        self.world
            .set_multirate(f.first_body, ratio)
            .map_err(|e| format!("fouling.step_ratio = {}: {e}", f.step_ratio))?;
        Ok(Some(ratio))
    }

    /// Steps of the test per step of the fines (1 without multi-rate stepping).
    pub fn fines_step_ratio(&self) -> u32 {
        self.world.multirate().map_or(1, |m| m.ratio)
    }

    /// Hold the consolidated specimen under the servo for `steps` more steps, then take the
    /// plate height as the reference again. A packing is chaotic: after a few hundred steps
    /// the same consolidated specimen shears as another realization would (the rate check's
    /// realizations).
    pub fn hold(&mut self, steps: u64) -> Result<(), String> {
        for _ in 0..steps {
            self.step(false)?;
        }
        self.plate_start_z_m = self.walls.plate_z_m(&self.world);
        self.specimen_height_m = self.plate_start_z_m;
        Ok(())
    }

    /// Steps needed to shear to `displacement_m`. Accelerating uniformly over a start
    /// displacement δ_s takes as long as 2δ_s at full speed.
    pub fn steps_for(&self, displacement_m: f64) -> u64 {
        let start = self.shear_start_m;
        // The distance that takes as long at full speed (without a start, the displacement
        // itself, so the step count is the same expression as before to the bit).
        let at_full_speed_m = if displacement_m <= start {
            2.0 * (displacement_m * start).sqrt()
        } else {
            displacement_m + start
        };
        (at_full_speed_m / (self.shear_velocity_m_s * self.world.dt_s)).ceil() as u64
    }

    /// Inertial number of the test at its target σn.
    pub fn inertial_number(&self) -> f64 {
        inertial_number(
            self.shear_velocity_m_s,
            self.specimen_height_m,
            self.d50_m,
            self.servo.target_stress_pa,
            self.density_kg_m3,
        )
    }

    /// The whole test as plain data, for bit-identical restarts.
    pub fn save_state(&self) -> DirectShearSaved {
        DirectShearSaved {
            world: self.world.save_state(),
            walls: self.walls,
            shear_box: self.shear_box,
            servo: self.servo.clone(),
            shear_velocity_m_s: self.shear_velocity_m_s,
            plate_weight_n: self.plate_weight_n,
            plate_start_z_m: self.plate_start_z_m,
            specimen_height_m: self.specimen_height_m,
            d50_m: self.d50_m,
            density_kg_m3: self.density_kg_m3,
            ballast_bodies: self.ballast_bodies,
            fines: self.fines.clone(),
            geogrid: self.geogrid.clone(),
            consolidation_creep_m_s: self.consolidation_creep_m_s,
            moving_half: self.moving_half,
            damping_frame: self.damping_frame,
            rest_speed_m_s: self.rest_speed_m_s,
            shear_start_m: self.shear_start_m,
            contacts: self.contacts,
            upper_weight_n: self.upper_weight_n,
            steps: self.steps,
        }
    }

    /// An independent copy that continues bit for bit as this test would (the rate check
    /// shears one consolidated specimen at two rates).
    pub fn copy(&self) -> Self {
        Self::from_state(self.save_state())
    }

    /// Continue a saved test.
    pub fn from_state(s: DirectShearSaved) -> Self {
        Self {
            world: World::from_state(s.world),
            walls: s.walls,
            shear_box: s.shear_box,
            servo: s.servo,
            shear_velocity_m_s: s.shear_velocity_m_s,
            plate_weight_n: s.plate_weight_n,
            plate_start_z_m: s.plate_start_z_m,
            specimen_height_m: s.specimen_height_m,
            d50_m: s.d50_m,
            density_kg_m3: s.density_kg_m3,
            ballast_bodies: s.ballast_bodies,
            fines: s.fines,
            geogrid: s.geogrid,
            consolidation_creep_m_s: s.consolidation_creep_m_s,
            moving_half: s.moving_half,
            damping_frame: s.damping_frame,
            rest_speed_m_s: s.rest_speed_m_s,
            shear_start_m: s.shear_start_m,
            contacts: s.contacts,
            upper_weight_n: s.upper_weight_n,
            steps: s.steps,
        }
    }

    /// The fines now: (fraction touching a ballast particle, a wall or another fine, mean
    /// speed m/s); none without fines. Fines still falling through the voids touch nothing.
    pub fn fines_state(&self) -> Option<(f64, f64)> {
        let f = self.fines.as_ref()?;
        let range = f.first_body..f.first_body + f.count;
        let mut touching = vec![false; f.count];
        for c in self.world.snapshot_contacts() {
            for b in [Some(c.i), c.j].into_iter().flatten() {
                if range.contains(&b) {
                    touching[b - f.first_body] = true;
                }
            }
        }
        let n = f.count.max(1) as f64;
        let speed = self.fines_mean_speed_m_s()?;
        Some((touching.iter().filter(|&&t| t).count() as f64 / n, speed))
    }

    /// Mean speed of the fines, m/s (none without fines).
    pub fn fines_mean_speed_m_s(&self) -> Option<f64> {
        Some(self.fines.as_ref()?.mean_speed_m_s(&self.world))
    }

    /// Fraction of the fines below the shear plane (none without fines).
    pub fn fines_below_shear_plane(&self) -> Option<f64> {
        let plane = 0.5 * self.shear_box.height_m;
        Some(self.fines.as_ref()?.fraction_below(&self.world, plane))
    }

    /// Let the fines settle with the ballast held ([`FinesInWorld::settle`]: at most
    /// `max_time_s` of simulated time, until their mean speed is below 5 % of the shear
    /// velocity and they are carried: a few percolate down through the skeleton for much
    /// longer and finish in the consolidation). Returns what the settling came to; none
    /// without fines.
    pub fn settle_fines(&mut self, max_time_s: f64) -> Result<Option<FinesSettling>, String> {
        self.settle_fines_with_progress(max_time_s, &mut |_, _| {})
    }

    /// [`DirectShearTest::settle_fines`], calling `progress(steps, most steps)` every 100 steps.
    pub fn settle_fines_with_progress(
        &mut self,
        max_time_s: f64,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Option<FinesSettling>, String> {
        let Some(f) = self.fines.as_mut() else {
            return Ok(None);
        };
        let rest = 0.05 * self.shear_velocity_m_s;
        let safety = self.world.dt_s / self.world.critical_dt_s;
        let r = f.settle(&mut self.world, safety, max_time_s, rest, progress)?;
        self.update_slow();
        Ok(Some(r))
    }

    /// Porosity of the ballast now, 1 − V_ballast/(L·B·plate height).
    pub fn porosity(&self) -> f64 {
        let v: f64 = self.world.bodies.volume[..self.ballast_bodies].iter().sum();
        let bx = &self.shear_box;
        1.0 - v / (bx.length_m * bx.width_m * self.walls.plate_z_m(&self.world))
    }
}

/// A [`DirectShearTest`] as plain data (world, walls, servo and the test's counters).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DirectShearSaved {
    world: WorldState,
    walls: ShearBoxWalls,
    shear_box: ShearBox,
    servo: ServoPlate,
    shear_velocity_m_s: f64,
    plate_weight_n: f64,
    plate_start_z_m: f64,
    specimen_height_m: f64,
    d50_m: f64,
    density_kg_m3: f64,
    ballast_bodies: usize,
    fines: Option<FinesInWorld>,
    geogrid: Option<GridInWorld>,
    consolidation_creep_m_s: f64,
    moving_half: MovingHalf,
    damping_frame: DampingFrame,
    rest_speed_m_s: f64,
    shear_start_m: f64,
    contacts: PlateContacts,
    upper_weight_n: f64,
    steps: u64,
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn inertial_number_formula() {
        // v = 0.01 m/s over 0.2 m, d50 = 0.025 m, 51 kPa, 2700 kg/m³.
        let i = inertial_number(0.01, 0.2, 0.025, 51e3, 2700.0);
        assert!((i - 0.05 * 0.025 / (51e3f64 / 2700.0).sqrt()).abs() < 1e-15);
    }
}
