//! Why a periodic orbit, its Floquet multipliers or its harmonics could not be computed.

use thiserror::Error;

use crate::error::AnalysisError;
use crate::ode::SolveError;

/// Why a periodic-orbit computation failed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum PeriodicError {
    /// An argument or option is unusable (a period ≤ 0, a state index out of range, a NaN
    /// in the initial guess, a tolerance ≤ 0, …).
    #[error("periodic orbit: invalid input: {what}")]
    InvalidInput {
        /// What is wrong, with the offending value.
        what: String,
    },

    /// The integration of the flow (with or without its variational equations) failed.
    #[error("periodic orbit: integrating the flow from t = {t0} to t = {t1} failed: {source}")]
    Integration {
        /// Start of the span.
        t0: f64,
        /// End of the span.
        t1: f64,
        /// The solver's reason.
        source: SolveError,
    },

    /// The shooting residual or its Jacobian is NaN or infinite although the integration
    /// succeeded (the Jacobian `∂f/∂x` or `f` at the end of the period is not finite).
    #[error("periodic orbit: the shooting residual or its Jacobian is not finite (T = {period})")]
    NonFiniteResidual {
        /// The period tried.
        period: f64,
    },

    /// Newton's iteration on the shooting residual stopped without meeting its tolerance.
    #[error(
        "periodic orbit: shooting Newton did not converge after {iterations} iterations \
         ({reason}); scaled residual {residual:e} (RMS of rᵢ/(atol + rtol·|xᵢ|)), tolerance {tolerance:e}"
    )]
    NoConvergence {
        /// Newton steps taken.
        iterations: usize,
        /// The scaled residual at the last iterate (the RMS of `rᵢ/(atol + rtol·|xᵢ|)`, see
        /// [`scaled_residual`](super::scaled_residual)).
        residual: f64,
        /// The tolerance it had to meet, `tol`.
        tolerance: f64,
        /// Why it stopped: the iteration cap, or no decrease along the Newton step.
        reason: &'static str,
    },

    /// The singular value decomposition of the shooting Jacobian did not converge.
    #[error("periodic orbit: the SVD of the {n}×{n} shooting Jacobian did not converge")]
    SvdFailed {
        /// Order of the Jacobian.
        n: usize,
    },

    /// For a cyclic period the flow does not cross the section `x_state = const` at the end
    /// of the period (`f_state(x(T)) = 0`), so the Poincaré map is not defined there.
    #[error(
        "periodic orbit: the flow is tangent to the section x[{state}] = const at the end of \
         the period (ẋ[{state}] = {rate:e}); the Poincaré map is undefined"
    )]
    TangentSection {
        /// The cyclic state.
        state: usize,
        /// `f_state(T, x(T))`.
        rate: f64,
    },

    /// A harmonic that uniformly sampled data cannot resolve: harmonic `k` needs more than
    /// `2k` samples per period (Nyquist).
    #[error(
        "harmonics: {samples} samples per period cannot resolve harmonic {harmonic} \
         (more than {} are needed)", 2 * harmonic
    )]
    TooFewSamples {
        /// Samples given.
        samples: usize,
        /// The harmonic asked for.
        harmonic: usize,
    },

    /// The eigenvalues of the monodromy matrix could not be computed.
    #[error("periodic orbit: {0}")]
    Eigen(#[from] AnalysisError),
}
