//! `gearbox spectrum MODEL`: the amplitude spectrum of an output of a simulated run.
//!
//! The run is `simulate`'s (the same model, input, initial-state and solver options, by
//! [`simulate::simulate`]); the output is sampled from the solver's dense output at `--points`
//! uniform times over `[--from, --t-end]` (default from half the run, to leave the start-up
//! transient out), windowed, transformed and scaled so that a sine of amplitude `A` reads `A`
//! (see `gearbox_core::spectrum`). The largest peaks are interpolated between bins; with
//! `--orders-of BODY` each is also an order of that body's mean speed over the record, from
//! the exact integral of its `speed(BODY)` over the dense output. `--waterfall FILE.svg`
//! draws the short-time spectra of the whole run, with that body's order lines over them.

use std::f64::consts::TAU;
use std::path::PathBuf;

use serde_json::json;

mod render;
mod waterfall;

use render::{auto_x_max, csv_text, svg_text, title, waterfall_svg};
use waterfall::waterfall_run;

use crate::cli::common::{self, ModelArgs};
use crate::cli::simulate::{self, Solver};
use crate::cli::{CliError, print_json};
use gearbox::spectrum as sp;
use gearbox::{Catalog, Model, ParamSet, Signal, SpectrumError, Trajectory, VariantVisitor};

/// The windows `--window` takes.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum WindowArg {
    /// Hann: low leakage; the peaks' frequencies and amplitudes interpolated exactly.
    Hann,
    /// MATLAB's flattopwin: amplitudes to 0.01 dB at any frequency, five bins wide.
    Flattop,
    /// Rectangular (no window): for a record of whole periods.
    #[value(alias = "rectangular", alias = "none")]
    Rect,
}

impl WindowArg {
    fn window(self) -> sp::Window {
        match self {
            WindowArg::Hann => sp::Window::Hann,
            WindowArg::Flattop => sp::Window::FlatTop,
            WindowArg::Rect => sp::Window::Rectangular,
        }
    }
}

/// The most points `--points` takes (a record of 2^22 samples).
const MAX_POINTS: usize = 1 << 22;
/// The most samples a waterfall resamples the run to.
const MAX_WATERFALL_SAMPLES: usize = 1 << 22;
/// A body whose mean speed is below this fraction of its RMS speed does not turn: its
/// orders would be meaningless.
const MIN_MEAN_TO_RMS: f64 = 0.01;

#[derive(clap::Args, Debug)]
#[command(after_long_help = gearbox::Signal::grammar())]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Step torque applied at t = 0 to the first input (N·m); the same as `--input FIRST=T`.
    #[arg(long, allow_hyphen_values = true)]
    pub torque: Option<f64>,
    /// An initial value `NAME=VALUE` (repeatable), as for `simulate`.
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
    /// End time of the run (s).
    #[arg(long, default_value_t = 5.0, allow_hyphen_values = true)]
    pub t_end: f64,
    /// The output analysed (default `twist` where declared, else the model's first).
    #[arg(long)]
    pub output: Option<String>,
    /// Start of the record (s); the record is [FROM, t-end]. Default: half the run, so that
    /// the start-up transient is left out.
    #[arg(long, allow_hyphen_values = true)]
    pub from: Option<f64>,
    /// Window.
    #[arg(long, value_enum, default_value = "hann")]
    pub window: WindowArg,
    /// Uniform samples of the record: a power of two, 16 to 4194304. The resolution is
    /// 1/(t-end − from) Hz whatever the number; more points raise Nyquist's frequency.
    #[arg(long, default_value_t = 4096)]
    pub points: usize,
    /// Also give every peak as an order of this body's mean speed over the record
    /// (order = f / (Ω/2π)).
    #[arg(long, value_name = "BODY")]
    pub orders_of: Option<String>,
    /// How many of the largest peaks to report.
    #[arg(long, default_value_t = 5)]
    pub peaks: usize,
    /// Peaks below this fraction of the largest are not reported.
    #[arg(long, default_value_t = 1e-3)]
    pub threshold: f64,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
    /// Write the spectrum to this CSV file (frequency, amplitude, and order with --orders-of).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write a plot of the amplitude spectrum to this SVG file (in orders with --orders-of).
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Logarithmic amplitude axis in the --svg plot.
    #[arg(long)]
    pub log_y: bool,
    /// Right end of the plots' x axis, in Hz (in orders of the --orders-of body where given,
    /// for both plots). Default: a quarter beyond the highest bin above --threshold of the
    /// largest.
    #[arg(long)]
    pub x_max: Option<f64>,
    /// Write a waterfall of the whole run to this SVG file: short-time spectra stacked over
    /// time, with the --orders-of body's order lines over them.
    #[arg(long, value_name = "FILE.svg")]
    pub waterfall: Option<PathBuf>,
    /// The waterfall's segment length (s). Default: a sixteenth of the run.
    #[arg(long, requires = "waterfall")]
    pub segment: Option<f64>,
    /// The fraction by which the waterfall's segments overlap, in [0, 1).
    #[arg(long, default_value_t = 0.5, requires = "waterfall")]
    pub overlap: f64,
    /// The order lines drawn on the waterfall with --orders-of, `n1,n2,…`.
    #[arg(long, default_value = "1,2,3", value_name = "N1,N2,…")]
    pub order_lines: String,
}

