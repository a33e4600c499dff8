//! Fouling fines placed in the voids of a prepared ballast specimen, up to a target Void
//! Contaminant Index.
//!
//! **Amount.** VCI is the bulk volume of the fines over the void volume of the ballast
//! (seed 001 Eq. 1; seed 002 Eq. 2, see [`crate::vci`]). The void volume is that of the
//! specimen as prepared: V_void = L·B·h_plate − V_b, with V_b the true volume of the clumps
//! (their templates' volumes) and h_plate the plate height, so e_b = V_void/V_b is the
//! specimen's own void ratio (1 − porosity over porosity). A target VCI needs fines of solid
//! volume V_f = VCI/100 · V_void/(1 + e_f) ([`crate::vci::fines_for_vci`]); e_f is the void
//! ratio of the fouling material (the preset's, seed 004 Table 1, unless given). The VCI
//! reported is the same formula read backwards on the fines actually placed:
//! VCI = (1 + e_f)·V_f/V_void · 100.
//!
//! **Placement: random sequential addition (RSA).** Fines are added one at a time at points
//! drawn uniformly in the free space and kept only when they overlap neither a ballast sphere,
//! nor a wall (floor, the four sides, the plate), nor a fine already placed. Two grids make
//! this fast:
//!
//! - a coarse cell grid over the ballast spheres (each cell lists the spheres that a fine
//!   centred in it could touch) answers "does this fine touch the ballast" with a handful of
//!   distance checks;
//! - a fine cell grid of edge a = (2·r_min − tol)/√3 holds at most one fine centre per cell
//!   (its diagonal is shorter than the closest approach of two centres). Candidate points are
//!   drawn in the cells still *live*: a cell dies when it holds a fine, when it lies wholly in
//!   the excluded zone of a ballast sphere or of a fine (its centre closer than
//!   R + r_min − tol − a√3/2), or when `max_failures_per_cell` candidates drawn in it were all
//!   refused. Drawing a live cell uniformly and a point uniformly in it is uniform sampling of
//!   the space not yet known to be excluded, so the process is RSA; the failure limit only
//!   gives up on cells whose free part is a sliver.
//!
//! The target count is reached, or every cell dies: the voids are then jammed for RSA (about
//! 0.38 solid fraction in open space, less in the narrow ballast voids) and
//! [`FinesError::Unreachable`] says the largest VCI reached. Higher VCI (seed 001's 70 % needs
//! a solid fraction of the voids of 0.45) needs the fines placed smaller and grown in the
//! DEM (`placement_radius_factor` < 1) — the growth is the scene's job, as for clumps.
//!
//! **Tolerance.** With `overlap_tolerance_m` = 0 (the default) no fine overlaps a ballast
//! sphere, a wall or another fine at all (up to rounding, ~1e-18 m); a tolerance tol > 0
//! accepts overlaps up to tol (at most a tenth of the smallest radius). The placement
//! measures and reports the largest overlaps afterwards, by the same grids.
//!
//! Deterministic: one [`Rng`] stream from `seed`, single-threaded, the same fines for the
//! same specimen and options on every machine.

use std::fmt;

use ballast_core::{BodyKind, ClumpTemplate, Quat, Rng, Vec3};
use ballast_solver::BodyDef;
use nalgebra::Quaternion;

use crate::specimen::Specimen;
use crate::vci::{fines_count, fines_for_vci, BallastSpecimen, FinesPreset};

/// How fines are placed.
#[derive(Debug, Clone, PartialEq)]
pub struct FinesOptions {
    /// Mean radius of a fine, m (coal 1.5e-3, clay 0.6e-3).
    pub radius_m: f64,
    /// Relative half-width of a uniform spread of radii: r ∈ [r(1 − s), r(1 + s)]; 0 for
    /// monodisperse fines, at most 0.5.
    pub radius_spread: f64,
    /// Void ratio e_f of the fouling material in VCI (seed 001 Eq. 1).
    pub fines_void_ratio: f64,
    /// Seed of the random stream.
    pub seed: u64,
    /// Largest overlap accepted (fine–ballast, fine–wall, fine–fine), m; 0 for none.
    pub overlap_tolerance_m: f64,
    /// Fines are placed with radius factor·r (0 < factor ≤ 1), to be grown to r in the DEM;
    /// the VCI counts the full radius r.
    pub placement_radius_factor: f64,
    /// Refused candidates after which a cell is given up (≥ 1).
    pub max_failures_per_cell: u32,
}

