//! The step observer on all three solvers: the steps it sees, and runs it stops at a level
//! crossing located on the interpolant, at a step end, or outside the step.

use std::f64::consts::PI;

use nalgebra::Vector2;

use super::*;
use crate::ode::dopri5::{Dopri5Options, dopri5, dopri5_observed};
use crate::ode::ode45::{Ode45Options, ode45, ode45_observed};
use crate::ode::reference_problems::{self as rp, HarmonicOscillator};
use crate::ode::rodas::{RodasOptions, rodas, rodas_observed};

#[derive(Clone, Copy, Debug)]
enum Which {
    Ode45,
    Dopri5,
    Rodas,
}

const ALL: [Which; 3] = [Which::Ode45, Which::Dopri5, Which::Rodas];

/// What a run asks for besides the solver: output `times` (dopri5 and rodas; ode45 always
/// gives its `Refine` 4 output) and dense output.
#[derive(Clone, Default)]
struct Ask {
    times: Option<Vec<f64>>,
    dense: bool,
}

fn oscillator() -> HarmonicOscillator {
    rp::harmonic_oscillator().system
}

/// The oscillator `(cos t, −sin t)` from `(t0, x0)` to `tf` with `observer`.
fn solve_observed<O: StepObserver<2>>(
    which: Which,
    t0: f64,
    tf: f64,
    x0: Vector2<f64>,
    ask: &Ask,
    observer: &mut O,
) -> Result<Solution<2>, SolveError> {
    let sys = oscillator();
    match which {
        Which::Ode45 => {
            let o = Ode45Options {
                rtol: 1e-6,
                atol: 1e-9,
                dense_output: ask.dense,
                ..Ode45Options::default()
            };
            ode45_observed(&sys, t0, tf, x0, &o, observer)
        }
        Which::Dopri5 => {
            let o = Dopri5Options {
                times: ask.times.clone(),
                dense_output: ask.dense,
                ..Dopri5Options::with_tolerances(1e-8, 1e-10)
            };
            dopri5_observed(&sys, t0, tf, x0, &o, observer)
        }
        Which::Rodas => {
            let o = RodasOptions {
                times: ask.times.clone(),
                dense_output: ask.dense,
                ..RodasOptions::with_tolerances(1e-8, 1e-10)
            };
            rodas_observed(&sys, t0, tf, x0, &o, observer)
        }
    }
}

fn solve(which: Which, t0: f64, tf: f64, x0: Vector2<f64>, ask: &Ask) -> Solution<2> {
    solve_observed(which, t0, tf, x0, ask, &mut NoObserver).unwrap()
}

/// The plain entry points, to check that `NoObserver` through `*_observed` is them.
fn solve_plain(which: Which, tf: f64, ask: &Ask) -> Solution<2> {
    let (sys, x0) = (oscillator(), Vector2::new(1.0, 0.0));
    match which {
        Which::Ode45 => {
            let o = Ode45Options {
                rtol: 1e-6,
                atol: 1e-9,
                dense_output: ask.dense,
                ..Ode45Options::default()
            };
            ode45(&sys, 0.0, tf, x0, &o)
        }
        Which::Dopri5 => {
            let o = Dopri5Options {
                times: ask.times.clone(),
                dense_output: ask.dense,
                ..Dopri5Options::with_tolerances(1e-8, 1e-10)
            };
            dopri5(&sys, 0.0, tf, x0, &o)
        }
        Which::Rodas => {
            let o = RodasOptions {
                times: ask.times.clone(),
                dense_output: ask.dense,
                ..RodasOptions::with_tolerances(1e-8, 1e-10)
            };
            rodas(&sys, 0.0, tf, x0, &o)
        }
    }
    .unwrap()
}

/// Stops where `x₀` crosses `level`, located by bisection on the step's interpolant; records
/// every step it is shown.
struct Crossing {
    level: f64,
    seen: Vec<(f64, f64)>,
    stop: Option<(f64, Vector2<f64>)>,
}

impl Crossing {
    fn at(level: f64) -> Self {
        Self {
            level,
            seen: Vec::new(),
            stop: None,
        }
    }
}

