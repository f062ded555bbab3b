//! The flow and its variational equations, integrated together: `x(t1; x0)` and the
//! sensitivity `Φ(t1) = ∂x(t1)/∂x0`, the monodromy matrix when `t1 − t0` is a period.
//!
//! ```text
//! ẋ = f(t, x),            x(t0) = x0
//! Φ̇ = J(t, x(t)) · Φ,     Φ(t0) = I,       J = ∂f/∂x (the system's exact Jacobian)
//! ```
//!
//! The augmented system has dimension `N + N²`, which const generics cannot write, so it is
//! integrated here on a heap vector `y = (x, vec Φ)` (Φ column by column) with the
//! Dormand–Prince 5(4) pair of [`dormand_prince`](mod@crate::ode::dormand_prince): local
//! extrapolation, FSAL, the error norm of Hairer's DOPRI5 (Hairer, Nørsett & Wanner,
//! *Solving ODEs I*, 2nd ed., II.4.11) taken over **all** `N + N²` components, so the step
//! size controls the error of `Φ` as strictly as that of `x` (the Floquet multipliers are
//! only as accurate as `Φ`). The step control is the classical I controller
//! (`h_new = h · clamp(0.9 · err^(−1/5), 0.2, 10)`, no growth right after a rejection), the
//! initial step Hairer's HINIT on the `x` part.
//!
//! Because the same Runge–Kutta method is applied to the augmented system, the computed `Φ`
//! is (up to rounding) the exact derivative of the computed `x(t1)` with respect to `x0`
//! for a fixed step sequence, which is what makes Newton converge quadratically.

use nalgebra::{DMatrix, SVector};

use crate::ode::SolveError;
use crate::ode::dormand_prince::{A2, A3, A4, A5, A6, B, C, E};
use crate::ode::system::OdeSystem;

/// Integration options of [`flow_with_monodromy`] (a subset of
/// [`ShootingOptions`](super::ShootingOptions)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct FlowOptions {
    pub rtol: f64,
    pub atol: f64,
    pub max_step: Option<f64>,
    pub max_steps: usize,
}

/// `x(t1)`, `Φ(t1)` and the work done.
#[derive(Clone, Debug)]
pub(crate) struct Flow<const N: usize> {
    /// `x(t1; x0)`.
    pub x: SVector<f64, N>,
    /// `Φ(t1) = ∂x(t1)/∂x0`.
    pub phi: DMatrix<f64>,
}

/// Trial steps with a NaN/∞ stage retried with `h/10` before giving up.
const MAX_NONFINITE_TRIALS: usize = 10;

/// Integrate the flow and its variational equations from `(t0, x0)` to `t1 > t0`.
///
/// Errors: [`SolveError::StepSizeTooSmall`], [`SolveError::MaxSteps`],
/// [`SolveError::NonFinite`] (after ten retries with `h/10`), [`SolveError::InvalidInput`]
/// for `t1 ≤ t0` or a non-finite end.
pub(crate) fn flow_with_monodromy<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    x0: &SVector<f64, N>,
    t1: f64,
    opts: &FlowOptions,
) -> Result<Flow<N>, SolveError> {
    if !(t0.is_finite() && t1.is_finite() && t1 > t0) {
        return Err(SolveError::InvalidInput {
            what: format!("the span [{t0}, {t1}] must be finite with t1 > t0"),
        });
    }
    let mut y = vec![0.0; N + N * N];
    y[..N].copy_from_slice(x0.as_slice());
    for i in 0..N {
        y[N + i * N + i] = 1.0;
    }
    let y = integrate(
        |t, y, out| augmented_rhs(sys, t, y, out),
        t0,
        y,
        t1,
        N,
        opts,
    )?;
    let x = SVector::from_fn(|i, _| y[i]);
    let phi = DMatrix::from_column_slice(N, N, &y[N..]);
    Ok(Flow { x, phi })
}

/// `out = (f(t, x), J(t, x)·Φ)` for `y = (x, vec Φ)`.
fn augmented_rhs<S: OdeSystem<N>, const N: usize>(sys: &S, t: f64, y: &[f64], out: &mut [f64]) {
    let x = SVector::<f64, N>::from_fn(|i, _| y[i]);
    let f = sys.rhs(t, &x);
    let j = sys.jacobian(t, &x);
    out[..N].copy_from_slice(f.as_slice());
    // Column c of J·Φ is J·Φ[:, c]; Φ is stored column-major after x.
    for c in 0..N {
        let col = SVector::<f64, N>::from_fn(|i, _| y[N + c * N + i]);
        out[N + c * N..N + (c + 1) * N].copy_from_slice((j * col).as_slice());
    }
}

