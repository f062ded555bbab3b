//! Types shared by the ODE solvers: statistics, solutions, dense output, errors, and the
//! input checks every solver runs before its first step.
//!
//! The solvers themselves live one per file, named after the method:
//! [`ode45`](mod@crate::ode45) (MATLAB-compatible Dormand–Prince 5(4)),
//! [`dopri5`](mod@crate::dopri5) (Hairer's DOPRI5 step control, dense output and stiffness
//! detection) and [`rodas`](mod@crate::rodas) (the stiff Rosenbrock method Rodas4 with the exact
//! Jacobian). The Dormand–Prince tableau they share is in
//! [`dormand_prince`](mod@crate::dormand_prince).
//!
//! **Observing the steps.** Each solver has an `*_observed` form
//! ([`ode45_observed`](crate::ode45::ode45_observed),
//! [`dopri5_observed`](crate::dopri5::dopri5_observed),
//! [`rodas_observed`](crate::rodas::rodas_observed)) that hands every accepted step's
//! continuous extension to a [`StepObserver`], which may end the run inside that step
//! ([`StepControl::Stop`]): the hook a hybrid simulation locates its events with.

use nalgebra::SVector;
use thiserror::Error;

mod dense_output;
mod observer;
pub(crate) use dense_output::ordered;
pub use dense_output::{DenseOutput, DenseStep, Interpolant};
pub use observer::{NoObserver, StepControl, StepObserver};
pub(crate) use observer::{cut_step, observe, push_stop_point};
#[cfg(test)]
mod observer_tests;

/// Work counters returned with every solution.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts (error test failed, or a step retried for another reason).
    pub rejected: usize,
    /// Calls of [`OdeSystem::rhs`](crate::OdeSystem::rhs).
    pub rhs_evals: usize,
    /// Calls of [`OdeSystem::jacobian`](crate::OdeSystem::jacobian).
    pub jacobian_evals: usize,
    /// LU decompositions of the iteration matrix (stiff solvers only).
    pub lu_decompositions: usize,
    /// Output points, `t.len()` of the solution.
    pub points: usize,
}

/// The result of a solver run: output times, states, statistics and (when requested) the
/// dense output over the whole span.
#[derive(Clone, Debug)]
pub struct Solution<const N: usize> {
    /// Output times (strictly monotone in the direction of integration).
    pub t: Vec<f64>,
    /// States at the output times.
    pub x: Vec<SVector<f64, N>>,
    /// Work counters.
    pub stats: Stats,
    /// Continuous extension over `[t0, tf]` (over `[t0, stopped]` for a stopped run), if the
    /// solver was asked for it.
    pub dense: Option<DenseOutput<N>>,
    /// `Some(t)` when a [`StepObserver`] ended the run at `t` (possibly `t = tf`, asked for on
    /// the last step); `None` when the run reached `tf` on its own. A stopped run's last output
    /// point is `(t, x(t))`, and nothing after `t` is output.
    pub stopped: Option<f64>,
}

impl<const N: usize> Solution<N> {
    /// The last output state (the state at `tf`, or at [`stopped`](Self::stopped), unless
    /// requested output times end earlier).
    pub fn last(&self) -> Option<&SVector<f64, N>> {
        self.x.last()
    }

    /// Component `i` of every output state, e.g. one state's time history.
    pub fn component(&self, i: usize) -> Vec<f64> {
        self.x.iter().map(|x| x[i]).collect()
    }
}

