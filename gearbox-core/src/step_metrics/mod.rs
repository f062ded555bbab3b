//! Step-response metrics, three kinds, named for what they are.
//!
//! 1. [`report`](fn@report): exactly the report's MATLAB `compute_metrics` (Listings 1 and 2):
//!    ```matlab
//!    steady_state = mean(response(end-10:end));      % the last 11 samples
//!    overshoot    = max(response) - steady_state;    % an absolute value, not a percentage
//!    [peak, location] = findpeaks(response, time);
//!    if length(location) > 1, avg_period = mean(diff(location)); else, avg_period = NaN; end
//!    ```
//!    with MATLAB's `findpeaks` ([`findpeaks`](fn@findpeaks)). Its numbers depend on the
//!    sampling: on ode45's output the "steady state" is wherever the last 11 samples happen
//!    to sit, and the period is the spacing of whatever strict local maxima the samples
//!    show, physical or not.
//! 2. [`stepinfo`](fn@stepinfo): MATLAB's `stepinfo(y, t, yfinal, yinit)` definitions (rise
//!    time 10–90 %, transient and settling time with a 2 % threshold, overshoot and
//!    undershoot in %, peak, peak time), from samples with linear interpolation between them.
//! 3. [`accurate`](fn@accurate) / [`accurate_with_slope`]: from a dense output `y(t)` (a
//!    tight-tolerance solution's interpolant, or an exact response): the steady state passed
//!    in from the equilibrium solve, the true maximum, maxima located by root-finding the
//!    slope, and the period from successive maxima, ignoring maxima whose prominence is
//!    below the solver's tolerance (ripple, not oscillation).
//!
//! Files: [`report`](mod@report), [`findpeaks`](mod@findpeaks), [`stepinfo`](mod@stepinfo),
//! [`accurate`](mod@accurate) (with [`refine_grid`]); the extrema are refined by Brent's
//! root-finder of [`roots::brent`](crate::roots::brent).

pub mod accurate;
pub mod findpeaks;
pub mod report;
pub mod stepinfo;
#[cfg(test)]
mod tests;

pub use accurate::{
    AccurateMetrics, AccurateOptions, Extremum, accurate, accurate_with_slope, refine_grid,
};
pub use findpeaks::findpeaks;
pub use report::{ReportMetrics, report};
pub use stepinfo::{StepInfo, StepInfoOptions, stepinfo};

use crate::error::{AnalysisError, check_finite};

/// Samples `(t, y)` of one length, finite, at strictly increasing times.
pub(crate) fn check_samples(
    t: &[f64],
    y: &[f64],
    context: &'static str,
) -> Result<(), AnalysisError> {
    if t.len() != y.len() {
        return Err(AnalysisError::Dimension {
            context,
            what: "y",
            got: format!("{} samples", y.len()),
            expected: format!("{} samples (one per time)", t.len()),
        });
    }
    // One pass without early exit for the common case; the passes below name the fault.
    let mut ok = true;
    let mut last = f64::NEG_INFINITY;
    for (&ti, &yi) in t.iter().zip(y) {
        ok &= ti.is_finite() & yi.is_finite() & (ti > last);
        last = ti;
    }
    if ok {
        return Ok(());
    }
    check_finite(t, "t", context)?;
    check_finite(y, "y", context)?;
    if let Some(i) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(AnalysisError::InvalidArgument {
            name: "t",
            context,
            reason: format!(
                "times must increase strictly; t[{}] = {} follows t[{i}] = {}",
                i + 1,
                t[i + 1],
                t[i]
            ),
        });
    }
    Ok(())
}
