//! The operating point of every analysis command, parsed in one place: the mode
//! (`--mode ELEMENT=PHASE`), the kind of point (an equilibrium from `--guess`, a state
//! `--at-state`, a snapshot `--at-time` of a run, or `--operating-point accelerating`), and
//! the JSON that says where and in which mode a result was taken.

use nalgebra::SVector;
use serde_json::json;

use super::CliError;
use super::common::{self, ModelArgs};
use super::simulate::Solver;
use gearbox::{
    AnalysisError, EquilibriumOptions, Method, ModeRequest, Model, OperatingPointKind,
    OperatingPointOptions, ParamSet, SimOptions, TimeRun, equilibrium, initial_state_from,
};

/// The kind of operating point `--operating-point` names.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// The equilibrium at the constant inputs (from `--guess`, by continuation in the
    /// inputs when Newton fails from it).
    Equilibrium,
    /// The state `--at-state` gives (the rest from the equilibrium, or 0 without one).
    State,
    /// The state and mode a run reaches at `--at-time`.
    Time,
    /// The steady acceleration of a train with a free rigid-body rotation: deflections
    /// constant, speeds rising in the ratios of the train.
    Accelerating,
}

/// Where and in which mode a train is analysed.
#[derive(clap::Args, Debug, Clone, Default)]
pub struct PointArgs {
    /// A switching element's phase, `ELEMENT=PHASE` (repeatable; PHASE one of stuck,
    /// forward, backward, free; a lossy mesh's driving gear as `forward:a|b`). Elements not
    /// given are in the phase the operating point is in.
    #[arg(long = "mode", value_name = "ELEMENT=PHASE")]
    pub mode: Vec<String>,
    /// The operating point's kind (default: `state` with --at-state, `time` with
    /// --at-time, else `equilibrium`).
    #[arg(long = "operating-point", value_enum)]
    pub kind: Option<Kind>,
    /// A state of the operating point, `NAME=VALUE` (repeatable): a listed state,
    /// `speed(BODY)` or `deflection(ELEMENT)`; with `accelerating`, the speeds that set the
    /// level.
    #[arg(
        long = "at-state",
        value_name = "NAME=VALUE",
        allow_hyphen_values = true
    )]
    pub at_state: Vec<String>,
    /// Linearise at the state and mode a run (the `simulate` run of --input, --initial,
    /// --from-equilibrium, --solver, --rtol, --atol, --t-end) reaches at this time (s).
    #[arg(long = "at-time", value_name = "T", allow_hyphen_values = true)]
    pub at_time: Option<f64>,
    /// Newton's starting guess for the equilibrium, `NAME=VALUE` (repeatable).
    #[arg(long = "guess", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    pub guess: Vec<String>,
}

/// The run options of `simulate`, for a snapshot in time.
#[derive(clap::Args, Debug, Clone)]
pub struct RunArgs {
    /// With --at-time: an initial value `NAME=VALUE` of the run (repeatable).
    #[arg(
        long = "initial",
        value_name = "NAME=VALUE",
        allow_hyphen_values = true
    )]
    pub initial: Vec<String>,
    /// With --at-time: start the run at the equilibrium of the inputs at t = 0.
    #[arg(long)]
    pub from_equilibrium: bool,
    /// With --at-time: the solver of the run.
    #[arg(long, value_enum, default_value = "ode45")]
    pub solver: Solver,
    /// With --at-time: the run's relative tolerance (default: the solver's).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// With --at-time: the run's absolute tolerance (default: the solver's).
    #[arg(long)]
    pub atol: Option<f64>,
    /// With --at-time: the run's end time (s), as `simulate`'s.
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub t_end: f64,
}

