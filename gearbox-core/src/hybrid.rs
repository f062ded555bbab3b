//! Simulation with input signals and switching elements (DESIGN §9.4–9.5): the run is cut
//! into segments at the signals' breakpoints (a step's jump, a table's kink) and at events
//! (a guard of the current mode changing sign), each integrated by one of the three solvers
//! in one mode; between segments the mode is decided again ([`complementarity`]).
//!
//! **Events.** After each accepted step the guards of the mode ([`complementarity::guards`])
//! are evaluated on the step's continuous extension at its start, at
//! [`SimOptions::guard_points`] interior points and at its end, and a guard that crosses
//! and comes back between two samples is found from its slopes there ([`guards`]); a sign
//! change is located by the Illinois
//! method ([`illinois`]) to [`SimOptions::event_tol`] relative in time, the step is cut there,
//! the mode switched, and the solver restarted from that state. Speeds and deflections are
//! continuous across a switch; only the mode changes.
//!
//! [`complementarity`]: mod@crate::complementarity
//! [`illinois`]: crate::illinois::illinois
//! [`guards`]: mod@crate::guards

use nalgebra::{SMatrix, SVector};
use thiserror::Error;

use crate::complementarity::{self, ModeError, ModeOptions};
use crate::guards::{GUARD_SAMPLES_PER_SCALE, Guards};
use crate::model::{Model, Phase, SwitchKind, SwitchMode};
use crate::signal::Signal;
use crate::solver::{DenseOutput, DenseStep, Solution, SolveError, Stats, StepObserver};
use crate::{Dopri5Options, Ode45Options, OdeSystem, RodasOptions, derivatives};

/// The most inputs a model may have in a simulation (they are held on the stack).
pub const MAX_INPUTS: usize = 16;

/// A model with parameters, input signals and a mode of its switching elements, as an
/// [`OdeSystem`]: the exact dual-number Jacobian in that mode, and the exact `∂f/∂t =
/// (∂f/∂u)·u̇(t)` from the signals' derivatives (for the Rosenbrock solver).
pub struct SignalPlant<'a, M> {
    /// The model variant.
    pub model: &'a M,
    /// Parameter values in declaration order.
    pub p: &'a [f64],
    /// One signal per input.
    pub inputs: &'a [Signal],
    /// The mode the equations are taken in.
    pub mode: SwitchMode,
}

impl<M> SignalPlant<'_, M> {
    /// The input values at `t`.
    #[inline]
    pub fn u(&self, t: f64) -> ([f64; MAX_INPUTS], usize) {
        let mut u = [0.0; MAX_INPUTS];
        let n = self.inputs.len().min(MAX_INPUTS);
        for (k, s) in self.inputs.iter().take(n).enumerate() {
            u[k] = s.value(t);
        }
        (u, n)
    }
}

impl<M: Model<N>, const N: usize> OdeSystem<N> for SignalPlant<'_, M> {
    #[inline]
    fn rhs(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        let (u, n) = self.u(t);
        SVector::from(self.model.rhs_in(self.p, &x.data.0[0], &u[..n], &self.mode))
    }
    fn jacobian(&self, t: f64, x: &SVector<f64, N>) -> SMatrix<f64, N, N> {
        let (u, n) = self.u(t);
        derivatives::jacobian_x_in(self.model, self.p, x, &u[..n], Some(&self.mode)).1
    }
    fn time_derivative(&self, t: f64, x: &SVector<f64, N>) -> Option<SVector<f64, N>> {
        if self.inputs.iter().all(Signal::is_constant) {
            return Some(SVector::zeros());
        }
        let (u, n) = self.u(t);
        let b = derivatives::jacobian_u_in(self.model, self.p, x, &u[..n], Some(&self.mode));
        let mut ft = SVector::<f64, N>::zeros();
        for (k, s) in self.inputs.iter().take(n).enumerate() {
            let rate = s.derivative(t);
            if rate != 0.0 {
                for i in 0..N {
                    ft[i] += b[(i, k)] * rate;
                }
            }
        }
        Some(ft)
    }
}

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

