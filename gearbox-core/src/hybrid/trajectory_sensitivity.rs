//! Trajectory sensitivities `∂x(t)/∂p` of a model driven by input signals: the forward
//! variational equations with the exact `∂f/∂x` and `∂f/∂p` of the generated right-hand
//! side, solved with the stiff solver together with the state
//! ([`rodas_sensitivity`](crate::ode::rodas_sensitivity)), and the sensitivities of outputs
//! and of the smooth step metrics built on them.
//!
//! # The derivatives (no finite differences)
//!
//! For parameter `k` (the model's parameter `j = params[k]`), with `s = ∂x/∂pⱼ`:
//!
//! * `gₖ = f_x·s + ∂f/∂pⱼ`: one `Dual64` pass, `x + ε s`, `pⱼ + ε`;
//! * `(∂gₖ/∂x)·v = f_xx[s, v] + f_xpⱼ·v`: one `HyperDual64` pass, `x + ε₁ s + ε₂ v`,
//!   `pⱼ + ε₁`, read from the `ε₁ε₂` part;
//! * `∂gₖ/∂t = (f_xu[s] + f_pⱼu)·u̇`: one `HyperDual64` pass, `x + ε₁ s`, `pⱼ + ε₁`,
//!   `u + ε₂ u̇(t)`.
//!
//! Across an input's breakpoint (a step in a signal at a fixed time) the state and its
//! sensitivity are continuous, since the time does not depend on `p`: each piece between
//! breakpoints is one solver run, started from where the last ended. A model with
//! switching elements is refused: across an event whose time depends on `p` the
//! sensitivity jumps (the saltation matrix), which is not implemented.
//!
//! # Step metrics
//!
//! Where a metric is a smooth function of the trajectory its derivative follows from `s`:
//! the steady value `y_ss = h(x_eq)` from `∂x_eq/∂p = −f_x⁻¹ f_p`; a local maximum
//! `y(t*)`, where `ẏ(t*) = 0`, by the envelope theorem `dy*/dp = ∂y/∂p (t*)`, its time by
//! the implicit function theorem `dt*/dp = −(dẏ/dp)/ÿ` at `t*`; the overshoot and the peak
//! spacing (the period) by the chain rule. `dẏ/dp` is the `ε₁ε₂` part of `h` at
//! `x + ε₁ s + ε₂ f + ε₁ε₂ g` (`ẏ = h_x·f`, and `f` itself moves with `p` by `g`).

use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use num_dual::{Dual64, HyperDual64};

use super::signal_plant::{MAX_INPUTS, SignalPlant};
use super::simulate::SimError;
use crate::Model;
use crate::model::SwitchMode;
use crate::ode::Stats;
use crate::ode::rodas_sensitivity::{
    RodasSensitivityOptions, SensitivitySystem, rodas_sensitivity,
};
use crate::ode::system::OdeSystem;
use crate::signal::Signal;

/// A model with parameters and input signals, as a [`SensitivitySystem`] for the
/// parameters `params` (indices into the model's parameters).
pub struct SensitivityPlant<'a, M> {
    /// The model with its parameters and signals.
    pub plant: SignalPlant<'a, M>,
    /// The parameters whose sensitivities are integrated (indices in declaration order).
    pub params: &'a [usize],
    /// Per fitted parameter, the parameter vector lifted with that one seeded (`ε`, `ε₁`):
    /// built once, since the passes run a dozen times per step and parameter.
    dual_p: Vec<Vec<Dual64>>,
    hyper_p: Vec<Vec<HyperDual64>>,
}

impl<'a, M> SensitivityPlant<'a, M> {
    /// The plant for the parameters `params` (indices, each below `plant.p.len()`).
    pub fn new(plant: SignalPlant<'a, M>, params: &'a [usize]) -> Self {
        let p = plant.p;
        let dual_p = params
            .iter()
            .map(|&j| seeded(p, j, Dual64::new(p[j], 1.0)))
            .collect();
        let hyper_p = params
            .iter()
            .map(|&j| seeded(p, j, HyperDual64::new(p[j], 1.0, 0.0, 0.0)))
            .collect();
        Self {
            plant,
            params,
            dual_p,
            hyper_p,
        }
    }
}

