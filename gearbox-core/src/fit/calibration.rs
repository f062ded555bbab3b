//! Calibration: fit a model's parameters to a measured output time series, the residual
//! Jacobian from the exact trajectory sensitivities.
//!
//! The residuals are `rᵢ = y(tᵢ; p) − yᵢ` for one output `y` of the model, simulated from
//! `x0` with the inputs given as signals (the measured excitation). Each evaluation is one
//! stiff solve of the state with the sensitivities of the fitted parameters
//! ([`simulate_sensitivity`]), whose output rows `dy/dp = h_x·s + ∂h/∂p` are the Jacobian
//! exactly. [`Gradient::CentralDifference`] is the classical alternative (MATLAB's
//! `lsqnonlin` or SciPy's `least_squares` without a Jacobian): `1 + 2P` ordinary solves per
//! evaluation, the columns `(y(p + hₖeₖ) − y(p − hₖeₖ))/2hₖ`, `hₖ = δ·|pₖ|`; it is kept for the
//! comparison the benchmark makes, not as a recommendation.

use core::marker::PhantomData;

use nalgebra::{DMatrix, DVector, SVector};
use thiserror::Error;

use super::{EvalError, FitError, FitResult, LmOptions, Residuals, Transform, levenberg_marquardt};
use crate::Model;
use crate::hybrid::simulate::{Method, SimError, SimOptions, simulate};
use crate::hybrid::trajectory_sensitivity::{output_sensitivity, simulate_sensitivity};
use crate::ode::rodas::RodasOptions;
use crate::ode::rodas_sensitivity::RodasSensitivityOptions;
use crate::signal::Signal;

/// How the residual Jacobian is computed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Gradient {
    /// From the trajectory sensitivities: one solve per evaluation, exact.
    Exact,
    /// Central differences with relative step `δ` (e.g. `1e-6`): `1 + 2P` solves.
    CentralDifference(f64),
}

/// Options of [`calibrate`].
#[derive(Clone, Debug, PartialEq)]
pub struct CalibrationOptions {
    /// The search. Default [`LmOptions::default`].
    pub lm: LmOptions,
    /// Solver tolerances of each simulation. Default rtol `1e-8`, atol `1e-12`: well below
    /// measurement noise, so the fit's cost is the data's, not the solver's.
    pub rtol: f64,
    /// See [`rtol`](Self::rtol).
    pub atol: f64,
    /// The Jacobian. Default [`Gradient::Exact`].
    pub gradient: Gradient,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        Self {
            lm: LmOptions::default(),
            rtol: 1e-8,
            atol: 1e-12,
            gradient: Gradient::Exact,
        }
    }
}

/// Why a calibration could not run.
#[derive(Debug, Error)]
pub enum CalibrationError {
    /// The measurement is unusable.
    #[error("measured data: {what}")]
    Data {
        /// What is wrong.
        what: String,
    },
    /// A fitted parameter index or the output index is out of range, or a model is refused.
    #[error("calibration of {model}: {what}")]
    Setup {
        /// `TRAIN / VARIANT`.
        model: String,
        /// What is wrong.
        what: String,
    },
    /// The search failed.
    #[error("{0}")]
    Fit(#[from] FitError),
}

/// A measured output: samples `(tᵢ, yᵢ)`, times increasing, the first at or after `t0`.
#[derive(Clone, Debug, PartialEq)]
pub struct Measurement {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Measured values.
    pub y: Vec<f64>,
}

/// A calibration's outcome.
#[derive(Clone, Debug)]
pub struct Calibration {
    /// The fitted parameters (indices in declaration order), in [`FitResult::p`]'s order.
    pub params: Vec<usize>,
    /// The whole parameter vector with the fitted values in place.
    pub values: Vec<f64>,
    /// The search's result: estimates, standard errors, intervals, correlation, warnings.
    pub fit: FitResult,
    /// The model's output at the sample times at the estimate.
    pub fitted: Vec<f64>,
    /// Simulations run (sensitivity solves for [`Gradient::Exact`], ordinary solves for
    /// central differences).
    pub simulations: usize,
}

/// The residual problem of a calibration.
struct Problem<'a, M, const N: usize> {
    model: &'a M,
    p: Vec<f64>,
    inputs: &'a [Signal],
    data: &'a Measurement,
    output: usize,
    params: &'a [usize],
    t0: f64,
    opts: &'a CalibrationOptions,
    simulations: usize,
    _states: PhantomData<[f64; N]>,
}

impl<M: Model<N>, const N: usize> Problem<'_, M, N> {
    fn with(&self, theta: &[f64]) -> Vec<f64> {
        let mut p = self.p.clone();
        for (&j, &v) in self.params.iter().zip(theta) {
            p[j] = v;
        }
        p
    }

    /// The output at the sample times, by an ordinary solve.
    fn output(&mut self, p: &[f64]) -> Result<Vec<f64>, SimError> {
        self.simulations += 1;
        let opts = SimOptions {
            method: Method::Rodas(RodasOptions::with_tolerances(
                self.opts.rtol,
                self.opts.atol,
            )),
            ..SimOptions::default()
        };
        let tf = *self.data.t.last().unwrap_or(&self.t0);
        let traj = simulate(
            self.model,
            p,
            self.inputs,
            self.t0,
            tf,
            SVector::zeros(),
            &opts,
        )?;
        self.data
            .t
            .iter()
            .map(|&t| {
                let (x, _) = traj.sample(t).ok_or_else(|| SimError::InvalidInput {
                    what: format!("no solution at t = {t}"),
                })?;
                Ok(self.model.output(self.output, p, &x.data.0[0]))
            })
            .collect()
    }
}

