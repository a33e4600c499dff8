//! A biaxial geogrid of parallel-bonded spheres (seed 003), laid in the shear plane of the box.
//!
//! **Geometry.** Seed 003 models the grid as balls of 2 mm radius along the ribs and 4 mm at
//! the junctions, joined by parallel bonds, with 40 × 40 mm apertures. The aperture is read as
//! the clear opening between ribs: a rib of 2 mm-radius spheres is 4 mm wide, so the ribs are
//! at a centre-to-centre pitch p = 40 + 4 = 44 mm. Between two junctions (surfaces 44 − 8 =
//! 36 mm apart) that leaves room for exactly 9 rib spheres in contact with each other and with
//! the junctions. Junction lines are centred in the box, as many as fit with the junctions
//! inside it (7 × 7 in the 300 × 300 mm box: 6 × 6 whole apertures); beyond the outermost
//! junctions each rib goes on to the wall as a tail of touching rib spheres. Every sphere
//! centre is at z = z0 (the shear plane, H/2).
//!
//! **Bonds.** Each sphere is bonded to its neighbours along its rib (rib–rib and
//! rib–junction); the bond radius is λ·min(r_i, r_j) = 1 mm for every bond of the grid
//! (λ = 0.5, seed 003 Table 1).
//!
//! **Clamps.** Seed 003 places the grid between the two halves and secures it firmly to the
//! apparatus, while the upper half stays still and the lower half moves; a grid held by the
//! stationary frame is held with the upper half. The tails (the rib spheres beyond the
//! outermost junctions, at all four walls) are therefore the clamped spheres: fixed bodies at
//! rest, the default [`ClampedTo::UpperHalf`]. With [`ClampedTo::LowerHalf`] the scene gives
//! them the lower box's velocity.
//!
//! **Material** ([`GeogridMaterial::seed_003`], seed 003 Table 1): density 972 kg/m³, ball
//! kn = ks = 5.91e6 N/m, μ = 0.47, damping 0.7; parallel bond λ = 0.5, k̄n printed as
//! "452 × 10⁷ kPa/m", i.e. 4.52e12 Pa/m (k̄s, not printed, taken equal), bond strength printed
//! as "6.27 × 10⁷" with a unit of force that a strength cannot have; read here in the kPa of
//! the stiffness row beside it, 6.27e10 Pa, for both σ̄c and τ̄c. With these a rib stretches
//! E·A/L: E = k̄n·ℓ_bond = 18 GPa for a 4 mm bond, and a rib bond breaks in pure tension at
//! σ̄c/(k̄n·ℓ_bond) ≈ 350 % bond strain, i.e. not in a direct shear test. Read as Pa
//! (6.27e7) it breaks at 0.35 %: in the quick-box runs a quarter of the bonds then broke and
//! the ribs reached 13–17 % strain, where seed 003 reports an intact grid at about 1.2 %; with
//! the kPa reading no bond breaks and the ribs stay below 1 % (docs/geogrid.md). Both are
//! readings, not measurements: change them in the scene.
//!
//! **Strain** ([`Geogrid::strain`]): per rib segment (junction to junction), the axial strain
//! (ℓ − ℓ0)/ℓ0 and the strain in the shear direction, ∂u_x/∂x along an x-rib and ∂u_x/∂y along
//! a y-rib (change of the x-distance of the two junctions over their rest distance); the
//! maximum is that of the x-ribs (seed 003 reports about 1.2 % at the end of shearing).

use std::fmt;
use std::path::Path;

use ballast_contact::bond::BondParameters;
use ballast_core::snapshot::write_grid_strain_csv;
use ballast_core::{BodyKind, DataError, GridSegmentRecord, Material, Vec3};
use ballast_solver::{BodyDef, SolverError, World};

/// A bad geogrid input; the message names the field.
#[derive(Debug, Clone, PartialEq)]
pub struct GeogridError(pub String);

impl fmt::Display for GeogridError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for GeogridError {}

