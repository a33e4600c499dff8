//! VTK output for ParaView: per frame `spheres_NNNNNN.vtp`, `contacts_NNNNNN.vtp` and
//! `walls_NNNNNN.vtp` (XML PolyData, little-endian, binary arrays inline in base64 with
//! `UInt64` headers), and the series files `spheres.pvd`, `contacts.pvd`, `walls.pvd`, which
//! are rewritten after every frame so a killed run still leaves a valid series.
//!
//! Arrays (see `docs/recording.md`):
//! - spheres (one point and one vertex cell per sphere), point data: `radius_m`, `diameter_m`,
//!   `velocity_m_s` (3), `body_id`, `material`;
//! - contacts (two points and one line per contact), cell data: `force_n` (3),
//!   `force_magnitude_n`, `normal_force_n`, `tangential_force_n` (magnitude), `normal` (3),
//!   `i`, `j` (−1 for a wall contact), `wall` (−1 for a body–body contact); point data:
//!   `force_magnitude_n` (for tubes of varying radius);
//! - walls (one quad per wall; planes drawn as large squares), cell data: `wall`, `force_n`
//!   (3), `normal` (3), `is_plane`.
//!
//! Every file carries field data `TimeValue` (s) and `step`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use ballast_core::{Vec3, WallShape};

use crate::error::{write_atomically, OutputError};
use crate::geometry::{bounds, contact_segment, length_scale, wall_rect};
use crate::Frame;

/// The three series of a VTK output directory.
pub const VTK_SERIES: [&str; 3] = ["spheres", "contacts", "walls"];

/// Writes a VTK series into a directory.
pub struct VtkWriter {
    dir: PathBuf,
    /// `(time_s, frame index)` of every frame written.
    frames: Vec<(f64, usize)>,
    xml: String,
}

impl VtkWriter {
    /// Write into `dir` (created when missing).
    pub fn new(dir: impl AsRef<Path>) -> Result<Self, OutputError> {
        let dir = dir.as_ref();
        std::fs::create_dir_all(dir).map_err(|e| OutputError::new(dir, e))?;
        Ok(Self {
            dir: dir.to_path_buf(),
            frames: Vec::new(),
            xml: String::new(),
        })
    }

    /// The output directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Frames written so far.
    pub fn frames_written(&self) -> usize {
        self.frames.len()
    }

    /// The file of frame `index` in series `series` (one of [`VTK_SERIES`]).
    pub fn frame_path(&self, series: &str, index: usize) -> PathBuf {
        self.dir.join(frame_file_name(series, index))
    }

    /// Write the three `.vtp` files of `frame` and update the `.pvd` series.
    pub fn write_frame(&mut self, frame: &Frame) -> Result<(), OutputError> {
        let index = self.frames.len();
        let scale = length_scale(frame);
        let writers: [fn(&mut String, &Frame, f64); 3] = [spheres_xml, contacts_xml, walls_xml];
        for (series, write) in VTK_SERIES.iter().zip(writers) {
            self.xml.clear();
            write(&mut self.xml, frame, scale);
            let path = self.frame_path(series, index);
            std::fs::write(&path, self.xml.as_bytes()).map_err(|e| OutputError::new(&path, e))?;
        }
        self.frames.push((frame.time_s, index));
        self.write_series()
    }

    /// Write the `.pvd` series files (also done after every frame).
    pub fn finish(&mut self) -> Result<(), OutputError> {
        self.write_series()
    }

    fn write_series(&self) -> Result<(), OutputError> {
        for series in VTK_SERIES {
            let mut s = String::from(
                "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n<Collection>\n",
            );
            for &(t, k) in &self.frames {
                let t = if t.is_finite() { t } else { k as f64 };
                let _ = writeln!(
                    s,
                    "<DataSet timestep=\"{t:e}\" part=\"0\" file=\"{}\"/>",
                    frame_file_name(series, k)
                );
            }
            s.push_str("</Collection>\n</VTKFile>\n");
            write_atomically(&self.dir.join(format!("{series}.pvd")), s.as_bytes())?;
        }
        Ok(())
    }
}

