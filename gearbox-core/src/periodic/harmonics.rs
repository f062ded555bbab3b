//! Mean, harmonics and peak-to-peak of a periodic signal sampled uniformly over exactly one
//! period: `y_j = y(t0 + jT/M)`, `j = 0 … M−1` (the end point `t0 + T`, equal to the first,
//! left out), as [`sample_orbit`](super::sample_orbit) returns.
//!
//! **Fourier coefficients** by the discrete Fourier sums (the trapezoidal rule on a period,
//! exact for trigonometric polynomials of degree below `M/2` and spectrally accurate for
//! smooth periodic signals):
//!
//! ```text
//! mean = (1/M) Σ y_j
//! a_k  = (2/M) Σ y_j cos(2πkj/M),   b_k = (2/M) Σ y_j sin(2πkj/M)        (1 ≤ k < M/2)
//! y(t) ≈ mean + Σ_k A_k cos(kω(t − t0) + φ_k),   A_k = √(a_k² + b_k²),  φ_k = atan2(−b_k, a_k)
//! ```
//!
//! with `ω = 2π/T` and the phase relative to the first sample.
//!
//! **Peak-to-peak** `max − min` with each extremum refined by the parabola through the
//! extreme sample and its two (periodic) neighbours: `y0 − b²/(4a)`, `b = (y₊ − y₋)/2`,
//! `a = (y₊ − 2y0 + y₋)/2`. The raw extreme sample is off by up to `|y''| h²/8` (`h` the
//! spacing); the parabola removes that term and leaves an error of order `h³` or smaller,
//! so a few hundred samples per period give the peak-to-peak to about 1e-6 relative
//! for a signal dominated by its first harmonics.

use super::PeriodicError;

/// Harmonic `k` of a periodic signal: `a cos(kωτ) + b sin(kωτ) = A cos(kωτ + φ)`.
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Harmonic {
    /// The harmonic number `k ≥ 1` (frequency `kω`).
    pub k: usize,
    /// Cosine coefficient `a_k`.
    pub cos: f64,
    /// Sine coefficient `b_k`.
    pub sin: f64,
    /// Amplitude `A_k = √(a_k² + b_k²)`.
    pub amplitude: f64,
    /// Phase `φ_k = atan2(−b_k, a_k)` in `(−π, π]` (radians, relative to the first sample).
    pub phase: f64,
}

/// The mean and the first harmonics of a signal.
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[derive(Clone, Debug, PartialEq)]
pub struct Fourier {
    /// The mean over the period.
    pub mean: f64,
    /// Harmonics `1 … kmax`, in order (`harmonics[k − 1]` is harmonic `k`).
    pub harmonics: Vec<Harmonic>,
}

fn check(samples: &[f64], min: usize, harmonic: usize) -> Result<(), PeriodicError> {
    if samples.len() < min {
        return Err(PeriodicError::TooFewSamples {
            samples: samples.len(),
            harmonic,
        });
    }
    match samples.iter().position(|y| !y.is_finite()) {
        Some(j) => Err(PeriodicError::InvalidInput {
            what: format!("sample {j} is not finite ({})", samples[j]),
        }),
        None => Ok(()),
    }
}

/// The mean of the samples over the period.
///
/// Errors: [`PeriodicError::TooFewSamples`] for no samples, [`PeriodicError::InvalidInput`]
/// for a NaN/∞ sample.
pub fn mean(samples: &[f64]) -> Result<f64, PeriodicError> {
    check(samples, 1, 0)?;
    Ok(samples.iter().sum::<f64>() / samples.len() as f64)
}

/// Harmonic `k ≥ 1` of the samples (see the module documentation).
///
/// Errors: [`PeriodicError::TooFewSamples`] unless `M > 2k`, [`PeriodicError::InvalidInput`]
/// for `k = 0` or a NaN/∞ sample.
pub fn harmonic(samples: &[f64], k: usize) -> Result<Harmonic, PeriodicError> {
    if k == 0 {
        return Err(PeriodicError::InvalidInput {
            what: "harmonic 0 is the mean: ask for k ≥ 1".into(),
        });
    }
    check(samples, 2 * k + 1, k)?;
    let m = samples.len();
    let (mut a, mut b) = (0.0, 0.0);
    for (j, y) in samples.iter().enumerate() {
        // The angle from (k·j mod M) keeps it in [0, 2π) exactly as far as the integers go.
        let th = std::f64::consts::TAU * ((k * j) % m) as f64 / m as f64;
        a += y * th.cos();
        b += y * th.sin();
    }
    let (a, b) = (2.0 * a / m as f64, 2.0 * b / m as f64);
    Ok(Harmonic {
        k,
        cos: a,
        sin: b,
        amplitude: a.hypot(b),
        phase: (-b).atan2(a),
    })
}

