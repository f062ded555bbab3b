//! `gearbox bode MODEL --at TM_EQ`: the frequency response about an operating point.
//!
//! The equilibrium is solved at the operating torque (first input = `--at`, other inputs
//! from `--input`, default 0), the model is linearised there with the chosen outputs
//! (`--output a,b`, default `twist` where declared, else the model's first), and
//! `G(jω) = C (jωI − A)⁻¹ B` is evaluated from the state space on a logarithmic grid
//! ([`gearbox::FrequencyResponse`]: one Hessenberg reduction, an `O(n²)` solve per
//! frequency), so a model of hundreds of states works: magnitude in dB, phase in degrees
//! (unwrapped), and the resonance peaks (interior maxima of |G(jω)|, refined to the root of
//! the slope). The primary channel is `--channel-input` (default the first input) → the
//! first output; `--all-channels` adds every input–output pair.
//!
//! **Grid.** `--points` frequencies (default 400), logarithmically spaced from `--from` to
//! `--to` inclusive (rad/s). Without `--from`/`--to` the range is whole decades from one
//! decade below the smallest non-zero pole or zero magnitude to one decade above the largest
//! (0.1–1000 rad/s for the rigid tiltrotor, 0.1–10⁵ rad/s for the compliant one, whose mesh
//! mode is near 6000 rad/s); the zeros count where the transfer function is computed, the
//! poles alone otherwise; an end not given is taken from that range.
//!
//! **Transfer function.** The polynomial `tf{num, den}` of the primary channel is computed
//! for models of at most [`TF_MAX_STATES`] states, or when `--tf` asks (it is `null`, with
//! `tf_error` saying why, where its coefficients are not representable).
//!
//! **Output.** Text: the operating point, the grid, the DC gain, the peaks and a short table.
//! `--json`: `model, variant, input, output, at, equilibrium{x, iterations, residual},
//! tf{num, den}, dc_gain, grid{from, to, points, auto}, w, mag_db, phase_deg,
//! peaks[]{w, mag, mag_db}` for the primary channel, and `channels[]{input, output,
//! dc_gain, mag_db, phase_deg, peaks}` for every channel shown (a magnitude of −∞ dB, where
//! G(jω) = 0 exactly, is `null`).
//! `--svg FILE` writes the Bode chart (title with model, variant, output and operating point;
//! peaks marked) atomically.
//!
//! **Errors.** Exit 2 (one line): unknown model, variant, output or input, a bad `--set`,
//! a non-finite `--at`/`--from`/`--to`, `--points` below 2 (or above 1 000 000), a range that
//! is not `0 < from < to`. Exit 1: the equilibrium or the linearisation fails, the chart
//! cannot be drawn, or `--svg` cannot be written (the folder is checked before any work; the
//! file is written atomically, so a failure leaves no partial file).

use std::path::PathBuf;

use serde_json::json;

use super::common::{self, ModelArgs, check_writable, write_file};
use super::point::{self, PointArgs, RunArgs};
use super::{CliError, print_json};
use gearbox::Catalog;
use gearbox::plot::{BODE_CHART_SIZE, bode_chart};
use gearbox::{
    Bode, FrequencyResponse, Model, TransferFunction, VariantVisitor, auto_grid, dc_gains,
    log_grid, pole_grid,
};

