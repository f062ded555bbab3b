//! `simulate --sensitivity p1,p2`: the trajectory sensitivities of the run's states and
//! first output to the named parameters (the forward variational equations, solved with
//! the stiff solver at the run's tolerances), and those of the smooth step metrics: the
//! steady value, the largest maximum and its time, the overshoot and the mean peak spacing.

use std::collections::BTreeMap;

use gearbox::nalgebra::SVector;
use gearbox::{
    Model, ParamSet, PointSensitivity, RodasOptions, RodasSensitivityOptions,
    equilibrium_sensitivity, metric_sensitivity, output_sensitivity, point_sensitivity,
    simulate_sensitivity,
};
use serde_json::{Value, json};

use super::metrics::Metrics;
use super::{Run, strictly_increasing};
use crate::cli::CliError;
use crate::cli::common::json_num as num;

/// What `--sensitivity` adds: per parameter, the output's and the states' sensitivities at
/// the run's (strictly increasing) output times, and the metrics'.
pub struct Sensitivities {
    pub names: Vec<String>,
    pub t: Vec<f64>,
    /// `dy[k][j]`: the first output by parameter `k` at `t[j]`.
    pub dy: Vec<Vec<f64>>,
    /// `dx[k][j]`: the state by parameter `k` at `t[j]`.
    pub dx: Vec<Vec<Vec<f64>>>,
    pub metrics: Option<gearbox::MetricSensitivity>,
}

/// The parameter indices of `--sensitivity a,b`.
pub fn indices<M: Model<N>, const N: usize>(names: &[String]) -> Result<Vec<usize>, CliError> {
    let out = crate::cli::common::param_indices::<M, N>("--sensitivity", names)?;
    if !M::SWITCHES.is_empty() && !out.is_empty() {
        return Err(CliError::Usage(format!(
            "--sensitivity: {} / {} has switching elements, whose events make the sensitivities jump (not implemented)",
            M::TRAIN,
            M::VARIANT
        )));
    }
    Ok(out)
}

pub fn compute<M: Model<N>, const N: usize>(
    m: &M,
    p: &[f64],
    params: &[usize],
    r: &Run<N>,
    mx: &Metrics,
    from_equilibrium: bool,
) -> Result<Sensitivities, CliError> {
    let (t, _) = strictly_increasing(&r.traj.t, &r.y);
    let maxima: Vec<f64> = mx
        .peaks
        .as_ref()
        .map(|pk| pk.maxima.iter().map(|e| e.t).collect())
        .unwrap_or_default();
    // The run's times and the maxima's, in one increasing list.
    let mut times: Vec<f64> = t.iter().chain(&maxima).copied().collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    let t0 = times.first().copied().unwrap_or(0.0);
    let tf = times.last().copied().unwrap_or(t0);
    let x0 = r.traj.x.first().copied().unwrap_or_else(SVector::zeros);
    let opts = RodasSensitivityOptions {
        rodas: RodasOptions {
            times: Some(times.clone()),
            ..RodasOptions::with_tolerances(r.rtol, r.atol)
        },
        scales: params.iter().map(|&j| p[j]).collect(),
        ..RodasSensitivityOptions::default()
    };
    let failed = |e: &dyn std::fmt::Display| {
        CliError::Failed(format!("{} / {}: sensitivities: {e}", M::TRAIN, M::VARIANT))
    };
    // A run from the equilibrium starts where the parameters put it: s(t0) = ∂x_eq/∂p.
    let s0 = if from_equilibrium {
        let u0: Vec<f64> = r.signals.iter().map(|sig| sig.value(t0)).collect();
        Some(
            equilibrium_sensitivity(m, p, &u0, params, &x0).ok_or_else(|| {
                failed(&"the Jacobian is singular at the initial equilibrium (no ∂x_eq/∂p)")
            })?,
        )
    } else {
        None
    };
    let s = simulate_sensitivity(m, p, &r.signals, t0, tf, x0, s0, params, &opts)
        .map_err(|e| failed(&e))?;
    let at = |tk: f64| times.binary_search_by(|v| v.total_cmp(&tk)).ok();
    let np = params.len();
    let mut dy = vec![Vec::with_capacity(t.len()); np];
    let mut dx = vec![Vec::with_capacity(t.len()); np];
    for &tk in &t {
        let Some(j) = at(tk) else { continue };
        let (_, d) = output_sensitivity(m, p, params, r.output, &s.x[j], &s.s[j]);
        for k in 0..np {
            dy[k].push(d[k]);
            dx[k].push(s.s[j][k].as_slice().to_vec());
        }
    }
    let metrics = match (&r.x_final, &mx.peaks) {
        (Some(x_eq), Some(pk)) => equilibrium_sensitivity(m, p, &r.u_end, params, x_eq).map(|eq| {
            let (_, steady) = output_sensitivity(m, p, params, r.output, x_eq, &eq);
            let points: Vec<(f64, PointSensitivity)> = pk
                .maxima
                .iter()
                .filter_map(|e| {
                    let j = at(e.t)?;
                    let ps = point_sensitivity(
                        m, p, &r.signals, params, r.output, e.t, &s.x[j], &s.s[j],
                    );
                    Some((e.t, ps))
                })
                .collect();
            let largest = points
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.1.y.total_cmp(&b.1.1.y))
                .map(|(i, _)| i)
                .unwrap_or(usize::MAX);
            metric_sensitivity(&points, largest, steady)
        }),
        _ => None,
    };
    Ok(Sensitivities {
        names: params
            .iter()
            .map(|&j| <M::Params as ParamSet>::INFO[j].name.to_string())
            .collect(),
        t,
        dy,
        dx,
        metrics,
    })
}

