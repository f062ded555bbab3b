//! Real polynomials in MATLAB's convention and their roots.
//!
//! A polynomial is stored as its coefficients **highest power first**, as MATLAB's `poly`,
//! `roots`, `polyval` and `tf` use them: `[1, 7.301, 844.8, 2817]` is
//! `s³ + 7.301 s² + 844.8 s + 2817`.
//!
//! * [`Polynomial::from_roots`] is MATLAB's `poly(r)`: the monic polynomial `Π (s − rᵢ)`,
//!   multiplied out with complex-conjugate pairs taken together as real quadratics
//!   `s² − 2 Re(r) s + |r|²`, so the coefficients are real by construction.
//! * [`Polynomial::characteristic`] is MATLAB's `poly(A)`: `det(sI − A)`, formed as
//!   `poly(eig(A))` exactly as MATLAB does.
//! * [`Polynomial::roots`] is MATLAB's `roots`: leading zero coefficients are dropped,
//!   trailing zero coefficients are **exact** roots at 0, and the rest are the eigenvalues of
//!   the companion matrix (first row `−c₁/c₀ … −cₘ/c₀`, ones on the subdiagonal).
//!
//! The roots are eigenvalues, computed by [`eigenvalues`](crate::linalg::eigenvalues).

use nalgebra::{Complex, DMatrix};

use crate::error::AnalysisError;
use crate::linalg::eigenvalues::eigenvalues;

/// A real polynomial, coefficients highest power first (MATLAB's convention).
///
/// Leading zero coefficients are removed on construction, so `coeffs()[0] != 0` unless the
/// polynomial is the zero polynomial `[0]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Polynomial {
    coeffs: Vec<f64>,
}

impl Polynomial {
    /// The polynomial `c[0] sⁿ + c[1] sⁿ⁻¹ + … + c[n]`. Leading exact zeros are dropped; an
    /// empty or all-zero slice gives the zero polynomial `[0]`.
    pub fn new(coeffs: &[f64]) -> Self {
        let first = coeffs.iter().position(|&c| c != 0.0);
        match first {
            Some(i) => Self {
                coeffs: coeffs[i..].to_vec(),
            },
            None => Self { coeffs: vec![0.0] },
        }
    }

    /// The zero polynomial.
    pub fn zero() -> Self {
        Self { coeffs: vec![0.0] }
    }

    /// MATLAB's `poly(r)`: the monic polynomial with roots `r`.
    ///
    /// Complex roots must come in conjugate pairs (each root with `Im > 0` is matched to the
    /// nearest root with `Im < 0`; they must agree to `1e-8` relative), else
    /// [`AnalysisError::InvalidArgument`]: a polynomial with real coefficients has no other
    /// roots. A root with `|Im r| ≤ 1e-12·|r|` counts as real.
    pub fn from_roots(roots: &[Complex<f64>]) -> Result<Self, AnalysisError> {
        let (real, pairs) = pair_conjugates(roots)?;
        let mut c = vec![1.0];
        for r in real {
            c = multiply(&c, &[1.0, -r]);
        }
        for z in pairs {
            c = multiply(&c, &[1.0, -2.0 * z.re, z.norm_sqr()]);
        }
        Ok(Self { coeffs: c })
    }

    /// MATLAB's `poly(A)`: the characteristic polynomial `det(sI − A) = poly(eig(A))`.
    ///
    /// Eigenvalue parts that are rounding noise are exact zeros (see [`eigenvalues`]), so a
    /// singular `A` gives an exactly zero constant term.
    pub fn characteristic(a: &DMatrix<f64>) -> Result<Self, AnalysisError> {
        let lambda = eigenvalues(a, "A", "characteristic polynomial")?;
        Self::from_roots(&lambda)
    }

    /// The coefficients, highest power first.
    pub fn coeffs(&self) -> &[f64] {
        &self.coeffs
    }

    /// The degree (0 for constants, including the zero polynomial).
    pub fn degree(&self) -> usize {
        self.coeffs.len() - 1
    }

    /// Whether this is the zero polynomial.
    pub fn is_zero(&self) -> bool {
        self.coeffs.iter().all(|&c| c == 0.0)
    }

    /// The leading coefficient.
    pub fn leading(&self) -> f64 {
        self.coeffs[0]
    }

    /// MATLAB's `polyval` at a real point (Horner's rule).
    pub fn eval(&self, x: f64) -> f64 {
        self.coeffs.iter().fold(0.0, |acc, &c| acc * x + c)
    }

    /// The value at a complex point `s` (Horner's rule in complex arithmetic).
    pub fn eval_complex(&self, s: Complex<f64>) -> Complex<f64> {
        self.coeffs
            .iter()
            .fold(Complex::new(0.0, 0.0), |acc, &c| acc * s + c)
    }

    /// The derivative (MATLAB's `polyder`).
    pub fn derivative(&self) -> Self {
        let n = self.degree();
        if n == 0 {
            return Self::zero();
        }
        let c: Vec<f64> = self.coeffs[..n]
            .iter()
            .enumerate()
            .map(|(i, &c)| c * (n - i) as f64)
            .collect();
        Self::new(&c)
    }

