//! Forward trajectory sensitivities with the stiff solver: Rodas4 applied to the state and
//! its sensitivity equations together, every stage reusing the state's factorisation.
//!
//! # The method
//!
//! For `ẋ = f(t, x; p)` with `x(t₀)` given, the sensitivity `sₖ = ∂x/∂pₖ` of each parameter
//! obeys the forward variational equation
//!
//! ```text
//! ṡₖ = gₖ(t, x, sₖ) = f_x(t, x)·sₖ + ∂f/∂pₖ(t, x),      sₖ(t₀) = ∂x₀/∂pₖ.
//! ```
//!
//! The augmented system `z = (x, s₁, …, s_P)` has the block lower-triangular Jacobian
//!
//! ```text
//!          ⎡ J    0  ⋯  0 ⎤
//! ∂ż/∂z =  ⎢ H₁   J     0 ⎥ ,   Hₖ = ∂gₖ/∂x = f_xx[sₖ, ·] + f_xpₖ,
//!          ⎣ H_P  0     J ⎦
//! ```
//!
//! so the Rodas4 iteration matrix `I/(γh) − ∂ż/∂z` of the augmented system is block
//! triangular with `I/(γh) − J` on its diagonal: one LU factorisation per step serves the
//! state and every sensitivity (the *simultaneous corrector* of the sensitivity literature,
//! here exact, since a Rosenbrock method uses the Jacobian only through this matrix). Stage
//! `i` is, with the state's transformed stage `uᵢ` solved first (as in [`rodas`](super::rodas)),
//!
//! ```text
//! (I/(γh) − J) wᵢ,ₖ = gₖ(t + αᵢh, yᵢ, sₖ + Σⱼ<ᵢ aᵢⱼ wⱼ,ₖ) + Σⱼ<ᵢ (cᵢⱼ/h) wⱼ,ₖ + γᵢ h ∂gₖ/∂t + Hₖ uᵢ
//! ```
//!
//! with `Hₖ` at the step's start (where `J` is). This is Rodas4 on the augmented system with
//! its exact Jacobian, so the sensitivities are of order 4 like the state, and their
//! embedded error estimate is the augmented system's. The system supplies `gₖ` and the
//! products `Hₖ·v` and `∂gₖ/∂t` ([`SensitivitySystem`]); for a model these are one dual
//! and one hyper-dual pass of the generated right-hand side
//! ([`trajectory_sensitivity`](crate::hybrid::trajectory_sensitivity)).
//!
//! **Error control** (default on): the sensitivities enter the step's error norm scaled by
//! the parameter's magnitude, `|pₖ|·sₖ` (the change of `x` for a relative change of `pₖ`,
//! in the state's own units), with the state's tolerances, so they are as accurate as the
//! state. Off, the steps are the state's alone (the *staggered* choice of CVODES's
//! `errconS = false`) and the sensitivities' accuracy is whatever those steps give.

use nalgebra::{SMatrix, SVector};

use super::error::SolveError;
use super::rodas::*;
use super::start::{Start, StartOptions, start};
use super::step_control::{
    NonFiniteTrials, PredictiveController, all_finite, check_attempt, next_step,
};
use super::system::OdeSystem;
use super::{Stats, rodas::RodasOptions};
use crate::linalg::lu::{HeapLu, Solve};

/// An ODE with parameters whose forward sensitivities are wanted: besides `f` and `J`, the
/// sensitivity right-hand sides `gₖ = f_x·sₖ + ∂f/∂pₖ` and the products of their
/// Jacobians `∂gₖ/∂x` with a vector, exact.
pub trait SensitivitySystem<const N: usize>: OdeSystem<N> {
    /// Number of parameters `P`.
    fn parameters(&self) -> usize;
    /// `gₖ(t, x, s) = f_x(t, x)·s + ∂f/∂pₖ(t, x)`.
    fn sensitivity_rhs(
        &self,
        t: f64,
        x: &SVector<f64, N>,
        k: usize,
        s: &SVector<f64, N>,
    ) -> SVector<f64, N>;
    /// `(∂gₖ/∂x)(t, x, s)·v = f_xx[s, v] + f_xpₖ·v`.
    fn sensitivity_jacobian_product(
        &self,
        t: f64,
        x: &SVector<f64, N>,
        k: usize,
        s: &SVector<f64, N>,
        v: &SVector<f64, N>,
    ) -> SVector<f64, N>;
    /// The whole block `∂gₖ/∂x (t, x, s)`, if the system prefers to form it once per step
    /// (cheaper than six products for a small system). Default `None`: the products.
    fn sensitivity_jacobian(
        &self,
        t: f64,
        x: &SVector<f64, N>,
        k: usize,
        s: &SVector<f64, N>,
    ) -> Option<SMatrix<f64, N, N>> {
        let _ = (t, x, k, s);
        None
    }
    /// `∂gₖ/∂t (t, x, s)`, if known (`None`: a forward difference, one evaluation of `gₖ`).
    fn sensitivity_time_derivative(
        &self,
        t: f64,
        x: &SVector<f64, N>,
        k: usize,
        s: &SVector<f64, N>,
    ) -> Option<SVector<f64, N>> {
        let _ = (t, x, k, s);
        None
    }
}

