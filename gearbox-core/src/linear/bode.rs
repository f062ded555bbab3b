//! Frequency response: magnitude (dB), unwrapped phase (degrees), resonance peaks.
//!
//! `G(jω) = num(jω)/den(jω)` by Horner's rule; `|G|` in dB is `20 log₁₀|G|`.
//!
//! **Phase, unwrapped without depending on the grid.** Factored,
//! `G(jω) = k · Π(jω − zᵢ) / Π(jω − pᵢ)` with `k = lead(num)/lead(den)`, so
//! `∠G = ∠k + Σ∠(jω − zᵢ) − Σ∠(jω − pᵢ)`, and each factor's angle is a continuous function of
//! `ω` (in `(−90°, 90°)` for a left-half-plane root, `(90°, 270°)` for a right-half-plane root),
//! however coarse the grid. The returned phase is the exact principal angle of `G(jω)`
//! moved by the multiple of 360° that puts it nearest to this continuous sum, and then the
//! whole curve is shifted by a multiple of 360° so that its first value lies in
//! `(−180°, 180°]`, the convention of MATLAB's `bode` (principal value at the first frequency,
//! then unwrapped). A root exactly on the imaginary axis gives a genuine ±180° jump.
//!
//! **Resonance peaks** are the interior local maxima of `|G|` on the grid (as `findpeaks`
//! defines them), each refined to the root of the slope
//! `d|G(jω)|²/dω = 2 Re( conj(G) · j G′(jω) )`, `G′ = (num′ den − num den′)/den²` (exact
//! polynomial derivatives), by Brent's method in the bracketing grid interval. For
//! `ωn²/(s² + 2ζωn s + ωn²)` this is `ωr = ωn√(1 − 2ζ²)` with `|G| = 1/(2ζ√(1 − ζ²))`.

use nalgebra::Complex;

use crate::error::AnalysisError;
use crate::linear::polynomial::Polynomial;
use crate::linear::transfer_function::TransferFunction;
use crate::roots::brent::brent_root;
use crate::step_metrics::findpeaks;

/// One resonance peak.
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resonance {
    /// Peak frequency (rad/s).
    pub w: f64,
    /// `|G(jω)|` at the peak.
    pub mag: f64,
    /// `20 log₁₀|G(jω)|` at the peak (dB).
    pub mag_db: f64,
}

/// A frequency response on a grid.
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[derive(Clone, Debug, PartialEq)]
pub struct Bode {
    /// Frequencies (rad/s), as given.
    pub w: Vec<f64>,
    /// Magnitude, `20 log₁₀|G(jω)|` (dB; `−∞` where `G(jω) = 0` exactly).
    pub mag_db: Vec<f64>,
    /// Phase, unwrapped (degrees; see the module documentation).
    pub phase_deg: Vec<f64>,
    /// Resonance peaks, refined, in increasing frequency.
    pub peaks: Vec<Resonance>,
}

/// `n` logarithmically spaced frequencies from `w_min` to `w_max` inclusive (MATLAB's
/// `logspace(log10(w_min), log10(w_max), n)`).
///
/// Errors: [`AnalysisError::InvalidGrid`] unless `0 < w_min < w_max` are finite and `n ≥ 2`.
pub fn log_grid(w_min: f64, w_max: f64, n: usize) -> Result<Vec<f64>, AnalysisError> {
    let bad = |reason: String| AnalysisError::InvalidGrid {
        context: "log_grid",
        reason,
    };
    if !(w_min.is_finite() && w_max.is_finite() && w_min > 0.0 && w_min < w_max) {
        return Err(bad(format!(
            "needs 0 < w_min < w_max, finite; got {w_min} .. {w_max}"
        )));
    }
    if n < 2 {
        return Err(bad(format!("needs at least 2 points, got {n}")));
    }
    let (a, b) = (w_min.log10(), w_max.log10());
    Ok((0..n)
        .map(|k| match k {
            0 => w_min,
            _ if k == n - 1 => w_max,
            _ => 10f64.powf(a + (b - a) * k as f64 / (n - 1) as f64),
        })
        .collect())
}

