//! `gearbox sensitivity MODEL --at TM_EQ`: exact sensitivities of the equilibrium and of
//! every damped mode (`ω_n`, `ζ`, the pole) to every parameter, ranked by the elasticity
//! `(p/ω_n)·∂ω_n/∂p`; `--json` for everything, `--svg FILE` for a bar chart of the dominant
//! mode's elasticities.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde_json::{Value, json};

use super::common::{self, ModelArgs, check_writable, json_num as num, write_file};
use super::{CliError, print_json};
use gearbox::plot::{BAR_CHART_SIZE, bar_chart};
use gearbox::{
    Catalog, ModeSensitivity, Model, SensitivityOptions, VariantVisitor, modal_sensitivity,
};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Every derivative is exact (dual numbers through the model's equations, the implicit \
function theorem for the equilibrium, left/right eigenvectors for the poles); a mode whose eigenvalue \
nearly coincides with another is flagged `repeated` and has no derivatives (null in the JSON). \
Exit status: 2 for bad arguments, 1 for a failed computation or an unwritable --svg."
)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Operating torque on the first input (N·m); or give it, as every other input, with
    /// `--input NAME=VALUE`.
    #[arg(long, allow_hyphen_values = true)]
    pub at: Option<f64>,
    /// A switching element's phase at the equilibrium, `ELEMENT=PHASE` (repeatable; the
    /// others in the phase the equilibrium is in): the sensitivities of that mode.
    #[arg(long = "mode", value_name = "ELEMENT=PHASE")]
    pub mode: Vec<String>,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
    /// Write a bar chart of the dominant mode's elasticities (SVG).
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
}

fn by_param(names: &[&str], v: &[f64]) -> BTreeMap<String, Value> {
    names
        .iter()
        .zip(v)
        .map(|(n, &x)| (n.to_string(), num(x)))
        .collect()
}

/// Parameter indices by decreasing `|elasticity|` (then by `|∂ζ/∂p|·p`); NaN last.
fn ranked(m: &ModeSensitivity, values: &[f64]) -> Vec<usize> {
    let key = |j: usize| {
        let e = m.elasticity[j].abs();
        let z = (m.dzeta[j] * values[j]).abs();
        (
            if e.is_nan() { -1.0 } else { e },
            if z.is_nan() { -1.0 } else { z },
        )
    };
    let mut idx: Vec<usize> = (0..m.dwn.len()).collect();
    idx.sort_by(|&a, &b| {
        let (ka, kb) = (key(a), key(b));
        kb.0.total_cmp(&ka.0).then(kb.1.total_cmp(&ka.1))
    });
    idx
}

struct Visit<'a>(&'a Args);

