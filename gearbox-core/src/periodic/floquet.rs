//! Floquet multipliers, characteristic exponents and the stability verdict of a periodic
//! orbit, from its monodromy matrix.
//!
//! **Floquet's theorem** (e.g. Hartman, *Ordinary Differential Equations*, 1964, IV.6): the
//! fundamental matrix of `ẏ = A(t) y` with `A` of period `T` is `Φ(t) = P(t) e^{tR}` with `P`
//! `T`-periodic, so `Φ(T) = e^{TR}`: a perturbation of the orbit is multiplied per period by
//! the eigenvalues `μ` of the monodromy matrix `Φ(T)`, the **Floquet multipliers**. The
//! **characteristic exponents** are `ρ = log(μ)/T` (principal branch, so `Im ρ ∈ (−π/T, π/T]`).
//! For constant `A`, `μ = e^{λT}` for the eigenvalues `λ` of `A`.
//!
//! **Poincaré reduction.** On the orbit of an autonomous system `f(x(T))` is an eigenvector of
//! `Φ` with multiplier 1 (a shift along the orbit returns shifted). The multipliers that
//! decide stability are those of the Poincaré map on the section `x_s = const`: a
//! perturbation `δx0` in the section (`δx0_s = 0`) arrives as `Φ δx0` and returns to the
//! section `δt = −(Φ δx0)_s / f_s` later, at `(I − f e_sᵀ / f_s) Φ δx0`. That matrix has a
//! zero row `s`; deleting row and column `s` leaves the `(N−1)×(N−1)` linearised Poincaré
//! map [`poincare_monodromy`], whose eigenvalues are the other `N − 1` multipliers of `Φ`.
//!
//! **Verdict** ([`stability`]): with `ρ_max` the largest modulus of the (nontrivial)
//! multipliers and `tol` the tolerance, `Unstable` if `ρ_max > 1 + tol`, `Stable` if
//! `ρ_max < 1 − tol`, otherwise `Marginal` (a multiplier on the unit circle to within `tol`:
//! a neutral direction such as a free rotation, or a bifurcation point).

use nalgebra::{Complex, DMatrix};

use super::PeriodicError;
use crate::linalg::eigenvalues::eigenvalues;

/// Default tolerance of the [`stability`] verdict around modulus 1: a multiplier is on the
/// unit circle when `| |μ| − 1 | ≤ 1e-6`. The multipliers are computed to about the
/// integration tolerance (1e-10 by default), so this leaves a wide margin for rounding while
/// a multiplier whose modulus differs from 1 by one part in a million (a decay of 10⁻⁶ per
/// period) is still called stable or unstable.
pub const STABILITY_TOL: f64 = 1e-6;

/// The stability of a periodic orbit from its nontrivial Floquet multipliers.
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stability {
    /// All multipliers strictly inside the unit circle (by more than the tolerance).
    Stable,
    /// A multiplier outside the unit circle (by more than the tolerance).
    Unstable,
    /// None outside, at least one on the unit circle to within the tolerance.
    Marginal,
}

impl Stability {
    /// `"stable"`, `"unstable"` or `"marginal"` (the JSON and table spelling).
    pub fn as_str(self) -> &'static str {
        match self {
            Stability::Stable => "stable",
            Stability::Unstable => "unstable",
            Stability::Marginal => "marginal",
        }
    }
}

