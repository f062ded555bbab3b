//! The orders of a train per revolution of a reference body.
//!
//! In steady rotation every body turns at a fixed multiple of the reference body's speed
//! where the kinematics have one freedom: the rigid-body mode of the undamped structure
//! (`K φ = 0`) gives those multiples exactly. Where they have several (a planetary set with
//! two members free), the ratios depend on the operating point, and the point's speeds are
//! used.
//!
//! In a mode of the switching elements the kinematics are the mode's: a stuck clutch or an
//! engaged freewheel joins its bodies, so the rigid-body rotation is that of the mode's
//! structure (mapped back to every speed by `ν = Q z`).

use nalgebra::SVector;

use super::operating_point::{OperatingPoint, speed_row};
use crate::error::AnalysisError;
use crate::linear::modal::{Normalization, undamped_modes};
use crate::model::stuck_constraints::mode_structure;
use crate::model::{Model, SwitchMode, toothed};

/// What excites at an order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ExcitationKind {
    /// Once per revolution of a shaft (unbalance, misalignment): the bodies turning at this
    /// order.
    Shaft,
    /// Once per tooth passing a mesh contact.
    Mesh,
}

/// One excitation order.
#[derive(Clone, Debug, PartialEq)]
pub struct Excitation {
    /// `shaft(BODY, …)` with the bodies turning at this order, or `mesh(NAME)`.
    pub name: String,
    /// Shaft or mesh.
    pub kind: ExcitationKind,
    /// Excitations per revolution of the reference body.
    pub order: f64,
}

/// The shaft orders (one per distinct speed ratio, the bodies named) and the mesh orders of
/// `model` per revolution of `body`, from the single rigid-body rotation of its structure
/// in the mode of `at` (no element stuck without it), else from `at` (an operating point).
pub fn orders<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    body: &str,
    at: Option<&OperatingPoint<N>>,
) -> Result<Vec<Excitation>, AnalysisError> {
    let free = SwitchMode::new(M::SWITCHES.len());
    let (u, mode) = match at {
        Some(op) => (op.u.clone(), op.mode),
        None => (vec![0.0; M::INPUTS.len()], free),
    };
    orders_in_mode(model, p, body, &u, &mode, at)
}

/// [`orders`] in `mode` at the inputs `u`: from the single rigid-body rotation of the
/// mode's structure, else from `at`.
pub fn orders_in_mode<M: Model<N>, const N: usize>(
    model: &M,
    p: &[f64],
    body: &str,
    u: &[f64],
    mode: &SwitchMode,
    at: Option<&OperatingPoint<N>>,
) -> Result<Vec<Excitation>, AnalysisError> {
    const CTX: &str = "orders";
    let s = speed_row(model, p, body)?;
    let ms = mode_structure(model, p, u, mode);
    let modes = undamped_modes(&ms.structure, Normalization::MaxAbs)?;
    let rigid: Vec<_> = modes.modes.iter().filter(|m| m.rigid).collect();
    let x: SVector<f64, N> = match (rigid.as_slice(), at) {
        ([m], _) => {
            let mut x = SVector::<f64, N>::zeros();
            let shape = nalgebra::DVector::from_column_slice(&m.shape);
            let speeds = &ms.q * shape;
            for (j, &i) in ms.speed_states.iter().enumerate() {
                x[i] = speeds[j];
            }
            x
        }
        (_, Some(op)) if s.dot(&op.x) != 0.0 => op.x,
        _ => {
            return Err(AnalysisError::InvalidArgument {
                name: "body",
                context: CTX,
                reason: format!(
                    "{}::{} has {} rigid-body rotations in its mode and no turning operating point was found: its speed ratios are not fixed",
                    M::TRAIN,
                    M::VARIANT,
                    rigid.len()
                ),
            });
        }
    };
    let omega_ref = s.dot(&x);
    if omega_ref.abs() < 1e-12 * x.amax().max(1e-300) {
        return Err(AnalysisError::InvalidArgument {
            name: "body",
            context: CTX,
            reason: format!("`{body}` does not turn in the steady rotation"),
        });
    }
    let xa: [f64; N] = x.data.0[0];
    let mut out: Vec<Excitation> = Vec::new();
    let mut shaft_orders: Vec<(f64, Vec<&str>)> = Vec::new();
    for (name, row) in model.quantities(p) {
        let Some(b) = name
            .strip_prefix("speed(")
            .and_then(|r| r.strip_suffix(')'))
        else {
            continue;
        };
        let w: f64 = row.iter().map(|&(i, c)| c * xa[i]).sum();
        let o = (w / omega_ref).abs();
        if o < 1e-9 {
            continue;
        }
        match shaft_orders
            .iter_mut()
            .find(|(v, _)| (v - o).abs() <= 1e-9 * o)
        {
            Some((_, names)) => names.push(b),
            None => shaft_orders.push((o, vec![b])),
        }
    }
    shaft_orders.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (o, names) in shaft_orders {
        out.push(Excitation {
            name: format!("shaft({})", names.join(", ")),
            kind: ExcitationKind::Shaft,
            order: o,
        });
    }
    for (name, w) in toothed::mesh_frequencies(model, p, &xa) {
        out.push(Excitation {
            name: format!("mesh({name})"),
            kind: ExcitationKind::Mesh,
            order: w / omega_ref.abs(),
        });
    }
    Ok(out)
}
