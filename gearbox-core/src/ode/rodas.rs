//! The stiff solver: the Rosenbrock method Rodas4 (RODAS of Hairer & Wanner) with the
//! system's exact Jacobian, its embedded third-order error estimate and its continuous
//! output.
//!
//! # The method (Hairer & Wanner, *Solving Ordinary Differential Equations II*, 2nd ed.,
//! Springer 1996, §IV.7, and the code RODAS)
//!
//! A six-stage, L-stable, stiffly accurate Rosenbrock method of order 4 with an embedded
//! method of order 3, in the transformed variables `uᵢ` (eq. IV.7.25) that need no
//! matrix–vector products:
//!
//! ```text
//! (I/(γh) − J) uᵢ = f(t + αᵢh, y + Σⱼ<ᵢ aᵢⱼ uⱼ) + Σⱼ<ᵢ (cᵢⱼ/h) uⱼ + γᵢ h ∂f/∂t,   i = 1..6
//! y₁ = y + Σⱼ₌₁⁴ a₅ⱼ uⱼ + u₅ + u₆,   err = u₆
//! ```
//!
//! (stiffly accurate: `y₁` is the argument of stage 6 plus `u₆`; `α₅ = α₆ = 1`, `γ₅ = γ₆ = 0`)
//!
//! ```text
//! ```
//!
//! with `γ = 1/4`, `J = ∂f/∂y(t, y)` from [`OdeSystem::jacobian`]. One LU decomposition of
//! `I/(γh) − J` per step attempt; a rejected step keeps the Jacobian and refactorises with the
//! new `h`.
//!
//! * **Error norm**: Hairer's RMS norm of `u₆` with `skᵢ = atol + rtol·max(|yᵢ|, |y₁ᵢ|)`.
//! * **Step control**: `h_new = h / max(1/fac_max, min(1/fac_min, err^(1/4)/safety))`, with
//!   Gustafsson's predictive controller after the first accepted step (Hairer & Wanner II,
//!   eq. IV.8.21): `fac = max(fac, (h_acc/h)(err²/err_acc)^(1/4)/safety)`. After a
//!   rejection the next step may not grow.
//! * **Continuous output** (the `d`-coefficients of RODAS, order 3):
//!   `y(t + θh) = (1 − θ) y + θ (y₁ + (1 − θ)(r₃ + θ r₄))`.
//! * **Time derivative** `∂f/∂t(t, y)`, once per step with the Jacobian: the exact one when
//!   [`OdeSystem::time_derivative`] returns it; else the forward difference of RODAS,
//!   `δ = sqrt(eps·max(1e-5, |t|))`, one extra evaluation per step (exactly zero for an
//!   autonomous system); none at all with [`RodasOptions::autonomous`], which asserts
//!   `∂f/∂t = 0`.
//! * **Singular iteration matrix**: as RODAS does, `h` is halved and the factorisation
//!   retried, at most five times in a row, then [`SolveError::SingularMatrix`].
//!
//! The iteration matrix is factorised by [`lu`](mod@crate::linalg::lu) (on the stack up to
//! [`STACK_LU_MAX`] states, on the heap above).

// Clippy: the Rodas4 coefficients are kept digit for digit as published in rodas.f.
#![allow(clippy::excessive_precision)]

use nalgebra::{SMatrix, SVector};

use super::checks::{check_controller, check_step_option};
use super::dense_output::{DenseOutput, DenseStep, Interpolant};
use super::error::SolveError;
use super::observer::{NoObserver, StepObserver, cut_step, observe};
use super::output::Output;
use super::solution::Solution;
use super::start::{Start, StartOptions, start};
use super::step_control::{MAX_NONFINITE_TRIALS, all_finite, rms_error_norm};
use super::system::OdeSystem;
use crate::linalg::lu::{HeapLu, Solve, shifted};
pub use crate::linalg::lu::{Lu, STACK_LU_MAX};

/* Rodas4 coefficients: RODAS with METH = 1 (Hairer & Wanner II, §IV.7), in the transformed
 * form of rodas.f. αᵢ = C2..C4, γᵢ = D1..D4, aᵢⱼ = Aij, cᵢⱼ = Cij. */
