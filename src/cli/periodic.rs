//! `gearbox periodic MODEL`: the periodic steady state of a model driven by periodic inputs
//! or excited by a mesh phase, by shooting, with its Floquet multipliers and verdict.
//!
//! **The period.** A model with a mesh-phase state (`phase(MESH)`, an excited mesh) is
//! autonomous: the orbit closes when the phase has advanced by 2π (one mesh period), and the
//! period is solved for (`--period` is then only the guess; default 2π/φ̇ at the first
//! guess). Otherwise the inputs must be periodic (`--input NAME=SIGNAL`, e.g. `sine(…)`) and
//! `--period T` is their common period.
//!
//! **The orbit.** Newton on `x(T) − x(0) = 0` (`gearbox_core::periodic::shoot`), from the
//! steady state with the phase frozen (or the equilibrium at the inputs' values at t = 0),
//! with the monodromy matrix from the variational equations and the exact Jacobian. The
//! multipliers are those of the monodromy (of the Poincaré map for a phase, the trivial 1
//! along the flow removed). Newton has converged when every state closes to its own
//! integration tolerance: the RMS of `rᵢ/(atol + rtol·|xᵢ|)` (`scaled_residual`) is at
//! most 1, so a mesh vibration of picometres is not lost in mean speeds of hundreds of
//! rad/s. `stability` is `stable` when every multiplier lies inside the unit circle by more
//! than the verdict's tolerance (1e-6), `unstable` when one lies outside by more, else
//! `marginal`; `stable` is `true` exactly when `stability` is `stable` (as in `gearbox dte`).
//!
//! **Output.** The orbit's start, the multipliers and verdict, and one `--output` over the
//! period: mean, harmonics 1 ..= `--harmonics` (amplitude, phase) and peak-to-peak; `--json`
//! with `model, variant, condition ("phase" | "inputs"), period, frequency_hz, x0{STATE: v},
//! multipliers[]{re, im, abs}, spectral_radius, stability, stable, iterations, residual
//! (‖r‖₂), scaled_residual, output{name, mean, harmonics[]{k, amplitude, phase}, peak_to_peak, min, max}`; `--csv
//! FILE` the sampled period; `--svg FILE` the output over it.

use std::path::PathBuf;

use serde_json::json;

use super::common::{self, ModelArgs, check_writable, write_file};
use super::{CliError, print_json};
use gearbox::periodic::harmonics::{extrema, fourier};
use gearbox::plot::{LINE_CHART_SIZE, LineChart, Series, line_chart};
use gearbox::{
    Catalog, DteOptions, Model, ParamSet as _, Period, SignalPlant, Stability, SwitchMode,
    VariantVisitor,
};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Exit codes: 2 for a usage error (no --period for a model without a mesh phase, a switching model, \
a bad output); 1 when the shooting does not converge (the residual and iterations are named)."
)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The period of the inputs (s); for a model with a mesh phase, the guess.
    #[arg(long)]
    pub period: Option<f64>,
    /// The output analysed over the period (default: the model's default output).
    #[arg(long)]
    pub output: Option<String>,
    /// Samples over the period.
    #[arg(long, default_value_t = 256)]
    pub samples: usize,
    /// Harmonics reported (1 ..= K).
    #[arg(long, default_value_t = 3)]
    pub harmonics: usize,
    /// Write the sampled period (t, states, output) to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the output over one period to this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

struct Visit<'a>(&'a Args);

