//! SISO transfer function of a state-space model: numerator, denominator, poles, zeros, DC
//! gain.
//!
//! For `ẋ = A x + B u`, `y = C x + D u` with one input and one output,
//!
//! ```text
//!          C adj(sI − A) B + D det(sI − A)     num(s)
//! G(s) = ─────────────────────────────────── = ──────
//!                  det(sI − A)                  den(s)
//! ```
//!
//! The numerator uses the SISO identity (the matrix determinant lemma,
//! `det(X + B C) = det X + C adj(X) B` for a column `B` and a row `C`):
//!
//! ```text
//! C adj(sI − A) B = det(sI − A + B C) − det(sI − A)
//! num = poly(A − B C) + (D − 1) · poly(A)
//! ```
//!
//! which is exactly MATLAB's `ss2tf` for one input (`num = poly(a − b*c) + (d − 1)*den`), with
//! `den = poly(A)` the characteristic polynomial. Poles are the eigenvalues of `A` (MATLAB's
//! `pole`), zeros the roots of `num` (MATLAB's `zero` of the `tf`).
//!
//! **Exact zeros.** Each coefficient of `num` is a difference of two coefficients formed from
//! computed eigenvalues; when the true value is 0 (a zero at `s = 0`, or a relative degree
//! above one) the difference is rounding noise, e.g. the report's `−5.279e−14` constant term.
//! A coefficient is set to an exact 0 when it is below the rounding bound of its two terms:
//! `|numₖ| ≤ ZERO_REL · n · (Eₖ(A − BC) + |D − 1| Eₖ(A))`, with `Eₖ(M)` the `sᵏ`-coefficient
//! of `Π (s + |λᵢ(M)| + δ)`, `δ = n · eps · ‖M‖_F` (each coefficient of `poly(M)` is a sum of
//! products of eigenvalues, so `Eₖ` bounds its magnitude, `δ` covers the eigenvalue error).
//! The test is relative to the scale of each coefficient's own terms, so it is independent
//! of units and of the frequency scale.
//!
//! # Example
//!
//! A mass on a spring and damper, `ẍ + 2ζωn ẋ + ωn² x = ωn² u`, as state space, then its
//! transfer function, dominant pole and resonance peak:
//!
//! ```
//! use gearbox_core::{StateSpace, TransferFunction, bode, dominant, log_grid};
//!
//! let (zeta, wn) = (0.1, 10.0);
//! let ss = StateSpace::siso(&[0.0, 1.0, -wn * wn, -2.0 * zeta * wn], &[0.0, wn * wn], &[1.0, 0.0], 0.0)?;
//! let tf = TransferFunction::from_state_space(&ss)?;
//! assert_eq!(tf.num().degree(), 0); // the s¹ coefficient C·B = 0 is an exact zero
//! assert!((tf.den().coeffs()[1] - 2.0 * zeta * wn).abs() < 1e-12);
//! assert!((tf.dc_gain() - 1.0).abs() < 1e-12);
//! let p = dominant(tf.poles()).unwrap();
//! assert!((p.wn - wn).abs() < 1e-12 && (p.zeta - zeta).abs() < 1e-12);
//! let b = bode(&tf, &log_grid(0.1, 1000.0, 200)?)?;
//! let wr = wn * (1.0 - 2.0 * zeta * zeta).sqrt();
//! assert!((b.peaks[0].w - wr).abs() < 1e-10);
//! # Ok::<(), gearbox_core::AnalysisError>(())
//! ```

use nalgebra::{Complex, DMatrix};

use crate::error::AnalysisError;
use crate::linalg::eigenvalues::{ZERO_REL, eigenvalues};
use crate::linear::linearize::StateSpace;
use crate::linear::polynomial::Polynomial;

/// A SISO transfer function `num(s)/den(s)` with its poles.
#[derive(Clone, Debug, PartialEq)]
pub struct TransferFunction {
    num: Polynomial,
    den: Polynomial,
    poles: Vec<Complex<f64>>,
}

impl TransferFunction {
    /// `num/den` from coefficient polynomials (MATLAB's `tf(num, den)`); poles are the roots
    /// of `den`. Errors: [`AnalysisError::InvalidArgument`] for a zero denominator,
    /// [`AnalysisError::NonFinite`] for NaN/∞ coefficients.
    pub fn new(num: Polynomial, den: Polynomial) -> Result<Self, AnalysisError> {
        const CTX: &str = "TransferFunction::new";
        crate::error::check_finite(num.coeffs(), "num", CTX)?;
        crate::error::check_finite(den.coeffs(), "den", CTX)?;
        if den.is_zero() {
            return Err(AnalysisError::InvalidArgument {
                name: "den",
                context: CTX,
                reason: "the denominator is the zero polynomial".into(),
            });
        }
        let poles = den.roots()?;
        Ok(Self { num, den, poles })
    }

