//! `gearbox fit MODEL --data FILE.csv --output NAME --params a,b,…`: calibrate parameters to
//! a measured output (Levenberg–Marquardt, the residual Jacobian from the exact trajectory
//! sensitivities): estimates, standard errors, 95 % intervals, the correlation matrix and
//! the parameters the data cannot determine; `--json`, `--svg` (data, fit, residuals),
//! `--csv`.

use std::path::PathBuf;

use serde_json::json;

use super::common::{self, ModelArgs, check_writable, json_num as num, write_file};
use super::{CliError, print_json};
use gearbox::plot::{LINE_CHART_SIZE, LineChart, Series, line_chart};
use gearbox::signal::Table;
use gearbox::{
    Calibration, CalibrationOptions, Catalog, Gradient, Measurement, Model, ParamKind, ParamSet,
    Transform, VariantVisitor, calibrate,
};

/// How the residual Jacobian is computed.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GradientArg {
    /// Exact, from the trajectory sensitivities: one simulation per evaluation.
    Exact,
    /// Central differences (relative step 1e-6): 1 + 2·(parameters) simulations per evaluation.
    Central,
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "The data file has two columns, time [s] and the measured output (the format \
of a `table:` signal: a header row is skipped, `#` starts a comment). The excitation is given as \
signals (`--torque T` for a step on the first input, or `--input NAME=SIGNAL`); the start values are \
the parameters' values (`--set NAME=VALUE`). Positive parameters are searched by their logarithm, \
`--bound NAME=LO..HI` keeps one inside an interval. A parameter the data cannot determine is flagged \
(infinite standard error) and the fit is then not reported as a success: exit status 1. Exit status \
2 for bad arguments or data."
)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Step torque applied at t = 0 to the first input (N·m); the same as `--input FIRST=T`.
    #[arg(long, allow_hyphen_values = true)]
    pub torque: Option<f64>,
    /// The measured output: a CSV file of time [s] and value.
    #[arg(long, value_name = "FILE.csv")]
    pub data: PathBuf,
    /// The output the data measure (see `gearbox models`).
    #[arg(long)]
    pub output: String,
    /// The parameters to fit, `a,b,…`.
    #[arg(long, value_delimiter = ',', required = true)]
    pub params: Vec<String>,
    /// Keep a parameter in `LO..HI` (repeatable).
    #[arg(long = "bound", value_name = "NAME=LO..HI")]
    pub bound: Vec<String>,
    /// The residual Jacobian.
    #[arg(long, value_enum, default_value = "exact")]
    pub gradient: GradientArg,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
    /// Write the data, the fitted output and the residuals (SVG).
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Write `t`, the data, the fitted output and the residual (CSV).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
}

/// The transform of each fitted parameter: `--bound` if given, else the logarithm of a
/// positive (or non-negative, started above zero) parameter, else none.
fn transforms<M: Model<N>, const N: usize>(
    a: &Args,
    params: &[usize],
    p0: &[f64],
) -> Result<Vec<Transform>, CliError> {
    let info = <M::Params as ParamSet>::INFO;
    let mut t: Vec<Transform> = params
        .iter()
        .map(|&j| match info[j].kind {
            ParamKind::Positive => Transform::Log,
            ParamKind::NonNegative if p0[j] > 0.0 => Transform::Log,
            _ => Transform::None,
        })
        .collect();
    for b in &a.bound {
        let (name, range) = b
            .split_once('=')
            .ok_or_else(|| CliError::Usage(format!("--bound expects NAME=LO..HI, got `{b}`")))?;
        let (lo, hi) = common::range("--bound", range.trim())?;
        let k = params
            .iter()
            .position(|&j| info[j].name == name.trim())
            .ok_or_else(|| {
                CliError::Usage(format!(
                    "--bound {}: not one of the fitted --params",
                    name.trim()
                ))
            })?;
        t[k] = Transform::Bounded { lo, hi };
    }
    Ok(t)
}

fn svg<M: Model<N>, const N: usize>(
    c: &Calibration,
    data: &Measurement,
    output: usize,
) -> Result<String, CliError> {
    let name = M::OUTPUTS[output];
    let unit = M::OUTPUT_UNITS.get(output).copied().unwrap_or("");
    let residual: Vec<f64> = c.fit.residuals.iter().copied().collect();
    let chart = LineChart {
        title: format!(
            "{} / {}: {name} fitted, rms residual {:.3e}",
            M::TRAIN,
            M::VARIANT,
            c.fit.rms
        ),
        x_label: "Time (s)".into(),
        y_label: if unit.is_empty() {
            name.to_string()
        } else {
            format!("{name} ({unit})")
        },
        series: vec![
            Series::new("measured", data.t.clone(), data.y.clone()).colour(7),
            Series::new("fitted", data.t.clone(), c.fitted.clone()).colour(0),
            Series::new("residual (fitted − measured)", data.t.clone(), residual).colour(1),
        ],
        log_x: false,
        log_y: false,
        markers: Vec::new(),
    };
    line_chart(&chart, LINE_CHART_SIZE.0, LINE_CHART_SIZE.1)
        .map_err(|e| CliError::Failed(format!("plot: {e}")))
}

struct Visit<'a>(&'a Args);

