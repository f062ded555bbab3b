//! Nonlinear least squares: fit parameters `p` to minimise `½‖r(p)‖²`, and say what the
//! data determine about them.
//!
//! The fit knows nothing about models: a problem is anything that returns its residuals and
//! their Jacobian `J = ∂r/∂p` at a parameter vector ([`Residuals`], or a closure through
//! [`FnResiduals`]). For a model calibration `r` are the differences between simulated and
//! measured outputs and `J` comes from the trajectory sensitivities; measurement standard
//! deviations enter through [`Weighted`].
//!
//! * [`levenberg_marquardt`](mod@levenberg_marquardt): the search (Moré's scaled
//!   Levenberg–Marquardt, QR of the augmented system) and its stopping rules;
//! * [`options`]: the options with their defaults, and why the search stopped;
//! * [`calibration`]: a model's parameters fitted to a measured output, the Jacobian from
//!   the trajectory sensitivities;
//! * `damping` (private): Nielsen's update of the damping from the gain ratio;
//! * [`transform`]: per-parameter maps from an unconstrained search variable (positive
//!   parameters by their logarithm, bounded ones by a sine);
//! * [`statistics`]: covariance, standard errors and 95 % intervals at the optimum, and the
//!   identifiability tests (zero columns, near-singular scaled `JᵀJ`, correlated pairs);
//! * [`student_t`]: the Student-t and normal quantiles behind the intervals.
//!
//! A fit that stops without an error is described by a [`FitResult`]: check both
//! [`FitResult::converged`] (did the search meet a tolerance) and
//! [`FitResult::identifiable`] (do the data determine every parameter), or
//! [`FitResult::success`] for both; an unidentifiable parameter has an infinite standard
//! error, and [`FitResult::warnings`] names it.
//!
//! For a calibration:
//! * every evaluation returns `r` and `J` together, also at trial points that end up
//!   rejected, so one evaluation is one simulation with its sensitivities;
//!   [`FitResult::evaluations`] counts them, and [`LmOptions::max_evaluations`] caps them;
//! * a simulation that fails at a trial point should return its error
//!   ([`EvalError`], any error converts with `?`): the step is rejected and a shorter one
//!   tried, and [`FitResult::failed_evaluations`] counts these;
//! * measurement standard deviations: wrap the problem in [`Weighted`]; with absolute
//!   `σ_i` set [`LmOptions::error_scale`] to [`ErrorScale::Known`], with relative weights
//!   keep the default [`ErrorScale::Estimated`];
//! * positive physical parameters are best searched with [`Transform::Log`], which also
//!   makes the search scale-free in them.

pub mod calibration;
mod damping;
pub mod error;
pub mod levenberg_marquardt;
pub mod options;
pub mod statistics;
pub mod student_t;
pub mod transform;

#[cfg(test)]
mod tests;

pub use calibration::{
    Calibration, CalibrationError, CalibrationOptions, Gradient, Measurement, calibrate,
};
pub use error::{EvalError, FitError};
pub use levenberg_marquardt::levenberg_marquardt;
pub use options::{Convergence, LmOptions};
pub use statistics::{ErrorScale, Warning};
pub use student_t::{normal_quantile, student_t_quantile};
pub use transform::Transform;

use nalgebra::{DMatrix, DVector};

/// A least-squares problem: `m` residuals and their Jacobian at a parameter vector.
pub trait Residuals {
    /// `m`, the number of residuals (fixed for the problem).
    fn residual_count(&self) -> usize;

    /// The residuals `r(p)` (length `m`) and the Jacobian `J = ∂r/∂p` (`m × n`, column `j`
    /// the derivative by `p[j]`), in the original parameters whatever the [`Transform`]s.
    ///
    /// An error (a simulation that fails at `p`) rejects a trial step of the search; only at
    /// the start point does it end the fit ([`FitError::StartEvaluation`]).
    fn eval(&mut self, p: &[f64]) -> Result<(DVector<f64>, DMatrix<f64>), EvalError>;
}

impl<R: Residuals + ?Sized> Residuals for &mut R {
    fn residual_count(&self) -> usize {
        (**self).residual_count()
    }
    fn eval(&mut self, p: &[f64]) -> Result<(DVector<f64>, DMatrix<f64>), EvalError> {
        (**self).eval(p)
    }
}

/// A closure as a [`Residuals`] problem with `m` residuals.
pub struct FnResiduals<F> {
    m: usize,
    f: F,
}

impl<F> FnResiduals<F>
where
    F: FnMut(&[f64]) -> Result<(DVector<f64>, DMatrix<f64>), EvalError>,
{
    /// The problem whose `m` residuals and Jacobian at `p` are `f(p)`.
    pub fn new(m: usize, f: F) -> Self {
        Self { m, f }
    }
}

impl<F> Residuals for FnResiduals<F>
where
    F: FnMut(&[f64]) -> Result<(DVector<f64>, DMatrix<f64>), EvalError>,
{
    fn residual_count(&self) -> usize {
        self.m
    }
    fn eval(&mut self, p: &[f64]) -> Result<(DVector<f64>, DMatrix<f64>), EvalError> {
        (self.f)(p)
    }
}

/// A problem with residual `i` divided by its standard deviation `σ_i` (and row `i` of `J`
/// with it): weighted least squares, `½ Σ (r_i/σ_i)²`.
///
/// With the true, absolute `σ_i`, set [`LmOptions::error_scale`] to [`ErrorScale::Known`]
/// (`σ² = 1`, normal intervals); with relative weights keep [`ErrorScale::Estimated`],
/// which rescales them by the fit's residual variance.
pub struct Weighted<R> {
    inner: R,
    inv_sigma: Vec<f64>,
}

