//! The steady operating point at a reference speed, in its mode: `f(x, u) = 0` with the
//! reference body at `Ω = 2π·n/60` and the drive input `u_k` unknown, by damped Newton on
//! the `N + 1` equations `[f(x, u); s·x − Ω] = 0` with the exact Jacobian
//! `[[f_x, f_{u_k}], [s, 0]]` (`s` the row of `speed(BODY)` over the states). Where the
//! train turns freely, `f_x` is singular along the rotation, but the drive column
//! accelerates it, so the bordered matrix is regular.
//!
//! **Mode.** With switching elements the equations are those of a mode: a stuck clutch,
//! brake or engaged freewheel holds its slip at zero, so its equation is redundant (the
//! mode's dynamics keep the slip constant) and is replaced by the constraint itself, `x_j =
//! (Q z)_j` for each state the elimination of the stuck rows removes (as the equilibria in
//! a mode do). The mode is found as an equilibrium's is: the phases the request fixes, the
//! rest from the state's natural mode, the point in that mode, the mode decided there
//! again, until they agree; a requested phase must hold at the point.
//!
//! At `n = 0` the point is the rest state with the drive at zero where the other inputs
//! are zero (the residual vanishes at the first guess).

use nalgebra::{DMatrix, DVector, SVector};

use crate::error::AnalysisError;
use crate::hybrid::complementarity::{ModeOptions, decide};
use crate::hybrid::switching::natural_mode;
use crate::model::derivatives::{jacobian_u_in, jacobian_x_in};
use crate::model::stuck_constraints::mode_elimination;
use crate::model::{Model, SwitchMode};
use crate::operating_point::{ModeRequest, check_mode_holds};

/// Rounds of "the point in a mode, then the mode decided there" before giving up.
const MODE_ROUNDS: usize = 8;

/// An operating point: the state, the inputs (the drive solved for) and the mode.
#[derive(Clone, Debug, PartialEq)]
pub struct OperatingPoint<const N: usize> {
    /// Reference speed (rpm).
    pub rpm: f64,
    /// The equilibrium state.
    pub x: SVector<f64, N>,
    /// The inputs, the drive among them.
    pub u: Vec<f64>,
    /// The mode of the switching elements there (empty without them).
    pub mode: SwitchMode,
}

/// The row of `speed(body)` over the states.
pub fn speed_row<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    body: &str,
) -> Result<SVector<f64, N>, AnalysisError> {
    let q = model.quantities(p);
    let name = format!("speed({body})");
    let Some((_, row)) = q.iter().find(|(n, _)| *n == name) else {
        let bodies: Vec<&str> = q
            .iter()
            .filter_map(|(n, _)| n.strip_prefix("speed(").and_then(|r| r.strip_suffix(')')))
            .collect();
        return Err(AnalysisError::InvalidArgument {
            name: "body",
            context: "operating point",
            reason: format!(
                "`{body}` is not a body of {}::{} (bodies: {})",
                M::TRAIN,
                M::VARIANT,
                bodies.join(", ")
            ),
        });
    };
    let mut s = SVector::<f64, N>::zeros();
    for &(i, c) in row {
        s[i] += c;
    }
    Ok(s)
}

/// The operating point of `model` with `body` at `rpm`, solving for input `drive` (the
/// others at `inputs`, zero where not given), in the mode the mode logic finds there;
/// `guess` a previous point's state and drive.
pub fn operating_point<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    body: &str,
    rpm: f64,
    drive: usize,
    inputs: &[f64],
    guess: Option<(SVector<f64, N>, f64)>,
) -> Result<OperatingPoint<N>, AnalysisError> {
    let start = guess.map(|(x, d)| (x, d, None));
    operating_point_in_mode(
        model,
        p,
        body,
        (rpm, drive, inputs),
        &ModeRequest::none(),
        start,
    )
}