/// Options of [`rodas_sensitivity`].
#[derive(Clone, Debug, PartialEq)]
pub struct RodasSensitivityOptions {
    /// The solver's options (tolerances, step limits, output `times`). Default
    /// [`RodasOptions::default`]. `dense_output` is not used: the solution holds the states
    /// and sensitivities at the output times.
    pub rodas: RodasOptions,
    /// The magnitude of each parameter, `|pₖ|`: sensitivity `k` is error-controlled as
    /// `scaleₖ·sₖ` with the state's tolerances. Default empty: 1 for every parameter (a
    /// zero entry is taken as 1, too).
    pub scales: Vec<f64>,
    /// Whether the sensitivities enter the error norm (see the [module docs](self)).
    /// Default `true`.
    pub error_control: bool,
}

impl Default for RodasSensitivityOptions {
    fn default() -> Self {
        Self {
            rodas: RodasOptions::default(),
            scales: Vec::new(),
            error_control: true,
        }
    }
}

/// The states and sensitivities at the output times.
#[derive(Clone, Debug)]
pub struct SensitivitySolution<const N: usize> {
    /// Output times.
    pub t: Vec<f64>,
    /// States at the output times.
    pub x: Vec<SVector<f64, N>>,
    /// `s[j][k] = ∂x/∂pₖ` at `t[j]`.
    pub s: Vec<Vec<SVector<f64, N>>>,
    /// Work counters (`rhs_evals` counts evaluations of `f`; each step also evaluates every
    /// `gₖ` six times and every `Hₖ·v` six times).
    pub stats: Stats,
}

/// One step of the augmented system: the state's and each sensitivity's Rodas stages.
struct AugmentedStep<const N: usize> {
    x: RodasStep<N>,
    s: Vec<RodasStep<N>>,
}

/// The point a step starts from, with what the stages need there.
struct StepStart<'a, const N: usize> {
    t: f64,
    y: &'a SVector<f64, N>,
    f0: &'a SVector<f64, N>,
    fx: Option<&'a SVector<f64, N>>,
    s: &'a [SVector<f64, N>],
    g0: &'a [SVector<f64, N>],
    gx: Option<&'a [SVector<f64, N>]>,
}

/// The six stages of the state and of every sensitivity with the factorised
/// `lu = I/(γh) − J` (see the module docs).
fn stages<S: SensitivitySystem<N>, const N: usize>(
    sys: &S,
    a: &StepStart<N>,
    lu: &impl Solve<N>,
    h: f64,
) -> AugmentedStep<N> {
    let t = a.t;
    let y = a.y;
    let x = stages_of(
        |_, tt, z: &SVector<f64, N>| sys.rhs(tt, z),
        a.f0,
        a.fx,
        y,
        None,
        lu,
        t,
        h,
    );
    let ys = stage_points(y, &x);
    let s = (0..a.s.len())
        .map(|k| {
            let hu: [SVector<f64, N>; 6] = match sys.sensitivity_jacobian(t, y, k, &a.s[k]) {
                Some(h) => core::array::from_fn(|i| h * stage_u(&x, i)),
                None => core::array::from_fn(|i| {
                    sys.sensitivity_jacobian_product(t, y, k, &a.s[k], &stage_u(&x, i))
                }),
            };
            stages_of(
                |i, tt, z: &SVector<f64, N>| sys.sensitivity_rhs(tt, &ys[i], k, z),
                &a.g0[k],
                a.gx.map(|g| &g[k]),
                &a.s[k],
                Some(&hu),
                lu,
                t,
                h,
            )
        })
        .collect();
    AugmentedStep { x, s }
}

