//! `gearbox linearize MODEL --at TM_EQ`: equilibrium, A B C D, transfer function, poles,
//! zeros, damping, the dominant pole and the undamped modes.

use serde_json::json;

use super::common::{self, ModelArgs};
use super::{CliError, print_json};
use gearbox::Catalog;
use gearbox::{
    EquilibriumOptions, Model, Normalization, TransferFunction, VariantVisitor, damp, dominant,
    equilibrium, linearize, undamped_modes,
};

#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Operating torque on the first input (N·m); or give it, as every other input, with
    /// `--input NAME=VALUE`.
    #[arg(long, allow_hyphen_values = true)]
    pub at: Option<f64>,
    /// Output (default `twist` where declared, else the model's first).
    #[arg(long)]
    pub output: Option<String>,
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
        let u = common::operating_point::<M, N>(&a.model, a.at, "--at")?;
        let out = common::output(&m, a.output.as_deref())?;
        let failed = |e: gearbox::AnalysisError| {
            CliError::Failed(format!("{} / {}: {e}", M::TRAIN, M::VARIANT))
        };
        // A model with switching elements is linearised in the mode its equilibrium is
        // consistent in, on that mode's own states (a stuck clutch joins two speeds).
        let (eq, ss, mode, kept) = if M::SWITCHES.is_empty() {
            let eq =
                equilibrium(&m, &params, &u, &EquilibriumOptions::default()).map_err(failed)?;
            let ss = linearize(&m, &params, &eq.x, &u, M::OUTPUTS[out]).map_err(failed)?;
            (eq, ss, None, (0..N).collect::<Vec<usize>>())
        } else {
            let (eq, mode) =
                gearbox::consistent_equilibrium(&m, &params, &u, &EquilibriumOptions::default())
                    .map_err(failed)?;
            let lin = gearbox::linearize_mode(&m, &params, &eq.x, &u, M::OUTPUTS[out], &mode)
                .map_err(failed)?;
            (
                eq,
                lin.ss,
                Some(gearbox::describe_mode::<M, N>(&mode)),
                lin.states,
            )
        };
        let kept_names: Vec<&str> = kept.iter().map(|&i| M::STATES[i]).collect();
        let ss1 = ss.with_output(ss.c.clone(), ss.d.clone()).map_err(failed)?;
        let ss1 = if ss1.n_inputs() > 1 {
            gearbox::StateSpace::new(
                ss.a.clone(),
                ss.b.columns(0, 1).into_owned(),
                ss.c.clone(),
                ss.d.columns(0, 1).into_owned(),
            )
            .map_err(failed)?
        } else {
            ss1
        };
        let tf = TransferFunction::from_state_space(&ss1).map_err(failed)?;
        // The zeros are roots of the numerator polynomial: for a model of a hundred states
        // its coefficients overflow, so a failure there is reported, not fatal (the poles
        // are eigenvalues of A and stay exact).
        let (zeros, zeros_error) = match tf.zeros() {
            Ok(z) => (z, None),
            Err(e) => (Vec::new(), Some(e.to_string())),
        };
        // For a large model the polynomial route overflows; D − C·A⁻¹·B is then the DC gain.
        let dc_gain = match tf.dc_gain() {
            g if g.is_nan() => ss1.dc_gain().map_or(f64::NAN, |m| m[(0, 0)]),
            g => g,
        };
        let poles = damp(tf.poles());
        let dom = dominant(tf.poles());
        let p = gearbox::ParamSet::values(&params);
        let modal = undamped_modes(&m.structure(&p), Normalization::MaxAbs).ok();
        let pj = |d: &gearbox::PoleDamping| json!({"re": d.pole.re, "im": d.pole.im, "wn": d.wn, "zeta": d.zeta});
        if a.json {
            return print_json(&json!({
                "model": M::TRAIN, "variant": M::VARIANT, "output": M::OUTPUTS[out], "inputs": M::INPUTS, "state_names": M::STATES.as_slice(),
                "mode": mode, "linear_states": kept_names,
                "equilibrium": {"x": eq.x.as_slice(), "u": u, "iterations": eq.iterations, "residual": eq.residual},
                "a": rows(&ss.a), "b": rows(&ss.b), "c": rows(&ss.c), "d": rows(&ss.d),
                "tf": {"num": tf.num().coeffs(), "den": tf.den().coeffs()},
                "poles": poles.iter().map(pj).collect::<Vec<_>>(),
                "zeros": zeros.iter().map(|z| json!({"re": z.re, "im": z.im})).collect::<Vec<_>>(),
                "zeros_error": zeros_error,
                "dominant": dom.as_ref().map(pj),
                "dc_gain": dc_gain,
                "modal": modal.as_ref().map(|ma| json!({
                    "speed_states": ma.speed_states.iter().map(|&i| M::STATES[i]).collect::<Vec<_>>(),
                    "modes": ma.modes.iter().map(|md| json!({"omega": md.omega, "hz": md.hz, "rigid": md.rigid, "shape": md.shape})).collect::<Vec<_>>(),
                })),
            }));
        }
        outln!(
            "{} / {}: linearised at {} ({} iterations, residual {:.1e})",
            M::TRAIN,
            M::VARIANT,
            M::INPUTS
                .iter()
                .zip(&u)
                .map(|(n, v)| format!("{n} = {v}"))
                .collect::<Vec<_>>()
                .join(", "),
            eq.iterations,
            eq.residual
        );
        if let Some(md) = &mode {
            outln!("  mode: {md}; linear states: {}", kept_names.join(", "));
        }
        outln!("  equilibrium:");
        for (n, v) in M::STATES.iter().zip(eq.x.iter()) {
            outln!("    {n:<24} {v:.6e}");
        }
        outln!("  A =");
        for r in rows(&ss.a) {
            outln!(
                "    {}",
                r.iter().map(|v| format!("{v:>13.5e}")).collect::<String>()
            );
        }
        outln!("  B^T = {:?}", ss.b.column(0).as_slice());
        outln!(
            "  C ({}) = {:?}",
            M::OUTPUTS[out],
            ss.c.row(0).iter().collect::<Vec<_>>()
        );
        outln!("  transfer function num {:?}", tf.num().coeffs());
        outln!("                    den {:?}", tf.den().coeffs());
        outln!("  DC gain {:.6e}", dc_gain);
        outln!("  poles (wn rad/s, zeta):");
        for d in &poles {
            outln!(
                "    {:>12.5} {:+12.5}i   wn {:>10.4}   zeta {:.4}",
                d.pole.re,
                d.pole.im,
                d.wn,
                d.zeta
            );
        }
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
            outln!("  undamped modes:");
            for md in &ma.modes {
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

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model.model, a.model.variant.as_deref(), Visit(&a))?
}