/// Default number of grid frequencies.
const DEFAULT_POINTS: usize = 400;
/// Largest grid accepted.
const MAX_POINTS: usize = 1_000_000;
/// Largest model whose transfer function is computed without `--tf`.
pub const TF_MAX_STATES: usize = 16;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Defaults: --output twist (else the first output); the channel is the first input -> output; \
400 frequencies over whole decades from one below the smallest non-zero pole or zero to one above the largest \
(0.1-1000 rad/s for the rigid tiltrotor).\n\
Exit codes: 2 for a usage error (unknown name, bad value or range, --points < 2), \
1 for a failed computation or an unwritable --svg (no partial file is left)."
)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Operating torque on the first input (N·m); or give it, as every other input, with
    /// `--input NAME=VALUE`.
    #[arg(long, allow_hyphen_values = true)]
    pub at: Option<f64>,
    #[command(flatten)]
    pub point: PointArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Outputs, `a,b` or repeated (default `twist` where declared, else the model's first);
    /// the first is the primary channel's.
    #[arg(long, value_name = "NAME[,NAME…]")]
    pub output: Vec<String>,
    /// The input of the primary channel (default the model's first).
    #[arg(long, value_name = "NAME")]
    pub channel_input: Option<String>,
    /// Every input–output pair (of the outputs given, or all declared outputs when none is).
    #[arg(long)]
    pub all_channels: bool,
    /// Compute the primary channel's transfer function also for a model of more than 16
    /// states.
    #[arg(long)]
    pub tf: bool,
    /// Lowest frequency, rad/s (default: the decade below the smallest non-zero pole or zero
    /// magnitude, one decade further down).
    #[arg(long, allow_hyphen_values = true)]
    pub from: Option<f64>,
    /// Highest frequency, rad/s (default: the decade above the largest pole or zero magnitude,
    /// one decade further up).
    #[arg(long, allow_hyphen_values = true)]
    pub to: Option<f64>,
    /// Number of logarithmically spaced frequencies (default 400).
    #[arg(long)]
    pub points: Option<usize>,
    /// Write the Bode chart to this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// Validate the grid arguments that do not depend on the model.
fn check_args(a: &Args) -> Result<usize, CliError> {
    for (flag, v) in [("--from", a.from), ("--to", a.to)] {
        if let Some(v) = v {
            if !v.is_finite() {
                return Err(CliError::Usage(format!(
                    "{flag} {} is not a finite number",
                    short(v)
                )));
            }
            if v <= 0.0 {
                return Err(CliError::Usage(format!(
                    "{flag} {}: frequencies must be positive (rad/s)",
                    short(v)
                )));
            }
        }
    }
    if let (Some(f), Some(t)) = (a.from, a.to)
        && f >= t
    {
        return Err(CliError::Usage(format!(
            "--from {} must be below --to {}",
            short(f),
            short(t)
        )));
    }
    let n = a.points.unwrap_or(DEFAULT_POINTS);
    if !(2..=MAX_POINTS).contains(&n) {
        return Err(CliError::Usage(format!(
            "--points {n}: needs 2 to {MAX_POINTS} frequencies"
        )));
    }
    if let Some(at) = a.at
        && !at.is_finite()
    {
        return Err(CliError::Usage(format!("--at {at} is not a finite number")));
    }
    Ok(n)
}

/// `v` for messages: the shortest text that reads back exactly, in scientific notation when
/// very small or very large.
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `value` or `null` when not finite (JSON has no infinities).
fn num(v: f64) -> serde_json::Value {
    if v.is_finite() {
        json!(v)
    } else {
        serde_json::Value::Null
    }
}

struct Visit<'a>(&'a Args);

