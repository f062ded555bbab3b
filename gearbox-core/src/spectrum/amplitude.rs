//! The single-sided amplitude spectrum of uniform samples ([`amplitude_spectrum`]), its
//! peaks refined between bins ([`Spectrum::peaks`]) and its frequencies in orders of a
//! reference speed ([`Spectrum::in_orders`]).
//!
//! **Peak interpolation.** A tone at bin `k + s·δ` (`s = ±1` towards the larger neighbour,
//! `0 ≤ δ ≤ ½`) gives the two largest bins the ratio `r = a_{k+s}/a_k = K(1 − δ)/K(δ)`, with
//! `K` the window's exact kernel ([`Window::kernel`]). `r` rises monotonically from `K(1)`
//! at `δ = 0` to 1 at `δ = ½` for every window here (`K` decreases over its main lobe), so
//! `δ` is found by bisection on `[0, ½]` to machine precision (60 halvings), then the
//! amplitude is `a_k / K(δ)`. For Hann and a long record this is Grandke's
//! `δ = (2r − 1)/(r + 1)`; for the rectangular window `δ = r/(1 + r)`.
//!
//! **The error it leaves.** The inversion is exact for one complex exponential. Every other
//! component `j` of amplitude `A_j`, `Δ_j` bins away, adds up to `A_j·K(Δ_j)` to each of
//! the two bins, and a real sine's own image at `−f` is such a component, `Δ ≈ 2f/Δf` bins
//! away. The relative amplitude error is therefore about `Σ_j (A_j/A)·K(Δ_j)`, and the
//! frequency error (in bins) about twice that. With the sidelobe envelopes
//! `K(Δ) ≈ 1/(πΔ)` (rectangular), `1/(πΔ³)` (Hann, `Δ ≫ 1`) and below `2.2·10⁻⁵` (−93 dB,
//! flat-top, beyond its five-bin main lobe): two equal Hann-windowed sines 20 bins apart
//! read within 4·10⁻⁵ of their amplitude and 10⁻⁴ bins of their frequency, rectangular
//! ones only within 2 %. The flat-top window's main lobe is flat, so the ratio of its two
//! bins barely changes with `δ` (by about 0.015 per bin) and its frequency error is some 100
//! times its amplitude error: read frequencies with Hann, amplitudes with either. Without
//! interpolation the error would be the scalloping loss of
//! the table in [`super::window`] (15 % for Hann).

use nalgebra::Complex;

use super::window::Window;
use super::{MIN_POINTS, SpectrumError, fft};

/// A single-sided amplitude spectrum: bin `k` at `freq_hz[k] = k·df`, `k = 0 ..= N/2`.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Spectrum {
    /// Bin frequencies `k·df` \[Hz\], 0 to Nyquist.
    pub freq_hz: Vec<f64>,
    /// Amplitude of each bin, in the signal's unit: a sine of amplitude `A` on a bin reads
    /// `A` (peak, not RMS). Bin 0 is 0: the mean is in [`dc`](Self::dc).
    pub amplitude: Vec<f64>,
    /// Resolution `1/T = 1/(N·dt)` \[Hz\].
    pub df: f64,
    /// Sampling interval \[s\].
    pub dt: f64,
    /// Samples `N` (a power of two).
    pub points: usize,
    /// The window applied.
    #[cfg_attr(feature = "serde", serde(serialize_with = "window_name"))]
    pub window: Window,
    /// The window-weighted mean taken out before the transform (the signal's mean for a
    /// record of whole periods).
    pub dc: f64,
}

#[cfg(feature = "serde")]
fn window_name<S: serde::Serializer>(w: &Window, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(w.name())
}

/// A local maximum of a [`Spectrum`], refined between bins.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct Peak {
    /// Interpolated frequency \[Hz\].
    pub freq_hz: f64,
    /// Interpolated amplitude (the scalloping loss undone).
    pub amplitude: f64,
    /// The bin of the maximum.
    pub bin: usize,
    /// Where the tone lies from that bin, in bins (−½ … ½).
    pub offset: f64,
}