impl VariantVisitor for Visit<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let a = self.0;
        let params = common::params::<M, N>(&a.model)?;
        let u = common::operating_point::<M, N>(&a.model, a.at, "--at")?;
        if let Some(p) = &a.svg {
            check_writable("--svg", p)?;
        }
        let request = gearbox::ModeRequest::parse::<M, N>(&a.mode)
            .map_err(|e| CliError::Usage(e.to_string()))?;
        let (s, mode) = if M::SWITCHES.is_empty() {
            let s = modal_sensitivity(&m, &params, &u, &SensitivityOptions::default())
                .map_err(super::point::failed::<M, N>)?;
            (s, gearbox::SwitchMode::new(0))
        } else {
            gearbox::modal_sensitivity_in(&m, &params, &u, &request, &SensitivityOptions::default())
                .map_err(super::point::failed::<M, N>)?
        };
        // The dominant mode: closest to the imaginary axis, among those with derivatives.
        let dominant = s
            .modes
            .iter()
            .enumerate()
            .filter(|(_, md)| !md.repeated)
            .min_by(|x, y| x.1.pole.re.abs().total_cmp(&y.1.pole.re.abs()))
            .map(|(i, _)| i);
        if let (Some(path), Some(d)) = (&a.svg, dominant) {
            let md = &s.modes[d];
            let bars: Vec<(String, f64)> = ranked(md, &s.values)
                .into_iter()
                .map(|j| (s.params[j].to_string(), md.elasticity[j]))
                .collect();
            let title = format!(
                "{} ({}): elasticities of ωn = {:.4} rad/s (ζ = {:.4})",
                M::TRAIN,
                M::VARIANT,
                md.wn,
                md.zeta
            );
            let (w, h) = BAR_CHART_SIZE;
            let svg = bar_chart(&title, "(p/ωn)·∂ωn/∂p", &bars, w, h)
                .map_err(|e| CliError::Failed(format!("cannot draw the bar chart: {e}")))?;
            write_file(path, svg.as_bytes())?;
        } else if a.svg.is_some() {
            return Err(CliError::Failed(
                "cannot draw the bar chart: every mode is repeated".into(),
            ));
        }
        let names = &s.params;
        if a.json {
            let dx: BTreeMap<String, Vec<f64>> =
                s.dx.iter()
                    .map(|(n, v)| (n.to_string(), v.clone()))
                    .collect();
            return print_json(&json!({
                "model": M::TRAIN, "variant": M::VARIANT, "inputs": M::INPUTS, "u": u,
                "state_names": M::STATES.as_slice(),
                "mode": super::point::mode_json::<M, N>(&mode),
                "params": by_param(names, &s.values),
                "equilibrium": {"x": s.x, "dx": dx},
                "dominant": dominant,
                "modes": s.modes.iter().map(|md| json!({
                    "re": md.pole.re, "im": md.pole.im, "wn": md.wn, "zeta": num(md.zeta),
                    "repeated": md.repeated,
                    "dwn": by_param(names, &md.dwn),
                    "dzeta": by_param(names, &md.dzeta),
                    "elasticity": by_param(names, &md.elasticity),
                    "dre": by_param(names, &md.dpole.iter().map(|d| d.re).collect::<Vec<_>>()),
                    "dim": by_param(names, &md.dpole.iter().map(|d| d.im).collect::<Vec<_>>()),
                })).collect::<Vec<_>>(),
                "svg": a.svg.as_ref().map(|p| p.display().to_string()),
            }));
        }
        outln!(
            "{} / {}: sensitivities at {}",
            M::TRAIN,
            M::VARIANT,
            M::INPUTS
                .iter()
                .zip(&u)
                .map(|(n, v)| format!("{n} = {v}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        outln!("  equilibrium:");
        for (i, (n, v)) in M::STATES.iter().zip(&s.x).enumerate() {
            // The parameter this state is most sensitive to, relatively.
            let top =
                s.dx.iter()
                    .zip(&s.values)
                    .map(|((p, d), &pv)| (p, d[i] * pv))
                    .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()));
            match top {
                Some((p, e)) if e != 0.0 => {
                    outln!("    {n:<24} {v:>13.6e}   largest p·∂x/∂p: {p} ({e:.3e})")
                }
                _ => outln!("    {n:<24} {v:>13.6e}"),
            }
        }
        for (i, md) in s.modes.iter().enumerate() {
            outln!(
                "  mode {}: ωn = {:.6} rad/s, ζ = {:.6}, pole {:.6} {} {:.6}i{}{}",
                i + 1,
                md.wn,
                md.zeta,
                md.pole.re,
                if md.pole.im < 0.0 { '-' } else { '+' },
                md.pole.im.abs(),
                if Some(i) == dominant {
                    " (dominant)"
                } else {
                    ""
                },
                if md.repeated {
                    " — repeated eigenvalue: not differentiable, no sensitivities"
                } else {
                    ""
                }
            );
            if md.repeated {
                continue;
            }
            outln!(
                "    {:<12} {:>13} {:>13} {:>13} {:>13}",
                "param",
                "value",
                "elasticity",
                "∂ωn/∂p",
                "∂ζ/∂p"
            );
            for j in ranked(md, &s.values) {
                outln!(
                    "    {:<12} {:>13.5e} {:>13.5e} {:>13.5e} {:>13.5e}",
                    names[j],
                    s.values[j],
                    md.elasticity[j],
                    md.dwn[j],
                    md.dzeta[j]
                );
            }
        }
        if let Some(p) = &a.svg {
            outln!("  wrote {}", p.display());
        }
        Ok(())
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model.model, a.model.variant.as_deref(), Visit(&a))?
}
