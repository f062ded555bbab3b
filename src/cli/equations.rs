//! `gearbox equations MODEL [--variant V]`: the generated state equations, readable.

use serde_json::json;

use super::{CliError, print_json};
use gearbox::Catalog;
use gearbox::{Model, VariantVisitor};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Model name (see `gearbox models`).
    pub model: String,
    /// Variant (default: the model's first).
    #[arg(long)]
    pub variant: Option<String>,
    /// A switching element's phase, `ELEMENT=PHASE` (repeatable): the equations of that
    /// mode, with the constraint of a stuck element and the torque of a sliding one (the
    /// elements not named: as the natural listing, each torque by its phase).
    #[arg(long = "mode", value_name = "ELEMENT=PHASE")]
    pub mode: Vec<String>,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

struct Show<'a> {
    json: bool,
    mode: &'a [String],
}

impl VariantVisitor for Show<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, model: M) -> Self::Output {
        let e = model.equations();
        let request = gearbox::ModeRequest::parse::<M, N>(self.mode)
            .map_err(|e| CliError::Usage(e.to_string()))?;
        let mode = request.apply(&gearbox::SwitchMode::new(M::SWITCHES.len()));
        let p = gearbox::ParamSet::values(&<M::Params as Default>::default());
        let u = vec![0.0; M::INPUTS.len()];
        let terms = gearbox::switching_terms(&model, &p, &u, &mode);
        let asked = !request.is_empty();
        if self.json {
            return print_json(&json!({
                "model": M::TRAIN,
                "variant": M::VARIANT,
                "states": M::STATES.as_slice(),
                "symbols": e.states.iter().map(|(s, m)| json!({"symbol": s, "meaning": m})).collect::<Vec<_>>(),
                "definitions": e.definitions,
                "equations": e.derivatives,
                "outputs": e.outputs,
                "mode": asked.then(|| gearbox::mode_map::<M, N>(&mode)),
                "switching": terms.iter().map(|t| json!({
                    "element": t.element, "slip": t.slip,
                    "acts_on": t.acts_on.iter().map(|(s, c)| json!({"symbol": s, "coefficient": c})).collect::<Vec<_>>(),
                    "in_mode": asked.then_some(&t.in_mode),
                })).collect::<Vec<_>>(),
            }));
        }
        match asked {
            true => outln!(
                "{} / {}: {} states, in the mode {}",
                M::TRAIN,
                M::VARIANT,
                N,
                gearbox::describe_mode::<M, N>(&mode)
            ),
            false => outln!("{} / {}: {} states", M::TRAIN, M::VARIANT, N),
        }
        outln!();
        for (s, m) in e.states {
            outln!("  {s} = {m}");
        }
        if !e.definitions.is_empty() {
            outln!();
            outln!("where");
            for d in e.definitions {
                outln!("  {d}");
            }
        }
        outln!();
        for d in e.derivatives {
            outln!("  {d}");
        }
        print_switching(&terms, asked);
        outln!();
        outln!("outputs");
        for o in e.outputs {
            outln!("  {o}");
        }
        Ok(())
    }
}

/// The switching torques: where each acts, and in a mode what it is.
fn print_switching(terms: &[gearbox::SwitchingTerm], asked: bool) {
    if terms.is_empty() {
        return;
    }
    outln!();
    if asked {
        outln!(
            "plus the switching torques of the mode, each along its slip (−coefficient × torque in the generalized force of each speed):"
        );
    } else {
        outln!(
            "the switching torques are not in the lines above: each enters the generalized forces along its slip, and its value depends on the mode (`--mode ELEMENT=PHASE` prints a mode's):"
        );
    }
    for t in terms {
        let on = t
            .acts_on
            .iter()
            .map(|(s, c)| format!("{s}: {c:+}"))
            .collect::<Vec<_>>()
            .join(", ");
        outln!(
            "  torque({}) along slip {}  (acts on {on})",
            t.element,
            t.slip
        );
        if asked {
            outln!("    {}", t.in_mode);
        }
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(
        &a.model,
        a.variant.as_deref(),
        Show {
            json: a.json,
            mode: &a.mode,
        },
    )?
}