/// [`operating_point`] with the phases `request` fixes (the rest from the mode logic);
/// `at` is `(rpm, drive, inputs)`, `start` a previous point's state, drive and mode.
///
/// Errors: [`AnalysisError::Mode`] when a requested phase cannot hold at the point; an
/// unknown body or input, a body that does not turn; Newton's failures.
pub fn operating_point_in_mode<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    body: &str,
    (rpm, drive, inputs): (f64, usize, &[f64]),
    request: &ModeRequest,
    start: Option<(SVector<f64, N>, f64, Option<SwitchMode>)>,
) -> Result<OperatingPoint<N>, AnalysisError> {
    const CTX: &str = "operating point";
    if drive >= M::INPUTS.len() {
        return Err(AnalysisError::InvalidArgument {
            name: "drive",
            context: CTX,
            reason: format!("{}::{} has no input {drive}", M::TRAIN, M::VARIANT),
        });
    }
    let s = speed_row(model, p, body)?;
    let omega = rpm * std::f64::consts::TAU / 60.0;
    let norm2 = s.norm_squared();
    if norm2 == 0.0 {
        return Err(AnalysisError::InvalidArgument {
            name: "body",
            context: CTX,
            reason: format!("`{body}` does not turn in {}::{}", M::TRAIN, M::VARIANT),
        });
    }
    let mut u: Vec<f64> = (0..M::INPUTS.len())
        .map(|i| inputs.get(i).copied().unwrap_or(0.0))
        .collect();
    // The least-norm state with the reference speed, or the previous point scaled.
    let (x, ud, previous) = match start {
        Some((x0, u0, m0)) => {
            let s0 = s.dot(&x0);
            let x = if s0.abs() > 0.0 {
                x0 * (omega / s0)
            } else {
                x0
            };
            (x, u0, m0)
        }
        None => (s * (omega / norm2), 0.0, None),
    };
    u[drive] = ud;
    let eq = Bordered {
        s,
        omega,
        drive,
        inputs: u,
    };
    let (x, u, mode) = consistent(model, p, &eq, x, request, previous)?;
    Ok(OperatingPoint { rpm, x, u, mode })
}

/// The reference-speed equations: the speed row, its target, the drive's index, and the
/// inputs (the drive's entry the current value).
struct Bordered<const N: usize> {
    s: SVector<f64, N>,
    omega: f64,
    drive: usize,
    inputs: Vec<f64>,
}

/// The point and the mode it is consistent in: from `previous` (or the natural mode at the
/// guess) with the requested phases, the point of that mode, the mode decided there, until
/// they agree.
fn consistent<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    eq: &Bordered<N>,
    x0: SVector<f64, N>,
    request: &ModeRequest,
    previous: Option<SwitchMode>,
) -> Result<(SVector<f64, N>, Vec<f64>, SwitchMode), AnalysisError> {
    let n = M::SWITCHES.len();
    if n == 0 {
        let (x, u) = solve(model, p, eq, x0, eq.inputs.clone(), None)?;
        return Ok((x, u, SwitchMode::new(0)));
    }
    let first = previous.unwrap_or_else(|| natural_mode(model, p, &x0.data.0[0], &eq.inputs));
    let mut mode = request.apply(&first);
    let (mut x, mut u) = (x0, eq.inputs.clone());
    for _ in 0..MODE_ROUNDS {
        (x, u) = solve(model, p, eq, x, u, Some(&mode))?;
        let xs = &x.data.0[0];
        let next = if request.is_complete(n) {
            mode
        } else {
            let d = decide(model, p, xs, &u, 0.0, &mode, None, &ModeOptions::default()).map_err(
                |e| AnalysisError::OperatingPoint {
                    reason: format!("no consistent mode at the operating point: {e}"),
                },
            )?;
            request.apply(&d)
        };
        if next == mode {
            check_mode_holds(model, p, xs, &u, &mode, |i| request.fixes(i))?;
            return Ok((x, u, mode));
        }
        mode = next;
    }
    Err(AnalysisError::NoConvergence {
        iterations: MODE_ROUNDS,
        residual: f64::NAN,
        reason: "the mode of the switching elements kept changing between operating points",
    })
}

