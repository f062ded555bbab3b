//! A parameter study by continuation: at each value of one parameter, the equilibrium at
//! constant inputs, the damped modes of the linearisation there and the undamped natural
//! frequencies of the structure.
//!
//! **Continuation.** The first value's equilibrium starts Newton from rest; each later one
//! starts from the previous value's equilibrium, and only if that fails once more from rest.
//! A point that fails ends the sweep with [`SweepError`], naming the point: continuation past
//! it has no starting guess, and a sweep is only meaningful complete.

use nalgebra::SVector;

use crate::error::AnalysisError;
use crate::linear::linearize::{default_output, linearize};
use crate::linear::linearize_mode::linearize_mode;
use crate::linear::modal::{DampedMode, Normalization, damped_modes, undamped_modes};
use crate::model::Model;
use crate::model::params::{ParamError, ParamSet};
use crate::model::stuck_constraints::structure_in_mode;
use crate::operating_point::{ModeRequest, equilibrium_point, mode_map};

/// One value of the sweep.
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[derive(Clone, Debug, PartialEq)]
pub struct SweepPoint<const N: usize> {
    /// The parameter's value.
    pub value: f64,
    /// The equilibrium there (serialized as `equilibrium`, a list).
    #[cfg_attr(
        feature = "serde",
        serde(rename = "equilibrium", serialize_with = "crate::serialize::vector")
    )]
    pub x: SVector<f64, N>,
    /// Newton iterations of that equilibrium.
    pub iterations: usize,
    /// The damped modes from the poles of the linearisation: one per conjugate pair and per
    /// real pole, in increasing ωn (see [`damped_modes`]).
    pub modes: Vec<DampedMode>,
    /// The non-rigid undamped natural frequencies (rad/s), increasing.
    pub undamped: Vec<f64>,
    /// The mode of the switching elements at the equilibrium, `{ELEMENT: PHASE}` (empty
    /// for a smooth model).
    pub mode: std::collections::BTreeMap<String, String>,
}

/// Why a sweep stopped.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// A value the model rejects (checked for every value before anything is computed).
    #[error("a value is rejected: {0}")]
    Param(#[from] ParamError),
    /// The analysis failed at a point.
    #[error("sweep point {}/{total}, {param} = {value}: {source}", index + 1)]
    Point {
        /// Its index (0-based).
        index: usize,
        /// The number of points.
        total: usize,
        /// The parameter.
        param: String,
        /// Its value there.
        value: f64,
        /// What failed.
        source: Box<AnalysisError>,
    },
}

/// `n ≥ 2` values from `from` to `to` inclusive (the ends exactly), equally spaced, or
/// logarithmically (`log`; then both ends must be positive, which the caller checks).
pub fn sweep_values(from: f64, to: f64, n: usize, log: bool) -> Vec<f64> {
    let last = n.saturating_sub(1).max(1) as f64;
    let (lo, hi) = if log {
        (from.log10(), to.log10())
    } else {
        (from, to)
    };
    (0..n)
        .map(|k| match k {
            0 => from,
            _ if k == n - 1 => to,
            _ => {
                // (1 − t)·lo + t·hi: no overflow for ends near ±f64::MAX.
                let t = k as f64 / last;
                let v = (1.0 - t) * lo + t * hi;
                if log { 10f64.powf(v) } else { v }
            }
        })
        .collect()
}

/// Sweep `param` of `base` over `values` at the constant inputs `u`, with continuation;
/// `on_point(i)` is called after each point (for a progress bar). The linearisation's output
/// is the model's default one ([`default_output`]; the poles do not depend on it).
///
/// Errors: [`SweepError::Param`] for an unknown parameter or a value the model rejects
/// (before any computation), [`SweepError::Point`] for a point whose equilibrium,
/// linearisation or modal analysis fails.
pub fn parameter_sweep<M: Model<N>, const N: usize>(
    model: &M,
    base: &M::Params,
    param: &str,
    values: &[f64],
    u: &[f64],
    on_point: impl FnMut(usize),
) -> Result<Vec<SweepPoint<N>>, SweepError> {
    parameter_sweep_in(
        model,
        base,
        param,
        values,
        u,
        &ModeRequest::none(),
        on_point,
    )
}

/// [`parameter_sweep`] in the mode `mode` fixes: at each point the equilibrium is the one
/// whose mode the mode logic decides (the requested phases fixed), and its poles and
/// undamped modes are those of that mode (a stuck clutch's bodies turn together).
///
/// Errors: as [`parameter_sweep`]; a requested phase that cannot hold at a point fails it.
pub fn parameter_sweep_in<M: Model<N>, const N: usize>(
    model: &M,
    base: &M::Params,
    param: &str,
    values: &[f64],
    u: &[f64],
    mode: &ModeRequest,
    mut on_point: impl FnMut(usize),
) -> Result<Vec<SweepPoint<N>>, SweepError> {
    let params: Vec<M::Params> = values
        .iter()
        .map(|&v| {
            let mut p = base.clone();
            p.set(param, v)?;
            p.validate()?;
            Ok(p)
        })
        .collect::<Result<_, ParamError>>()?;
    let output = default_output(model).map(|i| M::OUTPUTS[i]);
    let total = values.len();
    let mut points = Vec::with_capacity(total);
    let mut guess: Option<SVector<f64, N>> = None;
    for (index, (&value, p)) in values.iter().zip(&params).enumerate() {
        let failed = |source: AnalysisError| SweepError::Point {
            index,
            total,
            param: param.to_string(),
            value,
            source: Box::new(source),
        };
        let (eq, sw) = match guess {
            Some(x0) => equilibrium_point(model, p, u, mode, &x0)
                .or_else(|_| equilibrium_point(model, p, u, mode, &SVector::zeros())),
            None => equilibrium_point(model, p, u, mode, &SVector::zeros()),
        }
        .map_err(failed)?;
        let pv = p.values();
        let poles = match output {
            Some(name) if M::SWITCHES.is_empty() => linearize(model, p, &eq.x, u, name)
                .and_then(|ss| ss.poles())
                .map_err(failed)?,
            Some(name) => linearize_mode(model, p, &eq.x, u, name, &sw)
                .and_then(|lin| lin.ss.poles())
                .map_err(failed)?,
            None => {
                let (_, a) = crate::model::derivatives::jacobian_x(model, &pv, &eq.x, u);
                let a = nalgebra::DMatrix::from_iterator(N, N, a.iter().copied());
                crate::linalg::eigenvalues::eigenvalues(&a, "A", "parameter sweep")
                    .map_err(failed)?
            }
        };
        let modal = undamped_modes(
            &structure_in_mode(model, &pv, u, &sw),
            Normalization::MaxAbs,
        )
        .map_err(failed)?;
        guess = Some(eq.x);
        points.push(SweepPoint {
            value,
            x: eq.x,
            iterations: eq.iterations,
            modes: damped_modes(&poles),
            undamped: modal
                .modes
                .iter()
                .filter(|md| !md.rigid)
                .map(|md| md.omega)
                .collect(),
            mode: mode_map::<M, N>(&sw),
        });
        on_point(index + 1);
    }
    Ok(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_hit_both_ends_exactly() {
        let v = sweep_values(1e5, 1e9, 5, true);
        assert_eq!(v.len(), 5);
        assert_eq!((v[0], v[4]), (1e5, 1e9));
        for (k, x) in v.iter().enumerate() {
            assert!((x.log10() - (5.0 + k as f64)).abs() < 1e-12);
        }
        let v = sweep_values(3.0, -1.0, 5, false);
        assert_eq!(v, [3.0, 2.0, 1.0, 0.0, -1.0]);
    }
}
