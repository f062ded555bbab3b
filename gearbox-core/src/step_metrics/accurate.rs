//! Step metrics from a dense output: the true maximum, maxima located by root-finding the
//! slope, and the period from successive maxima whose prominence is above the solver's
//! tolerance.

use crate::error::{AnalysisError, check_finite};
use crate::roots::brent::brent_root;

/// Options of [`accurate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccurateOptions {
    /// Maxima with a prominence (MATLAB `findpeaks` definition, over the refined extrema)
    /// below this are ignored: pass the solver's error tolerance at the response's scale
    /// (e.g. `atol + rtol·|y|`), so that step-size ripple does not count as oscillation.
    /// Default `0.0` (keep every maximum).
    pub min_prominence: f64,
    /// Absolute tolerance on the time of each extremum, for the root-finder. Default
    /// `1e-12` s.
    pub t_tol: f64,
}

impl Default for AccurateOptions {
    fn default() -> Self {
        Self {
            min_prominence: 0.0,
            t_tol: 1e-12,
        }
    }
}

/// One refined local extremum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extremum {
    /// Time (s).
    pub t: f64,
    /// Value.
    pub y: f64,
    /// Prominence (maxima only; NaN for minima).
    pub prominence: f64,
}

/// Metrics from a dense output.
#[derive(Clone, Debug, PartialEq)]
pub struct AccurateMetrics {
    /// The steady state given (from the equilibrium solve).
    pub steady_state: f64,
    /// The true maximum over the interval (a refined interior maximum or an endpoint).
    pub max: f64,
    /// Its time (s).
    pub t_max: f64,
    /// `max − steady_state`.
    pub overshoot: f64,
    /// The retained local maxima (prominence ≥ `min_prominence`), in time order.
    pub maxima: Vec<Extremum>,
    /// Local maxima found but ignored for a prominence below `min_prominence`.
    pub ignored: Vec<Extremum>,
    /// Median spacing of successive retained maxima; NaN below 2 (s). The median, not the
    /// mean, because the first interval of a step response is shortened by the forced
    /// onset (0.231 s against 0.246 s for the tiltrotor at Tm = 30) and the last maxima of
    /// a decaying oscillation approach the solution's accuracy: the free oscillation's
    /// period is the typical spacing.
    pub period: f64,
    /// Mean spacing of the retained maxima, `(t_last − t_first)/(n − 1)`; NaN below 2 (s).
    pub mean_period: f64,
}

/// Metrics from a dense output `y(t)` sampled on `grid`, with the slope estimated by the
/// fourth-order central difference `(y(t−2h) − 8y(t−h) + 8y(t+h) − y(t+2h)) / 12h`
/// (one-sided second order within `2h` of an end), `h = 10⁻² · mean grid spacing`: with a
/// grid that resolves the response (several points per radian of its fastest oscillation)
/// this is near the optimal step `eps^(1/5)·τ` for a time scale `τ`, so the slope error is
/// about `10⁻¹²` of its scale. See [`accurate_with_slope`] when the slope is known exactly.
///
/// `grid` must increase strictly and be fine enough that each interval holds at most one
/// extremum (e.g. [`refine_grid`] of the solver's step boundaries).
pub fn accurate<F: Fn(f64) -> f64>(
    y: F,
    grid: &[f64],
    steady_state: f64,
    opts: &AccurateOptions,
) -> Result<AccurateMetrics, AnalysisError> {
    let (lo, hi) = match (grid.first(), grid.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => (0.0, 0.0),
    };
    let h0 = if grid.len() > 1 {
        (hi - lo) / (grid.len() - 1) as f64
    } else {
        1.0
    };
    let h = 1e-2 * h0;
    let slope = |t: f64| {
        if t - 2.0 * h >= lo && t + 2.0 * h <= hi {
            (y(t - 2.0 * h) - 8.0 * y(t - h) + 8.0 * y(t + h) - y(t + 2.0 * h)) / (12.0 * h)
        } else if t + 2.0 * h <= hi {
            (-3.0 * y(t) + 4.0 * y(t + h) - y(t + 2.0 * h)) / (2.0 * h)
        } else {
            (3.0 * y(t) - 4.0 * y(t - h) + y(t - 2.0 * h)) / (2.0 * h)
        }
    };
    accurate_with_slope(&y, slope, grid, steady_state, opts)
}

