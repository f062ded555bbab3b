//! Errors of the linear-analysis and metrics routines.
//!
//! Every variant says *what* went wrong and *where* (which routine, which matrix, which
//! argument), so a message printed by the command line is enough to act on.

use thiserror::Error;

use crate::model::params::ParamError;

/// Why an analysis (equilibrium, linearisation, transfer function, Bode, step metrics,
/// modal analysis) could not produce a result.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum AnalysisError {
    /// Damped Newton stopped without meeting its tolerance.
    #[error(
        "equilibrium: Newton did not converge after {iterations} iterations ({reason}); \
         residual ‖f(x)‖∞ = {residual:e}"
    )]
    NoConvergence {
        /// Newton iterations performed.
        iterations: usize,
        /// `‖f(x)‖∞` at the last iterate.
        residual: f64,
        /// Why it stopped: iteration cap reached, or the line search found no decrease.
        reason: &'static str,
    },

    /// A matrix that must be invertible is singular (to working precision).
    #[error(
        "singular matrix: {what} is singular (reciprocal condition estimate {rcond:e}) in {context}"
    )]
    Singular {
        /// Which matrix, e.g. `"A"` or `"Jacobian ∂f/∂x"`.
        what: &'static str,
        /// The routine that needed it, e.g. `"dc_gain = D − C A⁻¹ B"`.
        context: &'static str,
        /// A cheap estimate of the reciprocal condition number (0 when exactly singular).
        rcond: f64,
    },

    /// A SISO routine was given a channel with several inputs or outputs.
    #[error(
        "not SISO: {context} needs one input and one output, but B is {b_rows}×{b_cols} \
         and C is {c_rows}×{c_cols}"
    )]
    NotSiso {
        /// The routine that needs a SISO channel.
        context: &'static str,
        /// Rows of B (the state count).
        b_rows: usize,
        /// Columns of B (the input count).
        b_cols: usize,
        /// Rows of C (the output count).
        c_rows: usize,
        /// Columns of C (the state count).
        c_cols: usize,
    },

    /// A frequency grid that is empty or holds frequencies that are not finite and positive.
    #[error("invalid frequency grid for {context}: {reason}")]
    InvalidGrid {
        /// The routine that was given the grid.
        context: &'static str,
        /// What is wrong with it.
        reason: String,
    },

    /// A value that must be finite is NaN or infinite.
    #[error("non-finite value in {what}[{index}] = {value} ({context})")]
    NonFinite {
        /// Which argument, e.g. `"u"`, `"A"`, `"y"`.
        what: &'static str,
        /// Position of the offending entry (row-major for matrices).
        index: usize,
        /// The value.
        value: f64,
        /// The routine it was passed to.
        context: &'static str,
    },

    /// Equations whose value or Jacobian entry is NaN or infinite at a point the iteration
    /// reached: a law that overflows, divides by zero or leaves its domain. The message names
    /// the rows (by state name where the model is known) and the declared laws that are not
    /// finite there.
    #[error("not finite: {reason}")]
    NotFiniteEquations {
        /// The rows, their values and the laws, with the numbers.
        reason: String,
        /// The rows (state indices) whose `f` or Jacobian entries are not finite.
        rows: Vec<usize>,
        /// The point.
        x: Vec<f64>,
    },

    /// Matrices or vectors whose sizes do not fit together.
    #[error("dimension mismatch in {context}: {what} is {got}, expected {expected}")]
    Dimension {
        /// The routine.
        context: &'static str,
        /// Which argument.
        what: &'static str,
        /// Its actual shape, e.g. `"3×2"`.
        got: String,
        /// The shape it must have.
        expected: String,
    },

    /// An argument outside its documented range.
    #[error("invalid argument `{name}` to {context}: {reason}")]
    InvalidArgument {
        /// Argument name.
        name: &'static str,
        /// The routine.
        context: &'static str,
        /// What is wrong with it.
        reason: String,
    },

    /// The model has no output of that name.
    #[error("unknown output `{name}` (declared outputs: {known})")]
    UnknownOutput {
        /// The name asked for.
        name: String,
        /// The declared output names, comma-separated.
        known: String,
    },

    /// An eigenvalue iteration did not converge.
    #[error("eigenvalue iteration did not converge for {what} ({n}×{n}) in {context}")]
    EigenFailed {
        /// Which matrix.
        what: &'static str,
        /// Its order.
        n: usize,
        /// The routine.
        context: &'static str,
    },

    /// A mode the operating point cannot be in (a stuck clutch asked to hold more than its
    /// capacity, a slip against the phase's direction), or a mode request that names no
    /// element or phase of the model.
    #[error("mode: {element} {reason}")]
    Mode {
        /// The element, as declared (`clutch `clutch``).
        element: String,
        /// What is wrong, with the numbers.
        reason: String,
    },

    /// An operating point that cannot be found or used (no free rotation to accelerate, a
    /// time outside the run, Newton's rows that are singular or not finite).
    #[error("operating point: {reason}")]
    OperatingPoint {
        /// What is wrong, with the state names and numbers.
        reason: String,
    },

    /// The parameter set was rejected by the model's validation.
    #[error(transparent)]
    Param(#[from] ParamError),
}

/// Check that every value in `v` is finite; `what` and `context` go into the error.
pub(crate) fn check_finite(
    v: &[f64],
    what: &'static str,
    context: &'static str,
) -> Result<(), AnalysisError> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(index) => Err(AnalysisError::NonFinite {
            what,
            index,
            value: v[index],
            context,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_say_what_and_where() {
        let e = AnalysisError::NotSiso {
            context: "transfer function",
            b_rows: 3,
            b_cols: 2,
            c_rows: 1,
            c_cols: 3,
        };
        let m = e.to_string();
        assert!(m.contains("transfer function") && m.contains("3×2"), "{m}");

        let e = check_finite(&[1.0, f64::NAN], "u", "equilibrium").unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("u[1]") && m.contains("NaN") && m.contains("equilibrium"),
            "{m}"
        );
        assert!(check_finite(&[1.0, -2.0], "u", "x").is_ok());
    }
}
