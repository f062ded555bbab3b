//! `gearbox montecarlo MODEL --samples N [--vary NAME=DIST …]`: a Monte Carlo study of the
//! parameters ([`gearbox::monte_carlo`]). Each sample draws the varied parameters, then runs:
//!
//! * **the step run** of `gearbox simulate` (for the tiltrotor, the report's): the first input
//!   stepped to `--torque` (default 2, the report's Tm = 2 N·m) at t = 0 from rest, other
//!   inputs from `--input` (constants, default 0), `ode45` with MATLAB's defaults (rtol 1e-3,
//!   atol 1e-6, Refine 4) on `[0, --t-end]` (default 5 s); `--solver dopri5|stiff` and
//!   `--rtol`/`--atol` as for `simulate` (a stiff model, a compliant mesh or a long shaft,
//!   needs `--solver stiff`: ode45 stops on it with "looks stiff", which fails the sample); a
//!   model with switching elements goes through the event loop with the same solver;
//! * **its metrics**, of `--output` (default `twist` where declared, else the first output):
//!   `steady_state` (the output at the equilibrium of the step's inputs), `rise_time`,
//!   `settling_time`, `overshoot` (%), `peak`, `peak_time` (MATLAB's `stepinfo` against that
//!   steady state: 10–90 % rise, 2 % settling band) and `period` (the report's: the mean
//!   spacing of the `findpeaks` maxima of the output grid);
//! * **the operating point**: the equilibrium at `--at` (default 1, the report's Tm_eq =
//!   1 N·m; Newton from rest), `equilibrium.STATE` for each state, and the damped modes of the
//!   linearisation there, `mode1_wn`, `mode1_zeta`, `mode2_wn`, … (rad/s and −): one per real
//!   pole and per conjugate pair, by increasing ωn at each sample, as `gearbox sweep` lists
//!   them (a mode index that no sample has is left out; a model with switching elements has
//!   no modes here).
//!
//! **Parameters.** `--vary NAME=normal(MU,SIGMA)` or `NAME=uniform(A,B)` (repeatable, each
//! parameter once); every other parameter stays at its default or its `--set` value (a
//! varied parameter must not also be `--set`). Without `--vary`, every parameter that is not
//! zero is varied uniformly ±5 % about its value: `uniform(0.95·v, 1.05·v)`.
//! A uniform distribution must stay in the range the model accepts: an end the model rejects
//! (`k1=uniform(-1,5)` for a stiffness) is a usage error, exit 2. A normal distribution is
//! unbounded: a draw the model rejects (a negative inertia) makes that sample fail, and it is
//! counted.
//!
//! **Failures.** A sample whose drawn parameters are rejected or whose run, equilibria or
//! modes fail is counted in `failed` (its values are left out of the statistics; the first
//! failure's message is `first_failure`). Only when every sample fails does the command fail
//! (exit 1). A metric that does not exist for a sample (a single peak has no `period`) is
//! left out of that quantity's statistics only; `count` says over how many samples each
//! statistic is.
//!
//! **Statistics** of each quantity over its finite values: `mean`, `std` (the sample
//! standard deviation, divisor n − 1), `min`, `max`, and the percentiles `p5`, `p50`, `p95`
//! by linear interpolation between order statistics (R's type 7, NumPy's default: with the
//! values sorted x₀ ≤ … ≤ xₙ₋₁, the p-quantile is at position h = (n − 1)·p, interpolated
//! between x⌊h⌋ and x⌊h⌋₊₁).
//!
//! **Reproducibility.** Sample i draws from its own generator seeded from (`--seed`, i)
//! (xoshiro256++ keyed by SplitMix64, Box–Muller for normals), so the results are
//! bit-identical for every `--threads` (default: all cores); `--seed` defaults to 1.
//!
//! **Output.** Text: the varied parameters, the failures, one row of statistics per quantity.
//! `--json`: `model, variant, output, output_unit, samples, seed, threads, inputs, step
//! (the step's inputs), at (the operating point's inputs), t_end, solver, rtol, atol,
//! vary[]{param, dist, a, b}
//! (a, b the distribution's two numbers: mu and sigma for a normal), failed, first_failure
//! {sample, error} or null, stats{QUANTITY: {count, mean, std, min, max, p5, p50, p95}},
//! params{NAME: the same, of the draws}, csv, svg` (a statistic that does not exist is
//! null). `--csv FILE`: one row per sample, `sample, failed` (0 or 1), the drawn value of
//! each varied parameter and every quantity, with units in the header; an empty cell where a
//! value does not exist. `--svg FILE`: histograms of the step metrics, of the steady state
//! and of the first two modes' ωn and ζ. Files are written atomically after the study (their
//! folders checked first).

