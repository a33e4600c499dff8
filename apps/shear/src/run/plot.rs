//! `curve.svg`: shear stress and vertical strain against shear strain, one panel each.

use std::path::Path;

use ballast_analysis::plots::{save, text_available, Figure};
use ballast_core::CurvePoint;
use plotters::coord::Shift;
use plotters::prelude::*;

struct CurveFigure<'a> {
    curve: &'a [CurvePoint],
    caption: &'a str,
}

fn span(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |a, x| {
        (a.0.min(x), a.1.max(x))
    });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-9);
    (lo - pad, hi + pad)
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: bool,
    caption: &str,
    y_label: &str,
    pts: Vec<(f64, f64)>,
    color: RGBColor,
) -> Result<(), String> {
    let pe = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (x0, x1) = span(pts.iter().map(|p| p.0));
    let (y0, y1) = span(pts.iter().map(|p| p.1).chain([0.0]));
    let mut b = ChartBuilder::on(area);
    b.margin(12);
    if text {
        b.caption(caption, ("sans-serif", 18))
            .x_label_area_size(40)
            .y_label_area_size(60);
    }
    let mut c = b.build_cartesian_2d(x0.min(0.0)..x1, y0..y1).map_err(pe)?;
    let mut mesh = c.configure_mesh();
    if text {
        mesh.x_desc("shear strain (%)").y_desc(y_label);
    } else {
        mesh.disable_x_mesh().disable_y_mesh();
    }
    mesh.draw().map_err(pe)?;
    c.draw_series(LineSeries::new(pts, color.stroke_width(2)))
        .map_err(pe)?;
    Ok(())
}

impl Figure for CurveFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1000, 450)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String> {
        let panels = area.split_evenly((1, 2));
        let tau = self
            .curve
            .iter()
            .map(|p| (p.shear_strain_percent, p.shear_stress_kpa))
            .collect();
        let ev = self
            .curve
            .iter()
            .map(|p| (p.shear_strain_percent, p.vertical_strain_percent))
            .collect();
        let cap = format!("{}: shear stress", self.caption);
        panel(
            &panels[0],
            text,
            &cap,
            "shear stress (kPa)",
            tau,
            RGBColor(30, 90, 170),
        )?;
        let cap = format!("{}: vertical strain (+ dilation)", self.caption);
        panel(
            &panels[1],
            text,
            &cap,
            "vertical strain (%)",
            ev,
            RGBColor(190, 70, 40),
        )
    }
}

/// Write `<dir>/curve.svg` (and `.png`).
pub fn write_curve_picture(dir: &Path, curve: &[CurvePoint], caption: &str) -> Result<(), String> {
    let fig = CurveFigure { curve, caption };
    save(&fig, &dir.join("curve"), text_available()).map_err(|e| e.to_string())
}
