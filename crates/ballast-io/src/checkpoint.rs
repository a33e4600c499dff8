//! Checkpoints: any serde state written with bincode 2 behind a checked header.
//!
//! File layout (all integers little-endian):
//!
//! | bytes | field |
//! |---|---|
//! | 12 | magic [`CHECKPOINT_MAGIC`] = `BALLASTCKPT\0` |
//! | 4 | format version `u32` ([`CHECKPOINT_FORMAT_VERSION`]) |
//! | 2 + n | ballast version: `u16` length n, then n bytes of UTF-8 |
//! | 8 | payload length `u64` |
//! | 8 | FNV-1a 64 checksum of the payload `u64` |
//! | payload length | bincode 2 (standard configuration) encoding of the state |
//!
//! A checkpoint is read only by the same format version and the same ballast version that wrote
//! it; anything else is refused with a [`CheckpointError`] that names the file and says what it
//! found and what it expected. Floating-point values round-trip bit-exactly.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::de::DeserializeOwned;
use serde::Serialize;

/// First bytes of every checkpoint.
pub const CHECKPOINT_MAGIC: [u8; 12] = *b"BALLASTCKPT\0";
/// Version of the file layout and encoding; bumped on any incompatible change.
pub const CHECKPOINT_FORMAT_VERSION: u32 = 8;
/// The ballast version written into (and required of) checkpoints.
pub const BALLAST_VERSION: &str = env!("CARGO_PKG_VERSION");

/// What a checkpoint's header says.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CheckpointHeader {
    /// Format version.
    pub format_version: u32,
    /// Version of ballast that wrote the file.
    pub ballast_version: String,
    /// Length of the payload, bytes.
    pub payload_len: u64,
    /// FNV-1a 64 checksum of the payload.
    pub checksum: u64,
}

/// Why a checkpoint could not be written or read. Every variant names the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum CheckpointError {
    /// The file could not be opened, read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// The system's message.
        message: String,
    },
    /// The file does not start with the checkpoint magic bytes.
    NotACheckpoint {
        /// The file.
        path: PathBuf,
    },
    /// The file ends before the header or the payload does.
    Truncated {
        /// The file.
        path: PathBuf,
        /// Bytes the header says the file has.
        expected_bytes: u64,
        /// Bytes it has.
        found_bytes: u64,
    },
    /// Written with another file-format version.
    FormatVersion {
        /// The file.
        path: PathBuf,
        /// Version in the file.
        found: u32,
        /// Version this build reads.
        expected: u32,
    },
    /// Written by another version of ballast.
    BallastVersion {
        /// The file.
        path: PathBuf,
        /// Version in the file.
        found: String,
        /// Version of this build.
        expected: String,
    },
    /// The payload's checksum does not match the header (a corrupted file).
    Checksum {
        /// The file.
        path: PathBuf,
        /// Checksum in the header.
        expected: u64,
        /// Checksum of the payload.
        found: u64,
    },
    /// The payload is not an encoding of the requested state type.
    Decode {
        /// The file.
        path: PathBuf,
        /// What the decoder said.
        message: String,
    },
    /// The state could not be encoded.
    Encode {
        /// The file.
        path: PathBuf,
        /// What the encoder said.
        message: String,
    },
}

impl CheckpointError {
    /// The file the error is about.
    pub fn path(&self) -> &Path {
        match self {
            Self::Io { path, .. }
            | Self::NotACheckpoint { path }
            | Self::Truncated { path, .. }
            | Self::FormatVersion { path, .. }
            | Self::BallastVersion { path, .. }
            | Self::Checksum { path, .. }
            | Self::Decode { path, .. }
            | Self::Encode { path, .. } => path,
        }
    }
}

impl fmt::Display for CheckpointError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "checkpoint {}: ", self.path().display())?;
        match self {
            Self::Io { message, .. } => write!(f, "{message}"),
            Self::NotACheckpoint { .. } => write!(
                f,
                "not a ballast checkpoint (the file does not start with the magic bytes BALLASTCKPT)"
            ),
            Self::Truncated {
                expected_bytes,
                found_bytes,
                ..
            } => write!(
                f,
                "truncated: the file has {found_bytes} bytes, its header needs {expected_bytes}"
            ),
            Self::FormatVersion {
                found, expected, ..
            } => write!(
                f,
                "checkpoint format version {found}, this build reads only version {expected}"
            ),
            Self::BallastVersion {
                found, expected, ..
            } => write!(
                f,
                "written by ballast {found}, this is ballast {expected}; resume it with ballast {found}"
            ),
            Self::Checksum {
                expected, found, ..
            } => write!(
                f,
                "corrupted: payload checksum {found:016x} does not match the header's {expected:016x}"
            ),
            Self::Decode { message, .. } => {
                write!(f, "payload is not a state of the expected type: {message}")
            }
            Self::Encode { message, .. } => write!(f, "cannot encode the state: {message}"),
        }
    }
}

impl std::error::Error for CheckpointError {}

/// FNV-1a, 64 bits.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

fn config() -> bincode::config::Configuration {
    bincode::config::standard()
}

/// Encode `state` as checkpoint bytes (header + payload).
pub fn encode_checkpoint<T: Serialize + ?Sized>(state: &T) -> Result<Vec<u8>, String> {
    let payload = bincode::serde::encode_to_vec(state, config()).map_err(|e| e.to_string())?;
    let version = BALLAST_VERSION.as_bytes();
    let mut out = Vec::with_capacity(payload.len() + 64);
    out.extend_from_slice(&CHECKPOINT_MAGIC);
    out.extend_from_slice(&CHECKPOINT_FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(version.len() as u16).to_le_bytes());
    out.extend_from_slice(version);
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&fnv1a64(&payload).to_le_bytes());
    out.extend_from_slice(&payload);
    Ok(out)
}