use std::path::PathBuf;

use serde_json::{Map, Value, json};

use super::common::{self, ModelArgs, bounded, check_writable, json_num as num, write_file};
use super::simulate::Solver;
use super::{CliError, print_json};
use gearbox::montecarlo::{MonteCarlo, Summary, vary_all};
use gearbox::plot::{HISTOGRAM_WIDTH, Histogram, histogram_chart};
use gearbox::{
    Catalog, Distribution, Method, Model, MonteCarloError, MonteCarloOptions, ParamSet, StepSpec,
    VariantVisitor, Vary, monte_carlo,
};

/// Largest study accepted.
const MAX_SAMPLES: usize = 10_000_000;
/// Most threads accepted.
const MAX_THREADS: usize = 1024;
/// The relative spread of the default distributions.
const DEFAULT_SPREAD: f64 = 0.05;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Each sample: the step from rest to --torque (ode45, MATLAB's defaults, [0, --t-end]) \
and its metrics (steady_state, rise_time, settling_time, overshoot %, peak, peak_time, period), the equilibrium \
at --at and the damped modes there (mode1_wn, mode1_zeta, … by increasing wn).\n\
Without --vary every non-zero parameter is uniform within ±5 % of its value. Statistics: mean, std (n − 1), \
min, max, p5, p50, p95 (linear interpolation between order statistics). Results are identical for every \
--threads (one generator per sample, seeded from --seed and the sample's index).\n\
Exit codes: 2 for a usage error (unknown parameter, bad distribution, sigma <= 0, A >= B, a uniform end the \
model rejects, --samples 0); 1 when every sample fails or a file cannot be written. A normal draw the model \
rejects fails only its sample (counted in `failed`)."
)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Number of samples.
    #[arg(long)]
    pub samples: usize,
    /// A varied parameter, `NAME=normal(MU,SIGMA)` or `NAME=uniform(A,B)` (repeatable;
    /// default: every non-zero parameter uniform within ±5 % of its value).
    #[arg(long, value_name = "NAME=DIST", allow_hyphen_values = true)]
    pub vary: Vec<String>,
    /// Seed of the random draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Threads (default: all cores); the results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Step of the first input from rest (N·m for a torque; the report's Tm = 2).
    #[arg(long, allow_hyphen_values = true, default_value_t = 2.0)]
    pub torque: f64,
    /// Operating value of the first input for the equilibrium and the modes (the report's
    /// Tm_eq = 1).
    #[arg(long, allow_hyphen_values = true, default_value_t = 1.0)]
    pub at: f64,
    /// Solver of the step run (a stiff model needs `stiff`).
    #[arg(long, value_enum, default_value = "ode45")]
    pub solver: Solver,
    /// Relative tolerance (default: the solver's).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Absolute tolerance (default: the solver's).
    #[arg(long)]
    pub atol: Option<f64>,
    /// End of the step run (s).
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub t_end: f64,
    /// A switching element's phase at the equilibria, `ELEMENT=PHASE` (repeatable; the
    /// others in the phase each equilibrium is in).
    #[arg(long = "mode", value_name = "ELEMENT=PHASE")]
    pub mode: Vec<String>,
    /// The output whose step metrics are computed (default `twist` where declared, else the
    /// first).
    #[arg(long)]
    pub output: Option<String>,
    /// Write one row per sample (drawn parameters and results) to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write histograms of the main quantities to this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// The `--vary` list of `M`, or the default ±5 % about `base`.
