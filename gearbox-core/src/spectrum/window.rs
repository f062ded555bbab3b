//! Cosine-sum windows: rectangular, Hann and flat-top, with their coherent gain, equivalent
//! noise bandwidth and exact kernel.
//!
//! Each is `w_n = Σ_m (−1)^m a_m cos(2π·m·n/N)`, `n = 0 … N − 1`, in the *periodic*
//! (DFT-even) form: `N`, not `N − 1`, in the denominator, so that the window is one period
//! of a cosine sum, its DFT is nonzero on `2M + 1` bins only and its kernel has the closed
//! form of [`Window::kernel`]. For a window of `N` points:
//!
//! | window | `a_m` | coherent gain `CG = a_0` | ENBW (bins) | scalloping loss | first sidelobe, decay |
//! |---|---|---|---|---|---|
//! | rectangular | 1 | 1 | 1 | 36.3 % (−3.92 dB) | −13 dB, `1/δ` |
//! | Hann | ½, ½ | ½ | 1.5 | 15.1 % (−1.42 dB) | −31 dB, `1/δ³` |
//! | flat-top (MATLAB's `flattopwin`) | 0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368 | 0.2156 | 3.77 | 0.11 % (0.01 dB) | −93 dB |
//!
//! `CG = (1/N)·Σ w_n` is the factor by which the window scales a sine on a bin (divided out
//! by [`super::amplitude_spectrum`]); `ENBW = N·Σ w_n² / (Σ w_n)² = (a_0² + ½Σ_{m≥1} a_m²)/a_0²`
//! is the width of the rectangular filter that passes the same white-noise power;
//! scalloping is the loss of a sine halfway between bins, `1 − K(½)`, before
//! [`super::Spectrum::peaks`] interpolates it away.

use std::f64::consts::PI;

use nalgebra::Complex;

/// A spectral window. See the [module](self) for the table of their properties.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Window {
    /// No window (all ones): the sharpest main lobe, the worst leakage. For signals periodic
    /// in the record, or transients that start and end at zero.
    Rectangular,
    /// Hann (raised cosine): the general-purpose default.
    #[default]
    Hann,
    /// MATLAB's `flattopwin`: amplitudes read to 0.01 dB at any frequency, five bins wide.
    FlatTop,
}

impl Window {
    /// Every window, in the order of the table.
    pub const ALL: [Window; 3] = [Window::Rectangular, Window::Hann, Window::FlatTop];