const GAMMA: f64 = 0.25;
const C2: f64 = 0.386;
const C3: f64 = 0.21;
const C4: f64 = 0.63;
const D1: f64 = 0.25;
const D2: f64 = -0.1043;
const D3: f64 = 0.1035;
const D4: f64 = -0.3620000000000023e-01;
const A21: f64 = 0.1544000000000000e+01;
const A31: f64 = 0.9466785280815826e+00;
const A32: f64 = 0.2557011698983284e+00;
const A41: f64 = 0.3314825187068521e+01;
const A42: f64 = 0.2896124015972201e+01;
const A43: f64 = 0.9986419139977817e+00;
const A51: f64 = 0.1221224509226641e+01;
const A52: f64 = 0.6019134481288629e+01;
const A53: f64 = 0.1253708332932087e+02;
const A54: f64 = -0.6878860361058950e+00;
const C21: f64 = -0.5668800000000000e+01;
const C31: f64 = -0.2430093356833875e+01;
const C32: f64 = -0.2063599157091915e+00;
const C41: f64 = -0.1073529058151375e+00;
const C42: f64 = -0.9594562251023355e+01;
const C43: f64 = -0.2047028614809616e+02;
const C51: f64 = 0.7496443313967647e+01;
const C52: f64 = -0.1024680431464352e+02;
const C53: f64 = -0.3399990352819905e+02;
const C54: f64 = 0.1170890893206160e+02;
const C61: f64 = 0.8083246795921522e+01;
const C62: f64 = -0.7981132988064893e+01;
const C63: f64 = -0.3152159432874371e+02;
const C64: f64 = 0.1631930543123136e+02;
const C65: f64 = -0.6058818238834054e+01;
/* continuous output */
const DD21: f64 = 0.1012623508344586e+02;
const DD22: f64 = -0.7487995877610167e+01;
const DD23: f64 = -0.3480091861555747e+02;
const DD24: f64 = -0.7992771707568823e+01;
const DD25: f64 = 0.1025137723295662e+01;
const DD31: f64 = -0.6762803392801253e+00;
const DD32: f64 = 0.6087714651680015e+01;
const DD33: f64 = 0.1643084320892478e+02;
const DD34: f64 = 0.2476722511418386e+02;
const DD35: f64 = -0.6594389125716872e+01;

/// One Rodas4 step: the solution, the embedded error vector and the stage values.
#[derive(Clone, Debug)]
pub struct RodasStep<const N: usize> {
    /// The fourth-order solution `y₁`.
    pub y_new: SVector<f64, N>,
    /// The error estimate `u₆` (fourth minus third order).
    pub err: SVector<f64, N>,
    /// The transformed stage values `u₁ … u₅`.
    pub u: [SVector<f64, N>; 5],
}

impl<const N: usize> RodasStep<N> {
    /// Coefficients `[y, y₁, r₃, r₄]` of the continuous output.
    fn dense_coefficients(&self, y: &SVector<f64, N>) -> [SVector<f64, N>; 7] {
        let u = &self.u;
        let r3 = u[0] * DD21 + u[1] * DD22 + u[2] * DD23 + u[3] * DD24 + u[4] * DD25;
        let r4 = u[0] * DD31 + u[1] * DD32 + u[2] * DD33 + u[3] * DD34 + u[4] * DD35;
        let z = SVector::zeros();
        [*y, self.y_new, r3, r4, z, z, z]
    }
}

/// The six stages with a factorised iteration matrix `lu = I/(γh) − J`; five evaluations.
#[allow(clippy::too_many_arguments)]
fn stages<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    fx: Option<&SVector<f64, N>>,
    lu: &impl Solve<N>,
    h: f64,
) -> RodasStep<N> {
    let hfx = |d: f64| -> SVector<f64, N> { fx.map_or_else(SVector::zeros, |fx| fx * (h * d)) };
    let u1 = lu.solve(&(f0 + hfx(D1)));
    let f2 = sys.rhs(t + C2 * h, &(y + u1 * A21));
    let u2 = lu.solve(&(f2 + hfx(D2) + u1 * (C21 / h)));
    let f3 = sys.rhs(t + C3 * h, &(y + u1 * A31 + u2 * A32));
    let u3 = lu.solve(&(f3 + hfx(D3) + (u1 * C31 + u2 * C32) / h));
    let f4 = sys.rhs(t + C4 * h, &(y + u1 * A41 + u2 * A42 + u3 * A43));
    let u4 = lu.solve(&(f4 + hfx(D4) + (u1 * C41 + u2 * C42 + u3 * C43) / h));
    let y5 = y + u1 * A51 + u2 * A52 + u3 * A53 + u4 * A54;
    let f5 = sys.rhs(t + h, &y5);
    let u5 = lu.solve(&(f5 + (u1 * C51 + u2 * C52 + u3 * C53 + u4 * C54) / h));
    let y6 = y5 + u5;
    let f6 = sys.rhs(t + h, &y6);
    let u6 = lu.solve(&(f6 + (u1 * C61 + u2 * C62 + u3 * C63 + u4 * C64 + u5 * C65) / h));
    RodasStep {
        y_new: y6 + u6,
        err: u6,
        u: [u1, u2, u3, u4, u5],
    }
}

/// The iteration matrix `I/(γh) − J`.
fn iteration_matrix<const N: usize>(jac: &SMatrix<f64, N, N>, h: f64) -> SMatrix<f64, N, N> {
    shifted(jac, 1.0 / (GAMMA * h))
}

/// Factorise `I/(γh) − J` (on the stack up to [`STACK_LU_MAX`] states, on the heap above)
/// and run the six stages; `None` if the matrix is singular.
#[allow(clippy::too_many_arguments)]
fn attempt<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    fx: Option<&SVector<f64, N>>,
    jac: &SMatrix<f64, N, N>,
    h: f64,
) -> Option<RodasStep<N>> {
    if const { N <= STACK_LU_MAX } {
        let lu = Lu::factor(iteration_matrix(jac, h))?;
        Some(stages(sys, t, y, f0, fx, &lu, h))
    } else {
        let lu = HeapLu::<N>::factor_shifted(jac, 1.0 / (GAMMA * h))?;
        Some(stages(sys, t, y, f0, fx, &lu, h))
    }
}