/// Why a solver stopped without reaching `tf`.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SolveError {
    /// The step size fell below the smallest step the solver may take.
    #[error(
        "step size too small at t = {t:e}: h = {h:e}; the tolerances cannot be met there \
         (a singularity, a discontinuity or a stiff transient?)"
    )]
    StepSizeTooSmall {
        /// Time reached.
        t: f64,
        /// The step size that was too small.
        h: f64,
    },
    /// The step-attempt cap was reached before `tf`.
    #[error(
        "maximum number of step attempts ({steps}) reached at t = {t:e}; \
         raise max_steps, loosen the tolerances, or try the stiff solver (--solver stiff)"
    )]
    MaxSteps {
        /// Time reached.
        t: f64,
        /// Step attempts made (accepted and rejected).
        steps: usize,
    },
    /// The state or its derivative became NaN or infinite.
    #[error("state or derivative is not finite (NaN or inf) at t = {t:e} after {steps} steps")]
    NonFinite {
        /// Time of the last finite state.
        t: f64,
        /// Accepted steps before the failure.
        steps: usize,
    },
    /// The stiff solver's iteration matrix `I/(γh) − J` could not be factorised.
    #[error(
        "iteration matrix I/(γh) − J is singular at t = {t:e} (h = {h:e}); \
         check the Jacobian for rows or columns of zeros or NaN"
    )]
    SingularMatrix {
        /// Time of the step start.
        t: f64,
        /// Last step size tried.
        h: f64,
    },
    /// The explicit solver's step size is limited by stability, not accuracy.
    #[error(
        "the problem looks stiff at t = {t:e} after {steps} steps (the step size is limited \
         by stability, not accuracy); use the stiff solver: --solver stiff"
    )]
    LikelyStiff {
        /// Time reached.
        t: f64,
        /// Accepted steps so far.
        steps: usize,
    },
    /// An argument is unusable (non-finite time span, `t0 == tf`, tolerance ≤ 0, …).
    #[error("invalid input: {what}")]
    InvalidInput {
        /// What is wrong, with the offending value.
        what: String,
    },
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

fn invalid(what: String) -> SolveError {
    SolveError::InvalidInput { what }
}

/// Checks shared by every solver: a finite, non-empty span, a finite initial state and
/// positive finite tolerances.
pub(crate) fn check_common<const N: usize>(
    t0: f64,
    tf: f64,
    x0: &SVector<f64, N>,
    rtol: f64,
    atol: f64,
    max_steps: usize,
) -> Result<(), SolveError> {
    if !t0.is_finite() || !tf.is_finite() {
        return Err(invalid(format!("time span [{t0}, {tf}] is not finite")));
    }
    if t0 == tf {
        return Err(invalid(format!("time span is empty: t0 = tf = {t0}")));
    }
    if let Some(i) = x0.iter().position(|v| !v.is_finite()) {
        return Err(invalid(format!(
            "initial state x0[{i}] = {} is not finite",
            x0[i]
        )));
    }
    if !(rtol > 0.0 && rtol.is_finite()) {
        return Err(invalid(format!(
            "rtol = {rtol} must be positive and finite"
        )));
    }
    if !(atol > 0.0 && atol.is_finite()) {
        return Err(invalid(format!(
            "atol = {atol} must be positive and finite"
        )));
    }
    if max_steps == 0 {
        return Err(invalid("max_steps must be at least 1".into()));
    }
    Ok(())
}

/// Check an optional positive step-size option.
pub(crate) fn check_step_option(name: &str, v: Option<f64>) -> Result<(), SolveError> {
    match v {
        Some(h) if !(h > 0.0 && h.is_finite()) => {
            Err(invalid(format!("{name} = {h} must be positive and finite")))
        }
        _ => Ok(()),
    }
}

/// Check requested output times: finite, inside `[t0, tf]`, monotone in the direction of
/// integration (repeats allowed).
pub(crate) fn check_times(t0: f64, tf: f64, times: &[f64]) -> Result<(), SolveError> {
    let dir = (tf - t0).signum();
    let (lo, hi) = ordered(t0, tf);
    let mut prev = t0;
    for (i, &t) in times.iter().enumerate() {
        if !t.is_finite() || t < lo || t > hi {
            return Err(invalid(format!(
                "output time times[{i}] = {t} is outside [{t0}, {tf}]"
            )));
        }
        if (t - prev) * dir < 0.0 {
            return Err(invalid(format!(
                "output times must be monotone from t0 to tf: times[{i}] = {t} comes after {prev}"
            )));
        }
        prev = t;
    }
    Ok(())
}

