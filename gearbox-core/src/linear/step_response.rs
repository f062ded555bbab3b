//! Step responses of a linear state-space model, exact at the sample times.
//!
//! **Zero-order-hold discretisation.** For a constant input `u` on `[t, t + Δt]`,
//! `x(t + Δt) = Φ x(t) + Γ u` with
//!
//! ```text
//! exp( [A  B] Δt ) = [Φ  Γ],   Φ = e^{AΔt},  Γ = ∫₀^Δt e^{Aτ} dτ B
//!      [0  0]        [0  I]
//! ```
//!
//! (Van Loan, "Computing integrals involving the matrix exponential", IEEE TAC 23, 1978), so
//! a step response sampled this way has no discretisation error at the samples (only the
//! rounding of the matrix exponential, nalgebra's scaling-and-squaring Padé `exp`).
//!
//! **The report's `step(T*sys, tf)`** ([`report_step`]): MATLAB's `step` with a final time
//! simulates on the uniform grid `t = k·dt`, `k = 0..N`, `dt = tf/N`, with
//! `N = fix(tf / (0.1π / max|λ|)) + 1` (`λ` the poles; at least 100), by the ZOH recurrence
//! from `x(0) = 0`, and returns `y = C x + D u`. `T*sys` scales the output by `T`, which for
//! a linear model is the same as a step of amplitude `T`. For the tiltrotor
//! (`max|λ| = 28.837`) this gives `N = 459`, `dt = 5/459 ≈ 0.010893` s.

use core::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use crate::error::{AnalysisError, check_finite};
use crate::linear::linearize::StateSpace;

/// A sampled step response.
#[derive(Clone, Debug, PartialEq)]
pub struct StepResponse {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Output `y = C x + D u` at each sample.
    pub y: Vec<f64>,
    /// State at each sample (deviations from the operating point for a linearised model).
    pub x: Vec<DVector<f64>>,
}

/// The zero-order-hold discretisation `(Φ, Γ)` of `(A, B)` for the step `dt` (see the module
/// documentation).
pub fn zoh(a: &DMatrix<f64>, b: &DMatrix<f64>, dt: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let m = b.ncols();
    let mut aug = DMatrix::<f64>::zeros(n + m, n + m);
    aug.view_mut((0, 0), (n, n)).copy_from(&(a * dt));
    aug.view_mut((0, n), (n, m)).copy_from(&(b * dt));
    let e = aug.exp();
    (
        e.view((0, 0), (n, n)).into_owned(),
        e.view((0, n), (n, m)).into_owned(),
    )
}

/// MATLAB's sample count and step for `step(sys, tf)`: `N = fix(tf / (0.1π / max|λ|)) + 1`,
/// raised to 100 if smaller (and 100 when every pole is at the origin), `dt = tf/N`.
///
/// Errors: [`AnalysisError::InvalidArgument`] unless `tf` is finite and positive.
pub fn matlab_step_grid(ss: &StateSpace, tf: f64) -> Result<(usize, f64), AnalysisError> {
    if !(tf.is_finite() && tf > 0.0) {
        return Err(AnalysisError::InvalidArgument {
            name: "tf",
            context: "step grid",
            reason: format!("the final time must be finite and positive, got {tf}"),
        });
    }
    let lmax = ss.poles()?.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let n = if lmax > 0.0 {
        (tf / (0.1 * PI / lmax)).trunc() as usize + 1
    } else {
        0
    };
    let n = n.max(100);
    Ok((n, tf / n as f64))
}

/// The report's `step(T*sys, tf)`: the step response of amplitude `amplitude` from `x = 0` on
/// MATLAB's grid ([`matlab_step_grid`]), by the ZOH recurrence `x_{k+1} = Φ x_k + Γ T`,
/// `y_k = C x_k + D T`; `N + 1` samples from `0` to `tf`.
///
/// Errors: [`AnalysisError::NotSiso`], [`AnalysisError::InvalidArgument`] for a bad `tf` or a
/// non-finite amplitude, and the shape errors of [`StateSpace::check`].
pub fn report_step(
    ss: &StateSpace,
    amplitude: f64,
    tf: f64,
) -> Result<StepResponse, AnalysisError> {
    const CTX: &str = "step(T*sys, tf)";
    ss.check(CTX)?;
    ss.require_siso(CTX)?;
    check_finite(&[amplitude], "amplitude", CTX)?;
    let (n, dt) = matlab_step_grid(ss, tf)?;
    let (phi, gamma) = zoh(&ss.a, &ss.b, dt);
    let g = gamma.column(0) * amplitude;
    let c = ss.c.row(0);
    let du = ss.d[(0, 0)] * amplitude;
    let mut x = DVector::<f64>::zeros(ss.n_states());
    let mut out = StepResponse {
        t: Vec::with_capacity(n + 1),
        y: Vec::with_capacity(n + 1),
        x: Vec::with_capacity(n + 1),
    };
    for k in 0..=n {
        out.t.push(k as f64 * dt);
        out.y.push((c * &x)[(0, 0)] + du);
        out.x.push(x.clone());
        x = &phi * &x + &g;
    }
    Ok(out)
}

