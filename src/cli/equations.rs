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
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

struct Show {
    json: bool,
}

impl VariantVisitor for Show {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, model: M) -> Self::Output {
        let e = model.equations();
        if self.json {
            return print_json(&json!({
                "model": M::TRAIN,
                "variant": M::VARIANT,
                "states": M::STATES.as_slice(),
                "symbols": e.states.iter().map(|(s, m)| json!({"symbol": s, "meaning": m})).collect::<Vec<_>>(),
                "definitions": e.definitions,
                "equations": e.derivatives,
                "outputs": e.outputs,
            }));
        }
        outln!("{} / {}: {} states", M::TRAIN, M::VARIANT, N);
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
        outln!();
        outln!("outputs");
        for o in e.outputs {
            outln!("  {o}");
        }
        Ok(())
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model, a.variant.as_deref(), Show { json: a.json })?
}
