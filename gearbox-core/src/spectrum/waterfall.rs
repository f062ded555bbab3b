//! Short-time spectra (a waterfall, or spectrogram): the record cut into segments of
//! `L = 2^k` points that overlap by a fraction `p`, each windowed and transformed on its
//! own ([`waterfall`]); or, for a run-up, each expressed in orders of the mean reference
//! speed over its segment ([`order_waterfall`]).
//!
//! Segment `j` starts at sample `j·H`, `H = max(1, round(L·(1 − p)))`, and is kept while it
//! fits in the record; it is labelled by its midpoint `t0 + (j·H + L/2)·dt`. The trade-off
//! is the uncertainty of any short-time transform: a segment of `T_s = L·dt` seconds
//! resolves `1/T_s` Hz, and a frequency that moves by `ḟ·T_s` within a segment smears over
//! that many Hz. For a linear sweep the smeared peak is centred on the instantaneous
//! frequency at the segment's midpoint (the window is symmetric), which is what the test of
//! a chirp checks. Overlap (½ is usual for Hann) adds slices, not resolution.

use super::SpectrumError;
use super::amplitude::{OrderSpectrum, Spectrum, amplitude_spectrum};
use super::resample::Uniform;
use super::window::Window;

/// One segment's spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct Slice {
    /// Midpoint of the segment \[s\].
    pub t_mid: f64,
    /// Its spectrum.
    pub spectrum: Spectrum,
}

/// One segment's spectrum in orders of the mean reference speed over it.
#[derive(Clone, Debug, PartialEq)]
pub struct OrderSlice {
    /// Midpoint of the segment \[s\].
    pub t_mid: f64,
    /// Its spectrum, over orders of the segment's mean reference speed
    /// ([`OrderSpectrum::reference_speed`]).
    pub spectrum: OrderSpectrum,
}

/// The first sample of every segment of `segment` points, `overlap` apart, in `n` samples.
fn starts(n: usize, segment: usize, overlap: f64) -> Result<Vec<usize>, SpectrumError> {
    if !(0.0..1.0).contains(&overlap) {
        return Err(SpectrumError::BadOverlap { overlap });
    }
    if segment > n {
        return Err(SpectrumError::SegmentTooLong { segment, record: n });
    }
    let hop = ((segment as f64 * (1.0 - overlap)).round() as usize).max(1);
    Ok((0..=(n - segment) / hop).map(|j| j * hop).collect())
}

/// The spectra of `signal`'s segments of `segment` points (a power of two), overlapping by
/// the fraction `overlap`, through `window`: see the [module](self).
///
/// # Errors
/// [`SpectrumError::BadOverlap`] outside `[0, 1)`, [`SpectrumError::SegmentTooLong`], and
/// those of [`amplitude_spectrum`] for the segment length, the interval or the samples.
pub fn waterfall(
    signal: &Uniform,
    segment: usize,
    overlap: f64,
    window: Window,
) -> Result<Vec<Slice>, SpectrumError> {
    starts(signal.values.len(), segment, overlap)?
        .into_iter()
        .map(|s| {
            Ok(Slice {
                t_mid: signal.t0 + (s as f64 + segment as f64 / 2.0) * signal.dt,
                spectrum: amplitude_spectrum(&signal.values[s..s + segment], signal.dt, window)?,
            })
        })
        .collect()
}

