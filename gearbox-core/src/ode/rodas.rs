//! The stiff solver: the Rosenbrock method Rodas4 (RODAS of Hairer & Wanner) with the
//! system's exact Jacobian, its embedded third-order error estimate and its continuous
//! output.
//!
//! # The method (Hairer & Wanner, *Solving Ordinary Differential Equations II*, 2nd ed.,
//! Springer 1996, §IV.7, and the code RODAS)
//!
//! A six-stage, L-stable, stiffly accurate Rosenbrock method of order 4 with an embedded
//! method of order 3, in the transformed variables `uᵢ` (eq. IV.7.25) that need no
//! matrix–vector products:
//!
//! ```text
//! (I/(γh) − J) uᵢ = f(t + αᵢh, y + Σⱼ<ᵢ aᵢⱼ uⱼ) + Σⱼ<ᵢ (cᵢⱼ/h) uⱼ + γᵢ h ∂f/∂t,   i = 1..6
//! y₁ = y + Σⱼ₌₁⁴ a₅ⱼ uⱼ + u₅ + u₆,   err = u₆
//! ```
//!
//! (stiffly accurate: `y₁` is the argument of stage 6 plus `u₆`; `α₅ = α₆ = 1`, `γ₅ = γ₆ = 0`)
//! with `γ = 1/4`, `J = ∂f/∂y(t, y)` from [`OdeSystem::jacobian`]. One LU decomposition of
//! `I/(γh) − J` per step attempt; a rejected step keeps the Jacobian and refactorises with the
//! new `h`.
//!
//! * **Error norm**: Hairer's RMS norm of `u₆` with `skᵢ = atol + rtol·max(|yᵢ|, |y₁ᵢ|)`.
//! * **Step control**: `h_new = h / max(1/fac_max, min(1/fac_min, err^(1/4)/safety))`, with
//!   Gustafsson's predictive controller after the first accepted step (Hairer & Wanner II,
//!   eq. IV.8.21): `fac = max(fac, (h_acc/h)(err²/err_acc)^(1/4)/safety)`. After a
//!   rejection the next step may not grow.
//! * **Continuous output** (the `d`-coefficients of RODAS, order 3):
//!   `y(t + θh) = (1 − θ) y + θ (y₁ + (1 − θ)(r₃ + θ r₄))`.
//! * **Time derivative** `∂f/∂t(t, y)`, once per step with the Jacobian: the exact one when
//!   [`OdeSystem::time_derivative`] returns it; else the forward difference of RODAS,
//!   `δ = sqrt(eps·max(1e-5, |t|))`, one extra evaluation per step (exactly zero for an
//!   autonomous system); none at all with [`RodasOptions::autonomous`], which asserts
//!   `∂f/∂t = 0`.
//! * **Singular iteration matrix**: as RODAS does, `h` is halved and the factorisation
//!   retried, at most five times in a row, then [`SolveError::SingularMatrix`].
//!
//! The iteration matrix is factorised by [`lu`](mod@crate::linalg::lu) (on the stack up to
//! [`STACK_LU_MAX`] states, on the heap above).

use nalgebra::{SMatrix, SVector};

use super::checks::{check_controller, check_step_option};
use super::dense_output::{DenseStep, Interpolant};
use super::error::SolveError;
use super::observer::{NoObserver, StepObserver};
use super::output::Recorder;
use super::solution::Solution;
use super::start::{Start, StartOptions, start};
use super::step_control::{
    NonFiniteTrials, PredictiveController, all_finite, check_attempt, next_step, rms_error_norm,
};
use super::system::OdeSystem;
pub use crate::linalg::lu::{Lu, STACK_LU_MAX};

mod method;
use method::attempt;
pub use method::{RodasStep, step};

