//! Why a fit could not be started or carried out.
//!
//! Every variant says what is wrong and where: which parameter (its index in `p0`), which
//! residual or Jacobian entry, which option, and the parameter vector at which the residuals
//! were evaluated.

use thiserror::Error;

/// The error a [`Residuals`](super::Residuals) implementation returns when it cannot evaluate
/// at a parameter vector (a solver that fails, a parameter set the model rejects, …).
///
/// Boxed so that the fit stays independent of the model's error type: any
/// `std::error::Error + Send + Sync` converts with `?` (and a `&str` or `String` with
/// `.into()`); the fit keeps it as the [`source`](std::error::Error::source) of
/// [`FitError::StartEvaluation`], where a caller can downcast it back to its own type.
pub type EvalError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// Why [`levenberg_marquardt`](fn@super::levenberg_marquardt) could not produce a fit.
///
/// Problems at trial points during the search are not errors: a trial point at which the
/// evaluation fails or gives non-finite numbers is a rejected step (the damping grows and a
/// shorter step is tried). Only the start point, the inputs and the options can fail a fit.
#[derive(Debug, Error)]
pub enum FitError {
    /// Nothing to fit: `p0` is empty.
    #[error("fit: no parameters (p0 is empty)")]
    NoParameters,

    /// Two inputs that must have one entry per parameter (or per residual) do not.
    #[error("fit: {what} has {got} entries, expected {expected} ({per})")]
    LengthMismatch {
        /// Which input, e.g. `"transforms"` or `"sigma"`.
        what: &'static str,
        /// Its length.
        got: usize,
        /// The length it must have.
        expected: usize,
        /// What it must have one of, e.g. `"one per parameter in p0"`.
        per: &'static str,
    },

    /// Fewer residuals than parameters: the parameters cannot all be determined.
    #[error(
        "fit: {residuals} residuals cannot determine {parameters} parameters \
         (a least-squares fit needs at least as many residuals as parameters)"
    )]
    TooFewResiduals {
        /// `m`, the residual count the problem declares.
        residuals: usize,
        /// `n`, the parameter count.
        parameters: usize,
    },

    /// A start value is NaN or infinite.
    #[error("fit: start value p0[{index}] = {value} is not finite")]
    NonFiniteStart {
        /// Index of the parameter.
        index: usize,
        /// Its start value.
        value: f64,
    },

    /// The bounds of a [`Transform::Bounded`](super::Transform::Bounded) parameter are not
    /// finite with `lo < hi`.
    #[error(
        "fit: the bounds of parameter {index} are unusable: need finite lo < hi, got [{lo}, {hi}]"
    )]
    InvalidBounds {
        /// Index of the parameter.
        index: usize,
        /// The lower bound given.
        lo: f64,
        /// The upper bound given.
        hi: f64,
    },

    /// The start value of a bounded parameter is not strictly inside its bounds.
    #[error(
        "fit: start value p0[{index}] = {value} is not strictly inside its bounds [{lo}, {hi}] \
         (on a bound the map's slope is zero and the search could not move it)"
    )]
    StartOutsideBounds {
        /// Index of the parameter.
        index: usize,
        /// Its start value.
        value: f64,
        /// Lower bound.
        lo: f64,
        /// Upper bound.
        hi: f64,
    },

    /// A [`Transform::Log`](super::Transform::Log) parameter starts at a value ≤ 0, which
    /// has no logarithm.
    #[error(
        "fit: parameter {index} is log-transformed (positive) but starts at p0[{index}] = {value} ≤ 0"
    )]
    NonPositiveLogStart {
        /// Index of the parameter.
        index: usize,
        /// Its start value.
        value: f64,
    },

    /// A per-residual standard deviation is not finite and positive.
    #[error("fit: sigma[{index}] = {value} must be finite and > 0")]
    InvalidSigma {
        /// Index of the residual.
        index: usize,
        /// The value given.
        value: f64,
    },

    /// An option is out of its range.
    #[error("fit: option {name} = {value} {reason}")]
    InvalidOption {
        /// Field name in [`LmOptions`](super::LmOptions).
        name: &'static str,
        /// The value given.
        value: f64,
        /// The range it must lie in, e.g. `"must be finite and ≥ 0"`.
        reason: &'static str,
    },

    /// The residuals could not be evaluated at the start point (there is no accepted point
    /// to fall back to, unlike at a trial point).
    #[error("fit: the residuals could not be evaluated at the start point p = {p:?}: {source}")]
    StartEvaluation {
        /// The start point, in the original parameters.
        p: Vec<f64>,
        /// The problem's reason.
        source: EvalError,
    },

    /// The residual vector or the Jacobian at the start point holds a NaN or an infinity.
    #[error("fit: {what} at the start point p = {p:?} is {value}")]
    NonFiniteStartResiduals {
        /// Which entry, e.g. `"residual r[3]"` or `"Jacobian entry J[3, 1] = ∂r[3]/∂p[1]"`.
        what: String,
        /// Its value.
        value: f64,
        /// The start point.
        p: Vec<f64>,
    },

    /// The problem returned a residual vector or Jacobian of the wrong shape (a programming
    /// error in the [`Residuals`](super::Residuals) implementation, so the fit stops at any
    /// point, not only at the start).
    #[error(
        "fit: the problem returned {what} of shape {got_rows}×{got_cols}, expected \
         {expected_rows}×{expected_cols} (at p = {p:?})"
    )]
    Shape {
        /// `"the residual vector r"` or `"the Jacobian J"`.
        what: &'static str,
        /// Rows returned.
        got_rows: usize,
        /// Columns returned.
        got_cols: usize,
        /// Rows expected (`m`, the declared residual count).
        expected_rows: usize,
        /// Columns expected (1 for `r`, `n` for `J`).
        expected_cols: usize,
        /// The point at which it was evaluated.
        p: Vec<f64>,
    },

    /// A singular value decomposition did not converge (it only sees finite matrices, so
    /// this is not expected in practice).
    #[error("fit: the SVD of the {rows}×{cols} {what} did not converge")]
    SvdFailed {
        /// Which matrix.
        what: &'static str,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
}