    /// Number of trailing zero coefficients, i.e. the multiplicity of the root at 0.
    pub fn zero_root_multiplicity(&self) -> usize {
        if self.is_zero() {
            return 0;
        }
        self.coeffs.iter().rev().take_while(|&&c| c == 0.0).count()
    }

    /// The polynomial divided by `s^k` (drops `k` trailing coefficients, which must be zero).
    pub(crate) fn deflate_zero_roots(&self, k: usize) -> Self {
        debug_assert!(k <= self.zero_root_multiplicity());
        Self::new(&self.coeffs[..self.coeffs.len() - k])
    }

    /// MATLAB's `roots`.
    ///
    /// Trailing zero coefficients give exact roots `0` (listed last, as MATLAB does); the
    /// others are the eigenvalues of the balanced companion matrix. A degree-1 factor is
    /// solved directly. The zero polynomial and constants have no roots.
    pub fn roots(&self) -> Result<Vec<Complex<f64>>, AnalysisError> {
        if self.is_zero() {
            return Ok(Vec::new());
        }
        let k = self.zero_root_multiplicity();
        let p = self.deflate_zero_roots(k);
        let c = p.coeffs();
        let m = p.degree();
        let mut out = match m {
            0 => Vec::new(),
            1 => vec![Complex::new(-c[1] / c[0], 0.0)],
            _ => {
                let mut comp = DMatrix::<f64>::zeros(m, m);
                for j in 0..m {
                    comp[(0, j)] = -c[j + 1] / c[0];
                }
                for i in 1..m {
                    comp[(i, i - 1)] = 1.0;
                }
                eigenvalues(&comp, "companion matrix", "polynomial roots")?
            }
        };
        out.extend(std::iter::repeat_n(Complex::new(0.0, 0.0), k));
        Ok(out)
    }
}

impl core::fmt::Display for Polynomial {
    /// `0.5 s^2 + 1.151 s`, with `{:.4}`-style significant digits like MATLAB's `tf` display.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.is_zero() {
            return write!(f, "0");
        }
        let n = self.degree();
        let mut first = true;
        for (i, &c) in self.coeffs.iter().enumerate() {
            if c == 0.0 {
                continue;
            }
            let pow = n - i;
            let mag = c.abs();
            let sign = if c < 0.0 { "-" } else { "+" };
            if first {
                if c < 0.0 {
                    write!(f, "-")?;
                }
            } else {
                write!(f, " {sign} ")?;
            }
            first = false;
            let coef = format_sig(mag, 4);
            match pow {
                0 => write!(f, "{coef}")?,
                _ => {
                    if mag != 1.0 {
                        write!(f, "{coef} ")?;
                    }
                    if pow == 1 {
                        write!(f, "s")?;
                    } else {
                        write!(f, "s^{pow}")?;
                    }
                }
            }
        }
        Ok(())
    }
}