/// The single-sided amplitude spectrum of `samples` taken every `dt` seconds, through
/// `window`: the window-weighted mean removed (into [`Spectrum::dc`]), the window applied,
/// the FFT, and the scaling `2|X_k|/(N·CG)` (`|X_k|/(N·CG)` at 0 and Nyquist) so that a sine
/// of amplitude `A` on a bin reads `A`. See the [module](super) for the mathematics.
///
/// # Errors
/// [`SpectrumError::TooFewPoints`] below [`MIN_POINTS`], [`NotPowerOfTwo`](SpectrumError::NotPowerOfTwo),
/// [`BadInterval`](SpectrumError::BadInterval) for a `dt` that is not positive and finite,
/// [`NonFinite`](SpectrumError::NonFinite) for the first NaN or infinite sample.
pub fn amplitude_spectrum(
    samples: &[f64],
    dt: f64,
    window: Window,
) -> Result<Spectrum, SpectrumError> {
    let n = samples.len();
    if n < MIN_POINTS {
        return Err(SpectrumError::TooFewPoints { n, min: MIN_POINTS });
    }
    if !n.is_power_of_two() {
        return Err(SpectrumError::NotPowerOfTwo { n });
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SpectrumError::BadInterval { dt });
    }
    if let Some((index, &value)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(SpectrumError::NonFinite { index, value });
    }
    let w = window.values(n);
    let wsum: f64 = w.iter().sum();
    let dc = samples.iter().zip(&w).map(|(x, w)| x * w).sum::<f64>() / wsum;
    let mut data: Vec<Complex<f64>> = samples
        .iter()
        .zip(&w)
        .map(|(x, w)| Complex::new((x - dc) * w, 0.0))
        .collect();
    fft::fft(&mut data)?;
    let cg = window.coherent_gain();
    let half = n / 2;
    let amplitude: Vec<f64> = data[..=half]
        .iter()
        .enumerate()
        .map(|(k, z)| {
            if k == 0 {
                0.0
            } else {
                let edge = if k == half { 1.0 } else { 2.0 };
                edge * z.norm() / (n as f64 * cg)
            }
        })
        .collect();
    let df = 1.0 / (n as f64 * dt);
    Ok(Spectrum {
        freq_hz: (0..=half).map(|k| k as f64 * df).collect(),
        amplitude,
        df,
        dt,
        points: n,
        window,
        dc,
    })
}

impl Spectrum {
    /// Nyquist's frequency `1/(2·dt)` \[Hz\], the last bin.
    pub fn nyquist(&self) -> f64 {
        0.5 / self.dt
    }

    /// The equivalent noise bandwidth \[Hz\]: the window's ENBW in bins times `df`.
    pub fn enbw_hz(&self) -> f64 {
        self.window.enbw_bins() * self.df
    }

    /// The `max` largest local maxima (bins 1 … N/2 − 1, larger than the left neighbour and
    /// not smaller than the right), at least `threshold` times the largest bin, each refined
    /// between bins as the [module](self) describes; largest first. An all-zero spectrum
    /// has no peaks.
    pub fn peaks(&self, max: usize, threshold: f64) -> Vec<Peak> {
        let a = &self.amplitude;
        let last = a.len().saturating_sub(1);
        let top = a.iter().copied().fold(0.0_f64, f64::max);
        if top <= 0.0 || last < 2 {
            return Vec::new();
        }
        let mut found: Vec<Peak> = (1..last)
            .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] >= threshold * top)
            .map(|k| self.refine(k))
            .collect();
        found.sort_by(|p, q| q.amplitude.total_cmp(&p.amplitude));
        found.truncate(max);
        found
    }

    /// The peak at bin `k` (a local maximum with both neighbours), interpolated.
    fn refine(&self, k: usize) -> Peak {
        let a = &self.amplitude;
        let (s, r) = if a[k + 1] >= a[k - 1] {
            (1.0, a[k + 1] / a[k])
        } else {
            (-1.0, a[k - 1] / a[k])
        };
        let n = self.points;
        let ratio = |d: f64| self.window.kernel(1.0 - d, n) / self.window.kernel(d, n);
        let (mut lo, mut hi) = (0.0_f64, 0.5_f64);
        if r <= ratio(0.0) {
            hi = 0.0;
        } else if r >= 1.0 {
            lo = 0.5;
        } else {
            // Bisection: the ratio rises monotonically on [0, ½]; 60 halvings reach ε.
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if ratio(mid) < r {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
        }
        let d = 0.5 * (lo + hi);
        let offset = s * d;
        Peak {
            freq_hz: (k as f64 + offset) * self.df,
            amplitude: a[k] / self.window.kernel(d, n),
            bin: k,
            offset,
        }
    }

    /// The same spectrum over orders of the reference speed `speed` \[rad/s\]: order
    /// `= f / (|Ω|/2π)` (a shaft turning backwards has the same orders).
    ///
    /// # Errors
    /// [`SpectrumError::BadReference`] for a speed that is zero or not finite.
    pub fn in_orders(&self, speed: f64) -> Result<OrderSpectrum, SpectrumError> {
        if !(speed.is_finite() && speed != 0.0) {
            return Err(SpectrumError::BadReference { speed });
        }
        let reference_hz = speed.abs() / std::f64::consts::TAU;
        Ok(OrderSpectrum {
            order: self.freq_hz.iter().map(|f| f / reference_hz).collect(),
            d_order: self.df / reference_hz,
            reference_speed: speed,
            reference_hz,
            spectrum: self.clone(),
        })
    }
}