impl StepObserver<2> for Crossing {
    fn accepted(&mut self, step: &DenseStep<2>) -> StepControl {
        assert!(self.stop.is_none(), "shown a step after stopping");
        self.seen.push((step.t0(), step.t1()));
        let above = |t: f64| step.eval_component(0, t) > self.level;
        let (mut a, mut b) = (step.t0(), step.t1());
        if above(a) == above(b) {
            return StepControl::Continue;
        }
        // Keep above(a) != above(b); b ends on the far side of the crossing.
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if m == a || m == b {
                break;
            }
            if above(m) == above(a) { a = m } else { b = m }
        }
        self.stop = Some((b, step.eval(b)));
        StepControl::Stop { t: b }
    }
}

/// Continues, recording every step.
#[derive(Default)]
struct Recorder(Vec<(f64, f64)>);

impl StepObserver<2> for Recorder {
    fn accepted(&mut self, step: &DenseStep<2>) -> StepControl {
        self.0.push((step.t0(), step.t1()));
        StepControl::Continue
    }
}

/// Stops on step `k` (1-based) at `at(step)`.
fn stop_on_step(
    k: usize,
    at: impl Fn(&DenseStep<2>) -> f64,
) -> impl FnMut(&DenseStep<2>) -> StepControl {
    let mut n = 0;
    move |s| {
        n += 1;
        if n == k {
            StepControl::Stop { t: at(s) }
        } else {
            StepControl::Continue
        }
    }
}

fn asks() -> [Ask; 3] {
    [
        Ask::default(),
        Ask {
            dense: true,
            ..Ask::default()
        },
        Ask {
            times: Some((0..=20).map(|i| 0.25 * i as f64).collect()),
            dense: false,
        },
    ]
}

#[test]
fn the_observer_sees_every_accepted_step_in_order_and_changes_nothing() {
    for which in ALL {
        for ask in asks() {
            let plain = solve_plain(which, 5.0, &ask);
            let mut rec = Recorder::default();
            let x0 = Vector2::new(1.0, 0.0);
            let sol = solve_observed(which, 0.0, 5.0, x0, &ask, &mut rec).unwrap();
            // Bit for bit the run without an observer.
            assert_eq!(
                (&sol.t, &sol.x, sol.stats),
                (&plain.t, &plain.x, plain.stats)
            );
            assert_eq!(sol.stopped, None);
            let steps = &rec.0;
            assert_eq!(steps.len(), sol.stats.steps, "{which:?}");
            assert_eq!(steps[0].0, 0.0);
            assert_eq!(steps.last().unwrap().1, 5.0);
            for w in steps.windows(2) {
                assert_eq!(w[1].0, w[0].1, "{which:?}: not contiguous");
                assert!(w[1].1 > w[1].0);
            }
            if let Some(d) = &sol.dense {
                let b: Vec<f64> = d.steps().iter().map(DenseStep::t1).collect();
                assert_eq!(b, steps.iter().map(|s| s.1).collect::<Vec<_>>());
                assert_eq!(d.breakpoints(), plain.dense.as_ref().unwrap().breakpoints());
            }
        }
    }
}

