//! Progress bar with ETA, and a Ctrl-C flag so long runs stop cleanly and keep their outputs.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use indicatif::{ProgressBar, ProgressStyle};

/// Set when the user presses Ctrl-C; the run loop checks it between steps.
#[derive(Clone)]
pub struct StopFlag(Arc<AtomicBool>);

static INSTALLED: std::sync::OnceLock<StopFlag> = std::sync::OnceLock::new();

impl StopFlag {
    /// Install the Ctrl-C handler once per process and return the flag.
    pub fn install() -> Self {
        INSTALLED
            .get_or_init(|| {
                let flag = Arc::new(AtomicBool::new(false));
                let f = flag.clone();
                // Without a terminal there may be no handler to set; the run still works.
                let _ = ctrlc::set_handler(move || f.store(true, Ordering::SeqCst));
                StopFlag(flag)
            })
            .clone()
    }
    /// Whether a stop was asked for.
    pub fn requested(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

/// A progress bar (hidden when stderr is not a terminal).
pub struct Progress(ProgressBar);

impl Progress {
    /// A bar of `total` steps.
    pub fn new(total: u64, label: &str) -> Self {
        let bar = ProgressBar::new(total);
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix} [{bar:40}] {pos}/{len} steps, {elapsed} elapsed, ETA {eta} {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_prefix(label.to_string());
        Self(bar)
    }
    /// Move to `pos`.
    pub fn set(&self, pos: u64) {
        self.0.set_position(pos);
    }
    /// Change the total.
    pub fn set_length(&self, total: u64) {
        self.0.set_length(total);
    }
    /// Show a message after the bar.
    pub fn message(&self, msg: String) {
        self.0.set_message(msg);
    }
    /// Clear the bar.
    pub fn finish(&self) {
        self.0.finish_and_clear();
    }
}
