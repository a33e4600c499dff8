//! Sieve curves (`sieve_mm,percent_passing`, percent by mass) and particle sizes drawn from them.

use std::path::Path;

use ballast_core::{DataError, Rng};

/// A grading curve: sieve sizes (mm, increasing) and the mass percentage passing each.
#[derive(Debug, Clone, PartialEq)]
pub struct Gradation {
    /// `(sieve_mm, percent_passing)`, sizes strictly increasing, first 0 %, last 100 %.
    pub points: Vec<(f64, f64)>,
}

impl Gradation {
    /// Read a sieve file; lines starting with `#` and blank lines are skipped, the first other
    /// line must be the header `sieve_mm,percent_passing`. Errors name the file and line.
    pub fn from_csv_file(path: &Path) -> Result<Self, DataError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| DataError::in_file(path, format!("cannot read gradation: {e}")))?;
        Self::parse(&text).map_err(|e| e.with_file(path))
    }

    /// Parse the text of a sieve file (see [`Gradation::from_csv_file`]).
    pub fn parse(text: &str) -> Result<Self, DataError> {
        let mut header = false;
        let mut points = Vec::new();
        for (k, line) in text.lines().enumerate() {
            let n = k + 1;
            let at = |m: String| DataError {
                file: None,
                line: Some(n),
                message: m,
            };
            let l = line.trim();
            if l.is_empty() || l.starts_with('#') {
                continue;
            }
            if !header {
                let cols: Vec<&str> = l.split(',').map(str::trim).collect();
                if cols != ["sieve_mm", "percent_passing"] {
                    return Err(at(format!(
                        "header must be 'sieve_mm,percent_passing' (got '{l}')"
                    )));
                }
                header = true;
                continue;
            }
            let cols: Vec<&str> = l.split(',').map(str::trim).collect();
            if cols.len() != 2 {
                return Err(at(format!("expected 2 columns, got {}", cols.len())));
            }
            let num = |c: &str, name: &str| -> Result<f64, DataError> {
                c.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| at(format!("column '{name}': cannot read '{c}' as a number")))
            };
            let d = num(cols[0], "sieve_mm")?;
            let p = num(cols[1], "percent_passing")?;
            if d <= 0.0 {
                return Err(at(format!("sieve_mm must be > 0 (got {d})")));
            }
            if !(0.0..=100.0).contains(&p) {
                return Err(at(format!("percent_passing must be in [0, 100] (got {p})")));
            }
            if let Some(&(d0, p0)) = points.last() {
                if d <= d0 {
                    return Err(at(format!("sieve_mm must increase ({d} after {d0})")));
                }
                if p < p0 {
                    return Err(at(format!(
                        "percent_passing must not decrease ({p} after {p0})"
                    )));
                }
            }
            points.push((d, p));
        }
        if !header {
            return Err(DataError::new("no header 'sieve_mm,percent_passing'"));
        }
        if points.len() < 2 {
            return Err(DataError::new("a gradation needs at least two sieves"));
        }
        if points[0].1 != 0.0 || points[points.len() - 1].1 != 100.0 {
            return Err(DataError::new(
                "the first sieve must pass 0 % and the last 100 % (percent_passing)",
            ));
        }
        Ok(Self { points })
    }

    /// The size at which `percent` passes, mm (log-linear between sieves), e.g. D60.
    pub fn size_at_percent_mm(&self, percent: f64) -> f64 {
        let p = percent.clamp(0.0, 100.0);
        for w in self.points.windows(2) {
            let ((d0, p0), (d1, p1)) = (w[0], w[1]);
            if p <= p1 && p1 > p0 {
                let t = ((p - p0) / (p1 - p0)).clamp(0.0, 1.0);
                return (d0.ln() + t * (d1.ln() - d0.ln())).exp();
            }
        }
        self.points[self.points.len() - 1].0
    }

    /// All sizes multiplied by `factor` (a parallel gradation).
    pub fn scaled(&self, factor: f64) -> Self {
        Self {
            points: self.points.iter().map(|&(d, p)| (d * factor, p)).collect(),
        }
    }

    /// Diameters (m) of equal-volume spheres whose total volume is `solid_volume_m3`, split by
    /// mass between the sieve intervals as the curve says; within an interval the diameter is
    /// log-uniform. Largest first.
    pub fn sample_diameters_m(&self, solid_volume_m3: f64, rng: &mut Rng) -> Vec<f64> {
        let vol = |d: f64| std::f64::consts::PI / 6.0 * d * d * d;
        let mut out = Vec::new();
        for w in self.points.windows(2).rev() {
            let ((d0, p0), (d1, p1)) = (w[0], w[1]);
            let target = (p1 - p0) / 100.0 * solid_volume_m3;
            let (a, b) = ((d0 * 1e-3).ln(), (d1 * 1e-3).ln());
            let mut acc = 0.0;
            while acc < target {
                let d = rng.range(a, b).exp();
                // Keep the interval's volume within half a particle of its share.
                if acc + 0.5 * vol(d) > target {
                    break;
                }
                acc += vol(d);
                out.push(d);
            }
        }
        out.sort_by(|x, y| y.total_cmp(x));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    const W: &str = "# comment\nsieve_mm,percent_passing\n9.5,0\n20,60\n40,100\n";
    #[test]
    fn reads_and_interpolates() {
        let g = Gradation::parse(W).unwrap();
        assert_eq!(g.points.len(), 3);
        assert!((g.size_at_percent_mm(60.0) - 20.0).abs() < 1e-12);
        assert!((g.size_at_percent_mm(100.0) - 40.0).abs() < 1e-12);
        let d30 = g.size_at_percent_mm(30.0);
        assert!(d30 > 9.5 && d30 < 20.0);
    }
    #[test]
    fn errors_name_line_and_field() {
        let e = Gradation::parse("sieve_mm,percent_passing\n9.5,0\n8,50\n").unwrap_err();
        assert_eq!(e.line, Some(3));
        assert!(e.message.contains("sieve_mm"), "{e}");
        let e = Gradation::parse("sieve_mm,percent_passing\n9.5,0\n20,abc\n").unwrap_err();
        assert!(e.message.contains("percent_passing"), "{e}");
        let e = Gradation::parse("size,passing\n").unwrap_err();
        assert!(e.message.contains("header"), "{e}");
        assert!(Gradation::parse("sieve_mm,percent_passing\n9.5,10\n40,100\n").is_err());
    }
    #[test]
    fn sampled_sizes_follow_the_curve_by_mass() {
        let g = Gradation::parse(W).unwrap();
        let mut rng = Rng::new(3);
        let v = 0.01;
        let d = g.sample_diameters_m(v, &mut rng);
        let vol = |d: f64| std::f64::consts::PI / 6.0 * d * d * d;
        let total: f64 = d.iter().map(|&x| vol(x)).sum();
        assert!((total - v).abs() / v < 0.02, "{total}");
        let fine: f64 = d.iter().filter(|&&x| x < 0.020).map(|&x| vol(x)).sum();
        assert!((fine / total - 0.6).abs() < 0.03, "{}", fine / total);
        assert!(d.iter().all(|&x| (0.0095..=0.040).contains(&x)));
    }
    #[test]
    fn fixture_files_are_valid() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/gradations");
        let w = Gradation::from_csv_file(&dir.join("wollongong_fresh.csv")).unwrap();
        assert!((w.size_at_percent_mm(60.0) - 20.0).abs() < 1e-9);
        assert_eq!(w.points.last().unwrap().0, 40.0);
        Gradation::from_csv_file(&dir.join("tbt2140_granite.csv")).unwrap();
    }
}
