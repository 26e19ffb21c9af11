//! The one number format of every CSV that SDU writes (`sdu simulate`'s time series, the
//! software-in-the-loop traces, `sdu sweep`'s rows).

use core::fmt;

/// A number as a CSV cell: the shortest text that parses back to exactly the same `f64`,
/// nothing (an empty cell) for NaN and ±∞.
///
/// - `1e-4 <= |v| < 1e16` and ±0: plain decimal, Rust's `{}` (`0.1`, `20000`, `-0`,
///   `123456789.123`, `1`, `0.00012`) — integers (steps, flags, run-valued columns) stay
///   integers and can be given back to `--set` as they are;
/// - otherwise scientific, Rust's `{:e}` (`1e-300`, `1.5e-7`, `2.5e16`), so that neither a
///   tiny nor a huge value turns into hundreds of zeros.
///
/// Both are Rust's shortest round-trip digits (no fixed precision, so nothing is rounded
/// away), and every CSV reader (Rust's `str::parse::<f64>`, Python's `float`, spreadsheets)
/// reads both. The switch points are those of Rust's `{:?}`, whose text is not a stable
/// contract and writes `1.0` for one; hence this type.
///
/// ```
/// use sdu_model::CsvNumber;
/// assert_eq!(CsvNumber(0.1).to_string(), "0.1");
/// assert_eq!(CsvNumber(3.0).to_string(), "3");
/// assert_eq!(CsvNumber(1e-300).to_string(), "1e-300");
/// assert_eq!(CsvNumber(f64::NAN).to_string(), "");
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CsvNumber(pub f64);

impl fmt::Display for CsvNumber {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let v = self.0;
        if !v.is_finite() {
            return Ok(());
        }
        let a = v.abs();
        if a == 0.0 || (1e-4..1e16).contains(&a) {
            write!(f, "{v}")
        } else {
            write!(f, "{v:e}")
        }
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::CsvNumber;
    use std::string::ToString;

    #[test]
    fn round_trips_exactly_and_is_empty_when_not_finite() {
        let values = [
            0.1,
            1e-300,
            123456789.123,
            -0.0,
            0.0,
            1.0,
            -3.0,
            20000.0,
            1e-4,
            9.999999999999999e-5,
            1e16,
            9999999999999998.0,
            1.0 / 3.0,
            -2.0 / 3.0 * 1e-7,
            core::f64::consts::PI * 1e200,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            0.30000000000000004,
        ];
        for v in values {
            let s = CsvNumber(v).to_string();
            let back: f64 = s.parse().expect("parses");
            assert_eq!(back.to_bits(), v.to_bits(), "{v:?} -> {s}");
            // Rust's shortest round-trip digits, in one of its two notations.
            assert!(
                s == std::format!("{v}") || s == std::format!("{v:e}"),
                "{v:?} -> {s}"
            );
        }
        assert_eq!(CsvNumber(0.1).to_string(), "0.1");
        assert_eq!(CsvNumber(1e-300).to_string(), "1e-300");
        assert_eq!(CsvNumber(123456789.123).to_string(), "123456789.123");
        assert_eq!(CsvNumber(-0.0).to_string(), "-0");
        assert_eq!(CsvNumber(20000.0).to_string(), "20000");
        assert_eq!(CsvNumber(1.5e-7).to_string(), "1.5e-7");
        assert_eq!(CsvNumber(2.5e16).to_string(), "2.5e16");
        assert_eq!(CsvNumber(0.00012).to_string(), "0.00012");
        for v in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(CsvNumber(v).to_string(), "", "{v}");
        }
    }
}
