//! Checkpoints: bit-exact round trip and clear refusals.

mod common;

use ballast_io::checkpoint::{
    encode_checkpoint, fnv1a64, BALLAST_VERSION, CHECKPOINT_FORMAT_VERSION, CHECKPOINT_MAGIC,
};
use ballast_io::{read_checkpoint, read_checkpoint_header, write_checkpoint, CheckpointError};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct State {
    step: u64,
    positions: Vec<[f64; 3]>,
    velocities: Vec<f64>,
    history: Vec<(usize, usize, [f64; 3])>,
    servo: Option<f64>,
    rng: [u64; 4],
    name: String,
}

fn state() -> State {
    // awkward values: subnormals, signed zero, extremes, non-finite, values with no short decimal
    let specials = [
        0.1 + 0.2,
        -0.0,
        f64::MIN_POSITIVE / 3.0,
        f64::MAX,
        f64::EPSILON,
        f64::INFINITY,
        f64::NEG_INFINITY,
        std::f64::consts::PI * 1e-300,
        1.0 / 3.0,
    ];
    let mut velocities: Vec<f64> = specials.to_vec();
    velocities.push(f64::from_bits(0x7ff8_dead_beef_0001)); // a NaN with a payload
    velocities.extend((0..1000).map(|k| (k as f64 * 0.7).sin() * 1e-3));
    State {
        step: 123_456_789,
        positions: (0..500)
            .map(|k| [k as f64 / 7.0, (k as f64).sqrt(), -(k as f64).ln_1p()])
            .collect(),
        velocities,
        history: vec![(0, 1, [1e-9, -2e-9, 3.5]), (7, 2, [0.0; 3])],
        servo: Some(0.123_456_789_012_345_67),
        rng: [u64::MAX, 1, 2, 0xdead_beef],
        name: "direct shear ∆".into(),
    }
}

fn bits(s: &State) -> Vec<u64> {
    s.positions
        .iter()
        .flatten()
        .chain(&s.velocities)
        .chain(s.history.iter().flat_map(|h| h.2.iter()))
        .chain(s.servo.iter())
        .map(|v| v.to_bits())
        .collect()
}

#[test]
fn round_trip_is_bit_exact() {
    let d = common::temp_dir("ckpt-rt");
    let p = d.join("state.ckpt");
    let s = state();
    write_checkpoint(&p, &s).unwrap();
    let back: State = read_checkpoint(&p).unwrap();
    assert_eq!(bits(&back), bits(&s));
    assert_eq!(
        (back.step, &back.rng, &back.name),
        (s.step, &s.rng, &s.name)
    );
    assert_eq!(back.history.len(), 2);
    let h = read_checkpoint_header(&p).unwrap();
    assert_eq!(h.format_version, CHECKPOINT_FORMAT_VERSION);
    assert_eq!(h.ballast_version, BALLAST_VERSION);
    // no temporary file is left behind
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
}

fn err_of(p: &std::path::Path) -> (CheckpointError, String) {
    let e = read_checkpoint::<State>(p).unwrap_err();
    let m = e.to_string();
    assert!(m.contains(&p.display().to_string()), "names the file: {m}");
    (e, m)
}

#[test]
fn truncated_files_are_refused_at_every_length() {
    let d = common::temp_dir("ckpt-trunc");
    let p = d.join("cut.ckpt");
    let bytes = encode_checkpoint(&state()).unwrap();
    // every cut inside the header, and a sample of cuts inside the payload
    let cuts = (0..64)
        .chain((64..bytes.len()).step_by(97))
        .chain([bytes.len() - 1]);
    for n in cuts {
        std::fs::write(&p, &bytes[..n]).unwrap();
        let (e, m) = err_of(&p);
        assert!(
            matches!(e, CheckpointError::Truncated { .. }),
            "cut at {n}: {m}"
        );
        assert!(m.contains("truncated"), "{m}");
    }
}

#[test]
fn foreign_files_are_refused() {
    let d = common::temp_dir("ckpt-foreign");
    let p = d.join("foreign.ckpt");
    // random bytes (a fixed xorshift stream), a text file, another magic
    let mut x = 0x9e37_79b9_7f4a_7c15u64;
    let random: Vec<u8> = (0..4096)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x as u8
        })
        .collect();
    let mut other_magic = encode_checkpoint(&state()).unwrap();
    other_magic[..12].copy_from_slice(b"OTHERFORMAT\0");
    for bytes in [random, b"step,time_s\n1,0.1\n".to_vec(), other_magic] {
        std::fs::write(&p, &bytes).unwrap();
        let (e, m) = err_of(&p);
        assert!(matches!(e, CheckpointError::NotACheckpoint { .. }), "{m}");
        assert!(m.contains("not a ballast checkpoint"), "{m}");
    }
    // a missing file
    let (e, _) = err_of(&d.join("missing.ckpt"));
    assert!(matches!(e, CheckpointError::Io { .. }));
}