impl VariantVisitor for Visit<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let a = self.0;
        if !M::SWITCHES.is_empty() {
            return Err(CliError::Usage(format!(
                "{} / {}: periodic orbits of a model with switching elements are not supported (simulate it)",
                M::TRAIN,
                M::VARIANT
            )));
        }
        common::bounded("--samples", a.samples, (16, 65_536), "samples per period")?;
        if !(1..=64).contains(&a.harmonics) || 2 * a.harmonics >= a.samples {
            return Err(CliError::Usage(format!(
                "--harmonics {}: give 1 to 64, below half the samples",
                a.harmonics
            )));
        }
        if let Some(t) = a.period
            && !(t.is_finite() && t > 0.0)
        {
            return Err(CliError::Usage(format!(
                "--period {t}: a period is a finite time > 0"
            )));
        }
        let p = common::params::<M, N>(&a.model)?;
        let pv = p.values();
        let out = common::output::<M, N>(&m, a.output.as_deref())?;
        let signals = common::signals::<M, N>(&a.model, None, "--input")?;
        let plant = SignalPlant {
            model: &m,
            p: &pv,
            inputs: &signals,
            mode: SwitchMode::default(),
        };
        let (u0, nu) = plant.u(0.0);
        let u0 = &u0[..nu];
        let phase = M::STATES.iter().position(|s| s.starts_with("phase("));
        let frozen: Vec<usize> = phase.into_iter().collect();
        let guess = gearbox::frozen_state(&m, &pv, u0, &frozen);
        let condition = match phase {
            Some(s) => {
                let rate = m.rhs(&pv, &guess.data.0[0], u0)[s];
                let t = match a.period {
                    Some(t) => t,
                    None if rate.abs() > 0.0 && rate.is_finite() => {
                        std::f64::consts::TAU / rate.abs()
                    }
                    None => {
                        return Err(CliError::Usage(format!(
                            "{}: the mesh phase does not turn at the first guess; give --period T (a guess)",
                            M::STATES[s]
                        )));
                    }
                };
                Period::Cyclic {
                    state: s,
                    advance: if rate < 0.0 {
                        -std::f64::consts::TAU
                    } else {
                        std::f64::consts::TAU
                    },
                    guess: t,
                }
            }
            None => match a.period {
                Some(t) => Period::Fixed(t),
                None => {
                    return Err(CliError::Usage(format!(
                        "{} / {} has no mesh phase: give --period T, the period of the inputs",
                        M::TRAIN,
                        M::VARIANT
                    )));
                }
            },
        };
        let opts = DteOptions::default().shooting;
        let orbit = gearbox::shoot(&plant, condition, 0.0, guess, &opts)
            .map_err(|e| CliError::Failed(format!("{} / {}: {e}", M::TRAIN, M::VARIANT)))?;
        let s = gearbox::sample_orbit(&plant, &orbit, a.samples, &opts)
            .map_err(|e| CliError::Failed(format!("{} / {}: {e}", M::TRAIN, M::VARIANT)))?;
        let y: Vec<f64> =
            s.t.iter()
                .zip(&s.x)
                .map(|(t, x)| {
                    let (u, n) = plant.u(*t);
                    m.output_in(out, &pv, &x.data.0[0], &u[..n], &plant.mode)
                })
                .collect();
        let f =
            fourier(&y, a.harmonics).map_err(|e| CliError::Failed(format!("harmonics: {e}")))?;
        let (lo, hi) = extrema(&y).map_err(|e| CliError::Failed(format!("extrema: {e}")))?;
        for file in [&a.csv, &a.svg].into_iter().flatten() {
            check_writable("--csv/--svg", file)?;
        }
        let name = M::OUTPUTS[out];
        if let Some(path) = &a.svg {
            let chart = LineChart {
                title: format!(
                    "{} ({}): {name} over one period, T = {:.6e} s ({})",
                    M::TRAIN,
                    M::VARIANT,
                    orbit.period,
                    orbit.stability.as_str()
                ),
                x_label: "Time in the period (s)".into(),
                y_label: format!("{name} ({})", M::OUTPUT_UNITS[out]),
                series: vec![Series::new(name, s.t.clone(), y.clone())],
                log_x: false,
                log_y: false,
                markers: vec![],
            };
            let (w, h) = LINE_CHART_SIZE;
            let svg = line_chart(&chart, w, h)
                .map_err(|e| CliError::Failed(format!("cannot draw the orbit: {e}")))?;
            write_file(path, svg.as_bytes())?;
        }
        if let Some(path) = &a.csv {
            let mut w = csv::Writer::from_writer(Vec::new());
            let err = |e: csv::Error| CliError::Failed(format!("cannot write CSV: {e}"));
            let mut head = vec!["t [s]".to_string()];
            head.extend(
                M::STATES
                    .iter()
                    .zip(M::STATE_UNITS)
                    .map(|(s, u)| format!("{s} [{u}]")),
            );
            head.push(format!("{name} [{}]", M::OUTPUT_UNITS[out]));
            w.write_record(&head).map_err(err)?;
            for ((t, x), v) in s.t.iter().zip(&s.x).zip(&y) {
                let mut row = vec![t.to_string()];
                row.extend(x.iter().map(|v| v.to_string()));
                row.push(v.to_string());
                w.write_record(&row).map_err(err)?;
            }
            let bytes = w
                .into_inner()
                .map_err(|e| CliError::Failed(format!("cannot write CSV: {e}")))?;
            write_file(path, &bytes)?;
        }
        let cond = if phase.is_some() { "phase" } else { "inputs" };
        if a.json {
            let x0: serde_json::Map<String, serde_json::Value> = M::STATES
                .iter()
                .zip(orbit.x0.iter())
                .map(|(s, v)| (s.to_string(), json!(v)))
                .collect();
            return print_json(&json!({
                "model": M::TRAIN,
                "variant": M::VARIANT,
                "condition": cond,
                "period": orbit.period,
                "frequency_hz": 1.0 / orbit.period,
                "x0": x0,
                "multipliers": orbit.multipliers.iter().map(|z| json!({
                    "re": z.re, "im": z.im, "abs": z.norm(),
                })).collect::<Vec<_>>(),
                "spectral_radius": orbit.spectral_radius(),
                "stability": orbit.stability.as_str(),
                "stable": orbit.stability == Stability::Stable,
                "iterations": orbit.iterations,
                "residual": orbit.residual,
                "scaled_residual": orbit.scaled_residual,
                "output": {
                    "name": name,
                    "mean": f.mean,
                    "harmonics": f.harmonics.iter().map(|h| json!({
                        "k": h.k, "amplitude": h.amplitude, "phase": h.phase,
                    })).collect::<Vec<_>>(),
                    "peak_to_peak": hi - lo,
                    "min": lo,
                    "max": hi,
                },
            }));
        }
        outln!(
            "{} / {}: periodic orbit ({}), period {:.9e} s ({:.6} Hz), {} Newton iterations, residual {:.2e} (scaled {:.2e})",
            M::TRAIN,
            M::VARIANT,
            if phase.is_some() {
                "one mesh period"
            } else {
                "the inputs' period"
            },
            orbit.period,
            1.0 / orbit.period,
            orbit.iterations,
            orbit.residual,
            orbit.scaled_residual
        );
        outln!(
            "  Floquet multipliers (largest |μ| = {:.9}): {}",
            orbit.spectral_radius(),
            orbit.stability.as_str()
        );
        for z in &orbit.multipliers {
            outln!("    {:>+.6e} {:>+.6e}i   |μ| = {:.9}", z.re, z.im, z.norm());
        }
        outln!("  start of the orbit:");
        for (st, v) in M::STATES.iter().zip(orbit.x0.iter()) {
            outln!("    {st:<28} {v:.9e}");
        }
        outln!(
            "  {name}: mean {:.6e}, peak-to-peak {:.6e}",
            f.mean,
            hi - lo
        );
        for h in &f.harmonics {
            outln!(
                "    harmonic {}: amplitude {:.6e}, phase {:+.4} rad",
                h.k,
                h.amplitude,
                h.phase
            );
        }
        common::print_written(&[("samples", &a.csv), ("chart", &a.svg)]);
        Ok(())
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model.model, a.model.variant.as_deref(), Visit(&a))?
}
