//! `gearbox models`: the catalog's trains, their variants, states and parameters.

use serde_json::json;

use super::{CliError, print_json};
use gearbox::{Catalog, TrainInfo};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

pub fn train_json(t: &TrainInfo) -> serde_json::Value {
    json!({
        "name": t.name,
        "doc": t.doc,
        "variants": t.variants.iter().map(|v| json!({"name": v.name, "states": v.states, "doc": v.doc})).collect::<Vec<_>>(),
        "params": t.params.iter().map(|p| json!({"name": p.name, "default": p.default, "unit": p.unit, "doc": p.doc})).collect::<Vec<_>>(),
        "inputs": t.inputs,
        "outputs": t.outputs,
    })
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    let trains = catalog.trains();
    if a.json {
        return print_json(&json!({ "models": trains.iter().map(train_json).collect::<Vec<_>>() }));
    }
    for t in trains {
        outln!("{}: {}", t.name, t.doc);
        outln!(
            "  inputs: {}    outputs: {}",
            t.inputs.join(", "),
            t.outputs.join(", ")
        );
        outln!("  variants:");
        for v in t.variants {
            outln!(
                "    {:<10} {} states: {}",
                v.name,
                v.states.len(),
                v.states.join(", ")
            );
        }
        outln!("  parameters:");
        for p in t.params {
            outln!(
                "    {:<8} = {:<12} {:<14} {}",
                p.name,
                p.default,
                if p.unit.is_empty() {
                    String::new()
                } else {
                    format!("[{}]", p.unit)
                },
                p.doc
            );
        }
        outln!();
    }
    Ok(())
}