impl FinesOptions {
    /// Options for a preset: its grain radius and void ratio, monodisperse, no tolerance,
    /// placed at full size, 16 failures per cell.
    pub fn from_preset(preset: &FinesPreset, seed: u64) -> Self {
        Self {
            radius_m: preset.grain_radius_m,
            radius_spread: 0.0,
            fines_void_ratio: preset.index.void_ratio,
            seed,
            overlap_tolerance_m: 0.0,
            placement_radius_factor: 1.0,
            max_failures_per_cell: 16,
        }
    }

    fn validate(&self) -> Result<(), FinesError> {
        let bad = |m: String| Err(FinesError::Input(m));
        let r = self.radius_m;
        if !(r.is_finite() && r > 0.0) {
            return bad(format!(
                "fines radius_m must be a finite number > 0 (got {r})"
            ));
        }
        let s = self.radius_spread;
        if !(s.is_finite() && (0.0..=0.5).contains(&s)) {
            return bad(format!("fines radius_spread must be in [0, 0.5] (got {s})"));
        }
        let e = self.fines_void_ratio;
        if !(e.is_finite() && e >= 0.0) {
            return bad(format!(
                "fines fines_void_ratio must be a finite number ≥ 0 (got {e})"
            ));
        }
        let f = self.placement_radius_factor;
        if !(f.is_finite() && f > 0.0 && f <= 1.0) {
            return bad(format!(
                "fines placement_radius_factor must be in (0, 1] (got {f})"
            ));
        }
        let t = self.overlap_tolerance_m;
        let r_min = r * (1.0 - s) * f;
        if !(t.is_finite() && t >= 0.0 && t <= 0.1 * r_min) {
            return bad(format!(
                "fines overlap_tolerance_m must be in [0, {:.3e}] m, a tenth of the smallest \
                 placed radius (got {t})",
                0.1 * r_min
            ));
        }
        if self.max_failures_per_cell == 0 {
            return bad("fines max_failures_per_cell must be ≥ 1 (got 0)".into());
        }
        Ok(())
    }
}

/// Fines placed in a specimen, and how well the target was met.
#[derive(Debug, Clone, PartialEq)]
pub struct FinesPlacement {
    /// Centres, m.
    pub centres_m: Vec<[f64; 3]>,
    /// Full radii, m (the VCI counts these).
    pub radii_m: Vec<f64>,
    /// The fines are placed (and free of overlap) at this fraction of their full radii.
    pub placement_radius_factor: f64,
    /// Fines placed.
    pub count: usize,
    /// Fines the target needs.
    pub target_count: usize,
    /// Target VCI, %.
    pub target_vci_percent: f64,
    /// VCI of the fines placed, % ((1 + e_f)·V_f/V_void·100).
    pub vci_percent_reached: f64,
    /// Solid volume of the fines placed (full radii), m³.
    pub volume_m3: f64,
    /// Void volume of the ballast L·B·h_plate − V_b, m³.
    pub void_volume_m3: f64,
    /// Void ratio of the ballast e_b = V_void/V_b.
    pub ballast_void_ratio: f64,
    /// e_f used.
    pub fines_void_ratio: f64,
    /// Largest overlap of a placed fine with a ballast sphere, m (0 when none).
    pub max_overlap_with_ballast_m: f64,
    /// Largest overlap between two placed fines, m.
    pub max_overlap_between_fines_m: f64,
    /// Largest overlap of a placed fine with a wall of the box or the plate, m.
    pub max_overlap_with_walls_m: f64,
    /// Candidate points drawn.
    pub attempts: u64,
}

impl FinesPlacement {
    /// Radii at which the fines are placed, m (full radius × placement factor).
    pub fn placed_radii_m(&self) -> Vec<f64> {
        self.radii_m
            .iter()
            .map(|r| r * self.placement_radius_factor)
            .collect()
    }

    /// Body definitions (kind [`BodyKind::Fine`], material `material`) at the placed radii.
    pub fn body_defs(&self, material: usize) -> Vec<BodyDef> {
        self.centres_m
            .iter()
            .zip(self.placed_radii_m())
            .map(|(c, r)| {
                let mut d = BodyDef::sphere(r, material, Vec3::from(*c));
                d.kind = BodyKind::Fine;
                d
            })
            .collect()
    }
}

