//! Pictures of one state: polar rose, force chains, depth profile, displacement arrows.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::chart::{chart, span, Axes};
use super::{pe, Figure};
use crate::depth::DepthBin;
use crate::kinematics::SectionPoint;
use crate::polar::PolarHistogram;
use crate::rothenburg_bathurst::OrientationFit;
use crate::state::State;

/// Polar rose of contact orientations (x–z plane, both halves) with the fitted E(θ).
pub struct RoseFigure<'a> {
    /// The histogram.
    pub histogram: &'a PolarHistogram,
    /// Its Rothenburg–Bathurst fit.
    pub fit: Option<OrientationFit>,
}

impl Figure for RoseFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (640, 640)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String> {
        let e_fit = |t: f64| {
            self.fit.map_or(0.0, |f| {
                (1.0 + f.a * (2.0 * (t - f.theta_r_deg.to_radians())).cos()) / std::f64::consts::TAU
            })
        };
        let tau = std::f64::consts::TAU;
        let rmax = self
            .histogram
            .bins
            .iter()
            .map(|b| b.density_per_rad)
            .chain((0..360).map(|k| e_fit(k as f64 * tau / 360.0)))
            .fold(1e-12, f64::max)
            * 1.1;
        let mut c = chart(
            area,
            text,
            &Axes {
                caption: "Contact orientation E(θ), x–z plane",
                x: (-rmax, rmax),
                y: (-rmax, rmax),
                x_label: "x (shear direction), 1/rad",
                y_label: "z (up), 1/rad",
            },
        )?;
        let mut wedges = Vec::new();
        for b in &self.histogram.bins {
            for half in [0.0, 180.0] {
                let (lo, hi) = (
                    (b.from_deg + half).to_radians(),
                    (b.to_deg + half).to_radians(),
                );
                let r = b.density_per_rad;
                let mut pts = vec![(0.0, 0.0)];
                for k in 0..=8 {
                    let t = lo + (hi - lo) * k as f64 / 8.0;
                    pts.push((r * t.cos(), r * t.sin()));
                }
                wedges.push(Polygon::new(pts, RGBColor(120, 160, 210).filled()));
            }
        }
        c.draw_series(wedges).map_err(pe)?;
        if self.fit.is_some() {
            let line: Vec<(f64, f64)> = (0..=360)
                .map(|k| {
                    let t = k as f64 * tau / 360.0;
                    let r = e_fit(t);
                    (r * t.cos(), r * t.sin())
                })
                .collect();
            c.draw_series(LineSeries::new(line, RED.stroke_width(2)))
                .map_err(pe)?;
        }
        Ok(())
    }
}

/// A force-chain bar: force, N, and its two ends in the x–z plane, m.
type Bar = (f64, (f64, f64), (f64, f64));

/// Force chains: body–body contacts drawn in the x–z plane as bars between body centres,
/// width proportional to the contact force.
pub struct ForceChainFigure<'a> {
    /// The state.
    pub state: &'a State,
    /// Draw only contacts whose force exceeds the mean.
    pub above_mean_only: bool,
}

impl Figure for ForceChainFigure<'_> {
    fn size(&self) -> (u32, u32) {
        let (x, z) = extent(self.state);
        let ratio = ((z.1 - z.0) / (x.1 - x.0).max(1e-12)).clamp(0.3, 2.0);
        (900, (900.0 * ratio) as u32 + 60)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String> {
        let (x, z) = extent(self.state);
        let mut bars: Vec<Bar> = self
            .state
            .body_contacts()
            .filter_map(|c| {
                let a = self.state.body(c.i)?.position_m;
                let b = self.state.body(c.j?)?.position_m;
                Some((c.force_n().norm(), (a.x, a.z), (b.x, b.z)))
            })
            .collect();
        let mean = bars.iter().map(|b| b.0).sum::<f64>() / bars.len().max(1) as f64;
        if self.above_mean_only {
            bars.retain(|b| b.0 > mean);
        }
        bars.sort_by(|a, b| a.0.total_cmp(&b.0));
        let fmax = bars.last().map_or(1.0, |b| b.0).max(1e-300);
        let wmax = 0.012 * (x.1 - x.0).max(z.1 - z.0);
        let caption = if self.above_mean_only {
            "Force chains (forces above the mean), x–z projection"
        } else {
            "Force chains, x–z projection"
        };
        let mut c = chart(
            area,
            text,
            &Axes {
                caption,
                x,
                y: z,
                x_label: "x, m",
                y_label: "z, m",
            },
        )?;
        c.draw_series(bars.iter().filter_map(|&(f, a, b)| {
            let (dx, dz) = (b.0 - a.0, b.1 - a.1);
            let len = dx.hypot(dz);
            if len <= 0.0 {
                return None;
            }
            let h = 0.5 * wmax * f / fmax;
            let (px, pz) = (-dz / len * h, dx / len * h);
            let t = f / fmax;
            let colour = RGBColor(
                (60.0 + 195.0 * t) as u8,
                (90.0 * (1.0 - t)) as u8,
                (200.0 * (1.0 - t)) as u8,
            );
            Some(Polygon::new(
                vec![
                    (a.0 + px, a.1 + pz),
                    (b.0 + px, b.1 + pz),
                    (b.0 - px, b.1 - pz),
                    (a.0 - px, a.1 - pz),
                ],
                colour.filled(),
            ))
        }))
        .map_err(pe)?;
        Ok(())
    }
}

