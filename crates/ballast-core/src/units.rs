//! SI units inside; user-facing quantities with a unit suffix are parsed here.

use crate::DataError;

/// Parse a pressure such as `51kPa`, `0.051MPa`, `51000Pa` or `51000` (pascals) into pascals.
pub fn parse_pressure_pa(text: &str) -> Result<f64, DataError> {
    let t = text.trim();
    let (num, scale) = split_unit(t, &[("MPa", 1e6), ("kPa", 1e3), ("Pa", 1.0)]);
    parse_positive(num, t, "pressure").map(|v| v * scale)
}

/// Parse a length such as `37mm`, `0.037m` or `37` (millimetres when `default_mm`, else metres).
pub fn parse_length_m(text: &str, default_mm: bool) -> Result<f64, DataError> {
    let t = text.trim();
    let (num, scale) = split_unit(t, &[("mm", 1e-3), ("cm", 1e-2), ("m", 1.0)]);
    let scale = if num.len() == t.len() && default_mm {
        1e-3
    } else {
        scale
    };
    parse_positive(num, t, "length").map(|v| v * scale)
}

fn split_unit<'a>(t: &'a str, units: &[(&str, f64)]) -> (&'a str, f64) {
    for (suffix, scale) in units {
        if let Some(n) = t.strip_suffix(suffix) {
            return (n.trim(), *scale);
        }
    }
    (t, 1.0)
}

fn parse_positive(num: &str, whole: &str, what: &str) -> Result<f64, DataError> {
    let v: f64 = num
        .parse()
        .map_err(|_| DataError::new(format!("cannot read {what} '{whole}' (e.g. 51kPa)")))?;
    if !v.is_finite() || v < 0.0 {
        return Err(DataError::new(format!(
            "{what} '{whole}' must be finite and ≥ 0"
        )));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn pressures() {
        assert_eq!(parse_pressure_pa("51kPa").unwrap(), 51_000.0);
        assert_eq!(parse_pressure_pa("0.1MPa").unwrap(), 100_000.0);
        assert_eq!(parse_pressure_pa("15000").unwrap(), 15_000.0);
        assert!(parse_pressure_pa("fifty").is_err());
        assert!(parse_pressure_pa("-5kPa").is_err());
    }
    #[test]
    fn lengths() {
        assert!((parse_length_m("37mm", false).unwrap() - 0.037).abs() < 1e-15);
        assert!((parse_length_m("37", true).unwrap() - 0.037).abs() < 1e-15);
        assert_eq!(parse_length_m("2m", true).unwrap(), 2.0);
    }
}

/// Displays an `f64` in its shortest round-trip form, with an exponent only for very large or
/// small magnitudes, so CSV files are exact and readable (`0.0125`, `8.77e-15`).
#[derive(Debug, Clone, Copy)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let a = self.0.abs();
        if a == 0.0 || (1e-4..1e15).contains(&a) || !a.is_finite() {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

#[cfg(test)]
mod num_tests {
    use super::Num;
    #[test]
    fn round_trips() {
        for x in [0.0, 1.0, -0.0125, 8.771569289291013e-15, 3.2e20, 1.0 / 3.0] {
            let s = Num(x).to_string();
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
        }
        assert_eq!(
            Num(8.771569289291013e-15).to_string(),
            "8.771569289291013e-15"
        );
    }
}