/// Why fines could not be placed.
#[derive(Debug, Clone, PartialEq)]
pub enum FinesError {
    /// A bad input; the message names the field.
    Input(String),
    /// The voids jammed before the target; the packing reached is kept.
    Unreachable {
        /// Target VCI, %.
        target_vci_percent: f64,
        /// Largest VCI reached, %.
        reached_vci_percent: f64,
        /// The jammed packing.
        placement: Box<FinesPlacement>,
    },
}

impl fmt::Display for FinesError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FinesError::Input(m) => f.write_str(m),
            FinesError::Unreachable {
                target_vci_percent,
                reached_vci_percent,
                placement,
            } => write!(
                f,
                "fines: target_vci_percent = {target_vci_percent} is not reachable by random \
                 sequential addition in these voids: they jammed after {} of {} fines, at VCI \
                 {reached_vci_percent:.2} % (the largest reachable); ask for at most that, or \
                 place the fines smaller (placement_radius_factor < 1) and grow them in the DEM",
                placement.count, placement.target_count
            ),
        }
    }
}

impl std::error::Error for FinesError {}

/// The spheres of the specimen's ballast in the world frame, `(centre_m, radius_m)`.
pub fn specimen_spheres(specimen: &Specimen) -> Result<Vec<([f64; 3], f64)>, FinesError> {
    let centroids: Vec<Vec3> = specimen
        .templates
        .iter()
        .map(|t: &ClumpTemplate| t.mass_properties().centroid_m)
        .collect();
    let mut out = Vec::new();
    for (k, p) in specimen.particles.iter().enumerate() {
        let x = Vec3::from(p.position_m);
        if !(x.iter().all(|v| v.is_finite()) && p.scale.is_finite() && p.scale > 0.0) {
            return Err(FinesError::Input(format!(
                "specimen particles[{k}]: position_m and scale must be finite, scale > 0"
            )));
        }
        match p.template {
            None => out.push((p.position_m, p.scale)),
            Some(t) => {
                let tpl = specimen.templates.get(t).ok_or_else(|| {
                    FinesError::Input(format!(
                        "specimen particles[{k}]: template {t} does not exist"
                    ))
                })?;
                let o = p.orientation;
                let q = Quat::from_quaternion(Quaternion::new(o[0], o[1], o[2], o[3]));
                for s in &tpl.spheres {
                    let off = (Vec3::from(s.center_m) - centroids[t]) * p.scale;
                    out.push(((x + q * off).into(), s.radius_m * p.scale));
                }
            }
        }
    }
    Ok(out)
}

/// A uniform cell grid over [0, L] × [0, B] × [0, H].
#[derive(Debug, Clone, Copy)]
struct Grid {
    cell: f64,
    n: [usize; 3],
}

impl Grid {
    fn new(extent: [f64; 3], cell: f64) -> Self {
        let n = extent.map(|e| ((e / cell).ceil() as usize).max(1));
        Self { cell, n }
    }
    fn len(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }
    fn coord(&self, x: f64, axis: usize) -> usize {
        ((x / self.cell).floor().max(0.0) as usize).min(self.n[axis] - 1)
    }
    fn index(&self, i: [usize; 3]) -> usize {
        (i[2] * self.n[1] + i[1]) * self.n[0] + i[0]
    }
    fn cell_of(&self, p: [f64; 3]) -> [usize; 3] {
        [
            self.coord(p[0], 0),
            self.coord(p[1], 1),
            self.coord(p[2], 2),
        ]
    }
    /// Cell index range on one axis covering [lo, hi].
    fn range(&self, lo: f64, hi: f64, axis: usize) -> std::ops::RangeInclusive<usize> {
        self.coord(lo, axis)..=self.coord(hi, axis)
    }
}

/// Ballast spheres binned by the cells a fine centred there could touch them from.
struct BallastIndex {
    grid: Grid,
    start: Vec<u32>,
    items: Vec<u32>,
    spheres: Vec<([f64; 3], f64)>,
}

