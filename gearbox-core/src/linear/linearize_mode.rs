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
use crate::model::stuck_constraints::mode_elimination;
use crate::model::{Model, SwitchMode};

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
    // The mode's constraint manifold: each independent stuck row eliminates one state.
    let e = mode_elimination(model, &p, u, mode);
    let (states, q) = (e.kept, e.q);
    let nk = states.len();
    let pick = DMatrix::from_fn(nk, N, |i, j| if states[i] == j { 1.0 } else { 0.0 });
    let ss = StateSpace::new(&pick * &a * &q, &pick * &b, &c * &q, d)?;
    Ok(ModeLinearization {
        ss,
        states,
        mode: *mode,
    })
}

/// Linearise `model` at an operating point, in its mode, with the named outputs: on the
/// mode's own states where elements are stuck, on every state for a smooth model (the same
/// as [`linearize_outputs`](crate::linear::linearize::linearize_outputs)).
///
/// Errors: as [`crate::linearize()`].
pub fn linearize_at_point<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    point: &crate::operating_point::OperatingPoint<N>,
    outputs: &[&str],
) -> Result<ModeLinearization, AnalysisError> {
    if M::SWITCHES.is_empty() {
        let ss = crate::linear::linearize::linearize_outputs(
            model, params, &point.x, &point.u, outputs,
        )?;
        return Ok(ModeLinearization {
            ss,
            states: (0..N).collect(),
            mode: point.mode,
        });
    }
    linearize_mode_outputs(model, params, &point.x, &point.u, outputs, &point.mode)
}

/// The undamped modes of `model` at an operating point: of the structure of its mode (a
/// stuck element's bodies turn together).
///
/// Errors: as [`undamped_modes`](crate::linear::modal::undamped_modes).
pub fn modes_at_point<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    point: &crate::operating_point::OperatingPoint<N>,
    norm: crate::linear::modal::Normalization,
) -> Result<crate::linear::modal::ModalAnalysis, AnalysisError> {
    crate::linear::modal::undamped_modes(
        &crate::model::stuck_constraints::structure_in_mode(model, p, &point.u, &point.mode),
        norm,
    )
}
