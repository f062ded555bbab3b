//! `gearbox linearize MODEL --at TM_EQ`: equilibrium, A B C D over several outputs, the DC
//! gain of every channel, the transfer function of the primary channel (small models, or
//! `--tf`), poles, zeros, damping, the dominant pole and the undamped modes; a large model's
//! text is a summary (`--all` for everything; the JSON is always complete).

use serde_json::json;

use super::bode::TF_MAX_STATES;
use super::common::{self, ModelArgs};
use super::point::{self, PointArgs, RunArgs};
use super::{CliError, print_json};
use gearbox::Catalog;
use gearbox::{Model, Normalization, TransferFunction, VariantVisitor, damp, dc_gains, dominant};

/// Models of more states than this get a summary as text (`--all` prints everything).
const SUMMARY_ABOVE_STATES: usize = 12;
/// Poles and modes listed in a summary.
const SUMMARY_ROWS: usize = 10;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "JSON is always complete: A, B, C, D with C and D over every output (the primary \
first), the DC gain of every channel, the poles, the modes. Text shows the primary channel, and for a \
model of more than 12 states a summary (the lowest poles and modes) unless --all."
)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Operating torque on the first input (N·m); or give it, as every other input, with
    /// `--input NAME=VALUE`.
    #[arg(long, allow_hyphen_values = true)]
    pub at: Option<f64>,
    /// Outputs, `a,b` or repeated (default: `twist` where declared, else the model's first,
    /// and in the JSON every declared output after it); the first is the primary channel's.
    #[arg(long, value_name = "NAME[,NAME…]")]
    pub output: Vec<String>,
    /// Print everything as text, also for a large model.
    #[arg(long)]
    pub all: bool,
    /// Compute the primary channel's transfer function also for a model of more than 16
    /// states.
    #[arg(long)]
    pub tf: bool,
    #[command(flatten)]
    pub point: PointArgs,
    #[command(flatten)]
    pub run: RunArgs,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}

struct Visit<'a>(&'a Args);

