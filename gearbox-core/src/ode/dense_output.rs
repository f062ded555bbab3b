//! The continuous extension of a solver run: one polynomial per accepted step
//! ([`DenseStep`]), and the whole run ([`DenseOutput`]).
//!
//! The solvers build these (each its own interpolant, [`Interpolant`]); a
//! [`StepObserver`](crate::ode::StepObserver) sees every step's [`DenseStep`] as it is
//! accepted. A private part of [`ode`](mod@crate::ode), which re-exports it.

use nalgebra::SVector;

/// Which continuous extension a [`DenseStep`] evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolant {
    /// MATLAB's `ntrp45`: `y + h Σ bᵢ(s) kᵢ` with the quartic weights of
    /// [`dormand_prince::ODE45_BI`](crate::ode::dormand_prince::ODE45_BI). Coefficients stored:
    /// `[y, k1, k3, k4, k5, k6, k7]`.
    Ode45,
    /// Hairer's DOPRI5 dense output (Hairer, Nørsett & Wanner I, §II.6):
    /// `r1 + θ(r2 + θ'(r3 + θ(r4 + θ' r5)))`, θ' = 1 − θ. Coefficients `[r1, …, r5]`.
    Dopri5,
    /// The continuous output of Rodas (Hairer & Wanner II, §IV.7):
    /// `r1 θ' + θ(r2 + θ'(r3 + θ r4))`. Coefficients `[y_old, y_new, r3, r4]`.
    Rodas,
}

/// The interpolant of one accepted step `[t0, t1]`: a polynomial in `s = (t − t0)/h`.
///
/// Normally `t1 = t0 + h`; a step cut short by a
/// [`StepObserver`](crate::ode::StepObserver) ends earlier, at the event, with its
/// polynomial (and `h`) unchanged (see [`ending_at`](Self::ending_at)).
#[derive(Clone, Debug)]
pub struct DenseStep<const N: usize> {
    t0: f64,
    h: f64,
    t1: f64,
    kind: Interpolant,
    c: [SVector<f64, N>; 7],
}

impl<const N: usize> DenseStep<N> {
    /// A step's interpolant from its coefficients (layout as documented on [`Interpolant`];
    /// unused trailing entries are ignored). It ends at `t0 + h`.
    pub fn new(t0: f64, h: f64, kind: Interpolant, c: [SVector<f64, N>; 7]) -> Self {
        Self {
            t0,
            h,
            t1: t0 + h,
            kind,
            c,
        }
    }

    /// The same polynomial, ending at `t1` instead: a step truncated at an event (`t1`
    /// between `t0` and `t0 + h`), or the solver's exact step end where `t0 + h` differs from
    /// it in the last bit. The caller keeps `t1` in the step; nothing is checked.
    #[inline]
    pub fn ending_at(mut self, t1: f64) -> Self {
        self.t1 = t1;
        self
    }

    /// Start of the step.
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// End of the step: `t0 + h`, or where the step was cut ([`ending_at`](Self::ending_at)).
    pub fn t1(&self) -> f64 {
        self.t1
    }

    /// Signed step size of the polynomial, the `h` in `s = (t − t0)/h`. For a step that was
    /// not cut, `t1 − t0` up to rounding; a truncated step keeps the `h` it was taken with.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Whether the step ends before `t0 + h` (it was cut at an event).
    pub fn is_truncated(&self) -> bool {
        self.t1 != self.t0 + self.h
    }

    /// Which continuous extension this step evaluates.
    pub fn kind(&self) -> Interpolant {
        self.kind
    }

    /// Whether `t` lies in the closed step interval.
    pub fn contains(&self, t: f64) -> bool {
        let (a, b) = ordered(self.t0, self.t1());
        a <= t && t <= b
    }

    /// The interpolated state at `t`. Inside the step this is the solver's continuous
    /// extension; outside it the polynomial is extrapolated (callers that need the span check
    /// use [`DenseOutput::eval`]).
    pub fn eval(&self, t: f64) -> SVector<f64, N> {
        SVector::from_fn(|i, _| self.eval_component(i, t))
    }

    /// Component `i` of the interpolated state at `t` (cheap enough for root finding).
    pub fn eval_component(&self, i: usize, t: f64) -> f64 {
        let s = (t - self.t0) / self.h;
        let c = &self.c;
        match self.kind {
            Interpolant::Ode45 => {
                // Exactly MATLAB's ntrp45split: the same grouping of operations.
                let w = crate::ode::dormand_prince::ode45_weights(s);
                c[0][i]
                    + self.h
                        * (c[1][i] * w[0]
                            + c[2][i] * w[2]
                            + c[3][i] * w[3]
                            + c[4][i] * w[4]
                            + c[5][i] * w[5]
                            + c[6][i] * w[6])
            }
            Interpolant::Dopri5 => {
                let s1 = 1.0 - s;
                c[0][i] + s * (c[1][i] + s1 * (c[2][i] + s * (c[3][i] + s1 * c[4][i])))
            }
            Interpolant::Rodas => {
                let s1 = 1.0 - s;
                c[0][i] * s1 + s * (c[1][i] + s1 * (c[2][i] + s * c[3][i]))
            }
        }
    }
}

pub(crate) fn ordered(a: f64, b: f64) -> (f64, f64) {
    if a <= b { (a, b) } else { (b, a) }
}

