//! Least-squares fits: linear least squares, polynomials and the power law.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Solve min ‖X p − y‖² for p (rows of X given as slices). `None` when there are fewer rows
/// than parameters, the problem is rank-deficient or an input is not finite.
pub fn least_squares(rows: &[Vec<f64>], y: &[f64]) -> Option<Vec<f64>> {
    let m = rows.len();
    let n = rows.first()?.len();
    if n == 0 || m < n || y.len() != m {
        return None;
    }
    if rows
        .iter()
        .any(|r| r.len() != n || r.iter().any(|v| !v.is_finite()))
        || y.iter().any(|v| !v.is_finite())
    {
        return None;
    }
    let x = DMatrix::from_fn(m, n, |i, j| rows[i][j]);
    let yv = DVector::from_column_slice(y);
    let svd = x.svd(true, true);
    let smax = svd.singular_values.max();
    if smax <= 0.0 || svd.singular_values.min() <= smax * 1e-12 {
        return None;
    }
    let p = svd.solve(&yv, smax * 1e-14).ok()?;
    let out: Vec<f64> = p.iter().copied().collect();
    out.iter().all(|v| v.is_finite()).then_some(out)
}

/// Polynomial y = c0 + c1 x + … + c_d x^d.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Polynomial {
    /// Coefficients, constant first.
    pub coefficients: Vec<f64>,
    /// Coefficient of determination R².
    pub r_squared: f64,
}

impl Polynomial {
    /// Value at `x`.
    pub fn eval(&self, x: f64) -> f64 {
        self.coefficients
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc * x + c)
    }
}

/// Least-squares polynomial of degree `degree` through `(x, y)`.
pub fn fit_polynomial(x: &[f64], y: &[f64], degree: usize) -> Option<Polynomial> {
    if x.len() != y.len() {
        return None;
    }
    let rows: Vec<Vec<f64>> = x
        .iter()
        .map(|&v| (0..=degree).map(|k| v.powi(k as i32)).collect())
        .collect();
    let coefficients = least_squares(&rows, y)?;
    let p = Polynomial {
        coefficients,
        r_squared: 0.0,
    };
    let r2 = r_squared(y, x.iter().map(|&v| p.eval(v)));
    Some(Polynomial { r_squared: r2, ..p })
}

fn r_squared(y: &[f64], fitted: impl Iterator<Item = f64>) -> f64 {
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let ss_tot: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let ss_res: f64 = y.iter().zip(fitted).map(|(v, f)| (v - f).powi(2)).sum();
    if ss_tot > 0.0 {
        1.0 - ss_res / ss_tot
    } else if ss_res == 0.0 {
        1.0
    } else {
        0.0
    }
}

/// Power law y = a·x^b.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PowerLaw {
    /// Factor a.
    pub a: f64,
    /// Exponent b.
    pub b: f64,
    /// Coefficient of determination R² of y (not of log y).
    pub r_squared: f64,
}

impl PowerLaw {
    /// Value at `x`.
    pub fn eval(&self, x: f64) -> f64 {
        self.a * x.powf(self.b)
    }
}

/// Non-linear least squares of y = a·x^b (minimising the misfit in y): a straight line in
/// log–log is the start, then Gauss–Newton steps with halving. Needs at least 2 points with
/// x > 0, y > 0 and two distinct x.
pub fn fit_power_law(x: &[f64], y: &[f64]) -> Option<PowerLaw> {
    if x.len() != y.len()
        || x.len() < 2
        || x.iter()
            .chain(y)
            .any(|v| v.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) || !v.is_finite())
    {
        return None;
    }
    let rows: Vec<Vec<f64>> = x.iter().map(|v| vec![1.0, v.ln()]).collect();
    let ly: Vec<f64> = y.iter().map(|v| v.ln()).collect();
    let p = least_squares(&rows, &ly)?;
    let (mut a, mut b) = (p[0].exp(), p[1]);
    let sse = |a: f64, b: f64| -> f64 {
        x.iter()
            .zip(y)
            .map(|(xi, yi)| (yi - a * xi.powf(b)).powi(2))
            .sum()
    };
    let mut cur = sse(a, b);
    for _ in 0..100 {
        if cur == 0.0 {
            break;
        }
        // Jacobian of r = y − a x^b with respect to (ln a, b): −a x^b (1, ln x).
        let jr: Vec<Vec<f64>> = x
            .iter()
            .map(|xi| {
                let f = a * xi.powf(b);
                vec![f, f * xi.ln()]
            })
            .collect();
        let res: Vec<f64> = x
            .iter()
            .zip(y)
            .map(|(xi, yi)| yi - a * xi.powf(b))
            .collect();
        let Some(step) = least_squares(&jr, &res) else {
            break;
        };
        let mut t = 1.0;
        let mut improved = false;
        for _ in 0..30 {
            let (na, nb) = (a * (t * step[0]).exp(), b + t * step[1]);
            let s = sse(na, nb);
            if s.is_finite() && s < cur {
                a = na;
                b = nb;
                improved = (cur - s) > 1e-15 * cur;
                cur = s;
                break;
            }
            t *= 0.5;
        }
        if !improved {
            break;
        }
    }
    let law = PowerLaw {
        a,
        b,
        r_squared: 0.0,
    };
    Some(PowerLaw {
        r_squared: r_squared(y, x.iter().map(|&v| law.eval(v))),
        ..law
    })
}
