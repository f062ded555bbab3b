//! A reproduction of MATLAB's `[t, y] = ode45(f, [t0 tf], y0)`: Dormand–Prince 5(4) with
//! MATLAB's step control and its `Refine` output, operation for operation.
//!
//! # The algorithm (Shampine & Reichelt, "The MATLAB ODE Suite", SIAM J. Sci. Comput. 18(1),
//! 1997; `ode45.m`, `odearguments.m`, `ntrp45split.m`)
//!
//! The pair is [`dormand_prince`](mod@crate::ode::dormand_prince) with local extrapolation
//! and FSAL. With `threshold = AbsTol/RelTol` (componentwise, here a scalar):
//!
//! * `hmax = min(|tf − t0|, MaxStep)`, `MaxStep = 0.1|tf − t0|` by default;
//!   `hmin = 16·eps(t)`, recomputed at every step.
//! * **Initial step**: `h = min(hmax, |tf − t0|)`;
//!   `rh = ‖f0 ./ max(|y0|, threshold)‖∞ / (0.8·RelTol^(1/5))`; if `h·rh > 1`, `h = 1/rh`;
//!   `h = max(h, hmin)`.
//! * Each step: `h = min(hmax, max(hmin, h))`; if `1.1·h ≥ |tf − t|` the step is stretched to
//!   end exactly at `tf`. After computing the stages, `h` is "purified" to `(t + h) − t`.
//! * **Error**: `err = |h|·‖(Σ eᵢkᵢ) ./ max(max(|y|, |y_new|), threshold)‖∞`; the step is
//!   accepted when `err ≤ RelTol`.
//! * **Rejection**: the first failure of a step sets
//!   `h = max(hmin, h·max(0.1, 0.8(RelTol/err)^(1/5)))`, each further failure of the same step
//!   `h = max(hmin, h/2)`; failing with `h ≤ hmin` stops the run
//!   ([`SolveError::StepSizeTooSmall`]; MATLAB warns and returns what it has).
//! * **Growth**, only after a step that did not fail:
//!   `h = h / max(0.2, 1.25(err/RelTol)^(1/5))` (at most ×5).
//! * **Output** with `Refine = 4`: after each accepted step `[t, t_new]` the points
//!   `t + (t_new − t)·{1/4, 1/2, 3/4}` from the `ntrp45` continuous extension
//!   ([`ODE45_BI`](crate::ode::dormand_prince::ODE45_BI)), then `t_new` itself; so
//!   `points = 1 + 4·steps`.
//!
//! Each of these is written below with MATLAB's grouping of floating-point operations so that
//! step counts and output agree with MATLAB's, not merely to within the tolerance.
//!
//! Departures, all on paths where MATLAB would return garbage or warn: a NaN or infinite
//! stage stops the run with [`SolveError::NonFinite`] (MATLAB's `err > rtol` is false for
//! NaN, so it would accept the step); a step-attempt cap [`Ode45Options::max_steps`] bounds
//! the loop; `RelTol < 100·eps` is raised to `100·eps` as MATLAB does, silently.

use nalgebra::SVector;

use super::checks::{check_common, check_step_option};
use super::dense_output::{DenseOutput, DenseStep, Interpolant};
use super::dormand_prince;
use super::error::SolveError;
use super::observer::{NoObserver, StepObserver, observe, push_stop_point};
use super::solution::{Solution, Stats};
use super::step_control::all_finite;
use super::stiffness::StiffnessTest;
use super::system::OdeSystem;