/// [`waterfall`] with each slice in orders of the mean of `speed` \[rad/s\] over its
/// segment; `speed` is sampled on `signal`'s grid (one value per sample).
///
/// # Errors
/// Those of [`waterfall`]; [`SpectrumError::BadTimes`] when `speed` and `signal` differ in
/// length; [`SpectrumError::BadReference`] for a segment whose mean speed is zero or not
/// finite.
pub fn order_waterfall(
    signal: &Uniform,
    speed: &[f64],
    segment: usize,
    overlap: f64,
    window: Window,
) -> Result<Vec<OrderSlice>, SpectrumError> {
    if speed.len() != signal.values.len() {
        return Err(SpectrumError::BadTimes {
            detail: format!(
                "{} speed samples for {} signal samples",
                speed.len(),
                signal.values.len()
            ),
        });
    }
    let slices = waterfall(signal, segment, overlap, window)?;
    let first = starts(signal.values.len(), segment, overlap)?;
    slices
        .into_iter()
        .zip(first)
        .map(|(slice, s)| {
            let mean = speed[s..s + segment].iter().sum::<f64>() / segment as f64;
            Ok(OrderSlice {
                t_mid: slice.t_mid,
                spectrum: slice.spectrum.in_orders(mean)?,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::resample::resample_fn;
    use std::f64::consts::TAU;

    #[test]
    fn segments_and_their_midpoints() {
        assert_eq!(
            starts(1024, 256, 0.5).unwrap(),
            vec![0, 128, 256, 384, 512, 640, 768]
        );
        assert_eq!(starts(256, 256, 0.0).unwrap(), vec![0]);
        assert!(starts(100, 256, 0.5).is_err() && starts(1024, 256, 1.0).is_err());
        let u = Uniform {
            t0: 1.0,
            dt: 0.01,
            values: vec![0.0; 1024],
        };
        let w = waterfall(&u, 256, 0.5, Window::Hann).unwrap();
        assert_eq!(w.len(), 7);
        assert!((w[0].t_mid - 2.28).abs() < 1e-12 && (w[6].t_mid - 9.96).abs() < 1e-12);
        assert!(matches!(
            waterfall(&u, 100, 0.5, Window::Hann),
            Err(SpectrumError::NotPowerOfTwo { n: 100 })
        ));
    }

    #[test]
    fn a_chirps_waterfall_tracks_the_instantaneous_frequency() {
        // sin(2π(f0 t + ½ḟ t²)): f(t) = 20 + 10 t Hz over 4 s. Segments of 0.256 s (Δf =
        // 3.9 Hz) in which f moves 2.56 Hz, 0.66 bin: the symmetric smear peaks at f(t_mid)
        // to well within a tenth of a bin.
        let (f0, rate) = (20.0, 10.0);
        let u = resample_fn(
            |t| Some((TAU * (f0 * t + 0.5 * rate * t * t)).sin()),
            0.0,
            4.096,
            4096,
        )
        .unwrap();
        let slices = waterfall(&u, 256, 0.5, Window::Hann).unwrap();
        assert_eq!(slices.len(), 31);
        for s in &slices {
            let p = s.spectrum.peaks(1, 0.0)[0];
            let want = f0 + rate * s.t_mid;
            assert!(
                (p.freq_hz - want).abs() < 0.1 * s.spectrum.df,
                "t = {}: {} Hz, want {want}",
                s.t_mid,
                p.freq_hz
            );
            // Smeared over 0.66 bin, the amplitude stays within a few % of 1.
            assert!((p.amplitude - 1.0).abs() < 0.05, "{}", p.amplitude);
        }
    }

    #[test]
    fn an_order_stays_put_through_a_run_up() {
        // Ω = 20 + 10 t rad/s, θ = 20 t + 5 t²; an excitation of order 6, sin(6θ), whose
        // frequency sweeps 19 → 76 Hz.
        let theta = |t: f64| 20.0 * t + 5.0 * t * t;
        let u = resample_fn(|t| Some(0.5 * (6.0 * theta(t)).sin()), 0.0, 4.0, 8192).unwrap();
        let speed: Vec<f64> = u.times().iter().map(|t| 20.0 + 10.0 * t).collect();
        let slices = order_waterfall(&u, &speed, 512, 0.5, Window::Hann).unwrap();
        for s in &slices {
            let p = s.spectrum.peaks(1, 0.0)[0];
            // The mean of the segment's samples is Ω half a sample before the midpoint.
            let want = 20.0 + 10.0 * (s.t_mid - 0.5 * u.dt);
            assert!(
                (s.spectrum.reference_speed - want).abs() < 1e-9,
                "mean speed at {}",
                s.t_mid
            );
            assert!((p.order - 6.0).abs() < 0.1 * s.spectrum.d_order, "{p:?}");
        }
        assert!(order_waterfall(&u, &speed[1..], 512, 0.5, Window::Hann).is_err());
    }
}
