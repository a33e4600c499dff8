//! Clump templates: the JSON file shared by `clumpgen` (which writes it) and the kernel (which
//! reads it).
//!
//! ```json
//! {"name": "rock", "spheres": [{"center_m": [0,0,0], "radius_m": 0.01}],
//!  "volume_m3": 4.2e-6, "centroid_m": [0,0,0], "inertia_per_density_m5": [[..],[..],[..]]}
//! ```
//! `volume_m3`, `centroid_m` and `inertia_per_density_m5` (about the centroid, template frame,
//! to be multiplied by the density) are optional: when absent they are computed from the union
//! of the spheres, overlaps counted once ([`ClumpTemplate::union_mass_properties`]).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::{DataError, Mat3, Vec3};

/// One sphere of a template, in the template frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TemplateSphere {
    /// Centre in the template frame, m.
    pub center_m: [f64; 3],
    /// Radius, m.
    pub radius_m: f64,
}

/// How well the spheres stand for the shape they were made from (written by `clumpgen`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fidelity {
    /// Volume of the union of the spheres inside the mesh / mesh volume.
    pub volume_coverage: f64,
    /// Largest distance a sphere reaches beyond the mesh surface, m.
    pub max_protrusion_m: f64,
    /// Largest relative error of the union's principal moments against the mesh's.
    pub inertia_error: f64,
}

/// Where a template came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TemplateSource {
    /// Mesh file the template was built from.
    pub file: String,
    /// Units of that file ("mm" or "m").
    pub units: String,
    /// Voxel edge used for the fill, m.
    pub voxel_size_m: f64,
}

/// Shape descriptors of the particle (principal dimensions L ≥ I ≥ S).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeDescriptors {
    /// Longest principal dimension L, m.
    pub long_m: f64,
    /// Intermediate principal dimension I, m.
    pub intermediate_m: f64,
    /// Shortest principal dimension S, m.
    pub short_m: f64,
    /// I/L.
    pub elongation: f64,
    /// S/I.
    pub flatness: f64,
    /// Wadell sphericity π^(1/3)(6V)^(2/3)/A.
    pub sphericity: f64,
    /// V / V_hull.
    pub convexity: f64,
}

/// A rigid clump template.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClumpTemplate {
    /// Template name.
    pub name: String,
    /// The spheres, template frame.
    pub spheres: Vec<TemplateSphere>,
    /// Volume of the solid the clump stands for, m³.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub volume_m3: Option<f64>,
    /// Centroid of that solid in the template frame, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub centroid_m: Option<[f64; 3]>,
    /// Inertia tensor per unit density about the centroid, template frame, m⁵.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia_per_density_m5: Option<[[f64; 3]; 3]>,
    /// A sentence saying how the template frame relates to the source shape.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frame: Option<String>,
    /// Fill fidelity, when built from a mesh.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fidelity: Option<Fidelity>,
    /// Provenance, when built from a mesh.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<TemplateSource>,
    /// Shape descriptors, when built from a mesh.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shape: Option<ShapeDescriptors>,
}

/// Volume, centroid and inertia per unit density (about the centroid).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// m³.
    pub volume_m3: f64,
    /// m, template frame.
    pub centroid_m: Vec3,
    /// m⁵, about the centroid, template frame.
    pub inertia_per_density_m5: Mat3,
}

impl ClumpTemplate {
    /// A template of bare spheres (`(centre_m, radius_m)`), mass properties from their union.
    pub fn from_spheres(name: &str, spheres: &[([f64; 3], f64)]) -> Self {
        Self {
            name: name.into(),
            spheres: spheres
                .iter()
                .map(|&(c, r)| TemplateSphere {
                    center_m: c,
                    radius_m: r,
                })
                .collect(),
            volume_m3: None,
            centroid_m: None,
            inertia_per_density_m5: None,
            frame: None,
            fidelity: None,
            source: None,
            shape: None,
        }
    }

    /// The template with its mass properties set to those of the union of its spheres
    /// (computed once on an `n × n` grid, see [`ClumpTemplate::union_mass_properties`]).
    pub fn with_union_mass_properties(mut self, n: usize) -> Self {
        let mp = self.union_mass_properties(n);
        let i = mp.inertia_per_density_m5;
        self.volume_m3 = Some(mp.volume_m3);
        self.centroid_m = Some(mp.centroid_m.into());
        self.inertia_per_density_m5 = Some([0, 1, 2].map(|r| [0, 1, 2].map(|c| i[(r, c)])));
        self
    }