#[test]
fn a_stop_at_a_level_crossing_ends_the_run_there_and_a_restart_continues() {
    let exact = oscillator();
    for which in ALL {
        for ask in asks() {
            let plain = solve(which, 0.0, 5.0, Vector2::new(1.0, 0.0), &ask);
            let mut obs = Crossing::at(0.5);
            let x0 = Vector2::new(1.0, 0.0);
            let sol = solve_observed(which, 0.0, 5.0, x0, &ask, &mut obs).unwrap();
            let (ts, xs) = obs.stop.unwrap();
            assert!((ts - PI / 3.0).abs() < 1e-6, "{which:?}: t* = {ts}");
            assert_eq!(sol.stopped, Some(ts));
            assert_eq!(obs.seen.len(), sol.stats.steps);
            // The last output point is (t*, x(t*)), nothing comes after it, and every
            // point before it is the uninterrupted run's.
            assert_eq!((*sol.t.last().unwrap(), *sol.last().unwrap()), (ts, xs));
            assert_eq!(sol.stats.points, sol.t.len());
            let n = sol.t.len() - 1;
            assert!(sol.t[..n].iter().all(|&t| t < ts));
            assert_eq!((&sol.t[..n], &sol.x[..n]), (&plain.t[..n], &plain.x[..n]));
            assert!(plain.t[n] > ts, "{which:?}: an output point was dropped");
            if let (Some(times), false) = (&ask.times, matches!(which, Which::Ode45)) {
                let wanted: Vec<f64> = times.iter().copied().filter(|&t| t <= ts).collect();
                assert_eq!(&sol.t[..n], &wanted[..]);
            }
            // The dense output ends at t*, on the truncated last step.
            if let Some(d) = &sol.dense {
                assert_eq!(d.len(), sol.stats.steps);
                assert_eq!(d.span(), Some((0.0, ts)));
                assert!(d.steps().last().unwrap().is_truncated());
                assert_eq!(d.eval(ts), Some(xs));
                assert!(d.eval(ts + 1e-9).is_none());
            }
            // A restart from (t*, x(t*)) continues to tf (with the output times still due).
            let rest_ask = Ask {
                times: ask
                    .times
                    .as_ref()
                    .map(|ts_| ts_.iter().copied().filter(|&t| t > ts).collect()),
                ..ask.clone()
            };
            let rest = solve(which, ts, 5.0, xs, &rest_ask);
            for (t, x) in rest.t.iter().zip(&rest.x) {
                let err = (x - exact.exact(*t)).amax();
                assert!(
                    err < 1e-5,
                    "{which:?}: restarted run off by {err:e} at t = {t}"
                );
            }
            assert_eq!(rest.stopped, None);
            assert_eq!(*rest.t.last().unwrap(), 5.0);
            let err = (rest.last().unwrap() - exact.exact(5.0)).amax();
            assert!(err < 1e-5, "{which:?}: restarted run off by {err:e}");
        }
    }
}

#[test]
fn a_stop_works_backwards_too() {
    for which in ALL {
        let ask = Ask {
            dense: true,
            ..Ask::default()
        };
        let mut obs = Crossing::at(0.5);
        let x0 = Vector2::new(1.0, 0.0);
        let sol = solve_observed(which, 0.0, -5.0, x0, &ask, &mut obs).unwrap();
        let (ts, xs) = obs.stop.unwrap();
        assert!((ts + PI / 3.0).abs() < 1e-6, "{which:?}: t* = {ts}");
        assert_eq!(sol.stopped, Some(ts));
        assert_eq!((*sol.t.last().unwrap(), *sol.last().unwrap()), (ts, xs));
        assert!(sol.t.windows(2).all(|w| w[1] < w[0]));
        let d = sol.dense.as_ref().unwrap();
        assert_eq!(d.span(), Some((0.0, ts)));
        assert!(d.eval(ts - 1e-9).is_none() && d.eval(ts).is_some());
    }
}

#[test]
fn ode45_keeps_the_refine_points_before_the_stop() {
    let ask = Ask::default();
    let plain = solve(Which::Ode45, 0.0, 5.0, Vector2::new(1.0, 0.0), &ask);
    // cos t = 0.4 at t = 1.159, past the middle of the step [1.030, 1.240]: two refine
    // points come before the stop, one after.
    let mut obs = Crossing::at(0.4);
    let sol = solve_observed(
        Which::Ode45,
        0.0,
        5.0,
        Vector2::new(1.0, 0.0),
        &ask,
        &mut obs,
    );
    let sol = sol.unwrap();
    let (ts, _) = obs.stop.unwrap();
    let (a, b) = *obs.seen.last().unwrap();
    let kept = (1..4)
        .filter(|&j| a + (b - a) * (j as f64 / 4.0) <= ts)
        .count();
    // 1 + 4 per whole step, the refine points of the cut step before t*, then t*.
    assert_eq!(sol.t.len(), 1 + 4 * (sol.stats.steps - 1) + kept + 1);
    assert_eq!(sol.stats.points, sol.t.len());
    let n = sol.t.len() - 1;
    assert_eq!(&sol.t[..n], &plain.t[..n]);
    assert_eq!(&sol.x[..n], &plain.x[..n]);
    assert_eq!(kept, 2, "t* = {ts} in [{a}, {b}]");
}

