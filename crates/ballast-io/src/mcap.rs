//! [`McapRecorder`]: an MCAP recording of a run that Foxglove replays in 3D.
//!
//! Channels (documented in `docs/recording.md`):
//! - `/scene`: `foxglove.SceneUpdate`, protobuf (schema: the binary FileDescriptorSet shipped by
//!   the `foxglove` crate). One message per frame with three entities that replace the previous
//!   frame's: `spheres` (a `SpherePrimitive` per sphere, coloured by material), `contacts`
//!   (force chains: one `LinePrimitive` line list per force class, thicker and redder for
//!   stronger contacts) and `walls` (a thin `CubePrimitive` per rectangle, a large translucent
//!   one per infinite plane). Frame id `world`; z is up.
//! - `/curve`: JSON (schema encoding `jsonschema`, schema `ballast.Curve`): one object per
//!   frame, `{"step": u64, "time_s": f64, <scalar name>: f64, …}`; non-finite scalars are
//!   `null`. The channel is created at the first frame, its schema listing that frame's scalars.
//!
//! Log and publish times are the simulated time in nanoseconds, times
//! [`McapOptions::time_scale`] (made non-decreasing).
//! The file is finished (summary, index and footer written) by [`McapRecorder::finish`] or, if
//! the recorder is dropped without it, by `Drop`.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write as _};
use std::path::{Path, PathBuf};

use ::mcap::records::MessageHeader;
use ::mcap::{WriteOptions, Writer};
use ballast_core::{Vec3, WallShape};
use foxglove::schemas::{
    line_primitive, Color, CubePrimitive, KeyValuePair, LinePrimitive, Point3, Pose, Quaternion,
    SceneEntity, SceneUpdate, SpherePrimitive, Timestamp, Vector3,
};
use foxglove::Encode as _;

use crate::error::OutputError;
use crate::geometry::{
    bounds, contact_segment, force_color, length_scale, material_color, wall_rect,
};
use crate::Frame;

/// Topic of the 3D scene.
pub const SCENE_TOPIC: &str = "/scene";
/// Topic of the curve scalars.
pub const CURVE_TOPIC: &str = "/curve";
/// Name of the JSON schema of [`CURVE_TOPIC`].
pub const CURVE_SCHEMA_NAME: &str = "ballast.Curve";
/// Coordinate frame of every entity.
pub const FRAME_ID: &str = "world";

/// How the scene is drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct McapOptions {
    /// Number of force classes of the force-chain lines (each class one line list).
    pub force_classes: usize,
    /// Thickness of the strongest contacts' lines, m (`None`: half the mean sphere radius).
    pub max_line_thickness_m: Option<f64>,
    /// Material names, by material index, shown in the sphere entity's metadata.
    pub material_names: Vec<String>,
    /// Recording seconds per simulated second (log time = `time_s * time_scale`). DEM runs
    /// simulate short times; a scale of e.g. 100 makes 1× playback watchable. `time_s` in the
    /// messages is always the simulated time.
    pub time_scale: f64,
}

impl Default for McapOptions {
    fn default() -> Self {
        Self {
            force_classes: 8,
            max_line_thickness_m: None,
            material_names: Vec::new(),
            time_scale: 1.0,
        }
    }
}

/// Writes frames to an MCAP file.
pub struct McapRecorder {
    path: PathBuf,
    writer: Option<Writer<BufWriter<File>>>,
    options: McapOptions,
    scene_channel: u16,
    curve_channel: Option<u16>,
    sequence: u32,
    last_time_ns: u64,
    frames: u64,
    buf: Vec<u8>,
}

fn err(path: &Path, e: impl std::fmt::Display) -> OutputError {
    OutputError::new(path, format!("MCAP: {e}"))
}

impl McapRecorder {
    /// Create (or truncate) the recording `path` with default drawing options.
    pub fn create(path: impl AsRef<Path>) -> Result<Self, OutputError> {
        Self::create_with(path, McapOptions::default())
    }