/// Stage `i`'s transformed value `uᵢ` (`i = 5` is the error estimate `u₆`).
fn stage_u<const N: usize>(st: &RodasStep<N>, i: usize) -> SVector<f64, N> {
    if i < 5 { st.u[i] } else { st.err }
}

/// The arguments `yᵢ` of stages 1–6 of a state step.
fn stage_points<const N: usize>(y: &SVector<f64, N>, st: &RodasStep<N>) -> [SVector<f64, N>; 6] {
    let u = &st.u;
    let y5 = y + u[0] * A51 + u[1] * A52 + u[2] * A53 + u[3] * A54;
    [
        *y,
        y + u[0] * A21,
        y + u[0] * A31 + u[1] * A32,
        y + u[0] * A41 + u[1] * A42 + u[2] * A43,
        y5,
        y5 + u[4],
    ]
}

/// The Rodas4 stages of one block of the augmented system: `rhs(i, t, z)` is the block's
/// right-hand side at stage `i` (time `t`, block argument `z`), `extra[i]` what the blocks
/// below the diagonal add to stage `i` (`Hₖ·uᵢ`; none for the state).
#[allow(clippy::too_many_arguments)]
fn stages_of<F, const N: usize>(
    rhs: F,
    f0: &SVector<f64, N>,
    fx: Option<&SVector<f64, N>>,
    y: &SVector<f64, N>,
    extra: Option<&[SVector<f64, N>; 6]>,
    lu: &impl Solve<N>,
    t: f64,
    h: f64,
) -> RodasStep<N>
where
    F: Fn(usize, f64, &SVector<f64, N>) -> SVector<f64, N>,
{
    let hfx = |d: f64| -> SVector<f64, N> { fx.map_or_else(SVector::zeros, |fx| fx * (h * d)) };
    let add = |i: usize, v: SVector<f64, N>| match extra {
        Some(e) => v + e[i],
        _ => v,
    };
    let u1 = lu.solve(&add(0, f0 + hfx(D1)));
    let f2 = rhs(1, t + C2 * h, &(y + u1 * A21));
    let u2 = lu.solve(&add(1, f2 + hfx(D2) + u1 * (C21 / h)));
    let f3 = rhs(2, t + C3 * h, &(y + u1 * A31 + u2 * A32));
    let u3 = lu.solve(&add(2, f3 + hfx(D3) + (u1 * C31 + u2 * C32) / h));
    let f4 = rhs(3, t + C4 * h, &(y + u1 * A41 + u2 * A42 + u3 * A43));
    let u4 = lu.solve(&add(3, f4 + hfx(D4) + (u1 * C41 + u2 * C42 + u3 * C43) / h));
    let y5 = y + u1 * A51 + u2 * A52 + u3 * A53 + u4 * A54;
    let f5 = rhs(4, t + h, &y5);
    let u5 = lu.solve(&add(
        4,
        f5 + (u1 * C51 + u2 * C52 + u3 * C53 + u4 * C54) / h,
    ));
    let y6 = y5 + u5;
    let f6 = rhs(5, t + h, &y6);
    let u6 = lu.solve(&add(
        5,
        f6 + (u1 * C61 + u2 * C62 + u3 * C63 + u4 * C64 + u5 * C65) / h,
    ));
    RodasStep {
        y_new: y6 + u6,
        err: u6,
        u: [u1, u2, u3, u4, u5],
    }
}

/// Factorise `I/(γh) − J` and run the stages; `None` if the matrix is singular.
fn attempt<S: SensitivitySystem<N>, const N: usize>(
    sys: &S,
    a: &StepStart<N>,
    jac: &SMatrix<f64, N, N>,
    h: f64,
) -> Option<AugmentedStep<N>> {
    if const { N <= STACK_LU_MAX } {
        let lu = Lu::factor(iteration_matrix(jac, h))?;
        Some(stages(sys, a, &lu, h))
    } else {
        let lu = HeapLu::<N>::factor_shifted(jac, 1.0 / (GAMMA * h))?;
        Some(stages(sys, a, &lu, h))
    }
}

/// The continuous output of a Rodas step at `θ = (t − t₀)/h` (the `d`-coefficients of RODAS).
fn interpolate<const N: usize>(y: &SVector<f64, N>, st: &RodasStep<N>, th: f64) -> SVector<f64, N> {
    let u = &st.u;
    let r3 = u[0] * DD21 + u[1] * DD22 + u[2] * DD23 + u[3] * DD24 + u[4] * DD25;
    let r4 = u[0] * DD31 + u[1] * DD32 + u[2] * DD33 + u[3] * DD34 + u[4] * DD35;
    y * (1.0 - th) + (st.y_new + (r3 + r4 * th) * (1.0 - th)) * th
}

