//! The iterative radix-2 FFT (Cooley–Tukey, decimation in time), in place.
//!
//! `X_k = Σ_n x_n e^{−2πi·kn/N}` for `N = 2^m`: the input is put in bit-reversed order, then
//! `m` passes of butterflies combine transforms of length `2, 4, …, N`; `O(N log N)`
//! operations against the direct sum's `O(N²)`. Only powers of two are taken: the callers
//! resample their signals to `2^k` points ([`super::resample`]), which a solver's dense
//! output allows at no loss, so no mixed-radix or Bluestein code is needed.
//!
//! The twiddle factors `e^{−2πi·j/N}` are computed once per transform from `cos`/`sin` of
//! each angle (not by repeated multiplication, whose rounding error grows with `N`), so the
//! error is that of the butterflies: `O(ε log N)` relative to `‖x‖` (see the test against
//! the direct DFT).

use nalgebra::Complex;

use super::SpectrumError;

/// The DFT of `data`, in place: `X_k = Σ_n x_n e^{−2πi·kn/N}` (no normalisation).
///
/// # Errors
/// [`SpectrumError::NotPowerOfTwo`] unless `data.len()` is a power of two (1 is, and is
/// its own transform; 0 is not).
pub fn fft(data: &mut [Complex<f64>]) -> Result<(), SpectrumError> {
    let n = data.len();
    if !n.is_power_of_two() {
        return Err(SpectrumError::NotPowerOfTwo { n });
    }
    if n == 1 {
        return Ok(());
    }
    bit_reverse(data);
    // Twiddles for the largest stage; stage of length `len` uses every (n/len)-th.
    let twiddles: Vec<Complex<f64>> = (0..n / 2)
        .map(|j| {
            let a = -std::f64::consts::TAU * j as f64 / n as f64;
            Complex::new(a.cos(), a.sin())
        })
        .collect();
    let mut len = 2;
    while len <= n {
        let half = len / 2;
        let stride = n / len;
        for start in (0..n).step_by(len) {
            for j in 0..half {
                let w = twiddles[j * stride];
                let a = data[start + j];
                let b = data[start + j + half] * w;
                data[start + j] = a + b;
                data[start + j + half] = a - b;
            }
        }
        len *= 2;
    }
    Ok(())
}

/// Reorders `data` (power-of-two length) so that index `i` holds what was at the bit
/// reversal of `i`.
fn bit_reverse(data: &mut [Complex<f64>]) {
    let n = data.len();
    let bits = n.trailing_zeros();
    for i in 0..n {
        let j = i.reverse_bits() >> (usize::BITS - bits);
        if j > i {
            data.swap(i, j);
        }
    }
}

/// The DFT of real samples, bins `0 ..= N/2` (the others are their conjugates).
///
/// # Errors
/// As [`fft`].
pub fn real_fft(x: &[f64]) -> Result<Vec<Complex<f64>>, SpectrumError> {
    let mut data: Vec<Complex<f64>> = x.iter().map(|&v| Complex::new(v, 0.0)).collect();
    fft(&mut data)?;
    data.truncate(x.len() / 2 + 1);
    Ok(data)
}

/// The single-sided amplitude of real samples without a window: `2|X_k|/N` for
/// `0 < k < N/2`, `|X_k|/N` at `k = 0` and `N/2`, so that `A·cos(2π·k·n/N)` reads `A` at
/// bin `k`. [`super::amplitude_spectrum`] adds the window, the mean and the frequencies.
///
/// # Errors
/// As [`fft`].
pub fn one_sided_amplitude(x: &[f64]) -> Result<Vec<f64>, SpectrumError> {
    let n = x.len();
    let bins = real_fft(x)?;
    let last = bins.len() - 1;
    Ok(bins
        .iter()
        .enumerate()
        .map(|(k, z)| {
            let edge = k == 0 || (k == last && n > 1);
            z.norm() * if edge { 1.0 } else { 2.0 } / n as f64
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The DFT by its definition, `O(N²)`, with each angle reduced modulo `N` first.
    fn direct_dft(x: &[Complex<f64>]) -> Vec<Complex<f64>> {
        let n = x.len();
        (0..n)
            .map(|k| {
                x.iter()
                    .enumerate()
                    .map(|(j, v)| {
                        let a = -std::f64::consts::TAU * ((k * j) % n) as f64 / n as f64;
                        v * Complex::new(a.cos(), a.sin())
                    })
                    .sum()
            })
            .collect()
    }

    /// Deterministic pseudo-random complex samples in [−1, 1]².
    fn samples(n: usize, seed: u64) -> Vec<Complex<f64>> {
        let mut s = seed;
        let mut next = || {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        (0..n).map(|_| Complex::new(next(), next())).collect()
    }

    #[test]
    fn matches_the_direct_dft() {
        for m in 0..=10 {
            let n = 1usize << m;
            let x = samples(n, m as u64 + 1);
            let want = direct_dft(&x);
            let mut got = x.clone();
            fft(&mut got).unwrap();
            let norm: f64 = x.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
            for (k, (g, w)) in got.iter().zip(&want).enumerate() {
                // Both carry O(ε·log N·‖x‖) (the direct sum O(ε·√N·‖x‖)).
                assert!(
                    (g - w).norm() <= 1e-13 * norm.max(1.0) * (m as f64 + 1.0),
                    "N = {n}, bin {k}: {g} vs {w}"
                );
            }
        }
    }

    #[test]
    fn parseval() {
        // Σ|x|² = (1/N) Σ|X|².
        for m in [4, 9, 12] {
            let n = 1usize << m;
            let x = samples(n, 99 + m as u64);
            let energy: f64 = x.iter().map(|v| v.norm_sqr()).sum();
            let mut big = x.clone();
            fft(&mut big).unwrap();
            let spectral: f64 = big.iter().map(|v| v.norm_sqr()).sum::<f64>() / n as f64;
            assert!(
                (energy - spectral).abs() <= 1e-12 * energy,
                "N = {n}: {energy} vs {spectral}"
            );
        }
    }

    #[test]
    fn a_cosine_on_a_bin_reads_its_amplitude() {
        let n = 64;
        let x: Vec<f64> = (0..n)
            .map(|j| 0.5 + 2.0 * (std::f64::consts::TAU * 5.0 * j as f64 / n as f64).cos())
            .collect();
        let a = one_sided_amplitude(&x).unwrap();
        assert_eq!(a.len(), n / 2 + 1);
        assert!((a[0] - 0.5).abs() < 1e-14 && (a[5] - 2.0).abs() < 1e-14);
        assert!(
            a.iter()
                .enumerate()
                .all(|(k, v)| k == 0 || k == 5 || *v < 1e-13)
        );
    }

    #[test]
    fn lengths_that_are_not_powers_of_two_are_errors() {
        for n in [0, 3, 6, 100] {
            let mut d = vec![Complex::new(0.0, 0.0); n];
            assert_eq!(fft(&mut d), Err(SpectrumError::NotPowerOfTwo { n }));
        }
    }
}