/// Take one Rodas4 step of size `h` from `(t, y)` with `f0 = f(t, y)`, `jac = ∂f/∂y(t, y)`
/// and optionally `fx = ∂f/∂t(t, y)` (a fixed-step hook for order tests and custom drivers).
///
/// # Errors
/// [`SolveError::SingularMatrix`] if `I/(γh) − J` cannot be factorised.
pub fn step<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    y: &SVector<f64, N>,
    f0: &SVector<f64, N>,
    jac: &SMatrix<f64, N, N>,
    fx: Option<&SVector<f64, N>>,
    h: f64,
) -> Result<RodasStep<N>, SolveError> {
    attempt(sys, t, y, f0, fx, jac, h).ok_or(SolveError::SingularMatrix { t, h })
}

/// Options of [`rodas`]. Defaults follow RODAS (WORK/IWORK defaults) where it has them.
#[derive(Clone, Debug, PartialEq)]
pub struct RodasOptions {
    /// Relative tolerance. Default `1e-6`.
    pub rtol: f64,
    /// Absolute tolerance (scalar). Default `1e-9`.
    pub atol: f64,
    /// Initial step size. Default `None`: Hairer's HINIT estimate for an order-4 method
    /// (RODAS itself starts from `1e-6`).
    pub h0: Option<f64>,
    /// Largest step. Default `None`: `|tf − t0|`.
    pub max_step: Option<f64>,
    /// Safety factor. Default `0.9`.
    pub safety: f64,
    /// Smallest step ratio `h_new/h`. Default `0.2`.
    pub fac_min: f64,
    /// Largest step ratio `h_new/h`. Default `6.0`.
    pub fac_max: f64,
    /// Gustafsson's predictive step control. Default `true`.
    pub predictive: bool,
    /// Cap on step attempts (accepted plus rejected). Default `100_000`.
    pub max_steps: usize,
    /// Assume `∂f/∂t = 0`: neither [`OdeSystem::time_derivative`] nor the finite difference
    /// is used. Default `false` (the exact derivative if the system has one, else a forward
    /// difference, one extra evaluation per step; exactly zero for autonomous systems anyway).
    pub autonomous: bool,
    /// Output times. Default `None`: `t0` and every accepted step. With `Some(times)`
    /// (monotone, inside `[t0, tf]`) the solution holds exactly these times, sampled from
    /// the continuous output.
    pub times: Option<Vec<f64>>,
    /// Keep the continuous output of every step in [`Solution::dense`]. Default `true`.
    pub dense_output: bool,
}

impl Default for RodasOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            h0: None,
            max_step: None,
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 6.0,
            predictive: true,
            max_steps: 100_000,
            autonomous: false,
            times: None,
            dense_output: true,
        }
    }
}

impl RodasOptions {
    /// Default options with the given tolerances.
    pub fn with_tolerances(rtol: f64, atol: f64) -> Self {
        Self {
            rtol,
            atol,
            ..Self::default()
        }
    }

    fn check(&self) -> Result<(), SolveError> {
        check_controller(self.safety, self.fac_min, self.fac_max)?;
        check_step_option("h0", self.h0)?;
        check_step_option("max_step", self.max_step)
    }
}

/// Integrate the (possibly stiff) system `ẋ = f(t, x)` from `t0` to `tf` (either direction)
/// with Rodas4 and the system's Jacobian.
///
/// # Errors
/// [`SolveError::InvalidInput`] for unusable arguments or options;
/// [`SolveError::SingularMatrix`] after five consecutive singular factorisations;
/// [`SolveError::NonFinite`] on the eleventh trial step with a NaN/inf result (each such
/// trial is retried with `h/10`);
/// [`SolveError::StepSizeTooSmall`] when `0.1|h| ≤ eps·|t|`;
/// [`SolveError::MaxSteps`] after [`RodasOptions::max_steps`] attempts.
#[inline]
pub fn rodas<S: OdeSystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    opts: &RodasOptions,
) -> Result<Solution<N>, SolveError> {
    rodas_observed(sys, t0, tf, x0, opts, &mut NoObserver)
}

