//! State snapshots: what a saved state is, independent of the solver that made it.
//!
//! `bodies.csv`: `id,kind,material,x_m,y_m,z_m,qw,qx,qy,qz,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s,volume_m3`
//!
//! `contacts.csv`: `i,j,wall,cx_m,cy_m,cz_m,nx,ny,nz,fn_n,ftx_n,fty_n,ftz_n` — `j = -1` and
//! `wall` = wall index for a wall contact, else `wall = -1`; `n` points from `i` to `j` (or to the
//! wall); the force on `j` is `fn·n + ft` (so `fn > 0` is compression and the force on `i` is
//! `−(fn·n + ft)`).

use std::io::Write;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::{DataError, Vec3};

/// What a body is, as far as analysis cares.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BodyKind {
    /// A single ballast sphere (a specimen of spheres instead of clumps).
    Sphere,
    /// A rigid clump (a ballast particle).
    Clump,
    /// A fouling fine (coal or clay grain).
    Fine,
    /// A node of a bonded structure such as a geogrid.
    Grid,
}

impl BodyKind {
    /// The word written in `bodies.csv`.
    pub fn as_str(self) -> &'static str {
        match self {
            BodyKind::Sphere => "sphere",
            BodyKind::Clump => "clump",
            BodyKind::Fine => "fine",
            BodyKind::Grid => "grid",
        }
    }
    /// Ballast particles (spheres standing for ballast, or clumps).
    pub fn is_ballast(self) -> bool {
        matches!(self, BodyKind::Sphere | BodyKind::Clump)
    }
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "sphere" => BodyKind::Sphere,
            "clump" => BodyKind::Clump,
            "fine" => BodyKind::Fine,
            "grid" => BodyKind::Grid,
            _ => return None,
        })
    }
}

/// One body of a state (a row of `bodies.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodyRecord {
    /// 0-based body index.
    pub id: usize,
    /// What the body is.
    pub kind: BodyKind,
    /// Material name.
    pub material: String,
    /// Centre of mass, m.
    pub position_m: Vec3,
    /// Orientation `[w, x, y, z]`, template frame → world.
    pub orientation: [f64; 4],
    /// m/s.
    pub velocity_m_s: Vec3,
    /// rad/s, world frame.
    pub angular_velocity_rad_s: Vec3,
    /// Solid volume, m³.
    pub volume_m3: f64,
}

/// One contact of a state (a row of `contacts.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactRecord {
    /// First body.
    pub i: usize,
    /// Second body, `None` for a wall contact.
    pub j: Option<usize>,
    /// Wall index for a wall contact.
    pub wall: Option<usize>,
    /// Contact point, m.
    pub point_m: Vec3,
    /// Unit normal from `i` to `j` (or to the wall).
    pub normal: Vec3,
    /// Normal force, N (> 0 compressive; < 0 where an adhesive pair pulls).
    pub normal_force_n: f64,
    /// Tangential force on `j`, N.
    pub tangential_force_n: Vec3,
}

impl ContactRecord {
    /// Total force on `j` (or on the wall), N.
    pub fn force_n(&self) -> Vec3 {
        self.normal * self.normal_force_n + self.tangential_force_n
    }
}

/// A sphere in the world, for pictures and recordings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SphereRecord {
    /// Body the sphere belongs to.
    pub body: usize,
    /// Index of the body's material in the scene's material list.
    pub material: usize,
    /// World centre, m.
    pub center_m: Vec3,
    /// m.
    pub radius_m: f64,
    /// Velocity of the sphere centre, m/s.
    pub velocity_m_s: Vec3,
}

/// Shape of a wall.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum WallShape {
    /// Infinite plane.
    Plane,
    /// Finite rectangle with half extents along `u` and `n × u`.
    Rectangle {
        /// In-plane axis.
        u_axis: Vec3,
        /// Half extents along `u` and `n × u`, m.
        half_extents_m: [f64; 2],
    },
}

/// A wall in the world, with the force the bodies put on it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WallRecord {
    /// Wall index.
    pub index: usize,
    /// Shape.
    pub shape: WallShape,
    /// A point of the plane (the centre for a rectangle), m.
    pub point_m: Vec3,
    /// Unit normal pointing to the bodies' side.
    pub normal: Vec3,
    /// Force of the bodies on the wall, N.
    pub force_n: Vec3,
}

