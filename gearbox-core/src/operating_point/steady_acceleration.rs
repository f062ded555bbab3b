//! Steady acceleration: the relative equilibrium of a train with a free rigid-body rotation
//! under constant inputs.
//!
//! A train that is not tied to ground by a spring can turn as a whole; under a net torque it
//! has no equilibrium, but it has a steady acceleration: every deflection constant, every
//! speed rising at the rate its ratio fixes. With `V` the rigid-body directions of the
//! mode (the null space of its stiffness matrix, speeds in the ratios of the train and no
//! deflection), the operating point solves
//!
//! ```text
//! f(x, u) = V α,        cᵢ·x = cᵢ·x_ref   (one gauge row per rigid direction)
//! ```
//!
//! for the state `x` and the accelerations `α`: `N + k` equations in `N + k` unknowns, by
//! damped Newton with the exact Jacobian `[[∂f/∂x, −V], [C, 0]]`. The gauge rows fix the
//! speed level along each rigid direction (the speeds given, else the reference state's
//! component along `V`). A stuck element's equation row is replaced by its slip held at zero,
//! as in [`equilibrium_in_mode`](crate::equilibrium::equilibrium_in_mode). Where the train
//! has speed-dependent losses the point is the snapshot at that speed level (the losses and
//! with them the acceleration change as it speeds up).

use nalgebra::{DMatrix, DVector, SVector};

use crate::error::AnalysisError;
use crate::linear::modal::{Normalization, undamped_modes};
use crate::model::derivatives::jacobian_x_in;
use crate::model::params::ParamSet;
use crate::model::stuck_constraints::{mode_structure, stuck_rows};
use crate::model::{Model, SwitchMode};

/// A steady acceleration.
#[derive(Clone, Debug, PartialEq)]
pub struct SteadyAcceleration<const N: usize> {
    /// The state at the snapshot.
    pub x: SVector<f64, N>,
    /// Its rates `ẋ = V α` (the speeds' angular accelerations; zero deflection rates).
    pub rates: SVector<f64, N>,
    /// The rigid-body directions `V` (largest component 1).
    pub directions: Vec<SVector<f64, N>>,
    /// The acceleration along each direction.
    pub alpha: Vec<f64>,
    /// Newton iterations.
    pub iterations: usize,
    /// `‖f(x) − Vα‖∞` at the solution.
    pub residual: f64,
}

/// The rigid-body directions of `model` in `mode`: the rigid modes of the mode's structure,
/// mapped back to the smooth model's speed states (largest component 1).
pub fn rigid_directions<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    mode: &SwitchMode,
) -> Result<Vec<SVector<f64, N>>, AnalysisError> {
    let ms = mode_structure(model, p, u, mode);
    let modal = undamped_modes(&ms.structure, Normalization::MaxAbs)?;
    Ok(modal
        .modes
        .iter()
        .filter(|m| m.rigid)
        .map(|m| {
            let z = DVector::from_column_slice(&m.shape);
            let nu = &ms.q * z;
            let mut v = SVector::<f64, N>::zeros();
            for (j, &s) in ms.speed_states.iter().enumerate() {
                v[s] = nu[j];
            }
            let big = v.amax();
            if big > 0.0 { v / big } else { v }
        })
        .collect())
}

