//! What the caller sets for a fit ([`LmOptions`]) and why the search stopped
//! ([`Convergence`]). The rules themselves are described in
//! [`levenberg_marquardt`](mod@super::levenberg_marquardt).

use std::fmt;

use super::error::FitError;
use super::statistics::ErrorScale;
#[cfg(doc)]
use super::transform::Transform;

/// Options of [`levenberg_marquardt`](fn@super::levenberg_marquardt): stopping rules, damping, and the thresholds of the
/// identifiability tests.
#[derive(Clone, Debug, PartialEq)]
pub struct LmOptions {
    /// Relative cost change: converged when the actual and the predicted reduction of a step
    /// are both at most `ftol · cost`. Default `1e-10`.
    pub ftol: f64,
    /// Relative step size: converged when `‖D δ‖ ≤ xtol · ‖D θ‖` (scaled norms). Default
    /// `1e-10`.
    pub xtol: f64,
    /// Gradient: converged when `max_j |J_jᵀ r| / (‖J_j‖ ‖r‖) ≤ gtol`, the cosine of the angle
    /// between the residual and the Jacobian's columns. Default `1e-10`.
    pub gtol: f64,
    /// Maximum accepted steps (iterations). Default `100`.
    pub max_iter: usize,
    /// Maximum evaluations of the residuals and Jacobian, the start included (a rejected
    /// step costs one too). Default `1000`.
    pub max_evaluations: usize,
    /// Starting damping `λ₀`, relative to the diagonal of `JᵀJ` (Moré's scaling makes it
    /// unit-free): small starts close to Gauss–Newton. Default `1e-3` (Madsen, Nielsen &
    /// Tingleff's `τ`).
    pub initial_damping: f64,
    /// A direction is unidentifiable when the ratio of the smallest to the largest singular
    /// value of the column-scaled `JᵀJ` is below this. Default `1e-8` (a scaled `J` with
    /// condition `10⁴`).
    pub singular_tol: f64,
    /// Two parameters are reported as [`Warning::Correlated`](super::Warning::Correlated)
    /// when `|corr| >` this. Default `0.99`.
    pub correlation_tol: f64,
    /// Largest step of a [`Transform::Log`] parameter's logarithm: a step that would change
    /// such a parameter by more than a factor `e^{max_log_step}` is shortened by raising
    /// `λ`, without evaluating it. The Gauss–Newton model in `ln p` extrapolates badly far
    /// from the data's scale (from a rate 100× too small it asks for `p · e^{100}`), which
    /// would throw the search onto a plateau where the residuals no longer depend on `p`.
    /// Default `ln 10` (a factor 10 per step); `f64::INFINITY` turns it off.
    pub max_log_step: f64,
    /// How `σ²` is obtained for the covariance. Default [`ErrorScale::Estimated`].
    pub error_scale: ErrorScale,
}

impl Default for LmOptions {
    fn default() -> Self {
        Self {
            ftol: 1e-10,
            xtol: 1e-10,
            gtol: 1e-10,
            max_iter: 100,
            max_evaluations: 1000,
            initial_damping: 1e-3,
            singular_tol: 1e-8,
            correlation_tol: 0.99,
            max_log_step: std::f64::consts::LN_10,
            error_scale: ErrorScale::Estimated,
        }
    }
}

impl LmOptions {
    pub(super) fn check(&self) -> Result<(), FitError> {
        let bad = |name, value, reason| {
            Err(FitError::InvalidOption {
                name,
                value,
                reason,
            })
        };
        for (name, v) in [
            ("ftol", self.ftol),
            ("xtol", self.xtol),
            ("gtol", self.gtol),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "must be finite and ≥ 0");
            }
        }
        if !(self.initial_damping.is_finite() && self.initial_damping > 0.0) {
            return bad(
                "initial_damping",
                self.initial_damping,
                "must be finite and > 0",
            );
        }
        if !(0.0..1.0).contains(&self.singular_tol) {
            return bad("singular_tol", self.singular_tol, "must lie in [0, 1)");
        }
        if !(self.correlation_tol > 0.0 && self.correlation_tol <= 1.0) {
            return bad(
                "correlation_tol",
                self.correlation_tol,
                "must lie in (0, 1]",
            );
        }
        if self.max_log_step.is_nan() || self.max_log_step <= 0.0 {
            return bad("max_log_step", self.max_log_step, "must be > 0");
        }
        if self.max_evaluations == 0 {
            return bad("max_evaluations", 0.0, "must be ≥ 1 (the start is one)");
        }
        Ok(())
    }
}

/// Why the search stopped. The first four are convergence, the others limits; either way
/// the result holds the best point found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Convergence {
    /// The residuals are exactly zero.
    ZeroResidual,
    /// The relative cost change fell below `ftol`.
    CostChange,
    /// The relative step fell below `xtol`.
    StepSize,
    /// The residual is orthogonal to the Jacobian's columns to `gtol`.
    Gradient,
    /// `max_iter` accepted steps were taken.
    MaxIterations,
    /// `max_evaluations` evaluations were spent.
    MaxEvaluations,
    /// No step could be taken: the trial points near the current one did not evaluate, or
    /// the damping overflowed.
    Stalled,
}

impl Convergence {
    /// Whether a convergence test was met (rather than a limit).
    pub fn is_converged(&self) -> bool {
        matches!(
            self,
            Convergence::ZeroResidual
                | Convergence::CostChange
                | Convergence::StepSize
                | Convergence::Gradient
        )
    }
}

impl fmt::Display for Convergence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Convergence::ZeroResidual => "converged: zero residual",
            Convergence::CostChange => "converged: relative cost change below ftol",
            Convergence::StepSize => "converged: relative step below xtol",
            Convergence::Gradient => "converged: gradient below gtol",
            Convergence::MaxIterations => "stopped: iteration limit reached",
            Convergence::MaxEvaluations => "stopped: evaluation limit reached",
            Convergence::Stalled => "stopped: no evaluable point near the current one",
        })
    }
}