impl<R: Residuals> Weighted<R> {
    /// Weight `inner`'s residuals by `1/σ_i`. Errors unless `sigma` has one finite,
    /// positive entry per residual.
    pub fn new(inner: R, sigma: &[f64]) -> Result<Self, FitError> {
        if sigma.len() != inner.residual_count() {
            return Err(FitError::LengthMismatch {
                what: "sigma",
                got: sigma.len(),
                expected: inner.residual_count(),
                per: "one per residual",
            });
        }
        if let Some(index) = sigma.iter().position(|&s| !(s.is_finite() && s > 0.0)) {
            return Err(FitError::InvalidSigma {
                index,
                value: sigma[index],
            });
        }
        Ok(Self {
            inner,
            inv_sigma: sigma.iter().map(|s| 1.0 / s).collect(),
        })
    }

    /// The unweighted problem back.
    pub fn into_inner(self) -> R {
        self.inner
    }
}

impl<R: Residuals> Residuals for Weighted<R> {
    fn residual_count(&self) -> usize {
        self.inner.residual_count()
    }
    fn eval(&mut self, p: &[f64]) -> Result<(DVector<f64>, DMatrix<f64>), EvalError> {
        let (mut r, mut j) = self.inner.eval(p)?;
        // A wrong shape is left for the fit to report (FitError::Shape).
        if r.len() == self.inv_sigma.len() && j.nrows() == self.inv_sigma.len() {
            for (i, w) in self.inv_sigma.iter().enumerate() {
                r[i] *= w;
                j.row_mut(i).scale_mut(*w);
            }
        }
        Ok((r, j))
    }
}

/// A fit: the optimum, how the search went, and what the data say about the parameters
/// there (see [`statistics`] for the definitions).
#[derive(Clone, Debug)]
pub struct FitResult {
    /// The fitted parameters (original, not search, variables).
    pub p: Vec<f64>,
    /// `½‖r‖²` at `p`.
    pub cost: f64,
    /// `‖r‖/√m`, the root-mean-square residual.
    pub rms: f64,
    /// The residuals at `p` (weighted, if the problem is [`Weighted`]).
    pub residuals: DVector<f64>,
    /// Accepted steps.
    pub iterations: usize,
    /// Evaluations of the residuals and Jacobian, the start and rejected trials included.
    pub evaluations: usize,
    /// Rejected trial steps (no decrease, or a failed evaluation).
    pub rejected: usize,
    /// Trial points at which the evaluation failed or was not finite (each also rejected).
    pub failed_evaluations: usize,
    /// Why the search stopped.
    pub converged: Convergence,
    /// Residual degrees of freedom `m − n`.
    pub dof: usize,
    /// The residual variance behind the covariance: `‖r‖²/(m − n)`, or 1 for
    /// [`ErrorScale::Known`] (NaN when `m = n`).
    pub sigma2: f64,
    /// Standard errors `√C_jj`; `f64::INFINITY` for an unidentifiable parameter.
    pub std_errors: Vec<f64>,
    /// Linearised 95 % intervals `p_j ± t₀.₉₇₅,ₘ₋ₙ · se_j` (normal quantile for
    /// [`ErrorScale::Known`]), symmetric in `p` whatever the transform; `(−∞, ∞)` for an
    /// unidentifiable parameter.
    pub ci95: Vec<(f64, f64)>,
    /// The same intervals taken linearised in the search variable and mapped back
    /// ([`Transform::mapped_interval`]): positive for [`Transform::Log`] (`p e^{±h/p}`),
    /// inside the bounds for [`Transform::Bounded`], equal to [`ci95`](Self::ci95) for
    /// [`Transform::None`]. Both are first-order; for a log parameter whose interval in
    /// `ci95` reaches below zero this one is the better description.
    pub ci95_mapped: Vec<(f64, f64)>,
    /// Covariance `σ² (JᵀJ)⁻¹` of `p` (pseudo-inverse over the identifiable directions);
    /// `∞` on the diagonal and NaN off it for an unidentifiable parameter.
    pub covariance: DMatrix<f64>,
    /// Correlation matrix; NaN in the rows and columns of unidentifiable parameters.
    pub correlation: DMatrix<f64>,
    /// Condition number of the column-scaled `JᵀJ`, `(σ_max/σ_min)²` of the scaled `J`
    /// (`∞` with a zero column).
    pub condition: f64,
    /// What the data cannot tell (unidentifiable or correlated parameters, parameters on a
    /// bound, no degrees of freedom).
    pub warnings: Vec<Warning>,
}

impl FitResult {
    /// Whether every parameter is identifiable: no [`Warning::ZeroSensitivity`] or
    /// [`Warning::NearSingular`]. (Correlated pairs do not count: their errors are finite.)
    pub fn identifiable(&self) -> bool {
        !self.warnings.iter().any(Warning::is_unidentifiable)
    }

    /// The unidentifiable parameters (by index, ascending).
    pub fn unidentifiable(&self) -> Vec<usize> {
        let mut out: Vec<usize> = self
            .warnings
            .iter()
            .flat_map(|w| match w {
                Warning::ZeroSensitivity { index } => vec![*index],
                Warning::NearSingular { params, .. } => params.clone(),
                _ => Vec::new(),
            })
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Converged and identifiable: the plain success a calibration may report.
    pub fn success(&self) -> bool {
        self.converged.is_converged() && self.identifiable()
    }
}
