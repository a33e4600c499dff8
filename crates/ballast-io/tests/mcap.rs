//! The MCAP recording read back with the `mcap` crate (and with Python's `mcap` when installed).

mod common;

use std::collections::BTreeMap;

use ballast_io::mcap::{CURVE_SCHEMA_NAME, CURVE_TOPIC, SCENE_TOPIC};
use ballast_io::{Frame, McapRecorder};
use foxglove::schemas::SceneUpdate;
use prost::Message as _;

const FRAMES: u64 = 5;

fn record(path: &std::path::Path, finish: bool) -> Vec<Frame> {
    let frames: Vec<Frame> = (0..FRAMES).map(common::frame).collect();
    let mut r = McapRecorder::create(path).unwrap();
    let meta = BTreeMap::from([("scene".to_string(), "test.toml".to_string())]);
    r.write_metadata("ballast", &meta).unwrap();
    for f in &frames {
        r.write_frame(f).unwrap();
    }
    assert_eq!(r.frames_written(), FRAMES);
    if finish {
        r.finish().unwrap();
        r.finish().unwrap(); // twice is fine
        assert!(
            r.write_frame(&frames[0]).is_err(),
            "writing after finish is an error"
        );
    }
    frames
}

/// The sphere poses of a decoded scene: (centre, diameter) per sphere.
fn sphere_poses(u: &SceneUpdate) -> Vec<([f64; 3], f64)> {
    let e = u
        .entities
        .iter()
        .find(|e| e.id == "spheres")
        .expect("spheres entity");
    e.spheres
        .iter()
        .map(|s| {
            let p = s.pose.unwrap().position.unwrap();
            let size = s.size.unwrap();
            assert_eq!((size.x, size.y), (size.z, size.z));
            ([p.x, p.y, p.z], size.x)
        })
        .collect()
}

fn written_poses(f: &Frame) -> Vec<([f64; 3], f64)> {
    f.spheres
        .iter()
        .map(|s| ([s.center_m.x, s.center_m.y, s.center_m.z], 2.0 * s.radius_m))
        .collect()
}

fn check(path: &std::path::Path, frames: &[Frame]) {
    let bytes = std::fs::read(path).unwrap();

    // summary: channels, schemas, counts
    let summary = mcap::read::Summary::read(&bytes)
        .unwrap()
        .expect("summary section");
    let stats = summary.stats.as_ref().expect("statistics");
    assert_eq!(stats.message_count, 2 * FRAMES);
    assert_eq!(stats.channel_count, 2);
    assert_eq!(stats.schema_count, 2);
    assert_eq!(stats.metadata_count, 1);
    let mut topics: Vec<_> = summary.channels.values().map(|c| c.topic.clone()).collect();
    topics.sort();
    assert_eq!(topics, [CURVE_TOPIC, SCENE_TOPIC]);
    for c in summary.channels.values() {
        assert_eq!(stats.channel_message_counts[&c.id], FRAMES, "{}", c.topic);
        let s = c.schema.as_ref().expect("schema");
        match c.topic.as_str() {
            SCENE_TOPIC => {
                assert_eq!(c.message_encoding, "protobuf");
                assert_eq!(
                    (s.name.as_str(), s.encoding.as_str()),
                    ("foxglove.SceneUpdate", "protobuf")
                );
                // the schema is a FileDescriptorSet that defines foxglove.SceneUpdate
                let set = prost_types::FileDescriptorSet::decode(&s.data[..]).unwrap();
                assert!(set.file.iter().any(|f| f.package() == "foxglove"
                    && f.message_type.iter().any(|m| m.name() == "SceneUpdate")));
            }
            _ => {
                assert_eq!(c.message_encoding, "json");
                assert_eq!(
                    (s.name.as_str(), s.encoding.as_str()),
                    (CURVE_SCHEMA_NAME, "jsonschema")
                );
                let schema: serde_json::Value = serde_json::from_slice(&s.data).unwrap();
                for key in [
                    "step",
                    "time_s",
                    "shear_stress_kpa",
                    "normal_stress_kpa",
                    "servo_error",
                ] {
                    assert!(schema["properties"].get(key).is_some(), "{key} in {schema}");
                }
            }
        }
    }
    assert_eq!(stats.message_start_time, 0);
    assert_eq!(
        stats.message_end_time,
        ((FRAMES - 1) as f64 * 1e-3 * 1e9).round() as u64
    );

    // every message, in order
    let mut scenes = Vec::new();
    let mut curves = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        match m.channel.topic.as_str() {
            SCENE_TOPIC => scenes.push((
                m.log_time,
                <SceneUpdate as foxglove::Decode>::decode(&m.data[..]).unwrap(),
            )),
            CURVE_TOPIC => {
                curves.push(serde_json::from_slice::<serde_json::Value>(&m.data).unwrap())
            }
            t => panic!("unexpected topic {t}"),
        }
    }
    assert_eq!(
        (scenes.len(), curves.len()),
        (FRAMES as usize, FRAMES as usize)
    );
    for (k, i) in [(0usize, 0usize), (FRAMES as usize - 1, FRAMES as usize - 1)] {
        let (t, u) = &scenes[k];
        let f = &frames[i];
        assert_eq!(*t, (f.time_s * 1e9).round() as u64);
        assert_eq!(sphere_poses(u), written_poses(f), "frame {k}");
        let walls = u.entities.iter().find(|e| e.id == "walls").unwrap();
        assert_eq!(walls.cubes.len(), common::WALLS);
        // force chains: the three loaded contacts are drawn (the one with zero force is not)
        let lines = &u
            .entities
            .iter()
            .find(|e| e.id == "contacts")
            .unwrap()
            .lines;
        let points: usize = lines.iter().map(|l| l.points.len()).sum();
        assert_eq!(points, 2 * 3);
        // the strongest contact (the wall contact, 30 N normal) has the thickest line
        let thickest = lines
            .iter()
            .max_by(|a, b| a.thickness.total_cmp(&b.thickness))
            .unwrap();
        let wall_end = f.contacts[2].point_m;
        assert!(thickest
            .points
            .iter()
            .any(|p| [p.x, p.y, p.z] == [wall_end.x, wall_end.y, wall_end.z]));
        // the curve
        let c = &curves[k];
        assert_eq!(c["step"], f.step);
        assert_eq!(c["time_s"].as_f64().unwrap(), f.time_s);
        assert_eq!(
            c["shear_stress_kpa"].as_f64().unwrap(),
            f.scalar("shear_stress_kpa").unwrap()
        );
        assert_eq!(
            c["servo_error"].as_f64().unwrap(),
            f.scalar("servo_error").unwrap()
        );
    }
    // the poses of the first and last frame differ (the test would see a frozen recording)
    assert_ne!(
        sphere_poses(&scenes[0].1),
        sphere_poses(&scenes[FRAMES as usize - 1].1)
    );
}

