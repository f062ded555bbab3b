//! Input signals u(t): constants, steps, ramps, sines, chirps, pulses, tables and their sums,
//! products and scalings, with exact time derivatives and the breakpoints a solver steps onto.
//!
//! A model stays autonomous in its inputs; whoever integrates it evaluates `u(t)` with
//! [`Signal::value`]. Rosenbrock methods need `∂f/∂t = f_u·u̇(t)`, which
//! [`Signal::derivative`] gives exactly (analytic, the right-derivative at kinks). Jumps and
//! kinks lower an integrator's order over the step that contains them, so
//! [`Signal::breakpoints`] lists them and the solver ends a step exactly on each.
//!
//! Signals come from code or from the command-line form ([`Signal::parse`], grammar in
//! [`Signal::grammar`]); [`Display`](std::fmt::Display) prints that form back.
//!
//! ```
//! use gearbox_core::Signal;
//!
//! // 20 N·m applied at t = 0.5 s, plus a 5 Hz ripple of 3 N·m.
//! let s: Signal = "step(0.5, 0, 20) + sine(0, 3, 5)".parse().unwrap();
//! assert_eq!(s.value(0.0), 0.0);
//! assert!((s.value(0.55) - (20.0 + 3.0 * (std::f64::consts::TAU * 5.0 * 0.55).sin())).abs() < 1e-12);
//! assert_eq!(s.breakpoints(0.0, 1.0), vec![0.5]);
//! assert_eq!(s.to_string(), "step(0.5, 0, 20) + sine(0, 3, 5)");
//! ```

use std::f64::consts::TAU;
use std::sync::Arc;

mod derives;
mod display;
mod error;
mod lex;
mod parse;
mod table;
#[cfg(test)]
mod tests;

pub use error::SignalError;
pub use table::Table;

/// A time signal `u(t)` (t in seconds; the value in the input's own unit, e.g. N·m or bar).
///
/// Every variant is defined for all real `t`. The parser checks the argument constraints
/// written on each variant; values built directly are taken as given (an invalid one never
/// panics, its value is just whatever the formula gives).
#[derive(Clone)]
pub enum Signal {
    /// The same value at every time.
    Constant(f64),
    /// `before` for `t < time`, `after` for `t ≥ time`.
    Step {
        /// Time of the jump \[s\].
        time: f64,
        /// Value before the jump.
        before: f64,
        /// Value from the jump on.
        after: f64,
    },
    /// `from` for `t ≤ start`, linear to `to` at `t = end`, `to` after. Needs `start < end`.
    Ramp {
        /// Time the ramp leaves `from` \[s\].
        start: f64,
        /// Time the ramp reaches `to` \[s\].
        end: f64,
        /// Value up to `start`.
        from: f64,
        /// Value from `end` on.
        to: f64,
    },
    /// `offset` for `t < start`, else `offset + amplitude·sin(2π·frequency·(t − start) + phase)`
    /// (Modelica's `Blocks.Sources.Sine` with `startTime = start`).
    Sine {
        /// Value before `start`, and the mean after.
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Frequency \[Hz\].
        frequency: f64,
        /// Phase at `t = start` \[rad\].
        phase: f64,
        /// Start time \[s\].
        start: f64,
    },
    /// A linear chirp from `f0` to `f1` over `[0, duration]`: `offset` for `t < 0`, then
    /// `offset + amplitude·sin(2π(f0·t + (f1 − f0)·t²/(2·duration)))`, and after `duration`
    /// a sine at `f1` that continues the phase. Needs `duration > 0`.
    Chirp {
        /// Value before `t = 0`, and the mean after.
        offset: f64,
        /// Amplitude.
        amplitude: f64,
        /// Instantaneous frequency at `t = 0` \[Hz\].
        f0: f64,
        /// Instantaneous frequency at `t = duration` and after \[Hz\].
        f1: f64,
        /// Length of the sweep \[s\].
        duration: f64,
    },
    /// `low` before `start`; from `start` on, `high` during the first `width` seconds of each
    /// `period` and `low` for the rest (Modelica's `Pulse` with `amplitude = high − low`,
    /// `offset = low` and the width as a time). Needs `period > 0` and `0 ≤ width ≤ period`.
    Pulse {
        /// Time of the first rising edge \[s\].
        start: f64,
        /// Period \[s\].
        period: f64,
        /// Time spent at `high` in each period \[s\].
        width: f64,
        /// Value between pulses (and before `start`).
        low: f64,
        /// Value during a pulse.
        high: f64,
    },
    /// Piecewise-linear interpolation through points, constant outside them.
    Table(Table),
    /// The sum of the signals (zero when empty).
    Sum(Vec<Signal>),
    /// The product of two signals.
    Product(Box<Signal>, Box<Signal>),
    /// A constant factor times a signal (`Scale(-1.0, s)` is `−s`).
    Scale(f64, Box<Signal>),
    /// A user function `t ↦ (u(t), u̇(t))`. It has no known breakpoints and no text form.
    Closure(Arc<dyn Fn(f64) -> (f64, f64) + Send + Sync>),
}

