//! `gearbox simulate MODEL`: a run with input signals from rest, a given state or an
//! equilibrium, with the events of the switching elements and the output's metrics.

use nalgebra::SVector;
use serde_json::json;

mod metrics;
mod sensitivity;

use super::common::{self, ModelArgs};
use super::{CliError, print_json};
use gearbox::Catalog;
use gearbox::{
    EquilibriumOptions, Method, Model, ParamSet, Signal, SimOptions, SwitchMode, Trajectory,
    VariantVisitor, equilibrium, initial_state_from, simulate as run_sim,
};

/// The solvers `--solver` takes.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solver {
    /// MATLAB's ode45 (Dormand–Prince 5(4), Refine = 4 output); default rtol 1e-3, atol 1e-6.
    Ode45,
    /// Dormand–Prince 5(4) with Hairer's step control and dense output; default rtol 1e-6, atol 1e-9.
    Dopri5,
    /// Rodas4 (Rosenbrock, L-stable) with the exact Jacobian; default rtol 1e-6, atol 1e-9.
    #[value(alias = "rodas", alias = "radau")]
    Stiff,
}

#[derive(clap::Args, Debug)]
#[command(after_long_help = gearbox::Signal::grammar())]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Step torque applied at t = 0 to the first input (N·m); the same as `--input FIRST=T`.
    #[arg(long, allow_hyphen_values = true)]
    pub torque: Option<f64>,
    /// An initial value `NAME=VALUE` (repeatable): a state as `gearbox models` lists it,
    /// `speed(BODY)` for any body or `deflection(ELEMENT)` for any spring; the rest 0 (or, with
    /// --from-equilibrium, the equilibrium's).
    #[arg(
        long = "initial",
        value_name = "NAME=VALUE",
        allow_hyphen_values = true
    )]
    pub initial: Vec<String>,
    /// Start at the equilibrium of the inputs' values at t = 0.
    #[arg(long)]
    pub from_equilibrium: bool,
    /// Solver.
    #[arg(long, value_enum, default_value = "ode45")]
    pub solver: Solver,
    /// Relative tolerance (default: the solver's).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance (default: the solver's).
    #[arg(long)]
    pub atol: Option<f64>,
    /// End time (s).
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub t_end: f64,
    /// Output (repeatable; default `twist` where declared, else the model's first). The
    /// first is the one whose metrics are reported (`output` in the JSON); the CSV has a
    /// column and the SVG a curve for each.
    #[arg(long)]
    pub output: Vec<String>,
    /// Also report the state and every output interpolated at these times, `t1,t2,…`.
    #[arg(long, allow_hyphen_values = true)]
    pub times: Option<String>,
    /// Write the samples to this CSV file (header row with units).
    #[arg(long)]
    pub csv: Option<std::path::PathBuf>,
    /// Write a plot of the output against time to this SVG file (events marked).
    #[arg(long)]
    pub svg: Option<std::path::PathBuf>,
    /// Which metrics the text shows: `accurate` (stepinfo, the damped period from the
    /// dominant pair and from refined peaks) or `report` (the report's method); the JSON has
    /// both.
    #[arg(long, value_enum, default_value = "accurate")]
    pub metrics: metrics::Which,
    /// Also integrate the sensitivities of the states, the output and the step metrics to
    /// these parameters, `a,b,…` (forward variational equations, stiff solver; `sensitivity`
    /// in the JSON).
    #[arg(long, value_delimiter = ',', value_name = "PARAMS")]
    pub sensitivity: Vec<String>,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// An output's name with its unit: `engine_speed [rad/s]` (`brackets`) or `(rad/s)`.
fn with_unit<M: Model<N>, const N: usize>(i: usize, brackets: bool) -> String {
    let name = M::OUTPUTS[i];
    match M::OUTPUT_UNITS.get(i).copied().unwrap_or("") {
        "" => name.to_string(),
        u if brackets => format!("{name} [{u}]"),
        u => format!("{name} ({u})"),
    }
}

