//! The steady operating point at a reference speed: `f(x, u) = 0` with the reference body
//! at `Ω = 2π·n/60` and the drive input `u_k` unknown, by damped Newton on the `N + 1`
//! equations `[f(x, u); s·x − Ω] = 0` with the exact Jacobian `[[f_x, f_{u_k}], [s, 0]]`
//! (`s` the row of `speed(BODY)` over the states). Where the train turns freely, `f_x` is
//! singular along the rotation, but the drive column accelerates it, so the bordered
//! matrix is regular.

use nalgebra::{DMatrix, DVector, SVector};

use crate::error::AnalysisError;
use crate::model::{Model, derivatives};

/// An operating point: the state and the inputs (the drive solved for).
#[derive(Clone, Debug, PartialEq)]
pub struct OperatingPoint<const N: usize> {
    /// Reference speed (rpm).
    pub rpm: f64,
    /// The equilibrium state.
    pub x: SVector<f64, N>,
    /// The inputs, the drive among them.
    pub u: Vec<f64>,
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
/// others at `inputs`, zero where not given); `guess` a previous point's state and drive.
pub fn operating_point<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    body: &str,
    rpm: f64,
    drive: usize,
    inputs: &[f64],
    guess: Option<(SVector<f64, N>, f64)>,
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
    let (mut x, ud) = match guess {
        Some((x0, u0)) => {
            let s0 = s.dot(&x0);
            if s0.abs() > 0.0 {
                (x0 * (omega / s0), u0)
            } else {
                (x0, u0)
            }
        }
        None => (s * (omega / norm2), 0.0),
    };
    u[drive] = ud;
    let residual = |x: &SVector<f64, N>, u: &[f64]| -> DVector<f64> {
        let f = model.rhs(p, &x.data.0[0], u);
        let mut r = DVector::zeros(N + 1);
        for i in 0..N {
            r[i] = f[i];
        }
        r[N] = s.dot(x) - omega;
        r
    };
    let mut r = residual(&x, &u);
    let scale = 1.0 + omega.abs();
    for it in 0..60 {
        let rn = r.amax();
        if !rn.is_finite() {
            break;
        }
        if rn <= 1e-10 * scale {
            return Ok(OperatingPoint { rpm, x, u });
        }
        let (_, fx) = derivatives::jacobian_x(model, p, &x, &u);
        let fu = derivatives::jacobian_u(model, p, &x, &u);
        let mut j = DMatrix::zeros(N + 1, N + 1);
        for a in 0..N {
            for b in 0..N {
                j[(a, b)] = fx[(a, b)];
            }
            j[(a, N)] = fu[(a, drive)];
            j[(N, a)] = s[a];
        }
        let Some(dz) = j.lu().solve(&(-&r)) else {
            return Err(AnalysisError::Singular {
                what: "bordered Jacobian [f_x f_u; s 0]",
                context: CTX,
                rcond: 0.0,
            });
        };
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let xn = x + SVector::<f64, N>::from_fn(|i, _| lambda * dz[i]);
            let mut un = u.clone();
            un[drive] += lambda * dz[N];
            let rn_new = residual(&xn, &un);
            if rn_new.norm() <= (1.0 - 1e-4 * lambda) * r.norm() || rn_new.amax() <= 1e-10 * scale {
                x = xn;
                u = un;
                r = rn_new;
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