/// The mean and harmonics `1 … kmax`.
///
/// Errors: those of [`harmonic`] for `kmax` (nothing is computed unless all can be).
pub fn fourier(samples: &[f64], kmax: usize) -> Result<Fourier, PeriodicError> {
    let mean = mean(samples)?;
    if kmax > 0 {
        check(samples, 2 * kmax + 1, kmax)?;
    }
    let harmonics = (1..=kmax)
        .map(|k| harmonic(samples, k))
        .collect::<Result<_, _>>()?;
    Ok(Fourier { mean, harmonics })
}

/// `(min, max)` of the periodic signal, each refined by a parabola through the extreme
/// sample and its periodic neighbours (see the module documentation).
///
/// Errors: [`PeriodicError::TooFewSamples`] for fewer than 3 samples,
/// [`PeriodicError::InvalidInput`] for a NaN/∞ sample.
pub fn extrema(samples: &[f64]) -> Result<(f64, f64), PeriodicError> {
    check(samples, 3, 1)?;
    let m = samples.len();
    let refine = |j: usize| {
        let (ym, y0, yp) = (samples[(j + m - 1) % m], samples[j], samples[(j + 1) % m]);
        let (b, a) = ((yp - ym) / 2.0, (yp - 2.0 * y0 + ym) / 2.0);
        // A vertex beyond the neighbours (a flat or noisy top) is not trusted.
        if a != 0.0 && (b / (2.0 * a)).abs() <= 1.0 {
            y0 - b * b / (4.0 * a)
        } else {
            y0
        }
    };
    let arg = |better: fn(f64, f64) -> bool| {
        (1..m).fold(0, |best, j| {
            if better(samples[j], samples[best]) {
                j
            } else {
                best
            }
        })
    };
    let (jmin, jmax) = (arg(|a, b| a < b), arg(|a, b| a > b));
    Ok((refine(jmin), refine(jmax)))
}

/// Peak-to-peak `max − min` over the period, from [`extrema`].
pub fn peak_to_peak(samples: &[f64]) -> Result<f64, PeriodicError> {
    let (lo, hi) = extrema(samples)?;
    Ok(hi - lo)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn sampled(m: usize, y: impl Fn(f64) -> f64) -> Vec<f64> {
        (0..m).map(|j| y(TAU * j as f64 / m as f64)).collect()
    }

    /// A trigonometric polynomial is recovered exactly (to rounding) term by term.
    #[test]
    fn coefficients_of_a_trigonometric_polynomial() {
        let y = sampled(64, |th| {
            0.7 + 2.0 * (th + 0.3).cos() - 0.5 * (3.0 * th).sin() + 0.1 * (5.0 * th - 1.0).cos()
        });
        let f = fourier(&y, 5).unwrap();
        assert!((f.mean - 0.7).abs() < 1e-14);
        let h1 = f.harmonics[0];
        assert!((h1.amplitude - 2.0).abs() < 1e-14 && (h1.phase - 0.3).abs() < 1e-14);
        assert!(f.harmonics[1].amplitude < 1e-14);
        // −0.5 sin 3θ = 0.5 cos(3θ + π/2).
        let h3 = f.harmonics[2];
        assert!((h3.sin + 0.5).abs() < 1e-14 && (h3.phase - TAU / 4.0).abs() < 1e-13);
        let h5 = f.harmonics[4];
        assert!((h5.amplitude - 0.1).abs() < 1e-14 && (h5.phase + 1.0).abs() < 1e-12);
        assert!(matches!(
            harmonic(&y, 32),
            Err(PeriodicError::TooFewSamples {
                samples: 64,
                harmonic: 32
            })
        ));
        assert!(harmonic(&y, 0).is_err());
    }

    /// Peaks between samples: cos(θ − θ₀) with θ₀ half a spacing off the grid. The raw
    /// samples miss 1 − cos(π/M) = 4.8e-3 (M = 32) at each end; the parabola is within
    /// 1e-4 of the exact peak-to-peak 2 (its error, O(h⁴) here for a symmetric peak, is
    /// about h⁴/96·… ≈ 1e-5).
    #[test]
    fn peak_to_peak_between_samples() {
        let m = 32;
        let off = TAU / m as f64 / 2.0;
        let y = sampled(m, |th| (th - off).cos());
        let raw =
            y.iter().copied().fold(f64::MIN, f64::max) - y.iter().copied().fold(f64::MAX, f64::min);
        assert!((raw - 2.0).abs() > 9e-3);
        assert!((peak_to_peak(&y).unwrap() - 2.0).abs() < 1e-4);
        assert!(peak_to_peak(&[1.0, f64::NAN, 0.0]).is_err());
        assert!(peak_to_peak(&[1.0, 2.0]).is_err());
    }
}