/// Header of `bodies.csv`.
pub const BODIES_HEADER: [&str; 17] = [
    "id",
    "kind",
    "material",
    "x_m",
    "y_m",
    "z_m",
    "qw",
    "qx",
    "qy",
    "qz",
    "vx_m_s",
    "vy_m_s",
    "vz_m_s",
    "wx_rad_s",
    "wy_rad_s",
    "wz_rad_s",
    "volume_m3",
];
/// Header of `contacts.csv`.
pub const CONTACTS_HEADER: [&str; 13] = [
    "i", "j", "wall", "cx_m", "cy_m", "cz_m", "nx", "ny", "nz", "fn_n", "ftx_n", "fty_n", "ftz_n",
];

fn io_err(path: &Path, e: impl std::fmt::Display) -> DataError {
    DataError::in_file(path, e.to_string())
}

/// Write `bodies.csv`.
pub fn write_bodies_csv(path: &Path, bodies: &[BodyRecord]) -> Result<(), DataError> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).map_err(|e| io_err(path, e))?);
    let mut s = BODIES_HEADER.join(",");
    s.push('\n');
    for b in bodies {
        let q = b.orientation;
        let (p, v, w_) = (b.position_m, b.velocity_m_s, b.angular_velocity_rad_s);
        s.push_str(&format!(
            "{},{},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}\n",
            b.id,
            b.kind.as_str(),
            b.material,
            p.x,
            p.y,
            p.z,
            q[0],
            q[1],
            q[2],
            q[3],
            v.x,
            v.y,
            v.z,
            w_.x,
            w_.y,
            w_.z,
            b.volume_m3
        ));
    }
    w.write_all(s.as_bytes())
        .and_then(|_| w.flush())
        .map_err(|e| io_err(path, e))
}

/// Write `contacts.csv`.
pub fn write_contacts_csv(path: &Path, contacts: &[ContactRecord]) -> Result<(), DataError> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).map_err(|e| io_err(path, e))?);
    let mut s = CONTACTS_HEADER.join(",");
    s.push('\n');
    for c in contacts {
        let j = c.j.map_or(-1, |j| j as i64);
        let wall = c.wall.map_or(-1, |k| k as i64);
        let (p, n, t) = (c.point_m, c.normal, c.tangential_force_n);
        s.push_str(&format!(
            "{},{},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}\n",
            c.i, j, wall, p.x, p.y, p.z, n.x, n.y, n.z, c.normal_force_n, t.x, t.y, t.z
        ));
    }
    w.write_all(s.as_bytes())
        .and_then(|_| w.flush())
        .map_err(|e| io_err(path, e))
}

/// Strain of one rib segment of a bonded grid (a geogrid), between two junctions: a row of
/// `geogrid_strain.csv`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GridSegmentRecord {
    /// 0-based segment index.
    pub segment: usize,
    /// The rib runs along x (the shear direction); else along y.
    pub along_x: bool,
    /// Current (x, y) of the segment's first junction, m.
    pub start_m: [f64; 2],
    /// Current (x, y) of its second junction, m.
    pub end_m: [f64; 2],
    /// (ℓ − ℓ0)/ℓ0 of the junction-to-junction distance.
    pub axial_strain: f64,
    /// Strain in the shear direction: ∂u_x/∂x along an x-rib, ∂u_x/∂y along a y-rib
    /// (the change of the x-distance of the two junctions over their rest distance).
    pub strain_x: f64,
}

/// Columns of `geogrid_strain.csv`.
pub const GRID_STRAIN_HEADER: [&str; 10] = [
    "segment",
    "rib",
    "x_m",
    "y_m",
    "x_start_m",
    "y_start_m",
    "x_end_m",
    "y_end_m",
    "strain_x_percent",
    "axial_strain_percent",
];

/// Write `geogrid_strain.csv` (`rib` is `x` or `y`; `x_m`, `y_m` the segment's midpoint;
/// `strain_x_percent` the strain in the shear direction and `axial_strain_percent` the
/// junction-to-junction strain, %).
pub fn write_grid_strain_csv(path: &Path, segments: &[GridSegmentRecord]) -> Result<(), DataError> {
    let mut w = std::io::BufWriter::new(std::fs::File::create(path).map_err(|e| io_err(path, e))?);
    let mut s = GRID_STRAIN_HEADER.join(",");
    s.push('\n');
    for g in segments {
        let (a, b) = (g.start_m, g.end_m);
        s.push_str(&format!(
            "{},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e}\n",
            g.segment,
            if g.along_x { "x" } else { "y" },
            0.5 * (a[0] + b[0]),
            0.5 * (a[1] + b[1]),
            a[0],
            a[1],
            b[0],
            b[1],
            g.strain_x * 100.0,
            g.axial_strain * 100.0
        ));
    }
    w.write_all(s.as_bytes())
        .and_then(|_| w.flush())
        .map_err(|e| io_err(path, e))
}

