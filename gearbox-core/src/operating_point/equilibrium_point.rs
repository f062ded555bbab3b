//! The equilibrium of an operating point: from a starting guess, in the mode the request
//! fixes and the mode logic decides for the rest, and when Newton fails from the guess, by
//! continuation in the inputs from the rest state at zero input (a solvable point) before
//! giving up; a final failure names the equation rows that are singular or not finite.

use nalgebra::{DMatrix, SVector};

use super::mode_request::{ModeRequest, check_mode_holds};
use crate::equilibrium::{Equilibrium, EquilibriumOptions, equilibrium, equilibrium_in_mode};
use crate::error::AnalysisError;
use crate::hybrid::complementarity::{ModeOptions, decide};
use crate::hybrid::switching::natural_mode;
use crate::model::derivatives::jacobian_x_in;
use crate::model::params::ParamSet;
use crate::model::{Model, Phase, SwitchKind, SwitchMode};

/// Rounds of "equilibrium in a mode, then the mode decided there" before giving up.
const MODE_ROUNDS: usize = 8;
/// The smallest continuation step in the inputs' scale.
const MIN_STEP: f64 = 1.0 / 1024.0;

/// The equilibrium at `u` from `guess` in the mode `request` fixes (the rest decided
/// there), by continuation in the inputs when Newton fails from the guess.
///
/// Errors: [`AnalysisError::Mode`] when a requested phase cannot hold at the equilibrium;
/// [`AnalysisError::OperatingPoint`] naming the singular or non-finite equation rows when
/// no equilibrium is found; parameter and input errors as [`equilibrium`].
pub fn equilibrium_point<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    request: &ModeRequest,
    guess: &SVector<f64, N>,
) -> Result<(Equilibrium<N>, SwitchMode), AnalysisError> {
    equilibrium_point_from(model, params, u, request, guess, None)
}

/// [`equilibrium_point`] with a mode to start the mode logic from (the mode a run ended
/// in, whose state is the guess), tried before the mode the guess suggests.
///
/// Errors: as [`equilibrium_point`].
pub fn equilibrium_point_from<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    request: &ModeRequest,
    guess: &SVector<f64, N>,
    hint: Option<SwitchMode>,
) -> Result<(Equilibrium<N>, SwitchMode), AnalysisError> {
    if let Some(h) = hint
        && let Ok(r) = rounds(model, params, u, request, guess, request.apply(&h))
    {
        return Ok(r);
    }
    let first = match attempt(model, params, u, request, guess) {
        Ok(r) => return Ok(r),
        Err(
            e @ (AnalysisError::Param(_)
            | AnalysisError::NonFinite { .. }
            | AnalysisError::InvalidArgument { .. }
            | AnalysisError::Dimension { .. }
            | AnalysisError::Mode { .. }),
        ) => return Err(e),
        Err(e) => e,
    };
    if let Some(r) = continuation(model, params, u, request, guess) {
        return Ok(r);
    }
    let p = params.values();
    let mode = request.apply(&natural_mode(model, &p, &guess.data.0[0], u));
    Err(AnalysisError::OperatingPoint {
        reason: format!(
            "no equilibrium of {} / {} at {} from the guess nor by continuation in the inputs from rest ({first}); {}",
            M::TRAIN,
            M::VARIANT,
            inputs_text::<M, N>(u),
            diagnose(model, &p, guess, u, &mode)
        ),
    })
}

