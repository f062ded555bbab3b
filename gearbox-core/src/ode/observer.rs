//! The hook between a solver and whoever watches its steps: after every accepted step the
//! solver shows the step's continuous extension to a [`StepObserver`], which says
//! [`StepControl::Continue`] or [`StepControl::Stop`] at a time inside the step (where an
//! event guard changes sign, found on the interpolant). A private part of
//! [`ode`](mod@crate::ode), which re-exports it.

use nalgebra::SVector;

use super::dense_output::{DenseStep, ordered};
use super::error::SolveError;

/// What an observer tells the solver after an accepted step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepControl {
    /// Go on integrating.
    Continue,
    /// End the run at `t`, a time of the step just shown: `t0 < t ≤ t1` in the direction of
    /// integration. A `t` outside the step is clamped into `[t0, t1]` (so `t0` itself is
    /// possible: the step is then kept with zero length); a NaN `t` is
    /// [`SolveError::InvalidInput`]. The run ends with the state `step.eval(t)`, or exactly
    /// the step's end state when `t = t1`; see [`Solution::stopped`](super::Solution::stopped).
    Stop {
        /// Where the run ends.
        t: f64,
    },
}

/// Called after every accepted step with the step's continuous extension.
///
/// The steps come in order and are contiguous (each starts where the previous one ended,
/// the first at `t0`), one per [`Stats::steps`](super::Stats::steps). Each is shown before
/// its output points are recorded, so a [`StepControl::Stop`] inside it drops those after
/// the stop. The solver builds the [`DenseStep`] from the step's stages whether or not dense
/// output was asked for (a few vector copies).
///
/// Any `FnMut(&DenseStep<N>) -> StepControl` closure is an observer. The trait has an
/// associated constant, so it is not dyn-compatible: for dynamic dispatch pass a
/// `&mut dyn FnMut(&DenseStep<N>) -> StepControl`.
///
/// ```
/// use gearbox_core::nalgebra::Vector2;
/// use gearbox_core::reference_problems::harmonic_oscillator;
/// use gearbox_core::{DenseStep, Dopri5Options, StepControl, dopri5_observed};
///
/// // Stop where x = cos t falls through 0 (t = π/2), bisecting on the step's interpolant.
/// let mut guard = |s: &DenseStep<2>| {
///     let g = |t: f64| s.eval_component(0, t);
///     let (mut a, mut b) = (s.t0(), s.t1());
///     if g(a) <= 0.0 || g(b) > 0.0 {
///         return StepControl::Continue;
///     }
///     for _ in 0..60 {
///         let m = 0.5 * (a + b);
///         if g(m) > 0.0 { a = m } else { b = m }
///     }
///     StepControl::Stop { t: b }
/// };
/// let p = harmonic_oscillator();
/// let opts = Dopri5Options::with_tolerances(1e-10, 1e-12);
/// let sol = dopri5_observed(&p.system, 0.0, 5.0, Vector2::new(1.0, 0.0), &opts, &mut guard)
///     .unwrap();
/// let t_star = sol.stopped.unwrap();
/// assert!((t_star - std::f64::consts::FRAC_PI_2).abs() < 1e-8);
/// assert_eq!(*sol.t.last().unwrap(), t_star);
/// assert!(sol.dense.unwrap().eval(t_star + 1e-6).is_none());
/// ```
pub trait StepObserver<const N: usize> {
    /// Whether the solver must build the steps and call [`accepted`](Self::accepted) at all.
    /// `true` unless the observer ignores every step, as [`NoObserver`] does: with `false`
    /// the observer is never called and the solver does no work for it (the value is a
    /// constant, so the code for it is not even compiled in).
    const WANTS_STEPS: bool = true;

    /// Look at the accepted step `step` (from `step.t0()` to `step.t1()`) and say whether
    /// to go on.
    fn accepted(&mut self, step: &DenseStep<N>) -> StepControl;
}

/// The observer that never stops (what [`ode45`](crate::ode45()), [`dopri5`](crate::dopri5())
/// and [`rodas`](crate::rodas()) use): it costs nothing, see
/// [`StepObserver::WANTS_STEPS`].
#[derive(Clone, Copy, Debug, Default)]
pub struct NoObserver;

impl<const N: usize> StepObserver<N> for NoObserver {
    const WANTS_STEPS: bool = false;

    #[inline(always)]
    fn accepted(&mut self, _step: &DenseStep<N>) -> StepControl {
        StepControl::Continue
    }
}

impl<F: FnMut(&DenseStep<N>) -> StepControl, const N: usize> StepObserver<N> for F {
    #[inline]
    fn accepted(&mut self, step: &DenseStep<N>) -> StepControl {
        self(step)
    }
}

/// Show the accepted step `piece` to the observer: `Some(t)` if it stops the run at `t`
/// (clamped into the step). Without [`StepObserver::WANTS_STEPS`] this is `Ok(None)` at
/// compile time; `piece` is `Some` whenever the observer wants steps.
#[inline(always)]
pub(crate) fn observe<O: StepObserver<N>, const N: usize>(
    observer: &mut O,
    piece: Option<&DenseStep<N>>,
) -> Result<Option<f64>, SolveError> {
    if !O::WANTS_STEPS {
        return Ok(None);
    }
    let Some(p) = piece else { return Ok(None) };
    match observer.accepted(p) {
        StepControl::Continue => Ok(None),
        StepControl::Stop { t } if t.is_nan() => Err(SolveError::InvalidInput {
            what: format!(
                "the step observer asked to stop at t = NaN in the step [{}, {}]",
                p.t0(),
                p.t1()
            ),
        }),
        StepControl::Stop { t } => {
            let (lo, hi) = ordered(p.t0(), p.t1());
            Ok(Some(t.clamp(lo, hi)))
        }
    }
}

/// The accepted step `piece` (ending at `(t_new, y_new)`) cut at the stop `ts`: the step
/// ending there and the state there (`y_new` itself when `ts = t_new`).
pub(crate) fn cut_step<const N: usize>(
    piece: DenseStep<N>,
    ts: f64,
    t_new: f64,
    y_new: &SVector<f64, N>,
) -> (DenseStep<N>, SVector<f64, N>) {
    if ts == t_new {
        (piece, *y_new)
    } else {
        let p = piece.ending_at(ts);
        let xs = p.eval(ts);
        (p, xs)
    }
}

/// Append the stop point `(ts, xs)` as the last output point, unless the output already
/// ends exactly at `ts`.
pub(crate) fn push_stop_point<const N: usize>(
    t: &mut Vec<f64>,
    x: &mut Vec<SVector<f64, N>>,
    ts: f64,
    xs: &SVector<f64, N>,
) {
    if t.last() != Some(&ts) {
        t.push(ts);
        x.push(*xs);
    }
}