impl VariantVisitor for Visit<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let a = self.0;
        let params = common::params::<M, N>(&a.model)?;
        let mut outs = common::outputs::<M, N>(&m, &a.output)?;
        let shown = outs.len();
        if a.output.is_empty() {
            // JSON gets every declared output, the primary first.
            let primary = outs[0];
            outs.extend((0..M::OUTPUTS.len()).filter(|i| *i != primary));
        }
        let out = outs[0];
        let names: Vec<&str> = outs.iter().map(|&i| M::OUTPUTS[i]).collect();
        let failed = |e: gearbox::AnalysisError| {
            CliError::Failed(format!("{} / {}: {e}", M::TRAIN, M::VARIANT))
        };
        // The operating point and its mode; a model with switching elements is linearised
        // on the mode's own states (a stuck clutch joins two speeds).
        let op = point::find::<M, N>(&m, &a.model, &a.point, Some(&a.run), a.at, "--at")?;
        let lin = gearbox::linearize_at_point(&m, &params, &op, &names).map_err(failed)?;
        let (ss, kept) = (lin.ss, lin.states);
        let mode = (!M::SWITCHES.is_empty()).then(|| gearbox::describe_mode::<M, N>(&op.mode));
        let u = op.u.clone();
        let kept_names: Vec<&str> = kept.iter().map(|&i| M::STATES[i]).collect();
        let n = ss.n_states();
        // The primary channel (first input → first output) as a transfer function, where
        // asked and representable: for a model of a hundred states the coefficients
        // overflow, and the poles, DC gains and frequency responses come from the state
        // space anyway.
        let tf = if N <= TF_MAX_STATES || a.tf {
            if ss.n_inputs() == 0 {
                Err("the model has no input".to_string())
            } else {
                ss.channel(0, 0)
                    .and_then(|siso| TransferFunction::from_state_space(&siso))
                    .map_err(|e| e.to_string())
            }
        } else {
            Err(format!(
                "not computed for {N} states (more than {TF_MAX_STATES}; --tf asks)"
            ))
        };
        // The zeros are roots of the numerator polynomial; a failure there is reported, not
        // fatal.
        let (zeros, zeros_error) = match tf.as_ref().map(|tf| tf.zeros()) {
            Ok(Ok(z)) => (z, None),
            Ok(Err(e)) => (Vec::new(), Some(e.to_string())),
            Err(e) => (Vec::new(), Some(e.clone())),
        };
        let gains = dc_gains(&ss).map_err(failed)?;
        let dc_gain = if gains.ncols() > 0 {
            gains[(0, 0)]
        } else {
            f64::NAN
        };
        let pole_list = ss.poles().map_err(failed)?;
        let poles = damp(&pole_list);
        let dom = dominant(&pole_list);
        let p = gearbox::ParamSet::values(&params);
        let modal = gearbox::modes_at_point(&m, &p, &op, Normalization::MaxAbs).ok();
        let pj = |d: &gearbox::PoleDamping| json!({"re": d.pole.re, "im": d.pole.im, "wn": d.wn, "zeta": d.zeta});
        if a.json {
            return print_json(&json!({
                "model": M::TRAIN, "variant": M::VARIANT, "output": M::OUTPUTS[out], "outputs": names,
                "inputs": M::INPUTS, "state_names": M::STATES.as_slice(),
                "mode": point::mode_json::<M, N>(&op.mode), "mode_text": mode, "linear_states": kept_names,
                "operating_point": point::point_json::<M, N>(&op),
                "equilibrium": {"x": op.x.as_slice(), "u": u, "iterations": op.iterations, "residual": op.residual},
                "a": rows(&ss.a), "b": rows(&ss.b), "c": rows(&ss.c), "d": rows(&ss.d),
                "tf": tf.as_ref().ok().map(|tf| json!({"num": tf.num().coeffs(), "den": tf.den().coeffs()})),
                "tf_error": tf.as_ref().err(),
                "poles": poles.iter().map(pj).collect::<Vec<_>>(),
                "zeros": zeros.iter().map(|z| json!({"re": z.re, "im": z.im})).collect::<Vec<_>>(),
                "zeros_error": zeros_error,
                "dominant": dom.as_ref().map(pj),
                "dc_gain": finite(dc_gain),
                "dc_gains": (0..gains.nrows()).map(|i| (0..gains.ncols()).map(|j| finite(gains[(i, j)])).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "modal": modal.as_ref().map(|ma| json!({
                    "speed_states": ma.speed_states.iter().map(|&i| M::STATES[i]).collect::<Vec<_>>(),
                    "modes": ma.modes.iter().map(|md| json!({"omega": md.omega, "hz": md.hz, "rigid": md.rigid, "shape": md.shape})).collect::<Vec<_>>(),
                })),
            }));
        }
        outln!(
            "{} / {}: linearised at {}",
            M::TRAIN,
            M::VARIANT,
            point::point_text::<M, N>(&op)
        );
        if let Some(md) = &mode {
            outln!("  mode: {md}; linear states: {}", kept_names.join(", "));
        }
        let summary = n > SUMMARY_ABOVE_STATES && !a.all;
        if summary {
            outln!(
                "  {n} states, {} inputs, {} outputs: a summary (--all prints A, B, C, every pole and mode; --json has everything)",
                ss.n_inputs(),
                ss.n_outputs()
            );
        } else {
            outln!("  operating point:");
            for (n, v) in M::STATES.iter().zip(op.x.iter()) {
                outln!("    {n:<24} {v:.6e}");
            }
            outln!("  A =");
            for r in rows(&ss.a) {
                outln!(
                    "    {}",
                    r.iter().map(|v| format!("{v:>13.5e}")).collect::<String>()
                );
            }
            for j in 0..ss.n_inputs() {
                outln!("  B^T ({}) = {:?}", M::INPUTS[j], ss.b.column(j).as_slice());
            }
            for (r, name) in names.iter().enumerate().take(shown) {
                outln!(
                    "  C ({name}) = {:?}",
                    ss.c.row(r).iter().collect::<Vec<_>>()
                );
            }
            if let Ok(tf) = &tf {
                outln!("  transfer function num {:?}", tf.num().coeffs());
                outln!("                    den {:?}", tf.den().coeffs());
            }
        }
        if shown == 1 && ss.n_inputs() <= 1 {
            outln!("  DC gain {:.6e}", dc_gain);
        } else {
            outln!("  DC gains (output / input):");
            for (r, name) in names.iter().enumerate().take(shown) {
                outln!(
                    "    {name:<24} {}",
                    (0..gains.ncols())
                        .map(|j| format!("{}: {:.6e}", M::INPUTS[j], gains[(r, j)]))
                        .collect::<Vec<_>>()
                        .join("   ")
                );
            }
        }
        let listed = if summary { SUMMARY_ROWS } else { usize::MAX };
        let mut by_wn = poles.clone();
        if summary {
            by_wn.sort_by(|a, b| a.wn.total_cmp(&b.wn));
            outln!(
                "  lowest {} of {} poles (wn rad/s, zeta):",
                listed.min(by_wn.len()),
                by_wn.len()
            );
        } else {
            outln!("  poles (wn rad/s, zeta):");
        }
        for d in by_wn.iter().take(listed) {
            outln!(
                "    {:>12.5} {:+12.5}i   wn {:>10.4}   zeta {:.4}",
                d.pole.re,
                d.pole.im,
                d.wn,
                d.zeta
            );
        }
        if !summary {
            match &zeros_error {
                None => outln!(
                    "  zeros: {}",
                    zeros
                        .iter()
                        .map(|z| format!("{:.5}{:+.5}i", z.re, z.im))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                Some(e) => outln!("  zeros: not computed ({e})"),
            }
        }
        if let Some(d) = dom {
            outln!(
                "  dominant: {:.5} {:+.5}i, wn {:.4} rad/s, zeta {:.4}",
                d.pole.re,
                d.pole.im,
                d.wn,
                d.zeta
            );
        }
        if let Some(ma) = modal {
            if summary {
                outln!(
                    "  lowest {} of {} undamped modes:",
                    listed.min(ma.modes.len()),
                    ma.modes.len()
                );
            } else {
                outln!("  undamped modes:");
            }
            for md in ma.modes.iter().take(listed) {
                if summary {
                    outln!(
                        "    {:>10.4} rad/s ({:.4} Hz){}",
                        md.omega,
                        md.hz,
                        if md.rigid { " rigid" } else { "" }
                    );
                    continue;
                }
                outln!(
                    "    {:>10.4} rad/s ({:.4} Hz){}  shape {:?}",
                    md.omega,
                    md.hz,
                    if md.rigid { " rigid" } else { "" },
                    md.shape
                        .iter()
                        .map(|v| (v * 1e4).round() / 1e4)
                        .collect::<Vec<_>>()
                );
            }
        }
        Ok(())
    }
}

/// `value` or `null` when not finite (JSON has no infinities).
fn finite(v: f64) -> serde_json::Value {
    if v.is_finite() {
        json!(v)
    } else {
        serde_json::Value::Null
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model.model, a.model.variant.as_deref(), Visit(&a))?
}