#[test]
fn a_stop_at_a_step_end_keeps_the_step_whole() {
    for which in ALL {
        let ask = Ask {
            dense: true,
            ..Ask::default()
        };
        let plain = solve(which, 0.0, 5.0, Vector2::new(1.0, 0.0), &ask);
        let mut obs = stop_on_step(3, DenseStep::t1);
        let x0 = Vector2::new(1.0, 0.0);
        let sol = solve_observed(which, 0.0, 5.0, x0, &ask, &mut obs).unwrap();
        let per_step = if matches!(which, Which::Ode45) { 4 } else { 1 };
        let n = 1 + 3 * per_step;
        // Exactly the first three steps of the uninterrupted run, the last one whole.
        assert_eq!((&sol.t[..], &sol.x[..]), (&plain.t[..n], &plain.x[..n]));
        let t3 = plain.dense.as_ref().unwrap().steps()[2].t1();
        assert_eq!(sol.stopped, Some(t3));
        let d = sol.dense.as_ref().unwrap();
        assert_eq!(d.len(), 3);
        assert!(!d.steps()[2].is_truncated());
        assert!(d.eval(t3).is_some() && d.eval(t3 + 1e-12).is_none());
        let rest = solve(which, t3, 5.0, *sol.last().unwrap(), &ask);
        assert!((rest.last().unwrap() - oscillator().exact(5.0)).amax() < 1e-5);
    }
}

#[test]
fn a_stop_outside_the_step_is_clamped_and_nan_is_an_error() {
    let x0 = Vector2::new(1.0, 0.0);
    for which in ALL {
        let ask = Ask {
            dense: true,
            ..Ask::default()
        };
        let plain = solve(which, 0.0, 5.0, x0, &ask);
        let steps = plain.dense.as_ref().unwrap().steps();
        // Beyond the step: its end.
        let mut beyond = stop_on_step(2, |_| f64::INFINITY);
        let sol = solve_observed(which, 0.0, 5.0, x0, &ask, &mut beyond).unwrap();
        let per_step = if matches!(which, Which::Ode45) { 4 } else { 1 };
        assert_eq!(sol.stopped, Some(steps[1].t1()));
        assert_eq!(sol.t[..], plain.t[..1 + 2 * per_step]);
        assert_eq!(sol.last(), Some(&plain.x[2 * per_step]));
        // Before the step: its start, where the output already ends; the step is kept with
        // zero length.
        let mut before = stop_on_step(2, |_| -1.0);
        let sol = solve_observed(which, 0.0, 5.0, x0, &ask, &mut before).unwrap();
        let t1 = steps[0].t1();
        assert_eq!(sol.stopped, Some(t1));
        assert_eq!(*sol.t.last().unwrap(), t1);
        assert_eq!(sol.t.iter().filter(|&&t| t == t1).count(), 1);
        let d = sol.dense.as_ref().unwrap();
        assert_eq!((d.len(), d.span()), (2, Some((0.0, t1))));
        let mut nan = stop_on_step(1, |_| f64::NAN);
        let r = solve_observed(which, 0.0, 5.0, x0, &ask, &mut nan);
        assert!(matches!(r, Err(SolveError::InvalidInput { .. })), "{r:?}");
    }
}

#[test]
fn a_dyn_closure_is_an_observer() {
    let mut n = 0;
    let mut count = |_: &DenseStep<2>| {
        n += 1;
        StepControl::Continue
    };
    let mut obs: &mut dyn FnMut(&DenseStep<2>) -> StepControl = &mut count;
    let x0 = Vector2::new(1.0, 0.0);
    let sol = solve_observed(Which::Dopri5, 0.0, 5.0, x0, &Ask::default(), &mut obs).unwrap();
    assert_eq!(n, sol.stats.steps);
}
