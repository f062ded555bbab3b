//! Collects a run's output samples, either at every accepted step or at requested times.

use nalgebra::SVector;

use super::dense_output::DenseStep;
use super::observer::push_stop_point;

/// Collects output samples, either at every step or at requested times.
pub(crate) struct Output<'a, const N: usize> {
    times: Option<&'a [f64]>,
    next: usize,
    dir: f64,
    pub(crate) t: Vec<f64>,
    pub(crate) x: Vec<SVector<f64, N>>,
}

impl<'a, const N: usize> Output<'a, N> {
    pub(crate) fn new(times: Option<&'a [f64]>, t0: f64, x0: &SVector<f64, N>, dir: f64) -> Self {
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
    pub(crate) fn step(
        &mut self,
        t_new: f64,
        y_new: &SVector<f64, N>,
        piece: Option<&DenseStep<N>>,
    ) {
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
    pub(crate) fn stop(&mut self, ts: f64, xs: &SVector<f64, N>, piece: &DenseStep<N>) {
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