/// Hairer's RMS norm over the state and (with error control) the scaled sensitivities.
fn error_norm<const N: usize>(
    step: &AugmentedStep<N>,
    y: &SVector<f64, N>,
    s: &[SVector<f64, N>],
    scales: &[f64],
    opts: &RodasSensitivityOptions,
) -> f64 {
    let (rtol, atol) = (opts.rodas.rtol, opts.rodas.atol);
    let mut sum = 0.0;
    let mut count = 0usize;
    let mut add = |e: &SVector<f64, N>, a: &SVector<f64, N>, b: &SVector<f64, N>, c: f64| {
        for i in 0..N {
            let sk = atol + rtol * (c * a[i]).abs().max((c * b[i]).abs());
            let r = c * e[i] / sk;
            sum += r * r;
            count += 1;
        }
    };
    add(&step.x.err, y, &step.x.y_new, 1.0);
    if opts.error_control {
        for (k, sk) in step.s.iter().enumerate() {
            add(&sk.err, &s[k], &sk.y_new, scales[k]);
        }
    }
    if count == 0 {
        0.0
    } else {
        (sum / count as f64).sqrt()
    }
}

/// The sensitivities' right-hand sides and (unless autonomous) their time derivatives at
/// `(t, y, s)`; counts the evaluations of `f` a forward difference would need.
fn sensitivity_terms<S: SensitivitySystem<N>, const N: usize>(
    sys: &S,
    t: f64,
    y: &SVector<f64, N>,
    s: &[SVector<f64, N>],
    autonomous: bool,
) -> (Vec<SVector<f64, N>>, Option<Vec<SVector<f64, N>>>) {
    let g: Vec<_> = (0..s.len())
        .map(|k| sys.sensitivity_rhs(t, y, k, &s[k]))
        .collect();
    if autonomous {
        return (g, None);
    }
    let delt = (f64::EPSILON * 1e-5_f64.max(t.abs())).sqrt();
    let gx = (0..s.len())
        .map(|k| {
            sys.sensitivity_time_derivative(t, y, k, &s[k])
                .unwrap_or_else(|| (sys.sensitivity_rhs(t + delt, y, k, &s[k]) - g[k]) / delt)
        })
        .collect();
    (g, Some(gx))
}