/// Options of [`ode45`]; [`Default`] and [`Ode45Options::matlab`] are MATLAB's `odeset`
/// defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Ode45Options {
    /// Relative tolerance `RelTol`. Default `1e-3`.
    pub rtol: f64,
    /// Absolute tolerance `AbsTol` (scalar, all components). Default `1e-6`.
    pub atol: f64,
    /// `MaxStep`. Default `None`: `0.1·|tf − t0|`.
    pub max_step: Option<f64>,
    /// `InitialStep`. Default `None`: MATLAB's rule from `f(t0, y0)`.
    pub initial_step: Option<f64>,
    /// `Refine`: output points per step (the step end plus `refine − 1` interpolated points).
    /// Default `4`; `0` is treated as `1`.
    pub refine: usize,
    /// Cap on step attempts (accepted plus rejected); reaching it is
    /// [`SolveError::MaxSteps`]. Default `1_000_000` (MATLAB has no cap).
    pub max_steps: usize,
    /// Also return the `ntrp45` continuous extension as [`Solution::dense`]. Default `false`.
    pub dense_output: bool,
    /// Hairer's stiffness test (see `StiffnessTest` in `ode/stiffness.rs`), every this many
    /// accepted steps: a run whose step size is pinned to the stability boundary stops with
    /// [`SolveError::LikelyStiff`] instead of crawling. MATLAB's ode45 has no such test; it
    /// never changes an accepted step, so results are MATLAB's whenever it does not fire.
    /// Default `Some(1000)`; `None` turns it off.
    pub stiffness_check: Option<usize>,
}

impl Default for Ode45Options {
    fn default() -> Self {
        Self {
            rtol: 1e-3,
            atol: 1e-6,
            max_step: None,
            initial_step: None,
            refine: 4,
            max_steps: 1_000_000,
            dense_output: false,
            stiffness_check: Some(1000),
        }
    }
}

impl Ode45Options {
    /// MATLAB's defaults (the same as [`Default`]).
    pub fn matlab() -> Self {
        Self::default()
    }
}

/// MATLAB's `eps(t)`: the distance from `|t|` to the next larger double
/// (`eps(0)` is the smallest subnormal, `eps(1) = 2⁻⁵²`).
pub fn matlab_eps(t: f64) -> f64 {
    let a = t.abs();
    if !a.is_finite() {
        return f64::NAN;
    }
    f64::from_bits(a.to_bits() + 1) - a
}

/// `‖v ./ w‖∞`, propagating NaN (unlike `f64::max`), as MATLAB's `norm(·, inf)` does.
fn inf_norm_weighted<const N: usize>(v: &SVector<f64, N>, w: impl Fn(usize) -> f64) -> f64 {
    let mut m = 0.0_f64;
    for i in 0..N {
        let r = (v[i] / w(i)).abs();
        if r.is_nan() {
            return f64::NAN;
        }
        if r > m {
            m = r;
        }
    }
    m
}

/// Integrate `ẋ = f(t, x)` from `t0` to `tf` (either direction) as MATLAB's `ode45` does.
///
/// Returns the refined output (`refine` points per step) with the statistics MATLAB prints
/// with `Stats = 'on'`: `steps` (successful steps), `rejected` (failed attempts) and
/// `rhs_evals` (function evaluations, `1 + 6·attempts`).
///
/// # Errors
/// [`SolveError::InvalidInput`] for a non-finite or empty span, a non-finite `x0`, or
/// tolerances or step options that are not positive and finite;
/// [`SolveError::NonFinite`] if a stage becomes NaN or infinite;
/// [`SolveError::StepSizeTooSmall`] where MATLAB warns "Unable to meet integration
/// tolerances without reducing the step size below the smallest value allowed";
/// [`SolveError::MaxSteps`] when [`Ode45Options::max_steps`] attempts did not reach `tf`.
#[inline]
pub fn ode45<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    opts: &Ode45Options,
) -> Result<Solution<N>, SolveError> {
    ode45_observed(sys, t0, tf, x0, opts, &mut NoObserver)
}