impl<'a, M> SensitivityPlant<'a, M> {
    /// The plant of a model without switching elements (its one mode).
    pub fn smooth(model: &'a M, p: &'a [f64], inputs: &'a [Signal], params: &'a [usize]) -> Self {
        Self::new(
            SignalPlant {
                model,
                p,
                inputs,
                mode: SwitchMode::new(0),
            },
            params,
        )
    }
}

/// Up to this many states the block `∂gₖ/∂x` is formed once per step (one hyper-dual pass
/// per state) and multiplied with each of the six stage vectors; above, each product is
/// one pass.
const DENSE_BLOCK_MAX: usize = 5;

impl<M: Model<N>, const N: usize> OdeSystem<N> for SensitivityPlant<'_, M> {
    #[inline]
    fn rhs(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        self.plant.rhs(t, x)
    }
    fn jacobian(&self, t: f64, x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        self.plant.jacobian(t, x)
    }
    fn time_derivative(&self, t: f64, x: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        self.plant.time_derivative(t, x)
    }
}

/// `p` with parameter `j` seeded by `seed` and the others constant.
fn seeded<D: Copy + From<f64>>(p: &[f64], j: usize, seed: D) -> Vec<D> {
    p.iter()
        .enumerate()
        .map(|(i, &v)| if i == j { seed } else { D::from(v) })
        .collect()
}

/// The inputs lifted to `D` on the stack.
fn lifted<D: Copy + From<f64>>(u: &[f64]) -> [D; MAX_INPUTS] {
    let mut out = [D::from(0.0); MAX_INPUTS];
    for (o, &v) in out.iter_mut().zip(u) {
        *o = D::from(v);
    }
    out
}

/// `f` on hyper-duals at `x + ε₁ s + ε₂ v` with parameter `k` seeded in `ε₁`.
fn hyper_pass<M: Model<N>, const N: usize>(
    this: &SensitivityPlant<'_, M>,
    t: f64,
    x: &SVector<f64, N>,
    k: usize,
    s: &SVector<f64, N>,
    v: &SVector<f64, N>,
) -> [HyperDual64; N] {
    let (u, n) = this.plant.u(t);
    let ud = lifted::<HyperDual64>(&u[..n]);
    let xd: [HyperDual64; N] = core::array::from_fn(|i| HyperDual64::new(x[i], s[i], v[i], 0.0));
    this.plant
        .model
        .rhs_in(&this.hyper_p[k], &xd, &ud[..n], &this.plant.mode)
}

impl<M: Model<N>, const N: usize> SensitivitySystem<N> for SensitivityPlant<'_, M> {
    fn parameters(&self) -> usize {
        self.params.len()
    }

    fn sensitivity_rhs(
        &self,
        t: f64,
        x: &SVector<f64, N>,
        k: usize,
        s: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let (u, n) = self.plant.u(t);
        let ud = lifted::<Dual64>(&u[..n]);
        let xd: [Dual64; N] = core::array::from_fn(|i| Dual64::new(x[i], s[i]));
        let f = self
            .plant
            .model
            .rhs_in(&self.dual_p[k], &xd, &ud[..n], &self.plant.mode);
        SVector::from(core::array::from_fn::<f64, N, _>(|i| f[i].eps))
    }

    fn sensitivity_jacobian_product(
        &self,
        t: f64,
        x: &SVector<f64, N>,
        k: usize,
        s: &SVector<f64, N>,
        v: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        let f = hyper_pass(self, t, x, k, s, v);
        SVector::from(core::array::from_fn::<f64, N, _>(|i| f[i].eps1eps2))
    }

    fn sensitivity_jacobian(
        &self,
        t: f64,
        x: &SVector<f64, N>,
        k: usize,
        s: &SVector<f64, N>,
    ) -> Option<SMatrix<f64, N, N>> {
        if N > DENSE_BLOCK_MAX {
            return None;
        }
        let mut h = SMatrix::<f64, N, N>::zeros();
        for c in 0..N {
            let mut e = SVector::<f64, N>::zeros();
            e[c] = 1.0;
            let f = hyper_pass(self, t, x, k, s, &e);
            for r in 0..N {
                h[(r, c)] = f[r].eps1eps2;
            }
        }
        Some(h)
    }

    fn sensitivity_time_derivative(
        &self,
        t: f64,
        x: &SVector<f64, N>,
        k: usize,
        s: &SVector<f64, N>,
    ) -> Option<SVector<f64, N>> {
        if self.plant.inputs.iter().all(Signal::is_constant) {
            return Some(SVector::zeros());
        }
        let n = self.plant.inputs.len().min(MAX_INPUTS);
        let xd: [HyperDual64; N] = core::array::from_fn(|i| HyperDual64::new(x[i], s[i], 0.0, 0.0));
        let ud: Vec<HyperDual64> = self.plant.inputs[..n]
            .iter()
            .map(|sig| {
                let (v, d) = sig.value_and_derivative(t);
                HyperDual64::new(v, 0.0, d, 0.0)
            })
            .collect();
        let f = self
            .plant
            .model
            .rhs_in(&self.hyper_p[k], &xd, &ud, &self.plant.mode);
        Some(SVector::from(core::array::from_fn::<f64, N, _>(|i| {
            f[i].eps1eps2
        })))
    }
}