/// Integrate `ẋ = f(t, x)` and the forward sensitivities `ṡₖ = f_x·sₖ + ∂f/∂pₖ` from
/// `(x0, s0)` at `t0` to `tf` with Rodas4 on the augmented system (see the module docs).
///
/// # Errors
/// As [`rodas`]; also [`SolveError::InvalidInput`] when `s0` does not
/// hold one vector per parameter or `scales` has the wrong length, and
/// [`SolveError::NonFinite`] when a sensitivity becomes non-finite.
pub fn rodas_sensitivity<S: SensitivitySystem<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    s0: Vec<SVector<f64, N>>,
    opts: &RodasSensitivityOptions,
) -> Result<SensitivitySolution<N>, SolveError> {
    let np = sys.parameters();
    if s0.len() != np {
        return Err(SolveError::InvalidInput {
            what: format!("{} initial sensitivities for {np} parameters", s0.len()),
        });
    }
    if !(opts.scales.is_empty() || opts.scales.len() == np) {
        return Err(SolveError::InvalidInput {
            what: format!(
                "{} sensitivity scales for {np} parameters",
                opts.scales.len()
            ),
        });
    }
    if s0.iter().any(|s| !all_finite(s)) {
        return Err(SolveError::InvalidInput {
            what: "an initial sensitivity is not finite".into(),
        });
    }
    let scales: Vec<f64> = (0..np)
        .map(|k| match opts.scales.get(k) {
            Some(&c) if c.is_finite() && c != 0.0 => c.abs(),
            _ => 1.0,
        })
        .collect();
    let ro = &opts.rodas;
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
            rtol: ro.rtol,
            atol: ro.atol,
            max_steps: ro.max_steps,
            max_step: ro.max_step,
            h0: ro.h0,
            times: ro.times.as_deref(),
            order: 4.0,
        },
    )?;
    let mut control = PredictiveController::new(ro.safety, ro.fac_min, ro.fac_max, ro.predictive);
    let (mut reject, mut last) = (false, false);
    let mut singular_tries = 0usize;
    let mut nonfinite = NonFiniteTrials::default();

    let (mut t, mut y, mut s) = (t0, x0, s0);
    let mut out = SensitivitySolution {
        t: Vec::new(),
        x: Vec::new(),
        s: Vec::new(),
        stats: Stats::default(),
    };
    let times = ro.times.as_deref();
    let mut next_out = 0usize;
    match times {
        None => {
            out.t.push(t0);
            out.x.push(x0);
            out.s.push(s.clone());
        }
        Some(ts) => {
            while next_out < ts.len() && ts[next_out] == t0 {
                out.t.push(t0);
                out.x.push(x0);
                out.s.push(s.clone());
                next_out += 1;
            }
        }
    }
    let mut jac = SMatrix::<f64, N, N>::zeros();
    let mut fx: Option<SVector<f64, N>> = None;
    let (mut g0, mut gx) = (Vec::new(), None);
    let mut need_jacobian = true;

    loop {
        if need_jacobian {
            jac = sys.jacobian(t, &y);
            stats.jacobian_evals += 1;
            if !ro.autonomous {
                fx = Some(match sys.time_derivative(t, &y) {
                    Some(exact) => exact,
                    None => {
                        let delt = (f64::EPSILON * 1e-5_f64.max(t.abs())).sqrt();
                        stats.rhs_evals += 1;
                        (sys.rhs(t + delt, &y) - f0) / delt
                    }
                });
            }
            (g0, gx) = sensitivity_terms(sys, t, &y, &s, ro.autonomous);
            need_jacobian = false;
        }
        check_attempt(&stats, ro.max_steps, t, h)?;
        if (t + 1.0001 * h - tf) * dir >= 0.0 {
            h = tf - t;
            last = true;
        }
        let t_new = if last { tf } else { t + h };

        stats.lu_decompositions += 1;
        let here = StepStart {
            t,
            y: &y,
            f0: &f0,
            fx: fx.as_ref(),
            s: &s,
            g0: &g0,
            gx: gx.as_deref(),
        };
        let Some(trial) = attempt(sys, &here, &jac, h) else {
            singular_tries += 1;
            if singular_tries >= 5 {
                return Err(SolveError::SingularMatrix { t, h: h.abs() });
            }
            stats.rejected += 1;
            h *= 0.5;
            (reject, last) = (true, false);
            continue;
        };
        singular_tries = 0;
        stats.rhs_evals += 5;
        let err = error_norm(&trial, &y, &s, &scales, opts);
        let finite = all_finite(&trial.x.y_new) && trial.s.iter().all(|v| all_finite(&v.y_new));
        if !err.is_finite() || !finite {
            nonfinite.count(t, stats.steps)?;
            stats.rejected += 1;
            h *= 0.1;
            (reject, last) = (true, false);
            continue;
        }
        if err > 1.0 {
            h = control.rejected(err, h);
            (reject, last) = (true, false);
            stats.rejected += 1;
            continue;
        }
        stats.steps += 1;
        let h_new = control.accepted(err, h, stats.steps);
        let f_new = sys.rhs(t_new, &trial.x.y_new);
        stats.rhs_evals += 1;
        if !all_finite(&f_new) {
            return Err(SolveError::NonFinite {
                t: t_new,
                steps: stats.steps,
            });
        }
        let s_new: Vec<SVector<f64, N>> = trial.s.iter().map(|v| v.y_new).collect();
        match times {
            None => {
                out.t.push(t_new);
                out.x.push(trial.x.y_new);
                out.s.push(s_new.clone());
            }
            Some(ts) => {
                while next_out < ts.len() && (ts[next_out] - t_new) * dir <= 0.0 {
                    let tk = ts[next_out];
                    if tk == t_new {
                        out.x.push(trial.x.y_new);
                        out.s.push(s_new.clone());
                    } else {
                        let th = (tk - t) / h;
                        out.x.push(interpolate(&y, &trial.x, th));
                        out.s.push(
                            trial
                                .s
                                .iter()
                                .zip(&s)
                                .map(|(v, sk)| interpolate(sk, v, th))
                                .collect(),
                        );
                    }
                    out.t.push(tk);
                    next_out += 1;
                }
            }
        }
        y = trial.x.y_new;
        s = s_new;
        f0 = f_new;
        t = t_new;
        need_jacobian = true;
        if last {
            break;
        }
        h = next_step(h_new, h, hmax, dir, reject);
        reject = false;
    }
    stats.points = out.t.len();
    out.stats = stats;
    Ok(out)
}

#[cfg(test)]
mod tests;