/// `x` with `sig` significant digits, trailing zeros removed (MATLAB's `%.4g`-like).
pub(crate) fn format_sig(x: f64, sig: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    if !(-5..15).contains(&e) {
        return format!("{:.*e}", sig - 1, x);
    }
    let decimals = (sig as i32 - 1 - e).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Product of two coefficient vectors (polynomial multiplication, MATLAB's `conv`).
fn multiply(a: &[f64], b: &[f64]) -> Vec<f64> {
    let mut c = vec![0.0; a.len() + b.len() - 1];
    for (i, &x) in a.iter().enumerate() {
        for (j, &y) in b.iter().enumerate() {
            c[i + j] += x * y;
        }
    }
    c
}

/// Split roots into real ones and one representative (`Im > 0`) per conjugate pair.
fn pair_conjugates(roots: &[Complex<f64>]) -> Result<(Vec<f64>, Vec<Complex<f64>>), AnalysisError> {
    let mut real = Vec::new();
    let mut upper = Vec::new();
    let mut lower = Vec::new();
    for (i, z) in roots.iter().enumerate() {
        if !z.re.is_finite() || !z.im.is_finite() {
            return Err(AnalysisError::NonFinite {
                what: "roots",
                index: i,
                value: if z.re.is_finite() { z.im } else { z.re },
                context: "Polynomial::from_roots",
            });
        }
        if z.im.abs() <= 1e-12 * z.norm() {
            real.push(z.re);
        } else if z.im > 0.0 {
            upper.push(*z);
        } else {
            lower.push(*z);
        }
    }
    let mut pairs = Vec::with_capacity(upper.len());
    for z in upper {
        let best = lower
            .iter()
            .enumerate()
            .map(|(k, w)| (k, (z.conj() - w).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match best {
            Some((k, d)) if d <= 1e-8 * z.norm() => {
                let w = lower.swap_remove(k);
                // Average the pair so the quadratic is exactly the one of a conjugate pair.
                pairs.push(Complex::new(0.5 * (z.re + w.re), 0.5 * (z.im - w.im)));
            }
            _ => {
                return Err(AnalysisError::InvalidArgument {
                    name: "roots",
                    context: "Polynomial::from_roots",
                    reason: format!("complex root {z} has no conjugate partner"),
                });
            }
        }
    }
    if let Some(w) = lower.first() {
        return Err(AnalysisError::InvalidArgument {
            name: "roots",
            context: "Polynomial::from_roots",
            reason: format!("complex root {w} has no conjugate partner"),
        });
    }
    Ok((real, pairs))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    #[test]
    fn poly_of_roots_multiplies_out() {
        // (s + 1)(s + 2)(s² + 2s + 5) = s⁴ + 5s³ + 13s² + 19s + 10, expanded by hand.
        let p = Polynomial::from_roots(&[c(-1.0, 0.0), c(-2.0, 0.0), c(-1.0, 2.0), c(-1.0, -2.0)])
            .unwrap();
        assert_eq!(p.coeffs(), &[1.0, 5.0, 13.0, 19.0, 10.0]);
    }

    #[test]
    fn unpaired_complex_root_is_an_error() {
        let e = Polynomial::from_roots(&[c(-1.0, 2.0)]).unwrap_err();
        assert!(matches!(e, AnalysisError::InvalidArgument { .. }), "{e}");
    }

    #[test]
    fn characteristic_polynomial_of_a_known_matrix() {
        // A = [[0, 1], [-6, -5]]: det(sI − A) = s² + 5s + 6.
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -6.0, -5.0]);
        let p = Polynomial::characteristic(&a).unwrap();
        let expect = [1.0, 5.0, 6.0];
        for (x, y) in p.coeffs().iter().zip(expect) {
            assert!((x - y).abs() < 1e-13, "{:?}", p.coeffs());
        }
        // A singular matrix gives an exactly zero constant term.
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 1.0, 0.0, 0.0, -2.0, 1.0, 0.0, 3.0, -4.0]);
        let p = Polynomial::characteristic(&a).unwrap();
        assert_eq!(p.coeffs()[3], 0.0);
        assert_eq!(p.zero_root_multiplicity(), 1);
        // s (s² + 6 s + 5): the non-zero part from the 2×2 block [[-2, 1], [3, -4]].
        assert!((p.coeffs()[1] - 6.0).abs() < 1e-13 && (p.coeffs()[2] - 5.0).abs() < 1e-13);
    }

    #[test]
    fn roots_with_exact_zeros_and_a_wide_range() {
        // s² (s + 1e-3)(s + 1e3) = s⁴ + 1000.001 s³ + 1 s²
        let p = Polynomial::new(&[1.0, 1000.001, 1.0, 0.0, 0.0]);
        let mut r = p.roots().unwrap();
        assert_eq!(r.len(), 4);
        assert_eq!(r[2], c(0.0, 0.0));
        assert_eq!(r[3], c(0.0, 0.0));
        r.truncate(2);
        r.sort_by(|a, b| a.re.total_cmp(&b.re));
        assert!((r[0].re + 1e3).abs() < 1e-10 && r[0].im == 0.0);
        assert!((r[1].re + 1e-3).abs() < 1e-15 && r[1].im == 0.0);
    }

    #[test]
    fn roots_of_a_quintic_against_its_factors() {
        // Wilkinson-like but mild: roots 1..5.
        let roots: Vec<_> = (1..=5).map(|k| c(k as f64, 0.0)).collect();
        let p = Polynomial::from_roots(&roots).unwrap();
        // Coefficients by Vieta: e1 = 15, e2 = 85, e3 = 225, e4 = 274, e5 = 120.
        assert_eq!(p.coeffs(), &[1.0, -15.0, 85.0, -225.0, 274.0, -120.0]);
        let mut r = p.roots().unwrap();
        r.sort_by(|a, b| a.re.total_cmp(&b.re));
        for (k, z) in r.iter().enumerate() {
            assert!(
                (z.re - (k + 1) as f64).abs() < 1e-10 && z.im.abs() < 1e-10,
                "{r:?}"
            );
        }
    }

    #[test]
    fn evaluation_and_derivative() {
        let p = Polynomial::new(&[0.0, 2.0, -3.0, 1.0]); // leading zero dropped: 2s² − 3s + 1
        assert_eq!(p.degree(), 2);
        assert_eq!(p.eval(2.0), 3.0);
        // At s = i: 2(−1) − 3i + 1 = −1 − 3i.
        assert_eq!(p.eval_complex(c(0.0, 1.0)), c(-1.0, -3.0));
        assert_eq!(p.derivative().coeffs(), &[4.0, -3.0]);
        assert_eq!(format!("{p}"), "2 s^2 - 3 s + 1");
        assert_eq!(
            format!("{}", Polynomial::new(&[1.0, 7.30123, 844.8, 2817.0])),
            "s^3 + 7.301 s^2 + 844.8 s + 2817"
        );
    }
}
