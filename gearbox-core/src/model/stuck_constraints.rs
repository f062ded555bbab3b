//! The constraints of a mode's stuck elements, and the structure of the mode.
//!
//! A stuck clutch, brake, engaged freewheel or self-locked lossy mesh holds its slip `g·x`
//! at zero: a linear constraint on the speeds, exactly like a rigid mesh's. In the mode it
//! joins its bodies into one constraint block, whose transmitted torque is the constraint's
//! multiplier. The model keeps the smooth model's states (the slip is conserved by the
//! mode's dynamics); analyses of the mode eliminate one speed per independent stuck row
//! ([`eliminate`]), so that the mass and stiffness matrices, the modes and the linear
//! models are the mode's own.

use nalgebra::DMatrix;

use super::structure::{Spring, Structure};
use super::switches::{Phase, SwitchMode, SwitchValues};
use super::variant::Model;
use crate::linalg::constraint_elimination::{ConstraintElimination, eliminate};

/// The slip rows of the stuck elements of `mode` over the states, in element order (slips
/// are linear in the state, so the rows are exact differences at unit states).
pub fn stuck_rows<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    mode: &SwitchMode,
) -> Vec<Vec<f64>> {
    let n = M::SWITCHES.len();
    if !(0..n).any(|i| mode.phase(i) == Phase::Stuck) {
        return Vec::new();
    }
    let mut v = vec![SwitchValues::default(); n];
    let mut slip = |x: &[f64; N]| {
        model.switch_values(p, x, u, mode, &mut v);
        v.iter().map(|s| s.slip).collect::<Vec<f64>>()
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

/// The elimination of the stuck constraints of `mode` over all states.
pub fn mode_elimination<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    mode: &SwitchMode,
) -> ConstraintElimination {
    eliminate(&stuck_rows(model, p, u, mode), N)
}

/// The structure of a mode with the map back to the smooth model's speed states.
#[derive(Clone, Debug, PartialEq)]
pub struct ModeStructure {
    /// The mode's structure: its speed coordinates are the kept speed states.
    pub structure: Structure,
    /// The smooth model's speed states.
    pub speed_states: Vec<usize>,
    /// `ν = Q z`: the smooth model's speeds (in `speed_states` order) from the mode's
    /// coordinates (in `structure.speed_states` order).
    pub q: DMatrix<f64>,
}

/// The structure of `model` in `mode` (see [`structure_in_mode`]) with the map back to the
/// smooth model's speed states.
pub fn mode_structure<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    mode: &SwitchMode,
) -> ModeStructure {
    let s = model.structure(p);
    let n = s.speed_states.len();
    let rows = stuck_rows(model, p, u, mode);
    let over_speeds: Vec<Vec<f64>> = rows
        .iter()
        .map(|r| s.speed_states.iter().map(|&i| r[i]).collect())
        .collect();
    let e = eliminate(&over_speeds, n);
    if e.is_identity() {
        return ModeStructure {
            speed_states: s.speed_states.clone(),
            q: e.q,
            structure: s,
        };
    }
    let q = &e.q;
    let mass: DMatrix<f64> = q.transpose() * &s.mass * q;
    let springs = s
        .springs
        .iter()
        .map(|sp| Spring {
            state: sp.state,
            stiffness: sp.stiffness,
            w: (0..q.ncols())
                .map(|c| (0..n).map(|j| sp.w[j] * q[(j, c)]).sum())
                .collect(),
        })
        .collect();
    let structure = Structure {
        speed_states: e.kept.iter().map(|&k| s.speed_states[k]).collect(),
        inertia: (0..mass.nrows()).map(|i| mass[(i, i)]).collect(),
        mass,
        springs,
    };
    ModeStructure {
        structure,
        speed_states: s.speed_states,
        q: e.q,
    }
}

/// The structure of `model` in `mode`: the smooth model's structure restricted to the
/// constraint manifold of the stuck elements (`ν = Q z` over the speed states, `M' = QᵀMQ`,
/// each spring's rate row `w' = wQ`). Without stuck elements, the structure itself.
pub fn structure_in_mode<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    u: &[f64],
    mode: &SwitchMode,
) -> Structure {
    mode_structure(model, p, u, mode).structure
}
