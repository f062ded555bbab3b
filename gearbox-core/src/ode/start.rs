//! What dopri5 and rodas do before their first step: the checks, `f(t0, x0)` and Hairer's
//! initial step size.

use nalgebra::SVector;

use super::checks::{check_common, check_times};
use super::error::SolveError;
use super::solution::Stats;
use super::step_control::all_finite;
use super::system::OdeSystem;

/// Hairer's starting step (HINIT of DOPRI5; Hairer, Nørsett & Wanner I, §II.4): from the
/// sizes of `y0` and `f0` a first guess `h0 = 0.01 ‖y0‖/‖f0‖`, one explicit Euler step to
/// estimate the second derivative, then `h = min(100 h0, (0.01 / max(‖f'‖, ‖f0‖))^(1/order),
/// hmax)`. Costs one right-hand-side evaluation.
#[allow(clippy::too_many_arguments)]
pub(crate) fn hairer_initial_step<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    y0: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    dir: f64,
    order: f64,
    hmax: f64,
    rtol: f64,
    atol: f64,
    rhs_evals: &mut usize,
) -> f64 {
    let mut dnf = 0.0;
    let mut dny = 0.0;
    for i in 0..N {
        let sk = atol + rtol * y0[i].abs();
        dnf += (f0[i] / sk).powi(2);
        dny += (y0[i] / sk).powi(2);
    }
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    h = h.min(hmax);
    let y1 = y0 + f0 * (h * dir);
    let f1 = sys.rhs(t0 + h * dir, &y1);
    *rhs_evals += 1;
    let mut der2 = 0.0;
    for i in 0..N {
        let sk = atol + rtol * y0[i].abs();
        der2 += ((f1[i] - f0[i]) / sk).powi(2);
    }
    let der2 = der2.sqrt() / h;
    let der12 = der2.abs().max(dnf.sqrt());
    let h1 = if !der12.is_finite() {
        // A non-finite trial derivative: fall back to a tiny step; the step loop reports
        // NonFinite if the problem really is broken.
        1e-6_f64.min(hmax)
    } else if der12 <= 1e-15 {
        1e-6_f64.max(h.abs() * 1e-3)
    } else {
        (0.01 / der12).powf(1.0 / order)
    };
    (100.0 * h).min(h1).min(hmax)
}

/// What [`crate::dopri5`] and [`crate::rodas`] share before their first step: every argument
/// checked, the direction, the largest step, `f(t0, x0)` (one evaluation, counted), and the
/// initial step (the given `h0`, else Hairer's HINIT for a method of this `order`), signed.
pub(crate) struct Start<const N: usize> {
    pub dir: f64,
    pub hmax: f64,
    pub f0: SVector<f64, N>,
    pub h: f64,
    pub stats: Stats,
}

/// The options [`start`] reads.
pub(crate) struct StartOptions<'a> {
    pub rtol: f64,
    pub atol: f64,
    pub max_steps: usize,
    pub max_step: Option<f64>,
    pub h0: Option<f64>,
    pub times: Option<&'a [f64]>,
    pub order: f64,
}

/// See [`Start`]. Errors: the argument checks, and [`SolveError::NonFinite`] when
/// `f(t0, x0)` is not finite.
pub(crate) fn start<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: &SVector<f64, N>,
    o: &StartOptions,
) -> Result<Start<N>, SolveError> {
    check_common(t0, tf, x0, o.rtol, o.atol, o.max_steps)?;
    if let Some(ts) = o.times {
        check_times(t0, tf, ts)?;
    }
    let dir = (tf - t0).signum();
    let hmax = o.max_step.unwrap_or((tf - t0).abs()).min((tf - t0).abs());
    let mut stats = Stats::default();
    let f0 = sys.rhs(t0, x0);
    stats.rhs_evals += 1;
    if !all_finite(&f0) {
        return Err(SolveError::NonFinite { t: t0, steps: 0 });
    }
    let h = match o.h0 {
        Some(h0) => h0.min(hmax),
        None => hairer_initial_step(
            sys,
            t0,
            x0,
            &f0,
            dir,
            o.order,
            hmax,
            o.rtol,
            o.atol,
            &mut stats.rhs_evals,
        ),
    } * dir;
    Ok(Start {
        dir,
        hmax,
        f0,
        h,
        stats,
    })
}