impl Args {
    /// `simulate`'s arguments for the run: the same model, inputs, initial state, solver
    /// and end time, no files.
    fn simulation(&self) -> simulate::Args {
        simulate::Args {
            model: self.model.clone(),
            torque: self.torque,
            initial: self.initial.clone(),
            from_equilibrium: self.from_equilibrium,
            solver: self.solver,
            rtol: self.rtol,
            atol: self.atol,
            t_end: self.t_end,
            output: self.output.iter().cloned().collect(),
            times: None,
            csv: None,
            svg: None,
            metrics: Default::default(),
            sensitivity: Vec::new(),
            json: false,
        }
    }
}

/// The options checked before the run: the record, the waterfall's segment and the order
/// lines.
struct Checked {
    from: f64,
    segment: f64,
    order_lines: Vec<f64>,
}

fn check(a: &Args) -> Result<Checked, CliError> {
    let usage = |m: String| Err(CliError::Usage(m));
    if !(a.t_end.is_finite() && a.t_end > 0.0) {
        return usage(format!(
            "--t-end {} must be a positive finite time",
            a.t_end
        ));
    }
    if !a.points.is_power_of_two() || !(sp::MIN_POINTS..=MAX_POINTS).contains(&a.points) {
        return usage(format!(
            "--points {} must be a power of two from {} to {MAX_POINTS}",
            a.points,
            sp::MIN_POINTS
        ));
    }
    let from = a.from.unwrap_or(0.5 * a.t_end);
    if !(from.is_finite() && from >= 0.0 && from < a.t_end) {
        return usage(format!(
            "--from {from} must be in [0, {}) (the run ends at --t-end)",
            a.t_end
        ));
    }
    if !(a.threshold.is_finite() && (0.0..=1.0).contains(&a.threshold)) {
        return usage(format!("--threshold {} must be in [0, 1]", a.threshold));
    }
    if let Some(x) = a.x_max
        && !(x.is_finite() && x > 0.0)
    {
        return usage(format!("--x-max {x} must be a positive finite number"));
    }
    let segment = a.segment.unwrap_or(a.t_end / 16.0);
    if !(segment.is_finite() && segment > 0.0 && segment <= a.t_end) {
        return usage(format!(
            "--segment {segment} must be a time in (0, {}] (the run's length)",
            a.t_end
        ));
    }
    if !(a.overlap.is_finite() && (0.0..1.0).contains(&a.overlap)) {
        return usage(format!("--overlap {} must be in [0, 1)", a.overlap));
    }
    let order_lines = a
        .order_lines
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| match s.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
            _ => Err(CliError::Usage(format!(
                "--order-lines: `{s}` is not a positive number"
            ))),
        })
        .collect::<Result<Vec<_>, _>>()?;
    for (flag, path) in [
        ("--csv", &a.csv),
        ("--svg", &a.svg),
        ("--waterfall", &a.waterfall),
    ] {
        if let Some(p) = path {
            common::check_writable(flag, p)?;
        }
    }
    Ok(Checked {
        from,
        segment,
        order_lines,
    })
}

