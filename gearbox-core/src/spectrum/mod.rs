//! Amplitude spectra of sampled signals: the FFT, windows, single-sided amplitude scaling,
//! peaks with sub-bin interpolation, orders of a reference speed, resampling onto a uniform
//! grid and short-time spectra (waterfalls), one per file:
//!
//! * [`fft`](mod@fft): the iterative radix-2 complex FFT and a real-input helper;
//! * [`window`]: the cosine-sum windows (rectangular, Hann, flat-top), their coherent gain,
//!   equivalent noise bandwidth and kernel;
//! * [`amplitude`]: [`amplitude_spectrum`], its [`Spectrum`], peaks and orders;
//! * [`resample`]: a signal given at nonuniform times, or as a function of time (a solver's
//!   dense output), onto `2^k` uniform points;
//! * [`waterfall`](mod@waterfall): short-time spectra over a run, in Hz or in orders of a
//!   reference speed.
//!
//! # The mathematics
//!
//! **DFT.** `N` samples `x_n = x(t0 + n·Δt)`, `n = 0 … N − 1`, of a record of length
//! `T = N·Δt` have the discrete Fourier transform
//!
//! ```text
//! X_k = Σ_{n=0}^{N−1} w_n x_n e^{−2πi·kn/N},   k = 0 … N − 1,
//! ```
//!
//! with a window `w_n`. Bin `k` is the frequency `f_k = k·Δf`, `Δf = 1/T`: the resolution is
//! the inverse of the record length, whatever the sampling rate. The highest frequency
//! represented is Nyquist's `f_s/2 = 1/(2Δt)` (bin `N/2`); content above it aliases, which is
//! why [`resample`] asks for enough points (a solver's dense output can be sampled as finely
//! as wanted).
//!
//! **Scaling.** A sine `A·cos(2πf·t + φ)` with `f` on bin `k` gives `|X_k| = A·N·CG/2`, where
//! `CG = (1/N)·Σ w_n` is the window's coherent gain. The single-sided amplitude spectrum is
//! therefore
//!
//! ```text
//! a_k = 2·|X_k| / (N·CG)   for 0 < k < N/2,      a_0 = |X_0| / (N·CG),   a_{N/2} = |X_{N/2}| / (N·CG),
//! ```
//!
//! so a sine of amplitude `A` reads `A` at its bin (a peak reading, not RMS). The mean is
//! taken out before the transform (the window-weighted mean, so that bin 0 is exactly zero
//! and the mean's leakage does not bury the lowest bins) and reported separately as
//! [`Spectrum::dc`].
//!
//! **Leakage and windows.** A frequency between bins spreads over all bins through the
//! window's kernel `W(δ)` (δ in bins from the tone). The rectangular window has the narrowest
//! main lobe but sidelobes falling only as `1/δ` and a scalloping loss of 36 % (−3.9 dB)
//! halfway between bins; Hann's sidelobes fall as `1/δ³` and its scalloping loss is 15 %
//! (−1.4 dB); the flat-top window reads any frequency's amplitude to 0.01 dB at the cost of a
//! main lobe five bins wide. The equivalent noise bandwidth `ENBW = N·Σw²/(Σw)²` (in bins)
//! converts an amplitude spectrum of noise into a density. See [`Window`].
//!
//! **Peaks.** [`Spectrum::peaks`] refines each local maximum between its bin and the larger
//! neighbour by inverting the window's exact kernel (see [`Window::kernel`]): the result is
//! exact for one complex exponential, and what remains is the leakage of everything else
//! into those two bins (see [`amplitude`]).
//!
//! **Orders.** For rotating machinery a frequency is read in orders of a shaft speed `Ω`
//! (rad/s): order `= f / (Ω/2π)`. A mesh of `z` teeth excites order `z` of its shaft; during
//! a run-up its frequency sweeps while its order stays put ([`Spectrum::in_orders`],
//! [`order_waterfall`]).
//!
//! References: F. J. Harris, "On the use of windows for harmonic analysis with the discrete
//! Fourier transform", Proc. IEEE 66 (1978) 51–83 (windows, CG, ENBW, scalloping);
//! G. Heinzel, A. Rüdiger, R. Schilling, "Spectrum and spectral density estimation by the
//! DFT", MPI Hannover (2002) (scaling, flat-top windows); T. Grandke, "Interpolation
//! algorithms for discrete Fourier transforms of weighted signals", IEEE Trans. Instrum.
//! Meas. 32 (1983) 350–355 (the two-bin interpolation).
//!
//! ```
//! use gearbox_core::spectrum::{Window, amplitude_spectrum};
//!
//! // 3 N·m at 12.3 Hz (off-bin) on a 2 s record of 1024 points.
//! let dt = 2.0 / 1024.0;
//! let x: Vec<f64> = (0..1024)
//!     .map(|n| 1.0 + 3.0 * (std::f64::consts::TAU * 12.3 * n as f64 * dt).sin())
//!     .collect();
//! let s = amplitude_spectrum(&x, dt, Window::Hann).unwrap();
//! assert!((s.df - 0.5).abs() < 1e-12 && (s.dc - 1.0).abs() < 1e-3);
//! let p = &s.peaks(1, 0.0)[0];
//! assert!((p.freq_hz - 12.3).abs() < 1e-4 && (p.amplitude - 3.0).abs() < 1e-3);
//! ```

