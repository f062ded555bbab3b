//! Operating points: where a train is analysed, and in which mode.
//!
//! Every analysis of a train (linearisation, Bode, modes, Campbell, sweeps, Monte Carlo,
//! sensitivities) is taken about an operating point: a state, the inputs there, and the
//! mode of the switching elements. Four kinds:
//!
//! * [`OperatingPointKind::Equilibrium`]: `f(x, u) = 0` at constant inputs, from a guess,
//!   by continuation in the inputs when Newton fails from it
//!   ([`equilibrium_point`](equilibrium_point::equilibrium_point));
//! * [`OperatingPointKind::State`]: a given state (named values, the rest from the
//!   equilibrium when there is one, else 0);
//! * [`OperatingPointKind::Time`]: the state and mode a simulation reaches at a time;
//! * [`OperatingPointKind::Accelerating`]: the steady acceleration of a train with a free
//!   rigid-body rotation ([`steady_acceleration`](steady_acceleration::steady_acceleration)).
//!
//! The mode is the one the point is in, found by the simulator's mode logic, with the
//! phases a [`ModeRequest`] fixes; a requested phase the point cannot hold is an error that
//! names the element and by how much.

pub mod equilibrium_point;
pub mod mode_request;
pub mod steady_acceleration;

pub use equilibrium_point::{diagnose, equilibrium_point};
pub use mode_request::{ModeRequest, check_mode_holds, mode_map, phase_name};
pub use steady_acceleration::{SteadyAcceleration, rigid_directions, steady_acceleration};

use nalgebra::SVector;

use crate::error::AnalysisError;
use crate::hybrid::complementarity::{ModeOptions, decide};
use crate::hybrid::simulate::{SimOptions, simulate};
use crate::hybrid::switching::natural_mode;
use crate::model::initial::{initial_state_from, named_rows};
use crate::model::params::ParamSet;
use crate::model::{Model, SwitchMode};
use crate::signal::Signal;

/// Which kind of operating point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OperatingPointKind {
    /// An equilibrium at constant inputs.
    #[default]
    Equilibrium,
    /// A given state.
    State,
    /// The state a simulation reaches at a time.
    Time,
    /// A steady acceleration (relative equilibrium).
    Accelerating,
}

impl OperatingPointKind {
    /// The name, as the JSON prints it: `equilibrium`, `state`, `time`, `accelerating`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Equilibrium => "equilibrium",
            Self::State => "state",
            Self::Time => "time",
            Self::Accelerating => "accelerating",
        }
    }
}

/// The run that leads to a [`OperatingPointKind::Time`] point.
#[derive(Clone, Debug)]
pub struct TimeRun<const N: usize> {
    /// The time of the snapshot (within `[0, t_end]`).
    pub t: f64,
    /// The end of the run (the run is the one `simulate` makes to `t_end`, so the state at
    /// `t` is the one it reports there).
    pub t_end: f64,
    /// One signal per input.
    pub signals: Vec<Signal>,
    /// The initial state.
    pub x0: SVector<f64, N>,
    /// The solver and mode options.
    pub sim: SimOptions,
}

/// How to find an operating point.
#[derive(Clone, Debug, Default)]
pub struct OperatingPointOptions<const N: usize> {
    /// The kind.
    pub kind: OperatingPointKind,
    /// Phases fixed by name; the rest from the mode logic.
    pub mode: ModeRequest,
    /// Newton's starting guess, by name (the rest 0).
    pub guess: Vec<(String, f64)>,
    /// The state, by name: for [`OperatingPointKind::State`] the values imposed on the
    /// equilibrium (or on 0); for [`OperatingPointKind::Accelerating`] the speeds that pin
    /// the level.
    pub at_state: Vec<(String, f64)>,
    /// For [`OperatingPointKind::Time`]: the run.
    pub time: Option<TimeRun<N>>,
}