/// `NAME=VALUE` pairs of a flag.
pub fn named_values(flag: &str, list: &[String]) -> Result<Vec<(String, f64)>, CliError> {
    list.iter()
        .map(|s| {
            let (name, value) = s
                .split_once('=')
                .ok_or_else(|| CliError::Usage(format!("{flag} expects NAME=VALUE, got `{s}`")))?;
            let v: f64 = value.trim().parse().map_err(|_| {
                CliError::Usage(format!(
                    "{flag} {}: `{}` is not a number",
                    name.trim(),
                    value.trim()
                ))
            })?;
            if !v.is_finite() {
                return Err(CliError::Usage(format!(
                    "{flag} {}: {v} is not finite",
                    name.trim()
                )));
            }
            Ok((name.trim().to_string(), v))
        })
        .collect()
}

/// The solver method of the run options.
pub fn method(r: &RunArgs) -> Result<Method, CliError> {
    for (flag, v) in [("--rtol", r.rtol), ("--atol", r.atol)] {
        if let Some(v) = v
            && !(v.is_finite() && v > 0.0)
        {
            return Err(CliError::Usage(format!(
                "{flag} {v} must be a positive finite number"
            )));
        }
    }
    Ok(match r.solver {
        Solver::Ode45 => Method::ode45(r.rtol, r.atol),
        Solver::Dopri5 => Method::dopri5(r.rtol, r.atol),
        Solver::Stiff => Method::rodas(r.rtol, r.atol),
    })
}

/// The operating point the flags ask for on `M`: the inputs from `first` (`--at`) and
/// `--input` (constants, or for `--at-time` signals of time).
pub fn find<M: Model<N>, const N: usize>(
    m: &M,
    model: &ModelArgs,
    point: &PointArgs,
    run: Option<&RunArgs>,
    first: Option<f64>,
    first_flag: &str,
) -> Result<gearbox::operating_point::OperatingPoint<N>, CliError> {
    let params = common::params::<M, N>(model)?;
    let kind = match (point.kind, point.at_time, point.at_state.is_empty()) {
        (Some(k), _, _) => k,
        (None, Some(_), _) => Kind::Time,
        (None, None, false) => Kind::State,
        (None, None, true) => Kind::Equilibrium,
    };
    if point.at_time.is_some() && kind != Kind::Time {
        return Err(CliError::Usage(
            "--at-time gives a snapshot in time: it goes with --operating-point time".into(),
        ));
    }
    let mode =
        ModeRequest::parse::<M, N>(&point.mode).map_err(|e| CliError::Usage(e.to_string()))?;
    let mut opts = OperatingPointOptions::<N> {
        kind: match kind {
            Kind::Equilibrium => OperatingPointKind::Equilibrium,
            Kind::State => OperatingPointKind::State,
            Kind::Time => OperatingPointKind::Time,
            Kind::Accelerating => OperatingPointKind::Accelerating,
        },
        mode,
        guess: named_values("--guess", &point.guess)?,
        at_state: named_values("--at-state", &point.at_state)?,
        time: None,
    };
    let p = params.values();
    // Names are checked before any work, so a misspelt state is a usage error.
    for (flag, values) in [("--guess", &opts.guess), ("--at-state", &opts.at_state)] {
        initial_state_from(m, &p, &SVector::zeros(), values)
            .map_err(|e| CliError::Usage(format!("{flag}: {e}")))?;
    }
    let u = if kind == Kind::Time {
        let Some(r) = run else {
            return Err(CliError::Usage(
                "this command takes no snapshot in time (--at-time)".into(),
            ));
        };
        let t = point
            .at_time
            .ok_or_else(|| CliError::Usage("--operating-point time needs --at-time T".into()))?;
        if !(r.t_end.is_finite() && r.t_end > 0.0) {
            return Err(CliError::Usage(format!(
                "--t-end {} must be a positive finite time",
                r.t_end
            )));
        }
        if !(t.is_finite() && (0.0..=r.t_end).contains(&t)) {
            return Err(CliError::Usage(format!(
                "--at-time {t} is outside the run [0, {}] (--t-end sets its end)",
                r.t_end
            )));
        }
        let signals = common::signals::<M, N>(model, first, first_flag)?;
        let u0: Vec<f64> = signals.iter().map(|s| s.value(0.0)).collect();
        let base = if r.from_equilibrium {
            equilibrium(m, &params, &u0, &EquilibriumOptions::default())
                .map_err(|e| {
                    CliError::Failed(format!(
                        "{} / {}: --from-equilibrium: {e}",
                        M::TRAIN,
                        M::VARIANT
                    ))
                })?
                .x
        } else {
            SVector::zeros()
        };
        let x0 = initial_state_from(m, &p, &base, &named_values("--initial", &r.initial)?)
            .map_err(|e| CliError::Usage(format!("--initial: {e}")))?;
        opts.time = Some(TimeRun {
            t,
            t_end: r.t_end,
            signals,
            x0,
            sim: SimOptions {
                method: method(r)?,
                ..SimOptions::default()
            },
        });
        u0
    } else {
        common::operating_point::<M, N>(model, first, first_flag)?
    };
    gearbox::find_operating_point(m, &params, &u, &opts).map_err(|e| failed::<M, N>(e))
}