    /// The transfer function of a SISO state-space model (MATLAB's `tf(sys)`); see the module
    /// documentation for the formula and for which coefficients are exact zeros.
    ///
    /// Errors: [`AnalysisError::NotSiso`] unless `B` is one column and `C` one row; the shape
    /// and finiteness errors of [`StateSpace::check`].
    pub fn from_state_space(ss: &StateSpace) -> Result<Self, AnalysisError> {
        const CTX: &str = "transfer function (ss2tf)";
        ss.check(CTX)?;
        ss.require_siso(CTX)?;
        let n = ss.n_states();
        let d = ss.d[(0, 0)];
        if n == 0 {
            return Ok(Self {
                num: Polynomial::new(&[d]),
                den: Polynomial::new(&[1.0]),
                poles: Vec::new(),
            });
        }
        let a = &ss.a;
        let abc = a - &ss.b * &ss.c;
        let poles = eigenvalues(a, "A", CTX)?;
        let lam1 = eigenvalues(&abc, "A − B C", CTX)?;
        let den = Polynomial::from_roots(&poles)?;
        let p1 = Polynomial::from_roots(&lam1)?;
        let e0 = magnitude_bound(&poles, a);
        let e1 = magnitude_bound(&lam1, &abc);
        let tol = ZERO_REL * n as f64;
        let num: Vec<f64> = (0..=n)
            .map(|k| {
                let v = p1.coeffs()[k] + (d - 1.0) * den.coeffs()[k];
                let bound = tol * (e1[k] + (d - 1.0).abs() * e0[k]);
                if v.abs() <= bound { 0.0 } else { v }
            })
            .collect();
        Ok(Self {
            num: Polynomial::new(&num),
            den,
            poles,
        })
    }

    /// Numerator, highest power first (leading zeros removed).
    pub fn num(&self) -> &Polynomial {
        &self.num
    }

    /// Denominator, highest power first; monic when built from a state-space model.
    pub fn den(&self) -> &Polynomial {
        &self.den
    }

    /// Poles: eigenvalues of `A` (from a state-space model) or roots of `den`, conjugate pairs
    /// adjacent with `Im > 0` first. Rounding-level parts are exact zeros.
    pub fn poles(&self) -> &[Complex<f64>] {
        &self.poles
    }

    /// Zeros: roots of the numerator; trailing zero coefficients are exact zeros at `s = 0`,
    /// listed last. The zero transfer function has no zeros.
    pub fn zeros(&self) -> Result<Vec<Complex<f64>>, AnalysisError> {
        self.num.roots()
    }

    /// `G(s)` at a complex point.
    pub fn eval(&self, s: Complex<f64>) -> Complex<f64> {
        self.num.eval_complex(s) / self.den.eval_complex(s)
    }

    /// The frequency response `G(jω)`.
    pub fn freq_response(&self, w: f64) -> Complex<f64> {
        self.eval(Complex::new(0.0, w))
    }

    /// The steady-state gain `G(0)` (MATLAB's `dcgain`), handling the origin:
    ///
    /// * common factors `s^k` of `num` and `den` (a zero and a pole at the origin, both
    ///   exact zeros of the coefficients) cancel first;
    /// * then a remaining zero at the origin gives `0.0` (the report's channel: `C` measures a
    ///   rate, `G(0) = 0`);
    /// * a remaining pole at the origin (an integrator, a free rigid-body mode) gives
    ///   `±∞`, signed as `G(s)` for small `s > 0` (MATLAB returns `Inf`);
    /// * otherwise `num(0)/den(0)`.
    ///
    /// The zero transfer function has gain `0.0`. Never NaN. For the matrix route
    /// `D − C A⁻¹ B`, which reports a singular `A` as an error, see
    /// [`StateSpace::dc_gain`].
    pub fn dc_gain(&self) -> f64 {
        if self.num.is_zero() {
            return 0.0;
        }
        let kn = self.num.zero_root_multiplicity();
        let kd = self.den.zero_root_multiplicity();
        let n0 = low_coefficient(&self.num);
        let d0 = low_coefficient(&self.den);
        match kn.cmp(&kd) {
            core::cmp::Ordering::Greater => 0.0,
            core::cmp::Ordering::Less => {
                if (n0 > 0.0) == (d0 > 0.0) {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                }
            }
            core::cmp::Ordering::Equal => n0 / d0,
        }
    }
}