/// A [`Spectrum`] with its frequencies in orders of a reference speed.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct OrderSpectrum {
    /// Order of each bin, `freq_hz[k] / reference_hz`.
    pub order: Vec<f64>,
    /// Resolution in orders, `df / reference_hz`.
    pub d_order: f64,
    /// The reference speed \[rad/s\] as given.
    pub reference_speed: f64,
    /// Its rotation frequency `|Ω|/2π` \[Hz\]: order 1.
    pub reference_hz: f64,
    /// The spectrum in Hz.
    pub spectrum: Spectrum,
}

/// A peak of an [`OrderSpectrum`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct OrderPeak {
    /// Interpolated order.
    pub order: f64,
    /// The peak in Hz.
    pub peak: Peak,
}

impl OrderSpectrum {
    /// The spectrum's [`peaks`](Spectrum::peaks), with their orders.
    pub fn peaks(&self, max: usize, threshold: f64) -> Vec<OrderPeak> {
        self.spectrum
            .peaks(max, threshold)
            .into_iter()
            .map(|peak| OrderPeak {
                order: peak.freq_hz / self.reference_hz,
                peak,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// `Σ A_j sin(2π f_j t + φ_j)` plus `offset` on `n` points of spacing `dt`.
    fn sines(n: usize, dt: f64, offset: f64, parts: &[(f64, f64, f64)]) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                offset
                    + parts
                        .iter()
                        .map(|(a, f, p)| a * (TAU * f * t + p).sin())
                        .sum::<f64>()
            })
            .collect()
    }

    #[test]
    fn a_sine_on_a_bin_reads_its_amplitude_in_every_window() {
        let (n, dt) = (256, 0.01);
        let df = 1.0 / (n as f64 * dt);
        let x = sines(n, dt, 0.0, &[(2.5, 20.0 * df, 0.3)]);
        for w in Window::ALL {
            let s = amplitude_spectrum(&x, dt, w).unwrap();
            assert!(
                (s.amplitude[20] - 2.5).abs() < 1e-12,
                "{w}: {}",
                s.amplitude[20]
            );
            let p = s.peaks(1, 0.0)[0];
            assert_eq!(p.bin, 20);
            assert!((p.freq_hz - 20.0 * df).abs() < 1e-9 * df, "{w}: {p:?}");
        }
    }

    #[test]
    fn sum_of_off_bin_sines_finds_each_frequency_and_amplitude() {
        // Incommensurate frequencies, off-bin, at least 30 bins apart and from 0: the error
        // bound of the module is Σ (A_j/A)·K(Δ_j), with K(30) ≈ 1/(π·30³) = 1.2e-5 for Hann
        // and below 2.2e-5 beyond five bins for the flat-top window, at amplitude ratios up
        // to 5.5; frequencies in bins about twice that for Hann, ~100 times for flat-top.
        let (n, dt) = (4096, 1e-3);
        let df = 1.0 / (n as f64 * dt);
        let parts = [
            (1.0, 17.0 * 2f64.sqrt(), 0.1),
            (0.4, 50.0 * 3f64.sqrt(), 1.3),
            (2.2, 31.4159, -0.7),
        ];
        let x = sines(n, dt, 0.75, &parts);
        for (w, amp_tol, freq_tol_bins) in
            [(Window::Hann, 1e-4, 2e-4), (Window::FlatTop, 2e-4, 1e-2)]
        {
            let s = amplitude_spectrum(&x, dt, w).unwrap();
            assert!((s.dc - 0.75).abs() < 1e-3, "{w}: dc {}", s.dc);
            let peaks = s.peaks(3, 1e-3);
            assert_eq!(peaks.len(), 3, "{w}: {peaks:?}");
            for (a, f, _) in parts {
                let p = peaks
                    .iter()
                    .min_by(|p, q| (p.freq_hz - f).abs().total_cmp(&(q.freq_hz - f).abs()))
                    .unwrap();
                assert!(
                    (p.freq_hz - f).abs() < freq_tol_bins * df,
                    "{w}: {f} Hz read {} ({} bins off)",
                    p.freq_hz,
                    (p.freq_hz - f) / df
                );
                assert!(
                    (p.amplitude - a).abs() < amp_tol * a,
                    "{w}: amplitude {a} read {}",
                    p.amplitude
                );
            }
        }
    }