/// Options of [`rodas`]. Defaults follow RODAS (WORK/IWORK defaults) where it has them.
#[derive(Clone, Debug, PartialEq)]
pub struct RodasOptions {
    /// Relative tolerance. Default `1e-6`.
    pub rtol: f64,
    /// Absolute tolerance (scalar). Default `1e-9`.
    pub atol: f64,
    /// Initial step size. Default `None`: Hairer's HINIT estimate for an order-4 method
    /// (RODAS itself starts from `1e-6`).
    pub h0: Option<f64>,
    /// Largest step. Default `None`: `|tf − t0|`.
    pub max_step: Option<f64>,
    /// Safety factor. Default `0.9`.
    pub safety: f64,
    /// Smallest step ratio `h_new/h`. Default `0.2`.
    pub fac_min: f64,
    /// Largest step ratio `h_new/h`. Default `6.0`.
    pub fac_max: f64,
    /// Gustafsson's predictive step control. Default `true`.
    pub predictive: bool,
    /// Cap on step attempts (accepted plus rejected). Default `100_000`.
    pub max_steps: usize,
    /// Assume `∂f/∂t = 0`: neither [`OdeSystem::time_derivative`] nor the finite difference
    /// is used. Default `false` (the exact derivative if the system has one, else a forward
    /// difference, one extra evaluation per step; exactly zero for autonomous systems anyway).
    pub autonomous: bool,
    /// Output times. Default `None`: `t0` and every accepted step. With `Some(times)`
    /// (monotone, inside `[t0, tf]`) the solution holds exactly these times, sampled from
    /// the continuous output.
    pub times: Option<Vec<f64>>,
    /// Keep the continuous output of every step in [`Solution::dense`]. Default `true`.
    pub dense_output: bool,
}

impl Default for RodasOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            h0: None,
            max_step: None,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 6.0,
            predictive: true,
            max_steps: 100_000,
            autonomous: false,
            times: None,
            dense_output: true,
        }
    }
}

impl RodasOptions {
    /// Default options with the given tolerances.
    pub fn with_tolerances(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            ..Self::default()
        }
    }

    fn check(&self) -> Result<(), SolveError> {
        check_controller(self.safety, self.fac_min, self.fac_max)?;
        check_step_option("h0", self.h0)?;
        check_step_option("max_step", self.max_step)
    }
}

/// Integrate the (possibly stiff) system `ẋ = f(t, x)` from `t0` to `tf` (either direction)
/// with Rodas4 and the system's Jacobian.
///
/// # Errors
/// [`SolveError::InvalidInput`] for unusable arguments or options;
/// [`SolveError::SingularMatrix`] after five consecutive singular factorisations;
/// [`SolveError::NonFinite`] on the eleventh trial step with a NaN/inf result (each such
/// trial is retried with `h/10`);
/// [`SolveError::StepSizeTooSmall`] when `0.1|h| ≤ eps·|t|`;
/// [`SolveError::MaxSteps`] after [`RodasOptions::max_steps`] attempts.
#[inline]
pub fn rodas<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    opts: &RodasOptions,
) -> Result<Solution<N>, SolveError> {
    rodas_observed(sys, t0, tf, x0, opts, &mut NoObserver)
}

