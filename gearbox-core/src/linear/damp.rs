//! Natural frequency and damping ratio of poles (MATLAB's `damp`), and the dominant pole.
//!
//! For a continuous-time pole `p = σ + jω`:
//!
//! ```text
//! ωn = |p|,   ζ = −cos(arg p) = −σ/|p|   (p ≠ 0)
//! ```
//!
//! as MATLAB's `damp` defines them (`Wn = abs(r)`, `Z = −cos(angle(r))`; a pole at the origin
//! therefore has `ωn = 0`, `ζ = −1`, since `angle(0) = 0`). A stable real pole has `ζ = 1`,
//! a pole on the imaginary axis `ζ = 0`, an unstable one `ζ < 0`. MATLAB's `damp` also sorts
//! its table by increasing `ωn`; [`damp`] keeps the order it is given, so the rows line up
//! with the pole list.
//!
//! **Dominant pole.** The pole that dominates the response is the slowest-decaying one, the
//! pole closest to the imaginary axis: smallest `|Re p|` ([`dominant`]). The report instead
//! sorted the poles by real part, ascending, and took the first
//! ([`dominant_by_report_method`]): that is the *fastest*-decaying pole. For the tiltrotor it
//! picks the real pole −3.3878 (ωn = 3.3878, ζ = 1), where the dominant pair is
//! −1.9567 ± 28.7707i (ωn ≈ 28.837 rad/s, ζ ≈ 0.0679), the oscillation of every response.

use core::f64::consts::PI;

use nalgebra::Complex;

/// One pole with its natural frequency and damping ratio.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoleDamping {
    /// The pole `p` (rad/s).
    pub pole: Complex<f64>,
    /// Natural frequency `ωn = |p|` (rad/s).
    pub wn: f64,
    /// Damping ratio `ζ = −cos(arg p)` (−1 for a pole at the origin, as in MATLAB).
    pub zeta: f64,
}

impl PoleDamping {
    /// `ωn` and `ζ` of one pole.
    pub fn of(pole: Complex<f64>) -> Self {
        let wn = pole.norm();
        // MATLAB's −cos(angle(p)) equals −Re p/|p| for p ≠ 0 (computed that way, which is
        // exact for e.g. −3 ± 4i) and −1 at p = 0 (angle(0) = 0). `+ 0.0` turns −0 into 0.
        let zeta = if wn == 0.0 { -1.0 } else { -pole.re / wn + 0.0 };
        Self { pole, wn, zeta }
    }

    /// Damped natural frequency `ωd = |Im p|` (rad/s).
    pub fn wd(&self) -> f64 {
        self.pole.im.abs()
    }

    /// Damped period `2π/ωd` (s); `+∞` for a real pole.
    pub fn damped_period(&self) -> f64 {
        if self.wd() == 0.0 {
            f64::INFINITY
        } else {
            2.0 * PI / self.wd()
        }
    }

    /// Time constant `1/|Re p|` (s); `+∞` for a pole on the imaginary axis.
    pub fn time_constant(&self) -> f64 {
        1.0 / self.pole.re.abs()
    }
}

/// `ωn`, `ζ` for every pole, in the order given (MATLAB's `damp` without its sort).
pub fn damp(poles: &[Complex<f64>]) -> Vec<PoleDamping> {
    poles.iter().map(|&p| PoleDamping::of(p)).collect()
}

/// The dominant pole: the one closest to the imaginary axis (smallest `|Re p|`).
///
/// Of a conjugate pair the member with `Im ≥ 0` is returned. Ties in `|Re p|` (within
/// `8·eps` of the largest pole magnitude, which covers a conjugate pair whatever route
/// computed it) go to the pole with `Im ≥ 0`, then to the smaller `|p|`. `None` for no poles.
pub fn dominant(poles: &[Complex<f64>]) -> Option<PoleDamping> {
    let min_re = poles
        .iter()
        .map(|p| p.re.abs())
        .fold(f64::INFINITY, f64::min);
    let scale = poles.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let tol = 8.0 * f64::EPSILON * scale;
    poles
        .iter()
        .filter(|p| p.re.abs() - min_re <= tol)
        .min_by(|a, b| {
            // Im ≥ 0 first, then smaller |p|.
            (a.im < 0.0)
                .cmp(&(b.im < 0.0))
                .then(a.norm().total_cmp(&b.norm()))
        })
        .map(|&p| PoleDamping::of(p))
}

/// The dominant oscillatory pair: of the poles with `Im > 0`, the one closest to the
/// imaginary axis; its damped period is `2π/Im p`. `None` when no pole oscillates.
pub fn dominant_pair(poles: &[Complex<f64>]) -> Option<PoleDamping> {
    let pairs: Vec<Complex<f64>> = poles.iter().copied().filter(|p| p.im > 0.0).collect();
    dominant(&pairs)
}