impl Signal {
    /// A signal from a function `t ↦ (value, time derivative)`.
    ///
    /// ```
    /// use gearbox_core::Signal;
    /// let s = Signal::closure(|t| (t * t, 2.0 * t));
    /// assert_eq!(s.value_and_derivative(3.0), (9.0, 6.0));
    /// ```
    pub fn closure(f: impl Fn(f64) -> (f64, f64) + Send + Sync + 'static) -> Signal {
        Signal::Closure(Arc::new(f))
    }

    /// The value at time `t` \[s\].
    pub fn value(&self, t: f64) -> f64 {
        match self {
            Signal::Constant(v) => *v,
            Signal::Step {
                time,
                before,
                after,
            } => {
                if t < *time {
                    *before
                } else {
                    *after
                }
            }
            Signal::Ramp {
                start,
                end,
                from,
                to,
            } => {
                if t <= *start {
                    *from
                } else if t >= *end {
                    *to
                } else {
                    from + (to - from) * (t - start) / (end - start)
                }
            }
            Signal::Sine {
                offset,
                amplitude,
                frequency,
                phase,
                start,
            } => {
                if t < *start {
                    *offset
                } else {
                    offset + amplitude * (TAU * frequency * (t - start) + phase).sin()
                }
            }
            Signal::Chirp {
                offset,
                amplitude,
                f0,
                f1,
                duration,
            } => {
                if t < 0.0 {
                    *offset
                } else {
                    offset + amplitude * chirp_phase(*f0, *f1, *duration, t).0.sin()
                }
            }
            Signal::Pulse {
                start,
                period,
                width,
                low,
                high,
            } => {
                if pulse_is_high(*start, *period, *width, t) {
                    *high
                } else {
                    *low
                }
            }
            Signal::Table(table) => table.value(t),
            Signal::Sum(terms) => terms.iter().map(|s| s.value(t)).sum(),
            Signal::Product(a, b) => a.value(t) * b.value(t),
            Signal::Scale(k, s) => k * s.value(t),
            Signal::Closure(f) => f(t).0,
        }
    }

    /// The exact time derivative at `t`: analytic, the right-derivative at a kink; a jump
    /// contributes nothing (the derivative of a step is 0 everywhere).
    pub fn derivative(&self, t: f64) -> f64 {
        self.value_and_derivative(t).1
    }

    /// `(value(t), derivative(t))` in one pass (a product needs both of its factors').
    pub fn value_and_derivative(&self, t: f64) -> (f64, f64) {
        match self {
            Signal::Constant(_) | Signal::Step { .. } | Signal::Pulse { .. } => {
                (self.value(t), 0.0)
            }
            Signal::Ramp {
                start,
                end,
                from,
                to,
            } => {
                let slope = if t >= *start && t < *end {
                    (to - from) / (end - start)
                } else {
                    0.0
                };
                (self.value(t), slope)
            }
            Signal::Sine {
                offset,
                amplitude,
                frequency,
                phase,
                start,
            } => {
                if t < *start {
                    (*offset, 0.0)
                } else {
                    let (s, c) = (TAU * frequency * (t - start) + phase).sin_cos();
                    (offset + amplitude * s, amplitude * TAU * frequency * c)
                }
            }
            Signal::Chirp {
                offset,
                amplitude,
                f0,
                f1,
                duration,
            } => {
                if t < 0.0 {
                    (*offset, 0.0)
                } else {
                    let (phi, dphi) = chirp_phase(*f0, *f1, *duration, t);
                    let (s, c) = phi.sin_cos();
                    (offset + amplitude * s, amplitude * c * dphi)
                }
            }
            Signal::Table(table) => table.value_and_derivative(t),
            Signal::Sum(terms) => terms.iter().fold((0.0, 0.0), |(v, d), s| {
                let (sv, sd) = s.value_and_derivative(t);
                (v + sv, d + sd)
            }),
            /* product rule */
            Signal::Product(a, b) => {
                let (av, ad) = a.value_and_derivative(t);
                let (bv, bd) = b.value_and_derivative(t);
                (av * bv, ad * bv + av * bd)
            }
            Signal::Scale(k, s) => {
                let (v, d) = s.value_and_derivative(t);
                (k * v, k * d)
            }
            Signal::Closure(f) => f(t),
        }
    }