    #[test]
    fn without_interpolation_the_scalloping_loss_shows() {
        // Halfway between bins the largest Hann bin reads 1 − 0.151 of the amplitude.
        let (n, dt) = (1024, 1e-3);
        let df = 1.0 / (n as f64 * dt);
        let x = sines(n, dt, 0.0, &[(1.0, 100.5 * df, 0.0)]);
        let s = amplitude_spectrum(&x, dt, Window::Hann).unwrap();
        let raw = s.amplitude[100].max(s.amplitude[101]);
        assert!(
            (raw - (1.0 - Window::Hann.scalloping_loss())).abs() < 1e-4,
            "{raw}"
        );
        let p = s.peaks(1, 0.0)[0];
        assert!((p.amplitude - 1.0).abs() < 1e-5 && (p.freq_hz / df - 100.5).abs() < 1e-5);
    }

    #[test]
    fn a_sine_in_orders_of_a_reference_speed() {
        // A shaft at 30 rad/s (4.775 Hz); a 7th-order excitation at 33.42 Hz.
        let speed = 30.0;
        let f = 7.0 * speed / TAU;
        let (n, dt) = (2048, 2e-3);
        let x = sines(n, dt, 0.0, &[(0.3, f, 0.2)]);
        let s = amplitude_spectrum(&x, dt, Window::Hann).unwrap();
        let o = s.in_orders(-speed).unwrap();
        assert!((o.d_order - s.df * TAU / speed).abs() < 1e-15);
        let p = o.peaks(1, 0.0)[0];
        assert!((p.order - 7.0).abs() < 1e-4, "{p:?}");
        assert!((p.peak.amplitude - 0.3).abs() < 1e-4);
        assert!(s.in_orders(0.0).is_err() && s.in_orders(f64::NAN).is_err());
    }

    #[test]
    fn parseval_for_the_scaled_spectrum() {
        // Rectangular window, mean-free signal: Σx²/N = ½Σ_{0<k<N/2} a_k² + a_{N/2}².
        let (n, dt) = (512, 1e-2);
        let x = sines(
            n,
            dt,
            0.0,
            &[(1.0, 3.3, 0.0), (0.5, 11.7, 1.0), (0.1, 40.1, 2.0)],
        );
        let mean = x.iter().sum::<f64>() / n as f64;
        let power: f64 = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n as f64;
        let s = amplitude_spectrum(&x, dt, Window::Rectangular).unwrap();
        let last = s.amplitude.len() - 1;
        let spectral: f64 = s.amplitude[1..last]
            .iter()
            .map(|a| 0.5 * a * a)
            .sum::<f64>()
            + s.amplitude[last].powi(2);
        assert!(
            (power - spectral).abs() < 1e-12 * power,
            "{power} vs {spectral}"
        );
    }

    #[test]
    fn bad_records_are_errors() {
        let x = vec![0.0; 100];
        assert_eq!(
            amplitude_spectrum(&x, 0.1, Window::Hann),
            Err(SpectrumError::NotPowerOfTwo { n: 100 })
        );
        assert!(matches!(
            amplitude_spectrum(&x[..8], 0.1, Window::Hann),
            Err(SpectrumError::TooFewPoints { n: 8, .. })
        ));
        assert!(matches!(
            amplitude_spectrum(&x[..64], 0.0, Window::Hann),
            Err(SpectrumError::BadInterval { .. })
        ));
        let mut y = vec![0.0; 64];
        y[9] = f64::NAN;
        assert!(matches!(
            amplitude_spectrum(&y, 0.1, Window::Hann),
            Err(SpectrumError::NonFinite { index: 9, .. })
        ));
        let zero = amplitude_spectrum(&vec![1.0; 64], 0.1, Window::Hann).unwrap();
        assert!(zero.peaks(5, 0.0).is_empty() && (zero.dc - 1.0).abs() < 1e-15);
    }
}
