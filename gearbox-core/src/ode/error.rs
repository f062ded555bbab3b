//! Why a solver stopped without reaching `tf`.

use thiserror::Error;

/// Why a solver stopped without reaching `tf`.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SolveError {
    /// The step size fell below the smallest step the solver may take.
    #[error(
        "step size too small at t = {t:e}: h = {h:e}; the tolerances cannot be met there \
         (a singularity, a discontinuity or a stiff transient?)"
    )]
    StepSizeTooSmall {
        /// Time reached.
        t: f64,
        /// The step size that was too small.
        h: f64,
    },
    /// The step-attempt cap was reached before `tf`.
    #[error(
        "maximum number of step attempts ({steps}) reached at t = {t:e}; \
         raise max_steps, loosen the tolerances, or try the stiff solver (--solver stiff)"
    )]
    MaxSteps {
        /// Time reached.
        t: f64,
        /// Step attempts made (accepted and rejected).
        steps: usize,
    },
    /// The state or its derivative became NaN or infinite.
    #[error("state or derivative is not finite (NaN or inf) at t = {t:e} after {steps} steps")]
    NonFinite {
        /// Time of the last finite state.
        t: f64,
        /// Accepted steps before the failure.
        steps: usize,
    },
    /// The stiff solver's iteration matrix `I/(γh) − J` could not be factorised.
    #[error(
        "iteration matrix I/(γh) − J is singular at t = {t:e} (h = {h:e}); \
         check the Jacobian for rows or columns of zeros or NaN"
    )]
    SingularMatrix {
        /// Time of the step start.
        t: f64,
        /// Last step size tried.
        h: f64,
    },
    /// The explicit solver's step size is limited by stability, not accuracy.
    #[error(
        "the problem looks stiff at t = {t:e} after {steps} steps (the step size is limited \
         by stability, not accuracy); use the stiff solver: --solver stiff"
    )]
    LikelyStiff {
        /// Time reached.
        t: f64,
        /// Accepted steps so far.
        steps: usize,
    },
    /// An argument is unusable (non-finite time span, `t0 == tf`, tolerance ≤ 0, …).
    #[error("invalid input: {what}")]
    InvalidInput {
        /// What is wrong, with the offending value.
        what: String,
    },
}
