//! MATLAB's `stepinfo` on samples: rise, transient and settling times, overshoot and
//! undershoot, peak and peak time.

use super::check_samples;
use crate::error::{AnalysisError, check_finite};

/// Options of [`stepinfo`] (MATLAB's name-value arguments).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfoOptions {
    /// `'SettlingTimeThreshold'`: default `0.02` (2 %).
    pub settling_threshold: f64,
    /// `'RiseTimeLimits'`: default `(0.1, 0.9)`.
    pub rise_limits: (f64, f64),
    /// `yinit`, the value before the step: default `0.0`.
    pub y_init: f64,
}

impl Default for StepInfoOptions {
    fn default() -> Self {
        Self {
            settling_threshold: 0.02,
            rise_limits: (0.1, 0.9),
            y_init: 0.0,
        }
    }
}

/// MATLAB's `stepinfo` characteristics (field names as MATLAB's struct).
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepInfo {
    /// Time from the first crossing of `yinit + RT₁·(yfinal − yinit)` to the first crossing
    /// of `yinit + RT₂·(yfinal − yinit)` (s); NaN if the response never gets there.
    pub rise_time: f64,
    /// First time after which `|y − yfinal| ≤ ST · max|y − yfinal|` (s).
    pub transient_time: f64,
    /// First time after which `|y − yfinal| ≤ ST · |yfinal − yinit|` (s); NaN if the last
    /// sample is still outside the band.
    pub settling_time: f64,
    /// Minimum of `y` once it has risen (from the upper rise crossing on).
    pub settling_min: f64,
    /// Maximum of `y` once it has risen.
    pub settling_max: f64,
    /// `100 · max(0, max(ynorm) − 1)` with `ynorm = (y − yinit)/(yfinal − yinit)` (%).
    pub overshoot: f64,
    /// `100 · max(0, −min(ynorm))` (%).
    pub undershoot: f64,
    /// Peak of `|y − yinit|`.
    pub peak: f64,
    /// Time of the peak (s).
    pub peak_time: f64,
}

/// MATLAB's `stepinfo(y, t, yfinal, yinit)` on samples (current definitions, R2021b on:
/// settling relative to `|yfinal − yinit|`, transient time relative to the peak error).
///
/// Times are measured from `t[0]`, the instant of the step. Crossing times (rise limits, the
/// settling and transient band) are interpolated linearly between the samples on either side,
/// so on a fine grid they converge to the crossings of the continuous response.
///
/// Errors: [`AnalysisError::InvalidArgument`] if `y_final == y_init` (the step has no size),
/// for a threshold outside `(0, 1)`, rise limits not `0 ≤ RT₁ < RT₂ ≤ 1`, fewer than 2
/// samples, or times that do not increase; [`AnalysisError::Dimension`],
/// [`AnalysisError::NonFinite`].
pub fn stepinfo(
    t: &[f64],
    y: &[f64],
    y_final: f64,
    opts: &StepInfoOptions,
) -> Result<StepInfo, AnalysisError> {
    check_samples(t, y, CTX)?;
    stepinfo_checked(t, y, y_final, opts)
}

const CTX: &str = "stepinfo";

