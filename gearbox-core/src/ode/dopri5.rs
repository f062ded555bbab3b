//! An accurate explicit solver: Dormand–Prince 5(4) with the step control, dense output and
//! stiffness detection of Hairer's DOPRI5.
//!
//! # The method (Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993, §II.4–II.6 and the code DOPRI5 in its appendix)
//!
//! The pair is [`dormand_prince`](mod@crate::ode::dormand_prince) with local extrapolation and FSAL.
//!
//! * **Error norm** (II.4.11): `err = sqrt( Σᵢ (h Σⱼ eⱼkⱼ,ᵢ / skᵢ)² / N )`,
//!   `skᵢ = atol + rtol·max(|yᵢ|, |y_newᵢ|)`; accept when `err ≤ 1`.
//! * **Step control** with Lund (PI) stabilisation (§IV.2 of volume II):
//!   `fac = err^(1/5 − 0.75β) / err_old^β`, clamped so that
//!   `fac_min ≤ h_new/h ≤ fac_max` after the safety factor: `h_new = h / max(1/fac_max,
//!   min(1/fac_min, fac/safety))`; `err_old = max(err, 1e-4)` of the last accepted step.
//!   After a rejection the next accepted step may not grow, and a rejected step shrinks by
//!   `min(1/fac_min, err^(1/5−0.75β)/safety)`. `β = 0` is the classical I controller.
//! * **Initial step**: HINIT (see `hairer_initial_step` in [`solver`](mod@crate::ode)).
//! * **Dense output** (§II.6): the quartic continuous extension of DOPRI5
//!   ([`HAIRER_D`](crate::ode::dormand_prince::HAIRER_D)), stored per step in
//!   [`DenseOutput`] and used to sample [`Dopri5Options::times`].
//! * **Stiffness detection** (§IV.2 of volume II): `h·λ̃` with
//!   `λ̃ = ‖k₇ − k₆‖ / ‖y₁ − y₆‖` (stages 6 and 7 are both at `t + h`) estimates `h` times the
//!   dominant eigenvalue; DOPRI5's stability boundary is about 3.3. Tested every
//!   `nstiff` accepted steps, then at every step while positive; 15 positive tests (with no
//!   6 negative in a row between them) mean the step is pinned to the stability boundary:
//!   the run stops with [`SolveError::LikelyStiff`] instead of crawling.

use nalgebra::SVector;

