//! `Debug` and `PartialEq` as `#[derive]` would write them, by hand because a closure has
//! neither: it prints as `Closure(..)` and equals only itself (the same `Arc`).

use std::fmt::{self, Debug, Formatter};
use std::sync::Arc;

use super::Signal;

/// As `#[derive(Debug)]` would print it; a closure prints as `Closure(..)`.
impl Debug for Signal {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        match self {
            Signal::Constant(v) => f.debug_tuple("Constant").field(v).finish(),
            Signal::Step {
                time,
                before,
                after,
            } => f
                .debug_struct("Step")
                .field("time", time)
                .field("before", before)
                .field("after", after)
                .finish(),
            Signal::Ramp {
                start,
                end,
                from,
                to,
            } => f
                .debug_struct("Ramp")
                .field("start", start)
                .field("end", end)
                .field("from", from)
                .field("to", to)
                .finish(),
            Signal::Sine {
                offset,
                amplitude,
                frequency,
                phase,
                start,
            } => f
                .debug_struct("Sine")
                .field("offset", offset)
                .field("amplitude", amplitude)
                .field("frequency", frequency)
                .field("phase", phase)
                .field("start", start)
                .finish(),
            Signal::Chirp {
                offset,
                amplitude,
                f0,
                f1,
                duration,
            } => f
                .debug_struct("Chirp")
                .field("offset", offset)
                .field("amplitude", amplitude)
                .field("f0", f0)
                .field("f1", f1)
                .field("duration", duration)
                .finish(),
            Signal::Pulse {
                start,
                period,
                width,
                low,
                high,
            } => f
                .debug_struct("Pulse")
                .field("start", start)
                .field("period", period)
                .field("width", width)
                .field("low", low)
                .field("high", high)
                .finish(),
            Signal::Table(t) => f.debug_tuple("Table").field(t).finish(),
            Signal::Sum(terms) => f.debug_tuple("Sum").field(terms).finish(),
            Signal::Product(a, b) => f.debug_tuple("Product").field(a).field(b).finish(),
            Signal::Scale(k, s) => f.debug_tuple("Scale").field(k).field(s).finish(),
            Signal::Closure(_) => f.write_str("Closure(..)"),
        }
    }
}

/// Structural equality; closures are equal when they are the same `Arc`.
impl PartialEq for Signal {
    fn eq(&self, other: &Signal) -> bool {
        use Signal as S;
        match (self, other) {
            (S::Constant(a), S::Constant(b)) => a == b,
            (
                S::Step {
                    time: a,
                    before: b,
                    after: c,
                },
                S::Step {
                    time: x,
                    before: y,
                    after: z,
                },
            ) => (a, b, c) == (x, y, z),
            (
                S::Ramp {
                    start: a,
                    end: b,
                    from: c,
                    to: d,
                },
                S::Ramp {
                    start: w,
                    end: x,
                    from: y,
                    to: z,
                },
            ) => (a, b, c, d) == (w, x, y, z),
            (
                S::Sine {
                    offset: a,
                    amplitude: b,
                    frequency: c,
                    phase: d,
                    start: e,
                },
                S::Sine {
                    offset: v,
                    amplitude: w,
                    frequency: x,
                    phase: y,
                    start: z,
                },
            ) => (a, b, c, d, e) == (v, w, x, y, z),
            (
                S::Chirp {
                    offset: a,
                    amplitude: b,
                    f0: c,
                    f1: d,
                    duration: e,
                },
                S::Chirp {
                    offset: v,
                    amplitude: w,
                    f0: x,
                    f1: y,
                    duration: z,
                },
            ) => (a, b, c, d, e) == (v, w, x, y, z),
            (
                S::Pulse {
                    start: a,
                    period: b,
                    width: c,
                    low: d,
                    high: e,
                },
                S::Pulse {
                    start: v,
                    period: w,
                    width: x,
                    low: y,
                    high: z,
                },
            ) => (a, b, c, d, e) == (v, w, x, y, z),
            (S::Table(a), S::Table(b)) => a == b,
            (S::Sum(a), S::Sum(b)) => a == b,
            (S::Product(a, b), S::Product(x, y)) => a == x && b == y,
            (S::Scale(k, a), S::Scale(l, b)) => k == l && a == b,
            (S::Closure(a), S::Closure(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}