fn inputs_text<M: Model<N>, const N: usize>(u: &[f64]) -> String {
    if u.is_empty() {
        return "no input".into();
    }
    M::INPUTS
        .iter()
        .zip(u)
        .map(|(n, v)| format!("{n} = {v}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Continuation from zero input at the guess to `u`: steps in the inputs' scale that
/// halve on a failure and grow on a success.
fn continuation<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    request: &ModeRequest,
    guess: &SVector<f64, N>,
) -> Option<(Equilibrium<N>, SwitchMode)> {
    let scaled = |s: f64| u.iter().map(|v| v * s).collect::<Vec<f64>>();
    let (mut at, mut x): (f64, _) = (
        0.0,
        attempt(model, params, &scaled(0.0), request, guess).ok()?,
    );
    let mut step: f64 = 0.25;
    while at < 1.0 {
        let next = (at + step).min(1.0);
        match attempt(model, params, &scaled(next), request, &x.0.x) {
            Ok(r) => {
                x = r;
                at = next;
                step *= 2.0;
            }
            Err(_) if step > MIN_STEP => step *= 0.5,
            Err(_) => return None,
        }
    }
    Some(x)
}

fn attempt<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    request: &ModeRequest,
    guess: &SVector<f64, N>,
) -> Result<(Equilibrium<N>, SwitchMode), AnalysisError> {
    if M::SWITCHES.is_empty() {
        let opts = EquilibriumOptions::from_guess(*guess);
        return Ok((equilibrium(model, params, u, &opts)?, SwitchMode::new(0)));
    }
    let p = params.values();
    let natural = request.apply(&natural_mode(model, &p, &guess.data.0[0], u));
    let first = match rounds(model, params, u, request, guess, natural) {
        Ok(r) => return Ok(r),
        Err(e @ AnalysisError::Mode { .. }) => return Err(e),
        Err(e) => e,
    };
    // A guess whose slips are rounding away from zero (the end of a run in a stuck mode)
    // suggests sliding; start again with every clutch, brake and freewheel held.
    let mut held = natural;
    for (i, s) in M::SWITCHES.iter().enumerate() {
        if !request.fixes(i) && matches!(s.kind, SwitchKind::Clutch | SwitchKind::Freewheel) {
            held.set_phase(i, Phase::Stuck);
        }
    }
    if held != natural
        && let Ok(r) = rounds(model, params, u, request, guess, held)
    {
        return Ok(r);
    }
    Err(first)
}

/// Equilibrium in a mode, the mode decided there, until they agree, from `mode`.
fn rounds<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    request: &ModeRequest,
    guess: &SVector<f64, N>,
    mut mode: SwitchMode,
) -> Result<(Equilibrium<N>, SwitchMode), AnalysisError> {
    let p = params.values();
    let n = M::SWITCHES.len();
    let mut x = *guess;
    for _ in 0..MODE_ROUNDS {
        let eq = equilibrium_in_mode(model, params, u, &mode, &EquilibriumOptions::from_guess(x))?;
        if request.is_complete(n) {
            check_mode_holds(model, &p, &eq.x.data.0[0], u, &mode, |i| request.fixes(i))?;
            return Ok((eq, mode));
        }
        let decided = decide(
            model,
            &p,
            &eq.x.data.0[0],
            u,
            0.0,
            &mode,
            None,
            &ModeOptions::default(),
        )
        .map_err(|e| AnalysisError::OperatingPoint {
            reason: format!("no consistent mode at the equilibrium: {e}"),
        })?;
        let next = request.apply(&decided);
        if next == mode {
            check_mode_holds(model, &p, &eq.x.data.0[0], u, &mode, |i| request.fixes(i))?;
            return Ok((eq, mode));
        }
        mode = next;
        x = eq.x;
    }
    Err(AnalysisError::OperatingPoint {
        reason: format!(
            "the mode of the switching elements kept changing between equilibria ({} rounds)",
            MODE_ROUNDS
        ),
    })
}

/// Which equation rows (by state name) are not finite at `x`, or, when every entry is
/// finite, which take part in the Jacobian's singular direction (the left singular vector
/// of its smallest singular value): the words a failed equilibrium ends with.
pub fn diagnose<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &SVector<f64, N>,
    u: &[f64],
    mode: &SwitchMode,
) -> String {
    let mode = (!M::SWITCHES.is_empty()).then_some(mode);
    let (f, j) = jacobian_x_in(model, p, x, u, mode);
    let bad: Vec<&str> = (0..N)
        .filter(|&i| !f[i].is_finite() || (0..N).any(|k| !j[(i, k)].is_finite()))
        .map(|i| M::STATES[i])
        .collect();
    if !bad.is_empty() {
        return format!(
            "the equations of {} are not finite there (a law or value that overflows or divides by zero)",
            bad.join(", ")
        );
    }
    let jd = DMatrix::from_column_slice(N, N, j.as_slice());
    let svd = jd.svd(true, false);
    let (Some(uu), sv) = (svd.u.as_ref(), &svd.singular_values) else {
        return String::new();
    };
    let (imin, smin) = sv
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(i, s)| (i, *s))
        .unwrap_or((0, 0.0));
    let smax = sv.iter().fold(0.0f64, |m, s| m.max(*s));
    if smax > 0.0 && smin > 1e-10 * smax {
        return format!(
            "the Jacobian there is regular (condition {:.1e}): Newton found no root nearby; give a --guess closer to it",
            smax / smin
        );
    }
    let col = uu.column(imin);
    let big = col.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let rows: Vec<&str> = (0..N)
        .filter(|&i| col[i].abs() > 0.1 * big)
        .map(|i| M::STATES[i])
        .collect();
    format!(
        "the Jacobian is singular there in the rows of {} (they depend on each other: a free rotation, a state no equation fixes, or a law with no slope)",
        rows.join(", ")
    )
}