/// Which half of the box holds the clamped spheres.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ClampedTo {
    /// The stationary upper half (seed 003: the grid is secured to the apparatus).
    UpperHalf,
    /// The moving lower half: the scene gives the clamped spheres its velocity.
    LowerHalf,
}

/// Size and place of a geogrid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeogridSpec {
    /// Box length L (x, the shear direction), m.
    pub length_m: f64,
    /// Box width B (y), m.
    pub width_m: f64,
    /// Height of the grid plane (sphere centres), m.
    pub z_m: f64,
    /// Clear opening between ribs, m (40 mm, seed 003).
    pub aperture_m: f64,
    /// Radius of the rib spheres, m (2 mm).
    pub rib_radius_m: f64,
    /// Radius of the junction spheres, m (4 mm).
    pub junction_radius_m: f64,
    /// Which half holds the clamps.
    pub clamped_to: ClampedTo,
}

impl GeogridSpec {
    /// Seed 003's grid in an L × B box at height `z_m`, clamped with the upper half.
    pub fn seed_003(length_m: f64, width_m: f64, z_m: f64) -> Self {
        Self {
            length_m,
            width_m,
            z_m,
            aperture_m: 0.040,
            rib_radius_m: 0.002,
            junction_radius_m: 0.004,
            clamped_to: ClampedTo::UpperHalf,
        }
    }

    /// Centre-to-centre pitch of the ribs: aperture + rib width (2·rib radius), m.
    pub fn pitch_m(&self) -> f64 {
        self.aperture_m + 2.0 * self.rib_radius_m
    }

    fn validate(&self) -> Result<(), GeogridError> {
        for (name, v) in [
            ("length_m", self.length_m),
            ("width_m", self.width_m),
            ("aperture_m", self.aperture_m),
            ("rib_radius_m", self.rib_radius_m),
            ("junction_radius_m", self.junction_radius_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(GeogridError(format!(
                    "geogrid {name} must be a finite number > 0 (got {v})"
                )));
            }
        }
        if !self.z_m.is_finite() {
            return Err(GeogridError(format!(
                "geogrid z_m must be finite (got {})",
                self.z_m
            )));
        }
        if self.junction_radius_m < self.rib_radius_m {
            return Err(GeogridError(format!(
                "geogrid junction_radius_m ({}) must be ≥ rib_radius_m ({})",
                self.junction_radius_m, self.rib_radius_m
            )));
        }
        if self.pitch_m() < 2.0 * self.junction_radius_m + 2.0 * self.rib_radius_m {
            return Err(GeogridError(format!(
                "geogrid aperture_m = {} leaves no room for a rib sphere between junctions",
                self.aperture_m
            )));
        }
        Ok(())
    }
}

/// The grid's material and bond (see the module notes for the reading of seed 003 Table 1).
#[derive(Debug, Clone, PartialEq)]
pub struct GeogridMaterial {
    /// Contact material of the grid spheres (named "geogrid").
    pub material: Material,
    /// The parallel bond between neighbouring spheres.
    pub bond: BondParameters,
}

impl GeogridMaterial {
    /// Seed 003 Table 1.
    pub fn seed_003() -> Self {
        Self {
            material: Material {
                name: "geogrid".into(),
                density_kg_m3: 972.0,
                kn_n_m: 5.91e6,
                ks_n_m: 5.91e6,
                friction: 0.47,
                damping_ratio: 0.0,
                rolling_friction: 0.0,
                adhesion_j_m2: 0.0,
            },
            bond: BondParameters {
                radius_multiplier: 0.5,
                normal_stiffness_pa_m: 4.52e12,
                shear_stiffness_pa_m: 4.52e12,
                normal_strength_pa: 6.27e10,
                shear_strength_pa: 6.27e10,
            },
        }
    }
}

/// A side of the box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edge {
    /// x = 0.
    XMin,
    /// x = L.
    XMax,
    /// y = 0.
    YMin,
    /// y = B.
    YMax,
}