/// An operating point: the state, the inputs and the mode an analysis is taken about.
#[derive(Clone, Debug, PartialEq)]
pub struct OperatingPoint<const N: usize> {
    /// How it was found.
    pub kind: OperatingPointKind,
    /// The time of a [`OperatingPointKind::Time`] snapshot.
    pub t: Option<f64>,
    /// The state.
    pub x: SVector<f64, N>,
    /// The inputs there.
    pub u: Vec<f64>,
    /// The mode of the switching elements.
    pub mode: SwitchMode,
    /// The state's rates `ẋ` where they are not zero by construction: a steady
    /// acceleration's (speeds rising in the ratios, deflections constant), a snapshot's or
    /// a given state's; `None` at an equilibrium.
    pub acceleration: Option<SVector<f64, N>>,
    /// Newton iterations (0 where none was needed).
    pub iterations: usize,
    /// The residual of the equations solved (`‖f‖∞`, or `‖f − Vα‖∞`); 0 where none.
    pub residual: f64,
}

/// The operating point of `model` that `opts` asks for at the constant inputs `u` (for a
/// time snapshot, the inputs are the signals' values there).
///
/// Errors: [`AnalysisError::Mode`] when a requested phase cannot hold there;
/// [`AnalysisError::OperatingPoint`] when the point cannot be found (a time outside the run,
/// no free rotation, no equilibrium, with the rows that are singular or not finite);
/// [`AnalysisError::InvalidArgument`] for a name that is not a state or quantity.
pub fn operating_point<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    opts: &OperatingPointOptions<N>,
) -> Result<OperatingPoint<N>, AnalysisError> {
    params.validate()?;
    let p = params.values();
    let named = |what: &'static str, values: &[(String, f64)], base: &SVector<f64, N>| {
        initial_state_from(model, &p, base, values).map_err(|e| AnalysisError::InvalidArgument {
            name: what,
            context: "operating point",
            reason: e.to_string(),
        })
    };
    let guess = named("guess", &opts.guess, &SVector::zeros())?;
    match opts.kind {
        OperatingPointKind::Equilibrium => {
            let (eq, mode) = equilibrium_point(model, params, u, &opts.mode, &guess)?;
            Ok(OperatingPoint {
                kind: opts.kind,
                t: None,
                x: eq.x,
                u: u.to_vec(),
                mode,
                acceleration: None,
                iterations: eq.iterations,
                residual: eq.residual,
            })
        }
        OperatingPointKind::State => {
            let base = equilibrium_point(model, params, u, &opts.mode, &guess)
                .map(|(eq, _)| eq.x)
                .unwrap_or_else(|_| SVector::zeros());
            let x = named("at_state", &opts.at_state, &base)?;
            let mode = mode_at(model, &p, &x, u, 0.0, &opts.mode, None)?;
            Ok(snapshot(model, &p, opts.kind, None, x, u.to_vec(), mode))
        }
        OperatingPointKind::Time => {
            let run = opts
                .time
                .as_ref()
                .ok_or_else(|| AnalysisError::OperatingPoint {
                    reason: "a snapshot in time needs the run (signals, initial state, end time)"
                        .into(),
                })?;
            if !(run.t.is_finite() && run.t >= 0.0 && run.t <= run.t_end) {
                return Err(AnalysisError::OperatingPoint {
                    reason: format!(
                        "the time {} is outside the run [0, {}] (--t-end sets its end)",
                        run.t, run.t_end
                    ),
                });
            }
            let traj = simulate(model, &p, &run.signals, 0.0, run.t_end, run.x0, &run.sim)
                .map_err(|e| AnalysisError::OperatingPoint {
                    reason: format!("the run to the snapshot failed: {e}"),
                })?;
            let (x, reached) = traj
                .sample(run.t)
                .ok_or_else(|| AnalysisError::OperatingPoint {
                    reason: format!("the run has no state at t = {}", run.t),
                })?;
            let ut: Vec<f64> = run.signals.iter().map(|s| s.value(run.t)).collect();
            let mode = mode_at(model, &p, &x, &ut, run.t, &opts.mode, Some(reached))?;
            Ok(snapshot(model, &p, opts.kind, Some(run.t), x, ut, mode))
        }
        OperatingPointKind::Accelerating => accelerating(model, params, u, opts, &guess),
    }
}

