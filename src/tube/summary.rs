//! The report `tube_compare.py` prints, line for line: one line per signal and a closing
//! `N passed, M failed`. Numbers use Python's `%g` format, reproduced by [`format_g`].

use std::fmt;

use super::compare::{Missing, SignalResult};

impl fmt::Display for SignalResult {
    /// `tube_compare.py`'s line: `{name:32} X={X:.3g}s Y={Y:.3g}  ok`, or
    /// `… FAIL (k samples outside, first at t={t:.6g})`, or `{name}: MISSING in result`,
    /// or `{name}: not in reference`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.missing {
            Some(Missing::InResult) => return write!(f, "{}: MISSING in result", self.name),
            Some(Missing::InReference) => return write!(f, "{}: not in reference", self.name),
            None => {}
        }
        write!(
            f,
            "{:32} X={}s Y={}  ",
            self.name,
            format_g(self.x_halfwidth, 3),
            format_g(self.y_halfheight, 3)
        )?;
        match self.outside.first() {
            None => write!(f, "ok"),
            Some(&(t, ..)) => write!(
                f,
                "FAIL ({} samples outside, first at t={})",
                self.outside.len(),
                format_g(t, 6)
            ),
        }
    }
}

/// How many signals passed and failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Tally {
    /// Signals that [passed](SignalResult::passed).
    pub passed: usize,
    /// All others, missing ones included.
    pub failed: usize,
}

impl fmt::Display for Tally {
    /// `N passed, M failed`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} passed, {} failed", self.passed, self.failed)
    }
}

/// Counts the passed and failed signals.
pub fn tally(results: &[SignalResult]) -> Tally {
    let passed = results.iter().filter(|r| r.passed()).count();
    Tally {
        passed,
        failed: results.len() - passed,
    }
}

/// The whole report: one line per signal ([`SignalResult`]'s `Display`) and the
/// [`Tally`], each line ending in `\n`; the text `tube_compare.py` prints for the same
/// files, except that a signal not in the reference counts as failed.
pub fn format_results(results: &[SignalResult]) -> String {
    let mut out: String = results.iter().map(|r| format!("{r}\n")).collect();
    out.push_str(&format!("{}\n", tally(results)));
    out
}

/// `x` in Python's `format(x, f".{precision}g")`: `precision` significant digits (0 means
/// 1), fixed notation when the decimal exponent e of the rounded value has
/// `−4 ≤ e < precision`, else `d.ddde±XX`; trailing zeros and a trailing point removed;
/// `nan`, `inf`, `-inf`.
pub fn format_g(x: f64, precision: usize) -> String {
    if x.is_nan() {
        return "nan".to_string();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    let p = precision.max(1);
    let scientific = format!("{:.*e}", p - 1, x);
    let (mantissa, exponent) = scientific
        .split_once('e')
        .expect("`{:e}` always writes an exponent");
    let exponent: i32 = exponent.parse().expect("`{:e}` writes an integer exponent");
    if (-4..p as i32).contains(&exponent) {
        let decimals = (p as i32 - 1 - exponent) as usize;
        strip_zeros(&format!("{x:.decimals$}")).to_string()
    } else {
        let sign = if exponent < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", strip_zeros(mantissa), exponent.abs())
    }
}

fn strip_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn format_g_matches_python() {
        // Each right-hand side is Python 3.11's `format(x, '.3g')` / `'.6g'`.
        let cases3 = [
            (0.003, "0.003"),
            (2e-3 * 1.5, "0.003"), // CoupledClutches' X
            (2e-15, "2e-15"),
            (0.0, "0"),
            (-0.0, "-0"),
            (1.0, "1"),
            (12345.0, "1.23e+04"),
            (999.6, "1e+03"),
            (99.96, "100"),
            (0.0001, "0.0001"),
            (0.00009999, "0.0001"),
            (0.00001234, "1.23e-05"),
            (-0.02, "-0.02"),
            (1.5e300, "1.5e+300"),
            (f64::NAN, "nan"),
            (f64::NEG_INFINITY, "-inf"),
        ];
        for (x, python) in cases3 {
            assert_eq!(format_g(x, 3), python, "{x:?}");
        }
        let cases6 = [
            (0.5005, "0.5005"),
            (1.2345678, "1.23457"),
            (123456.7, "123457"),
        ];
        for (x, python) in cases6 {
            assert_eq!(format_g(x, 6), python, "{x:?}");
        }
        assert_eq!(format_g(1234567.0, 6), "1.23457e+06");
        assert_eq!(format_g(0.5, 0), "0.5");
    }

    #[test]
    fn lines_and_tally_read_like_the_python_script() {
        let mut r = SignalResult {
            name: "J1.w".into(),
            missing: None,
            x_halfwidth: 0.003,
            y_halfheight: 0.02,
            outside: vec![],
            max_excess: 0.0,
            max_abs_error: 0.0,
        };
        let ok = format!("{r}");
        assert_eq!(ok, format!("J1.w{} X=0.003s Y=0.02  ok", " ".repeat(28)));
        r.outside = vec![(0.25, 1.0, 0.0, 0.5), (0.5, 1.0, 0.0, 0.5)];
        assert!(format!("{r}").ends_with("Y=0.02  FAIL (2 samples outside, first at t=0.25)"));
        let gone = SignalResult::missing("x", Missing::InResult, (0.0, 0.0));
        assert_eq!(gone.to_string(), "x: MISSING in result");
        let text = format_results(&[r.clone(), gone]);
        assert!(
            text.ends_with("x: MISSING in result\n0 passed, 2 failed\n"),
            "{text}"
        );
        r.outside.clear();
        assert_eq!(
            tally(&[r]),
            Tally {
                passed: 1,
                failed: 0
            }
        );
    }
}