fn vary_list<M: Model<N>, const N: usize>(
    a: &Args,
    base: &M::Params,
) -> Result<Vec<Vary>, CliError> {
    if a.vary.is_empty() {
        return Ok(vary_all(base, DEFAULT_SPREAD));
    }
    let mut out: Vec<Vary> = Vec::with_capacity(a.vary.len());
    for s in &a.vary {
        let (name, dist) = s.split_once('=').ok_or_else(|| {
            CliError::Usage(format!(
                "--vary expects NAME=normal(MU,SIGMA) or NAME=uniform(A,B), got `{s}`"
            ))
        })?;
        let name = name.trim();
        let index =
            M::Params::index_of(name).map_err(|e| CliError::Usage(format!("--vary: {e}")))?;
        let dist: Distribution = dist
            .parse()
            .map_err(|e| CliError::Usage(format!("--vary {name}: {e}")))?;
        if out.iter().any(|v| v.index == index) {
            return Err(CliError::Usage(format!("--vary: `{name}` is given twice")));
        }
        if a.model
            .set
            .iter()
            .any(|s| s.split_once('=').is_some_and(|(n, _)| n.trim() == name))
        {
            return Err(CliError::Usage(format!(
                "`{name}` is varied by --vary: do not also --set it"
            )));
        }
        out.push(Vary { index, dist });
    }
    Ok(out)
}

/// `v` for CSV cells: the shortest representation that reads back exactly; empty for NaN.
fn cell(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn summary_json(s: &Summary) -> Value {
    json!({"count": s.count, "mean": num(s.mean), "std": num(s.std), "min": num(s.min),
           "max": num(s.max), "p5": num(s.p5), "p50": num(s.p50), "p95": num(s.p95)})
}

/// The unit of quantity `name` (the output's unit for the metrics in its unit).
fn unit<'a, M: Model<N>, const N: usize>(name: &str, output_unit: &'a str) -> &'a str {
    match name {
        "steady_state" | "peak" => output_unit,
        "rise_time" | "settling_time" | "peak_time" | "period" => "s",
        "overshoot" => "%",
        _ if name.ends_with("_wn") => "rad/s",
        _ if name.ends_with("_zeta") => "-",
        _ => name
            .strip_prefix("equilibrium.")
            .and_then(|s| M::STATES.iter().position(|x| *x == s))
            .map_or("", |i| M::STATE_UNITS[i]),
    }
}

fn with_unit(name: &str, unit: &str) -> String {
    if unit.is_empty() {
        name.to_string()
    } else {
        format!("{name} [{unit}]")
    }
}

struct Visit<'a>(&'a Args);

impl Visit<'_> {
    fn csv<M: Model<N>, const N: usize>(
        &self,
        mc: &MonteCarlo,
        output_unit: &str,
    ) -> Result<Vec<u8>, CliError> {
        let bad = |e: csv::Error| CliError::Failed(format!("cannot format the CSV table: {e}"));
        let mut w = csv::Writer::from_writer(Vec::new());
        let mut header = vec!["sample".to_string(), "failed".to_string()];
        for name in &mc.params {
            let u = M::Params::INFO
                .iter()
                .find(|i| i.name == *name)
                .map_or("", |i| i.unit);
            header.push(with_unit(name, u));
        }
        header.extend(
            mc.names
                .iter()
                .map(|n| with_unit(n, unit::<M, N>(n, output_unit))),
        );
        w.write_record(&header).map_err(bad)?;
        let (nv, nq) = (mc.params.len(), mc.names.len());
        for i in 0..mc.samples() {
            let mut row = vec![i.to_string(), u8::from(mc.failed[i]).to_string()];
            row.extend(mc.draws[i * nv..(i + 1) * nv].iter().map(|&v| cell(v)));
            row.extend(mc.values[i * nq..(i + 1) * nq].iter().map(|&v| cell(v)));
            w.write_record(&row).map_err(bad)?;
        }
        w.into_inner()
            .map_err(|e| CliError::Failed(format!("cannot format the CSV table: {e}")))
    }

    fn svg<M: Model<N>, const N: usize>(
        &self,
        mc: &MonteCarlo,
        output: &str,
        output_unit: &str,
    ) -> Result<String, CliError> {
        let main = [
            "steady_state",
            "overshoot",
            "rise_time",
            "settling_time",
            "peak",
            "period",
            "mode1_wn",
            "mode1_zeta",
            "mode2_wn",
            "mode2_zeta",
        ];
        let panels: Vec<Histogram> = main
            .iter()
            .filter_map(|name| {
                let values: Vec<f64> = mc
                    .column(name)?
                    .into_iter()
                    .filter(|v| v.is_finite())
                    .collect();
                if values.is_empty() {
                    return None;
                }
                let label = match *name {
                    "steady_state" | "overshoot" | "rise_time" | "settling_time" | "peak"
                    | "period" => format!("{output}: {name}"),
                    _ => name.to_string(),
                };
                let u = unit::<M, N>(name, output_unit);
                Some(Histogram {
                    label: if u.is_empty() || u == "-" {
                        label
                    } else {
                        format!("{label} ({u})")
                    },
                    values,
                })
            })
            .collect();
        let title = format!(
            "{} ({}): {} samples, {} failed",
            M::TRAIN,
            M::VARIANT,
            mc.samples(),
            mc.failures()
        );
        histogram_chart(&title, &panels, HISTOGRAM_WIDTH)
            .map_err(|e| CliError::Failed(format!("cannot draw the histograms: {e}")))
    }
}

