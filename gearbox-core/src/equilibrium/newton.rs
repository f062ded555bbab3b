//! Damped Newton for `F(x) = 0` with an exact Jacobian, the iteration behind every
//! equilibrium.
//!
//! Newton's iteration `x ← x + λ Δ`, `A(x) Δ = −f(x)`, with `A = ∂f/∂x` the exact dual-number
//! Jacobian ([`crate::jacobian_x`]) and the step length `λ ∈ {1, ½, ¼, …}` chosen by
//! backtracking until the Armijo condition on the residual norm holds:
//! `‖f(x + λΔ)‖₂ ≤ (1 − 10⁻⁴ λ) ‖f(x)‖₂` (Dennis & Schnabel, *Numerical Methods for
//! Unconstrained Optimization and Nonlinear Equations*, 1983, §6.3; the Newton direction is a
//! descent direction of `½‖f‖²`). Near the root the full step is taken and convergence is
//! quadratic.
//!
//! Stopping rule (either suffices):
//! * the Newton step is small: `‖Δ‖∞ ≤ xtol · ‖x + Δ‖∞` (the full step is then taken, so the
//!   returned point is one Newton step past that test, at rounding level), or
//! * the residual is small: `‖f(x)‖∞ ≤ ftol`.
//!
//! Failure is typed: [`AnalysisError::NoConvergence`] (iteration cap, or the line search
//! found no decrease in `max_halvings` halvings, which is what happens when `f` has no root
//! nearby), [`AnalysisError::Singular`] (the Jacobian is singular to working precision at an
//! iterate: try another initial guess, or the model has no isolated equilibrium, e.g. a free
//! inertia driven by a constant torque), [`AnalysisError::NotFiniteEquations`] (`f` or its
//! Jacobian has NaN or ∞ entries at an iterate: the rows are named).

use nalgebra::{SMatrix, SVector};

use super::{Equilibrium, EquilibriumOptions};
use crate::error::{AnalysisError, check_finite};
#[cfg(doc)]
use crate::model::Model;

/// Damped Newton for `F(x) = 0` given `fj(x) = (F(x), ∂F/∂x (x))`.
///
/// This is the iteration behind [`equilibrium`](fn@super::equilibrium), exposed for systems
/// that are not a [`Model`] (and for testing the iteration on functions with known roots or
/// none).
pub fn newton<const N: usize, FJ>(
    mut fj: FJ,
    opts: &EquilibriumOptions<N>,
) -> Result<Equilibrium<N>, AnalysisError>
where
    FJ: FnMut(&SVector<f64, N>) -> (SVector<f64, N>, SMatrix<f64, N, N>),
{
    const CTX: &str = "equilibrium (Newton)";
    check_finite(opts.x0.as_slice(), "x0", CTX)?;
    for (name, v) in [("xtol", opts.xtol), ("ftol", opts.ftol)] {
        if !(v >= 0.0 && v.is_finite()) {
            return Err(AnalysisError::InvalidArgument {
                name,
                context: CTX,
                reason: format!("must be finite and ≥ 0, got {v}"),
            });
        }
    }
    let mut x = opts.x0;
    let (mut f, mut jac) = fj(&x);
    let mut iterations = 0;
    loop {
        super::not_finite::check(&x, &f, &jac)?;
        let res = f.amax();
        if res <= opts.ftol {
            return Ok(Equilibrium {
                x,
                residual: res,
                iterations,
            });
        }
        if iterations >= opts.max_iter {
            return Err(AnalysisError::NoConvergence {
                iterations,
                residual: res,
                reason: "iteration cap reached",
            });
        }
        iterations += 1;
        let dx = solve(&jac, &(-f))?;
        let x_full = x + dx;
        if dx.amax() <= opts.xtol * x_full.amax() {
            let (f_new, _) = fj(&x_full);
            return Ok(Equilibrium {
                x: x_full,
                residual: f_new.amax(),
                iterations,
            });
        }
        // Backtracking line search on ‖f‖₂.
        let norm0 = f.norm();
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..=opts.max_halvings {
            let xt = x + dx * lambda;
            let (ft, jt) = fj(&xt);
            if ft.iter().all(|v| v.is_finite()) && ft.norm() <= (1.0 - 1e-4 * lambda) * norm0 {
                accepted = Some((xt, ft, jt));
                break;
            }
            lambda *= 0.5;
        }
        match accepted {
            Some((xt, ft, jt)) => {
                x = xt;
                f = ft;
                jac = jt;
            }
            None => {
                return Err(AnalysisError::NoConvergence {
                    iterations,
                    residual: res,
                    reason: "line search found no decrease of ‖f‖ along the Newton direction",
                });
            }
        }
    }
}

