//! Eigenvalues of a real square matrix, the routine behind poles, zeros and polynomial roots:
//! diagonal balancing (Parlett & Reinsch, "Balancing a matrix for calculation of eigenvalues
//! and eigenvectors", Numer. Math. 13, 1969; LAPACK `dgebal`), then the real Schur form
//! (nalgebra's Francis double-shift QR) with an iteration cap.

use nalgebra::{Complex, DMatrix, Schur};

use crate::error::AnalysisError;

/// Iteration cap of the Schur QR iteration, per unit of matrix order (LAPACK uses 30 per
/// eigenvalue).
const SCHUR_ITER_PER_ORDER: usize = 100;

/// Relative size, per unit of matrix order, below which a real or imaginary part of an
/// eigenvalue is rounding noise and is set to an exact zero: `|Re λ| ≤ ZERO_REL · n ·
/// ‖A_bal‖_F` (`A_bal` the balanced matrix). The eigenvalues of a matrix are only known to
/// about `eps · ‖A‖ · cond(λ)`, so a part below this bound has no significant digit.
pub const ZERO_REL: f64 = 1.0e3 * f64::EPSILON;

/// Diagonal similarity `D⁻¹ A D` with powers of 2 that makes row and column norms
/// comparable (Parlett & Reinsch 1969; the scaling half of LAPACK `dgebal`). Exact in
/// floating point, it leaves the eigenvalues unchanged and reduces `‖A‖`, which is what
/// bounds their rounding errors. Companion matrices in particular need it.
pub fn balance(a: &DMatrix<f64>) -> DMatrix<f64> {
    const RADIX: f64 = 2.0;
    let n = a.nrows();
    let mut m = a.clone();
    let mut done = false;
    let mut sweeps = 0;
    while !done && sweeps < 100 {
        done = true;
        sweeps += 1;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += m[(j, i)].abs();
                    r += m[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let g = r / RADIX;
            while c < g {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            let g = r * RADIX;
            while c > g {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            if (c + r) / f < 0.95 * s {
                done = false;
                for j in 0..n {
                    m[(i, j)] /= f;
                }
                for j in 0..n {
                    m[(j, i)] *= f;
                }
            }
        }
    }
    m
}

/// Eigenvalues of a real square matrix: balancing, then the real Schur form.
///
/// Conjugate pairs are adjacent, the one with `Im > 0` first, in the order the QR
/// iteration deflates them. Real and imaginary parts with `|·| ≤ ZERO_REL · n ·
/// ‖A_bal‖_F` are set to exact zeros (a rigid-body mode is `0`, not `1e-17`).
///
/// `what` and `context` name the matrix and the caller in errors:
/// [`AnalysisError::NonFinite`] for a NaN/∞ entry, [`AnalysisError::Dimension`] for a
/// non-square matrix, [`AnalysisError::EigenFailed`] if the QR iteration exceeds
/// `100·n` iterations.
pub fn eigenvalues(
    a: &DMatrix<f64>,
    what: &'static str,
    context: &'static str,
) -> Result<Vec<Complex<f64>>, AnalysisError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(AnalysisError::Dimension {
            context,
            what,
            got: format!("{}×{}", a.nrows(), a.ncols()),
            expected: "square".into(),
        });
    }
    if let Some(k) = a.iter().position(|x| !x.is_finite()) {
        return Err(AnalysisError::NonFinite {
            what,
            index: (k % n) * n + k / n,
            value: a[k],
            context,
        });
    }
    if n == 0 {
        return Ok(Vec::new());
    }
    let ab = balance(a);
    let scale = ab.norm();
    let schur = Schur::try_new(ab, f64::EPSILON, SCHUR_ITER_PER_ORDER * n.max(1))
        .ok_or(AnalysisError::EigenFailed { what, n, context })?;
    let tol = ZERO_REL * n as f64 * scale;
    let snap = |x: f64| if x.abs() <= tol { 0.0 } else { x };
    Ok(schur
        .complex_eigenvalues()
        .iter()
        .map(|z| Complex::new(snap(z.re), snap(z.im)))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balancing_keeps_eigenvalues_and_nan_is_rejected() {
        let a = DMatrix::from_row_slice(3, 3, &[1.0, 1e6, 0.0, 1e-6, 2.0, 1e4, 0.0, 1e-4, 3.0]);
        let b = balance(&a);
        assert!(b.norm() < a.norm());
        let ta: f64 = (0..3).map(|i| a[(i, i)]).sum();
        let tb: f64 = (0..3).map(|i| b[(i, i)]).sum();
        assert_eq!(ta, tb);
        let mut bad = a.clone();
        bad[(1, 2)] = f64::NAN;
        let e = eigenvalues(&bad, "A", "test").unwrap_err();
        assert!(
            matches!(e, AnalysisError::NonFinite { index: 5, .. }),
            "{e}"
        );
    }
}
