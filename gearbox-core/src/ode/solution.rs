//! What a solver run returns: output times and states, work counters, dense output.

use nalgebra::SVector;

use super::dense_output::DenseOutput;
#[cfg(doc)]
use super::observer::StepObserver;

/// Work counters returned with every solution.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Accepted steps.
    pub steps: usize,
    /// Rejected step attempts (error test failed, or a step retried for another reason).
    pub rejected: usize,
    /// Calls of [`OdeSystem::rhs`](crate::OdeSystem::rhs).
    pub rhs_evals: usize,
    /// Calls of [`OdeSystem::jacobian`](crate::OdeSystem::jacobian).
    pub jacobian_evals: usize,
    /// LU decompositions of the iteration matrix (stiff solvers only).
    pub lu_decompositions: usize,
    /// Output points, `t.len()` of the solution.
    pub points: usize,
}

/// The result of a solver run: output times, states, statistics and (when requested) the
/// dense output over the whole span.
#[derive(Clone, Debug)]
pub struct Solution<const N: usize> {
    /// Output times (strictly monotone in the direction of integration).
    pub t: Vec<f64>,
    /// States at the output times.
    pub x: Vec<SVector<f64, N>>,
    /// Work counters.
    pub stats: Stats,
    /// Continuous extension over `[t0, tf]` (over `[t0, stopped]` for a stopped run), if the
    /// solver was asked for it.
    pub dense: Option<DenseOutput<N>>,
    /// `Some(t)` when a [`StepObserver`] ended the run at `t` (possibly `t = tf`, asked for on
    /// the last step); `None` when the run reached `tf` on its own. A stopped run's last output
    /// point is `(t, x(t))`, and nothing after `t` is output.
    pub stopped: Option<f64>,
}

impl<const N: usize> Solution<N> {
    /// The last output state (the state at `tf`, or at [`stopped`](Self::stopped), unless
    /// requested output times end earlier).
    pub fn last(&self) -> Option<&SVector<f64, N>> {
        self.x.last()
    }

    /// Component `i` of every output state, e.g. one state's time history.
    pub fn component(&self, i: usize) -> Vec<f64> {
        self.x.iter().map(|x| x[i]).collect()
    }
}