/// The steady acceleration, with its mode found as an equilibrium's is: the mode the point
/// suggests, the point in that mode, the mode decided there again, until they agree.
fn accelerating<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    opts: &OperatingPointOptions<N>,
    guess: &SVector<f64, N>,
) -> Result<OperatingPoint<N>, AnalysisError> {
    let p = params.values();
    let x_ref = initial_state_from(model, &p, guess, &opts.at_state).map_err(|e| {
        AnalysisError::InvalidArgument {
            name: "at_state",
            context: "operating point",
            reason: e.to_string(),
        }
    })?;
    let pinned: Vec<(Vec<f64>, f64)> = named_rows(model, &p, &opts.at_state)
        .map_err(|e| AnalysisError::InvalidArgument {
            name: "at_state",
            context: "operating point",
            reason: e.to_string(),
        })?
        .into_iter()
        .map(|(r, v)| {
            let mut row = vec![0.0; N];
            for (i, c) in r {
                row[i] += c;
            }
            (row, v)
        })
        .collect();
    let mut mode = opts
        .mode
        .apply(&natural_mode(model, &p, &x_ref.data.0[0], u));
    for _ in 0..8 {
        let sa = steady_acceleration(model, params, u, &mode, &x_ref, &pinned)?;
        let next = if M::SWITCHES.is_empty() {
            mode
        } else {
            let d = decide(
                model,
                &p,
                &sa.x.data.0[0],
                u,
                0.0,
                &mode,
                None,
                &ModeOptions::default(),
            )
            .map_err(|e| AnalysisError::OperatingPoint {
                reason: format!("no consistent mode at the steady acceleration: {e}"),
            })?;
            opts.mode.apply(&d)
        };
        if next == mode {
            check_mode_holds(model, &p, &sa.x.data.0[0], u, &mode, |i| opts.mode.fixes(i))?;
            return Ok(OperatingPoint {
                kind: OperatingPointKind::Accelerating,
                t: None,
                x: sa.x,
                u: u.to_vec(),
                mode,
                acceleration: Some(sa.rates),
                iterations: sa.iterations,
                residual: sa.residual,
            });
        }
        mode = next;
    }
    Err(AnalysisError::OperatingPoint {
        reason: "the mode of the switching elements kept changing at the steady acceleration"
            .into(),
    })
}

/// The mode at a given state: the one the run reached there, or the one the mode logic
/// decides from the state's natural mode, with the requested phases; those must hold.
fn mode_at<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &SVector<f64, N>,
    u: &[f64],
    t: f64,
    request: &ModeRequest,
    reached: Option<SwitchMode>,
) -> Result<SwitchMode, AnalysisError> {
    if M::SWITCHES.is_empty() {
        return Ok(SwitchMode::new(0));
    }
    let xs = &x.data.0[0];
    let found = match reached {
        Some(m) => m,
        None => decide(
            model,
            p,
            xs,
            u,
            t,
            &natural_mode(model, p, xs, u),
            None,
            &ModeOptions::default(),
        )
        .map_err(|e| AnalysisError::OperatingPoint {
            reason: format!("no consistent mode at the given state: {e}"),
        })?,
    };
    let mode = request.apply(&found);
    check_mode_holds(model, p, xs, u, &mode, |i| request.fixes(i))?;
    Ok(mode)
}

fn snapshot<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    kind: OperatingPointKind,
    t: Option<f64>,
    x: SVector<f64, N>,
    u: Vec<f64>,
    mode: SwitchMode,
) -> OperatingPoint<N> {
    let rates = model.rhs_in(p, &x.data.0[0], &u, &mode);
    OperatingPoint {
        kind,
        t,
        x,
        u,
        mode,
        acceleration: Some(SVector::from(rates)),
        iterations: 0,
        residual: 0.0,
    }
}