fn by_name(names: &[String], v: &[f64]) -> BTreeMap<String, Value> {
    names
        .iter()
        .cloned()
        .zip(v.iter().map(|&x| num(x)))
        .collect()
}

/// The JSON of `--sensitivity`: `{params, t, output: {P: [...]}, states: {P: [[...]]},
/// metrics: {steady_state: {P: v}, max, t_max, overshoot, mean_period}}`.
pub fn json(s: &Sensitivities) -> Value {
    json!({
        "params": s.names,
        "t": s.t,
        "output": s.names.iter().cloned().zip(s.dy.iter().map(|v| json!(v))).collect::<BTreeMap<_, _>>(),
        "states": s.names.iter().cloned().zip(s.dx.iter().map(|v| json!(v))).collect::<BTreeMap<_, _>>(),
        "metrics": s.metrics.as_ref().map(|m| json!({
            "steady_state": by_name(&s.names, &m.steady_state),
            "max": by_name(&s.names, &m.max),
            "t_max": by_name(&s.names, &m.t_max),
            "overshoot": by_name(&s.names, &m.overshoot),
            "mean_period": by_name(&s.names, &m.mean_period),
        })),
    })
}

/// The text lines: one row per parameter, the metrics' sensitivities.
pub fn lines(s: &Sensitivities) -> Vec<String> {
    let mut out = vec![format!(
        "{:<10} {:>13} {:>13} {:>13} {:>13} {:>13}",
        "∂/∂p", "steady", "max", "t_max", "overshoot", "mean period"
    )];
    for (k, n) in s.names.iter().enumerate() {
        let v = |f: fn(&gearbox::MetricSensitivity) -> &Vec<f64>| {
            s.metrics.as_ref().map_or(f64::NAN, |m| f(m)[k])
        };
        out.push(format!(
            "{n:<10} {:>13.5e} {:>13.5e} {:>13.5e} {:>13.5e} {:>13.5e}",
            v(|m| &m.steady_state),
            v(|m| &m.max),
            v(|m| &m.t_max),
            v(|m| &m.overshoot),
            v(|m| &m.mean_period)
        ));
    }
    out
}