/// [`ode45`] showing every accepted step's `ntrp45` interpolant to `observer`, which may end
/// the run inside the step ([`StepControl::Stop`](crate::ode::StepControl::Stop)).
///
/// While the observer continues, the result is exactly [`ode45`]'s. When it stops at `t*`,
/// the solution ends there ([`Solution::stopped`] is `Some(t*)`): the step's `Refine` points
/// up to `t*` are kept, those after it dropped, `(t*, x(t*))` is the last output point (from
/// the interpolant, or the step's end state if `t*` is the step's end), and the dense output,
/// if asked for, ends at `t*`. The step cut short counts in [`Stats::steps`].
///
/// # Errors
/// As [`ode45`]; also [`SolveError::InvalidInput`] if the observer stops at `t = NaN`.
pub fn ode45_observed<S: OdeSystem<N>, O: StepObserver<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    opts: &Ode45Options,
    observer: &mut O,
) -> Result<Solution<N>, SolveError> {
    run(sys, t0, tf, x0, opts, observer, Vec::new(), Vec::new())
}

/// [`ode45`] with its output written into the vectors of `reuse`, an earlier run's solution
/// whose contents are discarded: a loop of runs (a Monte Carlo study) allocates its output
/// once, at the size of its longest run. The result is exactly [`ode45`]'s.
///
/// # Errors
/// As [`ode45`].
pub fn ode45_reusing<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    opts: &Ode45Options,
    reuse: Solution<N>,
) -> Result<Solution<N>, SolveError> {
    run(sys, t0, tf, x0, opts, &mut NoObserver, reuse.t, reuse.x)
}

