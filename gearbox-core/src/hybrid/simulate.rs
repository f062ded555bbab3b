//! Simulation with input signals and switching elements: the run is cut into segments at the
//! signals' breakpoints (a step's jump, a table's kink) and at events (a guard of the
//! current mode changing sign), each integrated by one of the three solvers in one mode;
//! between segments the mode is decided again ([`complementarity`]).

use nalgebra::SVector;
use thiserror::Error;

use super::complementarity::{self, ModeError, ModeOptions};
use super::events::{Event, EventKind};
use super::guards::{GUARD_SAMPLES_PER_SCALE, Guards};
use super::signal_plant::{MAX_INPUTS, SignalPlant};
use super::trajectory::{Segment, Trajectory};
use crate::model::{Model, SwitchKind, SwitchMode};
use crate::ode::dopri5::{Dopri5Options, dopri5_observed};
use crate::ode::ode45::{Ode45Options, ode45_observed};
use crate::ode::rodas::{RodasOptions, rodas_observed};
use crate::ode::system::OdeSystem;
use crate::ode::{Solution, SolveError, Stats, StepObserver};
use crate::signal::Signal;

/// Which solver integrates the segments, with its options.
#[derive(Clone, Debug, PartialEq)]
pub enum Method {
    /// MATLAB's ode45 (each segment a fresh run, as a MATLAB event loop restarts ode45).
    Ode45(Ode45Options),
    /// Dormand–Prince with Hairer's step control.
    Dopri5(Dopri5Options),
    /// Rodas4 with the exact Jacobian (stiff).
    Rodas(RodasOptions),
}

impl Method {
    /// MATLAB's ode45 with its defaults (rtol 1e-3, atol 1e-6), tolerances overridden
    /// where given.
    pub fn ode45(rtol: Option<f64>, atol: Option<f64>) -> Self {
        let d = Ode45Options::matlab();
        Method::Ode45(Ode45Options {
            rtol: rtol.unwrap_or(d.rtol),
            atol: atol.unwrap_or(d.atol),
            ..d
        })
    }

    /// Dormand–Prince with its defaults (rtol 1e-6, atol 1e-9), tolerances overridden
    /// where given.
    pub fn dopri5(rtol: Option<f64>, atol: Option<f64>) -> Self {
        let d = Dopri5Options::default();
        Method::Dopri5(Dopri5Options::with_tolerances(
            rtol.unwrap_or(d.rtol),
            atol.unwrap_or(d.atol),
        ))
    }

    /// Rodas4 with its defaults (rtol 1e-6, atol 1e-9), tolerances overridden where given.
    pub fn rodas(rtol: Option<f64>, atol: Option<f64>) -> Self {
        let d = RodasOptions::default();
        Method::Rodas(RodasOptions::with_tolerances(
            rtol.unwrap_or(d.rtol),
            atol.unwrap_or(d.atol),
        ))
    }

    /// The relative and absolute tolerances.
    pub fn tolerances(&self) -> (f64, f64) {
        match self {
            Method::Ode45(o) => (o.rtol, o.atol),
            Method::Dopri5(o) => (o.rtol, o.atol),
            Method::Rodas(o) => (o.rtol, o.atol),
        }
    }
}

/// Options of [`simulate`].
#[derive(Clone, Debug, PartialEq)]
pub struct SimOptions {
    /// The solver. Default: `Dopri5` with its defaults (rtol 1e-6, atol 1e-9).
    pub method: Method,
    /// The mode decision. Default [`ModeOptions::default`].
    pub modes: ModeOptions,
    /// Events are located to `event_tol·max(|t|, 1)` in time. Default `1e-12`.
    pub event_tol: f64,
    /// Interior points of each step at which the guards are also evaluated. Default `3`.
    /// A step longer than a sixteenth of the shortest [`Signal::time_scale`] of the inputs
    /// gets more, so that a guard driven by an oscillating input (a stuck train, whose state
    /// is constant and whose steps are long) is seen between the step's ends.
    pub guard_points: usize,
    /// Most events (and breakpoints) in a run; more is a chattering model. Default `100_000`.
    pub max_events: usize,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            method: Method::Dopri5(Dopri5Options::default()),
            modes: ModeOptions::default(),
            event_tol: 1e-12,
            guard_points: 3,
            max_events: 100_000,
        }
    }
}