/// The eigenvalues of the monodromy matrix, sorted by modulus, largest first (a conjugate
/// pair with the positive imaginary part first).
///
/// Errors: [`PeriodicError::Eigen`] for a non-square or non-finite matrix or a QR iteration
/// that does not converge.
pub fn floquet_multipliers(monodromy: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, PeriodicError> {
    let mut mu = eigenvalues(monodromy, "monodromy matrix", "Floquet multipliers")?;
    mu.sort_by(|a, b| b.norm().total_cmp(&a.norm()).then(b.im.total_cmp(&a.im)));
    Ok(mu)
}

/// The characteristic exponents `log(μ)/T` of the multipliers (principal branch of the
/// complex logarithm; a zero multiplier gives `−∞`).
pub fn characteristic_exponents(multipliers: &[Complex<f64>], period: f64) -> Vec<Complex<f64>> {
    multipliers
        .iter()
        .map(|m| Complex::new(m.norm().ln() / period, m.arg() / period))
        .collect()
}

/// The largest modulus among the multipliers (`0` for none).
pub fn spectral_radius(multipliers: &[Complex<f64>]) -> f64 {
    multipliers.iter().map(|m| m.norm()).fold(0.0, f64::max)
}

/// The verdict from the nontrivial multipliers (see the module documentation): `Unstable`
/// above `1 + tol`, `Stable` below `1 − tol`, `Marginal` in between. No multipliers (a
/// one-state cyclic system) is `Marginal`: nothing contracts.
pub fn stability(multipliers: &[Complex<f64>], tol: f64) -> Stability {
    let rho = spectral_radius(multipliers);
    if multipliers.is_empty() {
        Stability::Marginal
    } else if rho > 1.0 + tol {
        Stability::Unstable
    } else if rho < 1.0 - tol {
        Stability::Stable
    } else {
        Stability::Marginal
    }
}

/// The linearised Poincaré map on the section `x_state = const`: `(I − f e_sᵀ / f_s) Φ` with
/// row and column `state` deleted, `(N−1)×(N−1)` (see the module documentation). `flow_end`
/// is `f(T, x(T))`.
///
/// Errors: [`PeriodicError::InvalidInput`] for mismatched sizes or `state ≥ N`,
/// [`PeriodicError::TangentSection`] if `f_s` is zero or not finite.
pub fn poincare_monodromy(
    monodromy: &DMatrix<f64>,
    flow_end: &[f64],
    state: usize,
) -> Result<DMatrix<f64>, PeriodicError> {
    let n = monodromy.nrows();
    if monodromy.ncols() != n || flow_end.len() != n || state >= n {
        return Err(PeriodicError::InvalidInput {
            what: format!(
                "Poincaré map: monodromy {}×{}, flow {} entries, section state {state}",
                monodromy.nrows(),
                monodromy.ncols(),
                flow_end.len()
            ),
        });
    }
    let fs = flow_end[state];
    if fs == 0.0 || !fs.is_finite() {
        return Err(PeriodicError::TangentSection { state, rate: fs });
    }
    let others: Vec<usize> = (0..n).filter(|&i| i != state).collect();
    Ok(DMatrix::from_fn(n - 1, n - 1, |r, c| {
        let (i, j) = (others[r], others[c]);
        monodromy[(i, j)] - flow_end[i] / fs * monodromy[(state, j)]
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verdicts_and_exponents() {
        let c = |re: f64, im: f64| Complex::new(re, im);
        assert_eq!(
            stability(&[c(0.5, 0.5), c(0.2, 0.0)], STABILITY_TOL),
            Stability::Stable
        );
        assert_eq!(
            stability(&[c(-1.01, 0.0)], STABILITY_TOL),
            Stability::Unstable
        );
        assert_eq!(
            stability(&[c(1.0, 0.0), c(0.3, 0.0)], STABILITY_TOL),
            Stability::Marginal
        );
        assert_eq!(
            stability(&[c(0.0, 1.0)], STABILITY_TOL),
            Stability::Marginal
        );
        // ρ = log(μ)/T: μ = e^{(−0.1 + 2i)·0.5}.
        let t = 0.5;
        let mu = (c(-0.1, 2.0) * t).exp();
        let rho = characteristic_exponents(&[mu], t)[0];
        assert!((rho - c(-0.1, 2.0)).norm() < 1e-14);
    }

    #[test]
    fn poincare_map_of_a_rotation_with_a_contracting_direction() {
        // A monodromy with f = (1, 0) an eigenvector of eigenvalue 1 (the flow along x_0) and
        // the block [[0.5, 0.1], [0, 0.25]] transverse to it.
        let phi = DMatrix::from_row_slice(3, 3, &[1.0, 0.3, 0.7, 0.0, 0.5, 0.1, 0.0, 0.0, 0.25]);
        let p = poincare_monodromy(&phi, &[2.0, 0.0, 0.0], 0).unwrap();
        assert_eq!(p, DMatrix::from_row_slice(2, 2, &[0.5, 0.1, 0.0, 0.25]));
        let mu = floquet_multipliers(&p).unwrap();
        assert!((mu[0].re - 0.5).abs() < 1e-15 && (mu[1].re - 0.25).abs() < 1e-15);
        assert!(matches!(
            poincare_monodromy(&phi, &[0.0, 1.0, 0.0], 0),
            Err(PeriodicError::TangentSection { state: 0, .. })
        ));
    }
}