/// The body of [`ode45_observed`], its output pushed onto `tout` and `yout` (cleared first).
#[allow(clippy::too_many_arguments)]
fn run<S: OdeSystem<N>, O: StepObserver<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    opts: &Ode45Options,
    observer: &mut O,
    mut tout: Vec<f64>,
    mut yout: Vec<SVector<f64, N>>,
) -> Result<Solution<N>, SolveError> {
    check_common(t0, tf, &x0, opts.rtol, opts.atol, opts.max_steps)?;
    check_step_option("max_step", opts.max_step)?;
    check_step_option("initial_step", opts.initial_step)?;

    /* odearguments.m */
    let tdir = (tf - t0).signum();
    let rtol = opts.rtol.max(100.0 * f64::EPSILON);
    let threshold = opts.atol / rtol;
    let htspan = (tf - t0).abs();
    let safehmax = 16.0 * f64::EPSILON * t0.abs().max(tf.abs());
    let default_hmax = (0.1 * (tf - t0).abs()).max(safehmax);
    let hmax = (tf - t0)
        .abs()
        .min(opts.max_step.unwrap_or(default_hmax).abs());
    let refine = opts.refine.max(1);
    // MATLAB's S = (1:Refine−1)/Refine, computed once.
    let fractions: Vec<f64> = (1..refine).map(|j| j as f64 / refine as f64).collect();

    let mut stats = Stats::default();
    let f0 = sys.rhs(t0, &x0);
    stats.rhs_evals += 1;
    if !all_finite(&f0) {
        return Err(SolveError::NonFinite { t: t0, steps: 0 });
    }

    let mut t = t0;
    let mut y = x0;
    // Room for a typical run (the report's take 61–89 steps) without regrowing.
    let cap = 1 + refine * 128;
    tout.clear();
    yout.clear();
    tout.reserve(cap);
    yout.reserve(cap);
    tout.push(t0);
    yout.push(x0);
    let mut dense = opts.dense_output.then(DenseOutput::for_run);

    /* Initial step. */
    let pow = 1.0 / 5.0;
    let mut hmin = 16.0 * matlab_eps(t);
    let mut absh = match opts.initial_step {
        None => {
            let mut absh = hmax.min(htspan);
            let rh = inf_norm_weighted(&f0, |i| y[i].abs().max(threshold)) / (0.8 * rtol.powf(pow));
            if absh * rh > 1.0 {
                absh = 1.0 / rh;
            }
            absh.max(hmin)
        }
        Some(htry) => hmax.min(hmin.max(htry)),
    };
    let mut f1 = f0;
    let mut stiffness = opts.stiffness_check.map(StiffnessTest::new);
    let stopped;

    /* The main loop. */
    let mut done = false;
    loop {
        hmin = 16.0 * matlab_eps(t);
        absh = hmax.min(hmin.max(absh));
        let mut h = tdir * absh;
        // Stretch the step if within 10% of tf − t.
        if 1.1 * absh >= (tf - t).abs() {
            h = tf - t;
            absh = h.abs();
            done = true;
        }

        // Advance one step.
        let mut nofailed = true;
        let (tnew, h, trial, err) = loop {
            if stats.steps + stats.rejected >= opts.max_steps {
                return Err(SolveError::MaxSteps {
                    t,
                    steps: stats.steps + stats.rejected,
                });
            }
            let h_stage = h;
            let tnew = if done { tf } else { t + h_stage };
            let h_pure = tnew - t; // purify h
            let trial = dormand_prince::step(sys, t, &y, &f1, h_stage, h_pure, tnew);
            stats.rhs_evals += 6;

            let fe = trial.error_sum();
            let err = absh
                * inf_norm_weighted(&fe, |i| y[i].abs().max(trial.y_new[i].abs()).max(threshold));
            if !err.is_finite() || !all_finite(&trial.y_new) || !all_finite(&trial.k[6]) {
                return Err(SolveError::NonFinite {
                    t,
                    steps: stats.steps,
                });
            }

            if err > rtol {
                // Failed step.
                stats.rejected += 1;
                if absh <= hmin {
                    return Err(SolveError::StepSizeTooSmall { t, h: absh });
                }
                if nofailed {
                    nofailed = false;
                    absh = hmin.max(absh * 0.1_f64.max(0.8 * (rtol / err).powf(pow)));
                } else {
                    absh = hmin.max(0.5 * absh);
                }
                h = tdir * absh;
                done = false;
            } else {
                break (tnew, h_pure, trial, err);
            }
        };
        stats.steps += 1;
        if let Some(test) = stiffness.as_mut()
            && test.stiff_after(stats.steps, h, &trial)
        {
            return Err(SolveError::LikelyStiff {
                t,
                steps: stats.steps,
            });
        }

        let mut piece = (dense.is_some() || O::WANTS_STEPS).then(|| {
            DenseStep::new(t, h, Interpolant::Ode45, trial.ode45_coefficients(&y)).ending_at(tnew)
        });
        let stop = observe(observer, piece.as_ref())?;

        /* Output: refine − 1 interpolated points, then the step end (up to a stop). */
        for &fraction in &fractions {
            let tref = t + (tnew - t) * fraction;
            if stop.is_some_and(|ts| (tref - ts) * tdir > 0.0) {
                break;
            }
            // The same s as DenseStep::eval: MATLAB's (tinterp − t)/h.
            let w = dormand_prince::ode45_weights((tref - t) / h);
            tout.push(tref);
            yout.push(dormand_prince::ode45_interpolate(&y, h, &w, &trial.k));
        }
        if let Some(ts) = stop
            && ts != tnew
            && let Some(p) = piece.take()
        {
            let p = p.ending_at(ts);
            push_stop_point(&mut tout, &mut yout, ts, &p.eval(ts));
            if let Some(d) = dense.as_mut() {
                d.push(p);
            }
            stopped = stop;
            break;
        }
        tout.push(tnew);
        yout.push(trial.y_new);
        if let (Some(d), Some(p)) = (dense.as_mut(), piece) {
            d.push(p);
        }

        if done || stop.is_some() {
            stopped = stop;
            break;
        }

        // If there were no failures compute a new h (absh may shrink by 0.8, err may be 0).
        if nofailed {
            let temp = 1.25 * (err / rtol).powf(pow);
            if temp > 0.2 {
                absh /= temp;
            } else {
                absh *= 5.0;
            }
        }

        t = tnew;
        y = trial.y_new;
        f1 = trial.k[6];
    }

    stats.points = tout.len();
    Ok(Solution {
        t: tout,
        x: yout,
        stats,
        dense,
        stopped,
    })
}

#[cfg(test)]
mod tests;