pub mod amplitude;
pub mod fft;
pub mod resample;
pub mod waterfall;
pub mod window;

pub use amplitude::{OrderPeak, OrderSpectrum, Peak, Spectrum, amplitude_spectrum};
pub use fft::{fft, one_sided_amplitude, real_fft};
pub use resample::{Uniform, resample_fn, resample_linear, uniform_times};
pub use waterfall::{OrderSlice, Slice, order_waterfall, waterfall};
pub use window::Window;

/// The fewest points a spectrum is computed from.
pub const MIN_POINTS: usize = 16;

/// What a spectrum needs besides the samples. The defaults suit a run's steady oscillation:
/// Hann, 4096 points, the 5 largest peaks above 0.1 % of the largest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpectrumOptions {
    /// The window. Default [`Window::Hann`]: low leakage, 15 % worst-case scalloping before
    /// interpolation, exact peaks after it.
    pub window: Window,
    /// Uniform points the record is resampled to: a power of two, at least [`MIN_POINTS`].
    /// Default 4096.
    pub points: usize,
    /// How many peaks [`Spectrum::peaks`] reports. Default 5.
    pub peaks: usize,
    /// Peaks below this fraction of the largest are dropped. Default 1e-3 (−60 dB).
    pub threshold: f64,
}

impl Default for SpectrumOptions {
    fn default() -> Self {
        Self {
            window: Window::Hann,
            points: 4096,
            peaks: 5,
            threshold: 1e-3,
        }
    }
}

/// Why a spectrum cannot be computed. Every variant carries the offending value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpectrumError {
    /// The radix-2 FFT needs a power-of-two length.
    #[error("{n} points is not a power of two")]
    NotPowerOfTwo { n: usize },
    /// Fewer samples than a spectrum needs.
    #[error("{n} points is too few (at least {min})")]
    TooFewPoints { n: usize, min: usize },
    /// A sample that is NaN or infinite.
    #[error("sample {index} is not finite ({value})")]
    NonFinite { index: usize, value: f64 },
    /// The sampling interval is not a positive finite number.
    #[error("sampling interval {dt} must be positive and finite")]
    BadInterval { dt: f64 },
    /// An interval `[t0, t1]` that is empty, reversed or not finite.
    #[error("time interval [{t0}, {t1}] is empty or not finite")]
    BadRange { t0: f64, t1: f64 },
    /// Times that decrease, or times and values of different lengths.
    #[error("sample times must be non-decreasing, with one value each ({detail})")]
    BadTimes { detail: String },
    /// A time where the signal has no value (outside the data, or the function said so).
    #[error("the signal has no value at t = {t}")]
    NoValue { t: f64 },
    /// A reference speed that is zero or not finite, so orders mean nothing.
    #[error("reference speed {speed} rad/s cannot define orders (zero or not finite)")]
    BadReference { speed: f64 },
    /// A waterfall's overlap outside `[0, 1)`.
    #[error("overlap {overlap} must be in [0, 1)")]
    BadOverlap { overlap: f64 },
    /// A waterfall segment longer than the record.
    #[error("segment of {segment} points is longer than the record of {record}")]
    SegmentTooLong { segment: usize, record: usize },
}
