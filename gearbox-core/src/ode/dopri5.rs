//! An accurate explicit solver: Dormand–Prince 5(4) with the step control, dense output and
//! stiffness detection of Hairer's DOPRI5.
//!
//! # The method (Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993, §II.4–II.6 and the code DOPRI5 in its appendix)
//!
//! The pair is [`dormand_prince`](mod@crate::ode::dormand_prince) with local extrapolation
//! and FSAL.
//!
//! * **Error norm** (II.4.11): `err = sqrt( Σᵢ (h Σⱼ eⱼkⱼ,ᵢ / skᵢ)² / N )`,
//!   `skᵢ = atol + rtol·max(|yᵢ|, |y_newᵢ|)`; accept when `err ≤ 1`.
//! * **Step control** with Lund (PI) stabilisation (§IV.2 of volume II):
//!   `fac = err^(1/5 − 0.75β) / err_old^β`, clamped so that
//!   `fac_min ≤ h_new/h ≤ fac_max` after the safety factor: `h_new = h / max(1/fac_max,
//!   min(1/fac_min, fac/safety))`; `err_old = max(err, 1e-4)` of the last accepted step.
//!   After a rejection the next accepted step may not grow, and a rejected step shrinks by
//!   `min(1/fac_min, err^(1/5−0.75β)/safety)`. `β = 0` is the classical I controller.
//! * **Initial step**: HINIT (`hairer_initial_step` in `ode/start.rs`).
//! * **Dense output** (§II.6): the quartic continuous extension of DOPRI5
//!   ([`HAIRER_D`](crate::ode::dormand_prince::HAIRER_D)), stored per step in
//!   [`DenseOutput`](crate::DenseOutput) and used to sample [`Dopri5Options::times`].
//! * **Stiffness detection** (§IV.2 of volume II): `h·λ̃` with
//!   `λ̃ = ‖k₇ − k₆‖ / ‖y₁ − y₆‖` (stages 6 and 7 are both at `t + h`) estimates `h` times the
//!   dominant eigenvalue; DOPRI5's stability boundary is about 3.3. Tested every
//!   `nstiff` accepted steps, then at every step while positive; 15 positive tests (with no
//!   6 negative in a row between them) mean the step is pinned to the stability boundary:
//!   the run stops with [`SolveError::LikelyStiff`] instead of crawling.

use nalgebra::SVector;

use super::checks::{check_controller, check_step_option};
use super::dense_output::{DenseStep, Interpolant};
use super::dormand_prince;
use super::error::SolveError;
use super::observer::{NoObserver, StepObserver};
use super::output::Recorder;
use super::solution::Solution;
use super::start::{Start, StartOptions, start};
use super::step_control::{
    NonFiniteTrials, PiController, all_finite, check_attempt, next_step, rms_error_norm,
};
use super::stiffness::StiffnessTest;
use super::system::OdeSystem;

/// Options of [`dopri5`]. Defaults follow DOPRI5 (WORK/IWORK defaults) where it has them.
#[derive(Clone, Debug, PartialEq)]
pub struct Dopri5Options {
    /// Relative tolerance. Default `1e-6`.
    pub rtol: f64,
    /// Absolute tolerance (scalar). Default `1e-9`.
    pub atol: f64,
    /// Initial step size. Default `None`: Hairer's HINIT estimate.
    pub h0: Option<f64>,
    /// Largest step. Default `None`: `|tf − t0|`.
    pub max_step: Option<f64>,
    /// Safety factor of the step-size prediction. Default `0.9`.
    pub safety: f64,
    /// Smallest step ratio `h_new/h`. Default `0.2`.
    pub fac_min: f64,
    /// Largest step ratio `h_new/h`. Default `10.0`.
    pub fac_max: f64,
    /// Lund stabilisation exponent β (PI control); `0` gives the I controller.
    /// Default `0.04`; must be in `[0, 0.2]`.
    pub beta: f64,
    /// Cap on step attempts (accepted plus rejected). Default `100_000` (DOPRI5's NMAX).
    pub max_steps: usize,
    /// Stiffness test every this many accepted steps (DOPRI5's NSTIFF); `None` switches the
    /// test off. Default `Some(1000)`.
    pub stiffness_check: Option<usize>,
    /// Output times. Default `None`: output at `t0` and at every accepted step. With
    /// `Some(times)` (monotone, inside `[t0, tf]`) the solution holds exactly these times,
    /// sampled from the dense output.
    pub times: Option<Vec<f64>>,
    /// Keep the continuous extension of every step in [`Solution::dense`]. Default `true`.
    pub dense_output: bool,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            h0: None,
            max_step: None,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 10.0,
            beta: 0.04,
            max_steps: 100_000,
            stiffness_check: Some(1000),
            times: None,
            dense_output: true,
        }
    }
}