use super::checks::{check_controller, check_step_option};
use super::dense_output::{DenseOutput, DenseStep, Interpolant};
use super::dormand_prince;
use super::error::SolveError;
use super::observer::{NoObserver, StepObserver, cut_step, observe};
use super::output::Output;
use super::solution::Solution;
use super::start::{Start, StartOptions, start};
use super::step_control::{MAX_NONFINITE_TRIALS, all_finite, rms_error_norm};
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
    let uround = f64::EPSILON;

    let expo1 = 0.2 - opts.beta * 0.75;
    let (facc1, facc2) = (1.0 / opts.fac_min, 1.0 / opts.fac_max);
    let mut facold: f64 = 1e-4;
    let (mut reject, mut last) = (false, false);
    let mut stiffness = opts.stiffness_check.map(StiffnessTest::new);
    let mut nonfinite_trials = 0usize;

    let mut t = t0;
    let mut y = x0;
    let mut out = Output::new(opts.times.as_deref(), t0, &x0, dir);
    let mut dense = opts.dense_output.then(DenseOutput::for_run);
    let need_piece = opts.dense_output || opts.times.is_some();
    let mut stopped = None;

    loop {
        if stats.steps + stats.rejected >= opts.max_steps {
            return Err(SolveError::MaxSteps {
                t,
                steps: stats.steps + stats.rejected,
            });
        }
        if 0.1 * h.abs() <= t.abs() * uround || h == 0.0 {
            return Err(SolveError::StepSizeTooSmall { t, h: h.abs() });
        }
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
            // A trial that overflowed (a step far too large for a steep nonlinearity): retry
            // much smaller. A NaN region of the model keeps producing such trials as the
            // steps creep up to it, so the count is per run, not per step.
            nonfinite_trials += 1;
            if nonfinite_trials > MAX_NONFINITE_TRIALS {
                return Err(SolveError::NonFinite {
                    t,
                    steps: stats.steps,
                });
            }
            stats.rejected += 1;
            h *= 0.1;
            reject = true;
            last = false;
            continue;
        }

        /* computation of h_new, with Lund stabilisation */
        let fac11 = err.powf(expo1);
        let fac = (fac11 / facold.powf(opts.beta) / opts.safety).clamp(facc2, facc1);
        let mut h_new = h / fac;

        if err <= 1.0 {
            facold = err.max(1e-4);
            stats.steps += 1;

            /* stiffness detection */
            if let Some(test) = stiffness.as_mut()
                && test.stiff_after(stats.steps, h, &trial)
            {
                return Err(SolveError::LikelyStiff {
                    t,
                    steps: stats.steps,
                });
            }

            let mut piece = (need_piece || O::WANTS_STEPS).then(|| {
                DenseStep::new(t, h, Interpolant::Dopri5, trial.hairer_coefficients(&y, h))
                    .ending_at(t_new)
            });
            if let Some(ts) = observe(observer, piece.as_ref())?
                && let Some(p) = piece.take()
            {
                let (p, xs) = cut_step(p, ts, t_new, &trial.y_new);
                out.stop(ts, &xs, &p);
                if let Some(d) = dense.as_mut() {
                    d.push(p);
                }
                stopped = Some(ts);
                break;
            }
            out.step(t_new, &trial.y_new, piece.as_ref());
            if let (Some(d), Some(p)) = (dense.as_mut(), piece) {
                d.push(p);
            }

            k1 = trial.k[6];
            y = trial.y_new;
            t = t_new;
            if last {
                break;
            }
            if h_new.abs() > hmax {
                h_new = dir * hmax;
            }
            if reject {
                h_new = dir * h_new.abs().min(h.abs());
            }
            reject = false;
            h = h_new;
        } else {
            h_new = h / facc1.min(fac11 / opts.safety);
            reject = true;
            last = false;
            stats.rejected += 1;
            h = h_new;
        }
    }

    stats.points = out.t.len();
    Ok(Solution {
        t: out.t,
        x: out.x,
        stats,
        dense,
        stopped,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FnSystem;
    use crate::ode::reference_problems as rp;
    use nalgebra::{SMatrix, Vector1};

    #[test]
    fn analytic_problems_within_tolerance() {
        let p = rp::exponential_decay();
        for &(rtol, bound) in &[(1e-4, 1e-4), (1e-7, 1e-7), (1e-10, 1e-10)] {
            let opts = Dopri5Options::with_tolerances(rtol, rtol * 1e-3);
            let sol = dopri5(&p.system, p.t0, p.tf(), p.x0, &opts).unwrap();
            for (t, x) in sol.t.iter().zip(&sol.x) {
                let exact = p.system.exact(*t);
                assert!((x - exact).amax() <= bound * 5.0, "rtol {rtol}, t {t}");
            }
        }
        let p = rp::harmonic_oscillator();
        let sol = dopri5(
            &p.system,
            p.t0,
            p.tf(),
            p.x0,
            &Dopri5Options::with_tolerances(1e-9, 1e-12),
        )
        .unwrap();
        for (t, x) in sol.t.iter().zip(&sol.x) {
            assert!((x - p.system.exact(*t)).amax() < 1e-7, "t {t}");
        }
    }

    #[test]
    fn arenstorf_orbit_closes_and_error_is_proportional_to_tolerance() {
        // Hairer I, §II.0: the orbit is periodic, y(T) = y(0).
        let p = rp::arenstorf();
        let (t_ref, y_ref) = p.reference[0];
        let mut errs = Vec::new();
        let tols = [1e-9, 1e-11, 1e-13];
        for &tol in &tols {
            let opts = Dopri5Options::with_tolerances(tol, tol);
            let sol = dopri5(&p.system, p.t0, t_ref, p.x0, &opts).unwrap();
            let e = (sol.last().unwrap() - y_ref).amax();
            errs.push(e);
        }
        assert!(errs[2] < 1e-8, "{errs:?}");
        // Tolerance proportionality: slope of log(err) against log(tol) near 1.
        for w in errs.windows(2) {
            let slope = (w[0] / w[1]).log10() / 2.0;
            assert!(
                (0.6..1.4).contains(&slope),
                "slope {slope}, errors {errs:?}"
            );
        }
    }

    #[test]
    fn dense_output_matches_analytic_solution_between_steps() {
        let p = rp::harmonic_oscillator();
        let opts = Dopri5Options::with_tolerances(1e-8, 1e-10);
        let sol = dopri5(&p.system, p.t0, p.tf(), p.x0, &opts).unwrap();
        let dense = sol.dense.as_ref().unwrap();
        assert_eq!(dense.len(), sol.stats.steps);
        // At step ends it is the solution itself.
        for (t, x) in sol.t.iter().zip(&sol.x) {
            assert!((dense.eval(*t).unwrap() - x).amax() < 1e-14);
        }
        // Between steps: within a small multiple of the tolerance of the exact solution.
        let mut worst: f64 = 0.0;
        for s in dense.steps() {
            for f in [0.1, 0.37, 0.5, 0.81] {
                let tt = s.t0() + f * s.h();
                worst = worst.max((s.eval(tt) - p.system.exact(tt)).amax());
            }
        }
        assert!(worst < 1e-6, "worst interpolation error {worst:e}");
        assert!(dense.eval(p.tf() + 1.0).is_none());
    }

    #[test]
    fn output_times_are_sampled_exactly() {
        let p = rp::harmonic_oscillator();
        let times: Vec<f64> = vec![0.0, 0.25, 1.0, 1.0, 3.3, p.tf()];
        let opts = Dopri5Options {
            times: Some(times.clone()),
            dense_output: false,
            ..Dopri5Options::with_tolerances(1e-9, 1e-12)
        };
        let sol = dopri5(&p.system, p.t0, p.tf(), p.x0, &opts).unwrap();
        assert_eq!(sol.t, times);
        assert_eq!(sol.stats.points, times.len());
        assert!(sol.dense.is_none());
        for (t, x) in sol.t.iter().zip(&sol.x) {
            assert!((x - p.system.exact(*t)).amax() < 1e-8, "t {t}");
        }
    }

    #[test]
    fn local_order_five_and_embedded_order_four() {
        // One step of y' = −y² from y(0) = 1 (exact 1/(1 + t)): the local error of the
        // fifth-order solution scales like h⁶, the embedded estimate like h⁵.
        let sys = FnSystem {
            f: |_t: f64, y: &Vector1<f64>| Vector1::new(-y[0] * y[0]),
            jac: |_t: f64, y: &Vector1<f64>| SMatrix::<f64, 1, 1>::new(-2.0 * y[0]),
        };
        let y0 = Vector1::new(1.0);
        let f0 = Vector1::new(-1.0);
        let errs = |h: f64| {
            let s = dormand_prince::step(&sys, 0.0, &y0, &f0, h, h, h);
            let local = (s.y_new[0] - 1.0 / (1.0 + h)).abs();
            let est = (s.error_sum()[0] * h).abs();
            (local, est)
        };
        let (l1, e1) = errs(0.025);
        let (l2, e2) = errs(0.0125);
        let p_local = (l1 / l2).log2();
        let p_est = (e1 / e2).log2();
        assert!((5.6..6.5).contains(&p_local), "local order + 1 = {p_local}");
        assert!((4.6..5.5).contains(&p_est), "estimate order + 1 = {p_est}");
    }

    #[test]
    fn fixed_step_global_order_five() {
        // The oscillator on [0, 2] with n equal steps: the global error falls like h⁵
        // (the stability function matches exp(z) through z⁵ only).
        let p = rp::harmonic_oscillator();
        let run = |n: usize| {
            let h = 2.0 / n as f64;
            let (mut t, mut y) = (0.0, p.x0);
            let mut f = p.system.rhs(t, &y);
            for _ in 0..n {
                let s = dormand_prince::step(&p.system, t, &y, &f, h, h, t + h);
                (t, y, f) = (t + h, s.y_new, s.k[6]);
            }
            (y - p.system.exact(2.0)).amax()
        };
        let (e1, e2, e3) = (run(8), run(16), run(32));
        for (a, b) in [(e1, e2), (e2, e3)] {
            let p = (a / b).log2();
            assert!(
                (4.7..5.4).contains(&p),
                "observed order {p} ({e1:e}, {e2:e}, {e3:e})"
            );
        }
    }

    #[test]
    fn stiff_problem_is_reported_not_crawled() {
        let p = rp::van_der_pol();
        let r = dopri5(&p.system, p.t0, p.tf(), p.x0, &Dopri5Options::default());
        match r {
            Err(SolveError::LikelyStiff { steps, t }) => {
                assert!((1000..1100).contains(&steps), "steps {steps}");
                assert!(t > 0.0 && t < p.tf());
                let msg = SolveError::LikelyStiff { t, steps }.to_string();
                assert!(msg.contains("--solver stiff"), "{msg}");
            }
            other => panic!("expected LikelyStiff, got {other:?}"),
        }
        // Switched off, the same run crawls into the step cap instead.
        let opts = Dopri5Options {
            stiffness_check: None,
            max_steps: 3000,
            ..Dopri5Options::default()
        };
        assert!(matches!(
            dopri5(&p.system, p.t0, p.tf(), p.x0, &opts),
            Err(SolveError::MaxSteps { steps: 3000, .. })
        ));
    }

    #[test]
    fn stiffness_check_stays_quiet_on_non_stiff_problems() {
        for tol in [1e-4, 1e-8, 1e-12] {
            let p = rp::arenstorf();
            let opts = Dopri5Options {
                stiffness_check: Some(1),
                ..Dopri5Options::with_tolerances(tol, tol)
            };
            let tf = p.reference[0].0;
            dopri5(&p.system, p.t0, tf, p.x0, &opts).unwrap();
            let p = rp::harmonic_oscillator();
            dopri5(&p.system, p.t0, p.tf(), p.x0, &opts).unwrap();
        }
    }

    #[test]
    fn errors_are_reported_with_context() {
        let p = rp::exponential_decay();
        let nan = FnSystem {
            f: |_t: f64, _y: &Vector1<f64>| Vector1::new(f64::NAN),
            jac: |_t: f64, _y: &Vector1<f64>| SMatrix::<f64, 1, 1>::zeros(),
        };
        assert!(matches!(
            dopri5(&nan, 0.0, 1.0, Vector1::new(1.0), &Dopri5Options::default()),
            Err(SolveError::NonFinite { steps: 0, .. })
        ));
        // NaN appearing later, in the middle of the run.
        let late = FnSystem {
            f: |t: f64, y: &Vector1<f64>| if t > 0.3 { Vector1::new(f64::NAN) } else { -*y },
            jac: |_t: f64, _y: &Vector1<f64>| SMatrix::<f64, 1, 1>::zeros(),
        };
        assert!(matches!(
            dopri5(
                &late,
                0.0,
                1.0,
                Vector1::new(1.0),
                &Dopri5Options::default()
            ),
            Err(SolveError::NonFinite { .. })
        ));
        let opts = Dopri5Options {
            max_steps: 3,
            ..Dopri5Options::with_tolerances(1e-12, 1e-14)
        };
        assert!(matches!(
            dopri5(&p.system, p.t0, p.tf(), p.x0, &opts),
            Err(SolveError::MaxSteps { steps: 3, .. })
        ));
        let bad = [
            Dopri5Options::with_tolerances(0.0, 1e-9),
            Dopri5Options::with_tolerances(1e-6, f64::NAN),
            Dopri5Options {
                beta: 0.3,
                ..Default::default()
            },
            Dopri5Options {
                safety: 1.5,
                ..Default::default()
            },
            Dopri5Options {
                h0: Some(-1.0),
                ..Default::default()
            },
            Dopri5Options {
                stiffness_check: Some(0),
                ..Default::default()
            },
            Dopri5Options {
                times: Some(vec![0.5, 0.2]),
                ..Default::default()
            },
            Dopri5Options {
                times: Some(vec![7.0]),
                ..Default::default()
            },
        ];
        for o in bad {
            let r = dopri5(&p.system, 0.0, 1.0, p.x0, &o);
            assert!(
                matches!(r, Err(SolveError::InvalidInput { .. })),
                "{o:?}: {r:?}"
            );
        }
        assert!(matches!(
            dopri5(&p.system, 1.0, 1.0, p.x0, &Dopri5Options::default()),
            Err(SolveError::InvalidInput { .. })
        ));
    }
}
