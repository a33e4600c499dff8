//! # ballast-analysis
//!
//! Curves, micromechanics and fits of saved states. Fed only by `ballast-core` snapshots
//! (`bodies.csv`, `contacts.csv`, `curve.csv`), never by the solver, so research code can feed
//! it its own data. Frame: x = shear direction, z = up.
//!
//! The small public surface:
//! - [`read_state`] / [`State`]: a state directory; [`micromechanics()`] → [`Micromechanics`]
//!   (contact counts, CN, mechanical CN, fabric and force tensors, β1, Rothenburg–Bathurst fits,
//!   stress–force–fabric check, polar histogram, depth profile);
//! - [`rotation_stats`], [`vertical_section`], [`shear_band`]: kinematics between two states;
//! - [`analyze_curve`] → [`CurveAnalysis`] (peak, residual, dilatancy, stress–dilatancy fit);
//!   [`fit_envelope`] → [`StrengthEnvelope`] (τp/σc = a(σn/σc)^b);
//! - [`read_series`] / [`group_series`]: runs that differ in VCI (or σn, or a grid) side by side;
//! - [`compare_runs`] → [`ComparedRun`]: runs of one test side by side (rate, time step, seed),
//!   peaks and [`band_means`] with their differences from the first run;
//! - [`analyze_path`], [`analyze_envelope`], [`analyze_series`] and [`analyze_compare`]: what
//!   `shear analyze` writes (JSON, CSV, SVG, PNG).
//!
//! Lower-level pieces (fits, tensors, histograms, pictures) are public in their modules.

pub mod compare;
pub mod curves;
pub mod depth;
pub mod envelope;
pub mod fit;
pub mod kinematics;
pub mod micromechanics;
pub mod network;
pub mod plots;
pub mod polar;
pub mod report;
pub mod rothenburg_bathurst;
pub mod series;
pub mod state;
pub mod stress;
pub mod tensors;

pub use compare::{band_means, compare_runs, ComparedBand, ComparedRun};
pub use curves::{analyze_curve, CurveAnalysis, CurveOptions};
pub use envelope::{fit_envelope, StrengthEnvelope, DEFAULT_SIGMA_C_PA};
pub use kinematics::{rotation_stats, shear_band, vertical_section, RotationStats, ShearBand};
pub use micromechanics::{micromechanics, Micromechanics, MicromechanicsOptions};
pub use report::{analyze_compare, analyze_envelope, analyze_path, analyze_series, AnalyzeOptions};
pub use series::{group_series, read_series, SeriesGroup, SeriesRun};
pub use state::{read_state, State};
