//! A Cartesian chart with optional text.

use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::pe;

/// Line colours of figures with a line per run or group.
pub(crate) const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(127, 127, 127),
];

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

/// Draw line `k` of a figure with a line per run or group, in its colour, with a legend entry
/// `label` when there is text; returns the colour.
pub(crate) fn labelled_line<'a, DB: DrawingBackend + 'a>(
    c: &mut Chart<'a, DB>,
    k: usize,
    pts: impl IntoIterator<Item = (f64, f64)>,
    label: String,
    text: bool,
) -> Result<RGBColor, String> {
    let colour = COLOURS[k % COLOURS.len()];
    let line = c
        .draw_series(LineSeries::new(pts, colour.stroke_width(2)))
        .map_err(pe)?;
    if text {
        line.label(label).legend(move |(x, y)| {
            PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
        });
    }
    Ok(colour)
}

/// The legend of the labelled lines (drawn only with text).
pub(crate) fn legend<'a, DB: DrawingBackend + 'a>(
    c: &mut Chart<'a, DB>,
    text: bool,
    position: SeriesLabelPosition,
) -> Result<(), String> {
    if text {
        c.configure_series_labels()
            .position(position)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .draw()
            .map_err(pe)?;
    }
    Ok(())
}