/// `spheres_000012.vtp` etc.
pub fn frame_file_name(series: &str, index: usize) -> String {
    format!("{series}_{index:06}.vtp")
}

// ---------------------------------------------------------------------------------------------
// XML PolyData

const B64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Base64 (standard alphabet, padded).
fn base64_into(bytes: &[u8], out: &mut String) {
    for c in bytes.chunks(3) {
        let b = [c[0], *c.get(1).unwrap_or(&0), *c.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= c.len() {
                out.push(B64[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
}

/// Values of one data array.
enum Values<'a> {
    F64(&'a [f64]),
    I64(&'a [i64]),
}

/// Append a binary `DataArray`.
fn data_array(out: &mut String, name: &str, components: usize, values: Values<'_>) {
    let (ty, bytes): (&str, Vec<u8>) = match values {
        Values::F64(v) => ("Float64", v.iter().flat_map(|x| x.to_le_bytes()).collect()),
        Values::I64(v) => ("Int64", v.iter().flat_map(|x| x.to_le_bytes()).collect()),
    };
    let _ = write!(
        out,
        "<DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"binary\">"
    );
    let mut all = (bytes.len() as u64).to_le_bytes().to_vec();
    all.extend_from_slice(&bytes);
    base64_into(&all, out);
    out.push_str("</DataArray>\n");
}

/// A cell block (`Verts`, `Lines`, `Polys`) of cells with `n` points each, numbered in order.
fn cells(out: &mut String, tag: &str, count: usize, n: usize) {
    let conn: Vec<i64> = (0..(count * n) as i64).collect();
    let offs: Vec<i64> = (1..=count as i64).map(|k| k * n as i64).collect();
    let _ = writeln!(out, "<{tag}>");
    data_array(out, "connectivity", 1, Values::I64(&conn));
    data_array(out, "offsets", 1, Values::I64(&offs));
    let _ = writeln!(out, "</{tag}>");
}

fn flat(v: impl Iterator<Item = Vec3>) -> Vec<f64> {
    v.flat_map(|p| [p.x, p.y, p.z]).collect()
}

fn begin(out: &mut String, frame: &Frame, points: usize, verts: usize, lines: usize, polys: usize) {
    out.push_str("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n<PolyData>\n<FieldData>\n");
    let _ = writeln!(
        out,
        "<DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{:e}</DataArray>",
        frame.time_s
    );
    let _ = writeln!(
        out,
        "<DataArray type=\"Int64\" Name=\"step\" NumberOfTuples=\"1\" format=\"ascii\">{}</DataArray>",
        frame.step
    );
    let _ = writeln!(
        out,
        "</FieldData>\n<Piece NumberOfPoints=\"{points}\" NumberOfVerts=\"{verts}\" NumberOfLines=\"{lines}\" NumberOfStrips=\"0\" NumberOfPolys=\"{polys}\">"
    );
}

fn end(out: &mut String) {
    out.push_str("</Piece>\n</PolyData>\n</VTKFile>\n");
}

fn points(out: &mut String, xyz: &[f64]) {
    out.push_str("<Points>\n");
    data_array(out, "Points", 3, Values::F64(xyz));
    out.push_str("</Points>\n");
}

fn spheres_xml(out: &mut String, frame: &Frame, _scale: f64) {
    let s = &frame.spheres;
    begin(out, frame, s.len(), s.len(), 0, 0);
    out.push_str("<PointData Scalars=\"radius_m\" Vectors=\"velocity_m_s\">\n");
    let radius: Vec<f64> = s.iter().map(|x| x.radius_m).collect();
    let diameter: Vec<f64> = radius.iter().map(|r| 2.0 * r).collect();
    data_array(out, "radius_m", 1, Values::F64(&radius));
    data_array(out, "diameter_m", 1, Values::F64(&diameter));
    let vel = flat(s.iter().map(|x| x.velocity_m_s));
    data_array(out, "velocity_m_s", 3, Values::F64(&vel));
    let body: Vec<i64> = s.iter().map(|x| x.body as i64).collect();
    data_array(out, "body_id", 1, Values::I64(&body));
    let mat: Vec<i64> = s.iter().map(|x| x.material as i64).collect();
    data_array(out, "material", 1, Values::I64(&mat));
    out.push_str("</PointData>\n");
    points(out, &flat(s.iter().map(|x| x.center_m)));
    cells(out, "Verts", s.len(), 1);
    end(out);
}

fn contacts_xml(out: &mut String, frame: &Frame, scale: f64) {
    let c = &frame.contacts;
    begin(out, frame, 2 * c.len(), 0, c.len(), 0);
    let mag: Vec<f64> = c.iter().map(|x| x.force_n().norm()).collect();
    out.push_str("<PointData Scalars=\"force_magnitude_n\">\n");
    let mag2: Vec<f64> = mag.iter().flat_map(|&m| [m, m]).collect();
    data_array(out, "force_magnitude_n", 1, Values::F64(&mag2));
    out.push_str("</PointData>\n<CellData Scalars=\"force_magnitude_n\" Vectors=\"force_n\">\n");
    data_array(
        out,
        "force_n",
        3,
        Values::F64(&flat(c.iter().map(|x| x.force_n()))),
    );
    data_array(out, "force_magnitude_n", 1, Values::F64(&mag));
    let fn_: Vec<f64> = c.iter().map(|x| x.normal_force_n).collect();
    data_array(out, "normal_force_n", 1, Values::F64(&fn_));
    let ft: Vec<f64> = c.iter().map(|x| x.tangential_force_n.norm()).collect();
    data_array(out, "tangential_force_n", 1, Values::F64(&ft));
    data_array(
        out,
        "normal",
        3,
        Values::F64(&flat(c.iter().map(|x| x.normal))),
    );
    let idx =
        |f: &dyn Fn(&ballast_core::ContactRecord) -> i64| -> Vec<i64> { c.iter().map(f).collect() };
    data_array(out, "i", 1, Values::I64(&idx(&|x| x.i as i64)));
    data_array(
        out,
        "j",
        1,
        Values::I64(&idx(&|x| x.j.map_or(-1, |j| j as i64))),
    );
    data_array(
        out,
        "wall",
        1,
        Values::I64(&idx(&|x| x.wall.map_or(-1, |w| w as i64))),
    );
    out.push_str("</CellData>\n");
    let ends = c.iter().flat_map(|x| {
        let (a, b) = contact_segment(frame, x, scale);
        [a, b]
    });
    points(out, &flat(ends));
    cells(out, "Lines", c.len(), 2);
    end(out);
}

fn walls_xml(out: &mut String, frame: &Frame, _scale: f64) {
    let w = &frame.walls;
    let (centre, half) = bounds(frame);
    begin(out, frame, 4 * w.len(), 0, 0, w.len());
    out.push_str("<CellData Vectors=\"force_n\">\n");
    let idx: Vec<i64> = w.iter().map(|x| x.index as i64).collect();
    data_array(out, "wall", 1, Values::I64(&idx));
    data_array(
        out,
        "force_n",
        3,
        Values::F64(&flat(w.iter().map(|x| x.force_n))),
    );
    data_array(
        out,
        "normal",
        3,
        Values::F64(&flat(w.iter().map(|x| x.normal))),
    );
    let plane: Vec<i64> = w
        .iter()
        .map(|x| i64::from(matches!(x.shape, WallShape::Plane)))
        .collect();
    data_array(out, "is_plane", 1, Values::I64(&plane));
    out.push_str("</CellData>\n");
    let corners = w
        .iter()
        .flat_map(|x| wall_rect(x, centre, 2.0 * half).corners());
    points(out, &flat(corners));
    cells(out, "Polys", w.len(), 4);
    end(out);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_matches_rfc4648_vectors() {
        for (input, want) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            let mut s = String::new();
            base64_into(input.as_bytes(), &mut s);
            assert_eq!(s, want, "{input}");
        }
    }
}