    /// Create (or truncate) the recording `path`.
    pub fn create_with(path: impl AsRef<Path>, options: McapOptions) -> Result<Self, OutputError> {
        let path = path.as_ref();
        let file = File::create(path).map_err(|e| OutputError::new(path, e))?;
        let mut w = WriteOptions::new()
            .compression(None)
            .profile("")
            .library(format!("ballast-io {}", env!("CARGO_PKG_VERSION")))
            .create(BufWriter::new(file))
            .map_err(|e| err(path, e))?;
        let schema = SceneUpdate::get_schema()
            .ok_or_else(|| err(path, "the foxglove crate has no SceneUpdate schema"))?;
        let schema_id = w
            .add_schema(&schema.name, &schema.encoding, &schema.data)
            .map_err(|e| err(path, e))?;
        let scene_channel = w
            .add_channel(
                schema_id,
                SCENE_TOPIC,
                &SceneUpdate::get_message_encoding(),
                &BTreeMap::new(),
            )
            .map_err(|e| err(path, e))?;
        Ok(Self {
            path: path.to_path_buf(),
            writer: Some(w),
            options,
            scene_channel,
            curve_channel: None,
            sequence: 0,
            last_time_ns: 0,
            frames: 0,
            buf: Vec::new(),
        })
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Frames written so far.
    pub fn frames_written(&self) -> u64 {
        self.frames
    }

    fn writer(&mut self) -> Result<&mut Writer<BufWriter<File>>, OutputError> {
        let path = &self.path;
        self.writer
            .as_mut()
            .ok_or_else(|| err(path, "the recording is already finished"))
    }

    /// Write a metadata record (e.g. `"scene"` → scene file, seed, …) into the recording.
    pub fn write_metadata(
        &mut self,
        name: &str,
        entries: &BTreeMap<String, String>,
    ) -> Result<(), OutputError> {
        let path = self.path.clone();
        self.writer()?
            .write_metadata(&::mcap::records::Metadata {
                name: name.to_string(),
                metadata: entries.clone(),
            })
            .map_err(|e| err(&path, e))
    }

    /// Record `frame`: one `/scene` message and one `/curve` message.
    pub fn write_frame(&mut self, frame: &Frame) -> Result<(), OutputError> {
        let path = self.path.clone();
        let scaled = frame.time_s * self.options.time_scale;
        let t = if scaled.is_finite() && scaled > 0.0 {
            (scaled * 1e9).round().min(u64::MAX as f64) as u64
        } else {
            0
        };
        let t = t.max(self.last_time_ns);
        self.last_time_ns = t;

        let update = scene_update(frame, &self.options, t);
        self.buf.clear();
        update.encode(&mut self.buf).map_err(|e| err(&path, e))?;
        let header = MessageHeader {
            channel_id: self.scene_channel,
            sequence: self.sequence,
            log_time: t,
            publish_time: t,
        };
        let scene = std::mem::take(&mut self.buf);
        let res = self.writer()?.write_to_known_channel(&header, &scene);
        self.buf = scene;
        res.map_err(|e| err(&path, e))?;

        let curve = match self.curve_channel {
            Some(id) => id,
            None => {
                let schema = curve_schema(frame);
                let w = self.writer()?;
                let sid = w
                    .add_schema(CURVE_SCHEMA_NAME, "jsonschema", schema.as_bytes())
                    .map_err(|e| err(&path, e))?;
                let id = w
                    .add_channel(sid, CURVE_TOPIC, "json", &BTreeMap::new())
                    .map_err(|e| err(&path, e))?;
                self.curve_channel = Some(id);
                id
            }
        };
        let json = curve_json(frame);
        let header = MessageHeader {
            channel_id: curve,
            ..header
        };
        self.writer()?
            .write_to_known_channel(&header, json.as_bytes())
            .map_err(|e| err(&path, e))?;
        self.sequence = self.sequence.wrapping_add(1);
        self.frames += 1;
        Ok(())
    }

    /// Finish the file: write the summary, indexes and footer, and flush. Calling it again does
    /// nothing.
    pub fn finish(&mut self) -> Result<(), OutputError> {
        let Some(mut w) = self.writer.take() else {
            return Ok(());
        };
        w.finish().map_err(|e| err(&self.path, e))?;
        w.into_inner()
            .flush()
            .map_err(|e| OutputError::new(&self.path, e))
    }
}

impl Drop for McapRecorder {
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

fn v3(v: Vec3) -> Vector3 {
    Vector3 {
        x: v.x,
        y: v.y,
        z: v.z,
    }
}

fn color(rgb: [f64; 3], a: f64) -> Option<Color> {
    Some(Color {
        r: rgb[0],
        g: rgb[1],
        b: rgb[2],
        a,
    })
}

fn identity() -> Option<Quaternion> {
    Some(Quaternion {
        x: 0.0,
        y: 0.0,
        z: 0.0,
        w: 1.0,
    })
}

fn kv(key: &str, value: impl ToString) -> KeyValuePair {
    KeyValuePair {
        key: key.to_string(),
        value: value.to_string(),
    }
}

fn entity(id: &str, frame: &Frame, t_ns: u64) -> SceneEntity {
    SceneEntity {
        timestamp: Some(Timestamp::new(
            (t_ns / 1_000_000_000).min(u32::MAX as u64) as u32,
            (t_ns % 1_000_000_000) as u32,
        )),
        frame_id: FRAME_ID.to_string(),
        id: id.to_string(),
        metadata: vec![kv("step", frame.step), kv("time_s", frame.time_s)],
        ..SceneEntity::default()
    }
}

/// The `/scene` message of a frame.
pub fn scene_update(frame: &Frame, options: &McapOptions, t_ns: u64) -> SceneUpdate {
    let scale = length_scale(frame);

    let mut spheres = entity("spheres", frame, t_ns);
    spheres.spheres = frame
        .spheres
        .iter()
        .map(|s| {
            let d = 2.0 * s.radius_m;
            SpherePrimitive {
                pose: Some(Pose {
                    position: Some(v3(s.center_m)),
                    orientation: identity(),
                }),
                size: Some(Vector3 { x: d, y: d, z: d }),
                color: color(material_color(s.material), 1.0),
            }
        })
        .collect();
    for (k, name) in options.material_names.iter().enumerate() {
        spheres.metadata.push(kv(&format!("material_{k}"), name));
    }

    let mut contacts = entity("contacts", frame, t_ns);
    let classes = options.force_classes.max(1);
    let f_max = frame
        .contacts
        .iter()
        .map(|c| c.force_n().norm())
        .filter(|f| f.is_finite())
        .fold(0.0, f64::max);
    let thick = options.max_line_thickness_m.unwrap_or(0.5 * scale);
    let mut lines: Vec<LinePrimitive> = (0..classes)
        .map(|k| LinePrimitive {
            r#type: line_primitive::Type::LineList as i32,
            pose: Some(Pose {
                position: Some(Vector3::default()),
                orientation: identity(),
            }),
            thickness: thick * (k + 1) as f64 / classes as f64,
            scale_invariant: false,
            color: color(force_color(k, classes), 1.0),
            ..LinePrimitive::default()
        })
        .collect();
    if f_max > 0.0 {
        for c in &frame.contacts {
            let f = c.force_n().norm();
            if !(f.is_finite() && f > 0.0) {
                continue;
            }
            let k = ((f / f_max * classes as f64) as usize).min(classes - 1);
            let (a, b) = contact_segment(frame, c, scale);
            for p in [a, b] {
                lines[k].points.push(Point3 {
                    x: p.x,
                    y: p.y,
                    z: p.z,
                });
            }
        }
    }
    lines.retain(|l| !l.points.is_empty());
    contacts.lines = lines;
    contacts.metadata.push(kv("max_force_n", f_max));
    contacts.metadata.push(kv("contacts", frame.contacts.len()));

    let mut walls = entity("walls", frame, t_ns);
    let (centre, half) = bounds(frame);
    let t = 0.5 * scale;
    walls.cubes = frame
        .walls
        .iter()
        .map(|w| {
            let plane = matches!(w.shape, WallShape::Plane);
            let r = wall_rect(w, centre, 2.0 * half);
            let q = r.orientation();
            CubePrimitive {
                pose: Some(Pose {
                    position: Some(v3(r.center - r.n * (0.5 * t))),
                    orientation: Some(Quaternion {
                        w: q[0],
                        x: q[1],
                        y: q[2],
                        z: q[3],
                    }),
                }),
                size: Some(Vector3 {
                    x: 2.0 * r.half[0],
                    y: 2.0 * r.half[1],
                    z: t,
                }),
                color: color([0.55, 0.70, 0.85], if plane { 0.2 } else { 0.35 }),
            }
        })
        .collect();

    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![spheres, contacts, walls],
    }
}

/// JSON schema of `/curve`, listing the scalars of `frame`.
fn curve_schema(frame: &Frame) -> String {
    let mut props = serde_json::Map::new();
    props.insert("step".into(), serde_json::json!({"type": "integer"}));
    props.insert(
        "time_s".into(),
        serde_json::json!({"type": "number", "description": "simulated time, s"}),
    );
    for (name, _) in &frame.scalars {
        props.insert(
            name.clone(),
            serde_json::json!({"type": ["number", "null"]}),
        );
    }
    serde_json::json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": CURVE_SCHEMA_NAME,
        "type": "object",
        "properties": props,
        "required": ["step", "time_s"],
    })
    .to_string()
}

/// The `/curve` message of a frame.
fn curve_json(frame: &Frame) -> String {
    let num = |v: f64| serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, Into::into);
    let mut m = serde_json::Map::new();
    m.insert("step".into(), frame.step.into());
    m.insert("time_s".into(), num(frame.time_s));
    for (name, v) in &frame.scalars {
        m.insert(name.clone(), num(*v));
    }
    serde_json::Value::Object(m).to_string()
}
