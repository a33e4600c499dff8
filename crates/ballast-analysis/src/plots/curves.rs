//! Pictures of curves and distributions: histogram, stress–dilatancy, strength envelope, the
//! curves of several runs.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::chart::{chart, labelled_line, legend, span, Axes};
use super::{pe, Figure};
use crate::curves::CurveAnalysis;
use crate::envelope::StrengthEnvelope;
use crate::kinematics::HistogramBin;
use ballast_core::CurvePoint;

/// A histogram (e.g. of particle rotations).
pub struct HistogramFigure<'a> {
    /// Bins.
    pub bins: &'a [HistogramBin],
    /// Caption.
    pub caption: &'a str,
    /// Words of the x axis.
    pub x_label: &'a str,
}

impl Figure for HistogramFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String> {
        let lo = self.bins.first().map_or(0.0, |b| b.from);
        let hi = self.bins.last().map_or(1.0, |b| b.to);
        let top = self.bins.iter().map(|b| b.count).max().unwrap_or(1) as f64;
        let mut c = chart(
            area,
            text,
            &Axes {
                caption: self.caption,
                x: (lo, hi),
                y: (0.0, top * 1.05 + 1e-9),
                x_label: self.x_label,
                y_label: "bodies",
            },
        )?;
        c.draw_series(self.bins.iter().map(|b| {
            Rectangle::new(
                [(b.from, 0.0), (b.to, b.count as f64)],
                RGBColor(120, 160, 210).filled(),
            )
        }))
        .map_err(pe)?;
        Ok(())
    }
}

/// Stress ratio against dilatancy ratio with its second-order fit.
pub struct StressDilatancyFigure<'a> {
    /// Analysis of the curve.
    pub curve: &'a CurveAnalysis,
}

impl Figure for StressDilatancyFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String> {
        let pts: Vec<(f64, f64)> = self
            .curve
            .stress_dilatancy
            .iter()
            .map(|d| (d.dilatancy_ratio, d.stress_ratio))
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let (x0, x1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.0), a.1.max(p.0))
        });
        let (y0, y1) = pts.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |a, p| {
            (a.0.min(p.1), a.1.max(p.1))
        });
        let mut c = chart(
            area,
            text,
            &Axes {
                caption: "Stress–dilatancy",
                x: span(x0, x1),
                y: span(y0, y1),
                x_label: "dilatancy ratio 1 − dεv/dεs",
                y_label: "stress ratio τ/σn",
            },
        )?;
        c.draw_series(pts.iter().map(|&p| Circle::new(p, 3, BLUE.filled())))
            .map_err(pe)?;
        if let (Some(f), true) = (&self.curve.stress_dilatancy_fit, x1 > x0) {
            let line = (0..=100).map(|k| {
                let x = x0 + (x1 - x0) * k as f64 / 100.0;
                (x, f.eval(x))
            });
            c.draw_series(LineSeries::new(line, RED.stroke_width(2)))
                .map_err(pe)?;
        }
        Ok(())
    }
}

/// Normalised peak strength of several runs with the power-law envelope.
pub struct EnvelopeFigure<'a> {
    /// The envelope.
    pub envelope: &'a StrengthEnvelope,
}

impl Figure for EnvelopeFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String> {
        let e = self.envelope;
        let pts: Vec<(f64, f64)> = e
            .points
            .iter()
            .map(|p| {
                (
                    p.normal_stress_pa / e.sigma_c_pa,
                    p.peak_shear_stress_pa / e.sigma_c_pa,
                )
            })
            .collect();
        let x1 = pts.iter().map(|p| p.0).fold(0.0, f64::max);
        let y1 = pts.iter().map(|p| p.1).fold(0.0, f64::max);
        let mut c = chart(
            area,
            text,
            &Axes {
                caption: "Strength envelope τp/σc = a(σn/σc)^b",
                x: span(0.0, x1),
                y: span(0.0, y1),
                x_label: "σn/σc",
                y_label: "τp/σc",
            },
        )?;
        c.draw_series(pts.iter().map(|&p| Circle::new(p, 4, BLUE.filled())))
            .map_err(pe)?;
        let line = (1..=100).map(|k| {
            let x = x1 * 1.05 * k as f64 / 100.0;
            (x, e.a * x.powf(e.b))
        });
        c.draw_series(LineSeries::new(line, RED.stroke_width(2)))
            .map_err(pe)?;
        Ok(())
    }
}

/// The curves of one or several runs on common axes: shear stress and vertical strain
/// (+ dilation) against shear strain, a line per run (a run's `curve.svg`; the runs of a
/// strength envelope, one specimen at several normal stresses).
pub struct CurvesFigure<'a> {
    /// A label and the curve of each run.
    pub runs: Vec<(&'a str, &'a [CurvePoint])>,
}

impl CurvesFigure<'_> {
    fn panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
        caption: &str,
        y_label: &str,
        value: fn(&CurvePoint) -> f64,
    ) -> Result<(), String> {
        let all = || self.runs.iter().flat_map(|(_, c)| c.iter());
        let x1 = all().map(|p| p.shear_strain_percent).fold(0.0, f64::max);
        let (y0, y1) = all()
            .map(value)
            .fold((0.0f64, 0.0f64), |(lo, hi), y| (lo.min(y), hi.max(y)));
        let mut c = chart(
            area,
            text,
            &Axes {
                caption,
                x: span(0.0, x1),
                y: span(y0, y1),
                x_label: "shear strain (%)",
                y_label,
            },
        )?;
        for (k, (label, curve)) in self.runs.iter().enumerate() {
            let pts = curve.iter().map(|p| (p.shear_strain_percent, value(p)));
            labelled_line(&mut c, k, pts, label.to_string(), text)?;
        }
        legend(&mut c, text, SeriesLabelPosition::UpperLeft)?;
        Ok(())
    }
}

impl Figure for CurvesFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 500)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String> {
        let panels = area.split_evenly((1, 2));
        self.panel(&panels[0], text, "Shear stress", "τ (kPa)", |p| {
            p.shear_stress_kpa
        })?;
        self.panel(
            &panels[1],
            text,
            "Vertical strain (+ dilation)",
            "vertical strain (%)",
            |p| p.vertical_strain_percent,
        )
    }
}