#[test]
fn other_versions_are_refused_with_both_versions_named() {
    let d = common::temp_dir("ckpt-version");
    let p = d.join("old.ckpt");
    let good = encode_checkpoint(&state()).unwrap();

    let mut bytes = good.clone();
    bytes[12..16].copy_from_slice(&(CHECKPOINT_FORMAT_VERSION + 1).to_le_bytes());
    std::fs::write(&p, &bytes).unwrap();
    let (e, m) = err_of(&p);
    assert_eq!(
        e,
        CheckpointError::FormatVersion {
            path: p.clone(),
            found: CHECKPOINT_FORMAT_VERSION + 1,
            expected: CHECKPOINT_FORMAT_VERSION
        }
    );
    assert!(
        m.contains(&format!("version {}", CHECKPOINT_FORMAT_VERSION + 1)),
        "{m}"
    );

    // another ballast version string (same length, so the rest of the header stays valid)
    let mut bytes = good.clone();
    let v = BALLAST_VERSION.len();
    assert_eq!(&bytes[18..18 + v], BALLAST_VERSION.as_bytes());
    let other = "9".repeat(v);
    bytes[18..18 + v].copy_from_slice(other.as_bytes());
    std::fs::write(&p, &bytes).unwrap();
    let (e, m) = err_of(&p);
    assert!(matches!(e, CheckpointError::BallastVersion { .. }), "{m}");
    assert!(m.contains(&other) && m.contains(BALLAST_VERSION), "{m}");
    // the header can still be read, to tell the user which version wrote it
    assert_eq!(read_checkpoint_header(&p).unwrap().ballast_version, other);
}

#[test]
fn corruption_and_wrong_types_are_refused() {
    let d = common::temp_dir("ckpt-corrupt");
    let p = d.join("bad.ckpt");
    let good = encode_checkpoint(&state()).unwrap();
    let mut bytes = good.clone();
    let last = bytes.len() - 1;
    bytes[last] ^= 0x40;
    std::fs::write(&p, &bytes).unwrap();
    let (e, m) = err_of(&p);
    assert!(matches!(e, CheckpointError::Checksum { .. }), "{m}");

    // trailing garbage
    let mut bytes = good.clone();
    bytes.extend_from_slice(b"xx");
    std::fs::write(&p, &bytes).unwrap();
    let (e, m) = err_of(&p);
    assert!(matches!(e, CheckpointError::Decode { .. }), "{m}");

    // a valid checkpoint of another type
    write_checkpoint(&p, &vec![1u8, 2, 3]).unwrap();
    let (e, m) = err_of(&p);
    assert!(matches!(e, CheckpointError::Decode { .. }), "{m}");

    // a huge payload length in the header is truncation, not an allocation
    let mut bytes = good;
    let at = 18 + BALLAST_VERSION.len();
    bytes[at..at + 8].copy_from_slice(&u64::MAX.to_le_bytes());
    std::fs::write(&p, &bytes).unwrap();
    let (e, m) = err_of(&p);
    assert!(matches!(e, CheckpointError::Truncated { .. }), "{m}");
}

#[test]
fn header_layout_is_as_documented() {
    let bytes = encode_checkpoint(&7u32).unwrap();
    assert_eq!(&bytes[..12], &CHECKPOINT_MAGIC);
    assert_eq!(bytes[12..16], CHECKPOINT_FORMAT_VERSION.to_le_bytes());
    let v = u16::from_le_bytes([bytes[16], bytes[17]]) as usize;
    let at = 18 + v;
    let len = u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap()) as usize;
    let sum = u64::from_le_bytes(bytes[at + 8..at + 16].try_into().unwrap());
    let payload = &bytes[at + 16..];
    assert_eq!(payload.len(), len);
    assert_eq!(fnv1a64(payload), sum);
    // FNV-1a 64 reference values
    assert_eq!(fnv1a64(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(fnv1a64(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(fnv1a64(b"foobar"), 0x8594_4171_f739_67e8);
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Any f64 bit pattern (NaN payloads included) comes back with the same bits.
        #[test]
        fn any_f64_bits_round_trip(bits in proptest::collection::vec(any::<u64>(), 0..200)) {
            let v: Vec<f64> = bits.iter().map(|&b| f64::from_bits(b)).collect();
            let bytes = encode_checkpoint(&v).unwrap();
            let back: Vec<f64> =
                ballast_io::checkpoint::decode_checkpoint(std::path::Path::new("mem.ckpt"), &bytes).unwrap();
            prop_assert_eq!(back.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), bits);
        }

        /// Any cut or any single flipped byte is an error, never a panic or a wrong state.
        #[test]
        fn damaged_files_are_errors(cut in 0usize..10_000, at in 0usize..10_000, flip in 1u8..=255) {
            let s = state();
            let bytes = encode_checkpoint(&s).unwrap();
            let p = std::path::Path::new("mem.ckpt");
            let cut = cut % bytes.len();
            prop_assert!(ballast_io::checkpoint::decode_checkpoint::<State>(p, &bytes[..cut]).is_err());
            let mut b = bytes.clone();
            let at = at % b.len();
            b[at] ^= flip;
            match ballast_io::checkpoint::decode_checkpoint::<State>(p, &b) {
                Err(_) => {}
                // every damaged byte is caught: magic, versions, lengths or checksum
                Ok(back) => prop_assert!(false, "damaged byte {} accepted: {:?}", at, back.step),
            }
        }
    }
}
