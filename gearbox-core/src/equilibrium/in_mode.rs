//! Equilibria in a mode of the switching elements: each stuck element's slip held at zero,
//! and the equilibrium whose decided mode is the one it was computed in.

use super::{Equilibrium, EquilibriumOptions, newton};
use crate::error::AnalysisError;
use crate::hybrid::complementarity::{ModeOptions, decide};
use crate::hybrid::switching::natural_mode;
use crate::model::derivatives::jacobian_x_in;
use crate::model::params::ParamSet;
use crate::model::stuck_constraints::stuck_rows;
use crate::model::{Model, SwitchMode};

/// The equilibrium of `model` in `mode` at constant inputs: damped Newton on the mode's
/// equations with each stuck element's slip held at zero in place of the equation of the
/// state it eliminates (so the Jacobian is regular where the smooth one is not: a stuck
/// clutch leaves the slip direction free).
pub fn equilibrium_in_mode<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    mode: &SwitchMode,
    opts: &EquilibriumOptions<N>,
) -> Result<Equilibrium<N>, AnalysisError> {
    params.validate()?;
    let p = params.values();
    let rows = stuck_rows(model, &p, u, mode);
    // Each independent row replaces the equation of its largest entry's state.
    let mut replaced: Vec<(usize, Vec<f64>)> = Vec::new();
    for r in rows {
        let pv = (0..N)
            .filter(|j| !replaced.iter().any(|(k, _)| k == j))
            .max_by(|&i, &j| r[i].abs().total_cmp(&r[j].abs()));
        if let Some(pv) = pv
            && r[pv].abs() > 1e-12
        {
            replaced.push((pv, r));
        }
    }
    newton(
        |x| {
            let (mut f, mut j) = jacobian_x_in(model, &p, x, u, Some(mode));
            for (pv, r) in &replaced {
                f[*pv] = (0..N).map(|k| r[k] * x[k]).sum();
                for k in 0..N {
                    j[(*pv, k)] = r[k];
                }
            }
            (f, j)
        },
        opts,
    )
}

/// An equilibrium and the mode it is consistent in: from the mode the state suggests, the
/// equilibrium of that mode, the mode decided there again, until they agree (a few rounds).
pub fn consistent_equilibrium<M: Model<N>, const N: usize>(
    model: &M,
    params: &M::Params,
    u: &[f64],
    opts: &EquilibriumOptions<N>,
) -> Result<(Equilibrium<N>, SwitchMode), AnalysisError> {
    let p = params.values();
    let mut x = opts.x0;
    let mut mode = natural_mode(model, &p, &x.data.0[0], u);
    for _ in 0..8 {
        let guess = EquilibriumOptions {
            x0: x,
            ..opts.clone()
        };
        let eq = equilibrium_in_mode(model, params, u, &mode, &guess)?;
        let next = decide(
            model,
            &p,
            &eq.x.data.0[0],
            u,
            0.0,
            &mode,
            None,
            &ModeOptions::default(),
        )
        .map_err(|e| AnalysisError::InvalidArgument {
            name: "mode",
            context: "equilibrium in a mode",
            reason: e.to_string(),
        })?;
        if next == mode {
            return Ok((eq, mode));
        }
        mode = next;
        x = eq.x;
    }
    Err(AnalysisError::NoConvergence {
        iterations: 8,
        residual: f64::NAN,
        reason: "the mode of the switching elements kept changing between equilibria",
    })
}
