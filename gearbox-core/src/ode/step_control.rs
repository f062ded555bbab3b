//! The pieces of the step loop that dopri5 and rodas share (both after Hairer's codes): the
//! error norm, the finiteness test of a trial step and how many non-finite trials a run
//! retries.

use nalgebra::SVector;

#[cfg(doc)]
use super::error::SolveError;

/// Trial steps with a NaN/inf stage that dopri5 and rodas retry (with `h/10`) in one run
/// before giving up with [`SolveError::NonFinite`].
pub(crate) const MAX_NONFINITE_TRIALS: usize = 10;

/// Whether every component is finite.
pub(crate) fn all_finite<const N: usize>(v: &SVector<f64, N>) -> bool {
    v.iter().all(|a| a.is_finite())
}

/// Hairer's RMS error norm `sqrt(Σ (eᵢ / skᵢ)² / N)` with
/// `skᵢ = atol + rtol · max(|y0ᵢ|, |y1ᵢ|)` (Hairer, Nørsett & Wanner I, eq. II.4.11).
pub(crate) fn rms_error_norm<const N: usize>(
    e: &SVector<f64, N>,
    y0: &SVector<f64, N>,
    y1: &SVector<f64, N>,
    rtol: f64,
    atol: f64,
) -> f64 {
    if N == 0 {
        return 0.0;
    }
    let mut sum = 0.0;
    for i in 0..N {
        let sk = atol + rtol * y0[i].abs().max(y1[i].abs());
        let r = e[i] / sk;
        sum += r * r;
    }
    (sum / N as f64).sqrt()
}