/// A default grid for `tf`: `n` points over whole decades from one decade below the smallest
/// non-zero pole or zero magnitude to one decade above the largest (`[0.1, 10]` rad/s when all
/// are at the origin).
pub fn auto_grid(tf: &TransferFunction, n: usize) -> Result<Vec<f64>, AnalysisError> {
    let mut mags: Vec<f64> = tf.poles().iter().map(|p| p.norm()).collect();
    mags.extend(tf.zeros()?.iter().map(|z| z.norm()));
    let nz: Vec<f64> = mags.into_iter().filter(|&m| m > 0.0).collect();
    let (lo, hi) = if nz.is_empty() {
        (0.1, 10.0)
    } else {
        let mn = nz.iter().copied().fold(f64::INFINITY, f64::min);
        let mx = nz.iter().copied().fold(0.0, f64::max);
        (
            10f64.powf(mn.log10().floor() - 1.0),
            10f64.powf(mx.log10().ceil() + 1.0),
        )
    };
    log_grid(lo, hi, n)
}

/// The frequency response of `tf` on the frequencies `w` (see the module documentation).
///
/// Errors: [`AnalysisError::InvalidGrid`] for an empty grid or a frequency that is not finite
/// and positive.
pub fn bode(tf: &TransferFunction, w: &[f64]) -> Result<Bode, AnalysisError> {
    check_grid(w, "bode")?;
    let zeros = tf.zeros()?;
    let poles = tf.poles().to_vec();
    let k = tf.num().leading() / tf.den().leading();
    let mut mag_db = Vec::with_capacity(w.len());
    let mut phase_deg = Vec::with_capacity(w.len());
    let mut mag = Vec::with_capacity(w.len());
    for &wk in w {
        let g = tf.freq_response(wk);
        mag.push(g.norm());
        mag_db.push(20.0 * g.norm().log10());
        let cont = continuous_phase(k, &zeros, &poles, wk);
        let principal = g.im.atan2(g.re).to_degrees();
        phase_deg.push(principal + 360.0 * ((cont - principal) / 360.0).round());
    }
    Ok(assemble(w, &mag, mag_db, phase_deg, |w0, w1, w2| {
        refine_peak(tf, w0, w1, w2)
    }))
}

/// The [`Bode`] of a response on the grid `w`: the phase shifted by the multiple of 360°
/// that puts its first value in `(−180°, 180°]`, and the grid's interior maxima of `mag`
/// refined by `refine(w[i − 1], w[i], w[i + 1])`.
pub(crate) fn assemble(
    w: &[f64],
    mag: &[f64],
    mag_db: Vec<f64>,
    mut phase_deg: Vec<f64>,
    refine: impl Fn(f64, f64, f64) -> Resonance,
) -> Bode {
    if let Some(&p0) = phase_deg.first() {
        let shift = 360.0 * ((p0 - 180.0) / 360.0).ceil();
        if shift != 0.0 {
            phase_deg.iter_mut().for_each(|p| *p -= shift);
        }
    }
    let finite_mag: Vec<f64> = mag
        .iter()
        .map(|&m| if m.is_finite() { m } else { f64::MAX })
        .collect();
    let peaks = findpeaks(&finite_mag)
        .into_iter()
        .map(|i| refine(w[i - 1], w[i], w[i + 1]))
        .collect();
    Bode {
        w: w.to_vec(),
        mag_db,
        phase_deg,
        peaks,
    }
}

/// A frequency grid must be non-empty, every frequency finite and positive.
pub(crate) fn check_grid(w: &[f64], context: &'static str) -> Result<(), AnalysisError> {
    if w.is_empty() {
        return Err(AnalysisError::InvalidGrid {
            context,
            reason: "the frequency grid is empty".into(),
        });
    }
    if let Some(i) = w.iter().position(|&x| !(x.is_finite() && x > 0.0)) {
        return Err(AnalysisError::InvalidGrid {
            context,
            reason: format!("frequencies must be finite and > 0; w[{i}] = {}", w[i]),
        });
    }
    Ok(())
}