/// `out = y + h Σⱼ aⱼ kⱼ`, the terms added one stage after another (as `axpy` does).
fn combine(out: &mut [f64], y: &[f64], h: f64, a: &[f64], k: &[Vec<f64>]) {
    out.copy_from_slice(y);
    add_stages(out, h, a, k);
}

/// `out += h Σⱼ aⱼ kⱼ` over the nonzero `aⱼ`, one stage after another.
fn add_stages(out: &mut [f64], h: f64, a: &[f64], k: &[Vec<f64>]) {
    for (aj, kj) in a.iter().zip(k) {
        if *aj != 0.0 {
            let ha = h * aj;
            for (o, kv) in out.iter_mut().zip(kj) {
                *o += ha * kv;
            }
        }
    }
}

/// DOPRI5's error norm `sqrt(Σ (eᵢ/skᵢ)² / n)`, `skᵢ = atol + rtol·max(|yᵢ|, |y_newᵢ|)`.
fn error_norm(err: &[f64], y: &[f64], y_new: &[f64], o: &FlowOptions) -> f64 {
    let n = err.len().max(1) as f64;
    let sum: f64 = (0..err.len())
        .map(|i| {
            let sk = o.atol + o.rtol * y[i].abs().max(y_new[i].abs());
            (err[i] / sk).powi(2)
        })
        .sum();
    (sum / n).sqrt()
}

/// RMS of `v/sk` with `skᵢ = atol + rtol·|yᵢ|` over the first `n` components.
fn scaled_rms(v: &[f64], y: &[f64], n: usize, o: &FlowOptions) -> f64 {
    let sum: f64 = (0..n)
        .map(|i| (v[i] / (o.atol + o.rtol * y[i].abs())).powi(2))
        .sum();
    (sum / n.max(1) as f64).sqrt()
}

/// Adaptive Dormand–Prince 5(4) from `t0` to `t1 > t0` (see the module documentation); the
/// first `n_state` components of `y` are the state, which the initial step is chosen for.
/// `f(t, y, out)` writes the derivative into `out`. The stages, the trial solution and the
/// error live in buffers allocated once for the run.
fn integrate<F>(
    mut f: F,
    t0: f64,
    mut y: Vec<f64>,
    t1: f64,
    n_state: usize,
    o: &FlowOptions,
) -> Result<Vec<f64>, SolveError>
where
    F: FnMut(f64, &[f64], &mut [f64]),
{
    let m = y.len();
    let span = t1 - t0;
    let hmax = o.max_step.unwrap_or(span).min(span);
    // k[0] is the step's first stage (the last step's FSAL stage), k[6] its last.
    let mut k: Vec<Vec<f64>> = (0..7).map(|_| vec![0.0; m]).collect();
    let (mut ys, mut y_new, mut err) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    f(t0, &y, &mut k[0]);
    if !k[0].iter().all(|v| v.is_finite()) || !y.iter().all(|v| v.is_finite()) {
        return Err(SolveError::NonFinite { t: t0, steps: 0 });
    }
    let mut h = initial_step(&mut f, t0, &y, &k[0], n_state, hmax, o);
    let mut t = t0;
    let (mut attempts, mut steps, mut nonfinite) = (0usize, 0usize, 0usize);
    let mut last_rejected = false;
    while t < t1 {
        if attempts >= o.max_steps {
            return Err(SolveError::MaxSteps { t, steps: attempts });
        }
        attempts += 1;
        // Land on t1 exactly; a remainder below 1e-12 of the span is folded into this step.
        let last = t1 - t - h <= 1e-12 * span;
        let h_try = if last { t1 - t } else { h };
        if h_try.abs() <= 10.0 * f64::EPSILON * t.abs().max(span) {
            return Err(SolveError::StepSizeTooSmall { t, h: h_try });
        }
        let t_new = if last { t1 } else { t + h_try };
        for (s, a) in [&A2[..], &A3[..], &A4[..], &A5[..], &A6[..]]
            .into_iter()
            .enumerate()
        {
            let (done, next) = k.split_at_mut(s + 1);
            combine(&mut ys, &y, h_try, a, done);
            f(t + C[s + 1] * h_try, &ys, &mut next[0]);
        }
        combine(&mut y_new, &y, h_try, &B[..6], &k[..6]);
        f(t_new, &y_new, &mut k[6]);
        err.fill(0.0);
        add_stages(&mut err, h_try, &E, &k);
        let e = error_norm(&err, &y, &y_new, o);
        if !e.is_finite() || !k[6].iter().all(|v| v.is_finite()) {
            nonfinite += 1;
            if nonfinite > MAX_NONFINITE_TRIALS {
                return Err(SolveError::NonFinite { t, steps });
            }
            h = h_try / 10.0;
            last_rejected = true;
            continue;
        }
        let fac = if e == 0.0 {
            10.0
        } else {
            (0.9 * e.powf(-0.2)).clamp(0.2, 10.0)
        };
        if e <= 1.0 {
            t = t_new;
            core::mem::swap(&mut y, &mut y_new);
            k.swap(0, 6);
            steps += 1;
            let grow = if last_rejected { fac.min(1.0) } else { fac };
            h = (h_try * grow).min(hmax);
            last_rejected = false;
        } else {
            h = h_try * fac.min(1.0);
            last_rejected = true;
        }
    }
    Ok(y)
}

