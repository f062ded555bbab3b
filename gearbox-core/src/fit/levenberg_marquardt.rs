//! Levenberg–Marquardt with Moré's scaling and Nielsen's damping update.
//!
//! Minimises `cost(θ) = ½‖r(p(θ))‖²` over the search variables `θ` (one per parameter, see
//! [`Transform`]). Each iteration solves the damped, scaled Gauss–Newton problem
//!
//! ```text
//! min_δ ‖r + J δ‖² + λ ‖D δ‖²,   i.e.   [  J  ] δ ≈ [ −r ]
//!                                       [ √λ D ]     [  0 ]
//! ```
//!
//! by a Householder QR of the `(m + n) × n` augmented matrix (never the normal equations
//! `(JᵀJ + λD²) δ = −Jᵀr`, which square the condition of `J`). `D` is Moré's diagonal
//! scaling: `D_j = max(D_j, ‖J_j‖)` over the iterations, the largest column norm of `J`
//! seen so far (a zero column counts as 1), which makes the iteration invariant to the units
//! of the parameters (J. J. Moré, "The Levenberg–Marquardt algorithm: implementation and
//! theory", *Numerical Analysis*, LNM 630, 1978). With this `D`, `λ` is relative to the
//! diagonal of `JᵀJ`, so the start `λ₀ = initial_damping` is unit-free.
//!
//! The step is judged by the gain ratio `ρ = (cost − cost(θ + δ)) / pred`, with the reduction
//! the linear model predicts, `pred = ½‖Jδ‖² + λ‖Dδ‖²` (equal to `cost − ½‖r + Jδ‖²` for the
//! exact solution, but a sum of squares, so it carries no cancellation). A step with
//! `ρ > 10⁻⁴` is accepted and `λ ← λ · max(⅓, 1 − (2ρ − 1)³)`; a rejected one multiplies
//! `λ` by 2, 4, 8, … on consecutive rejections (Nielsen's update, in `damping.rs`: H. B.
//! Nielsen, "Damping parameter in Marquardt's method", IMM-REP-1999-05, DTU, 1999). A
//! trial point at which the problem fails to evaluate or returns NaN or ∞ is a rejected step
//! too: the larger `λ` shortens the next step towards the accepted point, where the
//! evaluation worked (an ODE solver that fails for a far-off parameter set thus only
//! shortens the step).
//!
//! Stopping rules, MINPACK's (`lmder`), with `cost` at the current point:
//! * [`Convergence::ZeroResidual`]: `cost = 0`;
//! * [`Convergence::CostChange`]: both the actual and the predicted reduction of a step are
//!   at most `ftol · cost`;
//! * [`Convergence::StepSize`]: `‖D δ‖ ≤ xtol · ‖D θ‖`;
//! * [`Convergence::Gradient`]: the largest cosine between `r` and a column of `J`,
//!   `max_j |J_jᵀ r| / (‖J_j‖ ‖r‖)`, is at most `gtol` (unit-free);
//! * the limits [`Convergence::MaxIterations`], [`Convergence::MaxEvaluations`],
//!   [`Convergence::Stalled`] (no evaluable point near the current one, or `λ > 10¹⁵⁰`).
//!
//! A step that would move a log-transformed parameter by more than a factor
//! `e^{max_log_step}`, or a bounded one's angle by more than `π/2`, is not evaluated: `λ` is
//! raised as for a rejected step (see [`LmOptions::max_log_step`]).

use nalgebra::{DMatrix, DVector};

use super::damping::Damping;
use super::error::{EvalError, FitError};
use super::options::{Convergence, LmOptions};
use super::statistics::{Thresholds, statistics};
use super::transform::Transform;
use super::{FitResult, Residuals};

/// Accepted when the gain ratio exceeds this (Moré's `10⁻⁴`).
const ACCEPT: f64 = 1e-4;

/// Beyond this damping the step is at rounding level: the search has stalled.
const MAX_DAMPING: f64 = 1e150;