/// What a sphere of the grid is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GridRole {
    /// Junction (i, j): i along x, j along y.
    Junction(usize, usize),
    /// A rib sphere between two junctions.
    Rib,
    /// A rib sphere beyond the outermost junctions, clamped at this wall.
    Tail(Edge),
}

/// One sphere of the grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridSphere {
    /// Rest position, m.
    pub position_m: [f64; 3],
    /// m.
    pub radius_m: f64,
    /// What it is.
    pub role: GridRole,
}

/// A rib segment between two neighbouring junctions (indices into [`Geogrid::spheres`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GridSegment {
    /// First junction (smaller x or y).
    pub start: usize,
    /// Second junction.
    pub end: usize,
    /// Along x (the shear direction), else along y.
    pub along_x: bool,
}

/// A generated geogrid.
#[derive(Debug, Clone, PartialEq)]
pub struct Geogrid {
    /// The spec it was made from.
    pub spec: GeogridSpec,
    /// Spheres at rest; each becomes one body.
    pub spheres: Vec<GridSphere>,
    /// Bonded pairs (indices into `spheres`), neighbours along each rib.
    pub bonds: Vec<(usize, usize)>,
    /// Clamped spheres (the tails), indices into `spheres`.
    pub clamped: Vec<usize>,
    /// Rib segments between junctions.
    pub segments: Vec<GridSegment>,
    /// Junction lines along x (count of junctions per x-rib) and along y.
    pub junction_lines: [usize; 2],
    /// Rib spheres between two junctions.
    pub spheres_per_segment: usize,
}

/// Strains of the rib segments.
#[derive(Debug, Clone, PartialEq)]
pub struct GeogridStrain {
    /// One record per segment, in [`Geogrid::segments`] order.
    pub segments: Vec<GridSegmentRecord>,
    /// Largest strain in the shear direction on an x-rib, % (tension positive).
    pub max_strain_percent: f64,
    /// Largest |strain in the shear direction| on any segment, %.
    pub max_abs_strain_percent: f64,
}

impl GeogridStrain {
    /// Write `geogrid_strain.csv` (columns in [`ballast_core::snapshot::GRID_STRAIN_HEADER`]).
    pub fn write_csv(&self, path: &Path) -> Result<(), DataError> {
        write_grid_strain_csv(path, &self.segments)
    }
}

/// Junction-line coordinates along one side of `extent`: as many as fit with the junctions
/// inside, centred.
fn lines(extent: f64, pitch: f64, r_j: f64) -> Vec<f64> {
    let n = ((extent - 2.0 * r_j) / pitch + 1e-9).floor() as usize + 1;
    let x0 = 0.5 * (extent - (n - 1) as f64 * pitch);
    (0..n).map(|k| x0 + k as f64 * pitch).collect()
}