    /// Every time in the open interval `(t0, t1)` \[s\] where the signal or its derivative
    /// jumps, sorted and without duplicates: step times, ramp starts and ends, sine starts,
    /// chirp starts (`t = 0`) and sweep ends (where the second derivative jumps), every pulse
    /// edge, table knots. A part that [`is_constant`](Self::is_constant) adds none, nor does a
    /// closure (its breakpoints are unknown).
    ///
    /// A pulse adds two edges per period, so a short period over a long span gives many
    /// points; with an infinite `t1` a pulse adds none (there would be infinitely many).
    pub fn breakpoints(&self, t0: f64, t1: f64) -> Vec<f64> {
        let mut out = Vec::new();
        if t0 < t1 {
            self.collect_breakpoints(t0, t1, &mut out);
        }
        out.retain(|&t| t0 < t && t < t1);
        out.sort_by(f64::total_cmp);
        out.dedup();
        out
    }

    fn collect_breakpoints(&self, t0: f64, t1: f64, out: &mut Vec<f64>) {
        if self.is_constant() {
            return;
        }
        match self {
            Signal::Constant(_) | Signal::Closure(_) => {}
            Signal::Step { time, .. } => out.push(*time),
            Signal::Ramp { start, end, .. } => out.extend([*start, *end]),
            Signal::Sine { start, .. } => out.push(*start),
            Signal::Chirp { duration, .. } => out.extend([0.0, *duration]),
            Signal::Pulse {
                start,
                period,
                width,
                ..
            } => pulse_edges(*start, *period, *width, t0, t1, out),
            Signal::Table(table) => out.extend(table.times().iter().filter(|&&t| t0 < t && t < t1)),
            Signal::Sum(terms) => terms
                .iter()
                .for_each(|s| s.collect_breakpoints(t0, t1, out)),
            Signal::Product(a, b) => {
                a.collect_breakpoints(t0, t1, out);
                b.collect_breakpoints(t0, t1, out);
            }
            Signal::Scale(_, s) => s.collect_breakpoints(t0, t1, out),
        }
    }

    /// The shortest time over which the signal varies in a way its
    /// [`breakpoints`](Self::breakpoints) do not capture \[s\]: a sine's period, a chirp's
    /// shortest period; `None` for a signal that is constant or linear between its
    /// breakpoints, and for a closure (whose variation is unknown). A simulation samples
    /// its guards finely enough to follow such a signal.
    pub fn time_scale(&self) -> Option<f64> {
        if self.is_constant() {
            return None;
        }
        let min = |a: Option<f64>, b: Option<f64>| match (a, b) {
            (Some(x), Some(y)) => Some(x.min(y)),
            (x, None) => x,
            (None, y) => y,
        };
        match self {
            Signal::Sine { frequency, .. } if frequency.abs() > 0.0 => Some(1.0 / frequency.abs()),
            Signal::Chirp { f0, f1, .. } if f0.abs().max(f1.abs()) > 0.0 => {
                Some(1.0 / f0.abs().max(f1.abs()))
            }
            Signal::Sum(terms) => terms.iter().fold(None, |acc, s| min(acc, s.time_scale())),
            Signal::Product(a, b) => min(a.time_scale(), b.time_scale()),
            Signal::Scale(_, s) => s.time_scale(),
            _ => None,
        }
    }

