//! The strain field of a geogrid in the shear direction: every rib segment drawn between its
//! junctions, x-ribs coloured by their strain (blue compression, white none, red tension,
//! symmetric about zero), y-ribs in grey, with a colour bar.

use ballast_core::GridSegmentRecord;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::chart::{chart, span, Axes};
use super::{pe, Figure};

/// The strain of a geogrid's ribs (rows of `geogrid_strain.csv`).
pub struct GeogridStrainFigure<'a> {
    /// Segments with their current junction positions and strains.
    pub segments: &'a [GridSegmentRecord],
}

/// Blue → white → red for t in [−1, 1].
fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let (lo, hi) = if t < 0.0 {
        ((255.0 * (1.0 + t)) as u8, 255u8)
    } else {
        (255u8, (255.0 * (1.0 - t)) as u8)
    };
    if t < 0.0 {
        RGBColor(lo, lo, hi)
    } else {
        RGBColor(lo, hi, hi)
    }
}

impl GeogridStrainFigure<'_> {
    /// Largest |strain in the shear direction| on an x-rib, % (the colour scale).
    pub fn scale_percent(&self) -> f64 {
        self.segments
            .iter()
            .filter(|s| s.along_x)
            .map(|s| (s.strain_x * 100.0).abs())
            .fold(0.0, f64::max)
    }
}

impl Figure for GeogridStrainFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (760, 640)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String> {
        let (plot, bar) = area.split_horizontally(640);
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for s in self.segments {
            for p in [s.start_m, s.end_m] {
                x0 = x0.min(p[0] * 1e3);
                x1 = x1.max(p[0] * 1e3);
                y0 = y0.min(p[1] * 1e3);
                y1 = y1.max(p[1] * 1e3);
            }
        }
        let (x, y) = (span(x0, x1), span(y0, y1));
        let scale = self.scale_percent().max(1e-12);
        let caption = format!(
            "Geogrid strain in the shear direction (x-ribs), max |ε| {:.3} %",
            self.scale_percent()
        );
        let mut c = chart(
            &plot,
            text,
            &Axes {
                caption: &caption,
                x,
                y,
                x_label: "x (shear direction), mm",
                y_label: "y, mm",
            },
        )?;
        let line = |s: &GridSegmentRecord| {
            vec![
                (s.start_m[0] * 1e3, s.start_m[1] * 1e3),
                (s.end_m[0] * 1e3, s.end_m[1] * 1e3),
            ]
        };
        c.draw_series(
            self.segments
                .iter()
                .filter(|s| !s.along_x)
                .map(|s| PathElement::new(line(s), RGBColor(170, 170, 170).stroke_width(3))),
        )
        .map_err(pe)?;
        c.draw_series(self.segments.iter().filter(|s| s.along_x).map(|s| {
            let col = diverging(s.strain_x * 100.0 / scale);
            PathElement::new(line(s), col.stroke_width(7))
        }))
        .map_err(pe)?;
        // Outline the x-ribs so white (no strain) stays visible.
        c.draw_series(
            self.segments
                .iter()
                .filter(|s| s.along_x)
                .map(|s| PathElement::new(line(s), BLACK.mix(0.25).stroke_width(1))),
        )
        .map_err(pe)?;
        // Colour bar: −scale … +scale, %.
        let mut b = ChartBuilder::on(&bar);
        b.margin(15).margin_top(50).margin_bottom(50);
        if text {
            b.y_label_area_size(60);
        }
        let mut cb = b.build_cartesian_2d(0.0..1.0, -scale..scale).map_err(pe)?;
        if text {
            cb.configure_mesh()
                .disable_x_mesh()
                .disable_x_axis()
                .y_desc("strain, %")
                .label_style(("sans-serif", 14))
                .draw()
                .map_err(pe)?;
        }
        let n = 64;
        cb.draw_series((0..n).map(|k| {
            let (a, z) = (
                -scale + 2.0 * scale * k as f64 / n as f64,
                -scale + 2.0 * scale * (k + 1) as f64 / n as f64,
            );
            Rectangle::new(
                [(0.0, a), (1.0, z)],
                diverging(0.5 * (a + z) / scale).filled(),
            )
        }))
        .map_err(pe)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_run_blue_white_red() {
        assert_eq!(diverging(-1.0), RGBColor(0, 0, 255));
        assert_eq!(diverging(0.0), RGBColor(255, 255, 255));
        assert_eq!(diverging(1.0), RGBColor(255, 0, 0));
        assert_eq!(diverging(7.0), RGBColor(255, 0, 0), "clamped");
    }

    #[test]
    fn figure_is_written_with_one_coloured_line_per_x_rib_segment() {
        let seg = |k: usize, along_x: bool, e: f64| GridSegmentRecord {
            segment: k,
            along_x,
            start_m: [0.044 * k as f64, 0.0],
            end_m: if along_x {
                [0.044 * (k + 1) as f64, 0.0]
            } else {
                [0.044 * k as f64, 0.044]
            },
            axial_strain: e,
            strain_x: e,
        };
        let segments = vec![
            seg(0, true, 0.012),
            seg(1, true, -0.006),
            seg(2, false, 0.0),
        ];
        let fig = GeogridStrainFigure {
            segments: &segments,
        };
        assert!((fig.scale_percent() - 1.2).abs() < 1e-12);
        let dir = std::env::temp_dir().join(format!("ballast-gridfig-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let stem = dir.join("geogrid_strain");
        super::super::save(&fig, &stem, false).unwrap();
        let svg = std::fs::read_to_string(stem.with_extension("svg")).unwrap();
        // The most stretched segment is drawn full red, the compressed one half blue.
        assert!(svg.contains("#FF0000"), "no red segment");
        assert!(svg.contains("#7F7FFF"), "no half-blue segment");
        assert!(stem.with_extension("png").exists());
    }
}