    /// Read and validate a template file; errors name the file.
    pub fn from_json_file(path: &Path) -> Result<Self, DataError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| DataError::in_file(path, format!("cannot read template: {e}")))?;
        let t: Self = serde_json::from_str(&text)
            .map_err(|e| DataError::at(path, e.line(), format!("invalid template JSON: {e}")))?;
        t.validate().map_err(|e| e.with_file(path))?;
        Ok(t)
    }

    /// Write as pretty JSON.
    pub fn to_json_file(&self, path: &Path) -> Result<(), DataError> {
        let text = serde_json::to_string_pretty(self).expect("template serialises");
        std::fs::write(path, text + "\n")
            .map_err(|e| DataError::in_file(path, format!("cannot write template: {e}")))
    }

    /// Check the spheres and the optional mass properties.
    pub fn validate(&self) -> Result<(), DataError> {
        if self.spheres.is_empty() {
            return Err(DataError::new(format!(
                "template '{}': spheres is empty",
                self.name
            )));
        }
        for (k, s) in self.spheres.iter().enumerate() {
            if !(s.radius_m.is_finite() && s.radius_m > 0.0) {
                return Err(DataError::new(format!(
                    "template '{}': spheres[{k}].radius_m must be > 0 (got {})",
                    self.name, s.radius_m
                )));
            }
            if s.center_m.iter().any(|c| !c.is_finite()) {
                return Err(DataError::new(format!(
                    "template '{}': spheres[{k}].center_m is not finite",
                    self.name
                )));
            }
        }
        if let Some(v) = self.volume_m3 {
            if !(v.is_finite() && v > 0.0) {
                return Err(DataError::new(format!(
                    "template '{}': volume_m3 must be > 0 (got {v})",
                    self.name
                )));
            }
        }
        if let Some(i) = self.inertia_per_density_m5 {
            let m = Mat3::from_fn(|r, c| i[r][c]);
            if (m - m.transpose()).norm() > 1e-9 * m.norm() {
                return Err(DataError::new(format!(
                    "template '{}': inertia_per_density_m5 is not symmetric",
                    self.name
                )));
            }
            let ev = m.symmetric_eigenvalues();
            if ev.iter().any(|&e| e.is_nan() || e <= 0.0) {
                return Err(DataError::new(format!(
                    "template '{}': inertia_per_density_m5 is not positive definite",
                    self.name
                )));
            }
        }
        Ok(())
    }

    /// The mass properties the kernel uses: those given in the file, the rest from the union of
    /// the spheres.
    pub fn mass_properties(&self) -> MassProperties {
        let union = || self.union_mass_properties(160);
        let (volume, centroid, inertia) =
            match (self.volume_m3, self.centroid_m, self.inertia_per_density_m5) {
                (Some(v), Some(c), Some(i)) => (v, Vec3::from(c), Mat3::from_fn(|r, k| i[r][k])),
                _ => {
                    let u = union();
                    (
                        self.volume_m3.unwrap_or(u.volume_m3),
                        self.centroid_m.map(Vec3::from).unwrap_or(u.centroid_m),
                        self.inertia_per_density_m5
                            .map(|i| Mat3::from_fn(|r, k| i[r][k]))
                            .unwrap_or(u.inertia_per_density_m5),
                    )
                }
            };
        MassProperties {
            volume_m3: volume,
            centroid_m: centroid,
            inertia_per_density_m5: inertia,
        }
    }

    /// Mass properties of the union of the spheres, overlaps counted once.
    ///
    /// Columns along z on an `n × n` grid in x–y (cell midpoints); in each column the chords of
    /// all spheres are merged into disjoint intervals and ∫dz, ∫z dz, ∫z² dz are exact, so the
    /// error is the O(h²) of the midpoint rule in x and y only.
    pub fn union_mass_properties(&self, n: usize) -> MassProperties {
        union_mass_properties(&self.spheres, n)
    }
}