/// `∠k + Σ∠(jω − zᵢ) − Σ∠(jω − pᵢ)` in degrees, each angle continuous in `ω`.
fn continuous_phase(k: f64, zeros: &[Complex<f64>], poles: &[Complex<f64>], w: f64) -> f64 {
    let angle = |r: &Complex<f64>| {
        // jω − r = −Re r + j(ω − Im r)
        let a = (w - r.im).atan2(-r.re).to_degrees();
        if r.re > 0.0 && a < 0.0 { a + 360.0 } else { a }
    };
    let base = if k < 0.0 { 180.0 } else { 0.0 };
    base + zeros.iter().map(angle).sum::<f64>() - poles.iter().map(angle).sum::<f64>()
}

/// Slope of `|G(jω)|²` with respect to `ω`: `2 Re(conj(G) · j G′(jω))`.
fn mag2_slope(
    num: &Polynomial,
    den: &Polynomial,
    dnum: &Polynomial,
    dden: &Polynomial,
    w: f64,
) -> f64 {
    let s = Complex::new(0.0, w);
    let (n, d) = (num.eval_complex(s), den.eval_complex(s));
    let (dn, dd) = (dnum.eval_complex(s), dden.eval_complex(s));
    let g = n / d;
    let gp = (dn * d - n * dd) / (d * d);
    2.0 * (g.conj() * Complex::new(0.0, 1.0) * gp).re
}

