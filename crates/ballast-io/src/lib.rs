//! # ballast-io
//!
//! Outputs of a run, independent of the solver that makes them: what is written is a [`Frame`]
//! (spheres, contacts, walls and named scalars), a serde state, or CSV rows.
//!
//! - [`frame`]: [`Frame`] — one picture of the simulation; `Frame::new`, `clear`,
//!   `set_scalar`, `scalar`.
//! - [`mcap`]: [`McapRecorder`] — a Foxglove-ready MCAP recording: `create(path)`,
//!   `create_with(path, McapOptions)`, `write_metadata(name, &map)`,
//!   `write_frame(&Frame)`, `finish()` (also on drop). Topic `/scene` (protobuf
//!   `foxglove.SceneUpdate`: spheres, force chains, walls) and `/curve` (JSON scalars).
//! - [`vtk`]: [`VtkWriter`] — ParaView `.vtp` files per frame and `.pvd` series:
//!   `new(dir)`, `write_frame(&Frame)`, `finish()`.
//! - [`checkpoint`]: [`write_checkpoint`], [`read_checkpoint`], [`read_checkpoint_header`] —
//!   bincode 2 state files with magic, format version, ballast version, length and checksum;
//!   errors are [`CheckpointError`].
//! - [`csv_sink`]: [`CsvSink`] — a CSV file with a header, rows buffered and flushed per batch
//!   (`create`, `append`, `row`, `row_f64`, `flush`).
//! - [`error`]: [`OutputError`] — an output file could not be written (names the file).
//!
//! The file formats and the schema of every recorded channel are described in
//! `docs/recording.md`. Nothing here installs signal handlers: on Ctrl-C the application stops
//! its loop and calls `finish` (or drops the writers).

pub mod checkpoint;
pub mod csv_sink;
pub mod error;
pub mod frame;
mod geometry;
pub mod mcap;
pub mod vtk;

pub use checkpoint::{
    read_checkpoint, read_checkpoint_header, write_checkpoint, CheckpointError, CheckpointHeader,
};
pub use csv_sink::{CsvField, CsvSink};
pub use error::OutputError;
pub use frame::Frame;
pub use mcap::{McapOptions, McapRecorder};
pub use vtk::VtkWriter;
