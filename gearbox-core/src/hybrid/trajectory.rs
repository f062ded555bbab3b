//! A simulated run: output points, the segments of one mode each with their continuous
//! extension, the events between them, and integrals of a state over the run.

use nalgebra::SVector;

use super::events::Event;
use crate::model::SwitchMode;
use crate::ode::{DenseOutput, DenseStep, Stats};

/// One stretch of a run in one mode.
#[derive(Clone, Debug)]
pub struct Segment<const N: usize> {
    /// Start and end time.
    pub t0: f64,
    /// End time.
    pub t1: f64,
    /// The mode.
    pub mode: SwitchMode,
    /// The solver's continuous extension over the segment.
    pub dense: DenseOutput<N>,
}

/// A simulated run.
#[derive(Clone, Debug)]
pub struct Trajectory<const N: usize> {
    /// Output times: the solver's points of every segment; a time repeats at an event or a
    /// breakpoint (the state before and after the switch, which is the same state).
    pub t: Vec<f64>,
    /// States at the output times.
    pub x: Vec<SVector<f64, N>>,
    /// The segment (index into [`segments`](Self::segments)) of each output point.
    pub segment: Vec<usize>,
    /// The segments, in order.
    pub segments: Vec<Segment<N>>,
    /// Every change of phase, in order.
    pub events: Vec<Event>,
    /// Work over all segments (`points` is `t.len()`).
    pub stats: Stats,
}

impl<const N: usize> Trajectory<N> {
    /// The mode at output point `i`.
    pub fn mode_at(&self, i: usize) -> SwitchMode {
        self.segments[self.segment[i]].mode
    }

    /// The state and mode at time `t` from the continuous extension (the later segment at a
    /// switch), or `None` outside the run.
    pub fn sample(&self, t: f64) -> Option<(SVector<f64, N>, SwitchMode)> {
        let seg = self
            .segments
            .iter()
            .rev()
            .find(|s| s.t0 <= t && t <= s.t1)
            .or_else(|| self.segments.iter().find(|s| s.t0 <= t && t <= s.t1))?;
        Some((seg.dense.eval(t)?, seg.mode))
    }

    /// `∫ x_i dt` from the start to every output time (an angle from its speed, where the
    /// train keeps no absolute angle): [`integral_at`](Self::integral_at) the output times.
    pub fn integral(&self, i: usize) -> Vec<f64> {
        self.integral_at(i, &self.t)
    }

    /// `∫ x_i dt` from the start to each of `times`, which must be non-decreasing, by
    /// 5-point Gauss–Legendre on every step's interpolant: exact for the solvers'
    /// polynomials of degree ≤ 9. A time before the start gives 0, one after the end the
    /// integral over the whole run. One pass over the steps: O(steps + times).
    pub fn integral_at(&self, i: usize, times: &[f64]) -> Vec<f64> {
        const GX: [f64; 5] = [
            -0.906_179_845_938_664,
            -0.538_469_310_105_683,
            0.0,
            0.538_469_310_105_683,
            0.906_179_845_938_664,
        ];
        const GW: [f64; 5] = [
            0.236_926_885_056_189,
            0.478_628_670_499_366,
            0.568_888_888_888_889,
            0.478_628_670_499_366,
            0.236_926_885_056_189,
        ];
        let quad = |s: &DenseStep<N>, a: f64, b: f64| -> f64 {
            let (m, r) = (0.5 * (a + b), 0.5 * (b - a));
            GX.iter()
                .zip(GW)
                .map(|(x, w)| w * s.eval_component(i, m + r * x))
                .sum::<f64>()
                * r
        };
        let mut steps = self.segments.iter().flat_map(|seg| seg.dense.steps());
        let mut current = steps.next();
        // The integral up to the start of `current`.
        let mut base = 0.0;
        let mut out = Vec::with_capacity(times.len());
        for &t in times {
            while let Some(s) = current.filter(|s| s.t1() <= t) {
                base += quad(s, s.t0(), s.t1());
                current = steps.next();
            }
            let partial = match current {
                Some(s) if s.t0() < t => quad(s, s.t0(), t),
                _ => 0.0,
            };
            out.push(base + partial);
        }
        out
    }
}
