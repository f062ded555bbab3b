//! The input checks every solver runs before its first step: the span, the initial state,
//! the tolerances, the step-size options and requested output times.

use nalgebra::SVector;

use super::dense_output::ordered;
use super::error::SolveError;

fn invalid(what: String) -> SolveError {
    SolveError::InvalidInput { what }
}

/// Checks shared by every solver: a finite, non-empty span, a finite initial state and
/// positive finite tolerances.
pub(crate) fn check_common<const N: usize>(
    t0: f64,
    tf: f64,
    x0: &SVector<f64, N>,
    rtol: f64,
    atol: f64,
    max_steps: usize,
) -> Result<(), SolveError> {
    if !t0.is_finite() || !tf.is_finite() {
        return Err(invalid(format!("time span [{t0}, {tf}] is not finite")));
    }
    if t0 == tf {
        return Err(invalid(format!("time span is empty: t0 = tf = {t0}")));
    }
    if let Some(i) = x0.iter().position(|v| !v.is_finite()) {
        return Err(invalid(format!(
            "initial state x0[{i}] = {} is not finite",
            x0[i]
        )));
    }
    if !(rtol > 0.0 && rtol.is_finite()) {
        return Err(invalid(format!(
            "rtol = {rtol} must be positive and finite"
        )));
    }
    if !(atol > 0.0 && atol.is_finite()) {
        return Err(invalid(format!(
            "atol = {atol} must be positive and finite"
        )));
    }
    if max_steps == 0 {
        return Err(invalid("max_steps must be at least 1".into()));
    }
    Ok(())
}

/// Check an optional positive step-size option.
pub(crate) fn check_step_option(name: &str, v: Option<f64>) -> Result<(), SolveError> {
    match v {
        Some(h) if !(h > 0.0 && h.is_finite()) => {
            Err(invalid(format!("{name} = {h} must be positive and finite")))
        }
        _ => Ok(()),
    }
}

/// Check requested output times: finite, inside `[t0, tf]`, monotone in the direction of
/// integration (repeats allowed).
pub(crate) fn check_times(t0: f64, tf: f64, times: &[f64]) -> Result<(), SolveError> {
    let dir = (tf - t0).signum();
    let (lo, hi) = ordered(t0, tf);
    let mut prev = t0;
    for (i, &t) in times.iter().enumerate() {
        if !t.is_finite() || t < lo || t > hi {
            return Err(invalid(format!(
                "output time times[{i}] = {t} is outside [{t0}, {tf}]"
            )));
        }
        if (t - prev) * dir < 0.0 {
            return Err(invalid(format!(
                "output times must be monotone from t0 to tf: times[{i}] = {t} comes after {prev}"
            )));
        }
        prev = t;
    }
    Ok(())
}

/// The step-size controller's options shared by [`crate::dopri5`] and [`crate::rodas`]:
/// `safety ∈ (0, 1)`, `fac_min ∈ (0, 1]`, finite `fac_max ≥ 1`.
pub(crate) fn check_controller(safety: f64, fac_min: f64, fac_max: f64) -> Result<(), SolveError> {
    let bad = |what: String| Err(SolveError::InvalidInput { what });
    if !(safety > 0.0 && safety < 1.0) {
        return bad(format!("safety = {safety} must be in (0, 1)"));
    }
    if !(fac_min > 0.0 && fac_min <= 1.0) {
        return bad(format!("fac_min = {fac_min} must be in (0, 1]"));
    }
    if !(fac_max >= 1.0 && fac_max.is_finite()) {
        return bad(format!("fac_max = {fac_max} must be finite and ≥ 1"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    #[test]
    fn input_checks_reject_bad_values() {
        let x0 = Vector1::new(1.0);
        assert!(check_common(0.0, 1.0, &x0, 1e-3, 1e-6, 10).is_ok());
        for (t0, tf, rtol, atol) in [
            (0.0, 0.0, 1e-3, 1e-6),
            (0.0, f64::NAN, 1e-3, 1e-6),
            (f64::INFINITY, 1.0, 1e-3, 1e-6),
            (0.0, 1.0, 0.0, 1e-6),
            (0.0, 1.0, 1e-3, -1.0),
            (0.0, 1.0, f64::NAN, 1e-6),
        ] {
            assert!(matches!(
                check_common(t0, tf, &x0, rtol, atol, 10),
                Err(SolveError::InvalidInput { .. })
            ));
        }
        assert!(check_common(0.0, 1.0, &Vector1::new(f64::NAN), 1e-3, 1e-6, 10).is_err());
        assert!(check_times(0.0, 1.0, &[0.0, 0.5, 0.5, 1.0]).is_ok());
        assert!(check_times(1.0, 0.0, &[0.9, 0.1]).is_ok());
        assert!(check_times(0.0, 1.0, &[0.5, 0.4]).is_err());
        assert!(check_times(0.0, 1.0, &[1.5]).is_err());
    }
}