/// Fit `p` to minimise `½‖r(p)‖²` by Levenberg–Marquardt (see the
/// [module documentation](self)), then estimate the covariance, intervals and
/// identifiability at the optimum ([`statistics`](mod@super::statistics)).
///
/// `problem` returns `r` and `J = ∂r/∂p` in the original parameters; `transforms` holds one
/// [`Transform`] per parameter (the search variable of each), and `p0` the start.
///
/// Errors: invalid inputs or options ([`FitError::NoParameters`],
/// [`FitError::LengthMismatch`], [`FitError::TooFewResiduals`],
/// [`FitError::NonFiniteStart`], [`FitError::InvalidBounds`],
/// [`FitError::StartOutsideBounds`], [`FitError::NonPositiveLogStart`],
/// [`FitError::InvalidOption`]); the start point does not evaluate or is not finite
/// ([`FitError::StartEvaluation`], [`FitError::NonFiniteStartResiduals`]); the problem
/// returns a wrong shape ([`FitError::Shape`]). A failure at a trial point is never an error.
///
/// ```
/// use gearbox_core::fit::{FnResiduals, LmOptions, Transform, levenberg_marquardt};
/// use gearbox_core::nalgebra::{DMatrix, DVector};
///
/// // y = a·exp(−b t) sampled exactly at a = 2, b = 0.7, with a small alternating error.
/// let t: Vec<f64> = (0..20).map(|i| 0.25 * i as f64).collect();
/// let y: Vec<f64> = t
///     .iter()
///     .enumerate()
///     .map(|(i, &t)| 2.0 * (-0.7 * t).exp() + if i % 2 == 0 { 1e-3 } else { -1e-3 })
///     .collect();
/// let mut problem = FnResiduals::new(t.len(), |p: &[f64]| {
///     let (a, b) = (p[0], p[1]);
///     let r = DVector::from_fn(t.len(), |i, _| a * (-b * t[i]).exp() - y[i]);
///     // ∂r/∂a = e^{−bt}, ∂r/∂b = −a t e^{−bt}
///     let j = DMatrix::from_fn(t.len(), 2, |i, k| {
///         let e = (-b * t[i]).exp();
///         if k == 0 { e } else { -a * t[i] * e }
///     });
///     Ok((r, j))
/// });
/// // b is a rate, positive: search its logarithm. Start 10× off.
/// let fit = levenberg_marquardt(
///     &mut problem,
///     &[1.0, 7.0],
///     &[Transform::None, Transform::Log],
///     &LmOptions::default(),
/// )?;
/// assert!(fit.converged.is_converged() && fit.identifiable());
/// assert!((fit.p[0] - 2.0).abs() < 1e-2 && (fit.p[1] - 0.7).abs() < 1e-2);
/// let (lo, hi) = fit.ci95[1];
/// assert!(lo < fit.p[1] && fit.p[1] < hi);
/// # Ok::<(), gearbox_core::fit::FitError>(())
/// ```
pub fn levenberg_marquardt<R: Residuals + ?Sized>(
    problem: &mut R,
    p0: &[f64],
    transforms: &[Transform],
    opts: &LmOptions,
) -> Result<FitResult, FitError> {
    let (m, n) = (problem.residual_count(), p0.len());
    check_inputs(m, p0, transforms)?;
    opts.check()?;

    /* the start */
    let mut search = Search {
        problem,
        transforms,
        m,
        n,
        evaluations: 0,
    };
    let theta0: Vec<f64> = p0
        .iter()
        .zip(transforms)
        .map(|(&p, t)| t.theta(p))
        .collect();
    let mut x = match search.evaluate(theta0, p0.to_vec())? {
        Trial::Point(x) => x,
        Trial::Failed(source) => {
            return Err(FitError::StartEvaluation {
                p: p0.to_vec(),
                source,
            });
        }
        Trial::NonFinite { what, value } => {
            return Err(FitError::NonFiniteStartResiduals {
                what,
                value,
                p: p0.to_vec(),
            });
        }
    };
    let mut d = DVector::from_fn(n, |j, _| {
        let c = x.jt.column(j).norm();
        if c > 0.0 { c } else { 1.0 }
    });
    let mut damping = Damping::new(opts.initial_damping);
    let (mut iterations, mut rejected, mut failed) = (0, 0, 0);

    /* the iteration */
    let converged = 'search: loop {
        if x.cost == 0.0 {
            break Convergence::ZeroResidual;
        }
        if gradient_cosine(&x.jt, &x.r) <= opts.gtol {
            break Convergence::Gradient;
        }
        if iterations >= opts.max_iter {
            break Convergence::MaxIterations;
        }
        // Trial steps from x until one is accepted.
        loop {
            if search.evaluations >= opts.max_evaluations {
                break 'search Convergence::MaxEvaluations;
            }
            if damping.lambda > MAX_DAMPING {
                break 'search Convergence::Stalled;
            }
            let lambda = damping.lambda;
            // A step that cannot be taken (rounding made the augmented system singular), is
            // too long for a transformed parameter, or overflows one, is not evaluated.
            let Some(delta) = damped_step(&x.jt, &x.r, &d, lambda)
                .filter(|delta| !too_long(delta, transforms, opts.max_log_step))
            else {
                damping.reject();
                continue;
            };
            let theta: Vec<f64> = x
                .theta
                .iter()
                .zip(delta.iter())
                .map(|(t, s)| t + s)
                .collect();
            let p: Vec<f64> = theta
                .iter()
                .zip(transforms)
                .map(|(&t, map)| map.p(t))
                .collect();
            if p.iter().any(|v| !v.is_finite()) {
                damping.reject();
                continue;
            }
            let d_delta = d.component_mul(&delta).norm();
            let small_step = d_delta <= opts.xtol * d.component_mul(&x.theta_vector()).norm();
            let Trial::Point(xt) = search.evaluate(theta, p)? else {
                failed += 1;
                rejected += 1;
                damping.reject();
                if small_step {
                    break 'search Convergence::Stalled;
                }
                continue;
            };
            let actual = x.cost - xt.cost;
            let predicted = 0.5 * (&x.jt * &delta).norm_squared() + lambda * d_delta * d_delta;
            let rho = if predicted > 0.0 {
                actual / predicted
            } else {
                -1.0
            };
            let small_cost = actual.abs() <= opts.ftol * x.cost && predicted <= opts.ftol * x.cost;
            if rho > ACCEPT {
                x = xt;
                iterations += 1;
                for j in 0..n {
                    d[j] = d[j].max(x.jt.column(j).norm());
                }
                damping.accept(rho);
                if x.cost == 0.0 {
                    break 'search Convergence::ZeroResidual;
                }
                if small_cost {
                    break 'search Convergence::CostChange;
                }
                if small_step {
                    break 'search Convergence::StepSize;
                }
                break;
            }
            rejected += 1;
            damping.reject();
            if small_cost {
                break 'search Convergence::CostChange;
            }
            if small_step {
                break 'search Convergence::StepSize;
            }
        }
    };

    /* statistics at the optimum, in the original parameters */
    let stats = statistics(
        &x.r,
        &x.jp,
        &x.p,
        transforms,
        Thresholds {
            singular_tol: opts.singular_tol,
            correlation_tol: opts.correlation_tol,
            scale: opts.error_scale,
        },
    )?;
    Ok(FitResult {
        rms: (2.0 * x.cost / m as f64).sqrt(),
        cost: x.cost,
        p: x.p,
        residuals: x.r,
        iterations,
        evaluations: search.evaluations,
        rejected,
        failed_evaluations: failed,
        converged,
        dof: stats.dof,
        sigma2: stats.sigma2,
        std_errors: stats.std_errors,
        ci95: stats.ci95,
        ci95_mapped: stats.ci95_mapped,
        covariance: stats.covariance,
        correlation: stats.correlation,
        condition: stats.condition,
        warnings: stats.warnings,
    })
}