impl VariantVisitor for Visit<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let a = self.0;
        let p0 = common::params::<M, N>(&a.model)?.values();
        let signals = common::signals::<M, N>(&a.model, a.torque, "--torque")?;
        let output = common::output(&m, Some(&a.output))?;
        let info = <M::Params as ParamSet>::INFO;
        let params = common::param_indices::<M, N>("--params", &a.params)?;
        let transforms = transforms::<M, N>(a, &params, &p0)?;
        for p in [&a.svg, &a.csv].into_iter().flatten() {
            check_writable("--svg/--csv", p)?;
        }
        let table =
            Table::from_csv(&a.data).map_err(|e| CliError::Usage(format!("--data: {e}")))?;
        let data = Measurement {
            t: table.times().to_vec(),
            y: table.values().to_vec(),
        };
        let opts = CalibrationOptions {
            gradient: match a.gradient {
                GradientArg::Exact => Gradient::Exact,
                GradientArg::Central => Gradient::CentralDifference(1e-6),
            },
            ..CalibrationOptions::default()
        };
        let t0 = data.t.first().copied().unwrap_or(0.0).min(0.0);
        let c = calibrate(
            &m,
            &p0,
            &signals,
            t0,
            &data,
            output,
            &params,
            &transforms,
            &opts,
        )
        .map_err(|e| {
            use gearbox::{CalibrationError, FitError};
            let text = format!("{} / {}: {e}", M::TRAIN, M::VARIANT);
            match e {
                // What the search could not do from a usable start: a computation failed.
                CalibrationError::Fit(
                    FitError::StartEvaluation { .. }
                    | FitError::NonFiniteStartResiduals { .. }
                    | FitError::Shape { .. }
                    | FitError::SvdFailed { .. },
                ) => CliError::Failed(text),
                // Everything else is the arguments or the data.
                _ => CliError::Usage(text),
            }
        })?;
        if let Some(path) = &a.svg {
            write_file(path, svg::<M, N>(&c, &data, output)?.as_bytes())?;
        }
        if let Some(path) = &a.csv {
            let mut text = "t [s],measured,fitted,residual\n".to_string();
            for i in 0..data.t.len() {
                text.push_str(&format!(
                    "{},{},{},{}\n",
                    data.t[i], data.y[i], c.fitted[i], c.fit.residuals[i]
                ));
            }
            write_file(path, text.as_bytes())?;
        }
        let names: Vec<&str> = params.iter().map(|&j| info[j].name).collect();
        let f = &c.fit;
        let warnings: Vec<String> = f.warnings.iter().map(|w| w.describe(&names)).collect();
        if a.json {
            print_json(&json!({
                "model": M::TRAIN, "variant": M::VARIANT, "output": M::OUTPUTS[output],
                "data": a.data.display().to_string(), "samples": data.t.len(),
                "gradient": format!("{:?}", a.gradient).to_lowercase(),
                "params": params.iter().enumerate().map(|(k, &j)| json!({
                    "name": info[j].name, "start": p0[j], "estimate": f.p[k],
                    "std_error": num(f.std_errors[k]),
                    "ci95": [num(f.ci95[k].0), num(f.ci95[k].1)],
                })).collect::<Vec<_>>(),
                "correlation": (0..params.len()).map(|r| (0..params.len())
                    .map(|s| num(f.correlation[(r, s)])).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "converged": f.converged.is_converged(),
                "convergence": f.converged.to_string(),
                "identifiable": f.identifiable(),
                "success": f.success(),
                "warnings": warnings,
                "cost": f.cost, "rms": f.rms, "sigma": num(f.sigma2.sqrt()),
                "iterations": f.iterations, "evaluations": f.evaluations,
                "simulations": c.simulations,
                "svg": a.svg.as_ref().map(|p| p.display().to_string()),
                "csv": a.csv.as_ref().map(|p| p.display().to_string()),
            }))?;
        } else {
            outln!(
                "{} / {}: {} fitted to {} samples of {} ({} iterations, {} simulations; {})",
                M::TRAIN,
                M::VARIANT,
                names.join(", "),
                data.t.len(),
                a.data.display(),
                f.iterations,
                c.simulations,
                f.converged
            );
            outln!(
                "  {:<10} {:>13} {:>13} {:>12} {:>27}",
                "param",
                "start",
                "estimate",
                "std error",
                "95 % interval"
            );
            for (k, &j) in params.iter().enumerate() {
                outln!(
                    "  {:<10} {:>13.6e} {:>13.6e} {:>12.3e}   [{:.6e}, {:.6e}]",
                    info[j].name,
                    p0[j],
                    f.p[k],
                    f.std_errors[k],
                    f.ci95[k].0,
                    f.ci95[k].1
                );
            }
            outln!("  rms residual {:.4e}, σ̂ {:.4e}", f.rms, f.sigma2.sqrt());
            if params.len() > 1 {
                outln!("  correlation:");
                for (r, name) in names.iter().enumerate() {
                    let row: Vec<String> = (0..params.len())
                        .map(|s| format!("{:>8.4}", f.correlation[(r, s)]))
                        .collect();
                    outln!("    {name:<10} {}", row.join(" "));
                }
            }
            for w in &warnings {
                outln!("  warning: {w}");
            }
            for p in [&a.svg, &a.csv].into_iter().flatten() {
                outln!("  wrote {}", p.display());
            }
        }
        if !f.success() {
            return Err(CliError::Failed(format!(
                "{} / {}: the fit {}: {}",
                M::TRAIN,
                M::VARIANT,
                if f.converged.is_converged() {
                    "converged but the data do not determine every parameter"
                } else {
                    "did not converge"
                },
                if warnings.is_empty() {
                    f.converged.to_string()
                } else {
                    warnings.join("; ")
                }
            )));
        }
        Ok(())
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model.model, a.model.variant.as_deref(), Visit(&a))?
}