impl Geogrid {
    /// Build the grid of `spec`.
    pub fn generate(spec: &GeogridSpec) -> Result<Self, GeogridError> {
        spec.validate()?;
        let (p, rr, rj) = (spec.pitch_m(), spec.rib_radius_m, spec.junction_radius_m);
        let xs = lines(spec.length_m, p, rj);
        let ys = lines(spec.width_m, p, rj);
        if xs.len() < 2 || ys.len() < 2 {
            return Err(GeogridError(format!(
                "geogrid: the box ({} × {} m) is too small for one aperture of pitch {p} m                  (length_m and width_m must be ≥ pitch + 2·junction_radius_m)",
                spec.length_m, spec.width_m
            )));
        }
        let n_rib = ((p - 2.0 * rj) / (2.0 * rr) + 1e-9).floor() as usize;
        let gap = ((p - 2.0 * rj - n_rib as f64 * 2.0 * rr) / (n_rib + 1) as f64).max(0.0);
        let z = spec.z_m;
        let mut spheres = Vec::new();
        let mut junction = vec![vec![0usize; ys.len()]; xs.len()];
        for (i, &x) in xs.iter().enumerate() {
            for (j, &y) in ys.iter().enumerate() {
                junction[i][j] = spheres.len();
                spheres.push(GridSphere {
                    position_m: [x, y, z],
                    radius_m: rj,
                    role: GridRole::Junction(i, j),
                });
            }
        }
        let mut bonds = Vec::new();
        let mut clamped = Vec::new();
        let mut segments = Vec::new();
        // One rib: `along` coordinates of its junctions, `across` its fixed coordinate.
        let mut rib = |spheres: &mut Vec<GridSphere>,
                       along_x: bool,
                       js: &[usize],
                       coords: &[f64],
                       across: f64,
                       extent: f64| {
            let at = |a: f64| {
                if along_x {
                    [a, across, z]
                } else {
                    [across, a, z]
                }
            };
            let (lo_edge, hi_edge) = if along_x {
                (Edge::XMin, Edge::XMax)
            } else {
                (Edge::YMin, Edge::YMax)
            };
            // Tail at the low wall, outward from the first junction, then reversed.
            let mut chain = Vec::new();
            let mut a = coords[0] - rj - rr;
            let mut tail = Vec::new();
            while a - rr >= -1e-12 {
                tail.push(spheres.len());
                spheres.push(GridSphere {
                    position_m: at(a),
                    radius_m: rr,
                    role: GridRole::Tail(lo_edge),
                });
                a -= 2.0 * rr;
            }
            tail.reverse();
            chain.extend(&tail);
            for k in 0..js.len() {
                chain.push(js[k]);
                if k + 1 == js.len() {
                    break;
                }
                segments.push(GridSegment {
                    start: js[k],
                    end: js[k + 1],
                    along_x,
                });
                for m in 0..n_rib {
                    let a = coords[k] + rj + gap + rr + m as f64 * (2.0 * rr + gap);
                    chain.push(spheres.len());
                    spheres.push(GridSphere {
                        position_m: at(a),
                        radius_m: rr,
                        role: GridRole::Rib,
                    });
                }
            }
            let mut a = coords[coords.len() - 1] + rj + rr;
            while a + rr <= extent + 1e-12 {
                chain.push(spheres.len());
                spheres.push(GridSphere {
                    position_m: at(a),
                    radius_m: rr,
                    role: GridRole::Tail(hi_edge),
                });
                a += 2.0 * rr;
            }
            for w in chain.windows(2) {
                bonds.push((w[0], w[1]));
            }
            chain
        };
        for (j, &y) in ys.iter().enumerate() {
            let js: Vec<usize> = (0..xs.len()).map(|i| junction[i][j]).collect();
            rib(&mut spheres, true, &js, &xs, y, spec.length_m);
        }
        for (i, &x) in xs.iter().enumerate() {
            let js = junction[i].clone();
            rib(&mut spheres, false, &js, &ys, x, spec.width_m);
        }
        for (k, s) in spheres.iter().enumerate() {
            if matches!(s.role, GridRole::Tail(_)) {
                clamped.push(k);
            }
        }
        // A wall with no room for a tail clamps the outermost junction line instead.
        let n = [xs.len(), ys.len()];
        for edge in [Edge::XMin, Edge::XMax, Edge::YMin, Edge::YMax] {
            if spheres.iter().any(|s| s.role == GridRole::Tail(edge)) {
                continue;
            }
            for (k, s) in spheres.iter().enumerate() {
                if let GridRole::Junction(i, j) = s.role {
                    let on = match edge {
                        Edge::XMin => i == 0,
                        Edge::XMax => i == n[0] - 1,
                        Edge::YMin => j == 0,
                        Edge::YMax => j == n[1] - 1,
                    };
                    if on && !clamped.contains(&k) {
                        clamped.push(k);
                    }
                }
            }
        }
        clamped.sort_unstable();
        Ok(Self {
            spec: *spec,
            spheres,
            bonds,
            clamped,
            segments,
            junction_lines: n,
            spheres_per_segment: n_rib,
        })
    }

    /// Whole apertures (openings surrounded by four ribs).
    pub fn apertures(&self) -> usize {
        (self.junction_lines[0] - 1) * (self.junction_lines[1] - 1)
    }