/// The residual and Jacobian of the bordered equations at `(x, u)` in `mode`: the mode's
/// `f` with the equation of each state the stuck constraints eliminate replaced by
/// `x_j − (Q z)_j`, then `s·x − Ω`.
fn bordered<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    eq: &Bordered<N>,
    x: &SVector<f64, N>,
    u: &[f64],
    mode: Option<&SwitchMode>,
    constraints: &[(usize, Vec<(usize, f64)>)],
) -> (DVector<f64>, DMatrix<f64>) {
    let (f, fx) = jacobian_x_in(model, p, x, u, mode);
    let fu = jacobian_u_in(model, p, x, u, mode);
    let mut r = DVector::zeros(N + 1);
    let mut j = DMatrix::zeros(N + 1, N + 1);
    for a in 0..N {
        r[a] = f[a];
        for b in 0..N {
            j[(a, b)] = fx[(a, b)];
        }
        j[(a, N)] = fu[(a, eq.drive)];
        j[(N, a)] = eq.s[a];
    }
    for (e, combo) in constraints {
        r[*e] = x[*e] - combo.iter().map(|&(k, c)| c * x[k]).sum::<f64>();
        for b in 0..=N {
            j[(*e, b)] = 0.0;
        }
        j[(*e, *e)] = 1.0;
        for &(k, c) in combo {
            j[(*e, k)] -= c;
        }
    }
    r[N] = eq.s.dot(x) - eq.omega;
    (r, j)
}

/// Each eliminated state with the kept states and coefficients it equals on the mode's
/// constraint manifold (`x = Q z`).
fn constraint_rows<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    mode: Option<&SwitchMode>,
) -> Vec<(usize, Vec<(usize, f64)>)> {
    let Some(mode) = mode else {
        return Vec::new();
    };
    let e = mode_elimination(model, p, u, mode);
    e.eliminated
        .iter()
        .map(|&j| {
            let combo = e
                .kept
                .iter()
                .enumerate()
                .filter(|&(c, _)| e.q[(j, c)] != 0.0)
                .map(|(c, &k)| (k, e.q[(j, c)]))
                .collect();
            (j, combo)
        })
        .collect()
}

/// Damped Newton on the bordered equations in `mode` from `(x, u)`.
fn solve<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    eq: &Bordered<N>,
    mut x: SVector<f64, N>,
    mut u: Vec<f64>,
    mode: Option<&SwitchMode>,
) -> Result<(SVector<f64, N>, Vec<f64>), AnalysisError> {
    let constraints = constraint_rows(model, p, &u, mode);
    let (mut r, mut j) = bordered(model, p, eq, &x, &u, mode, &constraints);
    let scale = 1.0 + eq.omega.abs();
    for it in 0..60 {
        let rn = r.amax();
        if !rn.is_finite() {
            break;
        }
        if rn <= 1e-10 * scale {
            return Ok((x, u));
        }
        let Some(dz) = j.clone().lu().solve(&(-&r)) else {
            return Err(AnalysisError::Singular {
                what: "bordered Jacobian [f_x f_u; s 0]",
                context: "operating point",
                rcond: 0.0,
            });
        };
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let xn = x + SVector::<f64, N>::from_fn(|i, _| lambda * dz[i]);
            let mut un = u.clone();
            un[eq.drive] += lambda * dz[N];
            let (rn_new, jn) = bordered(model, p, eq, &xn, &un, mode, &constraints);
            if rn_new.norm() <= (1.0 - 1e-4 * lambda) * r.norm() || rn_new.amax() <= 1e-10 * scale {
                (x, u, r, j) = (xn, un, rn_new, jn);
                accepted = true;
                break;
            }
            lambda *= 0.5;
        }
        if !accepted {
            return Err(AnalysisError::NoConvergence {
                iterations: it + 1,
                residual: r.amax(),
                reason: "the line search found no decrease (no steady operating point at this speed?)",
            });
        }
    }
    Err(AnalysisError::NoConvergence {
        iterations: 60,
        residual: r.amax(),
        reason: "iteration cap reached",
    })
}