/// A CSV table read with its header checked: fields are looked up by column name, and every
/// error says file, line and column.
pub struct CsvTable {
    path: std::path::PathBuf,
    columns: Vec<usize>,
    rows: Vec<(usize, csv::StringRecord)>,
}

impl CsvTable {
    /// Read `path`, requiring the named columns (in any order; extra columns are allowed).
    pub fn read(path: &Path, required: &[&str]) -> Result<Self, DataError> {
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(path)
            .map_err(|e| io_err(path, e))?;
        let header = rdr
            .headers()
            .map_err(|e| DataError::at(path, 1, e.to_string()))?
            .clone();
        let mut columns = Vec::with_capacity(required.len());
        for name in required {
            match header.iter().position(|h| h == *name) {
                Some(k) => columns.push(k),
                None => {
                    return Err(DataError::at(path, 1, format!("missing column '{name}'")));
                }
            }
        }
        let mut rows = Vec::new();
        for (k, rec) in rdr.records().enumerate() {
            let line = k + 2;
            let rec = rec.map_err(|e| DataError::at(path, line, e.to_string()))?;
            rows.push((line, rec));
        }
        Ok(Self {
            path: path.to_path_buf(),
            columns,
            rows,
        })
    }
    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }
    /// No data rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
    /// Line number of row `r` in the file.
    pub fn line(&self, r: usize) -> usize {
        self.rows[r].0
    }
    /// The text of required column `c` (index into `required`) in row `r`.
    pub fn text(&self, r: usize, c: usize) -> &str {
        self.rows[r].1.get(self.columns[c]).unwrap_or("")
    }
    /// Parse required column `c` of row `r`, naming the column on error.
    pub fn parse<T: std::str::FromStr>(
        &self,
        r: usize,
        c: usize,
        name: &str,
    ) -> Result<T, DataError> {
        let t = self.text(r, c);
        t.parse().map_err(|_| {
            DataError::at(
                &self.path,
                self.line(r),
                format!("column '{name}': cannot read '{t}'"),
            )
        })
    }
    /// An error at row `r`.
    pub fn error(&self, r: usize, msg: impl Into<String>) -> DataError {
        DataError::at(&self.path, self.line(r), msg)
    }
}

fn finite(t: &CsvTable, r: usize, c: usize, name: &str) -> Result<f64, DataError> {
    let v: f64 = t.parse(r, c, name)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(t.error(r, format!("column '{name}': value {v} is not finite")))
    }
}

/// Read `bodies.csv`.
pub fn read_bodies_csv(path: &Path) -> Result<Vec<BodyRecord>, DataError> {
    let t = CsvTable::read(path, &BODIES_HEADER)?;
    let mut out = Vec::with_capacity(t.len());
    for r in 0..t.len() {
        let f = |c: usize| finite(&t, r, c, BODIES_HEADER[c]);
        let kind_text = t.text(r, 1);
        let kind = BodyKind::parse(kind_text).ok_or_else(|| {
            t.error(
                r,
                format!("column 'kind': unknown kind '{kind_text}' (sphere, clump, fine, grid)"),
            )
        })?;
        out.push(BodyRecord {
            id: t.parse(r, 0, "id")?,
            kind,
            material: t.text(r, 2).to_string(),
            position_m: Vec3::new(f(3)?, f(4)?, f(5)?),
            orientation: [f(6)?, f(7)?, f(8)?, f(9)?],
            velocity_m_s: Vec3::new(f(10)?, f(11)?, f(12)?),
            angular_velocity_rad_s: Vec3::new(f(13)?, f(14)?, f(15)?),
            volume_m3: f(16)?,
        });
    }
    Ok(out)
}