/// The step response of amplitude `amplitude` from `x = 0` at arbitrary times `t ≥ 0` (any
/// order), each sample computed independently as `x(t) = Γ(t)·amplitude` from one
/// augmented exponential (exact to rounding, no accumulation).
///
/// Errors: [`AnalysisError::NotSiso`], [`AnalysisError::InvalidArgument`] for a negative
/// time, [`AnalysisError::NonFinite`].
pub fn step_response(
    ss: &StateSpace,
    amplitude: f64,
    times: &[f64],
) -> Result<StepResponse, AnalysisError> {
    const CTX: &str = "step_response";
    ss.check(CTX)?;
    ss.require_siso(CTX)?;
    check_finite(&[amplitude], "amplitude", CTX)?;
    check_finite(times, "times", CTX)?;
    if let Some(i) = times.iter().position(|&t| t < 0.0) {
        return Err(AnalysisError::InvalidArgument {
            name: "times",
            context: CTX,
            reason: format!("times[{i}] = {} is before the step at t = 0", times[i]),
        });
    }
    let c = ss.c.row(0);
    let du = ss.d[(0, 0)] * amplitude;
    let mut out = StepResponse {
        t: times.to_vec(),
        y: Vec::with_capacity(times.len()),
        x: Vec::with_capacity(times.len()),
    };
    for &t in times {
        let (_, gamma) = zoh(&ss.a, &ss.b, t);
        let x: DVector<f64> = gamma.column(0) * amplitude;
        out.y.push((c * &x)[(0, 0)] + du);
        out.x.push(x);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::equilibrium::{EquilibriumOptions, equilibrium};
    use crate::linear::linearize::linearize;
    use crate::linear::test_models::{Rigid, TiltParams};
    use crate::step_metrics::{AccurateOptions, accurate, report};

    /// The linearised rigid tiltrotor at Tm_eq = 1 with the report's C = [1 0 −R3/R2].
    fn report_ss() -> StateSpace {
        let p = TiltParams::default();
        let eq = equilibrium(&Rigid, &p, &[1.0], &EquilibriumOptions::default()).unwrap();
        linearize(&Rigid, &p, &eq.x, &[1.0], "twist_rate").unwrap()
    }

    fn twist_ss() -> StateSpace {
        let p = TiltParams::default();
        let eq = equilibrium(&Rigid, &p, &[1.0], &EquilibriumOptions::default()).unwrap();
        linearize(&Rigid, &p, &eq.x, &[1.0], "twist").unwrap()
    }

    fn printed(x: f64) -> String {
        format!("{x:.5}")
    }

    #[test]
    fn matlab_grid_for_the_tiltrotor() {
        // max|λ| = |−1.9567 ± 28.7707i| = 28.837: tf/(0.1π/28.837) = 458.96 → N = 459.
        let (n, dt) = matlab_step_grid(&report_ss(), 5.0).unwrap();
        assert_eq!(n, 459);
        assert_eq!(dt, 5.0 / 459.0);
        // A slow system is raised to 100 samples; a pure integrator too.
        let slow = StateSpace::siso(&[-0.1], &[0.1], &[1.0], 0.0).unwrap();
        assert_eq!(matlab_step_grid(&slow, 5.0).unwrap().0, 100);
        let int = StateSpace::siso(&[0.0], &[1.0], &[1.0], 0.0).unwrap();
        assert_eq!(matlab_step_grid(&int, 5.0).unwrap().0, 100);
        assert!(matlab_step_grid(&slow, 0.0).is_err());
    }

    /// Table 3, linear columns: the report's `step(T*sys, 5)` with its C, T applied as-is.
    /// Printed with %.5f: steady −0.00000 / −0.00001, overshoot 0.03010 / 0.45152,
    /// period 0.21836 / 0.21836.
    #[test]
    fn report_table3_linear_columns() {
        let ss = report_ss();
        for (tm, steady, overshoot, period) in [
            (2.0, "-0.00000", "0.03010", "0.21836"),
            (30.0, "-0.00001", "0.45152", "0.21836"),
        ] {
            let r = report_step(&ss, tm, 5.0).unwrap();
            assert_eq!(r.t.len(), 460);
            let m = report(&r.t, &r.y).unwrap();
            assert_eq!(
                printed(m.steady_state),
                steady,
                "Tm = {tm}: {}",
                m.steady_state
            );
            assert_eq!(
                printed(m.overshoot),
                overshoot,
                "Tm = {tm}: {}",
                m.overshoot
            );
            assert_eq!(printed(m.period), period, "Tm = {tm}: {}", m.period);
        }
    }

    /// The samples are exact: against the closed-form step response of a second-order
    /// system, y = 1 − e^{−σt}(cos ωd t + σ/ωd sin ωd t), on MATLAB's grid and at arbitrary
    /// times.
    #[test]
    fn zoh_samples_are_exact_for_a_second_order_system() {
        let (zeta, wn) = (0.2_f64, 5.0_f64);
        let (s, wd) = (zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
        // ẍ + 2ζωn ẋ + ωn² x = ωn² u, y = x.
        let ss = StateSpace::siso(
            &[0.0, 1.0, -wn * wn, -2.0 * zeta * wn],
            &[0.0, wn * wn],
            &[1.0, 0.0],
            0.0,
        )
        .unwrap();
        let exact = |t: f64| 1.0 - (-s * t).exp() * ((wd * t).cos() + s / wd * (wd * t).sin());
        let r = report_step(&ss, 3.0, 4.0).unwrap();
        for (t, y) in r.t.iter().zip(&r.y) {
            assert!((y - 3.0 * exact(*t)).abs() < 1e-13, "t = {t}");
        }
        let times = [2.5, 0.0, 0.123, 10.0];
        let r = step_response(&ss, -1.0, &times).unwrap();
        for (t, y) in times.iter().zip(&r.y) {
            assert!((y + exact(*t)).abs() < 1e-13, "t = {t}");
        }
        assert!(step_response(&ss, 1.0, &[-1.0]).is_err());
    }

    /// The corrected linear analysis: twist output, a deviation step (Tm − 1) from the
    /// Tm_eq = 1 operating point. Its final value is the DC gain times the step; its
    /// oscillation period, from accurate maxima of the exact response, is the damped period
    /// 2π/Im(p) of the dominant pair.
    #[test]
    fn corrected_twist_step_settles_at_the_dc_gain() {
        let ss = twist_ss();
        let g = -(&ss.c * ss.a.clone().lu().solve(&ss.b).unwrap())[(0, 0)];
        let dtm = 2.0 - 1.0;
        let r = step_response(&ss, dtm, &[40.0]).unwrap();
        assert!((r.y[0] - g * dtm).abs() < 1e-12 * g.abs());
        let y = |t: f64| step_response(&ss, dtm, &[t]).unwrap().y[0];
        let grid: Vec<f64> = (0..=500).map(|k| k as f64 * 0.01).collect();
        let m = accurate(y, &grid, g * dtm, &AccurateOptions::default()).unwrap();
        let wd = ss
            .poles()
            .unwrap()
            .iter()
            .map(|p| p.im.abs())
            .fold(0.0, f64::max);
        // Successive maxima of a sum of a damped oscillation and slower exponentials are not
        // exactly 2π/ωd apart; they approach it as the slow terms flatten.
        assert!(
            (m.period - 2.0 * PI / wd).abs() < 2e-4,
            "{} vs {}",
            m.period,
            2.0 * PI / wd
        );
        assert!(m.maxima.len() >= 20);
    }

    #[test]
    fn non_siso_is_rejected() {
        let ss = StateSpace::new(
            DMatrix::from_row_slice(1, 1, &[-1.0]),
            DMatrix::from_row_slice(1, 2, &[1.0, 1.0]),
            DMatrix::from_row_slice(1, 1, &[1.0]),
            DMatrix::zeros(1, 2),
        )
        .unwrap();
        assert!(matches!(
            report_step(&ss, 1.0, 1.0),
            Err(AnalysisError::NotSiso { .. })
        ));
    }
}
