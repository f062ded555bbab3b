//! Equilibrium and modal sensitivities in a mode of the switching elements.
//!
//! In a mode with stuck elements the equilibrium solves `F(x, p) = 0`: the mode's
//! equations with each stuck slip's row replaced by the slip itself, `g·x = 0` (as
//! [`equilibrium_in_mode`](crate::equilibrium::equilibrium_in_mode)). Then
//! `∂x/∂p = −F_x⁻¹ F_p`, with `F_p` the mode's `∂f/∂p` in the kept rows and `0` in the
//! replaced ones, and the modes are the eigenvalues of the mode's reduced state matrix
//! `A_r = P A Q` (see [`linearize_mode`](crate::linear::linearize_mode)), whose total
//! derivative is `P (dA/dp) Q`. Both need the stuck constraints `G` independent of the
//! parameters (a clutch between block coordinates, as every built-in train has); a mode
//! whose constraint rows move with a parameter is refused, never approximated.

use nalgebra::{DMatrix, DVector, SVector};
use num_dual::{Dual64, HyperDual64};

use super::sensitivity::{CTX, ModalSensitivity, SensitivityOptions, modes_of};
use crate::error::AnalysisError;
use crate::model::params::ParamSet;
use crate::model::stuck_constraints::{mode_elimination, stuck_rows};
use crate::model::{Model, SwitchMode};
use crate::operating_point::{ModeRequest, equilibrium_point};

/// [`modal_sensitivity`](super::sensitivity::modal_sensitivity) in the mode the equilibrium
/// is in, with the phases `request` fixes; the mode is returned with the result.
///
/// Errors: as [`modal_sensitivity`](super::sensitivity::modal_sensitivity), the mode errors
/// of [`equilibrium_point()`], and [`AnalysisError::InvalidArgument`] for a mode whose stuck
/// constraints depend on a parameter.
pub fn modal_sensitivity_in<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    request: &ModeRequest,
    opts: &SensitivityOptions<N>,
) -> Result<(ModalSensitivity, SwitchMode), AnalysisError> {
    let (eq, mode) = equilibrium_point(model, params, u, request, &opts.equilibrium.x0)?;
    let p = params.values();
    let names: Vec<&'static str> = M::Params::INFO.iter().map(|i| i.name).collect();
    let rows = stuck_rows(model, &p, u, &mode);
    check_constant_rows(model, &p, u, &mode, &rows, &names)?;
    let replaced = replaced(&rows);
    // F_x: the mode's Jacobian with the replaced rows.
    let (_, j) = crate::model::derivatives::jacobian_x_in(model, &p, &eq.x, u, Some(&mode));
    let mut fx = DMatrix::from_column_slice(N, N, j.as_slice());
    for (pv, r) in &replaced {
        for c in 0..N {
            fx[(*pv, c)] = r[c];
        }
    }
    let lu = fx.clone().lu();
    let singular = AnalysisError::Singular {
        what: "the mode's Jacobian ∂F/∂x",
        context: "∂x_eq/∂p = −F_x⁻¹ F_p in a mode",
        rcond: 0.0,
    };
    if !lu.is_invertible() {
        return Err(singular);
    }
    let mut dx = Vec::with_capacity(names.len());
    for (k, name) in names.iter().enumerate() {
        let mut fp = parameter_column(model, &p, &eq.x, u, &mode, k);
        for (pv, _) in &replaced {
            fp[*pv] = 0.0;
        }
        let d = lu.solve(&(-fp)).ok_or(singular.clone())?;
        dx.push((*name, d.iter().map(|v| v + 0.0).collect::<Vec<f64>>()));
    }
    // The reduced state matrix and its total derivatives.
    let e = mode_elimination(model, &p, u, &mode);
    let pick = DMatrix::from_fn(
        e.kept.len(),
        N,
        |i, c| if e.kept[i] == c { 1.0 } else { 0.0 },
    );
    let a = DMatrix::from_column_slice(N, N, j.as_slice());
    let a_r = &pick * &a * &e.q;
    let da: Vec<DMatrix<f64>> = dx
        .iter()
        .enumerate()
        .map(|(k, (_, d))| &pick * total_derivative(model, &p, &eq.x, u, &mode, k, d) * &e.q)
        .collect();
    let modes = modes_of(&a_r, &da, &p, opts.repeated_gap, opts.max_condition)?;
    Ok((
        ModalSensitivity {
            params: names,
            values: p,
            x: eq.x.iter().copied().collect(),
            dx,
            modes,
        },
        mode,
    ))
}