/// A simulation with the sensitivities of its states to some parameters.
#[derive(Clone, Debug)]
pub struct SensitivityTrajectory<const N: usize> {
    /// The parameters (indices in declaration order), in the order of [`s`](Self::s)'s
    /// inner vectors.
    pub params: Vec<usize>,
    /// Output times.
    pub t: Vec<f64>,
    /// States.
    pub x: Vec<SVector<f64, N>>,
    /// `s[j][k] = ∂x/∂p_{params[k]}` at `t[j]`.
    pub s: Vec<Vec<SVector<f64, N>>>,
    /// Work counters over every piece.
    pub stats: Stats,
}

/// Simulate `model` from `x0` at `t0` to `tf` with one signal per input, with the
/// sensitivities of the state to the parameters `params` (indices), from `s0` (`None`:
/// zero, an initial state that does not depend on the parameters). Output at
/// `opts.rodas.times` if given, else at every step.
///
/// # Errors
/// [`SimError::InvalidInput`] for a model with switching elements (see the module docs), a
/// wrong number of signals, a parameter index out of range, or a bad span;
/// [`SimError::Solve`] when the solver fails.
#[allow(clippy::too_many_arguments)]
pub fn simulate_sensitivity<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    inputs: &[Signal],
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    s0: Option<Vec<SVector<f64, N>>>,
    params: &[usize],
    opts: &RodasSensitivityOptions,
) -> Result<SensitivityTrajectory<N>, SimError> {
    let invalid = |what: String| SimError::InvalidInput { what };
    if !M::SWITCHES.is_empty() {
        return Err(invalid(format!(
            "trajectory sensitivities of {} / {}: its switching elements ({}) make the \
             sensitivities jump at events, which is not implemented",
            M::TRAIN,
            M::VARIANT,
            M::SWITCHES
                .iter()
                .map(|w| w.name)
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    if inputs.len() != M::INPUTS.len() || inputs.len() > MAX_INPUTS {
        return Err(invalid(format!(
            "{} signals for the {} inputs of {} / {}",
            inputs.len(),
            M::INPUTS.len(),
            M::TRAIN,
            M::VARIANT
        )));
    }
    if let Some(&j) = params.iter().find(|&&j| j >= p.len()) {
        return Err(invalid(format!(
            "parameter index {j} of {} parameters",
            p.len()
        )));
    }
    if !(t0.is_finite() && tf.is_finite() && tf > t0) {
        return Err(invalid(format!(
            "time span [{t0}, {tf}] must be finite with t0 < tf"
        )));
    }
    let mut breaks: Vec<f64> = inputs.iter().flat_map(|s| s.breakpoints(t0, tf)).collect();
    breaks.retain(|&b| b > t0 && b < tf);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    breaks.push(tf);
    let sys = SensitivityPlant::smooth(model, p, inputs, params);
    let mut out = SensitivityTrajectory {
        params: params.to_vec(),
        t: Vec::new(),
        x: Vec::new(),
        s: Vec::new(),
        stats: Stats::default(),
    };
    let (mut t, mut x, mut s) = (
        t0,
        x0,
        s0.unwrap_or_else(|| vec![SVector::zeros(); params.len()]),
    );
    for (piece, &end) in breaks.iter().enumerate() {
        // This piece's output times: those requested in (t, end] ([t0, end] for the
        // first), and `end` itself, where the next piece starts.
        let (times, end_requested) = match &opts.rodas.times {
            None => (None, true),
            Some(ts) => {
                let mut v: Vec<f64> = ts
                    .iter()
                    .copied()
                    .filter(|&tk| (tk > t || (piece == 0 && tk == t)) && tk <= end)
                    .collect();
                let requested = v.last() == Some(&end);
                if !requested {
                    v.push(end);
                }
                (Some(v), requested)
            }
        };
        let mut o = opts.clone();
        o.rodas.times = times;
        let mut sol = rodas_sensitivity(&sys, t, end, x, s, &o)?;
        super::simulate::add_stats(&mut out.stats, &sol.stats);
        let (Some(&x_end), Some(s_end)) = (sol.x.last(), sol.s.last().cloned()) else {
            return Err(invalid(format!("no solution at the end of [{t}, {end}]")));
        };
        if !end_requested {
            sol.t.pop();
            sol.x.pop();
            sol.s.pop();
        }
        // Without requested times every piece starts with its start point, the last
        // piece's end.
        let skip = usize::from(piece > 0 && opts.rodas.times.is_none());
        out.t.extend(sol.t.iter().skip(skip));
        out.x.extend(sol.x.iter().skip(skip));
        out.s.extend(sol.s.into_iter().skip(skip));
        (t, x, s) = (end, x_end, s_end);
    }
    out.stats.points = out.t.len();
    Ok(out)
}

/// Output `index` and its sensitivities `dy/dpₖ = h_x·sₖ + ∂h/∂pₖ` at a state `x` with
/// sensitivities `s` (one `Dual64` pass per parameter).
pub fn output_sensitivity<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    params: &[usize],
    index: usize,
    x: &SVector<f64, N>,
    s: &[SVector<f64, N>],
) -> (f64, Vec<f64>) {
    let y = model.output(index, p, &x.data.0[0]);
    let dy = params
        .iter()
        .zip(s)
        .map(|(&j, sk)| {
            let pd = seeded(p, j, Dual64::new(p[j], 1.0));
            let xd: [Dual64; N] = core::array::from_fn(|i| Dual64::new(x[i], sk[i]));
            model.output(index, &pd, &xd).eps
        })
        .collect();
    (y, dy)
}

/// An output at one instant with what the step metrics' sensitivities need there.
#[derive(Clone, Debug, PartialEq)]
pub struct PointSensitivity {
    /// `y`.
    pub y: f64,
    /// `dy/dpₖ`.
    pub dy: Vec<f64>,
    /// `ẏ = h_x·f`.
    pub ydot: f64,
    /// `dẏ/dpₖ`, along the trajectory (see the module docs).
    pub dydot: Vec<f64>,
    /// `ÿ = h_xx[f, f] + h_x·(f_x·f + ∂f/∂t)`.
    pub yddot: f64,
}

/// [`PointSensitivity`] of output `index` at `(t, x)` with sensitivities `s`, the inputs
/// given as signals.
#[allow(clippy::too_many_arguments)]
pub fn point_sensitivity<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    inputs: &[Signal],
    params: &[usize],
    index: usize,
    t: f64,
    x: &SVector<f64, N>,
    s: &[SVector<f64, N>],
) -> PointSensitivity {
    let plant = SensitivityPlant::smooth(model, p, inputs, params);
    let f = plant.rhs(t, x);
    let (y, dy) = output_sensitivity(model, p, params, index, x, s);
    let yd = {
        let xd: [Dual64; N] = core::array::from_fn(|i| Dual64::new(x[i], f[i]));
        let pd: Vec<Dual64> = p.iter().map(|&v| Dual64::from(v)).collect();
        model.output(index, &pd, &xd).eps
    };
    let dydot = (0..params.len())
        .map(|k| {
            let g = plant.sensitivity_rhs(t, x, k, &s[k]);
            let j = params[k];
            let pd = seeded(p, j, HyperDual64::new(p[j], 1.0, 0.0, 0.0));
            let xd: [HyperDual64; N] =
                core::array::from_fn(|i| HyperDual64::new(x[i], s[k][i], f[i], g[i]));
            model.output(index, &pd, &xd).eps1eps2
        })
        .collect();
    let ft = plant.time_derivative(t, x).unwrap_or_else(SVector::zeros);
    let accel = plant.jacobian(t, x) * f + ft;
    let ydd = {
        let xd: [HyperDual64; N] =
            core::array::from_fn(|i| HyperDual64::new(x[i], f[i], f[i], accel[i]));
        let pd: Vec<HyperDual64> = p.iter().map(|&v| HyperDual64::from(v)).collect();
        model.output(index, &pd, &xd).eps1eps2
    };
    PointSensitivity {
        y,
        dy,
        ydot: yd,
        dydot,
        yddot: ydd,
    }
}

/// The sensitivities of the smooth step metrics of one output, per parameter (see the
/// module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct MetricSensitivity {
    /// `d y_ss/dpₖ`, the steady value at the final inputs' equilibrium.
    pub steady_state: Vec<f64>,
    /// `d y_max/dpₖ` of the largest maximum (envelope theorem).
    pub max: Vec<f64>,
    /// `d t_max/dpₖ` (implicit function theorem at `ẏ = 0`).
    pub t_max: Vec<f64>,
    /// `d(y_max − y_ss)/dpₖ`.
    pub overshoot: Vec<f64>,
    /// `d T/dpₖ` of the mean spacing of the maxima, `(t_last − t_first)/(n − 1)` (NaN
    /// below two maxima). Not of their median spacing, the step metrics' `period`: that
    /// one is not differentiable, it changes pair where two spacings cross.
    pub mean_period: Vec<f64>,
}

/// The steady state's sensitivities `∂x_eq/∂pₖ = −f_x⁻¹ ∂f/∂pₖ` at an equilibrium `x_eq` of
/// constant inputs `u`; `None` if `f_x` is singular there.
pub fn equilibrium_sensitivity<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    params: &[usize],
    x_eq: &SVector<f64, N>,
) -> Option<Vec<SVector<f64, N>>> {
    let signals: Vec<Signal> = u.iter().map(|&v| Signal::Constant(v)).collect();
    let plant = SensitivityPlant::smooth(model, p, &signals, params);
    let a = plant.jacobian(0.0, x_eq);
    let lu = DMatrix::from_column_slice(N, N, a.as_slice()).lu();
    (0..params.len())
        .map(|k| {
            let fp = plant.sensitivity_rhs(0.0, x_eq, k, &SVector::zeros());
            let d = lu.solve(&DVector::from_iterator(N, fp.iter().map(|v| -v)))?;
            Some(SVector::from_iterator(d.iter().copied()))
        })
        .collect()
}