    /// Whether the signal is the same at every time, judged from its structure: a step with
    /// `before == after`, a zero amplitude, a product with a zero constant factor, a sum of
    /// constants… A closure is never taken as constant.
    pub fn is_constant(&self) -> bool {
        let zero = |s: &Signal| s.is_constant() && s.value(0.0) == 0.0;
        match self {
            Signal::Constant(_) => true,
            Signal::Step { before, after, .. } => before == after,
            Signal::Ramp { from, to, .. } => from == to,
            Signal::Sine {
                amplitude,
                frequency,
                phase,
                ..
            } => *amplitude == 0.0 || (*frequency == 0.0 && *phase == 0.0),
            Signal::Chirp {
                amplitude, f0, f1, ..
            } => *amplitude == 0.0 || (*f0 == 0.0 && *f1 == 0.0),
            Signal::Pulse {
                low, high, width, ..
            } => low == high || *width <= 0.0,
            Signal::Table(table) => table.values().iter().all(|v| *v == table.values()[0]),
            Signal::Sum(terms) => terms.iter().all(Signal::is_constant),
            Signal::Product(a, b) => (a.is_constant() && b.is_constant()) || zero(a) || zero(b),
            Signal::Scale(k, s) => *k == 0.0 || s.is_constant(),
            Signal::Closure(_) => false,
        }
    }
}

/// Phase `φ(t)` \[rad\] of a linear chirp and its rate `φ'(t)` \[rad/s\], for `t ≥ 0`:
/// `φ = 2π(f0·t + (f1 − f0)·t²/(2D))` up to `D`, then `φ(D) + 2π·f1·(t − D)`, so the phase
/// and the instantaneous frequency `φ'/2π` are continuous at `D`.
fn chirp_phase(f0: f64, f1: f64, duration: f64, t: f64) -> (f64, f64) {
    if t <= duration {
        let rate = (f1 - f0) / duration;
        (TAU * (f0 * t + 0.5 * rate * t * t), TAU * (f0 + rate * t))
    } else {
        (
            TAU * (0.5 * (f0 + f1) * duration + f1 * (t - duration)),
            TAU * f1,
        )
    }
}

/// Rising and falling edge of pulse number `k` (from 0). Value and breakpoints both use this
/// one expression, so the value at an edge the solver stepped onto is the value after it.
fn pulse_edge(start: f64, period: f64, width: f64, k: f64) -> (f64, f64) {
    let rise = start + k * period;
    (rise, rise + width)
}

/// Whether a pulse is `high` at `t` (right-continuous at both edges).
fn pulse_is_high(start: f64, period: f64, width: f64, t: f64) -> bool {
    if t < start || width <= 0.0 {
        return false;
    }
    if width >= period {
        return true;
    }
    if !period.is_finite() {
        return t < start + width;
    }
    let mut k = ((t - start) / period).floor();
    // The division may round across an edge; step to the pulse whose rise is ≤ t.
    for _ in 0..2 {
        if t < pulse_edge(start, period, width, k).0 {
            k -= 1.0;
        } else if t >= pulse_edge(start, period, width, k + 1.0).0 {
            k += 1.0;
        }
    }
    let (rise, fall) = pulse_edge(start, period, width, k);
    rise <= t && t < fall
}

/// Pushes the pulse's edges in `(t0, t1)`: the first rise, and both edges of each period
/// unless the pulse never leaves `high` (`width ≥ period`). A constant pulse never gets here.
fn pulse_edges(start: f64, period: f64, width: f64, t0: f64, t1: f64, out: &mut Vec<f64>) {
    out.push(start);
    if width >= period {
        return;
    }
    if !period.is_finite() {
        out.push(start + width);
        return;
    }
    if !t1.is_finite() {
        return;
    }
    let mut k = (((t0.max(start) - start) / period).floor() - 1.0).max(0.0);
    let last = ((t1 - start) / period).ceil() + 1.0;
    // `k + 1 == k` beyond 2⁵³ periods: the edges are no longer distinct numbers there.
    while k <= last && k + 1.0 != k {
        let (rise, fall) = pulse_edge(start, period, width, k);
        out.extend([rise, fall].into_iter().filter(|&e| t0 < e && e < t1));
        k += 1.0;
    }
}