/// Read `contacts.csv`; when `bodies` is given, every body index must name one of them.
pub fn read_contacts_csv(
    path: &Path,
    bodies: Option<&[BodyRecord]>,
) -> Result<Vec<ContactRecord>, DataError> {
    let t = CsvTable::read(path, &CONTACTS_HEADER)?;
    let known = |id: usize| {
        bodies.is_none_or(|b| b.get(id).is_some_and(|x| x.id == id) || b.iter().any(|x| x.id == id))
    };
    let mut out = Vec::with_capacity(t.len());
    for r in 0..t.len() {
        let f = |c: usize| finite(&t, r, c, CONTACTS_HEADER[c]);
        let i: usize = t.parse(r, 0, "i")?;
        let j: i64 = t.parse(r, 1, "j")?;
        let wall: i64 = t.parse(r, 2, "wall")?;
        let (j, wall) = match (j, wall) {
            (j, -1) if j >= 0 => (Some(j as usize), None),
            (-1, w) if w >= 0 => (None, Some(w as usize)),
            _ => {
                return Err(t.error(
                    r,
                    format!("contact must have either j ≥ 0 and wall = -1, or j = -1 and wall ≥ 0 (got j = {j}, wall = {wall})"),
                ))
            }
        };
        for id in std::iter::once(i).chain(j) {
            if !known(id) {
                return Err(t.error(r, format!("contact names unknown body {id}")));
            }
        }
        let normal = Vec3::new(f(6)?, f(7)?, f(8)?);
        if (normal.norm() - 1.0).abs() > 1e-3 {
            return Err(t.error(
                r,
                format!(
                    "normal (nx, ny, nz) is not a unit vector (|n| = {})",
                    normal.norm()
                ),
            ));
        }
        out.push(ContactRecord {
            i,
            j,
            wall,
            point_m: Vec3::new(f(3)?, f(4)?, f(5)?),
            normal,
            normal_force_n: f(9)?,
            tangential_force_n: Vec3::new(f(10)?, f(11)?, f(12)?),
        });
    }
    Ok(out)
}

impl Default for BodyRecord {
    fn default() -> Self {
        Self {
            id: 0,
            kind: BodyKind::Sphere,
            material: String::new(),
            position_m: Vec3::zeros(),
            orientation: [1.0, 0.0, 0.0, 0.0],
            velocity_m_s: Vec3::zeros(),
            angular_velocity_rad_s: Vec3::zeros(),
            volume_m3: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir() -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("ballast-core-snap-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn round_trip_and_errors() {
        let d = dir();
        let bodies = vec![
            BodyRecord {
                id: 0,
                kind: BodyKind::Clump,
                material: "ballast".into(),
                position_m: Vec3::new(0.1, 0.2, 0.3),
                orientation: [1.0, 0.0, 0.0, 0.0],
                velocity_m_s: Vec3::new(1e-3, 0.0, -2.5e-4),
                angular_velocity_rad_s: Vec3::zeros(),
                volume_m3: 1.5e-5,
            },
            BodyRecord {
                id: 1,
                kind: BodyKind::Fine,
                ..Default::default()
            },
        ];
        let contacts = vec![ContactRecord {
            i: 0,
            j: Some(1),
            wall: None,
            point_m: Vec3::new(0.1, 0.2, 0.31),
            normal: Vec3::z(),
            normal_force_n: 12.5,
            tangential_force_n: Vec3::new(0.3, 0.0, 0.0),
        }];
        let (bp, cp) = (d.join("bodies.csv"), d.join("contacts.csv"));
        write_bodies_csv(&bp, &bodies).unwrap();
        write_contacts_csv(&cp, &contacts).unwrap();
        let b2 = read_bodies_csv(&bp).unwrap();
        assert_eq!(b2, bodies);
        assert_eq!(read_contacts_csv(&cp, Some(&b2)).unwrap(), contacts);
        // unknown body
        let e = read_contacts_csv(&cp, Some(&b2[..1]))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("contacts.csv:2") && e.contains("unknown body 1"),
            "{e}"
        );
        // non-numeric value and missing column
        std::fs::write(
            &bp,
            BODIES_HEADER.join(",") + "\n0,clump,b,x,0,0,1,0,0,0,0,0,0,0,0,0,1\n",
        )
        .unwrap();
        let e = read_bodies_csv(&bp).unwrap_err().to_string();
        assert!(e.contains("bodies.csv:2") && e.contains("x_m"), "{e}");
        std::fs::write(&bp, "id,kind\n0,clump\n").unwrap();
        let e = read_bodies_csv(&bp).unwrap_err().to_string();
        assert!(
            e.contains(":1") && e.contains("missing column 'material'"),
            "{e}"
        );
    }
}