/// Trial steps with a NaN/inf stage that dopri5 and rodas retry (with `h/10`) in one run
/// before giving up with [`SolveError::NonFinite`].
pub(crate) const MAX_NONFINITE_TRIALS: usize = 10;

/// Whether every component is finite.
pub(crate) fn all_finite<const N: usize>(v: &SVector<f64, N>) -> bool {
    v.iter().all(|a| a.is_finite())
}

/// Hairer's RMS error norm `sqrt(Σ (eᵢ / skᵢ)² / N)` with
/// `skᵢ = atol + rtol · max(|y0ᵢ|, |y1ᵢ|)` (Hairer, Nørsett & Wanner I, eq. II.4.11).
pub(crate) fn rms_error_norm<const N: usize>(
    e: &SVector<f64, N>,
    y0: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    rtol: f64,
    atol: f64,
) -> f64 {
    if N == 0 {
        return 0.0;
    }
    let mut sum = 0.0;
    for i in 0..N {
        let sk = atol + rtol * y0[i].abs().max(y1[i].abs());
        let r = e[i] / sk;
        sum += r * r;
    }
    (sum / N as f64).sqrt()
}

/// Hairer's starting step (HINIT of DOPRI5; Hairer, Nørsett & Wanner I, §II.4): from the
/// sizes of `y0` and `f0` a first guess `h0 = 0.01 ‖y0‖/‖f0‖`, one explicit Euler step to
/// estimate the second derivative, then `h = min(100 h0, (0.01 / max(‖f'‖, ‖f0‖))^(1/order),
/// hmax)`. Costs one right-hand-side evaluation.
#[allow(clippy::too_many_arguments)]
pub(crate) fn hairer_initial_step<S: crate::OdeSystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    dir: f64,
    order: f64,
    hmax: f64,
    rtol: f64,
    atol: f64,
    rhs_evals: &mut usize,
) -> f64 {
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..N {
        let sk = atol + rtol * y0[i].abs();
        dnf += (f0[i] / sk).powi(2);
        dny += (y0[i] / sk).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(hmax);
    let y1 = y0 + f0 * (h * dir);
    let f1 = sys.rhs(t0 + h * dir, &y1);
    *rhs_evals += 1;
    let mut der2 = 0.0;
    for i in 0..N {
        let sk = atol + rtol * y0[i].abs();
        der2 += ((f1[i] - f0[i]) / sk).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if !der12.is_finite() {
        // A non-finite trial derivative: fall back to a tiny step; the step loop reports
        // NonFinite if the problem really is broken.
        1e-6_f64.min(hmax)
    } else if der12 <= 1e-15 {
        1e-6_f64.max(h.abs() * 1e-3)
    } else {
        (0.01 / der12).powf(1.0 / order)
    };
    (100.0 * h).min(h1).min(hmax)
}

/// Collects output samples, either at every step or at requested times.
pub(crate) struct Output<'a, const N: usize> {
    times: Option<&'a [f64]>,
    next: usize,
    dir: f64,
    pub(crate) t: Vec<f64>,
    pub(crate) x: Vec<SVector<f64, N>>,
}

impl<'a, const N: usize> Output<'a, N> {
    pub(crate) fn new(times: Option<&'a [f64]>, t0: f64, x0: &SVector<f64, N>, dir: f64) -> Self {
        let mut o = Self {
            times,
            next: 0,
            dir,
            t: Vec::new(),
            x: Vec::new(),
        };
        match o.times {
            None => {
                o.t.push(t0);
                o.x.push(*x0);
            }
            Some(ts) => {
                while o.next < ts.len() && ts[o.next] == t0 {
                    o.t.push(t0);
                    o.x.push(*x0);
                    o.next += 1;
                }
            }
        }
        o
    }

    /// Record the accepted step ending at `(t_new, y_new)`; `piece` interpolates inside it.
    pub(crate) fn step(
        &mut self,
        t_new: f64,
        y_new: &SVector<f64, N>,
        piece: Option<&DenseStep<N>>,
    ) {
        match self.times {
            None => {
                self.t.push(t_new);
                self.x.push(*y_new);
            }
            Some(ts) => {
                while self.next < ts.len() && (ts[self.next] - t_new) * self.dir <= 0.0 {
                    let tk = ts[self.next];
                    let xk = match piece {
                        Some(p) if tk != t_new => p.eval(tk),
                        _ => *y_new,
                    };
                    self.t.push(tk);
                    self.x.push(xk);
                    self.next += 1;
                }
            }
        }
    }

    /// End the output at an observer's stop `(ts, xs)` inside the accepted step `piece`:
    /// the requested times up to `ts` (none after), then `(ts, xs)` unless already there.
    pub(crate) fn stop(&mut self, ts: f64, xs: &SVector<f64, N>, piece: &DenseStep<N>) {
        if let Some(times) = self.times {
            while self.next < times.len() && (times[self.next] - ts) * self.dir <= 0.0 {
                let tk = times[self.next];
                self.t.push(tk);
                self.x.push(if tk == ts { *xs } else { piece.eval(tk) });
                self.next += 1;
            }
        }
        push_stop_point(&mut self.t, &mut self.x, ts, xs);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    #[test]
    fn matlab_eps_matches_known_values() {
        // eps(1) = 2^-52, eps(0) = 2^-1074, eps(5) = 2^-50 (5 is in [4, 8)).
        assert_eq!(matlab_eps(1.0), f64::EPSILON);
        assert_eq!(matlab_eps(0.0), f64::from_bits(1));
        assert_eq!(matlab_eps(5.0), 2f64.powi(-50));
        assert_eq!(matlab_eps(-5.0), 2f64.powi(-50));
        assert!(matlab_eps(f64::INFINITY).is_nan());
    }

    #[test]
    fn input_checks_reject_bad_values() {
        let x0 = Vector1::new(1.0);
        assert!(check_common(0.0, 1.0, &x0, 1e-3, 1e-6, 10).is_ok());
        for (t0, tf, rtol, atol) in [
            (0.0, 0.0, 1e-3, 1e-6),
            (0.0, f64::NAN, 1e-3, 1e-6),
            (f64::INFINITY, 1.0, 1e-3, 1e-6),
            (0.0, 1.0, 0.0, 1e-6),
            (0.0, 1.0, 1e-3, -1.0),
            (0.0, 1.0, f64::NAN, 1e-6),
        ] {
            assert!(matches!(
                check_common(t0, tf, &x0, rtol, atol, 10),
                Err(SolveError::InvalidInput { .. })
            ));
        }
        assert!(check_common(0.0, 1.0, &Vector1::new(f64::NAN), 1e-3, 1e-6, 10).is_err());
        assert!(check_times(0.0, 1.0, &[0.0, 0.5, 0.5, 1.0]).is_ok());
        assert!(check_times(1.0, 0.0, &[0.9, 0.1]).is_ok());
        assert!(check_times(0.0, 1.0, &[0.5, 0.4]).is_err());
        assert!(check_times(0.0, 1.0, &[1.5]).is_err());
    }
}

/// Hairer's stiffness test for Dormand–Prince (Hairer & Wanner II, §IV.2; DOPRI5's
/// `nstiff`): `h·λ̃` with `λ̃ = ‖k₇ − k₆‖ / ‖y₁ − y₆‖` (stages 6 and 7 are both at `t + h`)
/// estimates `h` times the dominant eigenvalue; the method's stability boundary is about
/// 3.3. Tested every `every` accepted steps, then at every step while positive; 15 positive
/// tests (with no 6 negative in a row between them) mean the step size is pinned to the
/// stability boundary, so the problem is stiff for this solver.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StiffnessTest {
    every: usize,
    positive: usize,
    negative: usize,
}

impl StiffnessTest {
    pub(crate) fn new(every: usize) -> Self {
        StiffnessTest {
            every: every.max(1),
            positive: 0,
            negative: 0,
        }
    }

    /// Call after each accepted step; `true` means "likely stiff".
    pub(crate) fn stiff_after<const N: usize>(
        &mut self,
        steps: usize,
        h: f64,
        trial: &crate::dormand_prince::Dp5Step<N>,
    ) -> bool {
        if !steps.is_multiple_of(self.every) && self.positive == 0 {
            return false;
        }
        let mut num = 0.0;
        let mut den = 0.0;
        for i in 0..N {
            num += (trial.k[6][i] - trial.k[5][i]).powi(2);
            den += (trial.y_new[i] - trial.y_stage6[i]).powi(2);
        }
        let hlamb = if den > 0.0 {
            h.abs() * (num / den).sqrt()
        } else {
            0.0
        };
        if hlamb > 3.25 {
            self.negative = 0;
            self.positive += 1;
            self.positive == 15
        } else {
            self.negative += 1;
            if self.negative == 6 {
                self.positive = 0;
            }
            false
        }
    }
}

/// The step-size controller's options shared by [`crate::dopri5`] and [`crate::rodas`]:
/// `safety ∈ (0, 1)`, `fac_min ∈ (0, 1]`, finite `fac_max ≥ 1`.
pub(crate) fn check_controller(safety: f64, fac_min: f64, fac_max: f64) -> Result<(), SolveError> {
    let bad = |what: String| Err(SolveError::InvalidInput { what });
    if !(safety > 0.0 && safety < 1.0) {
        return bad(format!("safety = {safety} must be in (0, 1)"));
    }
    if !(fac_min > 0.0 && fac_min <= 1.0) {
        return bad(format!("fac_min = {fac_min} must be in (0, 1]"));
    }
    if !(fac_max >= 1.0 && fac_max.is_finite()) {
        return bad(format!("fac_max = {fac_max} must be finite and ≥ 1"));
    }
    Ok(())
}

/// What [`crate::dopri5`] and [`crate::rodas`] share before their first step: every argument
/// checked, the direction, the largest step, `f(t0, x0)` (one evaluation, counted), and the
/// initial step (the given `h0`, else Hairer's HINIT for a method of this `order`), signed.
pub(crate) struct Start<const N: usize> {
    pub dir: f64,
    pub hmax: f64,
    pub f0: SVector<f64, N>,
    pub h: f64,
    pub stats: Stats,
}

/// The options [`start`] reads.
pub(crate) struct StartOptions<'a> {
    pub rtol: f64,
    pub atol: f64,
    pub max_steps: usize,
    pub max_step: Option<f64>,
    pub h0: Option<f64>,
    pub times: Option<&'a [f64]>,
    pub order: f64,
}

/// See [`Start`]. Errors: the argument checks, and [`SolveError::NonFinite`] when
/// `f(t0, x0)` is not finite.
pub(crate) fn start<S: crate::OdeSystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: &SVector<f64, N>,
    o: &StartOptions,
) -> Result<Start<N>, SolveError> {
    check_common(t0, tf, x0, o.rtol, o.atol, o.max_steps)?;
    if let Some(ts) = o.times {
        check_times(t0, tf, ts)?;
    }
    let dir = (tf - t0).signum();
    let hmax = o.max_step.unwrap_or((tf - t0).abs()).min((tf - t0).abs());
    let mut stats = Stats::default();
    let f0 = sys.rhs(t0, x0);
    stats.rhs_evals += 1;
    if !all_finite(&f0) {
        return Err(SolveError::NonFinite { t: t0, steps: 0 });
    }
    let h = match o.h0 {
        Some(h0) => h0.min(hmax),
        None => hairer_initial_step(
            sys,
            t0,
            x0,
            &f0,
            dir,
            o.order,
            hmax,
            o.rtol,
            o.atol,
            &mut stats.rhs_evals,
        ),
    } * dir;
    Ok(Start {
        dir,
        hmax,
        f0,
        h,
        stats,
    })
}