/// Write `state` to `path` as a checkpoint. The file is written under a temporary name and
/// renamed, so an interrupted write never replaces a good checkpoint with a partial one.
pub fn write_checkpoint<T: Serialize + ?Sized>(
    path: impl AsRef<Path>,
    state: &T,
) -> Result<(), CheckpointError> {
    let path = path.as_ref();
    let bytes = encode_checkpoint(state).map_err(|message| CheckpointError::Encode {
        path: path.to_path_buf(),
        message,
    })?;
    crate::error::write_atomically(path, &bytes).map_err(|e| CheckpointError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// A cursor over the header bytes that reports truncation instead of panicking.
struct Cursor<'a> {
    bytes: &'a [u8],
    pos: usize,
    path: &'a Path,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], CheckpointError> {
        let end = self.pos.saturating_add(n);
        if end > self.bytes.len() {
            return Err(CheckpointError::Truncated {
                path: self.path.to_path_buf(),
                expected_bytes: end as u64,
                found_bytes: self.bytes.len() as u64,
            });
        }
        let s = &self.bytes[self.pos..end];
        self.pos = end;
        Ok(s)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], CheckpointError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
}

/// Parse and check the header of checkpoint `bytes` (read from `path`); returns the header and
/// the payload.
pub fn parse_checkpoint<'a>(
    path: &Path,
    bytes: &'a [u8],
) -> Result<(CheckpointHeader, &'a [u8]), CheckpointError> {
    let p = || path.to_path_buf();
    let n = CHECKPOINT_MAGIC.len().min(bytes.len());
    if bytes[..n] != CHECKPOINT_MAGIC[..n] {
        return Err(CheckpointError::NotACheckpoint { path: p() });
    }
    let mut c = Cursor {
        bytes,
        pos: 0,
        path,
    };
    c.take(CHECKPOINT_MAGIC.len())?;
    let format_version = u32::from_le_bytes(c.array()?);
    if format_version != CHECKPOINT_FORMAT_VERSION {
        return Err(CheckpointError::FormatVersion {
            path: p(),
            found: format_version,
            expected: CHECKPOINT_FORMAT_VERSION,
        });
    }
    let vlen = u16::from_le_bytes(c.array()?) as usize;
    let ballast_version = String::from_utf8_lossy(c.take(vlen)?).into_owned();
    let payload_len = u64::from_le_bytes(c.array()?);
    let checksum = u64::from_le_bytes(c.array()?);
    let header = CheckpointHeader {
        format_version,
        ballast_version,
        payload_len,
        checksum,
    };
    let expected_bytes = (c.pos as u64).saturating_add(payload_len);
    if expected_bytes > bytes.len() as u64 {
        return Err(CheckpointError::Truncated {
            path: p(),
            expected_bytes,
            found_bytes: bytes.len() as u64,
        });
    }
    if expected_bytes < bytes.len() as u64 {
        return Err(CheckpointError::Decode {
            path: p(),
            message: format!(
                "{} bytes after the end of the payload",
                bytes.len() as u64 - expected_bytes
            ),
        });
    }
    Ok((header, &bytes[c.pos..]))
}

fn read_bytes(path: &Path) -> Result<Vec<u8>, CheckpointError> {
    std::fs::read(path).map_err(|e| CheckpointError::Io {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// Read only the header of the checkpoint at `path` (to show what it is, or to check it).
/// The format version is checked; the ballast version is returned, not checked.
pub fn read_checkpoint_header(path: impl AsRef<Path>) -> Result<CheckpointHeader, CheckpointError> {
    let path = path.as_ref();
    let bytes = read_bytes(path)?;
    parse_checkpoint(path, &bytes).map(|(h, _)| h)
}

/// Decode checkpoint `bytes` (read from `path`, which is only used in messages).
pub fn decode_checkpoint<T: DeserializeOwned>(
    path: &Path,
    bytes: &[u8],
) -> Result<T, CheckpointError> {
    let (header, payload) = parse_checkpoint(path, bytes)?;
    if header.ballast_version != BALLAST_VERSION {
        return Err(CheckpointError::BallastVersion {
            path: path.to_path_buf(),
            found: header.ballast_version,
            expected: BALLAST_VERSION.to_string(),
        });
    }
    let found = fnv1a64(payload);
    if found != header.checksum {
        return Err(CheckpointError::Checksum {
            path: path.to_path_buf(),
            expected: header.checksum,
            found,
        });
    }
    let (state, used) =
        bincode::serde::decode_from_slice::<T, _>(payload, config()).map_err(|e| {
            CheckpointError::Decode {
                path: path.to_path_buf(),
                message: e.to_string(),
            }
        })?;
    if used != payload.len() {
        return Err(CheckpointError::Decode {
            path: path.to_path_buf(),
            message: format!(
                "the state ends after {used} of {} payload bytes",
                payload.len()
            ),
        });
    }
    Ok(state)
}

/// Read the checkpoint at `path`. Refuses (never misreads) a file that is not a checkpoint, is
/// truncated or corrupted, or was written by another format or ballast version.
pub fn read_checkpoint<T: DeserializeOwned>(path: impl AsRef<Path>) -> Result<T, CheckpointError> {
    let path = path.as_ref();
    let bytes = read_bytes(path)?;
    decode_checkpoint(path, &bytes)
}