/// A failed analysis as the CLI reports it: a mode the point cannot hold is the user's
/// request (exit 2), every other failure a computation's (exit 1).
pub fn failed<M: Model<N>, const N: usize>(e: AnalysisError) -> CliError {
    let text = format!("{} / {}: {e}", M::TRAIN, M::VARIANT);
    match e {
        AnalysisError::Mode { .. } | AnalysisError::InvalidArgument { .. } => CliError::Usage(text),
        _ => CliError::Failed(text),
    }
}

/// The mode as JSON: `{ELEMENT: PHASE}`.
pub fn mode_json<M: Model<N>, const N: usize>(mode: &gearbox::SwitchMode) -> serde_json::Value {
    json!(gearbox::mode_map::<M, N>(mode))
}

/// The operating point as JSON: `{kind, t, x, u, acceleration, iterations, residual}`.
pub fn point_json<M: Model<N>, const N: usize>(
    op: &gearbox::operating_point::OperatingPoint<N>,
) -> serde_json::Value {
    json!({
        "kind": op.kind.name(),
        "t": op.t,
        "x": op.x.as_slice(),
        "u": op.u,
        "acceleration": op.acceleration.as_ref().map(|a| a.as_slice().to_vec()),
        "iterations": op.iterations,
        "residual": op.residual,
    })
}

/// The operating point in words, for the first line of a text report.
pub fn point_text<M: Model<N>, const N: usize>(
    op: &gearbox::operating_point::OperatingPoint<N>,
) -> String {
    let inputs = M::INPUTS
        .iter()
        .zip(&op.u)
        .map(|(n, v)| format!("{n} = {v}"))
        .collect::<Vec<_>>()
        .join(", ");
    let at = match op.kind {
        OperatingPointKind::Equilibrium => format!(
            "the equilibrium at {inputs} ({} iterations, residual {:.1e})",
            op.iterations, op.residual
        ),
        OperatingPointKind::State => format!("the given state at {inputs}"),
        OperatingPointKind::Time => format!(
            "the state of the run at t = {} s ({inputs})",
            op.t.unwrap_or(f64::NAN)
        ),
        OperatingPointKind::Accelerating => {
            let rate = op
                .acceleration
                .as_ref()
                .and_then(|a| {
                    M::STATE_UNITS
                        .iter()
                        .position(|u| *u == "rad/s")
                        .map(|i| format!(", {} rising at {:.6e} rad/s²", M::STATES[i], a[i]))
                })
                .unwrap_or_default();
            format!("the steady acceleration at {inputs}{rate}")
        }
    };
    if M::SWITCHES.is_empty() {
        at
    } else {
        format!("{at}, mode {}", gearbox::describe_mode::<M, N>(&op.mode))
    }
}