impl core::fmt::Display for TransferFunction {
    /// MATLAB-like two-line display `num / den` with 4 significant digits.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let n = self.num.to_string();
        let d = self.den.to_string();
        let w = n.chars().count().max(d.chars().count());
        writeln!(f, "  {n:^w$}")?;
        writeln!(f, "  {}", "-".repeat(w))?;
        write!(f, "  {d:^w$}")
    }
}

/// The lowest non-zero coefficient (the value at 0 after dividing out `s^k`).
fn low_coefficient(p: &Polynomial) -> f64 {
    p.coeffs()
        .iter()
        .rev()
        .copied()
        .find(|&c| c != 0.0)
        .unwrap_or(0.0)
}

/// Coefficients of `Π (s + |λᵢ| + δ)`, `δ = n · eps · ‖M‖_F`: a bound on the magnitude of each
/// coefficient of `poly(M)` and of its rounding error's scale.
fn magnitude_bound(lambda: &[Complex<f64>], m: &DMatrix<f64>) -> Vec<f64> {
    let delta = lambda.len() as f64 * f64::EPSILON * m.norm();
    let roots: Vec<Complex<f64>> = lambda
        .iter()
        .map(|z| Complex::new(-(z.norm() + delta), 0.0))
        .collect();
    Polynomial::from_roots(&roots)
        .map(|p| p.coeffs().to_vec())
        .unwrap_or_else(|_| vec![f64::INFINITY; lambda.len() + 1])
}