/// [`rodas`] showing every accepted step's continuous output to `observer`, which may end
/// the run inside the step ([`StepControl::Stop`](crate::ode::StepControl::Stop)).
///
/// While the observer continues, the result is exactly [`rodas`]'s. When it stops at `t*`,
/// the solution ends there ([`Solution::stopped`] is `Some(t*)`): requested
/// [`times`](RodasOptions::times) after `t*` are not produced, `(t*, x(t*))` is the last
/// output point (from the interpolant, or the step's end state if `t*` is the step's end),
/// and the dense output, if asked for, ends at `t*`. The step cut short counts in
/// [`Stats::steps`](crate::Stats::steps), and so does the evaluation `f(t1, y1)`, made before
/// the step is shown.
///
/// # Errors
/// As [`rodas`]; also [`SolveError::InvalidInput`] if the observer stops at `t = NaN`.
pub fn rodas_observed<S: OdeSystem<N>, O: StepObserver<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    opts: &RodasOptions,
    observer: &mut O,
) -> Result<Solution<N>, SolveError> {
    opts.check()?;
    let Start {
        dir,
        hmax,
        mut f0,
        mut h,
        mut stats,
    } = start(
        sys,
        t0,
        tf,
        &x0,
        &StartOptions {
            rtol: opts.rtol,
            atol: opts.atol,
            max_steps: opts.max_steps,
            max_step: opts.max_step,
            h0: opts.h0,
            times: opts.times.as_deref(),
            order: 4.0,
        },
    )?;
    let (rtol, atol) = (opts.rtol, opts.atol);
    let uround = f64::EPSILON;
    let (fac1, fac2) = (1.0 / opts.fac_min, 1.0 / opts.fac_max);

    let mut t = t0;
    let mut y = x0;
    let mut out = Output::new(opts.times.as_deref(), t0, &x0, dir);
    let mut dense = opts.dense_output.then(DenseOutput::for_run);
    let need_piece = opts.dense_output || opts.times.is_some();
    let mut stopped = None;

    let (mut reject, mut last) = (false, false);
    let (mut h_acc, mut err_acc) = (0.0_f64, 0.0_f64);
    let (mut singular_tries, mut nonfinite_trials) = (0usize, 0usize);
    let mut jac = SMatrix::<f64, N, N>::zeros();
    let mut fx: Option<SVector<f64, N>> = None;
    let mut need_jacobian = true;

    loop {
        if need_jacobian {
            jac = sys.jacobian(t, &y);
            stats.jacobian_evals += 1;
            if !opts.autonomous {
                fx = Some(match sys.time_derivative(t, &y) {
                    Some(exact) => exact,
                    None => {
                        let delt = (uround * 1e-5_f64.max(t.abs())).sqrt();
                        let f1 = sys.rhs(t + delt, &y);
                        stats.rhs_evals += 1;
                        (f1 - f0) / delt
                    }
                });
            }
            need_jacobian = false;
        }
        if stats.steps + stats.rejected >= opts.max_steps {
            return Err(SolveError::MaxSteps {
                t,
                steps: stats.steps + stats.rejected,
            });
        }
        if 0.1 * h.abs() <= t.abs() * uround || h == 0.0 {
            return Err(SolveError::StepSizeTooSmall { t, h: h.abs() });
        }
        if (t + 1.0001 * h - tf) * dir >= 0.0 {
            h = tf - t;
            last = true;
        }
        let t_new = if last { tf } else { t + h };

        stats.lu_decompositions += 1;
        let Some(trial) = attempt(sys, t, &y, &f0, fx.as_ref(), &jac, h) else {
            singular_tries += 1;
            if singular_tries >= 5 {
                return Err(SolveError::SingularMatrix { t, h: h.abs() });
            }
            stats.rejected += 1;
            h *= 0.5;
            reject = true;
            last = false;
            continue;
        };
        singular_tries = 0;
        stats.rhs_evals += 5;
        let err = rms_error_norm(&trial.err, &y, &trial.y_new, rtol, atol);
        if !err.is_finite() || !all_finite(&trial.y_new) {
            nonfinite_trials += 1;
            if nonfinite_trials > MAX_NONFINITE_TRIALS {
                return Err(SolveError::NonFinite {
                    t,
                    steps: stats.steps,
                });
            }
            stats.rejected += 1;
            h *= 0.1;
            reject = true;
            last = false;
            continue;
        }

        let mut fac = (err.powf(0.25) / opts.safety).clamp(fac2, fac1);
        let mut h_new = h / fac;
        if err <= 1.0 {
            stats.steps += 1;
            if opts.predictive {
                if stats.steps > 1 {
                    let facgus = ((h_acc / h) * (err * err / err_acc).powf(0.25) / opts.safety)
                        .clamp(fac2, fac1);
                    fac = fac.max(facgus);
                    h_new = h / fac;
                }
                h_acc = h;
                err_acc = err.max(1e-2);
            }
            let f_new = sys.rhs(t_new, &trial.y_new);
            stats.rhs_evals += 1;
            if !all_finite(&f_new) {
                return Err(SolveError::NonFinite {
                    t: t_new,
                    steps: stats.steps,
                });
            }

            let mut piece = (need_piece || O::WANTS_STEPS).then(|| {
                DenseStep::new(t, h, Interpolant::Rodas, trial.dense_coefficients(&y))
                    .ending_at(t_new)
            });
            if let Some(ts) = observe(observer, piece.as_ref())?
                && let Some(p) = piece.take()
            {
                let (p, xs) = cut_step(p, ts, t_new, &trial.y_new);
                out.stop(ts, &xs, &p);
                if let Some(d) = dense.as_mut() {
                    d.push(p);
                }
                stopped = Some(ts);
                break;
            }
            out.step(t_new, &trial.y_new, piece.as_ref());
            if let (Some(d), Some(p)) = (dense.as_mut(), piece) {
                d.push(p);
            }

            y = trial.y_new;
            f0 = f_new;
            t = t_new;
            need_jacobian = true;
            if last {
                break;
            }
            if h_new.abs() > hmax {
                h_new = dir * hmax;
            }
            if reject {
                h_new = dir * h_new.abs().min(h.abs());
            }
            reject = false;
            h = h_new;
        } else {
            reject = true;
            last = false;
            stats.rejected += 1;
            h = h_new;
        }
    }

    stats.points = out.t.len();
    Ok(Solution {
        t: out.t,
        x: out.x,
        stats,
        dense,
        stopped,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::FnSystem;
    use crate::ode::Stats;
    use crate::ode::dopri5::{Dopri5Options, dopri5};
    use crate::ode::reference_problems as rp;
    use nalgebra::{SMatrix, SVector, Vector1};

    /// The compliant-mesh tiltrotor, derived by hand: states
    /// `x = [Ω1, Ω2, Ω3, q = θ1 − θ2, δ = R2θ2 − R3θ3]`, mesh force
    /// `F = k δ + c (R2Ω2 − R3Ω3)`:
    ///
    /// ```text
    /// J1 Ω̇1 = Tm − K1 q − B1 Ω1
    /// J2 Ω̇2 = K1 q − R2 F
    /// J3 Ω̇3 = R3 F − (1.5 Ω3 + β Ω3³)
    /// q̇ = Ω1 − Ω2,   δ̇ = R2 Ω2 − R3 Ω3
    /// ```
    #[derive(Clone, Copy)]
    struct Compliant {
        tm: f64,
        k: f64,
        c: f64,
    }

    const J1: f64 = 2.0;
    const J2: f64 = 1.0;
    const J3: f64 = 0.5;
    const K1: f64 = 1000.0;
    const B1: f64 = 10.0;
    const R2: f64 = 0.5;
    const R3: f64 = 0.25;
    const BETA: f64 = 5.0;

    impl Compliant {
        fn new(tm: f64, k_mesh: f64) -> Self {
            let m_eff = 1.0 / (R2 * R2 / J2 + R3 * R3 / J3);
            Self {
                tm,
                k: k_mesh,
                c: 0.1 * (k_mesh * m_eff).sqrt(),
            }
        }
    }

    impl OdeSystem<5> for Compliant {
        fn rhs(&self, _t: f64, x: &SVector<f64, 5>) -> SVector<f64, 5> {
            let (w1, w2, w3, q, d) = (x[0], x[1], x[2], x[3], x[4]);
            let f = self.k * d + self.c * (R2 * w2 - R3 * w3);
            SVector::<f64, 5>::from([
                (self.tm - K1 * q - B1 * w1) / J1,
                (K1 * q - R2 * f) / J2,
                (R3 * f - (1.5 * w3 + BETA * w3 * w3 * w3)) / J3,
                w1 - w2,
                R2 * w2 - R3 * w3,
            ])
        }
        fn jacobian(&self, _t: f64, x: &SVector<f64, 5>) -> SMatrix<f64, 5, 5> {
            let (k, c, w3) = (self.k, self.c, x[2]);
            #[rustfmt::skip]
            let j = SMatrix::<f64, 5, 5>::from_row_slice(&[
                -B1 / J1, 0.0, 0.0, -K1 / J1, 0.0,
                0.0, -R2 * c * R2 / J2, R2 * c * R3 / J2, K1 / J2, -R2 * k / J2,
                0.0, R3 * c * R2 / J3, -(R3 * c * R3 + 1.5 + 3.0 * BETA * w3 * w3) / J3, 0.0, R3 * k / J3,
                1.0, -1.0, 0.0, 0.0, 0.0,
                0.0, R2, -R3, 0.0, 0.0,
            ]);
            j
        }
    }

    #[test]
    fn compliant_jacobian_matches_central_differences() {
        let sys = Compliant::new(30.0, 1e8);
        let x = SVector::<f64, 5>::from([3.0, 1.4, 2.9, 0.02, 3e-7]);
        let j = sys.jacobian(0.0, &x);
        for col in 0..5 {
            let d = 1e-7 * x[col].abs().max(1e-9);
            let (mut xp, mut xm) = (x, x);
            xp[col] += d;
            xm[col] -= d;
            let fd = (sys.rhs(0.0, &xp) - sys.rhs(0.0, &xm)) / (2.0 * d);
            for row in 0..5 {
                let scale = j[(row, col)].abs().max(1e-6);
                assert!(
                    (fd[row] - j[(row, col)]).abs() <= 1e-5 * scale,
                    "J[{row},{col}]"
                );
            }
        }
    }

    /// The acceptance case of the stiff solver: compliant tiltrotor at k_mesh = 1e8,
    /// Tm = 30, [0, 5], rtol 1e-6, atol 1e-10, against a tight dopri5 run.
    #[test]
    fn compliant_tiltrotor_stiff_case() {
        let sys = Compliant::new(30.0, 1e8);
        let x0 = SVector::<f64, 5>::zeros();
        let times: Vec<f64> = (1..=10).map(|i| 0.5 * i as f64).collect();
        let opts = RodasOptions {
            times: Some(times.clone()),
            ..RodasOptions::with_tolerances(1e-6, 1e-10)
        };
        let sol = rodas(&sys, 0.0, 5.0, x0, &opts).unwrap();
        assert!(sol.stats.steps < 500, "{:?}", sol.stats);
        // One Jacobian per accepted step (none after the last), one LU per attempt.
        assert_eq!(sol.stats.jacobian_evals, sol.stats.steps);
        assert_eq!(
            sol.stats.lu_decompositions,
            sol.stats.steps + sol.stats.rejected
        );

        let reference = dopri5(
            &sys,
            0.0,
            5.0,
            x0,
            &Dopri5Options {
                times: Some(times.clone()),
                stiffness_check: None,
                max_steps: 1_000_000,
                dense_output: false,
                ..Dopri5Options::with_tolerances(1e-10, 1e-14)
            },
        )
        .unwrap();
        for (k, (xr, xs)) in reference.x.iter().zip(&sol.x).enumerate() {
            for i in 0..5 {
                let rel = (xs[i] - xr[i]).abs() / xr[i].abs();
                assert!(
                    rel < 1e-6,
                    "t = {}, x[{i}]: rodas {} vs ref {} (rel {rel:e})",
                    times[k],
                    xs[i],
                    xr[i]
                );
            }
        }
        eprintln!(
            "rodas {:?}\nreference dopri5 {:?}",
            sol.stats, reference.stats
        );
    }

    #[test]
    fn dopri5_on_the_stiff_case_crawls_or_reports_stiffness() {
        let sys = Compliant::new(30.0, 1e8);
        let x0 = SVector::<f64, 5>::zeros();
        let opts = Dopri5Options {
            stiffness_check: None,
            dense_output: false,
            ..Dopri5Options::with_tolerances(1e-6, 1e-10)
        };
        let sol = dopri5(&sys, 0.0, 5.0, x0, &opts).unwrap();
        eprintln!("dopri5 stiff case {:?}", sol.stats);
        // DESIGN §4: "Dormand–Prince needs about 12,700" steps here (stability-limited).
        assert!(
            (11_000..14_500).contains(&sol.stats.steps),
            "{:?}",
            sol.stats
        );
        // With the stiffness test on (the default) it stops early and says so.
        let r = dopri5(
            &sys,
            0.0,
            5.0,
            x0,
            &Dopri5Options::with_tolerances(1e-6, 1e-10),
        );
        assert!(matches!(r, Err(SolveError::LikelyStiff { .. })), "{r:?}");
    }

    #[test]
    fn van_der_pol_reference() {
        let p = rp::van_der_pol();
        let (tf, y_ref) = p.reference[0];
        let mut errs = Vec::new();
        for tol in [1e-5, 1e-7, 1e-9] {
            let opts = RodasOptions::with_tolerances(tol, tol);
            let sol = rodas(&p.system, p.t0, tf, p.x0, &opts).unwrap();
            let e = ((sol.last().unwrap() - y_ref).component_div(&y_ref)).amax();
            eprintln!("vdpol tol {tol:e}: rel err {e:e}, {:?}", sol.stats);
            errs.push(e);
        }
        assert!(errs[2] < 1e-6, "{errs:?}");
        // The error falls with the tolerance, roughly in proportion (slope near 1).
        for w in errs.windows(2) {
            let slope = (w[0] / w[1]).log10() / 2.0;
            assert!(
                (0.7..1.5).contains(&slope),
                "slope {slope}, errors {errs:?}"
            );
        }
    }

    #[test]
    fn robertson_reference() {
        let p = rp::robertson();
        let (tf, y_ref) = p.reference[0];
        let opts = RodasOptions::with_tolerances(1e-8, 1e-14);
        let sol = rodas(&p.system, p.t0, tf, p.x0, &opts).unwrap();
        let y = sol.last().unwrap();
        eprintln!("robertson {:?}: {y:?}", sol.stats);
        for i in 0..3 {
            let rel = (y[i] - y_ref[i]).abs() / y_ref[i].abs();
            assert!(rel < 1e-4, "y{i}: {} vs {} (rel {rel:e})", y[i], y_ref[i]);
        }
        // Mass is conserved by the method (linear invariant): y1 + y2 + y3 = 1.
        assert!((y.sum() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn non_stiff_references_too() {
        let p = rp::harmonic_oscillator();
        let sol = rodas(
            &p.system,
            p.t0,
            p.tf(),
            p.x0,
            &RodasOptions::with_tolerances(1e-9, 1e-12),
        )
        .unwrap();
        for (t, x) in sol.t.iter().zip(&sol.x) {
            assert!((x - p.system.exact(*t)).amax() < 1e-6, "t {t}");
        }
        let p = rp::exponential_decay();
        let sol = rodas(&p.system, p.t0, p.tf(), p.x0, &RodasOptions::default()).unwrap();
        assert!((sol.last().unwrap() - p.system.exact(p.tf())).amax() < 1e-7);
    }

    #[test]
    fn local_order_four_and_embedded_order_three() {
        // y' = −y², y(0) = 1, exact 1/(1 + t): local error ∝ h⁵, estimate ∝ h⁴.
        let sys = FnSystem {
            f: |_t: f64, y: &Vector1<f64>| Vector1::new(-y[0] * y[0]),
            jac: |_t: f64, y: &Vector1<f64>| SMatrix::<f64, 1, 1>::new(-2.0 * y[0]),
        };
        let y0 = Vector1::new(1.0);
        let f0 = sys.rhs(0.0, &y0);
        let jac = sys.jacobian(0.0, &y0);
        let errs = |h: f64| {
            let s = step(&sys, 0.0, &y0, &f0, &jac, None, h).unwrap();
            ((s.y_new[0] - 1.0 / (1.0 + h)).abs(), s.err[0].abs())
        };
        let (l1, e1) = errs(0.04);
        let (l2, e2) = errs(0.02);
        let p_local = (l1 / l2).log2();
        let p_est = (e1 / e2).log2();
        assert!((4.6..5.5).contains(&p_local), "local order + 1 = {p_local}");
        assert!((3.6..4.5).contains(&p_est), "estimate order + 1 = {p_est}");
    }

    #[test]
    fn fixed_step_global_order_four() {
        // y' = −y² on [0, 1] with n equal steps: the global error at t = 1 falls like h⁴.
        let sys = FnSystem {
            f: |_t: f64, y: &Vector1<f64>| Vector1::new(-y[0] * y[0]),
            jac: |_t: f64, y: &Vector1<f64>| SMatrix::<f64, 1, 1>::new(-2.0 * y[0]),
        };
        let run = |n: usize| {
            let h = 1.0 / n as f64;
            let (mut t, mut y) = (0.0, Vector1::new(1.0));
            for _ in 0..n {
                let f = sys.rhs(t, &y);
                let s = step(&sys, t, &y, &f, &sys.jacobian(t, &y), None, h).unwrap();
                (t, y) = (t + h, s.y_new);
            }
            (y[0] - 0.5).abs()
        };
        let (e1, e2, e3) = (run(8), run(16), run(32));
        for (a, b) in [(e1, e2), (e2, e3)] {
            let p = (a / b).log2();
            assert!(
                (3.7..4.4).contains(&p),
                "observed order {p} ({e1:e}, {e2:e}, {e3:e})"
            );
        }
    }

    /// `y' = cos t`, `y(0) = 0` (exact `sin t`), with its exact `∂f/∂t = −sin t` (calls
    /// counted) or, with `exact: false`, without (the default `None`).
    struct Cosine {
        exact: bool,
        calls: std::cell::Cell<usize>,
    }

    impl OdeSystem<1> for Cosine {
        fn rhs(&self, t: f64, _y: &Vector1<f64>) -> Vector1<f64> {
            Vector1::new(t.cos())
        }
        fn jacobian(&self, _t: f64, _y: &Vector1<f64>) -> SMatrix<f64, 1, 1> {
            SMatrix::zeros()
        }
        fn time_derivative(&self, t: f64, _y: &Vector1<f64>) -> Option<Vector1<f64>> {
            self.calls.set(self.calls.get() + 1);
            self.exact.then(|| Vector1::new(-t.sin()))
        }
    }

    #[test]
    fn non_autonomous_time_derivative_exact_or_by_difference() {
        let run = |exact: bool, autonomous: bool| {
            let sys = Cosine {
                exact,
                calls: Default::default(),
            };
            let opts = RodasOptions {
                autonomous,
                times: Some((0..=30).map(|i| 0.1 * i as f64).collect()),
                ..RodasOptions::with_tolerances(1e-8, 1e-10)
            };
            let sol = rodas(&sys, 0.0, 3.0, Vector1::zeros(), &opts).unwrap();
            (sol, sys.calls.get())
        };
        let (fd, fd_calls) = run(false, false);
        let (ex, ex_calls) = run(true, false);
        for sol in [&fd, &ex] {
            assert!((sol.last().unwrap()[0] - 3f64.sin()).abs() < 1e-6);
        }
        // Asked once per Jacobian in both runs; only the difference spends an evaluation.
        assert_eq!(fd_calls, fd.stats.jacobian_evals);
        assert_eq!(ex_calls, ex.stats.jacobian_evals);
        // What each run evaluated: f(t0), HINIT's trial, five stages per attempt, f(t1, y1)
        // per accepted step, plus one per Jacobian for the forward difference only.
        let fd_count = |s: &Stats| s.rhs_evals - (2 + 5 * (s.steps + s.rejected) + s.steps);
        assert_eq!(fd_count(&fd.stats), fd.stats.jacobian_evals);
        assert_eq!(fd_count(&ex.stats), 0);
        // The difference is −sin t to about sqrt(eps): the same solution to well within
        // the tolerance, and (here) the same number of accepted steps.
        assert_eq!(ex.stats.steps, fd.stats.steps);
        for ((t, a), b) in fd.t.iter().zip(&fd.x).zip(&ex.x) {
            assert!((a - b).amax() < 1e-8, "t = {t}: {a} vs {b}");
        }
        // `autonomous: true` asks for neither (and is wrong here: ∂f/∂t is not 0).
        let (au, au_calls) = run(true, true);
        assert_eq!(au_calls, 0);
        assert_eq!(fd_count(&au.stats), 0);
    }

    #[test]
    fn dense_output_accuracy() {
        let p = rp::harmonic_oscillator();
        let sol = rodas(
            &p.system,
            p.t0,
            p.tf(),
            p.x0,
            &RodasOptions::with_tolerances(1e-8, 1e-10),
        )
        .unwrap();
        let dense = sol.dense.as_ref().unwrap();
        for (t, x) in sol.t.iter().zip(&sol.x) {
            assert!((dense.eval(*t).unwrap() - x).amax() < 1e-14);
        }
        let mut worst: f64 = 0.0;
        for s in dense.steps() {
            for f in [0.2, 0.5, 0.9] {
                let tt = s.t0() + f * s.h();
                worst = worst.max((s.eval(tt) - p.system.exact(tt)).amax());
            }
        }
        assert!(worst < 1e-5, "worst {worst:e}");
    }

    #[test]
    fn a_step_above_the_stack_limit_solves_a_linear_system_exactly() {
        // ẏ = J y, J = −diag(1, …, 40) plus 0.5 on the superdiagonal: `step` (heap
        // factorisation, N = 40 > STACK_LU_MAX) against the stages on the stack factors.
        const N: usize = 40;
        let jac = SMatrix::<f64, N, N>::from_fn(|i, j| {
            if i == j {
                -(i as f64 + 1.0)
            } else if i + 1 == j {
                0.5
            } else {
                0.0
            }
        });
        let sys = FnSystem {
            f: move |_t: f64, y: &SVector<f64, N>| jac * y,
            jac: move |_t: f64, _y: &SVector<f64, N>| jac,
        };
        let y0 = SVector::<f64, N>::repeat(1.0);
        let f0 = sys.rhs(0.0, &y0);
        let h = 0.1;
        let heap = step(&sys, 0.0, &y0, &f0, &jac, None, h).unwrap();
        let lu = Lu::factor(iteration_matrix(&jac, h)).unwrap();
        let stack = stages(&sys, 0.0, &y0, &f0, None, &lu, h);
        assert_eq!(heap.y_new, stack.y_new);
        assert_eq!(heap.err, stack.err);
        // And it is a fourth-order step: its local error against the exact exp(hJ)·y0
        // falls like h⁵.
        let local = |h: f64| {
            let s = step(&sys, 0.0, &y0, &f0, &jac, None, h).unwrap();
            (s.y_new - (jac * h).exp() * y0).amax()
        };
        let p = (local(0.01) / local(0.005)).log2();
        assert!((4.5..5.5).contains(&p), "local order + 1 = {p}");
    }

    #[test]
    fn errors_are_reported_with_context() {
        // J = diag(4, 8, …, 128) with h0 = 1: I/(γh) − J has a zero on the diagonal for
        // h = 1, 1/2, 1/4, 1/8, 1/16, so every retry is singular.
        let sing = FnSystem {
            f: |_t: f64, x: &SVector<f64, 6>| x * 0.0,
            jac: |_t: f64, _x: &SVector<f64, 6>| {
                SMatrix::<f64, 6, 6>::from_diagonal(&SVector::<f64, 6>::from([
                    4.0, 8.0, 16.0, 32.0, 64.0, 128.0,
                ]))
            },
        };
        let opts = RodasOptions {
            h0: Some(1.0),
            ..Default::default()
        };
        match rodas(&sing, 0.0, 10.0, SVector::<f64, 6>::repeat(1.0), &opts) {
            Err(SolveError::SingularMatrix { t, h }) => {
                assert_eq!(t, 0.0);
                assert_eq!(h, 1.0 / 16.0);
            }
            other => panic!("expected SingularMatrix, got {other:?}"),
        }
        let nan = FnSystem {
            f: |_t: f64, _y: &Vector1<f64>| Vector1::new(f64::NAN),
            jac: |_t: f64, _y: &Vector1<f64>| SMatrix::<f64, 1, 1>::zeros(),
        };
        assert!(matches!(
            rodas(&nan, 0.0, 1.0, Vector1::new(1.0), &RodasOptions::default()),
            Err(SolveError::NonFinite { steps: 0, .. })
        ));
        let p = rp::robertson();
        let capped = RodasOptions {
            max_steps: 10,
            ..Default::default()
        };
        assert!(matches!(
            rodas(&p.system, p.t0, p.tf(), p.x0, &capped),
            Err(SolveError::MaxSteps { steps: 10, .. })
        ));
        for o in [
            RodasOptions::with_tolerances(-1.0, 1e-9),
            RodasOptions {
                fac_max: 0.5,
                ..Default::default()
            },
            RodasOptions {
                max_step: Some(f64::INFINITY),
                ..Default::default()
            },
            RodasOptions {
                times: Some(vec![-1.0]),
                ..Default::default()
            },
        ] {
            let r = rodas(&p.system, 0.0, 1.0, p.x0, &o);
            assert!(
                matches!(r, Err(SolveError::InvalidInput { .. })),
                "{o:?}: {r:?}"
            );
        }
    }
}