impl VariantVisitor for Visit<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let a = self.0;
        let samples = bounded("--samples", a.samples, (1, MAX_SAMPLES), "samples")?;
        let threads = match a.threads {
            Some(t) => bounded("--threads", t, (1, MAX_THREADS), "threads")?,
            None => gearbox::parallel::available_threads(),
        };
        for (flag, v) in [("--torque", a.torque), ("--at", a.at)] {
            if !v.is_finite() {
                return Err(CliError::Usage(format!(
                    "{flag} {v} is not a finite number"
                )));
            }
        }
        if !(a.t_end.is_finite() && a.t_end > 0.0) {
            return Err(CliError::Usage(format!(
                "--t-end {} must be a positive finite time",
                a.t_end
            )));
        }
        let base = common::params::<M, N>(&a.model)?;
        let vary = vary_list::<M, N>(a, &base)?;
        let step = common::inputs::<M, N>(&a.model, a.torque, "--torque")?;
        let at = common::inputs::<M, N>(&a.model, a.at, "--at")?;
        let output = common::output(&m, a.output.as_deref())?;
        for (flag, p) in [("--csv", &a.csv), ("--svg", &a.svg)] {
            if let Some(p) = p {
                check_writable(flag, p)?;
            }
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
        // Only the output points are used: no dense output.
        let method = match (a.solver, Method::ode45(a.rtol, a.atol)) {
            (Solver::Ode45, m) => m,
            (Solver::Dopri5, _) => match Method::dopri5(a.rtol, a.atol) {
                Method::Dopri5(o) => Method::Dopri5(gearbox::Dopri5Options {
                    dense_output: false,
                    ..o
                }),
                m => m,
            },
            (Solver::Stiff, _) => match Method::rodas(a.rtol, a.atol) {
                Method::Rodas(o) => Method::Rodas(gearbox::RodasOptions {
                    dense_output: false,
                    ..o
                }),
                m => m,
            },
        };
        let solver = format!("{:?}", a.solver).to_lowercase();
        let (rtol, atol) = method.tolerances();
        let spec = StepSpec {
            step,
            at,
            t_end: a.t_end,
            output,
            method,
            mode: gearbox::ModeRequest::parse::<M, N>(&a.mode)
                .map_err(|e| CliError::Usage(e.to_string()))?,
        };
        let opts = MonteCarloOptions::new(samples, a.seed, threads);
        let mc = monte_carlo(&m, &base, &vary, &spec, &opts).map_err(|e| match e {
            MonteCarloError::AllFailed { .. } => {
                CliError::Failed(format!("{} / {}: {e}", M::TRAIN, M::VARIANT))
            }
            e => CliError::Usage(e.to_string()),
        })?;
        let out_name = M::OUTPUTS[output];
        let out_unit = M::OUTPUT_UNITS.get(output).copied().unwrap_or("");
        if let Some(path) = &a.csv {
            let bytes = self.csv::<M, N>(&mc, out_unit)?;
            write_file(path, &bytes)?;
        }
        if let Some(path) = &a.svg {
            let svg = self.svg::<M, N>(&mc, out_name, out_unit)?;
            write_file(path, svg.as_bytes())?;
        }
        let info = M::Params::INFO;
        if a.json {
            let stats: Map<String, Value> = mc
                .names
                .iter()
                .zip(&mc.stats)
                .map(|(n, s)| (n.clone(), summary_json(s)))
                .collect();
            let params: Map<String, Value> = mc
                .params
                .iter()
                .zip(&mc.param_stats)
                .map(|(n, s)| (n.to_string(), summary_json(s)))
                .collect();
            let vary_json: Vec<Value> = vary
                .iter()
                .map(|v| {
                    let (x, y) = v.dist.args();
                    json!({"param": info[v.index].name, "dist": v.dist.name(), "a": x, "b": y})
                })
                .collect();
            return print_json(&json!({
                "model": M::TRAIN, "variant": M::VARIANT,
                "output": out_name, "output_unit": out_unit,
                "samples": samples, "seed": a.seed, "threads": threads,
                "inputs": M::INPUTS, "step": spec.step, "at": spec.at, "t_end": a.t_end,
                "solver": solver, "rtol": rtol, "atol": atol,
                "vary": vary_json,
                "failed": mc.failures(),
                "first_failure": mc.first_failure.as_ref().map(|(i, e)| json!({"sample": i, "error": e.to_string()})),
                "stats": stats,
                "params": params,
                "csv": a.csv.as_ref().map(|p| p.display().to_string()),
                "svg": a.svg.as_ref().map(|p| p.display().to_string()),
            }));
        }
        let inputs = |u: &[f64]| {
            M::INPUTS
                .iter()
                .zip(u)
                .map(|(n, v)| format!("{n} = {v}"))
                .collect::<Vec<_>>()
                .join(", ")
        };
        outln!(
            "{} / {}: {samples} samples (seed {}, {threads} threads); step {} from rest, {solver} (rtol {rtol:e}, atol {atol:e}) on [0, {}] s; operating point {}",
            M::TRAIN,
            M::VARIANT,
            a.seed,
            inputs(&spec.step),
            a.t_end,
            inputs(&spec.at)
        );
        outln!(
            "  varied: {}",
            vary.iter()
                .map(|v| format!("{} {}", info[v.index].name, v.dist))
                .collect::<Vec<_>>()
                .join(", ")
        );
        match &mc.first_failure {
            Some((i, e)) => outln!(
                "  failed: {} of {samples} (first: sample {i}: {e})",
                mc.failures()
            ),
            None => outln!("  failed: 0"),
        }
        outln!(
            "  {:<28} {:>13} {:>12} {:>13} {:>13} {:>13} {:>13} {:>13} {:>8}",
            format!("quantity ({out_name})"),
            "mean",
            "std",
            "min",
            "p5",
            "p50",
            "p95",
            "max",
            "count"
        );
        let rows = mc
            .params
            .iter()
            .map(|n| format!("param {n}"))
            .zip(&mc.param_stats)
            .chain(mc.names.iter().cloned().zip(&mc.stats));
        for (name, s) in rows {
            outln!(
                "  {name:<28} {:>13.6e} {:>12.4e} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e} {:>13.6e} {:>8}",
                s.mean,
                s.std,
                s.min,
                s.p5,
                s.p50,
                s.p95,
                s.max,
                s.count
            );
        }
        common::print_written(&[("table", &a.csv), ("histograms", &a.svg)]);
        Ok(())
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model.model, a.model.variant.as_deref(), Visit(&a))?
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_cells_read_back_exactly() {
        assert_eq!(cell(f64::NAN), "");
        for v in [0.1 + 0.2, -3.3877610578515367e-7, 1e-300, 6.02e23, 0.0] {
            assert_eq!(cell(v).parse::<f64>().unwrap(), v);
        }
    }
}
