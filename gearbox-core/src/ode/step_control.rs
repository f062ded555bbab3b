//! The step loop that dopri5 and rodas share (both after Hairer's codes): the checks at the
//! top of every attempt, the error norm, the retries of non-finite trials, the two
//! step-size controllers (DOPRI5's PI controller, RODAS's predictive one) and the limits on
//! the step after an accepted one.

use nalgebra::SVector;

use super::error::SolveError;
use super::solution::Stats;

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

/// The checks before every step attempt at `t` with step `h`: the attempt cap
/// ([`SolveError::MaxSteps`]) and the smallest step, `0.1|h| ≤ eps·|t|`
/// ([`SolveError::StepSizeTooSmall`], the test of DOPRI5 and RODAS).
#[inline]
pub(crate) fn check_attempt(
    stats: &Stats,
    max_steps: usize,
    t: f64,
    h: f64,
) -> Result<(), SolveError> {
    if stats.steps + stats.rejected >= max_steps {
        return Err(SolveError::MaxSteps {
            t,
            steps: stats.steps + stats.rejected,
        });
    }
    if 0.1 * h.abs() <= t.abs() * f64::EPSILON || h == 0.0 {
        return Err(SolveError::StepSizeTooSmall { t, h: h.abs() });
    }
    Ok(())
}

/// The count of trial steps with a NaN/inf result in one run. A trial that overflowed (a
/// step far too large for a steep nonlinearity) is retried much smaller; a NaN region of the
/// model keeps producing such trials as the steps creep up to it, so the count is per run,
/// not per step.
#[derive(Default)]
pub(crate) struct NonFiniteTrials(usize);

impl NonFiniteTrials {
    /// Count one more at `t` after `steps` accepted steps: [`SolveError::NonFinite`] past
    /// [`MAX_NONFINITE_TRIALS`], else the caller retries with `h/10`.
    #[inline]
    pub(crate) fn count(&mut self, t: f64, steps: usize) -> Result<(), SolveError> {
        self.0 += 1;
        if self.0 > MAX_NONFINITE_TRIALS {
            return Err(SolveError::NonFinite { t, steps });
        }
        Ok(())
    }
}

/// DOPRI5's step-size controller with Lund (PI) stabilisation (Hairer & Wanner II, §IV.2):
/// `fac = err^(1/5 − 0.75β) / err_old^β`, and `h_new = h / max(1/fac_max, min(1/fac_min,
/// fac/safety))`, with `err_old = max(err, 1e-4)` of the last accepted step. A rejected step
/// shrinks by `min(1/fac_min, err^(1/5−0.75β)/safety)`. `β = 0` is the classical I
/// controller.
pub(crate) struct PiController {
    safety: f64,
    beta: f64,
    /// `1/5 − 0.75β`.
    expo1: f64,
    /// `1/fac_min`, the largest shrink factor.
    facc1: f64,
    /// `1/fac_max`, the smallest.
    facc2: f64,
    /// `max(err, 1e-4)` of the last accepted step.
    facold: f64,
}

impl PiController {
    pub(crate) fn new(safety: f64, fac_min: f64, fac_max: f64, beta: f64) -> Self {
        PiController {
            safety,
            beta,
            expo1: 0.2 - beta * 0.75,
            facc1: 1.0 / fac_min,
            facc2: 1.0 / fac_max,
            facold: 1e-4,
        }
    }

    /// The proposed next step after the accepted step `h` with error `err ≤ 1`, which it
    /// remembers.
    #[inline]
    pub(crate) fn accepted(&mut self, err: f64, h: f64) -> f64 {
        let fac11 = err.powf(self.expo1);
        let fac = (fac11 / self.facold.powf(self.beta) / self.safety).clamp(self.facc2, self.facc1);
        self.facold = err.max(1e-4);
        h / fac
    }

    /// The retry of the rejected step `h` with error `err > 1`.
    #[inline]
    pub(crate) fn rejected(&self, err: f64, h: f64) -> f64 {
        let fac11 = err.powf(self.expo1);
        h / self.facc1.min(fac11 / self.safety)
    }
}

/// RODAS's step-size controller: `h_new = h / max(1/fac_max, min(1/fac_min,
/// err^(1/4)/safety))`, with Gustafsson's predictive controller after the first accepted
/// step (Hairer & Wanner II, eq. IV.8.21): `fac = max(fac, (h_acc/h)(err²/err_acc)^(1/4)/
/// safety)`, `h_acc` and `err_acc = max(err, 1e-2)` those of the last accepted step.
pub(crate) struct PredictiveController {
    safety: f64,
    /// `1/fac_min`, the largest shrink factor.
    fac1: f64,
    /// `1/fac_max`, the smallest.
    fac2: f64,
    /// Gustafsson's correction on.
    predictive: bool,
    /// The last accepted step.
    h_acc: f64,
    /// `max(err, 1e-2)` of the last accepted step.
    err_acc: f64,
}

impl PredictiveController {
    pub(crate) fn new(safety: f64, fac_min: f64, fac_max: f64, predictive: bool) -> Self {
        PredictiveController {
            safety,
            fac1: 1.0 / fac_min,
            fac2: 1.0 / fac_max,
            predictive,
            h_acc: 0.0,
            err_acc: 0.0,
        }
    }

    /// The proposed next step after the accepted step `h` with error `err ≤ 1`, the
    /// `steps`-th accepted one (the predictive correction from the second on).
    #[inline]
    pub(crate) fn accepted(&mut self, err: f64, h: f64, steps: usize) -> f64 {
        let mut fac = (err.powf(0.25) / self.safety).clamp(self.fac2, self.fac1);
        if self.predictive {
            if steps > 1 {
                let facgus = ((self.h_acc / h) * (err * err / self.err_acc).powf(0.25)
                    / self.safety)
                    .clamp(self.fac2, self.fac1);
                fac = fac.max(facgus);
            }
            self.h_acc = h;
            self.err_acc = err.max(1e-2);
        }
        h / fac
    }

    /// The retry of the rejected step `h` with error `err > 1`.
    #[inline]
    pub(crate) fn rejected(&self, err: f64, h: f64) -> f64 {
        h / (err.powf(0.25) / self.safety).clamp(self.fac2, self.fac1)
    }
}

/// The step after an accepted one in direction `dir`: the proposal `h_new` capped at
/// `hmax`, and, right after a rejection, no larger than the step `h` just accepted.
#[inline]
pub(crate) fn next_step(h_new: f64, h: f64, hmax: f64, dir: f64, after_reject: bool) -> f64 {
    let mut h_new = h_new;
    if h_new.abs() > hmax {
        h_new = dir * hmax;
    }
    if after_reject {
        h_new = dir * h_new.abs().min(h.abs());
    }
    h_new
}
