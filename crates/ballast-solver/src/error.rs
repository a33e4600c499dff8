//! Errors: bad set-up (naming the field) and instability (saying what and where).

use std::fmt;

/// Why the solver refused to build or stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum SolverError {
    /// The set-up is invalid; the message names the field.
    Setup(String),
    /// The requested time step exceeds the critical step.
    TimeStepTooLarge {
        /// Requested step, s.
        requested_s: f64,
        /// Critical step estimate, s.
        critical_s: f64,
    },
    /// The run went unstable at `step`.
    Unstable {
        /// Step number.
        step: u64,
        /// Simulated time, s.
        time_s: f64,
        /// What and where.
        message: String,
    },
}

impl fmt::Display for SolverError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolverError::Setup(m) => write!(f, "{m}"),
            SolverError::TimeStepTooLarge {
                requested_s,
                critical_s,
            } => write!(
                f,
                "time_step_s = {requested_s:e} s is above the critical time step {critical_s:e} s \
                 (use time_step_s ≤ {critical_s:e}, or safety_factor = 0.2)"
            ),
            SolverError::Unstable {
                step,
                time_s,
                message,
            } => {
                write!(
                    f,
                    "run unstable at step {step} (t = {time_s:e} s): {message}"
                )
            }
        }
    }
}

impl std::error::Error for SolverError {}