/// What happened at an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EventKind {
    /// A sliding element's slip reached zero and it stuck (a clutch or freewheel locked).
    Lock,
    /// A stuck element's torque reached its capacity and it started to slide.
    Breakaway,
    /// The slip reversed through zero without sticking.
    Reverse,
    /// A clutch got capacity (its pressure rose above zero).
    Engage,
    /// A clutch lost all capacity.
    Disengage,
    /// A backlash closed its gap.
    Contact,
    /// A backlash opened its gap.
    Release,
    /// The power flow through a lossy mesh reversed.
    PowerReversal,
}

impl EventKind {
    /// The name used in JSON and listings.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Lock => "lock",
            EventKind::Breakaway => "breakaway",
            EventKind::Reverse => "reverse",
            EventKind::Engage => "engage",
            EventKind::Disengage => "disengage",
            EventKind::Contact => "contact",
            EventKind::Release => "release",
            EventKind::PowerReversal => "power_reversal",
        }
    }

    /// The kind of a phase change of an element of `kind`.
    pub fn of(kind: SwitchKind, from: Phase, to: Phase) -> EventKind {
        use Phase::*;
        match (kind, from, to) {
            (SwitchKind::Backlash, Free, _) => EventKind::Contact,
            (SwitchKind::Backlash, _, Free) => EventKind::Release,
            (_, Free, _) => EventKind::Engage,
            (_, _, Free) => EventKind::Disengage,
            (_, Forward | Backward, Stuck) => EventKind::Lock,
            (_, Stuck, _) => EventKind::Breakaway,
            (SwitchKind::Lossy, a, b) if a == b => EventKind::PowerReversal,
            _ => EventKind::Reverse,
        }
    }
}

/// A change of one element's phase.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// When.
    pub t: f64,
    /// The element (index into [`Model::SWITCHES`]).
    pub element: usize,
    /// Its name.
    pub name: &'static str,
    /// What happened.
    pub kind: EventKind,
    /// Phase before.
    pub from: Phase,
    /// Phase after.
    pub to: Phase,
    /// A lossy mesh's driving side before and after (`Some(true)`: gear `a` drives); `None`
    /// for the other kinds.
    pub a_drives: Option<(bool, bool)>,
}

impl Event {
    /// `forward (a drives) → forward (b drives)`, `slipping → stuck`: the change in words.
    pub fn change(&self, kind: SwitchKind) -> String {
        let word = |p: Phase, drives: Option<bool>| {
            let base = match (kind, p) {
                (SwitchKind::Backlash, Phase::Free) => "in gap",
                (SwitchKind::Backlash, _) | (SwitchKind::Lossy, _) => match p {
                    Phase::Forward => "forward",
                    Phase::Backward => "backward",
                    Phase::Stuck => "stuck",
                    Phase::Free => "free",
                },
                (_, Phase::Forward) => "slipping forward",
                (_, Phase::Backward) => "slipping backward",
                (_, Phase::Stuck) => "stuck",
                (_, Phase::Free) => "free",
            };
            let base = if kind == SwitchKind::Backlash && p != Phase::Free {
                format!("contact {base}")
            } else {
                base.to_string()
            };
            match drives {
                Some(a) if p != Phase::Stuck => {
                    format!("{base} ({} drives)", if a { "a" } else { "b" })
                }
                _ => base,
            }
        };
        format!(
            "{} → {}",
            word(self.from, self.a_drives.map(|d| d.0)),
            word(self.to, self.a_drives.map(|d| d.1))
        )
    }
}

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
    let natural = crate::switching::natural_mode(model, p, &x0.data.0[0], &u[..n]);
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

fn add_stats(into: &mut Stats, s: &Stats) {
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
            crate::ode45_observed(sys, t0, tf, x0, &o, obs)
        }
        Method::Dopri5(o) => {
            let o = Dopri5Options {
                dense_output: true,
                h0: restart_h.or(o.h0),
                ..o.clone()
            };
            crate::dopri5_observed(sys, t0, tf, x0, &o, obs)
        }
        Method::Rodas(o) => {
            let o = RodasOptions {
                dense_output: true,
                h0: restart_h.or(o.h0),
                ..o.clone()
            };
            crate::rodas_observed(sys, t0, tf, x0, &o, obs)
        }
    }
}