    /// The name used on the command line and in JSON: `rect`, `hann`, `flattop`.
    pub fn name(self) -> &'static str {
        match self {
            Window::Rectangular => "rect",
            Window::Hann => "hann",
            Window::FlatTop => "flattop",
        }
    }

    /// The cosine-sum coefficients `a_m` (all positive; the signs alternate in the sum).
    pub fn coefficients(self) -> &'static [f64] {
        match self {
            Window::Rectangular => &[1.0],
            Window::Hann => &[0.5, 0.5],
            Window::FlatTop => &[
                0.215_578_95,
                0.416_631_58,
                0.277_263_158,
                0.083_578_947,
                0.006_947_368,
            ],
        }
    }

    /// The window's `N` values.
    pub fn values(self, n: usize) -> Vec<f64> {
        let a = self.coefficients();
        (0..n)
            .map(|j| {
                a.iter()
                    .enumerate()
                    .map(|(m, am)| {
                        let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
                        sign * am * (std::f64::consts::TAU * (m * j) as f64 / n as f64).cos()
                    })
                    .sum()
            })
            .collect()
    }

    /// Coherent gain `(1/N)·Σ w_n = a_0` (exactly, for the periodic form).
    pub fn coherent_gain(self) -> f64 {
        self.coefficients()[0]
    }

    /// Equivalent noise bandwidth in bins, `N·Σw²/(Σw)² = (a_0² + ½Σ_{m≥1} a_m²)/a_0²`.
    pub fn enbw_bins(self) -> f64 {
        let a = self.coefficients();
        let rest: f64 = a[1..].iter().map(|v| v * v).sum();
        (a[0] * a[0] + 0.5 * rest) / (a[0] * a[0])
    }

    /// The loss of a sine halfway between two bins before interpolation, `1 − K(½)` for a
    /// long record (`N = 2^16`; it changes by less than 1e-6 for `N ≥ 64`).
    pub fn scalloping_loss(self) -> f64 {
        1.0 - self.kernel(0.5, 1 << 16)
    }

    /// The normalised magnitude `K(δ) = |W(δ)|/W(0)` of the window's transform `δ` bins from
    /// a tone, for `N` points: the response of bin `k` to `e^{2πi(k+δ)n/N}`.
    ///
    /// With `S(ν) = Σ_n e^{2πiνn/N} = e^{iπν(N−1)/N}·sin(πν)/sin(πν/N)` (the Dirichlet
    /// kernel), `W(δ) = a_0 S(δ) + Σ_{m≥1} (−1)^m (a_m/2)·(S(δ+m) + S(δ−m))`: exact, not the
    /// large-`N` sinc approximation, so that [`super::Spectrum::peaks`] is exact for one tone
    /// at any `N`. `K(0) = 1`; `K` vanishes at whole `|δ| > M` (M + 1 coefficients).
    pub fn kernel(self, delta: f64, n: usize) -> f64 {
        let nf = n as f64;
        let s = |nu: f64| -> Complex<f64> {
            let den = (PI * nu / nf).sin();
            let mag = if den.abs() < 1e-300 || nu.abs() < 1e-12 {
                nf
            } else {
                (PI * nu).sin() / den
            };
            Complex::from_polar(1.0, PI * nu * (nf - 1.0) / nf) * mag
        };
        let a = self.coefficients();
        let mut w = s(delta) * a[0];
        for (m, am) in a.iter().enumerate().skip(1) {
            let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
            w += (s(delta + m as f64) + s(delta - m as f64)) * (sign * am / 2.0);
        }
        w.norm() / (nf * a[0])
    }
}

impl std::fmt::Display for Window {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn coherent_gain_and_enbw_from_the_values() {
        let n = 256;
        for w in Window::ALL {
            let v = w.values(n);
            let sum: f64 = v.iter().sum();
            let sq: f64 = v.iter().map(|x| x * x).sum();
            assert!((sum / n as f64 - w.coherent_gain()).abs() < 1e-12, "{w}");
            assert!(
                (n as f64 * sq / (sum * sum) - w.enbw_bins()).abs() < 1e-12,
                "{w}"
            );
        }
        // The table's values (Harris 1978; MATLAB's flattopwin 3.77 bins).
        assert!((Window::Hann.enbw_bins() - 1.5).abs() < 1e-15);
        assert!((Window::FlatTop.enbw_bins() - 3.77).abs() < 5e-3);
    }

    #[test]
    fn the_kernel_is_the_dft_of_the_window() {
        // K(δ) against Σ w_n e^{2πiδn/N} summed directly.
        let n = 64;
        for w in Window::ALL {
            let v = w.values(n);
            for delta in [0.0, 0.13, 0.5, 0.77, 1.0, 2.4, 7.5] {
                let direct: Complex<f64> = v
                    .iter()
                    .enumerate()
                    .map(|(j, x)| {
                        Complex::from_polar(*x, std::f64::consts::TAU * delta * j as f64 / n as f64)
                    })
                    .sum();
                let want = direct.norm() / v.iter().sum::<f64>();
                let got = w.kernel(delta, n);
                assert!(
                    (got - want).abs() < 1e-12,
                    "{w} δ = {delta}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn scalloping_losses_of_the_table() {
        let db = |w: Window| -20.0 * (1.0 - w.scalloping_loss()).log10();
        assert!((db(Window::Rectangular) - 3.92).abs() < 0.01);
        assert!((db(Window::Hann) - 1.42).abs() < 0.01);
        assert!(db(Window::FlatTop) < 0.01);
    }
}