fn extent(state: &State) -> ((f64, f64), (f64, f64)) {
    let mut x = (f64::INFINITY, f64::NEG_INFINITY);
    let mut z = x;
    for b in &state.bodies {
        x = (x.0.min(b.position_m.x), x.1.max(b.position_m.x));
        z = (z.0.min(b.position_m.z), z.1.max(b.position_m.z));
    }
    (span(x.0, x.1), span(z.0, z.1))
}

/// Mean contact force against depth.
pub struct DepthFigure<'a> {
    /// The profile.
    pub profile: &'a [DepthBin],
}

impl Figure for DepthFigure<'_> {
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String> {
        let pts: Vec<(f64, f64)> = self
            .profile
            .iter()
            .filter(|b| b.contacts > 0)
            .map(|b| (b.mean_force_n, -0.5 * (b.depth_from_m + b.depth_to_m) * 1e3))
            .collect();
        let fmax = pts.iter().map(|p| p.0).fold(0.0, f64::max);
        let dmin = pts.iter().map(|p| p.1).fold(0.0, f64::min);
        let mut c = chart(
            area,
            text,
            &Axes {
                caption: "Mean contact force against depth",
                x: span(0.0, fmax),
                y: span(dmin, 0.0),
                x_label: "mean contact force, N",
                y_label: "−depth below the top, mm",
            },
        )?;
        c.draw_series(LineSeries::new(pts.clone(), BLUE.stroke_width(2)))
            .map_err(pe)?;
        c.draw_series(pts.into_iter().map(|p| Circle::new(p, 3, BLUE.filled())))
            .map_err(pe)?;
        Ok(())
    }
}

/// Arrows of the displacement (or velocity) of the ballast in a vertical section.
pub struct DisplacementFigure<'a> {
    /// The section.
    pub section: &'a [SectionPoint],
    /// Draw velocities instead of displacements.
    pub velocity: bool,
}

impl Figure for DisplacementFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 700)
    }
    fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        text: bool,
    ) -> Result<(), String> {
        let vec_of = |p: &SectionPoint| {
            if self.velocity {
                (p.vx_m_s, p.vz_m_s)
            } else {
                (p.ux_m, p.uz_m)
            }
        };
        let mut x = (f64::INFINITY, f64::NEG_INFINITY);
        let mut z = x;
        for p in self.section {
            x = (x.0.min(p.x_m), x.1.max(p.x_m));
            z = (z.0.min(p.z_m), z.1.max(p.z_m));
        }
        let (x, z) = (span(x.0, x.1), span(z.0, z.1));
        let umax = self
            .section
            .iter()
            .map(|p| {
                let (a, b) = vec_of(p);
                a.hypot(b)
            })
            .fold(0.0, f64::max);
        let scale = if umax > 0.0 {
            0.06 * (x.1 - x.0) / umax
        } else {
            0.0
        };
        let caption = if self.velocity {
            "Velocity of the ballast, vertical section"
        } else {
            "Displacement of the ballast, vertical section"
        };
        let mut c = chart(
            area,
            text,
            &Axes {
                caption,
                x,
                y: z,
                x_label: "x, m",
                y_label: "z, m",
            },
        )?;
        c.draw_series(
            self.section
                .iter()
                .map(|p| Circle::new((p.x_m, p.z_m), 2, BLACK.filled())),
        )
        .map_err(pe)?;
        c.draw_series(self.section.iter().flat_map(|p| {
            let (u, w) = vec_of(p);
            let tip = (p.x_m + scale * u, p.z_m + scale * w);
            let len = (scale * u).hypot(scale * w);
            let mut lines = vec![PathElement::new(
                vec![(p.x_m, p.z_m), tip],
                BLUE.stroke_width(1),
            )];
            if len > 0.0 {
                let (dx, dz) = (scale * u / len, scale * w / len);
                let h = 0.3 * len;
                for s in [1.0, -1.0] {
                    let back = (
                        tip.0 - h * (dx * 0.87 - s * dz * 0.5),
                        tip.1 - h * (dz * 0.87 + s * dx * 0.5),
                    );
                    lines.push(PathElement::new(vec![tip, back], BLUE.stroke_width(1)));
                }
            }
            lines
        }))
        .map_err(pe)?;
        Ok(())
    }
}