impl VariantVisitor for Visit<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let a = self.0;
        let n = check_args(a)?;
        let params = common::params::<M, N>(&a.model)?;
        let outs = if a.all_channels && a.output.is_empty() {
            (0..M::OUTPUTS.len()).collect()
        } else {
            common::outputs::<M, N>(&m, &a.output)?
        };
        let out = outs[0];
        let inp = common::channel_input::<M, N>(a.channel_input.as_deref())?;
        if let Some(p) = &a.svg {
            check_writable("--svg", p)?;
        }
        let failed = |e: gearbox::AnalysisError| {
            CliError::Failed(format!("{} / {}: {e}", M::TRAIN, M::VARIANT))
        };
        let op = point::find::<M, N>(&m, &a.model, &a.point, Some(&a.run), a.at, "--at")?;
        let u = op.u.clone();
        let names: Vec<&str> = outs.iter().map(|&i| M::OUTPUTS[i]).collect();
        let ss = gearbox::linearize_at_point(&m, &params, &op, &names)
            .map_err(failed)?
            .ss;
        let poles = ss.poles().map_err(failed)?;
        let fr = FrequencyResponse::new(&ss)
            .map_err(failed)?
            .with_poles(&poles);
        let gains = dc_gains(&ss).map_err(failed)?;
        // The primary channel's transfer function, where asked and representable.
        let (tf, tf_error) = if N <= TF_MAX_STATES || a.tf {
            let siso = ss.channel(0, inp).map_err(failed)?;
            match TransferFunction::from_state_space(&siso) {
                Ok(tf) => (Some(tf), None),
                Err(e) => (None, Some(e.to_string())),
            }
        } else {
            (
                None,
                Some(format!(
                    "not computed for {N} states (more than {TF_MAX_STATES}; --tf asks)"
                )),
            )
        };
        let (auto, grid_source) = match tf.as_ref().map(|tf| auto_grid(tf, 2)) {
            Some(Ok(g)) => (g, "from the poles and zeros"),
            _ => (pole_grid(&poles, 2).map_err(failed)?, "from the poles"),
        };
        let lo = a.from.unwrap_or(auto[0]);
        let hi = a.to.unwrap_or(auto[1]);
        if lo >= hi {
            let which = if a.from.is_some() {
                format!("--from {}", short(lo))
            } else {
                format!("--to {}", short(hi))
            };
            return Err(CliError::Usage(format!(
                "{which} leaves an empty range ({} .. {} rad/s)",
                short(lo),
                short(hi)
            )));
        }
        let w = log_grid(lo, hi, n).map_err(|e| CliError::Usage(e.to_string()))?;
        let b = fr.bode(0, inp, &w).map_err(failed)?;
        let is_auto = a.from.is_none() && a.to.is_none();
        let (input, output) = (M::INPUTS[inp], M::OUTPUTS[out]);
        // Every channel shown: the primary first, then (with --all-channels) the others.
        let mut pairs: Vec<(usize, usize)> = vec![(0, inp)];
        if a.all_channels {
            for r in 0..outs.len() {
                for j in 0..M::INPUTS.len() {
                    if (r, j) != (0, inp) {
                        pairs.push((r, j));
                    }
                }
            }
        } else {
            pairs.extend((1..outs.len()).map(|r| (r, inp)));
        }
        let mut channels: Vec<(usize, usize, Bode)> = Vec::with_capacity(pairs.len());
        for (r, j) in pairs {
            let bj = if (r, j) == (0, inp) {
                b.clone()
            } else {
                fr.bode(r, j, &w).map_err(failed)?
            };
            channels.push((r, j, bj));
        }

        if let Some(path) = &a.svg {
            let title = format!(
                "{} ({}): {output} / {input} at {input} = {}",
                M::TRAIN,
                M::VARIANT,
                u[inp]
            );
            let peaks: Vec<(f64, f64)> = b.peaks.iter().map(|p| (p.w, p.mag_db)).collect();
            let (wd, ht) = BODE_CHART_SIZE;
            let svg = bode_chart(&title, &b.w, &b.mag_db, &b.phase_deg, &peaks, wd, ht)
                .map_err(|e| CliError::Failed(format!("cannot draw the Bode chart: {e}")))?;
            write_file(path, svg.as_bytes())?;
        }

        if a.json {
            return print_json(&json!({
                "model": M::TRAIN, "variant": M::VARIANT, "input": input, "output": output,
                "output_unit": M::OUTPUT_UNITS.get(out).copied().unwrap_or(""),
                "at": u.first(), "u": u,
                "state_names": M::STATES.as_slice(),
                "mode": point::mode_json::<M, N>(&op.mode),
                "operating_point": point::point_json::<M, N>(&op),
                "equilibrium": {"x": op.x.as_slice(), "iterations": op.iterations, "residual": op.residual},
                "tf": tf.as_ref().map(|tf| json!({"num": tf.num().coeffs(), "den": tf.den().coeffs()})),
                "tf_error": tf_error,
                "dc_gain": num(gains[(0, inp)]),
                "grid": {"from": lo, "to": hi, "points": n, "auto": is_auto},
                "w": b.w,
                "mag_db": b.mag_db,
                "phase_deg": b.phase_deg,
                "peaks": b.peaks,
                "svg": a.svg.as_ref().map(|p| p.display().to_string()),
                "channels": channels.iter().map(|(r, j, bj)| json!({
                    "input": M::INPUTS[*j], "output": M::OUTPUTS[outs[*r]],
                    "dc_gain": num(gains[(*r, *j)]),
                    "mag_db": bj.mag_db,
                    "phase_deg": bj.phase_deg,
                    "peaks": bj.peaks,
                })).collect::<Vec<_>>(),
            }));
        }

        outln!(
            "{} / {}: {output} / {input}, linearised at {}",
            M::TRAIN,
            M::VARIANT,
            point::point_text::<M, N>(&op)
        );
        outln!(
            "  grid: {n} frequencies, {} .. {} rad/s (logarithmic{})",
            short(lo),
            short(hi),
            if is_auto {
                format!(", {grid_source}")
            } else {
                String::new()
            }
        );
        let dc = gains[(0, inp)];
        outln!("  DC gain {dc:.6e} ({:.2} dB)", 20.0 * dc.abs().log10());
        if b.peaks.is_empty() {
            outln!("  no resonance peak in the range");
        } else {
            outln!("  resonance peaks:");
            for p in &b.peaks {
                outln!(
                    "    {:>12.4} rad/s ({:.4} Hz)   |G| {:.6e}   {:.2} dB",
                    p.w,
                    p.w / (2.0 * std::f64::consts::PI),
                    p.mag,
                    p.mag_db
                );
            }
        }
        outln!(
            "  {:>12} {:>10} {:>11}",
            "w [rad/s]",
            "mag [dB]",
            "phase [deg]"
        );
        let rows = 12.min(n - 1);
        let mut idx: Vec<usize> = (0..=rows).map(|k| k * (n - 1) / rows).collect();
        idx.dedup();
        for i in idx {
            outln!(
                "  {:>12.4} {:>10.2} {:>11.2}",
                b.w[i],
                b.mag_db[i],
                b.phase_deg[i]
            );
        }
        for (r, j, bj) in channels.iter().skip(1) {
            let g = gains[(*r, *j)];
            outln!(
                "  {} / {}: DC gain {g:.6e}; peaks {}",
                M::OUTPUTS[outs[*r]],
                M::INPUTS[*j],
                if bj.peaks.is_empty() {
                    "none".to_string()
                } else {
                    bj.peaks
                        .iter()
                        .map(|p| format!("{:.4} rad/s ({:.2} dB)", p.w, p.mag_db))
                        .collect::<Vec<_>>()
                        .join(", ")
                }
            );
        }
        if let Some(p) = &a.svg {
            outln!("  Bode chart: {}", p.display());
        }
        Ok(())
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model.model, a.model.variant.as_deref(), Visit(&a))?
}