/// The row of `speed(BODY)` over the states.
fn speed_row<M: Model<N>, const N: usize>(
    m: &M,
    p: &[f64],
    body: &str,
) -> Result<Vec<(usize, f64)>, CliError> {
    let quantities = m.quantities(p);
    let name = format!("speed({body})");
    if let Some((_, row)) = quantities.iter().find(|(q, _)| *q == name) {
        return Ok(row.clone());
    }
    let bodies: Vec<&str> = quantities
        .iter()
        .filter_map(|(q, _)| q.strip_prefix("speed(").and_then(|b| b.strip_suffix(')')))
        .collect();
    Err(CliError::Usage(format!(
        "--orders-of: model `{}` has no body `{body}`{} (bodies: {})",
        M::TRAIN,
        gearbox::catalog::hint(body, &bodies),
        bodies.join(", ")
    )))
}

/// A spectrum failure after the checks (a solver that left a gap, a value that blew up).
fn failed(what: &str, e: SpectrumError) -> CliError {
    CliError::Failed(format!("{what}: {e}"))
}

/// The run, sampled: output `k` and, given a speed row, that body's speed, as functions of
/// time over the dense output.
struct Sampler<'a, M: Model<N>, const N: usize> {
    m: &'a M,
    p: &'a [f64],
    signals: &'a [Signal],
    traj: &'a Trajectory<N>,
    output: usize,
}

impl<M: Model<N>, const N: usize> Sampler<'_, M, N> {
    fn output(&self, t: f64) -> Option<f64> {
        let (x, mode) = self.traj.sample(t)?;
        let u: Vec<f64> = self.signals.iter().map(|s| s.value(t)).collect();
        Some(
            self.m
                .output_in(self.output, self.p, &x.data.0[0], &u, &mode),
        )
    }

    fn speed(&self, row: &[(usize, f64)], t: f64) -> Option<f64> {
        let (x, _) = self.traj.sample(t)?;
        Some(row.iter().map(|(i, c)| c * x[*i]).sum())
    }

    /// The exact mean of the row's speed over `[t0, t1]`, from the integral of the states
    /// over the dense output.
    fn mean_speed(&self, row: &[(usize, f64)], t0: f64, t1: f64) -> f64 {
        row.iter()
            .map(|(i, c)| {
                let int = self.traj.integral_at(*i, &[t0, t1]);
                c * (int[1] - int[0])
            })
            .sum::<f64>()
            / (t1 - t0)
    }
}

/// The reference of the orders: the body, its mean speed over the record and the speed row.
struct Reference {
    body: String,
    row: Vec<(usize, f64)>,
    mean_speed: f64,
}

struct Visit<'a>(&'a Args);