/// The CSV text: `t [s]`, every state, the outputs, with units in the header.
pub fn csv_text<M: Model<N>, const N: usize>(r: &Run<N>) -> Result<String, CliError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["t [s]".to_string()];
    header.extend(
        M::STATES
            .iter()
            .zip(M::STATE_UNITS)
            .map(|(n, u)| format!("{n} [{u}]")),
    );
    header.extend(r.outputs.iter().map(|&i| with_unit::<M, N>(i, true)));
    let bad = |e: csv::Error| CliError::Failed(format!("CSV: {e}"));
    w.write_record(&header).map_err(bad)?;
    for (k, (t, x)) in r.traj.t.iter().zip(&r.traj.x).enumerate() {
        let mut row = vec![format!("{t:e}")];
        row.extend(x.iter().map(|v| format!("{v:e}")));
        row.extend(r.ys.iter().map(|y| format!("{:e}", y[k])));
        w.write_record(&row).map_err(bad)?;
    }
    w.into_inner()
        .map_err(|e| CliError::Failed(format!("CSV: {e}")))
        .and_then(|b| String::from_utf8(b).map_err(|e| CliError::Failed(e.to_string())))
}

/// What the inputs are, for titles: `tm = 30` or `t_e = sine(…)`.
fn inputs_text<M: Model<N>, const N: usize>(signals: &[Signal]) -> String {
    M::INPUTS
        .iter()
        .zip(signals)
        .map(|(n, s)| format!("{n} = {s}"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The most events an SVG labels one by one.
const MAX_LABELLED_EVENTS: usize = 8;

/// The SVG plot of the outputs against time, with the events marked on the first curve.
pub fn svg_text<M: Model<N>, const N: usize>(r: &Run<N>, a: &Args) -> Result<String, CliError> {
    use gearbox::plot::{LINE_CHART_SIZE, LineChart, Marker, Series, line_chart};
    let solver = format!("{:?}", a.solver).to_lowercase();
    // Beyond a few events (a rattle) labels would cover the curve: dots only, and what they
    // are in the axis label.
    let events = &r.traj.events;
    let labelled = events.len() <= MAX_LABELLED_EVENTS;
    let mut kinds: Vec<String> = Vec::new();
    for e in events {
        let k = format!("{} {}", e.name, e.kind.name());
        if !kinds.contains(&k) {
            kinds.push(k);
        }
    }
    let x_label = if labelled || events.is_empty() {
        "Time (s)".to_string()
    } else {
        format!(
            "Time (s); dots: {} events ({})",
            events.len(),
            kinds.join(", ")
        )
    };
    let markers = r
        .traj
        .events
        .iter()
        .map(|e| {
            let k = r
                .traj
                .t
                .partition_point(|t| *t < e.t)
                .min(r.y.len().saturating_sub(1));
            Marker {
                x: e.t,
                y: r.y.get(k).copied().unwrap_or(0.0),
                label: if labelled {
                    format!("{} {}", e.name, e.kind.name())
                } else {
                    String::new()
                },
            }
        })
        .collect();
    let chart = LineChart {
        title: format!(
            "{} / {}: {}",
            M::TRAIN,
            M::VARIANT,
            inputs_text::<M, N>(&r.signals)
        ),
        x_label,
        y_label: r
            .outputs
            .iter()
            .map(|&i| with_unit::<M, N>(i, false))
            .collect::<Vec<_>>()
            .join(", "),
        series: r
            .outputs
            .iter()
            .zip(&r.ys)
            .map(|(&i, y)| {
                Series::new(
                    format!("{}, {solver}", M::OUTPUTS[i]),
                    r.traj.t.clone(),
                    y.clone(),
                )
            })
            .collect(),
        log_x: false,
        log_y: false,
        markers,
    };
    line_chart(&chart, LINE_CHART_SIZE.0, LINE_CHART_SIZE.1)
        .map_err(|e| CliError::Failed(format!("plot: {e}")))
}

/// A state and every declared output at a time.
pub struct Sample<const N: usize> {
    pub t: f64,
    pub x: SVector<f64, N>,
    pub outputs: Vec<f64>,
}

/// A finished simulation of one variant.
pub struct Run<const N: usize> {
    pub traj: Trajectory<N>,
    pub signals: Vec<Signal>,
    /// The output whose metrics are reported (the first of `outputs`).
    pub output: usize,
    pub y: Vec<f64>,
    /// Every output asked for, with its values at the trajectory's times.
    pub outputs: Vec<usize>,
    pub ys: Vec<Vec<f64>>,
    pub samples: Vec<Sample<N>>,
    pub y_final: f64,
    /// The equilibrium of the final inputs (the run's steady state), where there is one.
    pub x_final: Option<SVector<f64, N>>,
    /// The final inputs.
    pub u_end: Vec<f64>,
    /// The solver's relative and absolute tolerances.
    pub rtol: f64,
    pub atol: f64,
}

/// Every declared output at a state.
fn outputs<M: Model<N>, const N: usize>(
    m: &M,
    p: &[f64],
    signals: &[Signal],
    t: f64,
    x: &SVector<f64, N>,
    mode: &SwitchMode,
) -> Vec<f64> {
    let u: Vec<f64> = signals.iter().map(|s| s.value(t)).collect();
    (0..M::OUTPUTS.len())
        .map(|i| m.output_in(i, p, &x.data.0[0], &u, mode))
        .collect()
}

/// `NAME=VALUE` pairs of `--initial`.
fn initial_values(list: &[String]) -> Result<Vec<(String, f64)>, CliError> {
    list.iter()
        .map(|s| {
            let (name, value) = s.split_once('=').ok_or_else(|| {
                CliError::Usage(format!("--initial expects NAME=VALUE, got `{s}`"))
            })?;
            let v: f64 = value.trim().parse().map_err(|_| {
                CliError::Usage(format!(
                    "--initial {}: `{}` is not a number",
                    name.trim(),
                    value.trim()
                ))
            })?;
            if !v.is_finite() {
                return Err(CliError::Usage(format!(
                    "--initial {}: {v} is not finite",
                    name.trim()
                )));
            }
            Ok((name.trim().to_string(), v))
        })
        .collect()
}

/// Run the simulation `a` asks for on the concrete variant `M`.
pub fn simulate<M: Model<N>, const N: usize>(m: M, a: &Args) -> Result<Run<N>, CliError> {
    let params = common::params::<M, N>(&a.model)?;
    let signals = common::signals::<M, N>(&a.model, a.torque, "--torque")?;
    let chosen: Vec<usize> = if a.output.is_empty() {
        vec![common::output(&m, None)?]
    } else {
        a.output
            .iter()
            .map(|n| common::output(&m, Some(n)))
            .collect::<Result<_, _>>()?
    };
    let output = chosen[0];
    if !(a.t_end.is_finite() && a.t_end > 0.0) {
        return Err(CliError::Usage(format!(
            "--t-end {} must be a positive finite time",
            a.t_end
        )));
    }
    for (flag, v) in [("--rtol", a.rtol), ("--atol", a.atol)] {
        if let Some(v) = v
            && !(v.is_finite() && v > 0.0)
        {
            return Err(CliError::Usage(format!(
                "{flag} {v} must be a positive finite number"
            )));
        }
    }
    for (flag, path) in [("--csv", &a.csv), ("--svg", &a.svg)] {
        if let Some(p) = path {
            common::check_writable(flag, p)?;
        }
    }
    let times = a.times.as_deref().map(common::times).transpose()?;
    if let Some(ts) = &times
        && let Some(t) = ts.iter().find(|t| **t < 0.0 || **t > a.t_end)
    {
        return Err(CliError::Usage(format!(
            "--times: {t} is outside [0, {}]",
            a.t_end
        )));
    }
    let initial = initial_values(&a.initial)?;
    let p = params.values();
    let u0: Vec<f64> = signals.iter().map(|s| s.value(0.0)).collect();
    let base = if a.from_equilibrium {
        equilibrium(&m, &params, &u0, &EquilibriumOptions::default())
            .map_err(|e| {
                CliError::Failed(format!(
                    "{} / {}: --from-equilibrium: {e}",
                    M::TRAIN,
                    M::VARIANT
                ))
            })?
            .x
    } else {
        SVector::<f64, N>::zeros()
    };
    let x0 = initial_state_from(&m, &p, &base, &initial)
        .map_err(|e| CliError::Usage(format!("--initial: {e}")))?;
    let method = match a.solver {
        Solver::Ode45 => Method::ode45(a.rtol, a.atol),
        Solver::Dopri5 => Method::dopri5(a.rtol, a.atol),
        Solver::Stiff => Method::rodas(a.rtol, a.atol),
    };
    let (rtol, atol) = method.tolerances();
    let opts = SimOptions {
        method,
        ..SimOptions::default()
    };
    let traj = run_sim(&m, &p, &signals, 0.0, a.t_end, x0, &opts)
        .map_err(|e| CliError::Failed(format!("{} / {}: {e}", M::TRAIN, M::VARIANT)))?;
    let ys: Vec<Vec<f64>> = chosen
        .iter()
        .map(|&k| {
            (0..traj.t.len())
                .map(|i| {
                    let u: Vec<f64> = signals.iter().map(|s| s.value(traj.t[i])).collect();
                    m.output_in(k, &p, &traj.x[i].data.0[0], &u, &traj.mode_at(i))
                })
                .collect()
        })
        .collect();
    let y = ys[0].clone();
    let samples = match &times {
        Some(ts) => ts
            .iter()
            .map(|&t| {
                let (x, mode) = traj.sample(t).unwrap_or((
                    SVector::repeat(f64::NAN),
                    SwitchMode::new(M::SWITCHES.len()),
                ));
                let outputs = outputs(&m, &p, &signals, t, &x, &mode);
                Sample { t, x, outputs }
            })
            .collect(),
        None => (0..traj.t.len())
            .map(|i| Sample {
                t: traj.t[i],
                x: traj.x[i],
                outputs: outputs(&m, &p, &signals, traj.t[i], &traj.x[i], &traj.mode_at(i)),
            })
            .collect(),
    };
    // The final value for stepinfo: the output at the equilibrium of the final inputs, when
    // there is one.
    let x_end = *traj.x.last().unwrap_or(&x0);
    let u_end: Vec<f64> = signals.iter().map(|s| s.value(a.t_end)).collect();
    let x_final = equilibrium(&m, &params, &u_end, &EquilibriumOptions::from_guess(x_end))
        .ok()
        .map(|e| e.x);
    let y_final = match &x_final {
        Some(x) => {
            let mode = traj.mode_at(traj.t.len().saturating_sub(1));
            m.output_in(output, &p, &x.data.0[0], &u_end, &mode)
        }
        None => y.last().copied().unwrap_or(f64::NAN),
    };
    Ok(Run {
        traj,
        signals,
        output,
        y,
        outputs: chosen,
        ys,
        samples,
        y_final,
        x_final,
        u_end,
        rtol,
        atol,
    })
}

/// The samples with each repeated time (a switch) kept once, its later value.
fn strictly_increasing(t: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (mut ot, mut oy): (Vec<f64>, Vec<f64>) =
        (Vec::with_capacity(t.len()), Vec::with_capacity(t.len()));
    for (ti, yi) in t.iter().zip(y) {
        if ot.last().is_some_and(|l| *l >= *ti) {
            ot.pop();
            oy.pop();
        }
        ot.push(*ti);
        oy.push(*yi);
    }
    (ot, oy)
}

struct Visit<'a>(&'a Args);

impl VariantVisitor for Visit<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let a = self.0;
        let sens_params = sensitivity::indices::<M, N>(&a.sensitivity)?;
        let r = simulate(m, a)?;
        // Files first: an unwritable destination fails the command before anything prints.
        if let Some(path) = &a.csv {
            gearbox::output::write_atomic(path, csv_text::<M, N>(&r)?.as_bytes())
                .map_err(|e| CliError::Failed(e.to_string()))?;
        }
        if let Some(path) = &a.svg {
            gearbox::output::write_atomic(path, svg_text::<M, N>(&r, a)?.as_bytes())
                .map_err(|e| CliError::Failed(e.to_string()))?;
        }
        // The metrics take one value per time: at a switch (a repeated time) the later one.
        let (mt, my) = strictly_increasing(&r.traj.t, &r.y);
        let params = common::params::<M, N>(&a.model)?;
        let mx = metrics::compute(&m, &params, &r, &mt, &my);
        let st = r.traj.stats;
        let out_name = M::OUTPUTS[r.output];
        let sens = if sens_params.is_empty() {
            None
        } else {
            let p = gearbox::ParamSet::values(&params);
            Some(sensitivity::compute(
                &m,
                &p,
                &sens_params,
                &r,
                &mx,
                a.from_equilibrium,
            )?)
        };
        if a.json {
            let events: Vec<_> = r
                .traj
                .events
                .iter()
                .map(|e| json!({"t": e.t, "element": e.name, "kind": e.kind.name(),
                                "from": format!("{:?}", e.from).to_lowercase(), "to": format!("{:?}", e.to).to_lowercase(),
                                "change": e.change(M::SWITCHES[e.element].kind)}))
                .collect();
            let samples: Vec<_> = r
                .samples
                .iter()
                .map(|s| {
                    let outs: serde_json::Map<String, serde_json::Value> = M::OUTPUTS
                        .iter()
                        .zip(&s.outputs)
                        .map(|(n, v)| (n.to_string(), json!(v)))
                        .collect();
                    json!({"t": s.t, "x": s.x.as_slice(), "outputs": outs})
                })
                .collect();
            let v = json!({
                "model": M::TRAIN, "variant": M::VARIANT, "output_name": out_name, "state_names": M::STATES.as_slice(),
                "inputs": M::INPUTS.iter().zip(&r.signals).map(|(n, s)| (n.to_string(), json!(s.to_string()))).collect::<serde_json::Map<_, _>>(),
                "initial_state": r.traj.x.first().map(|x| x.as_slice().to_vec()),
                "t": r.traj.t,
                "states": r.traj.x.iter().map(|x| x.as_slice().to_vec()).collect::<Vec<_>>(),
                "output": r.y,
                "events": events,
                "samples": samples,
                "metrics": metrics::json(&mx, r.y_final),
                "sensitivity": sens.as_ref().map(sensitivity::json),
                "stats": {"steps": st.steps, "failed": st.rejected, "rhs_evals": st.rhs_evals, "jacobian_evals": st.jacobian_evals,
                          "lu_decompositions": st.lu_decompositions, "points": st.points, "segments": r.traj.segments.len()},
            });
            return print_json(&v);
        }
        outln!(
            "{} / {}: {} from {}, {} on [0, {}] s",
            M::TRAIN,
            M::VARIANT,
            inputs_text::<M, N>(&r.signals),
            if a.from_equilibrium {
                "equilibrium"
            } else if a.initial.is_empty() {
                "rest"
            } else {
                "the given state"
            },
            format!("{:?}", a.solver).to_lowercase(),
            a.t_end
        );
        outln!(
            "  {} steps ({} rejected), {} rhs evaluations, {} Jacobians, {} output points",
            st.steps,
            st.rejected,
            st.rhs_evals,
            st.jacobian_evals,
            st.points
        );
        if !r.traj.events.is_empty() {
            outln!("  events ({}):", r.traj.events.len());
            for e in r.traj.events.iter().take(20) {
                outln!(
                    "    t = {:<14.9} {:<12} {:<14} {}",
                    e.t,
                    e.name,
                    e.kind.name(),
                    e.change(M::SWITCHES[e.element].kind)
                );
            }
            if r.traj.events.len() > 20 {
                outln!(
                    "    … {} more (--json lists them all)",
                    r.traj.events.len() - 20
                );
            }
        }
        outln!("  output {out_name}:");
        for line in metrics::lines(&mx, r.y_final, a.metrics) {
            outln!("    {line}");
        }
        if let Some(s) = &sens {
            outln!("  sensitivities of the metrics of {out_name}:");
            for line in sensitivity::lines(s) {
                outln!("    {line}");
            }
        }
        if let Some(x) = r.traj.x.last() {
            outln!("  final state:");
            for (n, v) in M::STATES.iter().zip(x.iter()) {
                outln!("    {n:<24} {v:.6e}");
            }
        }
        if a.times.is_some() {
            for s in &r.samples {
                outln!("  t = {}: {:?}", s.t, s.x.as_slice());
            }
        }
        Ok(())
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model.model, a.model.variant.as_deref(), Visit(&a))?
}
