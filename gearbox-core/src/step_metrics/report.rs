//! The report's step metrics, exactly as its MATLAB `compute_metrics` (see the
//! [module documentation](super)).

use super::check_samples;
use super::findpeaks::findpeaks;
use crate::error::AnalysisError;

/// The report's metrics (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct ReportMetrics {
    /// `mean(response(end-10:end))`: the mean of the last 11 samples.
    pub steady_state: f64,
    /// `max(response) − steady_state` (same unit as the response).
    pub overshoot: f64,
    /// `mean(diff(location))` of the findpeaks peaks, NaN with fewer than 2 peaks (s).
    pub period: f64,
    /// Times of the findpeaks peaks (s).
    pub peak_times: Vec<f64>,
    /// Values at the findpeaks peaks.
    pub peak_values: Vec<f64>,
}

/// The report's `compute_metrics` on samples `(t, y)` (see the module documentation).
///
/// Errors: [`AnalysisError::InvalidArgument`] with fewer than 11 samples (`response(end-10:end)`
/// would fail in MATLAB) or times that do not increase; [`AnalysisError::Dimension`],
/// [`AnalysisError::NonFinite`].
pub fn report(t: &[f64], y: &[f64]) -> Result<ReportMetrics, AnalysisError> {
    const CTX: &str = "report step metrics";
    check_samples(t, y, CTX)?;
    if y.len() < 11 {
        return Err(AnalysisError::InvalidArgument {
            name: "y",
            context: CTX,
            reason: format!(
                "needs at least 11 samples (mean of the last 11), got {}",
                y.len()
            ),
        });
    }
    let tail = &y[y.len() - 11..];
    let steady_state = tail.iter().sum::<f64>() / 11.0;
    let max = y.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let peaks = findpeaks(y);
    let peak_times: Vec<f64> = peaks.iter().map(|&i| t[i]).collect();
    let peak_values: Vec<f64> = peaks.iter().map(|&i| y[i]).collect();
    let period = if peak_times.len() > 1 {
        // mean(diff(location)), summed as MATLAB does (not telescoped).
        let d: Vec<f64> = peak_times.windows(2).map(|w| w[1] - w[0]).collect();
        d.iter().sum::<f64>() / d.len() as f64
    } else {
        f64::NAN
    };
    Ok(ReportMetrics {
        steady_state,
        overshoot: max - steady_state,
        period,
        peak_times,
        peak_values,
    })
}

/// The `period` of [`report`] (the mean spacing of the [`findpeaks`] maxima, NaN for fewer
/// than two) on samples already through `check_samples`, without building the peak lists:
/// the same peaks in the same order, the spacings summed from the first as `report` sums
/// them.
pub(crate) fn peak_period(t: &[f64], y: &[f64]) -> f64 {
    // findpeaks: the first sample of each run of equal values; a peak is a run higher than
    // both neighbouring runs.
    // The last two runs' values (`ya` before `yb`) and the time of `yb`'s first sample.
    let (mut ya, mut yb, mut tb) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut runs = 0_usize;
    let mut last_peak: Option<f64> = None;
    let (mut sum, mut count) = (0.0_f64, 0_usize);
    let mut prev = f64::NAN;
    for (&ti, &v) in t.iter().zip(y) {
        // NaN never equals: the first sample starts a run.
        if v == prev {
            continue;
        }
        prev = v;
        if runs >= 2 && yb > ya && yb > v {
            if let Some(tp) = last_peak {
                let d = tb - tp;
                sum = if count == 0 { d } else { sum + d };
                count += 1;
            }
            last_peak = Some(tb);
        }
        (ya, yb, tb) = (yb, v, ti);
        runs += 1;
    }
    if count == 0 {
        f64::NAN
    } else {
        sum / count as f64
    }
}
