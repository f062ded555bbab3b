//! What dopri5 and rodas record of a run: the output samples, either at every accepted step
//! or at requested times, the dense output if asked for, and where an observer stopped it.

use nalgebra::SVector;

use super::dense_output::{DenseOutput, DenseStep};
use super::error::SolveError;
use super::observer::{StepObserver, cut_step, observe, push_stop_point};
use super::solution::{Solution, Stats};

/// Collects output samples, either at every step or at requested times.
struct Output<'a, const N: usize> {
    times: Option<&'a [f64]>,
    next: usize,
    dir: f64,
    t: Vec<f64>,
    x: Vec<SVector<f64, N>>,
}

impl<'a, const N: usize> Output<'a, N> {
    fn new(times: Option<&'a [f64]>, t0: f64, x0: &SVector<f64, N>, dir: f64) -> Self {
        let mut o = Self {
            times,
            next: 0,
            dir,
            t: Vec::new(),
            x: Vec::new(),
        };
        match o.times {
            None => {
                o.t.push(t0);
                o.x.push(*x0);
            }
            Some(ts) => {
                while o.next < ts.len() && ts[o.next] == t0 {
                    o.t.push(t0);
                    o.x.push(*x0);
                    o.next += 1;
                }
            }
        }
        o
    }

    /// Record the accepted step ending at `(t_new, y_new)`; `piece` interpolates inside it.
    fn step(&mut self, t_new: f64, y_new: &SVector<f64, N>, piece: Option<&DenseStep<N>>) {
        match self.times {
            None => {
                self.t.push(t_new);
                self.x.push(*y_new);
            }
            Some(ts) => {
                while self.next < ts.len() && (ts[self.next] - t_new) * self.dir <= 0.0 {
                    let tk = ts[self.next];
                    let xk = match piece {
                        Some(p) if tk != t_new => p.eval(tk),
                        _ => *y_new,
                    };
                    self.t.push(tk);
                    self.x.push(xk);
                    self.next += 1;
                }
            }
        }
    }

    /// End the output at an observer's stop `(ts, xs)` inside the accepted step `piece`:
    /// the requested times up to `ts` (none after), then `(ts, xs)` unless already there.
    fn stop(&mut self, ts: f64, xs: &SVector<f64, N>, piece: &DenseStep<N>) {
        if let Some(times) = self.times {
            while self.next < times.len() && (times[self.next] - ts) * self.dir <= 0.0 {
                let tk = times[self.next];
                self.t.push(tk);
                self.x.push(if tk == ts { *xs } else { piece.eval(tk) });
                self.next += 1;
            }
        }
        push_stop_point(&mut self.t, &mut self.x, ts, xs);
    }
}

/// A run's record: the output samples, the dense output if asked for, and the time an
/// observer stopped the run at.
pub(crate) struct Recorder<'a, const N: usize> {
    out: Output<'a, N>,
    dense: Option<DenseOutput<N>>,
    /// Whether a step's interpolant is needed for the record (dense output or output times).
    need_piece: bool,
    stopped: Option<f64>,
}

impl<'a, const N: usize> Recorder<'a, N> {
    /// The record of a run from `(t0, x0)` in direction `dir`, sampled at `times` (every
    /// step if `None`), with the dense output if `dense_output`.
    pub(crate) fn new(
        times: Option<&'a [f64]>,
        dense_output: bool,
        t0: f64,
        x0: &SVector<f64, N>,
        dir: f64,
    ) -> Self {
        Recorder {
            out: Output::new(times, t0, x0, dir),
            dense: dense_output.then(DenseOutput::for_run),
            need_piece: dense_output || times.is_some(),
            stopped: None,
        }
    }

    /// Record the accepted step ending at `(t_new, y_new)`, whose interpolant `piece` builds
    /// (only when the record or the observer needs it), and show it to `observer`. `true`
    /// when the observer stopped the run inside the step: the record then ends there.
    #[inline]
    pub(crate) fn accept<O: StepObserver<N>>(
        &mut self,
        observer: &mut O,
        t_new: f64,
        y_new: &SVector<f64, N>,
        piece: impl FnOnce() -> DenseStep<N>,
    ) -> Result<bool, SolveError> {
        let mut piece = (self.need_piece || O::WANTS_STEPS).then(piece);
        if let Some(ts) = observe(observer, piece.as_ref())?
            && let Some(p) = piece.take()
        {
            let (p, xs) = cut_step(p, ts, t_new, y_new);
            self.out.stop(ts, &xs, &p);
            if let Some(d) = self.dense.as_mut() {
                d.push(p);
            }
            self.stopped = Some(ts);
            return Ok(true);
        }
        self.out.step(t_new, y_new, piece.as_ref());
        if let (Some(d), Some(p)) = (self.dense.as_mut(), piece) {
            d.push(p);
        }
        Ok(false)
    }

    /// The solution: the record with the run's statistics.
    pub(crate) fn finish(self, mut stats: Stats) -> Solution<N> {
        stats.points = self.out.t.len();
        Solution {
            t: self.out.t,
            x: self.out.x,
            stats,
            dense: self.dense,
            stopped: self.stopped,
        }
    }
}
