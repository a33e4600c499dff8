//! A series of runs by VCI: peak shear stress and largest contact force, a line per fouling
//! model and normal stress.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::chart::{chart, labelled_line, legend, span, Axes};
use super::{pe, Figure};
use crate::series::{SeriesGroup, SeriesRun};

/// Peak shear stress and largest contact force against VCI.
pub struct SeriesFigure<'a> {
    /// The runs.
    pub runs: &'a [SeriesRun],
    /// Their lines.
    pub groups: &'a [SeriesGroup],
}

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
            let pts: Vec<(f64, f64)> = g
                .runs
                .iter()
                .map(|&i| (self.runs[i].vci_percent, value(&self.runs[i])))
                .collect();
            let label = match g.fines_variant.as_str() {
                "" => format!("{} {:.0} kPa", g.fouling, g.normal_stress_kpa),
                v => format!("{} ({v}) {:.0} kPa", g.fouling, g.normal_stress_kpa),
            };
            let colour = labelled_line(&mut c, k, pts.clone(), label, text)?;
            c.draw_series(pts.iter().map(|&p| Circle::new(p, 4, colour.filled())))
                .map_err(pe)?;
        }
        legend(&mut c, text, SeriesLabelPosition::UpperRight)?;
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