/// `x` rounded to `digits` significant digits as text (what a report prints).
#[cfg(test)]
pub(crate) fn sig(x: f64, digits: usize) -> String {
    crate::linear::polynomial::format_sig(x, digits)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equilibrium::{EquilibriumOptions, equilibrium};
    use crate::linear::linearize::linearize;
    use crate::linear::test_models::{Rigid, TiltParams};

    /// The report's Table 4: the transfer function of the channel it built, `C = [1 0 −R3/R2]`
    /// (row 2 of A, the twist rate), at Tm_eq = 1.
    fn report_tf() -> TransferFunction {
        let p = TiltParams::default();
        let eq = equilibrium(&Rigid, &p, &[1.0], &EquilibriumOptions::default()).unwrap();
        let ss = linearize(&Rigid, &p, &eq.x, &[1.0], "twist").unwrap();
        let r = p.r3 / p.r2;
        let ss = ss
            .with_output(
                DMatrix::from_row_slice(1, 3, &[1.0, 0.0, -r]),
                DMatrix::zeros(1, 1),
            )
            .unwrap();
        TransferFunction::from_state_space(&ss).unwrap()
    }

    fn round(x: f64, decimals: i32) -> f64 {
        let s = 10f64.powi(decimals);
        (x * s).round() / s
    }

    #[test]
    fn report_table4_transfer_function_to_the_printed_digits() {
        let tf = report_tf();
        // Printed: (0.5 s² + 1.151 s − 5.279e−14) / (s³ + 7.301 s² + 844.8 s + 2817).
        let num = tf.num().coeffs();
        assert_eq!(num.len(), 3, "{num:?}");
        assert_eq!(sig(num[0], 4), "0.5");
        assert_eq!(sig(num[1], 4), "1.151");
        assert_eq!(
            num[2], 0.0,
            "the constant term is an exact zero, not {:e}",
            num[2]
        );
        let den = tf.den().coeffs();
        let printed = ["1", "7.301", "844.8", "2817"];
        for (c, p) in den.iter().zip(printed) {
            assert_eq!(sig(*c, 4), p, "{den:?}");
        }
        assert_eq!(format!("{}", tf.num()), "0.5 s^2 + 1.151 s");
    }

    #[test]
    fn report_table4_poles_and_zeros() {
        let tf = report_tf();
        // Printed poles −1.9567 ± 28.7707i, −3.3878 (4 decimals).
        let mut poles: Vec<_> = tf.poles().to_vec();
        poles.sort_by(|a, b| a.im.total_cmp(&b.im));
        let expect = [(-1.9567, -28.7707), (-3.3878, 0.0), (-1.9567, 28.7707)];
        for (z, (re, im)) in poles.iter().zip(expect) {
            assert_eq!((round(z.re, 4), round(z.im, 4)), (re, im), "{poles:?}");
        }
        assert_eq!(poles[1].im, 0.0);
        // Printed zeros −2.3011, 0.0000: the zero at the origin is exact.
        let zeros = tf.zeros().unwrap();
        assert_eq!(zeros.len(), 2);
        assert_eq!(round(zeros[0].re, 4), -2.3011);
        assert_eq!(zeros[0].im, 0.0);
        assert_eq!(zeros[1], Complex::new(0.0, 0.0));
        // Its DC gain is therefore exactly zero: the channel measures a rate.
        assert_eq!(tf.dc_gain(), 0.0);
    }

    /// The same numbers by an independent route: the hand characteristic polynomial of A
    /// at the closed-form equilibrium. With β₁ = B1/J1, κ = K1/J1, a = K1R2R3/den,
    /// r = R3/R2, c = R2² T′(q3)/den, T′ = c3 + 3β q3²:
    /// det(sI − A) = s³ + (c + β₁) s² + (a r + β₁ c + κ) s + (β₁ a r + κ c);
    /// report channel num = (s² + c s)/J1; twist channel num = (s + c)/J1.
    #[test]
    fn transfer_functions_match_the_hand_polynomials() {
        let p = TiltParams::default();
        // q3 from the cubic R2 β q3³ + (R2 c3 + R3 B1 r) q3 − R3 Tm = 0 (Newton, by hand).
        let r = p.r3 / p.r2;
        let mut q3 = 0.1_f64;
        for _ in 0..50 {
            let g = p.r2 * p.beta * q3.powi(3) + (p.r2 * p.c3 + p.r3 * p.b1 * r) * q3 - p.r3;
            let dg = 3.0 * p.r2 * p.beta * q3 * q3 + (p.r2 * p.c3 + p.r3 * p.b1 * r);
            q3 -= g / dg;
        }
        let dn = p.j2 * p.r3 * p.r3 + p.j3 * p.r2 * p.r2;
        let (b, k, a) = (p.b1 / p.j1, p.k1 / p.j1, p.k1 * p.r2 * p.r3 / dn);
        let c = p.r2 * p.r2 * (p.c3 + 3.0 * p.beta * q3 * q3) / dn;
        let den = [1.0, c + b, a * r + b * c + k, b * a * r + k * c];
        let tf = report_tf();
        for (x, y) in tf.den().coeffs().iter().zip(den) {
            assert!((x - y).abs() <= 1e-12 * y.abs(), "{x} vs {y}");
        }
        let num = [1.0 / p.j1, c / p.j1];
        for (x, y) in tf.num().coeffs().iter().zip(num) {
            assert!((x - y).abs() <= 1e-11 * y.abs(), "{x} vs {y}");
        }
        // Twist channel C = [0 1 0]: relative degree 2, the s² coefficient C·B = 0 is exact.
        let eq = equilibrium(&Rigid, &p, &[1.0], &EquilibriumOptions::default()).unwrap();
        let ss = linearize(&Rigid, &p, &eq.x, &[1.0], "twist").unwrap();
        let tw = TransferFunction::from_state_space(&ss).unwrap();
        assert_eq!(tw.num().degree(), 1, "{:?}", tw.num().coeffs());
        for (x, y) in tw.num().coeffs().iter().zip(num) {
            assert!((x - y).abs() <= 1e-11 * y.abs(), "{x} vs {y}");
        }
        // Its zero is the report's −2.3011, −c.
        let z = tw.zeros().unwrap();
        assert!((z[0].re + c).abs() < 1e-11 && z[0].im == 0.0);
    }

    #[test]
    fn corrected_twist_dc_gain_three_ways() {
        let p = TiltParams::default();
        let eq = equilibrium(&Rigid, &p, &[1.0], &EquilibriumOptions::default()).unwrap();
        let ss = linearize(&Rigid, &p, &eq.x, &[1.0], "twist").unwrap();
        let tf = TransferFunction::from_state_space(&ss).unwrap();
        let g_tf = tf.dc_gain();
        // 1. −C A⁻¹ B: solve A x = B by hand-coded Cramer's rule (independent of the LU route).
        let m = &ss.a;
        let det3 = |m: &DMatrix<f64>| {
            m[(0, 0)] * (m[(1, 1)] * m[(2, 2)] - m[(1, 2)] * m[(2, 1)])
                - m[(0, 1)] * (m[(1, 0)] * m[(2, 2)] - m[(1, 2)] * m[(2, 0)])
                + m[(0, 2)] * (m[(1, 0)] * m[(2, 1)] - m[(1, 1)] * m[(2, 0)])
        };
        let mut m1 = m.clone();
        m1.set_column(1, &ss.b.column(0));
        let x1 = det3(&m1) / det3(m); // the twist component of A⁻¹B
        let g_cramer = -x1;
        assert!(
            (g_tf - g_cramer).abs() <= 1e-12 * g_cramer.abs(),
            "{g_tf} vs {g_cramer}"
        );
        let g_lu = ss.dc_gain().unwrap()[(0, 0)];
        assert!((g_lu - g_cramer).abs() <= 1e-12 * g_cramer.abs());
        // 2. d(q2_eq)/dTm from the closed-form equilibrium: R3 Tm = R2 T(q3) + R3 B1 r q3
        // gives dq3/dTm = R3 / (R2 T′(q3) + R3 B1 r), and K1 q2 = Tm − B1 r q3.
        let r = p.r3 / p.r2;
        let q3 = eq.x[2];
        let dq3 = p.r3 / (p.r2 * (p.c3 + 3.0 * p.beta * q3 * q3) + p.r3 * p.b1 * r);
        let dq2 = (1.0 - p.b1 * r * dq3) / p.k1;
        assert!((g_tf - dq2).abs() <= 1e-12 * dq2.abs(), "{g_tf} vs {dq2}");
        assert_eq!(sig(g_tf, 4), "0.0004084");
    }

    #[test]
    fn dc_gain_at_the_origin() {
        let c = |re| Complex::new(re, 0.0);
        let poly = |r: &[Complex<f64>]| Polynomial::from_roots(r).unwrap();
        // 1/(s(s+1)): integrator, +∞; −1/(s(s+1)): −∞.
        let tf = TransferFunction::new(Polynomial::new(&[1.0]), poly(&[c(0.0), c(-1.0)])).unwrap();
        assert_eq!(tf.dc_gain(), f64::INFINITY);
        let tf = TransferFunction::new(Polynomial::new(&[-1.0]), poly(&[c(0.0), c(-1.0)])).unwrap();
        assert_eq!(tf.dc_gain(), f64::NEG_INFINITY);
        // 2s/(s(s+4)): the origin cancels, gain 2/4.
        let tf =
            TransferFunction::new(Polynomial::new(&[2.0, 0.0]), poly(&[c(0.0), c(-4.0)])).unwrap();
        assert_eq!(tf.dc_gain(), 0.5);
        // A free inertia as a state-space model: pole at 0 is exact, gain +∞ by the TF route,
        // a typed Singular error by the matrix route.
        let ss = StateSpace::siso(&[0.0], &[0.5], &[1.0], 0.0).unwrap();
        let tf = TransferFunction::from_state_space(&ss).unwrap();
        assert_eq!(tf.poles(), &[c(0.0)]);
        assert_eq!(tf.dc_gain(), f64::INFINITY);
        assert!(matches!(ss.dc_gain(), Err(AnalysisError::Singular { .. })));
    }

    #[test]
    fn feedthrough_and_errors() {
        // G = (s + 3)/(s + 1) = 1 + 2/(s + 1): A = −1, B = 1, C = 2, D = 1.
        let ss = StateSpace::siso(&[-1.0], &[1.0], &[2.0], 1.0).unwrap();
        let tf = TransferFunction::from_state_space(&ss).unwrap();
        assert_eq!(tf.num().coeffs(), &[1.0, 3.0]);
        assert_eq!(tf.den().coeffs(), &[1.0, 1.0]);
        assert_eq!(tf.dc_gain(), 3.0);
        // Non-SISO.
        let ss = StateSpace::new(
            DMatrix::from_row_slice(2, 2, &[-1.0, 0.0, 0.0, -2.0]),
            DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, 1.0]),
            DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
            DMatrix::zeros(1, 2),
        )
        .unwrap();
        let e = TransferFunction::from_state_space(&ss).unwrap_err();
        assert!(
            matches!(
                e,
                AnalysisError::NotSiso {
                    b_cols: 2,
                    c_rows: 1,
                    ..
                }
            ),
            "{e}"
        );
        let e = TransferFunction::new(Polynomial::new(&[1.0]), Polynomial::zero()).unwrap_err();
        assert!(matches!(e, AnalysisError::InvalidArgument { .. }), "{e}");
    }
}