/// [`rodas`] showing every accepted step's continuous output to `observer`, which may end
/// the run inside the step ([`StepControl::Stop`](crate::ode::StepControl::Stop)).
///
/// While the observer continues, the result is exactly [`rodas`]'s. When it stops at `t*`,
/// the solution ends there ([`Solution::stopped`] is `Some(t*)`): requested
/// [`times`](RodasOptions::times) after `t*` are not produced, `(t*, x(t*))` is the last
/// output point (from the interpolant, or the step's end state if `t*` is the step's end),
/// and the dense output, if asked for, ends at `t*`. The step cut short counts in
/// [`Stats::steps`](crate::Stats::steps), and so does the evaluation `f(t1, y1)`, made before
/// the step is shown.
///
/// # Errors
/// As [`rodas`]; also [`SolveError::InvalidInput`] if the observer stops at `t = NaN`.
pub fn rodas_observed<S: OdeSystem<N>, O: StepObserver<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    opts: &RodasOptions,
    observer: &mut O,
) -> Result<Solution<N>, SolveError> {
    opts.check()?;
    let Start {
        dir,
        hmax,
        mut f0,
        mut h,
        mut stats,
    } = start(
        sys,
        t0,
        tf,
        &x0,
        &StartOptions {
            rtol: opts.rtol,
            atol: opts.atol,
            max_steps: opts.max_steps,
            max_step: opts.max_step,
            h0: opts.h0,
            times: opts.times.as_deref(),
            order: 4.0,
        },
    )?;
    let (rtol, atol) = (opts.rtol, opts.atol);
    let mut control =
        PredictiveController::new(opts.safety, opts.fac_min, opts.fac_max, opts.predictive);
    let mut reject = false;
    let mut last = false;
    let mut singular_tries = 0usize;
    let mut nonfinite = NonFiniteTrials::default();

    let mut t = t0;
    let mut y = x0;
    let mut record = Recorder::new(opts.times.as_deref(), opts.dense_output, t0, &x0, dir);
    let mut jac = SMatrix::<f64, N, N>::zeros();
    let mut fx: Option<SVector<f64, N>> = None;
    let mut need_jacobian = true;

    loop {
        if need_jacobian {
            jac = sys.jacobian(t, &y);
            stats.jacobian_evals += 1;
            if !opts.autonomous {
                fx = Some(match sys.time_derivative(t, &y) {
                    Some(exact) => exact,
                    None => {
                        let delt = (f64::EPSILON * 1e-5_f64.max(t.abs())).sqrt();
                        let f1 = sys.rhs(t + delt, &y);
                        stats.rhs_evals += 1;
                        (f1 - f0) / delt
                    }
                });
            }
            need_jacobian = false;
        }
        check_attempt(&stats, opts.max_steps, t, h)?;
        if (t + 1.0001 * h - tf) * dir >= 0.0 {
            h = tf - t;
            last = true;
        }
        let t_new = if last { tf } else { t + h };

        stats.lu_decompositions += 1;
        let Some(trial) = attempt(sys, t, &y, &f0, fx.as_ref(), &jac, h) else {
            singular_tries += 1;
            if singular_tries >= 5 {
                return Err(SolveError::SingularMatrix { t, h: h.abs() });
            }
            stats.rejected += 1;
            h *= 0.5;
            reject = true;
            last = false;
            continue;
        };
        singular_tries = 0;
        stats.rhs_evals += 5;
        let err = rms_error_norm(&trial.err, &y, &trial.y_new, rtol, atol);
        if !err.is_finite() || !all_finite(&trial.y_new) {
            nonfinite.count(t, stats.steps)?;
            stats.rejected += 1;
            h *= 0.1;
            reject = true;
            last = false;
            continue;
        }

        if err <= 1.0 {
            stats.steps += 1;
            let h_new = control.accepted(err, h, stats.steps);
            let f_new = sys.rhs(t_new, &trial.y_new);
            stats.rhs_evals += 1;
            if !all_finite(&f_new) {
                return Err(SolveError::NonFinite {
                    t: t_new,
                    steps: stats.steps,
                });
            }
            let stopped = record.accept(observer, t_new, &trial.y_new, || {
                DenseStep::new(t, h, Interpolant::Rodas, trial.dense_coefficients(&y))
                    .ending_at(t_new)
            })?;
            if stopped {
                break;
            }
            y = trial.y_new;
            f0 = f_new;
            t = t_new;
            need_jacobian = true;
            if last {
                break;
            }
            h = next_step(h_new, h, hmax, dir, reject);
            reject = false;
        } else {
            h = control.rejected(err, h);
            reject = true;
            last = false;
            stats.rejected += 1;
        }
    }

    Ok(record.finish(stats))
}

#[cfg(test)]
mod tests;