impl<M: Model<N>, const N: usize> Residuals for Problem<'_, M, N> {
    fn residual_count(&self) -> usize {
        self.data.t.len()
    }

    fn eval(&mut self, theta: &[f64]) -> Result<(DVector<f64>, DMatrix<f64>), EvalError> {
        let p = self.with(theta);
        let (m, np) = (self.data.t.len(), self.params.len());
        let mut r = DVector::zeros(m);
        let mut jac = DMatrix::zeros(m, np);
        match self.opts.gradient {
            Gradient::Exact => {
                self.simulations += 1;
                let opts = RodasSensitivityOptions {
                    rodas: RodasOptions {
                        times: Some(self.data.t.clone()),
                        ..RodasOptions::with_tolerances(self.opts.rtol, self.opts.atol)
                    },
                    scales: self.params.iter().map(|&j| p[j]).collect(),
                    // The steps are the state's (the staggered choice): the Jacobian of a
                    // fit steers the search and gives the covariance, for which the
                    // accuracy the state's steps give it (order 4, the same steps) is
                    // ample, and error control on the sensitivities would take 3–4 times
                    // the steps (1840 against 516 for the tiltrotor's k1, b1).
                    error_control: false,
                };
                let tf = *self.data.t.last().unwrap_or(&self.t0);
                let s = simulate_sensitivity(
                    self.model,
                    &p,
                    self.inputs,
                    self.t0,
                    tf,
                    SVector::zeros(),
                    None,
                    self.params,
                    &opts,
                )?;
                for i in 0..m {
                    let (y, dy) = output_sensitivity(
                        self.model,
                        &p,
                        self.params,
                        self.output,
                        &s.x[i],
                        &s.s[i],
                    );
                    r[i] = y - self.data.y[i];
                    for k in 0..np {
                        jac[(i, k)] = dy[k];
                    }
                }
            }
            Gradient::CentralDifference(delta) => {
                let y = self.output(&p)?;
                for i in 0..m {
                    r[i] = y[i] - self.data.y[i];
                }
                for (k, &j) in self.params.iter().enumerate() {
                    let h = delta * p[j].abs().max(f64::MIN_POSITIVE.sqrt());
                    let (mut up, mut down) = (p.clone(), p.clone());
                    up[j] += h;
                    down[j] -= h;
                    let (yu, yd) = (self.output(&up)?, self.output(&down)?);
                    for i in 0..m {
                        jac[(i, k)] = (yu[i] - yd[i]) / (2.0 * h);
                    }
                }
            }
        }
        Ok((r, jac))
    }
}

/// Fit the parameters `params` (indices, starting from their values in `p0`) so that output
/// `output` of `model`, simulated from rest at `t0` with `inputs`, matches `data` in least
/// squares; `transforms` per fitted parameter (e.g. [`Transform::Log`] for a positive one).
///
/// # Errors
/// [`CalibrationError::Data`] for empty, unequal, non-finite or non-increasing samples or
/// samples before `t0`; [`CalibrationError::Setup`] for an index out of range or a model
/// with switching elements (no sensitivities across events) when the gradient is exact;
/// [`CalibrationError::Fit`] from the search (a failed first simulation among them).
#[allow(clippy::too_many_arguments)]
pub fn calibrate<M: Model<N>, const N: usize>(
    model: &M,
    p0: &[f64],
    inputs: &[Signal],
    t0: f64,
    data: &Measurement,
    output: usize,
    params: &[usize],
    transforms: &[Transform],
    opts: &CalibrationOptions,
) -> Result<Calibration, CalibrationError> {
    let setup = |what: String| CalibrationError::Setup {
        model: format!("{} / {}", M::TRAIN, M::VARIANT),
        what,
    };
    let bad = |what: String| CalibrationError::Data { what };
    if data.t.is_empty() || data.t.len() != data.y.len() {
        return Err(bad(format!(
            "{} times and {} values (need as many, at least one)",
            data.t.len(),
            data.y.len()
        )));
    }
    if let Some(i) = (0..data.t.len()).find(|&i| !(data.t[i].is_finite() && data.y[i].is_finite()))
    {
        return Err(bad(format!("sample {} is not finite", i + 1)));
    }
    if let Some(i) = (1..data.t.len()).find(|&i| data.t[i] <= data.t[i - 1]) {
        return Err(bad(format!(
            "times must increase: sample {} at t = {} follows t = {}",
            i + 1,
            data.t[i],
            data.t[i - 1]
        )));
    }
    if data.t[0] < t0 {
        return Err(bad(format!(
            "the first sample (t = {}) is before t0 = {t0}",
            data.t[0]
        )));
    }
    if output >= M::OUTPUTS.len() {
        return Err(setup(format!(
            "output index {output} of {}",
            M::OUTPUTS.len()
        )));
    }
    if let Some(&j) = params.iter().find(|&&j| j >= p0.len()) {
        return Err(setup(format!("parameter index {j} of {}", p0.len())));
    }
    if opts.gradient == Gradient::Exact && !M::SWITCHES.is_empty() {
        return Err(setup(
            "its switching elements make the sensitivities jump at events (not implemented); \
             fit it with central differences"
                .into(),
        ));
    }
    let mut problem = Problem {
        model,
        p: p0.to_vec(),
        inputs,
        data,
        output,
        params,
        t0,
        opts,
        simulations: 0,
        _states: PhantomData,
    };
    let start: Vec<f64> = params.iter().map(|&j| p0[j]).collect();
    let fit = levenberg_marquardt(&mut problem, &start, transforms, &opts.lm)?;
    let values = problem.with(&fit.p);
    let fitted = data
        .y
        .iter()
        .zip(fit.residuals.iter())
        .map(|(y, r)| y + r)
        .collect();
    Ok(Calibration {
        params: params.to_vec(),
        values,
        simulations: problem.simulations,
        fit,
        fitted,
    })
}