/// The steady acceleration of `model` in `mode` at constant inputs `u`, with the speed level
/// of `x_ref` (see the module documentation); `pinned` are gauge rows `(row over the
/// states, value)` that fix the level instead (speeds the user gave), used where they are
/// not orthogonal to a rigid direction.
///
/// Errors: [`AnalysisError::OperatingPoint`] when the mode has no free rotation or Newton
/// fails; [`AnalysisError::Param`] for invalid parameters.
pub fn steady_acceleration<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    mode: &SwitchMode,
    x_ref: &SVector<f64, N>,
    pinned: &[(Vec<f64>, f64)],
) -> Result<SteadyAcceleration<N>, AnalysisError> {
    params.validate()?;
    let p = params.values();
    let dirs = rigid_directions(model, &p, u, mode)?;
    let k = dirs.len();
    if k == 0 {
        return Err(AnalysisError::OperatingPoint {
            reason: format!(
                "{} / {} has no free rigid-body rotation in this mode (every body is tied to ground by a spring): its operating point is an equilibrium",
                M::TRAIN,
                M::VARIANT
            ),
        });
    }
    let gauge = gauge_rows(&dirs, x_ref, pinned);
    let replaced = replaced_rows(stuck_rows(model, &p, u, mode));
    let sw = (!M::SWITCHES.is_empty()).then_some(mode);
    let residual = |x: &SVector<f64, N>, alpha: &[f64]| {
        let (f, j) = jacobian_x_in(model, &p, x, u, sw);
        let mut r = DVector::<f64>::zeros(N + k);
        let mut jac = DMatrix::<f64>::zeros(N + k, N + k);
        for i in 0..N {
            r[i] = f[i] - (0..k).map(|c| alpha[c] * dirs[c][i]).sum::<f64>();
            for c in 0..N {
                jac[(i, c)] = j[(i, c)];
            }
            for c in 0..k {
                jac[(i, N + c)] = -dirs[c][i];
            }
        }
        for (pv, row) in &replaced {
            r[*pv] = (0..N).map(|c| row[c] * x[c]).sum();
            for c in 0..N + k {
                jac[(*pv, c)] = if c < N { row[c] } else { 0.0 };
            }
        }
        for (g, (row, value)) in gauge.iter().enumerate() {
            r[N + g] = (0..N).map(|c| row[c] * x[c]).sum::<f64>() - value;
            for c in 0..N {
                jac[(N + g, c)] = row[c];
            }
        }
        (r, jac)
    };
    let mut x = *x_ref;
    let mut alpha = vec![0.0; k];
    let (mut r, mut jac) = residual(&x, &alpha);
    for iterations in 1..=50 {
        if r.iter().any(|v| !v.is_finite()) {
            break;
        }
        let Some(dy) = jac.clone().lu().solve(&(-&r)) else {
            return Err(AnalysisError::OperatingPoint {
                reason: "the steady-acceleration system is singular (a rigid direction that the gauge does not fix, or a state no equation fixes)".into(),
            });
        };
        let mut lambda = 1.0;
        let norm0 = r.norm();
        loop {
            let xt = x + SVector::<f64, N>::from_fn(|i, _| lambda * dy[i]);
            let at: Vec<f64> = (0..k).map(|c| alpha[c] + lambda * dy[N + c]).collect();
            let (rt, jt) = residual(&xt, &at);
            if rt.iter().all(|v| v.is_finite()) && rt.norm() <= (1.0 - 1e-4 * lambda) * norm0
                || lambda < 1e-9
            {
                let size = (0..N + k).fold(0.0f64, |m, i| {
                    m.max(if i < N { xt[i].abs() } else { at[i - N].abs() })
                });
                let done = dy.amax() * lambda <= 1e-12 * size.max(f64::MIN_POSITIVE);
                x = xt;
                alpha = at;
                r = rt;
                jac = jt;
                if done || r.amax() == 0.0 {
                    let rates = dirs
                        .iter()
                        .zip(&alpha)
                        .fold(SVector::<f64, N>::zeros(), |s, (v, a)| s + v * *a);
                    return Ok(SteadyAcceleration {
                        x,
                        rates,
                        directions: dirs,
                        alpha,
                        iterations,
                        residual: r.rows(0, N).amax(),
                    });
                }
                break;
            }
            lambda *= 0.5;
        }
    }
    Err(AnalysisError::OperatingPoint {
        reason: format!(
            "Newton found no steady acceleration of {} / {} (residual {:.1e})",
            M::TRAIN,
            M::VARIANT,
            r.amax()
        ),
    })
}

/// One gauge row per rigid direction: a pinned row that direction does not leave
/// unchanged, else the direction itself at the reference state's level.
fn gauge_rows<const N: usize>(
    dirs: &[SVector<f64, N>],
    x_ref: &SVector<f64, N>,
    pinned: &[(Vec<f64>, f64)],
) -> Vec<(Vec<f64>, f64)> {
    let mut used = vec![false; pinned.len()];
    dirs.iter()
        .map(|v| {
            let hit = pinned.iter().enumerate().find(|(i, (row, _))| {
                !used[*i]
                    && row
                        .iter()
                        .zip(v.iter())
                        .map(|(a, b)| a * b)
                        .sum::<f64>()
                        .abs()
                        > 1e-9
            });
            match hit {
                Some((i, (row, value))) => {
                    used[i] = true;
                    (row.clone(), *value)
                }
                None => (v.iter().copied().collect(), v.dot(x_ref)),
            }
        })
        .collect()
}

/// Each independent stuck row replaces the equation of its largest entry's state.
fn replaced_rows(rows: Vec<Vec<f64>>) -> Vec<(usize, Vec<f64>)> {
    let mut replaced: Vec<(usize, Vec<f64>)> = Vec::new();
    for r in rows {
        let pv = (0..r.len())
            .filter(|j| !replaced.iter().any(|(k, _)| k == j))
            .max_by(|&i, &j| r[i].abs().total_cmp(&r[j].abs()));
        if let Some(pv) = pv
            && r[pv].abs() > 1e-12
        {
            replaced.push((pv, r));
        }
    }
    replaced
}