/// See [`ClumpTemplate::union_mass_properties`].
pub fn union_mass_properties(spheres: &[TemplateSphere], n: usize) -> MassProperties {
    let n = n.max(8);
    let (mut lo, mut hi) = (Vec3::repeat(f64::INFINITY), Vec3::repeat(f64::NEG_INFINITY));
    for s in spheres {
        let c = Vec3::from(s.center_m);
        lo = lo.inf(&(c - Vec3::repeat(s.radius_m)));
        hi = hi.sup(&(c + Vec3::repeat(s.radius_m)));
    }
    let (hx, hy) = ((hi.x - lo.x) / n as f64, (hi.y - lo.y) / n as f64);
    let da = hx * hy;
    // moments: V, Sx, Sy, Sz, Sxx, Syy, Szz, Sxy, Sxz, Syz
    let mut m = [0.0f64; 10];
    let mut chords: Vec<(f64, f64)> = Vec::with_capacity(spheres.len());
    for ix in 0..n {
        let x = lo.x + (ix as f64 + 0.5) * hx;
        for iy in 0..n {
            let y = lo.y + (iy as f64 + 0.5) * hy;
            chords.clear();
            for s in spheres {
                let (dx, dy) = (x - s.center_m[0], y - s.center_m[1]);
                let h2 = s.radius_m * s.radius_m - dx * dx - dy * dy;
                if h2 > 0.0 {
                    let h = h2.sqrt();
                    chords.push((s.center_m[2] - h, s.center_m[2] + h));
                }
            }
            if chords.is_empty() {
                continue;
            }
            chords.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut cur = chords[0];
            let mut emit = |a: f64, b: f64| {
                let l = b - a;
                let z1 = (b * b - a * a) / 2.0;
                let z2 = (b * b * b - a * a * a) / 3.0;
                m[0] += l * da;
                m[1] += x * l * da;
                m[2] += y * l * da;
                m[3] += z1 * da;
                m[4] += x * x * l * da;
                m[5] += y * y * l * da;
                m[6] += z2 * da;
                m[7] += x * y * l * da;
                m[8] += x * z1 * da;
                m[9] += y * z1 * da;
            };
            for &(a, b) in &chords[1..] {
                if a <= cur.1 {
                    cur.1 = cur.1.max(b);
                } else {
                    emit(cur.0, cur.1);
                    cur = (a, b);
                }
            }
            emit(cur.0, cur.1);
        }
    }
    let v = m[0];
    let c = Vec3::new(m[1] / v, m[2] / v, m[3] / v);
    // second moments about the centroid
    let sxx = m[4] - v * c.x * c.x;
    let syy = m[5] - v * c.y * c.y;
    let szz = m[6] - v * c.z * c.z;
    let sxy = m[7] - v * c.x * c.y;
    let sxz = m[8] - v * c.x * c.z;
    let syz = m[9] - v * c.y * c.z;
    let inertia = Mat3::new(
        syy + szz,
        -sxy,
        -sxz,
        -sxy,
        sxx + szz,
        -syz,
        -sxz,
        -syz,
        sxx + syy,
    );
    MassProperties {
        volume_m3: v,
        centroid_m: c,
        inertia_per_density_m5: inertia,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn tpl(spheres: Vec<TemplateSphere>) -> ClumpTemplate {
        ClumpTemplate {
            spheres,
            ..ClumpTemplate::from_spheres("t", &[])
        }
    }

    #[test]
    fn single_sphere_matches_closed_form() {
        let r = 0.01;
        let t = tpl(vec![TemplateSphere {
            center_m: [0.1, -0.2, 0.3],
            radius_m: r,
        }]);
        let mp = t.union_mass_properties(200);
        let v = 4.0 / 3.0 * PI * r.powi(3);
        // midpoint rule on a disc boundary: relative error ~ (h/r)^1.5; 200 cells → < 1e-3
        assert!(
            (mp.volume_m3 / v - 1.0).abs() < 1e-3,
            "{}",
            mp.volume_m3 / v
        );
        assert!((mp.centroid_m - Vec3::new(0.1, -0.2, 0.3)).norm() < 1e-9);
        let i = 0.4 * v * r * r;
        for k in 0..3 {
            assert!((mp.inertia_per_density_m5[(k, k)] / i - 1.0).abs() < 2e-3);
        }
        assert!(mp.inertia_per_density_m5[(0, 1)].abs() < 1e-6 * i);
    }

    #[test]
    fn overlap_counted_once() {
        // Two spheres of radius r at distance d: union = 2V - lens, lens = π(4r+d)(2r-d)²/12.
        let (r, d) = (0.01f64, 0.01f64);
        let t = tpl(vec![
            TemplateSphere {
                center_m: [0.0, 0.0, 0.0],
                radius_m: r,
            },
            TemplateSphere {
                center_m: [d, 0.0, 0.0],
                radius_m: r,
            },
        ]);
        let v1 = 4.0 / 3.0 * PI * r.powi(3);
        let lens = PI * (4.0 * r + d) * (2.0 * r - d).powi(2) / 12.0;
        let mp = t.union_mass_properties(240);
        assert!((mp.volume_m3 / (2.0 * v1 - lens) - 1.0).abs() < 2e-3);
        assert!((mp.centroid_m.x - d / 2.0).abs() < 1e-6);
    }

    #[test]
    fn given_mass_properties_win_and_json_round_trips() {
        let mut t = tpl(vec![TemplateSphere {
            center_m: [0.0; 3],
            radius_m: 0.01,
        }]);
        t.volume_m3 = Some(1e-6);
        t.centroid_m = Some([0.0; 3]);
        t.inertia_per_density_m5 = Some([[1e-11, 0.0, 0.0], [0.0, 2e-11, 0.0], [0.0, 0.0, 3e-11]]);
        assert_eq!(t.mass_properties().volume_m3, 1e-6);
        let s = serde_json::to_string(&t).unwrap();
        let back: ClumpTemplate = serde_json::from_str(&s).unwrap();
        assert_eq!(back, t);
        assert!(
            serde_json::from_str::<ClumpTemplate>(r#"{"name":"x","spheres":[],"colour":1}"#)
                .is_err()
        );
    }
}
