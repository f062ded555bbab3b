//! Natural-parameter continuation of a periodic orbit over a list of parameter values.
//!
//! At each value `v_i` the caller's closure builds the system and its period condition;
//! [`shoot`] starts from a prediction:
//!
//! * the first value: the caller's guess;
//! * after one good point, or right after a failed one: the last good orbit;
//! * after two consecutive good points `(v_a, z_a)`, `(v_b, z_b)`: the secant
//!   `z_b + (v_i − v_b)/(v_b − v_a) · (z_b − z_a)`,
//!
//! with `z = (x0, T)`; the predicted period replaces the guess of a [`Period::Cyclic`]
//! condition (a [`Period::Fixed`] one keeps the closure's period). A point that fails is
//! recorded with its error and the sweep goes on from the last good orbit: a sweep through
//! a region without a periodic orbit (or where Newton needs a better guess) still returns
//! everything on either side of it.
//!
//! This is continuation in the parameter, not in arclength: it cannot follow a branch
//! around a fold (a turning point of the amplitude curve of a hardening oscillator).

use nalgebra::SVector;

use super::{Period, PeriodicError, PeriodicOrbit, ShootingOptions, shoot};
use crate::ode::system::OdeSystem;

/// One value of a continuation sweep and what shooting gave there.
#[derive(Clone, Debug, PartialEq)]
pub struct ContinuationPoint<const N: usize> {
    /// The parameter value.
    pub value: f64,
    /// The orbit, or why there is none (the error says why; its `Display` is the message).
    pub result: Result<PeriodicOrbit<N>, PeriodicError>,
}

impl<const N: usize> ContinuationPoint<N> {
    /// The orbit if this point converged.
    pub fn orbit(&self) -> Option<&PeriodicOrbit<N>> {
        self.result.as_ref().ok()
    }
}

/// Periodic orbits at each of `values` in order, each started from the prediction of the
/// previous good ones (see the module documentation). `build(v)` returns the system and its
/// period condition at `v`; `x0` is the guess for the first value, at time `t0`.
pub fn continuation<S, F, const N: usize>(
    values: &[f64],
    t0: f64,
    x0: SVector<f64, N>,
    opts: &ShootingOptions,
    mut build: F,
) -> Vec<ContinuationPoint<N>>
where
    S: OdeSystem<N>,
    F: FnMut(f64) -> (S, Period),
{
    // (value, x0, T) of the good points, the last two only.
    let mut good: Vec<(f64, SVector<f64, N>, f64)> = Vec::new();
    let mut after_failure = false;
    let mut points = Vec::with_capacity(values.len());
    for &value in values {
        let (system, mut period) = build(value);
        let (guess, t_pred) = predict(&good, after_failure, value).unwrap_or((x0, None));
        if let (Period::Cyclic { guess, .. }, Some(t)) = (&mut period, t_pred)
            && t.is_finite()
            && t > 0.0
        {
            *guess = t;
        }
        let result = shoot(&system, period, t0, guess, opts);
        match &result {
            Ok(orbit) => {
                good.push((value, orbit.x0, orbit.period));
                if good.len() > 2 {
                    good.remove(0);
                }
                after_failure = false;
            }
            Err(_) => after_failure = true,
        }
        points.push(ContinuationPoint { value, result });
    }
    points
}

/// The predicted `(x0, T)` at `value` from the good points, `None` before the first one.
fn predict<const N: usize>(
    good: &[(f64, SVector<f64, N>, f64)],
    after_failure: bool,
    value: f64,
) -> Option<(SVector<f64, N>, Option<f64>)> {
    let &(vb, xb, tb) = good.last()?;
    match good {
        [(va, xa, ta), _] if !after_failure && vb != *va => {
            let s = (value - vb) / (vb - va);
            Some((xb + (xb - xa) * s, Some(tb + (tb - ta) * s)))
        }
        _ => Some((xb, Some(tb))),
    }
}