/// [`stepinfo`] on samples already through `check_samples` (the Monte Carlo sample checks
/// them once for this and [`peak_period`](super::report::peak_period)).
///
/// The normalised output `(y − y_init)/(y_final − y_init)` and the error `|y − y_final|` are
/// recomputed where needed rather than stored (the same expressions, so the same values; no
/// allocation).
pub(crate) fn stepinfo_checked(
    t: &[f64],
    y: &[f64],
    y_final: f64,
    opts: &StepInfoOptions,
) -> Result<StepInfo, AnalysisError> {
    let bad = |name, reason: String| AnalysisError::InvalidArgument {
        name,
        context: CTX,
        reason,
    };
    if t.len() < 2 {
        return Err(bad(
            "t",
            format!("needs at least 2 samples, got {}", t.len()),
        ));
    }
    check_finite(&[y_final, opts.y_init], "y_final / y_init", CTX)?;
    if y_final == opts.y_init {
        return Err(bad(
            "y_final",
            format!("equals y_init = {}: the step has no size", opts.y_init),
        ));
    }
    let st = opts.settling_threshold;
    if !(st > 0.0 && st < 1.0) {
        return Err(bad(
            "settling_threshold",
            format!("must be in (0, 1), got {st}"),
        ));
    }
    let (r1, r2) = opts.rise_limits;
    if !(0.0 <= r1 && r1 < r2 && r2 <= 1.0) {
        return Err(bad(
            "rise_limits",
            format!("must satisfy 0 ≤ RT1 < RT2 ≤ 1, got ({r1}, {r2})"),
        ));
    }
    let t0 = t[0];
    let y0 = opts.y_init;
    let span = y_final - y0;
    let ynorm = |i: usize| (y[i] - y0) / span;

    // Rise: first upward crossings of the normalised limits.
    let first_crossing = |level: f64| -> Option<(usize, f64)> {
        if ynorm(0) >= level {
            return Some((0, t[0]));
        }
        (1..y.len()).find(|&i| ynorm(i) >= level).map(|i| {
            let (a, b) = (ynorm(i - 1), ynorm(i));
            (i, t[i - 1] + (t[i] - t[i - 1]) * (level - a) / (b - a))
        })
    };
    let low = first_crossing(r1);
    let high = first_crossing(r2);
    let rise_time = match (low, high) {
        (Some((_, tl)), Some((_, th))) => th - tl,
        _ => f64::NAN,
    };
    let (settling_min, settling_max) = match high {
        Some((i, _)) => y[i..]
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            }),
        None => (f64::NAN, f64::NAN),
    };

    // Settling and transient: the last exit from a band around y_final.
    let err = |i: usize| (y[i] - y_final).abs();
    let last_exit = |band: f64| -> f64 {
        match (0..y.len()).rposition(|i| err(i) > band) {
            None => 0.0,
            Some(i) if i + 1 == y.len() => f64::NAN,
            Some(i) => {
                let (a, b) = (err(i), err(i + 1));
                t[i] + (t[i + 1] - t[i]) * (a - band) / (a - b) - t0
            }
        }
    };
    // One pass for the extremes: of y, of the error |y − y_final| (from 0) and of the
    // distance |y − y_init| (its first maximum is the peak), each folded as a separate
    // pass would fold it.
    let (mut y_lo, mut y_hi, mut emax) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64);
    let (mut ipk, mut peak) = (0, f64::NEG_INFINITY);
    for (i, &v) in y.iter().enumerate() {
        y_lo = y_lo.min(v);
        y_hi = y_hi.max(v);
        emax = emax.max((v - y_final).abs());
        let d = (v - y0).abs();
        if d > peak {
            (ipk, peak) = (i, d);
        }
    }
    let settling_time = last_exit(st * span.abs());
    let transient_time = last_exit(st * emax);
    // `v ↦ (v − y0)/span` is monotone in floating point too (a subtraction of a constant
    // and a division by one are), so the extremes of the normalised output are the
    // normalised extremes of y, swapped when the step is downward: two divisions, not 2n.
    let norm = |v: f64| (v - y0) / span;
    let (max_norm, min_norm) = if span > 0.0 {
        (norm(y_hi), norm(y_lo))
    } else {
        (norm(y_lo), norm(y_hi))
    };

    Ok(StepInfo {
        rise_time,
        transient_time,
        settling_time,
        settling_min,
        settling_max,
        // `+ 0.0` turns a −0 (from −min = −0) into 0.
        overshoot: 100.0 * (max_norm - 1.0).max(0.0) + 0.0,
        undershoot: 100.0 * (-min_norm).max(0.0) + 0.0,
        peak,
        peak_time: t[ipk] - t0,
    })
}