impl BallastIndex {
    /// `reach`: the largest fine radius that will be asked about.
    fn new(spheres: Vec<([f64; 3], f64)>, extent: [f64; 3], reach: f64) -> Self {
        let mean_r = if spheres.is_empty() {
            reach
        } else {
            spheres.iter().map(|s| s.1).sum::<f64>() / spheres.len() as f64
        };
        let grid = Grid::new(extent, (4.0 * reach).max(mean_r));
        let mut count = vec![0u32; grid.len() + 1];
        let each = |s: &([f64; 3], f64), f: &mut dyn FnMut(usize)| {
            let (c, r) = (s.0, s.1 + reach);
            for iz in grid.range(c[2] - r, c[2] + r, 2) {
                for iy in grid.range(c[1] - r, c[1] + r, 1) {
                    for ix in grid.range(c[0] - r, c[0] + r, 0) {
                        f(grid.index([ix, iy, iz]));
                    }
                }
            }
        };
        for s in &spheres {
            each(s, &mut |k| count[k + 1] += 1);
        }
        for k in 0..grid.len() {
            count[k + 1] += count[k];
        }
        let mut fill = count.clone();
        let mut items = vec![0u32; count[grid.len()] as usize];
        for (i, s) in spheres.iter().enumerate() {
            each(s, &mut |k| {
                items[fill[k] as usize] = i as u32;
                fill[k] += 1;
            });
        }
        Self {
            grid,
            start: count,
            items,
            spheres,
        }
    }

    /// Largest overlap R + r − d of a fine (p, r) with a ballast sphere (≤ 0: none); stops at
    /// the first overlap above `stop`.
    fn overlap(&self, p: [f64; 3], r: f64, stop: f64) -> f64 {
        let k = self.grid.index(self.grid.cell_of(p));
        let mut worst = f64::NEG_INFINITY;
        for &i in &self.items[self.start[k] as usize..self.start[k + 1] as usize] {
            let (c, rb) = self.spheres[i as usize];
            if let Some(o) = overlap_of(p, r, c, rb) {
                if o > worst {
                    worst = o;
                    if o > stop {
                        return o;
                    }
                }
            }
        }
        worst
    }
}

/// Overlap R + r − d of spheres (p, r) and (c, rc) when they overlap.
#[inline]
fn overlap_of(p: [f64; 3], r: f64, c: [f64; 3], rc: f64) -> Option<f64> {
    let (dx, dy, dz) = (p[0] - c[0], p[1] - c[1], p[2] - c[2]);
    let reach = r + rc;
    let d2 = dx * dx + dy * dy + dz * dz;
    (d2 < reach * reach).then(|| reach - d2.sqrt())
}

const EMPTY: u32 = u32::MAX;
const DEAD: u32 = u32::MAX - 1;