/// The metric sensitivities from the maxima's [`PointSensitivity`] (in time order, the
/// largest at `largest`) and the steady value's.
pub fn metric_sensitivity(
    maxima: &[(f64, PointSensitivity)],
    largest: usize,
    steady_state: Vec<f64>,
) -> MetricSensitivity {
    let np = steady_state.len();
    let nan = vec![f64::NAN; np];
    let dt = |m: &PointSensitivity| -> Vec<f64> { m.dydot.iter().map(|d| -d / m.yddot).collect() };
    let (max, t_max) = match maxima.get(largest) {
        Some((_, m)) => (m.dy.clone(), dt(m)),
        None => (nan.clone(), nan.clone()),
    };
    let overshoot = max.iter().zip(&steady_state).map(|(a, b)| a - b).collect();
    // The mean spacing `(t_last − t_first)/(n − 1)`, smooth while the maxima persist; the
    // median spacing is not (it changes pair where two spacings cross).
    let period = match (maxima.first(), maxima.last()) {
        (Some((_, a)), Some((_, b))) if maxima.len() >= 2 => {
            let (da, db) = (dt(a), dt(b));
            let n = (maxima.len() - 1) as f64;
            db.iter().zip(&da).map(|(x, y)| (x - y) / n).collect()
        }
        _ => nan,
    };
    MetricSensitivity {
        steady_state,
        max,
        t_max,
        overshoot,
        mean_period: period,
    }
}
