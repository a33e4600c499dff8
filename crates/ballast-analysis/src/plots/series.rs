//! A series of runs by VCI: peak shear stress and largest contact force, a line per fouling
//! model and normal stress.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::chart::{chart, span, Axes};
use super::{pe, Figure};
use crate::series::{SeriesGroup, SeriesRun};

/// Peak shear stress and largest contact force against VCI.
pub struct SeriesFigure<'a> {
    /// The runs.
    pub runs: &'a [SeriesRun],
    /// Their lines.
    pub groups: &'a [SeriesGroup],
}

const COLOURS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(127, 127, 127),
];

impl SeriesFigure<'_> {
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
        caption: &str,
        y_label: &str,
        value: &dyn Fn(&SeriesRun) -> f64,
    ) -> Result<(), String> {
        let x1 = self.runs.iter().map(|r| r.vci_percent).fold(0.0, f64::max);
        let y1 = self.runs.iter().map(value).fold(0.0, f64::max);
        let mut c = chart(
            area,
            text,
            &Axes {
                caption,
                x: span(0.0, x1.max(10.0)),
                y: span(0.0, y1),
                x_label: "VCI (%)",
                y_label,
            },
        )?;
        for (k, g) in self.groups.iter().enumerate() {
            let colour = COLOURS[k % COLOURS.len()];
            let pts: Vec<(f64, f64)> = g
                .runs
                .iter()
                .map(|&i| (self.runs[i].vci_percent, value(&self.runs[i])))
                .collect();
            let line = c
                .draw_series(LineSeries::new(pts.clone(), colour.stroke_width(2)))
                .map_err(pe)?;
            if text {
                line.label(format!("{} {:.0} kPa", g.fouling, g.normal_stress_kpa))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
            }
            c.draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                .map_err(pe)?;
        }
        if text {
            c.configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(pe)?;
        }
        Ok(())
    }
}

impl Figure for SeriesFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 500)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String> {
        let panels = area.split_evenly((1, 2));
        self.panel(&panels[0], text, "Peak shear stress", "τp (kPa)", &|r| {
            r.peak_shear_stress_kpa
        })?;
        self.panel(
            &panels[1],
            text,
            "Largest contact force",
            "max contact force (N)",
            &|r| r.max_contact_force_n,
        )
    }
}