/// The checks of the inputs, in the order of the arguments.
fn check_inputs(m: usize, p0: &[f64], transforms: &[Transform]) -> Result<(), FitError> {
    let n = p0.len();
    if n == 0 {
        return Err(FitError::NoParameters);
    }
    if transforms.len() != n {
        return Err(FitError::LengthMismatch {
            what: "transforms",
            got: transforms.len(),
            expected: n,
            per: "one per parameter in p0",
        });
    }
    if m < n {
        return Err(FitError::TooFewResiduals {
            residuals: m,
            parameters: n,
        });
    }
    for (index, &value) in p0.iter().enumerate() {
        if !value.is_finite() {
            return Err(FitError::NonFiniteStart { index, value });
        }
        transforms[index].check_start(index, value)?;
    }
    Ok(())
}

/// An evaluated point.
struct Point {
    /// Search variables.
    theta: Vec<f64>,
    /// Parameters `p(θ)`.
    p: Vec<f64>,
    /// Residuals.
    r: DVector<f64>,
    /// `∂r/∂p`, as the problem returned it.
    jp: DMatrix<f64>,
    /// `∂r/∂θ = ∂r/∂p · diag(dp/dθ)`.
    jt: DMatrix<f64>,
    /// `½‖r‖²`.
    cost: f64,
}

impl Point {
    fn theta_vector(&self) -> DVector<f64> {
        DVector::from_column_slice(&self.theta)
    }
}