/// Place fines in the voids of `specimen` up to `target_vci_percent`.
///
/// The fines' solid volume is VCI/100 · V_void/(1 + e_f) (seed 001 Eq. 1 read backwards, see
/// the module notes); monodisperse fines are that volume over one fine's, rounded to the
/// nearest whole fine, so the VCI reached differs from the target by at most half a fine.
pub fn place_fines(
    specimen: &Specimen,
    target_vci_percent: f64,
    options: &FinesOptions,
) -> Result<FinesPlacement, FinesError> {
    options.validate()?;
    let (l, b, h) = (specimen.length_m, specimen.width_m, specimen.plate_z_m);
    for (name, v) in [("length_m", l), ("width_m", b), ("plate_z_m", h)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(FinesError::Input(format!(
                "specimen {name} must be a finite number > 0 (got {v})"
            )));
        }
    }
    // Checks every particle (template index, scale, position) before any volume is taken.
    let ballast_spheres = specimen_spheres(specimen)?;
    let v_b = specimen.solid_volume_m3();
    let v_void = l * b * h - v_b;
    if !v_b.is_finite() || v_b <= 0.0 {
        return Err(FinesError::Input(format!(
            "specimen particles: the specimen holds no ballast (solid volume {v_b} m³)"
        )));
    }
    if !v_void.is_finite() || v_void <= 0.0 {
        return Err(FinesError::Input(format!(
            "specimen: the ballast (solid volume {v_b:.4e} m³) leaves no voids below the plate \
             (box volume {:.4e} m³)",
            l * b * h
        )));
    }
    let ballast = BallastSpecimen::from_void_ratio(v_b, v_void / v_b)
        .map_err(|e| FinesError::Input(format!("specimen: {e}")))?;
    let e_f = options.fines_void_ratio;
    let amount = fines_for_vci(target_vci_percent, &ballast, e_f)
        .map_err(|e| FinesError::Input(e.to_string()))?;

    // Radii, full size, largest first.
    let mut rng = Rng::new(options.seed);
    let (r0, s) = (options.radius_m, options.radius_spread);
    let mut radii = Vec::new();
    if s == 0.0 {
        let n = fines_count(amount.solid_volume_m3, r0)
            .map_err(|e| FinesError::Input(e.to_string()))?;
        radii.resize(n as usize, r0);
    } else {
        let mut v = 0.0;
        let target = amount.solid_volume_m3;
        loop {
            let r = r0 * (1.0 + s * (2.0 * rng.uniform() - 1.0));
            let dv = sphere_volume(r);
            if v + 0.5 * dv > target {
                break;
            }
            v += dv;
            radii.push(r);
        }
        radii.sort_by(|a, b| b.total_cmp(a));
    }
    let factor = options.placement_radius_factor;
    let tol = options.overlap_tolerance_m;
    let r_min_placed = r0 * (1.0 - s) * factor;
    let r_max_placed = r0 * (1.0 + s) * factor;

    let extent = [l, b, h];
    let ballast_index = BallastIndex::new(ballast_spheres, extent, r_max_placed);
    let grid = Grid::new(
        extent,
        (2.0 * r_min_placed - tol) / 3f64.sqrt() * (1.0 - 1e-9),
    );
    let a = grid.cell;
    let half_diag = 0.5 * a * 3f64.sqrt();
    if grid.len() >= (DEAD as usize) {
        return Err(FinesError::Input(format!(
            "fines radius_m = {r0} is too small for this box: {} cells",
            grid.len()
        )));
    }
    let mut state = vec![EMPTY; grid.len()];
    let mut fails = vec![0u8; grid.len()];
    // Cells wholly inside a ballast sphere's excluded zone for the smallest fine.
    let kill = |state: &mut [u32], c: [f64; 3], rho: f64| {
        if rho <= 0.0 {
            return;
        }
        for iz in grid.range(c[2] - rho, c[2] + rho, 2) {
            let z = (iz as f64 + 0.5) * a - c[2];
            for iy in grid.range(c[1] - rho, c[1] + rho, 1) {
                let y = (iy as f64 + 0.5) * a - c[1];
                let w2 = rho * rho - y * y - z * z;
                if w2 <= 0.0 {
                    continue;
                }
                let w = w2.sqrt();
                let lo = ((c[0] - w) / a - 0.5).ceil().max(0.0);
                let hi = ((c[0] + w) / a - 0.5).floor().min((grid.n[0] - 1) as f64);
                if hi < lo {
                    continue;
                }
                let row = grid.index([0, iy, iz]);
                for st in &mut state[row + lo as usize..=row + hi as usize] {
                    if *st == EMPTY {
                        *st = DEAD;
                    }
                }
            }
        }
    };
    for &(c, rb) in &ballast_index.spheres {
        kill(&mut state, c, rb + r_min_placed - tol - half_diag);
    }
    // Cells wholly outside the region the centres may take for the smallest fine.
    let lo_wall = r_min_placed - tol;
    let mut live: Vec<u32> = Vec::new();
    for iz in 0..grid.n[2] {
        for iy in 0..grid.n[1] {
            for ix in 0..grid.n[0] {
                let k = grid.index([ix, iy, iz]);
                let i = [ix, iy, iz];
                let outside = (0..3).any(|ax| {
                    let (c0, c1) = (i[ax] as f64 * a, (i[ax] + 1) as f64 * a);
                    c1 <= lo_wall || c0 >= extent[ax] - lo_wall
                });
                if outside {
                    state[k] = DEAD;
                } else if state[k] == EMPTY {
                    live.push(k as u32);
                }
            }
        }
    }

    let max_fail = options.max_failures_per_cell.min(255) as u8;
    let mut centres: Vec<[f64; 3]> = Vec::with_capacity(radii.len());
    let mut placed_r: Vec<f64> = Vec::with_capacity(radii.len());
    let mut attempts = 0u64;
    let reach_cells = ((2.0 * r_max_placed) / a).ceil() as isize;
    'fines: for &r_full in &radii {
        let r = r_full * factor;
        loop {
            if live.is_empty() {
                break 'fines;
            }
            let pick = rng.below(live.len());
            let k = live[pick] as usize;
            if state[k] != EMPTY {
                live.swap_remove(pick);
                continue;
            }
            attempts += 1;
            let ix = k % grid.n[0];
            let iy = (k / grid.n[0]) % grid.n[1];
            let iz = k / (grid.n[0] * grid.n[1]);
            let p = [
                (ix as f64 + rng.uniform()) * a,
                (iy as f64 + rng.uniform()) * a,
                (iz as f64 + rng.uniform()) * a,
            ];
            let ok = (0..3).all(|ax| p[ax] >= r - tol && p[ax] <= extent[ax] - r + tol)
                && ballast_index.overlap(p, r, tol) <= tol
                && fines_overlap(&grid, &state, &centres, &placed_r, p, r, reach_cells, tol) <= tol;
            if !ok {
                fails[k] = fails[k].saturating_add(1);
                if fails[k] >= max_fail {
                    state[k] = DEAD;
                    live.swap_remove(pick);
                }
                continue;
            }
            let id = centres.len() as u32;
            centres.push(p);
            placed_r.push(r);
            kill(&mut state, p, r + r_min_placed - tol - half_diag);
            state[k] = id;
            live.swap_remove(pick);
            break;
        }
    }

    // Measure what was made.
    let count = centres.len();
    let mut worst_ballast: f64 = 0.0;
    let mut worst_walls: f64 = 0.0;
    let mut worst_fines: f64 = 0.0;
    for (own, (p, &r)) in centres.iter().zip(&placed_r).enumerate() {
        worst_ballast = worst_ballast.max(ballast_index.overlap(*p, r, f64::INFINITY));
        for ax in 0..3 {
            worst_walls = worst_walls.max(r - p[ax]).max(p[ax] + r - extent[ax]);
        }
        worst_fines = worst_fines.max(fines_overlap_excluding(
            &grid,
            &state,
            &centres,
            &placed_r,
            *p,
            r,
            reach_cells,
            own as u32,
        ));
    }
    let volume: f64 = radii[..count].iter().map(|&r| sphere_volume(r)).sum();
    // Random sequential addition leaves neighbours far apart in the list; in space-filling
    // order the contact loops find a fine's neighbours (and their bodies) in cache.
    let order = morton_order(&centres, extent);
    let centres: Vec<[f64; 3]> = order.iter().map(|&k| centres[k]).collect();
    let sorted_radii: Vec<f64> = order.iter().map(|&k| radii[k]).collect();
    let placement = FinesPlacement {
        centres_m: centres,
        radii_m: sorted_radii,
        placement_radius_factor: factor,
        count,
        target_count: radii.len(),
        target_vci_percent,
        vci_percent_reached: (1.0 + e_f) * volume / v_void * 100.0,
        volume_m3: volume,
        void_volume_m3: v_void,
        ballast_void_ratio: ballast.void_ratio,
        fines_void_ratio: e_f,
        max_overlap_with_ballast_m: worst_ballast,
        max_overlap_between_fines_m: worst_fines,
        max_overlap_with_walls_m: worst_walls,
        attempts,
    };
    if count < radii.len() {
        return Err(FinesError::Unreachable {
            target_vci_percent,
            reached_vci_percent: placement.vci_percent_reached,
            placement: Box::new(placement),
        });
    }
    Ok(placement)
}