/// The continuous extension of a whole run: one [`DenseStep`] per accepted step, in order.
///
/// Use [`eval`](Self::eval) to sample anywhere in the span, or walk
/// [`steps`](Self::steps) to work step by step (each step's polynomial is smooth, so maxima
/// can be bracketed and refined inside a step).
#[derive(Clone, Debug, Default)]
pub struct DenseOutput<const N: usize> {
    steps: Vec<DenseStep<N>>,
}

impl<const N: usize> DenseOutput<N> {
    /// An empty dense output.
    pub fn new() -> Self {
        Self { steps: Vec::new() }
    }

    /// An empty dense output with room for a typical run (128 steps), so that the solvers'
    /// pushes do not regrow and copy it several times.
    pub(crate) fn for_run() -> Self {
        Self {
            steps: Vec::with_capacity(128),
        }
    }

    /// Append the next accepted step (it must start where the previous one ended).
    pub fn push(&mut self, step: DenseStep<N>) {
        self.steps.push(step);
    }

    /// The per-step interpolants, in the order of integration.
    pub fn steps(&self) -> &[DenseStep<N>] {
        &self.steps
    }

    /// Number of steps.
    pub fn len(&self) -> usize {
        self.steps.len()
    }

    /// Whether there are no steps.
    pub fn is_empty(&self) -> bool {
        self.steps.is_empty()
    }

    /// The step boundaries `t0, t1, …, tf` (one more than the number of steps).
    pub fn breakpoints(&self) -> Vec<f64> {
        let mut b = Vec::with_capacity(self.steps.len() + 1);
        if let Some(first) = self.steps.first() {
            b.push(first.t0());
        }
        b.extend(self.steps.iter().map(DenseStep::t1));
        b
    }

    /// The covered span `(t_start, t_end)` in the direction of integration.
    pub fn span(&self) -> Option<(f64, f64)> {
        Some((self.steps.first()?.t0(), self.steps.last()?.t1()))
    }

    /// The index of the step whose interval contains `t`, or `None` outside the span.
    pub fn step_index(&self, t: f64) -> Option<usize> {
        let (a, b) = self.span()?;
        let (lo, hi) = ordered(a, b);
        if !(lo <= t && t <= hi) {
            return None;
        }
        let forward = b >= a;
        // First step whose end is at or beyond t in the direction of integration.
        let idx = self
            .steps
            .partition_point(|s| if forward { s.t1() < t } else { s.t1() > t });
        Some(idx.min(self.steps.len() - 1))
    }

    /// The interpolated state at `t`, or `None` if `t` is outside the span (or NaN). The
    /// span of a run stopped at an event ends at the event.
    pub fn eval(&self, t: f64) -> Option<SVector<f64, N>> {
        let i = self.step_index(t)?;
        Some(self.steps[i].eval(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    #[test]
    fn dense_output_finds_steps_and_rejects_outside() {
        // Two linear "Rodas" steps of y = t: y_old, y_new, r3 = r4 = 0.
        let z = Vector1::zeros();
        let mut d = DenseOutput::<1>::new();
        d.push(DenseStep::new(
            0.0,
            1.0,
            Interpolant::Rodas,
            [Vector1::new(0.0), Vector1::new(1.0), z, z, z, z, z],
        ));
        d.push(DenseStep::new(
            1.0,
            2.0,
            Interpolant::Rodas,
            [Vector1::new(1.0), Vector1::new(3.0), z, z, z, z, z],
        ));
        assert_eq!(d.breakpoints(), vec![0.0, 1.0, 3.0]);
        assert_eq!(d.step_index(0.5), Some(0));
        assert_eq!(d.step_index(1.0), Some(0));
        assert_eq!(d.step_index(2.0), Some(1));
        assert_eq!(d.eval(2.0).unwrap()[0], 2.0);
        assert!(d.eval(-0.1).is_none());
        assert!(d.eval(3.1).is_none());
        assert!(d.eval(f64::NAN).is_none());
    }

    #[test]
    fn a_truncated_step_keeps_its_polynomial_and_ends_the_span() {
        // y = t² as a Rodas step on [0, 2]: y_old = 0, y_new = 4, r3 = −4 (so that
        // θ·(4 − 4(1 − θ)) = 4θ² = t²), r4 = 0.
        let z = Vector1::zeros();
        let full = DenseStep::new(
            0.0,
            2.0,
            Interpolant::Rodas,
            [z, Vector1::new(4.0), Vector1::new(-4.0), z, z, z, z],
        );
        assert!(!full.is_truncated());
        let cut = full.clone().ending_at(1.5);
        assert!(cut.is_truncated());
        assert_eq!((cut.t0(), cut.t1(), cut.h()), (0.0, 1.5, 2.0));
        assert_eq!(cut.eval(1.5), full.eval(1.5));
        assert_eq!(cut.eval(1.5)[0], 2.25);
        assert!(cut.contains(1.5) && !cut.contains(1.6));
        let mut d = DenseOutput::new();
        d.push(cut);
        assert_eq!(d.span(), Some((0.0, 1.5)));
        assert_eq!(d.breakpoints(), vec![0.0, 1.5]);
        assert_eq!(d.eval(1.5).unwrap()[0], 2.25);
        assert!(d.eval(1.5 + 1e-12).is_none());
    }
}