impl VariantVisitor for Visit<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let a = self.0;
        let c = check(a)?;
        let params = common::params::<M, N>(&a.model)?;
        let p = params.values();
        let k = common::output(&m, a.output.as_deref())?;
        let row = a
            .orders_of
            .as_deref()
            .map(|b| speed_row(&m, &p, b))
            .transpose()?;
        let run = simulate::simulate(m, &a.simulation())?;
        let s = Sampler {
            m: &m,
            p: &p,
            signals: &run.signals,
            traj: &run.traj,
            output: k,
        };
        let window = a.window.window();
        let record = sp::resample_fn(|t| s.output(t), c.from, a.t_end, a.points)
            .map_err(|e| failed("the record", e))?;
        let spectrum = record
            .spectrum(window)
            .map_err(|e| failed("the spectrum", e))?;
        let reference = match (&a.orders_of, row) {
            (Some(body), Some(row)) => {
                let mean_speed = s.mean_speed(&row, c.from, a.t_end);
                let speed = sp::resample_fn(|t| s.speed(&row, t), c.from, a.t_end, a.points)
                    .map_err(|e| failed("--orders-of", e))?;
                let rms = (speed.values.iter().map(|v| v * v).sum::<f64>()
                    / speed.values.len() as f64)
                    .sqrt();
                if !(mean_speed.is_finite() && mean_speed.abs() > MIN_MEAN_TO_RMS * rms)
                    || mean_speed == 0.0
                {
                    return Err(CliError::Usage(format!(
                        "--orders-of {body}: it does not turn over [{}, {}] s (mean speed {mean_speed:.3e} rad/s, RMS {rms:.3e}): orders need a turning shaft",
                        c.from, a.t_end
                    )));
                }
                Some(Reference {
                    body: body.clone(),
                    row,
                    mean_speed,
                })
            }
            _ => None,
        };
        let peaks = spectrum.peaks(a.peaks, a.threshold);
        let order = |f: f64| reference.as_ref().map(|r| f / (r.mean_speed.abs() / TAU));
        let waterfall = a
            .waterfall
            .as_ref()
            .map(|_| waterfall_run(&s, a, &c, reference.as_ref()))
            .transpose()?;
        let title = title::<M, N>(&run.signals);
        let unit = M::OUTPUT_UNITS.get(k).copied().unwrap_or("");

        // Every file's text first, then the files, then the report: a plot that cannot be
        // drawn leaves no file behind, and an unwritable destination fails the command
        // before anything prints.
        let mut files: Vec<(&PathBuf, String)> = Vec::new();
        if let Some(path) = &a.csv {
            files.push((path, csv_text(&spectrum, unit, reference.as_ref())?));
        }
        if let Some(path) = &a.svg {
            let svg = svg_text::<M, N>(
                &spectrum,
                &peaks,
                reference.as_ref(),
                (a, &c),
                title.clone(),
                k,
            )?;
            files.push((path, svg));
        }
        if let (Some(path), Some(w)) = (&a.waterfall, &waterfall) {
            // The waterfall is in Hz; --x-max is in orders with --orders-of.
            let x_max = match (a.x_max, &reference) {
                (Some(x), Some(r)) => x * r.mean_speed.abs() / TAU,
                (Some(x), None) => x,
                // The record's range (its finer resolution finds where the content ends),
                // at least eight of the segments' coarser bins.
                (None, _) => {
                    let df = w.slices.first().map_or(0.0, |sl| sl.spectrum.df);
                    auto_x_max(&spectrum, a.threshold).max(8.0 * df)
                }
            };
            let svg = waterfall_svg::<M, N>(w, x_max, reference.as_ref(), &c, title.clone(), k)?;
            files.push((path, svg));
        }
        for (path, text) in &files {
            common::write_file(path, text.as_bytes())?;
        }

        if a.json {
            let peaks_json: Vec<_> = peaks
                .iter()
                .map(|pk| match order(pk.freq_hz) {
                    Some(o) => json!({"freq_hz": pk.freq_hz, "amplitude": pk.amplitude, "order": o, "bin": pk.bin}),
                    None => json!({"freq_hz": pk.freq_hz, "amplitude": pk.amplitude, "bin": pk.bin}),
                })
                .collect();
            let waterfall_json = waterfall.as_ref().map(|w| {
                let slices: Vec<_> = w
                    .slices
                    .iter()
                    .enumerate()
                    .map(|(i, sl)| {
                        let top = sl.spectrum.peaks(1, 0.0);
                        let mut v = json!({
                            "t_mid": sl.t_mid,
                            "peak_freq_hz": top.first().map(|p| p.freq_hz),
                            "peak_amplitude": top.first().map(|p| p.amplitude),
                        });
                        if let Some(os) = w.orders.as_ref().and_then(|o| o.get(i)) {
                            v["mean_speed_rad_s"] = json!(os.spectrum.reference_speed);
                            v["peak_order"] =
                                json!(top.first().map(|p| p.freq_hz / os.spectrum.reference_hz));
                        }
                        v
                    })
                    .collect();
                json!({
                    "segment_s": c.segment,
                    "segment_points": w.segment_points,
                    "overlap": a.overlap,
                    "df_hz": w.slices.first().map(|s| s.spectrum.df),
                    "slices": slices,
                })
            });
            let v = json!({
                "model": M::TRAIN,
                "variant": M::VARIANT,
                "output": M::OUTPUTS[k],
                "output_unit": unit,
                "inputs": M::INPUTS.iter().zip(&run.signals).map(|(n, s)| (n.to_string(), json!(s.to_string()))).collect::<serde_json::Map<_, _>>(),
                "window": window.name(),
                "coherent_gain": window.coherent_gain(),
                "enbw_hz": spectrum.enbw_hz(),
                "points": spectrum.points,
                "dt": spectrum.dt,
                "df_hz": spectrum.df,
                "nyquist_hz": spectrum.nyquist(),
                "t_from": c.from,
                "t_to": a.t_end,
                "dc": spectrum.dc,
                "freq_hz": spectrum.freq_hz,
                "amplitude": spectrum.amplitude,
                "order": reference.as_ref().map(|r| spectrum.freq_hz.iter().map(|f| f / (r.mean_speed.abs() / TAU)).collect::<Vec<_>>()),
                "peaks": peaks_json,
                "orders_of": reference.as_ref().map(|r| json!({
                    "body": r.body,
                    "mean_speed_rad_s": r.mean_speed,
                    "reference_hz": r.mean_speed.abs() / TAU,
                    "d_order": spectrum.df / (r.mean_speed.abs() / TAU),
                })),
                "waterfall": waterfall_json,
            });
            return print_json(&v);
        }

        let unit_text = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        outln!(
            "{title}, {} on [0, {}] s",
            format!("{:?}", a.solver).to_lowercase(),
            a.t_end
        );
        outln!(
            "  output {} over [{}, {}] s: {} points, dt = {:.4e} s, {} window",
            M::OUTPUTS[k],
            c.from,
            a.t_end,
            spectrum.points,
            spectrum.dt,
            window
        );
        outln!(
            "  resolution {:.6} Hz (ENBW {:.6} Hz), Nyquist {:.6} Hz, mean {:.6e}{unit_text}",
            spectrum.df,
            spectrum.enbw_hz(),
            spectrum.nyquist(),
            spectrum.dc
        );
        if let Some(r) = &reference {
            outln!(
                "  orders of {}: mean speed {:.6} rad/s = {:.6} Hz (order 1), resolution {:.6} orders",
                r.body,
                r.mean_speed,
                r.mean_speed.abs() / TAU,
                spectrum.df / (r.mean_speed.abs() / TAU)
            );
        }
        if peaks.is_empty() {
            outln!("  no peaks");
        } else {
            outln!("  peaks (interpolated between bins):");
            outln!(
                "    {:>14}  {:>14}{}",
                "freq (Hz)",
                if unit.is_empty() {
                    "amplitude".to_string()
                } else {
                    format!("amplitude ({unit})")
                },
                if reference.is_some() {
                    "           order"
                } else {
                    ""
                }
            );
            for pk in &peaks {
                match order(pk.freq_hz) {
                    Some(o) => outln!(
                        "    {:>14.6}  {:>14.6e}  {o:>14.6}",
                        pk.freq_hz,
                        pk.amplitude
                    ),
                    None => outln!("    {:>14.6}  {:>14.6e}", pk.freq_hz, pk.amplitude),
                }
            }
        }
        if let Some(w) = &waterfall {
            outln!(
                "  waterfall: {} segments of {} s ({} points), overlap {}",
                w.slices.len(),
                c.segment,
                w.segment_points,
                a.overlap
            );
        }
        Ok(())
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model.model, a.model.variant.as_deref(), Visit(&a))?
}