/// Indices of `points` (in the box `[0, extent]`) sorted along the Z-order (Morton) curve of a
/// 1024³ grid; ties keep their order, so the result depends on the points only.
fn morton_order(points: &[[f64; 3]], extent: [f64; 3]) -> Vec<usize> {
    // Spread the 10 bits of `v` to every third bit.
    fn spread(v: u64) -> u64 {
        let mut x = v & 0x3ff;
        x = (x | (x << 16)) & 0x0300_00ff;
        x = (x | (x << 8)) & 0x0300_f00f;
        x = (x | (x << 4)) & 0x030c_30c3;
        (x | (x << 2)) & 0x0924_9249
    }
    let code = |p: &[f64; 3]| {
        let q = |a: usize| ((p[a] / extent[a]).clamp(0.0, 1.0) * 1023.0) as u64;
        spread(q(0)) | spread(q(1)) << 1 | spread(q(2)) << 2
    };
    let mut order: Vec<usize> = (0..points.len()).collect();
    order.sort_by_key(|&k| code(&points[k]));
    order
}

fn sphere_volume(r: f64) -> f64 {
    4.0 / 3.0 * std::f64::consts::PI * r * r * r
}

/// Largest overlap of (p, r) with the placed fines (−∞ when none is near); stops at the
/// first above `stop`.
#[allow(clippy::too_many_arguments)]
fn fines_overlap(
    grid: &Grid,
    state: &[u32],
    centres: &[[f64; 3]],
    radii: &[f64],
    p: [f64; 3],
    r: f64,
    reach: isize,
    stop: f64,
) -> f64 {
    let c = grid.cell_of(p);
    let mut worst = f64::NEG_INFINITY;
    let span = |i: usize, n: usize| {
        let lo = (i as isize - reach).max(0) as usize;
        let hi = ((i as isize + reach) as usize).min(n - 1);
        lo..=hi
    };
    for iz in span(c[2], grid.n[2]) {
        for iy in span(c[1], grid.n[1]) {
            let row = grid.index([0, iy, iz]);
            for ix in span(c[0], grid.n[0]) {
                let id = state[row + ix];
                if id >= DEAD {
                    continue;
                }
                if let Some(o) = overlap_of(p, r, centres[id as usize], radii[id as usize]) {
                    if o > worst {
                        worst = o;
                        if o > stop {
                            return o;
                        }
                    }
                }
            }
        }
    }
    worst
}

