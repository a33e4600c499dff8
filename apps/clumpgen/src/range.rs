//! `lo..hi` command-line ranges.

use std::str::FromStr;

/// A closed range of positive numbers, written `lo..hi`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    lo: f64,
    hi: f64,
}

impl Range {
    /// (lo, hi).
    pub fn pair(self) -> (f64, f64) {
        (self.lo, self.hi)
    }
}

impl FromStr for Range {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let (a, b) = s
            .split_once("..")
            .ok_or_else(|| format!("'{s}': expected lo..hi, e.g. 9.5..40"))?;
        let p = |t: &str| {
            t.trim()
                .parse::<f64>()
                .map_err(|_| format!("'{t}' in '{s}' is not a number"))
        };
        let (lo, hi) = (p(a)?, p(b)?);
        if !(lo > 0.0 && hi >= lo && hi.is_finite()) {
            return Err(format!("'{s}': need 0 < lo ≤ hi"));
        }
        Ok(Range { lo, hi })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn parses_and_refuses() {
        assert_eq!("9.5..40".parse::<Range>().unwrap().pair(), (9.5, 40.0));
        assert!("40..9.5".parse::<Range>().is_err());
        assert!("9.5-40".parse::<Range>().is_err());
        assert!("a..4".parse::<Range>().is_err());
    }
}