/// The report's (mistaken) pick, kept to reproduce its Table 4: MATLAB's
/// `sort(poles, 'ComparisonMethod', 'real')` (ascending real part, ties broken by ascending
/// imaginary part), then the first element, i.e. the pole with the most negative real part:
/// the *fastest*-decaying pole, not the dominant one. See [`dominant`] for the correct choice.
pub fn dominant_by_report_method(poles: &[Complex<f64>]) -> Option<PoleDamping> {
    let mut sorted = poles.to_vec();
    sorted.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    sorted.first().map(|&p| PoleDamping::of(p))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equilibrium::{EquilibriumOptions, equilibrium};
    use crate::linear::linearize::linearize;
    use crate::linear::test_models::{Rigid, TiltParams};
    use crate::linear::transfer_function::sig;

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    fn tiltrotor_poles() -> Vec<Complex<f64>> {
        let p = TiltParams::default();
        let eq = equilibrium(&Rigid, &p, &[1.0], &EquilibriumOptions::default()).unwrap();
        linearize(&Rigid, &p, &eq.x, &[1.0], "twist")
            .unwrap()
            .poles()
            .unwrap()
    }

    #[test]
    fn damp_definitions() {
        // p = −3 ± 4i: ωn = 5, ζ = 0.6.
        let d = PoleDamping::of(c(-3.0, 4.0));
        assert_eq!((d.wn, d.zeta), (5.0, 0.6));
        assert_eq!(d.wd(), 4.0);
        assert!((d.damped_period() - PI / 2.0).abs() < 1e-15);
        // Real stable pole ζ = 1, imaginary-axis pole ζ = 0, unstable ζ < 0, origin ζ = −1.
        assert_eq!(PoleDamping::of(c(-2.0, 0.0)).zeta, 1.0);
        assert_eq!(
            PoleDamping::of(c(0.0, 3.0)).zeta.to_bits(),
            0.0_f64.to_bits()
        );
        assert_eq!(PoleDamping::of(c(2.0, 0.0)).zeta, -1.0);
        assert_eq!(
            PoleDamping::of(c(0.0, 0.0)),
            PoleDamping {
                pole: c(0.0, 0.0),
                wn: 0.0,
                zeta: -1.0
            }
        );
        assert_eq!(damp(&[c(-1.0, 0.0), c(-3.0, 4.0)])[1].wn, 5.0);
    }

    #[test]
    fn report_pick_reproduces_table4_and_the_dominant_pair_corrects_it() {
        let poles = tiltrotor_poles();
        // The report's method: ωn = 3.3878 rad/s, ζ = 1 (Table 4).
        let r = dominant_by_report_method(&poles).unwrap();
        assert_eq!(sig(r.wn, 5), "3.3878");
        assert_eq!(r.zeta, 1.0);
        assert_eq!(r.pole.im, 0.0);
        // The dominant pair −1.9567 ± 28.7707i: ωn ≈ 28.837, ζ ≈ 0.0679, period ≈ 0.2184 s.
        let d = dominant(&poles).unwrap();
        assert!(d.pole.im > 0.0);
        assert_eq!(sig(d.pole.re, 5), "-1.9567");
        assert_eq!(sig(d.pole.im, 6), "28.7707");
        assert_eq!(sig(d.wn, 5), "28.837");
        assert_eq!(sig(d.zeta, 3), "0.0679");
        assert_eq!(sig(d.damped_period(), 4), "0.2184");
        // Independent: ωn² and 2ζωn are the coefficients of the pair's quadratic factor,
        // den / (s + 3.3878…): with den = s³ + a2 s² + a1 s + a0 and the real pole −σ,
        // 2ζωn = a2 − σ and ωn² = a0/σ.
        let tf = crate::linear::transfer_function::TransferFunction::new(
            crate::linear::polynomial::Polynomial::new(&[0.0]),
            crate::linear::polynomial::Polynomial::from_roots(&poles).unwrap(),
        )
        .unwrap();
        let a = tf.den().coeffs();
        let sigma = -r.pole.re;
        assert!((2.0 * d.zeta * d.wn - (a[1] - sigma)).abs() < 1e-10);
        assert!((d.wn * d.wn - a[3] / sigma).abs() < 1e-9);
    }

    #[test]
    fn matlab_sort_real_semantics_and_ties() {
        // Equal real parts: ascending imaginary part first (MATLAB 'ComparisonMethod','real').
        let poles = [c(-1.0, 2.0), c(-5.0, 1.0), c(-5.0, -1.0)];
        assert_eq!(
            dominant_by_report_method(&poles).unwrap().pole,
            c(-5.0, -1.0)
        );
        // Dominant: conjugate pair member with Im ≥ 0, and the origin beats everything.
        assert_eq!(dominant(&poles).unwrap().pole, c(-1.0, 2.0));
        assert_eq!(
            dominant(&[c(-1.0, -2.0), c(-1.0, 2.0)]).unwrap().pole,
            c(-1.0, 2.0)
        );
        assert_eq!(
            dominant(&[c(-1.0, 0.0), c(0.0, 0.0)]).unwrap().pole,
            c(0.0, 0.0)
        );
        // |Re| tie between a real pole and a pair: the pair member with Im ≥ 0... and smaller
        // |p| among those with Im ≥ 0.
        assert_eq!(
            dominant(&[c(-1.0, 5.0), c(-1.0, -5.0), c(-1.0, 0.0)])
                .unwrap()
                .pole,
            c(-1.0, 0.0)
        );
        assert!(dominant(&[]).is_none() && dominant_by_report_method(&[]).is_none());
    }
}