fn replaced(rows: &[Vec<f64>]) -> Vec<(usize, Vec<f64>)> {
    let mut out: Vec<(usize, Vec<f64>)> = Vec::new();
    for r in rows {
        let pv = (0..r.len())
            .filter(|j| !out.iter().any(|(k, _)| k == j))
            .max_by(|&i, &j| r[i].abs().total_cmp(&r[j].abs()));
        if let Some(pv) = pv
            && r[pv].abs() > 1e-12
        {
            out.push((pv, r.clone()));
        }
    }
    out
}

/// Refuse a mode whose stuck rows change when a parameter does (checked at ±1 % of each).
fn check_constant_rows<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    mode: &SwitchMode,
    rows: &[Vec<f64>],
    names: &[&str],
) -> Result<(), AnalysisError> {
    if rows.is_empty() {
        return Ok(());
    }
    for (k, name) in names.iter().enumerate() {
        let mut q = p.to_vec();
        q[k] = if q[k] == 0.0 { 1e-2 } else { q[k] * 1.01 };
        if stuck_rows(model, &q, u, mode) != rows {
            return Err(AnalysisError::InvalidArgument {
                name: "mode",
                context: CTX,
                reason: format!(
                    "the constraint of a stuck element depends on the parameter `{name}`: sensitivities in this mode are not available"
                ),
            });
        }
    }
    Ok(())
}

/// `∂f/∂p_k` in `mode` at `(x, u)`, exact.
fn parameter_column<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &SVector<f64, N>,
    u: &[f64],
    mode: &SwitchMode,
    k: usize,
) -> DVector<f64> {
    let pd: Vec<Dual64> = p
        .iter()
        .enumerate()
        .map(|(j, &v)| {
            if j == k {
                Dual64::from(v).derivative()
            } else {
                Dual64::from(v)
            }
        })
        .collect();
    let xd: [Dual64; N] = core::array::from_fn(|i| Dual64::from(x[i]));
    let ud: Vec<Dual64> = u.iter().map(|&v| Dual64::from(v)).collect();
    let f = model.rhs_in(&pd, &xd, &ud, mode);
    DVector::from_iterator(N, f.iter().map(|v| v.eps))
}

/// The total derivative of `A = ∂f/∂x` in `mode` along `p_k` with `x` moving by `dx`.
fn total_derivative<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    x: &SVector<f64, N>,
    u: &[f64],
    mode: &SwitchMode,
    k: usize,
    dx: &[f64],
) -> DMatrix<f64> {
    let pd: Vec<HyperDual64> = p
        .iter()
        .enumerate()
        .map(|(i, &v)| HyperDual64::new(v, 0.0, if i == k { 1.0 } else { 0.0 }, 0.0))
        .collect();
    let ud: Vec<HyperDual64> = u.iter().map(|&v| HyperDual64::from(v)).collect();
    let mut da = DMatrix::zeros(N, N);
    for c in 0..N {
        let xd: [HyperDual64; N] = core::array::from_fn(|i| {
            HyperDual64::new(x[i], if i == c { 1.0 } else { 0.0 }, dx[i], 0.0)
        });
        let f = model.rhs_in(&pd, &xd, &ud, mode);
        for (i, fi) in f.iter().enumerate() {
            da[(i, c)] = fi.eps1eps2;
        }
    }
    da
}