    /// Rest positions, m.
    pub fn rest_positions_m(&self) -> Vec<[f64; 3]> {
        self.spheres.iter().map(|s| s.position_m).collect()
    }

    /// One body per sphere (kind [`BodyKind::Grid`], material `material`); the clamped ones
    /// are fixed, at rest (the scene sets their velocity when clamped to the lower half).
    pub fn body_defs(&self, material: usize) -> Vec<BodyDef> {
        let mut defs: Vec<BodyDef> = self
            .spheres
            .iter()
            .map(|s| {
                let mut d = BodyDef::sphere(s.radius_m, material, Vec3::from(s.position_m));
                d.kind = BodyKind::Grid;
                d
            })
            .collect();
        for &k in &self.clamped {
            defs[k].fixed = true;
        }
        defs
    }

    /// Bond the grid in `world`, whose bodies `first_body..first_body + spheres.len()` are
    /// [`Geogrid::body_defs`] in order; returns the index of the first bond.
    pub fn bond_in_world(
        &self,
        world: &mut World,
        first_body: usize,
        bond: BondParameters,
    ) -> Result<usize, SolverError> {
        let n = self.spheres.len();
        if first_body + n > world.bodies.len() {
            return Err(SolverError::Setup(format!(
                "geogrid: bodies {first_body}..{} do not exist ({} bodies)",
                first_body + n,
                world.bodies.len()
            )));
        }
        let sphere = |k: usize| world.bodies.spheres[first_body + k].0 as usize;
        let pairs: Vec<(usize, usize)> = self
            .bonds
            .iter()
            .map(|&(a, b)| (sphere(a), sphere(b)))
            .collect();
        world.bond_pairs(&pairs, bond)
    }

    /// Current positions of the grid's bodies `first_body..` in `world`, m.
    pub fn positions_in_world(&self, world: &World, first_body: usize) -> Vec<[f64; 3]> {
        (0..self.spheres.len())
            .map(|k| world.bodies.pos[first_body + k].into())
            .collect()
    }

    /// Strain of every rib segment at `positions_m` (one per sphere) against the rest
    /// positions (see the module notes).
    pub fn strain(&self, positions_m: &[[f64; 3]]) -> Result<GeogridStrain, GeogridError> {
        if positions_m.len() != self.spheres.len() {
            return Err(GeogridError(format!(
                "geogrid strain: positions_m has {} entries for {} spheres",
                positions_m.len(),
                self.spheres.len()
            )));
        }
        if positions_m.iter().flatten().any(|v| !v.is_finite()) {
            return Err(GeogridError(
                "geogrid strain: positions_m is not finite".into(),
            ));
        }
        let mut out = Vec::with_capacity(self.segments.len());
        let (mut max_x, mut max_abs) = (f64::NEG_INFINITY, 0.0f64);
        for (k, s) in self.segments.iter().enumerate() {
            let (a0, b0) = (
                Vec3::from(self.spheres[s.start].position_m),
                Vec3::from(self.spheres[s.end].position_m),
            );
            let (a, b) = (
                Vec3::from(positions_m[s.start]),
                Vec3::from(positions_m[s.end]),
            );
            let (l0, l) = ((b0 - a0).norm(), (b - a).norm());
            let rest_along = if s.along_x { b0.x - a0.x } else { b0.y - a0.y };
            let strain_x = ((b.x - a.x) - (b0.x - a0.x)) / rest_along;
            if s.along_x {
                max_x = max_x.max(strain_x);
            }
            max_abs = max_abs.max(strain_x.abs());
            out.push(GridSegmentRecord {
                segment: k,
                along_x: s.along_x,
                start_m: [a.x, a.y],
                end_m: [b.x, b.y],
                axial_strain: (l - l0) / l0,
                strain_x,
            });
        }
        Ok(GeogridStrain {
            segments: out,
            max_strain_percent: max_x * 100.0,
            max_abs_strain_percent: max_abs * 100.0,
        })
    }
}