/// The outcome of evaluating at a point.
enum Trial {
    Point(Point),
    /// The problem's error.
    Failed(EvalError),
    /// A NaN or ∞ in `r` or `J`.
    NonFinite {
        what: String,
        value: f64,
    },
}

/// The problem, with the transforms and the evaluation count.
struct Search<'a, R: ?Sized> {
    problem: &'a mut R,
    transforms: &'a [Transform],
    m: usize,
    n: usize,
    evaluations: usize,
}

impl<R: Residuals + ?Sized> Search<'_, R> {
    /// Evaluate at `theta` (with `p = p(θ)` given, so the start is evaluated at exactly
    /// `p0`). A wrong shape is an error; everything else that goes wrong is a [`Trial`].
    fn evaluate(&mut self, theta: Vec<f64>, p: Vec<f64>) -> Result<Trial, FitError> {
        self.evaluations += 1;
        let (r, jp) = match self.problem.eval(&p) {
            Ok(v) => v,
            Err(e) => return Ok(Trial::Failed(e)),
        };
        let shape = |what, (got_rows, got_cols): (usize, usize), expected_cols| FitError::Shape {
            what,
            got_rows,
            got_cols,
            expected_rows: self.m,
            expected_cols,
            p: p.clone(),
        };
        if r.len() != self.m {
            return Err(shape("the residual vector r", (r.len(), 1), 1));
        }
        if jp.shape() != (self.m, self.n) {
            return Err(shape("the Jacobian J", jp.shape(), self.n));
        }
        if let Some(i) = r.iter().position(|v| !v.is_finite()) {
            return Ok(Trial::NonFinite {
                what: format!("residual r[{i}]"),
                value: r[i],
            });
        }
        if let Some(k) = jp.iter().position(|v| !v.is_finite()) {
            let (i, j) = (k % self.m, k / self.m); // column-major
            return Ok(Trial::NonFinite {
                what: format!("Jacobian entry J[{i}, {j}] = ∂r[{i}]/∂p[{j}]"),
                value: jp[(i, j)],
            });
        }
        let mut jt = jp.clone();
        for (j, map) in self.transforms.iter().enumerate() {
            let slope = map.dp_dtheta(theta[j]);
            jt.column_mut(j).scale_mut(slope);
        }
        let cost = 0.5 * r.norm_squared();
        Ok(Trial::Point(Point {
            theta,
            p,
            r,
            jp,
            jt,
            cost,
        }))
    }
}

/// The step `δ` minimising `‖r + Jδ‖² + λ‖Dδ‖²`, by Householder QR of `[J; √λ D]`; `None`
/// when `R` is singular or the step not finite.
fn damped_step(
    jac: &DMatrix<f64>,
    r: &DVector<f64>,
    d: &DVector<f64>,
    lambda: f64,
) -> Option<DVector<f64>> {
    let (m, n) = jac.shape();
    let root = lambda.sqrt();
    let mut a = DMatrix::zeros(m + n, n);
    a.rows_mut(0, m).copy_from(jac);
    for j in 0..n {
        a[(m + j, j)] = root * d[j];
    }
    let mut b = DVector::zeros(m + n);
    b.rows_mut(0, m).copy_from(&(-r));
    let qr = a.qr();
    qr.q_tr_mul(&mut b);
    let delta = qr.r().solve_upper_triangular(&b.rows(0, n).into_owned())?;
    delta.iter().all(|v| v.is_finite()).then_some(delta)
}

/// Whether a step moves a [`Transform::Log`] parameter's logarithm by more than `max_log`
/// or a [`Transform::Bounded`] one's angle by more than `π/2` (half its period's range: a
/// longer step folds back over the interval, where the linear model means nothing).
fn too_long(delta: &DVector<f64>, transforms: &[Transform], max_log: f64) -> bool {
    delta.iter().zip(transforms).any(|(s, map)| match map {
        Transform::None => false,
        Transform::Log => s.abs() > max_log,
        Transform::Bounded { .. } => s.abs() > std::f64::consts::FRAC_PI_2,
    })
}

/// `max_j |J_jᵀ r| / (‖J_j‖ ‖r‖)` over the nonzero columns (0 for a zero residual).
fn gradient_cosine(jac: &DMatrix<f64>, r: &DVector<f64>) -> f64 {
    let rn = r.norm();
    if rn == 0.0 {
        return 0.0;
    }
    jac.column_iter()
        .filter_map(|c| {
            let cn = c.norm();
            (cn > 0.0).then(|| c.dot(r).abs() / (cn * rn))
        })
        .fold(0.0, f64::max)
}