/// Why a simulation failed.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SimError {
    /// A solver failed in a segment.
    #[error("{0}")]
    Solve(#[from] SolveError),
    /// No consistent mode.
    #[error("{0}")]
    Mode(#[from] ModeError),
    /// Too many events.
    #[error(
        "more than {max} events before t = {t:e}: the model chatters or the events are too many for max_events"
    )]
    TooManyEvents {
        /// The limit.
        max: usize,
        /// Time reached.
        t: f64,
    },
    /// An argument is unusable.
    #[error("invalid input: {what}")]
    InvalidInput {
        /// What is wrong.
        what: String,
    },
}

/// Integrate `model` from `x0` at `t0` to `tf` with one signal per input.
///
/// # Errors
/// [`SimError::InvalidInput`] for a wrong number of signals or a bad span,
/// [`SimError::Solve`] when a segment's solver fails, [`SimError::Mode`] when no phase
/// combination is consistent, [`SimError::TooManyEvents`] past
/// [`SimOptions::max_events`].
pub fn simulate<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    inputs: &[Signal],
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    opts: &SimOptions,
) -> Result<Trajectory<N>, SimError> {
    if inputs.len() != M::INPUTS.len() || inputs.len() > MAX_INPUTS {
        return Err(SimError::InvalidInput {
            what: format!(
                "{} signals for the {} inputs of {} / {}",
                inputs.len(),
                M::INPUTS.len(),
                M::TRAIN,
                M::VARIANT
            ),
        });
    }
    if !(t0.is_finite() && tf.is_finite() && tf > t0) {
        return Err(SimError::InvalidInput {
            what: format!("time span [{t0}, {tf}] must be finite with t0 < tf"),
        });
    }
    let mut breaks: Vec<f64> = inputs.iter().flat_map(|s| s.breakpoints(t0, tf)).collect();
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
    breaks.push(tf);

    let nsw = M::SWITCHES.len();
    let mut plant = SignalPlant {
        model,
        p,
        inputs,
        mode: SwitchMode::new(nsw),
    };
    let u_at = |plant: &SignalPlant<M>, t: f64| plant.u(t);
    // The first mode: from the state, as if every element had just been declared.
    let (u, n) = u_at(&plant, t0);
    let natural = super::switching::natural_mode(model, p, &x0.data.0[0], &u[..n]);
    plant.mode = complementarity::decide(
        model,
        p,
        &x0.data.0[0],
        &u[..n],
        t0,
        &natural,
        None,
        &opts.modes,
    )?;

    let mut traj = Trajectory {
        t: Vec::new(),
        x: Vec::new(),
        segment: Vec::new(),
        segments: Vec::new(),
        events: Vec::new(),
        stats: Stats::default(),
    };
    let spacing = inputs
        .iter()
        .filter_map(Signal::time_scale)
        .fold(f64::INFINITY, f64::min)
        / GUARD_SAMPLES_PER_SCALE;
    let (mut t, mut x) = (t0, x0);
    let mut next_break = 0;
    let mut switches = 0usize;
    while t < tf {
        while breaks[next_break] <= t {
            next_break += 1;
        }
        let t_end = breaks[next_break];
        let mut guards = Guards::new(&plant, opts.guard_points, spacing, opts.event_tol);
        // A restart continues with the step the previous segment last took (see `run`).
        let last_h = traj
            .segments
            .last()
            .and_then(|s| s.dense.steps().last())
            .map(|s| s.h().abs());
        let sol = run(&plant, t, t_end, x, &opts.method, last_h, &mut guards)?;
        let fired = guards.fired;
        let seg = traj.segments.len();
        let mut stats = sol.stats;
        stats.points = 0;
        add_stats(&mut traj.stats, &stats);
        let end = sol.stopped.unwrap_or(t_end);
        let last = *sol.x.last().unwrap_or(&x);
        for (ti, xi) in sol.t.iter().zip(&sol.x) {
            traj.t.push(*ti);
            traj.x.push(*xi);
            traj.segment.push(seg);
        }
        traj.segments.push(Segment {
            t0: t,
            t1: end,
            mode: plant.mode,
            dense: sol.dense.unwrap_or_default(),
        });
        t = end;
        x = last;
        if t >= tf {
            break;
        }
        // A guard fired (an event) or a breakpoint was reached: decide the mode again.
        let exit = fired.filter(|(ts, _)| *ts == end).map(|(_, e)| e);
        // The inputs just after the switch (t + δ, δ = 1000 event tolerances, short of the
        // next breakpoint) decide it: at an instant where a slip rate or a torque balance
        // is exactly zero (a gear reaching its limit while a brake on its shaft is at its
        // own) the way the inputs are going tells whether the train moves off or stays.
        let next = breaks[next_break..]
            .iter()
            .copied()
            .find(|&b| b > t)
            .unwrap_or(tf);
        let ahead = (t + 1e3 * opts.event_tol * t.abs().max(1.0)).min(0.5 * (t + next));
        let (u, n) = u_at(&plant, ahead);
        let before = plant.mode;
        let after = complementarity::decide(
            model,
            p,
            &x.data.0[0],
            &u[..n],
            t,
            &before,
            exit,
            &opts.modes,
        )?;
        for i in 0..nsw {
            let (a, b) = (before.phase(i), after.phase(i));
            // A backlash's piece of law is a kink of its force, not an event.
            let drive =
                M::SWITCHES[i].kind == SwitchKind::Lossy && before.a_drives(i) != after.a_drives(i);
            if a != b || drive {
                traj.events.push(Event {
                    t,
                    element: i,
                    name: M::SWITCHES[i].name,
                    kind: EventKind::of(M::SWITCHES[i].kind, a, b),
                    from: a,
                    to: b,
                    a_drives: (M::SWITCHES[i].kind == SwitchKind::Lossy)
                        .then(|| (before.a_drives(i), after.a_drives(i))),
                });
            }
        }
        plant.mode = after;
        switches += 1;
        if switches > opts.max_events {
            return Err(SimError::TooManyEvents {
                max: opts.max_events,
                t,
            });
        }
    }
    traj.stats.points = traj.t.len();
    Ok(traj)
}