/// As [`fines_overlap`] for placed fine `own` (itself left out), over all neighbours; ≥ 0.
#[allow(clippy::too_many_arguments)]
fn fines_overlap_excluding(
    grid: &Grid,
    state: &[u32],
    centres: &[[f64; 3]],
    radii: &[f64],
    p: [f64; 3],
    r: f64,
    reach: isize,
    own: u32,
) -> f64 {
    let mut worst: f64 = 0.0;
    let c = grid.cell_of(p);
    let span = |i: usize, n: usize| {
        let lo = (i as isize - reach).max(0) as usize;
        let hi = ((i as isize + reach) as usize).min(n - 1);
        lo..=hi
    };
    for iz in span(c[2], grid.n[2]) {
        for iy in span(c[1], grid.n[1]) {
            for ix in span(c[0], grid.n[0]) {
                let id = state[grid.index([ix, iy, iz])];
                if id >= DEAD || id == own {
                    continue;
                }
                let q = centres[id as usize];
                let d =
                    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
                worst = worst.max(r + radii[id as usize] - d);
            }
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::morton_order;
    use ballast_core::rng::Rng;

    #[test]
    fn morton_order_keeps_neighbours_near_in_the_list() {
        let extent = [0.3, 0.3, 0.2];
        let mut rng = Rng::new(7);
        let pts: Vec<[f64; 3]> = (0..20_000)
            .map(|_| {
                [
                    rng.range(0.0, extent[0]),
                    rng.range(0.0, extent[1]),
                    rng.range(0.0, extent[2]),
                ]
            })
            .collect();
        let step = |order: &[usize]| {
            order
                .windows(2)
                .map(|w| {
                    let (a, b) = (pts[w[0]], pts[w[1]]);
                    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
                })
                .sum::<f64>()
                / (order.len() - 1) as f64
        };
        let random: Vec<usize> = (0..pts.len()).collect();
        let sorted = morton_order(&pts, extent);
        // A permutation, the same for the same points.
        let mut seen = sorted.clone();
        seen.sort_unstable();
        assert_eq!(seen, random);
        assert_eq!(sorted, morton_order(&pts, extent));
        // Random points are ~0.15 m apart in list order; along the curve, a few mean spacings
        // (20 000 points in 0.018 m³: spacing ~1 cm).
        let (before, after) = (step(&random), step(&sorted));
        assert!(after < 0.1 * before, "{after} vs {before}");
        // The curve's first steps: x, then y, then z.
        let corner = [
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
        ];
        assert_eq!(morton_order(&corner, [1023.0; 3]), vec![0, 1, 2, 3]);
    }
}