/// Hairer's HINIT (DOPRI5) on the first `n` components (the state), bounded by `hmax`.
fn initial_step<F>(
    f: &mut F,
    t0: f64,
    y: &[f64],
    f0: &[f64],
    n: usize,
    hmax: f64,
    o: &FlowOptions,
) -> f64
where
    F: FnMut(f64, &[f64], &mut [f64]),
{
    let d0 = scaled_rms(y, y, n, o);
    let d1 = scaled_rms(f0, y, n, o);
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(hmax);
    let mut y1 = y.to_vec();
    for (v, d) in y1.iter_mut().zip(f0) {
        *v += h0 * d;
    }
    let mut f1 = vec![0.0; y.len()];
    f(t0 + h0, &y1, &mut f1);
    let diff: Vec<f64> = f1.iter().zip(f0).map(|(a, b)| a - b).collect();
    let d2 = scaled_rms(&diff, y, n, o) / h0;
    let h1 = if d1.max(d2) <= 1e-15 || !d2.is_finite() {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d1.max(d2)).powf(0.2)
    };
    (100.0 * h0).min(h1).min(hmax)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FnSystem;
    use nalgebra::{SMatrix, Vector2};

    const OPTS: FlowOptions = FlowOptions {
        rtol: 1e-11,
        atol: 1e-13,
        max_step: None,
        max_steps: 100_000,
    };

    /// The harmonic oscillator ẍ = −x: x(t) and Φ(t) are the rotation by t, exactly.
    #[test]
    fn rotation_flow_and_its_sensitivity() {
        let sys = FnSystem {
            f: |_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -x[0]),
            jac: |_t: f64, _x: &Vector2<f64>| SMatrix::<f64, 2, 2>::new(0.0, 1.0, -1.0, 0.0),
        };
        let t1 = 2.5;
        let fl = flow_with_monodromy(&sys, 0.0, &Vector2::new(1.0, 0.5), t1, &OPTS).unwrap();
        let (c, s) = (t1.cos(), t1.sin());
        assert!((fl.x[0] - (c + 0.5 * s)).abs() < 1e-10);
        assert!((fl.x[1] - (-s + 0.5 * c)).abs() < 1e-10);
        let exact = DMatrix::from_row_slice(2, 2, &[c, s, -s, c]);
        assert!((&fl.phi - exact).amax() < 1e-10, "{}", fl.phi);
    }

    /// ẋ = x²: Φ = ∂x(t)/∂x0 = 1/(1 − x0 t)² from x(t) = x0/(1 − x0 t).
    #[test]
    fn nonlinear_sensitivity_against_the_closed_form() {
        let sys = FnSystem {
            f: |_t: f64, x: &SVector<f64, 1>| SVector::<f64, 1>::new(x[0] * x[0]),
            jac: |_t: f64, x: &SVector<f64, 1>| SMatrix::<f64, 1, 1>::new(2.0 * x[0]),
        };
        let (x0, t1) = (0.5, 1.0);
        let fl = flow_with_monodromy(&sys, 0.0, &SVector::<f64, 1>::new(x0), t1, &OPTS).unwrap();
        assert!((fl.x[0] - x0 / (1.0 - x0 * t1)).abs() < 1e-10);
        assert!((fl.phi[(0, 0)] - 1.0 / (1.0 - x0 * t1).powi(2)).abs() < 1e-9);
        // Blow-up at t = 1/x0 = 2: a typed error, not a panic.
        assert!(flow_with_monodromy(&sys, 0.0, &SVector::<f64, 1>::new(x0), 3.0, &OPTS).is_err());
    }
}
