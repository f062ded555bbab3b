//! What one sample of a Monte Carlo study computes: the step run from rest with its step
//! metrics, the equilibrium at the operating point and the damped modes of the
//! linearisation there.
//!
//! **The step run** is `gearbox simulate`'s (and, for the tiltrotor, the report's): the inputs
//! [`StepSpec::step`] from rest at `t = 0`, [`ode45`](fn@crate::ode45) with MATLAB's
//! defaults (`Refine = 4`) on `[0, t_end]`, or another solver ([`StepSpec::method`]); a model
//! with switching elements runs through [`simulate`](fn@crate::simulate) with the same solver
//! (the events located, each segment a fresh run). The output is
//! [`StepSpec::output`] at every output point.
//!
//! **Its metrics** ([`STEP_QUANTITIES`]): `steady_state` is the output at the equilibrium of
//! the step's inputs (Newton from the run's final state); `rise_time`, `settling_time`,
//! `overshoot` (%), `peak` and `peak_time` are [`stepinfo`](fn@crate::stepinfo)'s against it
//! (MATLAB's definitions, 10–90 % rise, 2 % settling); `period` is the report's
//! `compute_metrics` period (the mean spacing of the `findpeaks` maxima on the output grid).
//! A metric that does not exist for a run (no second peak, a step of zero size) is NaN.
//!
//! **The operating point**: the equilibrium at the inputs [`StepSpec::at`] (Newton from rest,
//! as `gearbox linearize`; the step's equilibrium when the inputs are the same), one value per
//! state, and the damped modes from the eigenvalues of `A = ∂f/∂x` there, one per real pole
//! and per conjugate pair, by increasing `ωn` (`wn = |p|`, `zeta = −Re p/|p|`, as `gearbox
//! sweep`). A model with switching elements is linearised in the mode its equilibrium is in
//! ([`StepSpec::mode`] fixes phases), on that mode's own states: a mode with stuck elements
//! has fewer poles, and the rest of the row is NaN.

use nalgebra::{DMatrix, SVector};
use thiserror::Error;

use crate::equilibrium::{EquilibriumOptions, equilibrium};
use crate::error::AnalysisError;
use crate::hybrid::{Method, SimError, SimOptions, simulate};
use crate::linalg::eigenvalues::eigenvalues;
use crate::linear::linearize_mode::linearize_mode;
use crate::linear::modal::damped_modes;
use crate::model::Model;
use crate::model::derivatives::jacobian_x;
use crate::model::params::{ParamError, ParamSet};
use crate::ode::Solution;
use crate::ode::SolveError;
use crate::ode::dopri5::dopri5;
#[cfg(doc)]
use crate::ode::ode45::Ode45Options;
use crate::ode::ode45::{ode45, ode45_reusing};
use crate::ode::rodas::rodas;
use crate::ode::system::Plant;
use crate::operating_point::equilibrium_point::equilibrium_point_from;
use crate::operating_point::{ModeRequest, equilibrium_point};
use crate::signal::Signal;
use crate::step_metrics::StepInfoOptions;
use crate::step_metrics::check_samples;
use crate::step_metrics::report::peak_period;
use crate::step_metrics::stepinfo::stepinfo_checked;

/// The step metrics of a sample, in the order of its row (see the module documentation).
pub const STEP_QUANTITIES: [&str; 7] = [
    "steady_state",
    "rise_time",
    "settling_time",
    "overshoot",
    "peak",
    "peak_time",
    "period",
];

/// What each sample runs.
#[derive(Clone, Debug, PartialEq)]
pub struct StepSpec {
    /// The inputs of the step from rest (one per declared input).
    pub step: Vec<f64>,
    /// The inputs of the operating point (one per declared input).
    pub at: Vec<f64>,
    /// End of the run (s).
    pub t_end: f64,
    /// The output whose step metrics are computed.
    pub output: usize,
    /// The solver and its options. The report's: `Method::Ode45(Ode45Options::matlab())`
    /// ([`Ode45Options::matlab`]); a stiff model needs [`Method::Rodas`]. The step metrics
    /// use the output points only: dense output, if asked for, is computed and dropped.
    pub method: Method,
    /// The phases of switching elements fixed at the equilibria (the others decided there by
    /// the mode logic); the modes are those of the equilibrium's mode.
    pub mode: ModeRequest,
}

