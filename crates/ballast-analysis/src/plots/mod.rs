//! Pictures, each written as SVG and PNG. Text (captions, axis labels) needs a TrueType font:
//! `BALLAST_FONT` names one, else DejaVu Sans is looked for in the usual Debian place; without
//! a font the pictures are drawn without text.

mod chart;
mod curves;
mod geogrid;
mod series;
mod state;

use std::path::Path;
use std::sync::OnceLock;

use ballast_core::DataError;
use plotters::coord::Shift;
use plotters::prelude::*;

pub use curves::{CurvesFigure, EnvelopeFigure, HistogramFigure, StressDilatancyFigure};
pub use geogrid::GeogridStrainFigure;
pub use series::SeriesFigure;
pub use state::{DepthFigure, DisplacementFigure, ForceChainFigure, RoseFigure};

/// Where DejaVu Sans is on Debian-like systems (`fonts-dejavu-core`).
pub const DEJAVU_SANS: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// Register a font for text once; false when none could be loaded.
pub fn text_available() -> bool {
    static OK: OnceLock<bool> = OnceLock::new();
    *OK.get_or_init(|| {
        let candidates = std::env::var("BALLAST_FONT")
            .ok()
            .into_iter()
            .chain([DEJAVU_SANS.to_string()]);
        for path in candidates {
            if let Ok(bytes) = std::fs::read(&path) {
                let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                    return true;
                }
            }
        }
        false
    })
}

/// A picture that can be drawn on any plotters backend.
pub trait Figure {
    /// Size in pixels.
    fn size(&self) -> (u32, u32) {
        (800, 600)
    }
    /// Draw on `area`; `text` says whether captions and labels may be drawn.
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String>;
}

/// Plotters error to text.
pub(crate) fn pe<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Write `<stem>.svg` and `<stem>.png`.
pub fn save(figure: &impl Figure, stem: &Path, text: bool) -> Result<(), DataError> {
    let size = figure.size();
    let svg = stem.with_extension("svg");
    let png = stem.with_extension("png");
    {
        let root = SVGBackend::new(&svg, size).into_drawing_area();
        root.fill(&WHITE)
            .map_err(pe)
            .and_then(|_| figure.draw(&root, text))
            .and_then(|_| root.present().map_err(pe))
            .map_err(|e| DataError::in_file(&svg, e))?;
    }
    let root = BitMapBackend::new(&png, size).into_drawing_area();
    root.fill(&WHITE)
        .map_err(pe)
        .and_then(|_| figure.draw(&root, text))
        .and_then(|_| root.present().map_err(pe))
        .map_err(|e| DataError::in_file(&png, e))
}