/// Refine a grid maximum at `w1` (neighbours `w0 < w1 < w2`) to the root of the slope.
fn refine_peak(tf: &TransferFunction, w0: f64, w1: f64, w2: f64) -> Resonance {
    let (num, den) = (tf.num(), tf.den());
    let (dnum, dden) = (num.derivative(), den.derivative());
    let f = |w: f64| mag2_slope(num, den, &dnum, &dden, w);
    let (f0, f2) = (f(w0), f(w2));
    let w = if f0 > 0.0 && f2 < 0.0 {
        brent_root(&f, w0, w2, f0, f2, 0.0)
    } else {
        w1
    };
    let m = tf.freq_response(w).norm();
    Resonance {
        w,
        mag: m,
        mag_db: 20.0 * m.log10(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equilibrium::{EquilibriumOptions, equilibrium};
    use crate::linear::linearize::linearize;
    use crate::linear::test_models::{Rigid, TiltParams};

    fn second_order(zeta: f64, wn: f64) -> TransferFunction {
        TransferFunction::new(
            Polynomial::new(&[wn * wn]),
            Polynomial::new(&[1.0, 2.0 * zeta * wn, wn * wn]),
        )
        .unwrap()
    }

    #[test]
    fn second_order_peak_against_the_closed_form() {
        for (zeta, wn) in [(0.1_f64, 10.0_f64), (0.3, 2.0), (0.05, 28.837)] {
            let tf = second_order(zeta, wn);
            let w = log_grid(wn / 100.0, wn * 100.0, 200).unwrap();
            let b = bode(&tf, &w).unwrap();
            assert_eq!(b.peaks.len(), 1);
            let wr = wn * (1.0 - 2.0 * zeta * zeta).sqrt();
            let mr = 1.0 / (2.0 * zeta * (1.0 - zeta * zeta).sqrt());
            let p = b.peaks[0];
            assert!((p.w - wr).abs() <= 1e-12 * wr, "{} vs {wr}", p.w);
            assert!((p.mag - mr).abs() <= 1e-12 * mr, "{} vs {mr}", p.mag);
            assert!((p.mag_db - 20.0 * mr.log10()).abs() < 1e-11);
            // Phase at ωn is exactly −90°.
            let b = bode(&tf, &[wn]).unwrap();
            assert!((b.phase_deg[0] + 90.0).abs() < 1e-12);
        }
        // ζ ≥ 1/√2: no resonance.
        let tf = second_order(0.8, 1.0);
        let b = bode(&tf, &log_grid(0.01, 100.0, 300).unwrap()).unwrap();
        assert!(b.peaks.is_empty());
    }

    #[test]
    fn phase_unwraps_across_minus_180() {
        // 1/(s + 1)³: phase −3 atan ω, down to −270°; its principal value wraps at ω = √3.
        let tf = TransferFunction::new(
            Polynomial::new(&[1.0]),
            Polynomial::new(&[1.0, 3.0, 3.0, 1.0]),
        )
        .unwrap();
        let w = log_grid(0.01, 1000.0, 11).unwrap(); // deliberately coarse
        let b = bode(&tf, &w).unwrap();
        for (wk, ph) in w.iter().zip(&b.phase_deg) {
            let exact = -3.0 * wk.atan().to_degrees();
            assert!((ph - exact).abs() < 1e-10, "ω = {wk}: {ph} vs {exact}");
        }
        assert!(b.phase_deg.last().unwrap() < &-269.0);
        // Magnitude: −10 log₁₀((1 + ω²)³).
        for (wk, m) in w.iter().zip(&b.mag_db) {
            assert!((m + 30.0 * (1.0 + wk * wk).log10()).abs() < 1e-10);
        }
        // Non-minimum phase (1 − s)/(1 + s)²: also −3 atan ω (the RHP zero lags).
        let tf = TransferFunction::new(
            Polynomial::new(&[-1.0, 1.0]),
            Polynomial::new(&[1.0, 2.0, 1.0]),
        )
        .unwrap();
        let b = bode(&tf, &w).unwrap();
        for (wk, ph) in w.iter().zip(&b.phase_deg) {
            assert!(
                (ph + 3.0 * wk.atan().to_degrees()).abs() < 1e-10,
                "ω = {wk}: {ph}"
            );
        }
    }

    #[test]
    fn tiltrotor_bode_peak_near_the_dominant_pair() {
        // The report's Figure 6 channel (C = [1 0 −R3/R2]) and the twist channel both peak
        // near ωn ≈ 28.8 rad/s; the report channel starts at +90° (zero at the origin).
        let p = TiltParams::default();
        let eq = equilibrium(&Rigid, &p, &[1.0], &EquilibriumOptions::default()).unwrap();
        let grid = log_grid(0.1, 1000.0, 400).unwrap();
        for out in ["twist_rate", "twist"] {
            let ss = linearize(&Rigid, &p, &eq.x, &[1.0], out).unwrap();
            let tf = TransferFunction::from_state_space(&ss).unwrap();
            let b = bode(&tf, &grid).unwrap();
            assert_eq!(b.peaks.len(), 1, "{out}");
            assert!((b.peaks[0].w - 28.8).abs() < 0.5, "{out}: {}", b.peaks[0].w);
            // The refined peak is a maximum of |G| nearby.
            let pk = b.peaks[0];
            for dw in [-1e-4, 1e-4] {
                assert!(tf.freq_response(pk.w + dw).norm() < pk.mag);
            }
            if out == "twist_rate" {
                assert!((b.phase_deg[0] - 90.0).abs() < 5.0, "{}", b.phase_deg[0]);
            }
        }
    }

    #[test]
    fn grid_errors() {
        let tf = second_order(0.1, 1.0);
        assert!(matches!(
            bode(&tf, &[]),
            Err(AnalysisError::InvalidGrid { .. })
        ));
        let e = bode(&tf, &[1.0, 0.0]).unwrap_err();
        assert!(e.to_string().contains("w[1] = 0"), "{e}");
        assert!(bode(&tf, &[f64::NAN]).is_err());
        assert!(log_grid(0.0, 1.0, 10).is_err());
        assert!(log_grid(1.0, 10.0, 1).is_err());
        let g = log_grid(0.1, 1000.0, 5).unwrap();
        assert_eq!((g[0], g[4]), (0.1, 1000.0)); // the ends exactly
        for (a, b) in g.iter().zip([0.1, 1.0, 10.0, 100.0, 1000.0]) {
            assert!((a - b).abs() <= 1e-13 * b);
        }
        let a = auto_grid(&second_order(0.1, 28.8), 50).unwrap();
        assert_eq!((a[0], *a.last().unwrap()), (1.0, 1000.0));
    }
}