#[test]
fn recording_reads_back_with_the_mcap_crate() {
    let d = common::temp_dir("mcap");
    let p = d.join("run.mcap");
    let frames = record(&p, true);
    check(&p, &frames);
}

#[test]
fn a_dropped_recorder_finishes_its_file() {
    // the application's Ctrl-C path: the loop stops and the recorder goes out of scope
    let d = common::temp_dir("mcap-drop");
    let p = d.join("run.mcap");
    let frames = record(&p, false);
    check(&p, &frames);
}

#[test]
fn non_finite_scalars_are_null() {
    let d = common::temp_dir("mcap-nan");
    let p = d.join("nan.mcap");
    let mut f = common::frame(1);
    f.set_scalar("servo_error", f64::NAN);
    let mut r = McapRecorder::create(&p).unwrap();
    r.write_frame(&f).unwrap();
    r.finish().unwrap();
    let bytes = std::fs::read(&p).unwrap();
    let m = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .find(|m| m.channel.topic == CURVE_TOPIC)
        .unwrap();
    let c: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
    assert!(c["servo_error"].is_null(), "{c}");
}

#[test]
fn an_unwritable_path_is_named() {
    let e = McapRecorder::create("/nonexistent-dir/run.mcap")
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("/nonexistent-dir/run.mcap"), "{e}");
}

#[test]
fn recording_reads_back_with_python_mcap() {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/read_mcap.py");
    let probe = std::process::Command::new("python3")
        .args(["-c", "import mcap"])
        .output();
    if !probe.is_ok_and(|o| o.status.success()) {
        println!("note: Python's mcap package is not installed (pip install mcap); skipping");
        return;
    }
    let d = common::temp_dir("mcap-py");
    let p = d.join("run.mcap");
    let frames = record(&p, true);
    let out = std::process::Command::new("python3")
        .arg(script)
        .arg(&p)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "python reader failed: {stderr}");
    if !stderr.is_empty() {
        println!("{stderr}");
    }
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(r["counts"][SCENE_TOPIC], FRAMES);
    assert_eq!(r["counts"][CURVE_TOPIC], FRAMES);
    assert_eq!(r["schemas"][SCENE_TOPIC], "foxglove.SceneUpdate");
    assert_eq!(r["schemas"][CURVE_TOPIC], CURVE_SCHEMA_NAME);
    let last = &frames[FRAMES as usize - 1];
    assert_eq!(r["last_curve"]["step"], last.step);
    if r["protobuf"] == true {
        // decoded by Python's protobuf from the recording's own FileDescriptorSet
        for (key, f) in [("first_spheres", &frames[0]), ("last_spheres", last)] {
            let got: Vec<[u64; 4]> = serde_json::from_value(r[key].clone()).unwrap();
            let want: Vec<[u64; 4]> = written_poses(f)
                .iter()
                .map(|(c, d)| [c[0].to_bits(), c[1].to_bits(), c[2].to_bits(), d.to_bits()])
                .collect();
            assert_eq!(got, want, "{key}");
        }
    } else {
        println!(
            "note: mcap-protobuf-support is not installed; scene messages not decoded in Python"
        );
    }
}

#[test]
fn time_scale_stretches_log_times_only() {
    let d = common::temp_dir("mcap-scale");
    let p = d.join("slow.mcap");
    let options = ballast_io::McapOptions {
        time_scale: 100.0,
        ..Default::default()
    };
    let mut r = McapRecorder::create_with(&p, options).unwrap();
    let f = common::frame(3); // time_s = 3 ms
    r.write_frame(&f).unwrap();
    drop(r);
    let bytes = std::fs::read(&p).unwrap();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        assert_eq!(m.log_time, 300_000_000, "{}", m.channel.topic);
        if m.channel.topic == CURVE_TOPIC {
            let c: serde_json::Value = serde_json::from_slice(&m.data).unwrap();
            assert_eq!(c["time_s"].as_f64().unwrap(), f.time_s);
        }
    }
}
