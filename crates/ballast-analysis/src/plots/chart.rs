//! A Cartesian chart with optional text.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::pe;

pub(crate) type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Axis ranges and words of a chart.
pub(crate) struct Axes<'s> {
    pub caption: &'s str,
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub x_label: &'s str,
    pub y_label: &'s str,
}

/// A range that is never empty.
pub(crate) fn span(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = if lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    if hi - lo > 1e-300 {
        let pad = 0.05 * (hi - lo);
        (lo - pad, hi + pad)
    } else {
        (lo - 0.5 - lo.abs() * 0.1, hi + 0.5 + hi.abs() * 0.1)
    }
}

/// Build the chart and draw its mesh (labels only with `text`).
pub(crate) fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    text: bool,
    axes: &Axes<'_>,
) -> Result<Chart<'a, DB>, String> {
    let mut b = ChartBuilder::on(area);
    b.margin(15);
    if text {
        b.caption(axes.caption, ("sans-serif", 20))
            .x_label_area_size(40)
            .y_label_area_size(60);
    }
    let mut c = b
        .build_cartesian_2d(axes.x.0..axes.x.1, axes.y.0..axes.y.1)
        .map_err(pe)?;
    if text {
        c.configure_mesh()
            .x_desc(axes.x_label)
            .y_desc(axes.y_label)
            .label_style(("sans-serif", 14))
            .draw()
            .map_err(pe)?;
    } else {
        let (x, y) = (axes.x, axes.y);
        c.draw_series(std::iter::once(PathElement::new(
            vec![(x.0, y.0), (x.1, y.0), (x.1, y.1), (x.0, y.1), (x.0, y.0)],
            BLACK.stroke_width(1),
        )))
        .map_err(pe)?;
    }
    Ok(c)
}