pub(super) fn add_stats(into: &mut Stats, s: &Stats) {
    into.steps += s.steps;
    into.rejected += s.rejected;
    into.rhs_evals += s.rhs_evals;
    into.jacobian_evals += s.jacobian_evals;
    into.lu_decompositions += s.lu_decompositions;
}

/// One segment with the chosen solver, dense output on.
///
/// A segment after the first starts Dopri5 and Rodas with `restart_h`, the step the
/// previous one last took, when given: the state is continuous across a switch, and
/// Hairer's initial-step rule, `0.01·‖x/sc‖/‖f/sc‖`, is meant for a fresh problem. At a
/// state of rounding size (two bodies stuck together at rest, x ≈ 1e-16 against
/// atol = 1e-13) it gives a first step near 1e-17, which the solvers reject as too small
/// for t (their `0.1·|h| ≤ eps·|t|` check, Hairer's too). Too large a step after a switch
/// is rejected and cut by the error control. ode45 restarts as MATLAB's event loop does.
fn run<S: OdeSystem<N>, O: StepObserver<N>, const N: usize>(
    sys: &S,
    t0: f64,
    tf: f64,
    x0: SVector<f64, N>,
    method: &Method,
    restart_h: Option<f64>,
    obs: &mut O,
) -> Result<Solution<N>, SolveError> {
    match method {
        Method::Ode45(o) => {
            let o = Ode45Options {
                dense_output: true,
                ..o.clone()
            };
            ode45_observed(sys, t0, tf, x0, &o, obs)
        }
        Method::Dopri5(o) => {
            let o = Dopri5Options {
                dense_output: true,
                h0: restart_h.or(o.h0),
                ..o.clone()
            };
            dopri5_observed(sys, t0, tf, x0, &o, obs)
        }
        Method::Rodas(o) => {
            let o = RodasOptions {
                dense_output: true,
                h0: restart_h.or(o.h0),
                ..o.clone()
            };
            rodas_observed(sys, t0, tf, x0, &o, obs)
        }
    }
}
