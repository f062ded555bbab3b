//! Linearisation in a mode of the switching elements, on the mode's own minimal states.
//!
//! In a mode where elements are stuck, the state keeps every speed of the smooth model but
//! the dynamics hold each stuck element's slip `g·x` constant: the Jacobian then has one
//! zero eigenvalue per stuck element that belongs to no physical mode (and linearising the
//! smooth equations instead gives a wrong A, MSL #800). The linear model is therefore
//! reduced to the mode's constraint manifold `G x = 0`: for each independent row one state
//! (the one with the largest coefficient) is eliminated, `x = Q z` over the kept states `z`,
//! and `A_r = P A Q`, `B_r = P B`, `C_r = C Q`, with `P` picking the kept rows (exact,
//! because the mode's dynamics keep `G ẋ = 0`).

use nalgebra::{DMatrix, SVector};
use num_dual::{Dual64, DualSVec64};

use crate::error::AnalysisError;
use crate::linear::linearize::StateSpace;
use crate::model::derivatives::{jacobian_u_in, jacobian_x_in};
use crate::model::params::ParamSet;
use crate::model::{Model, Phase, SwitchMode, SwitchValues};

/// A linearisation in a mode: the reduced state space and the states it keeps.
#[derive(Clone, Debug)]
pub struct ModeLinearization {
    /// The state space over the kept states (all inputs; the named output).
    pub ss: StateSpace,
    /// Indices (into [`Model::STATES`]) of the kept states, in order.
    pub states: Vec<usize>,
    /// The mode.
    pub mode: SwitchMode,
}

/// The slip rows of the stuck elements of `mode` over the states (slips are linear).
pub(crate) fn stuck_rows<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    mode: &SwitchMode,
) -> Vec<Vec<f64>> {
    let n = M::SWITCHES.len();
    let slip = |x: &[f64; N]| {
        let mut v = vec![SwitchValues::default(); n];
        model.switch_values(p, x, u, mode, &mut v);
        v.into_iter().map(|s| s.slip).collect::<Vec<f64>>()
    };
    let s0 = slip(&[0.0; N]);
    let cols: Vec<Vec<f64>> = (0..N)
        .map(|j| {
            let mut e = [0.0; N];
            e[j] = 1.0;
            slip(&e).iter().zip(&s0).map(|(a, b)| a - b).collect()
        })
        .collect();
    (0..n)
        .filter(|&i| mode.phase(i) == Phase::Stuck)
        .map(|i| (0..N).map(|j| cols[j][i]).collect())
        .collect()
}

/// Linearise `model` in `mode` at `(x, u)` with the named output, reduced to the mode's
/// minimal states.
///
/// Errors: as [`linearize`](fn@crate::linearize).
pub fn linearize_mode<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    x: &SVector<f64, N>,
    u: &[f64],
    output_name: &str,
    mode: &SwitchMode,
) -> Result<ModeLinearization, AnalysisError> {
    linearize_mode_outputs(model, params, x, u, &[output_name], mode)
}

/// [`linearize_mode`] with several outputs: `C` and `D` have one row per name, in order.
///
/// Errors: as [`crate::linearize()`].
pub fn linearize_mode_outputs<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    x: &SVector<f64, N>,
    u: &[f64],
    outputs: &[&str],
    mode: &SwitchMode,
) -> Result<ModeLinearization, AnalysisError> {
    params.validate()?;
    let indices = crate::linearize::output_indices(model, outputs)?;
    if u.len() != M::INPUTS.len() {
        return Err(AnalysisError::Dimension {
            context: "linearize in a mode",
            what: "u",
            got: u.len().to_string(),
            expected: format!("{} (inputs {:?})", M::INPUTS.len(), M::INPUTS),
        });
    }
    let p = params.values();
    let (_, a) = jacobian_x_in(model, &p, x, u, Some(mode));
    let b = jacobian_u_in(model, &p, x, u, Some(mode));
    let a = DMatrix::from_iterator(N, N, a.iter().copied());
    // C and D of the output in this mode (an element's torque depends on the inputs).
    let mut c = DMatrix::zeros(indices.len(), N);
    for (row, &index) in indices.iter().enumerate() {
        let pd: Vec<DualSVec64<N>> = p.iter().map(|&v| DualSVec64::<N>::from(v)).collect();
        let ud: Vec<DualSVec64<N>> = u.iter().map(|&v| DualSVec64::<N>::from(v)).collect();
        let xd: [DualSVec64<N>; N] =
            core::array::from_fn(|i| DualSVec64::<N>::from_re(x[i]).derivative(i));
        let y = model.output_in(index, &pd, &xd, &ud, mode);
        let eps = y.eps.unwrap_generic(nalgebra::Const::<N>, nalgebra::U1);
        for j in 0..N {
            c[(row, j)] = eps[j];
        }
    }
    let d = DMatrix::from_fn(indices.len(), u.len(), |row, k| {
        let index = indices[row];
        let pd: Vec<Dual64> = p.iter().map(|&v| Dual64::from(v)).collect();
        let xd: [Dual64; N] = core::array::from_fn(|i| Dual64::from(x[i]));
        let ud: Vec<Dual64> = u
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
        model.output_in(index, &pd, &xd, &ud, mode).eps
    });
    // Reduced row echelon form of the stuck rows; each independent row eliminates its pivot.
    let mut rows = stuck_rows(model, &p, u, mode);
    let mut pivots: Vec<usize> = Vec::new();
    let mut kept_rows: Vec<Vec<f64>> = Vec::new();
    for r in rows.iter_mut() {
        for (k, &pv) in pivots.iter().enumerate() {
            let f = r[pv] / kept_rows[k][pv];
            if f != 0.0 {
                for j in 0..N {
                    r[j] -= f * kept_rows[k][j];
                }
            }
        }
        let scale = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        if scale <= 1e-12 {
            continue;
        }
        let pv = (0..N)
            .filter(|j| !pivots.contains(j))
            .max_by(|&i, &j| r[i].abs().total_cmp(&r[j].abs()))
            .unwrap_or(0);
        // Eliminate the new pivot from the earlier rows.
        for row in kept_rows.iter_mut() {
            let f = row[pv] / r[pv];
            if f != 0.0 {
                for j in 0..N {
                    row[j] -= f * r[j];
                }
            }
        }
        pivots.push(pv);
        kept_rows.push(r.clone());
    }
    let states: Vec<usize> = (0..N).filter(|j| !pivots.contains(j)).collect();
    let nk = states.len();
    // x = Q z: a kept state is itself; a pivot state is −Σ (row_j/row_pv) x_j over kept j.
    let mut q = DMatrix::<f64>::zeros(N, nk);
    for (col, &s) in states.iter().enumerate() {
        q[(s, col)] = 1.0;
    }
    for (k, &pv) in pivots.iter().enumerate() {
        for (col, &s) in states.iter().enumerate() {
            q[(pv, col)] = -kept_rows[k][s] / kept_rows[k][pv];
        }
    }
    let pick = DMatrix::from_fn(nk, N, |i, j| if states[i] == j { 1.0 } else { 0.0 });
    let ss = StateSpace::new(&pick * &a * &q, &pick * &b, &c * &q, d)?;
    Ok(ModeLinearization {
        ss,
        states,
        mode: *mode,
    })
}