/// Metrics from a dense output `y(t)` and its slope `dy(t)` (e.g. `C·f(x(t))` for a model):
///
/// 1. the slope is sampled on `grid`; each sign change `+ → −` brackets a maximum and
///    `− → +` a minimum, refined by Brent's root-finder on `dy` to `t_tol`;
/// 2. each maximum's prominence is computed over the sequence of refined extrema plus the
///    two endpoint values (MATLAB's definition: height above the higher of the lowest points
///    between it and the nearest higher maximum on each side, or the end of the data);
/// 3. maxima with prominence below `min_prominence` are ignored; the period is the median
///    spacing of successive retained ones (the mean is also given); the maximum is the
///    largest of the endpoint values and the refined maxima.
///
/// Errors: [`AnalysisError::InvalidArgument`] for a grid with fewer than 3 points or not
/// strictly increasing, or a negative tolerance; [`AnalysisError::NonFinite`] for a
/// non-finite steady state or grid, or a non-finite `y` / `dy` on the grid.
pub fn accurate_with_slope<F: Fn(f64) -> f64, G: Fn(f64) -> f64>(
    y: F,
    dy: G,
    grid: &[f64],
    steady_state: f64,
    opts: &AccurateOptions,
) -> Result<AccurateMetrics, AnalysisError> {
    const CTX: &str = "accurate step metrics";
    let bad = |name, reason: String| AnalysisError::InvalidArgument {
        name,
        context: CTX,
        reason,
    };
    check_finite(grid, "grid", CTX)?;
    check_finite(&[steady_state], "steady_state", CTX)?;
    if grid.len() < 3 {
        return Err(bad(
            "grid",
            format!("needs at least 3 points, got {}", grid.len()),
        ));
    }
    if let Some(i) = grid.windows(2).position(|w| w[1] <= w[0]) {
        return Err(bad(
            "grid",
            format!("must increase strictly (at index {})", i + 1),
        ));
    }
    if !(opts.min_prominence >= 0.0 && opts.t_tol >= 0.0) {
        return Err(bad("opts", "tolerances must be ≥ 0".into()));
    }
    let s: Vec<f64> = grid.iter().map(|&t| dy(t)).collect();
    check_finite(&s, "dy(grid)", CTX)?;
    let yg: Vec<f64> = grid.iter().map(|&t| y(t)).collect();
    check_finite(&yg, "y(grid)", CTX)?;

    // Extrema, in time order: (t, y, is_max).
    let mut ext: Vec<(f64, f64, bool)> = Vec::new();
    let mut i = 0;
    while i + 1 < grid.len() {
        let (a, b) = (s[i], s[i + 1]);
        let is_max = a > 0.0 && b <= 0.0;
        let is_min = a < 0.0 && b >= 0.0;
        if is_max || is_min {
            let tr = if b == 0.0 {
                grid[i + 1]
            } else {
                brent_root(&dy, grid[i], grid[i + 1], a, b, opts.t_tol)
            };
            // An exact zero slope at an interior grid point is the extremum itself; skip the
            // next interval's sign test at that point so it is not counted twice.
            if b == 0.0 {
                i += 1;
            }
            if tr > grid[0] && tr < grid[grid.len() - 1] {
                ext.push((tr, y(tr), is_max));
            }
        }
        i += 1;
    }

    // Prominence over [start, extrema…, end].
    let n_last = grid.len() - 1;
    let mut seq: Vec<(f64, f64, bool)> = Vec::with_capacity(ext.len() + 2);
    seq.push((grid[0], yg[0], false));
    seq.extend(ext.iter().copied());
    seq.push((grid[n_last], yg[n_last], false));
    let mut maxima = Vec::new();
    let mut ignored = Vec::new();
    for (j, &(tj, vj, is_max)) in seq.iter().enumerate() {
        if !is_max {
            continue;
        }
        let mut left = vj;
        for &(_, v, m) in seq[..j].iter().rev() {
            if m && v > vj {
                break;
            }
            left = left.min(v);
        }
        let mut right = vj;
        for &(_, v, m) in &seq[j + 1..] {
            if m && v > vj {
                break;
            }
            right = right.min(v);
        }
        let e = Extremum {
            t: tj,
            y: vj,
            prominence: vj - left.max(right),
        };
        if e.prominence >= opts.min_prominence {
            maxima.push(e);
        } else {
            ignored.push(e);
        }
    }
    let (period, mean_period) = if maxima.len() > 1 {
        let mut gaps: Vec<f64> = maxima.windows(2).map(|w| w[1].t - w[0].t).collect();
        gaps.sort_by(f64::total_cmp);
        let k = gaps.len();
        let median = if k % 2 == 1 {
            gaps[k / 2]
        } else {
            0.5 * (gaps[k / 2 - 1] + gaps[k / 2])
        };
        (
            median,
            (maxima[maxima.len() - 1].t - maxima[0].t) / (maxima.len() - 1) as f64,
        )
    } else {
        (f64::NAN, f64::NAN)
    };
    let mut best = (grid[0], yg[0]);
    for &(t, v, _) in
        seq.iter()
            .filter(|e| e.2)
            .chain(std::iter::once(&(grid[n_last], yg[n_last], false)))
    {
        if v > best.1 {
            best = (t, v);
        }
    }
    Ok(AccurateMetrics {
        steady_state,
        max: best.1,
        t_max: best.0,
        overshoot: best.1 - steady_state,
        maxima,
        ignored,
        period,
        mean_period,
    })
}

/// A grid through the given step boundaries with `per_step` equal subintervals in each step
/// (the natural grid for a piecewise-polynomial dense output). Boundaries must increase.
pub fn refine_grid(boundaries: &[f64], per_step: usize) -> Vec<f64> {
    let k = per_step.max(1);
    let mut g = Vec::with_capacity(boundaries.len().saturating_sub(1) * k + 1);
    for w in boundaries.windows(2) {
        for j in 0..k {
            g.push(w[0] + (w[1] - w[0]) * j as f64 / k as f64);
        }
    }
    if let Some(&b) = boundaries.last() {
        g.push(b);
    }
    g
}