impl Dopri5Options {
    /// Default options with the given tolerances.
    pub fn with_tolerances(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            ..Self::default()
        }
    }

    fn check(&self) -> Result<(), SolveError> {
        let bad = |what: String| Err(SolveError::InvalidInput { what });
        check_controller(self.safety, self.fac_min, self.fac_max)?;
        if !(0.0..=0.2).contains(&self.beta) {
            return bad(format!("beta = {} must be in [0, 0.2]", self.beta));
        }
        if self.stiffness_check == Some(0) {
            return bad("stiffness_check must be None or at least 1".into());
        }
        check_step_option("h0", self.h0)?;
        check_step_option("max_step", self.max_step)
    }
}

/// Integrate `ẋ = f(t, x)` from `t0` to `tf` (either direction) with DOPRI5.
///
/// # Errors
/// [`SolveError::InvalidInput`] for unusable arguments or options;
/// [`SolveError::NonFinite`] on the eleventh trial step with a NaN/inf stage (each such
/// trial is retried with `h/10`); [`SolveError::StepSizeTooSmall`] when `0.1|h| ≤ eps·|t|`;
/// [`SolveError::LikelyStiff`] when the stiffness test fires (see the module docs);
/// [`SolveError::MaxSteps`] after [`Dopri5Options::max_steps`] attempts.
#[inline]
pub fn dopri5<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    opts: &Dopri5Options,
) -> Result<Solution<N>, SolveError> {
    dopri5_observed(sys, t0, tf, x0, opts, &mut NoObserver)
}

/// [`dopri5`] showing every accepted step's dense output to `observer`, which may end the
/// run inside the step ([`StepControl::Stop`](crate::ode::StepControl::Stop)).
///
/// While the observer continues, the result is exactly [`dopri5`]'s. When it stops at `t*`,
/// the solution ends there ([`Solution::stopped`] is `Some(t*)`): requested
/// [`times`](Dopri5Options::times) after `t*` are not produced, `(t*, x(t*))` is the last
/// output point (from the interpolant, or the step's end state if `t*` is the step's end),
/// and the dense output, if asked for, ends at `t*`. The step cut short counts in
/// [`Stats::steps`](crate::Stats::steps).
///
/// # Errors
/// As [`dopri5`]; also [`SolveError::InvalidInput`] if the observer stops at `t = NaN`.
pub fn dopri5_observed<S: OdeSystem<N>, O: StepObserver<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    opts: &Dopri5Options,
    observer: &mut O,
) -> Result<Solution<N>, SolveError> {
    opts.check()?;
    let Start {
        dir,
        hmax,
        f0: mut k1,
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
            order: 5.0,
        },
    )?;
    let (rtol, atol) = (opts.rtol, opts.atol);
    let mut control = PiController::new(opts.safety, opts.fac_min, opts.fac_max, opts.beta);
    let mut reject = false;
    let mut last = false;
    let mut stiffness = opts.stiffness_check.map(StiffnessTest::new);
    let mut nonfinite = NonFiniteTrials::default();

    let mut t = t0;
    let mut y = x0;
    let mut record = Recorder::new(opts.times.as_deref(), opts.dense_output, t0, &x0, dir);

    loop {
        check_attempt(&stats, opts.max_steps, t, h)?;
        if (t + 1.01 * h - tf) * dir > 0.0 {
            h = tf - t;
            last = true;
        }
        let t_new = if last { tf } else { t + h };

        let trial = dormand_prince::step(sys, t, &y, &k1, h, h, t_new);
        stats.rhs_evals += 6;
        let e = trial.error_sum() * h;
        let err = rms_error_norm(&e, &y, &trial.y_new, rtol, atol);
        if !err.is_finite() || !all_finite(&trial.y_new) || !all_finite(&trial.k[6]) {
            nonfinite.count(t, stats.steps)?;
            stats.rejected += 1;
            h *= 0.1;
            reject = true;
            last = false;
            continue;
        }

        if err <= 1.0 {
            let h_new = control.accepted(err, h);
            stats.steps += 1;
            if let Some(test) = stiffness.as_mut()
                && test.stiff_after(stats.steps, h, &trial)
            {
                return Err(SolveError::LikelyStiff {
                    t,
                    steps: stats.steps,
                });
            }
            let stopped = record.accept(observer, t_new, &trial.y_new, || {
                DenseStep::new(t, h, Interpolant::Dopri5, trial.hairer_coefficients(&y, h))
                    .ending_at(t_new)
            })?;
            if stopped {
                break;
            }
            k1 = trial.k[6];
            y = trial.y_new;
            t = t_new;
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