/// Why a sample failed.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum SampleError {
    /// The drawn parameters are not valid for the model.
    #[error("drawn parameters rejected: {0}")]
    Param(#[from] ParamError),
    /// The step run failed.
    #[error("step run: {0}")]
    Solve(#[from] SolveError),
    /// The step run of a switching model failed.
    #[error("step run: {0}")]
    Sim(#[from] SimError),
    /// The equilibrium of the step's inputs failed.
    #[error("equilibrium of the step's inputs: {0}")]
    StepEquilibrium(AnalysisError),
    /// The equilibrium at the operating point failed.
    #[error("equilibrium at the operating point: {0}")]
    Equilibrium(AnalysisError),
    /// The eigenvalues of the linearisation failed.
    #[error("modes at the operating point: {0}")]
    Modes(AnalysisError),
}

/// The number of values a sample of an `N`-state model computes: the step metrics, the
/// equilibrium (`N`), and `wn`, `zeta` of up to `N` modes.
pub const fn row_len<const N: usize>() -> usize {
    STEP_QUANTITIES.len() + 3 * N
}

/// The names of a sample's values, in row order: [`STEP_QUANTITIES`], `equilibrium.STATE`
/// for each state, then `mode1_wn, mode1_zeta, mode2_wn, …` (N modes).
pub fn quantity_names<M: Model<N>, const N: usize>() -> Vec<String> {
    let mut v: Vec<String> = STEP_QUANTITIES.iter().map(|s| s.to_string()).collect();
    v.extend(M::STATES.iter().map(|s| format!("equilibrium.{s}")));
    for k in 1..=N {
        v.push(format!("mode{k}_wn"));
        v.push(format!("mode{k}_zeta"));
    }
    v
}

/// Buffers a thread reuses from sample to sample.
pub struct Scratch<M, const N: usize> {
    /// The plant of the step run; its `p` holds the sample's parameter values.
    pub plant: Plant<M>,
    /// The output at the run's points.
    y: Vec<f64>,
    /// The run's times (a switching model's, each switch time once).
    t: Vec<f64>,
    /// The last ode45 run's solution, whose vectors the next run reuses.
    run: Option<Solution<N>>,
}

impl<M: Copy, const N: usize> Scratch<M, N> {
    /// Buffers for `model` with the parameter values `p` and the step's inputs.
    pub fn new(model: M, p: Vec<f64>, spec: &StepSpec) -> Self {
        Scratch {
            plant: Plant::new(model, p, spec.step.clone()),
            y: Vec::new(),
            t: Vec::new(),
            run: None,
        }
    }
}

/// Evaluate the sample whose parameter values are in `scratch.plant.p`, writing
/// [`row_len`] values into `out` (in the order of [`quantity_names`]).
///
/// Errors: [`SampleError`], naming the stage that failed; `out` is then unspecified.
pub fn evaluate<M: Model<N>, const N: usize>(
    spec: &StepSpec,
    scratch: &mut Scratch<M, N>,
    out: &mut [f64],
) -> Result<(), SampleError> {
    out.fill(f64::NAN);
    let model = scratch.plant.model;
    let params = M::Params::from_values(&scratch.plant.p)?;
    params.validate()?;
    let p = &scratch.plant.p;
    let k = spec.output;
    // The step run from rest, its output and its final state.
    let (t, y) = (&mut scratch.t, &mut scratch.y);
    t.clear();
    y.clear();
    let mut final_mode = None;
    let x_end = if M::SWITCHES.is_empty() {
        let (plant, x0) = (&scratch.plant, SVector::zeros());
        let sol = match &spec.method {
            Method::Ode45(o) => match scratch.run.take() {
                Some(last) => ode45_reusing(plant, 0.0, spec.t_end, x0, o, last)?,
                None => ode45(plant, 0.0, spec.t_end, x0, o)?,
            },
            Method::Dopri5(o) => dopri5(plant, 0.0, spec.t_end, x0, o)?,
            Method::Rodas(o) => rodas(plant, 0.0, spec.t_end, x0, o)?,
        };
        y.extend(sol.x.iter().map(|x| model.output(k, p, &x.data.0[0])));
        t.extend_from_slice(&sol.t);
        let x_end = sol.x.last().copied().unwrap_or_else(SVector::zeros);
        scratch.run = Some(sol);
        x_end
    } else {
        let signals: Vec<Signal> = spec.step.iter().map(|&v| Signal::Constant(v)).collect();
        let opts = SimOptions {
            method: spec.method.clone(),
            ..SimOptions::default()
        };
        let traj = simulate(
            &model,
            p,
            &signals,
            0.0,
            spec.t_end,
            SVector::zeros(),
            &opts,
        )?;
        for (i, (ti, xi)) in traj.t.iter().zip(&traj.x).enumerate() {
            // A switch repeats its time: keep the later value.
            if t.last().is_some_and(|l| *l >= *ti) {
                t.pop();
                y.pop();
            }
            t.push(*ti);
            y.push(model.output_in(k, p, &xi.data.0[0], &spec.step, &traj.mode_at(i)));
        }
        final_mode = traj.segments.last().map(|s| s.mode);
        traj.x.last().copied().unwrap_or_else(SVector::zeros)
    };
    let (step_eq, step_mode) = if M::SWITCHES.is_empty() {
        let eq = equilibrium(
            &model,
            &params,
            &spec.step,
            &EquilibriumOptions::from_guess(x_end),
        );
        (eq.map_err(SampleError::StepEquilibrium)?, None)
    } else {
        let (eq, mode) =
            equilibrium_point_from(&model, &params, &spec.step, &spec.mode, &x_end, final_mode)
                .map_err(SampleError::StepEquilibrium)?;
        (eq, Some(mode))
    };
    let y_final = match step_mode.or(final_mode) {
        Some(mode) => model.output_in(k, p, &step_eq.x.data.0[0], &spec.step, &mode),
        None => model.output(k, p, &step_eq.x.data.0[0]),
    };
    out[0] = y_final;
    // `stepinfo` and the report's `period`, the samples checked once for both, no allocation
    // (the same values as `stepinfo(t, y, …)` and `report(t, y).period`).
    if check_samples(t, y, "Monte Carlo step metrics").is_ok() {
        if let Ok(s) = stepinfo_checked(t, y, y_final, &StepInfoOptions::default()) {
            out[1..6].copy_from_slice(&[
                s.rise_time,
                s.settling_time,
                s.overshoot,
                s.peak,
                s.peak_time,
            ]);
        }
        // `report` needs the mean of the last 11 samples.
        if y.len() >= 11 {
            out[6] = peak_period(t, y);
        }
    }
    // The operating point and its modes (of its mode, for a switching model).
    let (x, at_mode) = if spec.at == spec.step {
        (step_eq.x, step_mode)
    } else if M::SWITCHES.is_empty() {
        let eq = equilibrium(&model, &params, &spec.at, &EquilibriumOptions::default());
        (eq.map_err(SampleError::Equilibrium)?.x, None)
    } else {
        let (eq, mode) =
            equilibrium_point(&model, &params, &spec.at, &spec.mode, &SVector::zeros())
                .map_err(SampleError::Equilibrium)?;
        (eq.x, Some(mode))
    };
    let q = STEP_QUANTITIES.len();
    out[q..q + N].copy_from_slice(x.as_slice());
    let poles = match at_mode {
        None => {
            let (_, a) = jacobian_x(&model, p, &x, &spec.at);
            let a = DMatrix::from_column_slice(N, N, a.as_slice());
            eigenvalues(&a, "A", "Monte Carlo modes").map_err(SampleError::Modes)?
        }
        Some(mode) => {
            let out0 = M::OUTPUTS.first().copied().unwrap_or("");
            linearize_mode(&model, &params, &x, &spec.at, out0, &mode)
                .and_then(|lin| lin.ss.poles())
                .map_err(SampleError::Modes)?
        }
    };
    for (j, m) in damped_modes(&poles).iter().enumerate() {
        out[q + N + 2 * j] = m.wn;
        out[q + N + 2 * j + 1] = m.zeta;
    }
    Ok(())
}
