//! A signal onto a uniform grid, for the FFT: from a function of time (a solver's dense
//! output, exact to the solver's tolerance) by [`resample_fn`], or from samples at
//! nonuniform times (a solver's output points) by linear interpolation, [`resample_linear`].
//!
//! The grid of `n` points over the record `[t0, t1]` is `t_k = t0 + k·dt`, `dt = (t1 − t0)/n`,
//! `k = 0 … n − 1`: `t1` itself is left out, as the DFT treats the record as one period, so
//! that the record length is exactly `T = n·dt = t1 − t0` and the resolution `1/(t1 − t0)`.
//! For [`super::amplitude_spectrum`] `n` must be a power of two.
//!
//! Linear interpolation between samples `h` apart is exact for a line and errs by up to
//! `(2πfh)²/8 = (πfh)²/2` of the amplitude of a sine of frequency `f` (the interpolation
//! error bound `h²·max|y''|/8`): keep `f·h` small, or use the dense output, whose error is
//! the solver's.

use super::SpectrumError;
use super::amplitude::{Spectrum, amplitude_spectrum};
use super::window::Window;

/// Samples on a uniform grid: `values[k]` at `t0 + k·dt`.
#[derive(Clone, Debug, PartialEq)]
pub struct Uniform {
    /// Time of the first sample \[s\].
    pub t0: f64,
    /// Sampling interval \[s\].
    pub dt: f64,
    /// The values.
    pub values: Vec<f64>,
}

impl Uniform {
    /// The sample times `t0 + k·dt`.
    pub fn times(&self) -> Vec<f64> {
        (0..self.values.len())
            .map(|k| self.t0 + k as f64 * self.dt)
            .collect()
    }

    /// The record's amplitude spectrum (see [`amplitude_spectrum`]).
    ///
    /// # Errors
    /// As [`amplitude_spectrum`].
    pub fn spectrum(&self, window: Window) -> Result<Spectrum, SpectrumError> {
        amplitude_spectrum(&self.values, self.dt, window)
    }
}

/// The `n` grid times over `[t0, t1]`, `t0 + k·(t1 − t0)/n` for `k < n`.
///
/// # Errors
/// [`SpectrumError::BadRange`] unless `t0 < t1`, both finite;
/// [`SpectrumError::TooFewPoints`] for `n < 2`.
pub fn uniform_times(t0: f64, t1: f64, n: usize) -> Result<Vec<f64>, SpectrumError> {
    if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
        return Err(SpectrumError::BadRange { t0, t1 });
    }
    if n < 2 {
        return Err(SpectrumError::TooFewPoints { n, min: 2 });
    }
    let dt = (t1 - t0) / n as f64;
    Ok((0..n).map(|k| t0 + k as f64 * dt).collect())
}

/// `f` sampled on the `n` grid times over `[t0, t1]` (see [`uniform_times`]): for a
/// solver's dense output, `|t| trajectory.sample(t).map(…)`.
///
/// # Errors
/// As [`uniform_times`]; [`SpectrumError::NoValue`] where `f` returns `None`;
/// [`SpectrumError::NonFinite`] where it returns NaN or an infinity.
pub fn resample_fn(
    mut f: impl FnMut(f64) -> Option<f64>,
    t0: f64,
    t1: f64,
    n: usize,
) -> Result<Uniform, SpectrumError> {
    let times = uniform_times(t0, t1, n)?;
    let values = times
        .iter()
        .enumerate()
        .map(|(index, &t)| match f(t) {
            None => Err(SpectrumError::NoValue { t }),
            Some(value) if !value.is_finite() => Err(SpectrumError::NonFinite { index, value }),
            Some(v) => Ok(v),
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Uniform {
        t0,
        dt: (t1 - t0) / n as f64,
        values,
    })
}

/// Samples `y[i]` at non-decreasing times `t[i]`, interpolated linearly onto the `n` grid
/// times over `[t0, t1]`. At a repeated time (a switch) the later value holds from it on.
///
/// # Errors
/// [`SpectrumError::BadTimes`] for lengths that differ or times that decrease;
/// [`SpectrumError::NoValue`] for a grid time outside `[t[0], t[last]]`; as [`resample_fn`].
pub fn resample_linear(
    t: &[f64],
    y: &[f64],
    t0: f64,
    t1: f64,
    n: usize,
) -> Result<Uniform, SpectrumError> {
    if t.len() != y.len() {
        return Err(SpectrumError::BadTimes {
            detail: format!("{} times, {} values", t.len(), y.len()),
        });
    }
    if let Some(i) = t
        .windows(2)
        .position(|w| w[0].partial_cmp(&w[1]).is_none_or(|o| o.is_gt()))
    {
        return Err(SpectrumError::BadTimes {
            detail: format!("t[{}] = {} after t[{i}] = {}", i + 1, t[i + 1], t[i]),
        });
    }
    let value = |s: f64| -> Option<f64> {
        let (first, last) = (*t.first()?, *t.last()?);
        if !(first <= s && s <= last) {
            return None;
        }
        // The first sample later than s; the one before it is the latest at or before s.
        let j = t.partition_point(|&ti| ti <= s);
        if j == t.len() {
            return y.last().copied();
        }
        let i = j - 1;
        let h = t[j] - t[i];
        Some(y[i] + (y[j] - y[i]) * (s - t[i]) / h)
    };
    resample_fn(value, t0, t1, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_leaves_out_the_end() {
        let t = uniform_times(1.0, 2.0, 4).unwrap();
        assert_eq!(t, vec![1.0, 1.25, 1.5, 1.75]);
        assert!(uniform_times(2.0, 1.0, 4).is_err() && uniform_times(0.0, 1.0, 1).is_err());
    }

    #[test]
    fn linear_interpolation_is_exact_for_a_line_and_takes_the_later_value_at_a_switch() {
        let t = [0.0, 0.3, 1.0, 1.0, 2.0];
        let y = [0.0, 0.6, 2.0, 5.0, 7.0];
        let u = resample_linear(&t, &y, 0.0, 2.0, 8).unwrap();
        assert_eq!(u.dt, 0.25);
        for (s, v) in u.times().iter().zip(&u.values) {
            let want = if *s < 1.0 {
                2.0 * s
            } else {
                5.0 + 2.0 * (s - 1.0)
            };
            assert!((v - want).abs() < 1e-12, "t = {s}: {v} vs {want}");
        }
    }

    #[test]
    fn times_outside_or_out_of_order_are_errors() {
        assert!(resample_linear(&[0.0, 1.0], &[0.0, 1.0], 0.0, 1.0, 4).is_ok());
        // 2 is the first grid time beyond the data.
        assert!(matches!(
            resample_linear(&[0.0, 1.0], &[0.0, 1.0], 0.0, 4.0, 4),
            Err(SpectrumError::NoValue { t }) if t == 2.0
        ));
        assert!(matches!(
            resample_linear(&[0.0, 2.0, 1.0], &[0.0; 3], 0.0, 1.0, 4),
            Err(SpectrumError::BadTimes { .. })
        ));
        assert!(matches!(
            resample_fn(|t| (t < 0.5).then_some(1.0), 0.0, 1.0, 4),
            Err(SpectrumError::NoValue { t }) if t == 0.5
        ));
    }
}