/// Solve `J Δ = r` by LU with partial pivoting; singular when a pivot is below
/// `N · eps · max|pivot|`.
///
/// The factorisation and the substitutions are nalgebra's `LU::new` and `LU::solve`
/// operation for operation (pivot: the first largest `|a|` of the column; multipliers by the
/// reciprocal of the pivot, `l = a · (1/p)`; updates `a − l·u`; a zero column skipped), on
/// the stack: the same `Δ` to the last bit without the five heap allocations per iteration
/// of a `DMatrix` LU (nalgebra's `LU` on an `SMatrix` needs `DimMin` bounds that would leak
/// into every caller).
fn solve<const N: usize>(
    jac: &SMatrix<f64, N, N>,
    r: &SVector<f64, N>,
) -> Result<SVector<f64, N>, AnalysisError> {
    let singular = |rcond: f64| AnalysisError::Singular {
        what: "Jacobian ∂f/∂x",
        context: "equilibrium (Newton step)",
        rcond,
    };
    if jac.iter().any(|v| !v.is_finite()) {
        return Err(singular(0.0));
    }
    let mut lu = *jac;
    // The row swaps in the order made (nalgebra's `PermutationSequence`).
    let mut swaps = [(0_usize, 0_usize); N];
    let mut n_swaps = 0;
    for i in 0..N {
        let mut piv = i;
        let mut big = lu[(i, i)].abs();
        for k in i + 1..N {
            let v = lu[(k, i)].abs();
            if v > big {
                big = v;
                piv = k;
            }
        }
        let diag = lu[(piv, i)];
        if diag == 0.0 {
            continue;
        }
        if piv != i {
            swaps[n_swaps] = (i, piv);
            n_swaps += 1;
            lu.swap_rows(i, piv);
        }
        let inv_diag = 1.0 / diag;
        for k in i + 1..N {
            lu[(k, i)] *= inv_diag;
        }
        for c in i + 1..N {
            let u = lu[(i, c)];
            for k in i + 1..N {
                lu[(k, c)] -= u * lu[(k, i)];
            }
        }
    }
    let (mut lo, mut hi) = (f64::INFINITY, 0.0_f64);
    for i in 0..N {
        let d = lu[(i, i)].abs();
        lo = lo.min(d);
        hi = hi.max(d);
    }
    let rcond = if hi > 0.0 { lo / hi } else { 0.0 };
    if rcond <= N as f64 * f64::EPSILON {
        return Err(singular(rcond));
    }
    let mut x = *r;
    for &(a, b) in &swaps[..n_swaps] {
        x.swap_rows(a, b);
    }
    // L (unit diagonal), then U, by columns as nalgebra's triangular solves.
    for i in 0..N.saturating_sub(1) {
        let c = x[i];
        for k in i + 1..N {
            x[k] -= c * lu[(k, i)];
        }
    }
    for i in (0..N).rev() {
        let d = lu[(i, i)];
        if d == 0.0 {
            return Err(singular(0.0));
        }
        let c = x[i] / d;
        x[i] = c;
        for k in 0..i {
            x[k] -= c * lu[(k, i)];
        }
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use nalgebra::{DMatrix, DVector, SMatrix, SVector};

    /// The stack LU gives nalgebra's `DMatrix` LU solution bit for bit, pivoting included.
    #[test]
    fn stack_solve_is_nalgebras_lu_to_the_bit() {
        let mut s: u64 = 12345;
        let mut next = || {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        for case in 0..500 {
            let mut a = SMatrix::<f64, 4, 4>::from_fn(|_, _| next() * 10f64.powi((case % 7) - 3));
            if case % 5 == 0 {
                a[(0, 0)] = 0.0; // a pivot that must be swapped
            }
            let r = SVector::<f64, 4>::from_fn(|_, _| next());
            let lu = DMatrix::from_column_slice(4, 4, a.as_slice()).lu();
            let want = lu.solve(&DVector::from_column_slice(r.as_slice())).unwrap();
            let got = super::solve(&a, &r).unwrap();
            for i in 0..4 {
                assert_eq!(got[i].to_bits(), want[i].to_bits(), "case {case}, {i}");
            }
        }
    }
}
