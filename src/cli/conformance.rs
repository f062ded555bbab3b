//! `gearbox conformance`: the Modelica Standard Library's Rotational examples against their
//! reference trajectories, by the MAP-LIB tube (see `gearbox::conformance`).

use std::path::PathBuf;

use serde_json::json;

use super::{CliError, print_json};
use gearbox::conformance::{self, EXAMPLES, ExampleReport, NOT_REPRODUCED};
use gearbox::tube::{SignalResult, format_g};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Directory of the reference CSVs `<Example>.csv` (default: $GEARBOX_MSL_DIR, else
    /// shared/msl next to the workspace).
    #[arg(long, value_name = "DIR")]
    pub msl: Option<PathBuf>,
    /// Write our tables as `<DIR>/<Example>.csv` (for `tube_compare.py REF OURS`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Only this example (repeatable; default all).
    #[arg(long = "example", value_name = "NAME")]
    pub examples: Vec<String>,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// A number for JSON (`null` when not finite).
fn num(x: f64) -> serde_json::Value {
    if x.is_finite() { json!(x) } else { json!(null) }
}

fn signal_json(r: &SignalResult) -> serde_json::Value {
    json!({
        "name": r.name,
        "passed": r.passed(),
        "missing": r.missing.map(|m| format!("{m:?}")),
        "x": num(r.x_halfwidth),
        "y": num(r.y_halfheight),
        "outside": r.outside.len(),
        "first_outside": r.outside.first().map(|o| o.0),
        "max_excess": num(r.max_excess),
        "max_abs_error": num(r.max_abs_error),
    })
}

fn report_json(r: &ExampleReport) -> serde_json::Value {
    json!({
        "name": r.name,
        "passed": r.passed(),
        "error": r.error.as_ref().map(ToString::to_string),
        "note": r.note,
        "worst_excess": num(r.worst_excess()),
        "signals": r.results.iter().map(signal_json).collect::<Vec<_>>(),
    })
}

pub fn run(a: Args) -> Result<(), CliError> {
    let dir = a.msl.clone().unwrap_or_else(conformance::default_msl_dir);
    if !dir.is_dir() {
        return Err(CliError::Usage(format!(
            "no MSL reference directory at {} (give --msl DIR or set GEARBOX_MSL_DIR)",
            dir.display()
        )));
    }
    for name in &a.examples {
        if !EXAMPLES.iter().any(|e| e.name == name) {
            let known: Vec<&str> = EXAMPLES.iter().map(|e| e.name).collect();
            return Err(CliError::Usage(format!(
                "unknown example `{name}` (examples: {})",
                known.join(", ")
            )));
        }
    }
    if let Some(out) = &a.out {
        std::fs::create_dir_all(out)
            .map_err(|e| CliError::Failed(format!("cannot create {}: {e}", out.display())))?;
    }
    let reports: Vec<ExampleReport> = EXAMPLES
        .iter()
        .filter(|e| a.examples.is_empty() || a.examples.iter().any(|n| n == e.name))
        .map(|e| conformance::run_example(e, &dir))
        .collect();
    if let Some(out) = &a.out {
        for r in &reports {
            if let Some(t) = &r.table {
                let path = out.join(format!("{}.csv", r.name));
                std::fs::write(&path, t.to_csv_string()).map_err(|e| {
                    CliError::Failed(format!("cannot write {}: {e}", path.display()))
                })?;
            }
        }
    }
    let signals: usize = reports.iter().map(|r| r.results.len()).sum();
    let failed_signals: usize = reports
        .iter()
        .map(|r| r.results.iter().filter(|s| !s.passed()).count())
        .sum();
    let failed: Vec<&str> = reports
        .iter()
        .filter(|r| !r.passed())
        .map(|r| r.name)
        .collect();
    if a.json {
        print_json(&json!({
            "msl_dir": dir.display().to_string(),
            "examples": reports.iter().map(report_json).collect::<Vec<_>>(),
            "not_reproduced": NOT_REPRODUCED.iter().map(|(n, why)| json!({"name": n, "why": why})).collect::<Vec<_>>(),
            "passed": failed.is_empty(),
        }))?;
    } else {
        for r in &reports {
            let verdict = if r.passed() { "passed" } else { "FAILED" };
            outln!(
                "{}: {verdict}, worst excess over the tube {}",
                r.name,
                format_g(r.worst_excess(), 3)
            );
            if !r.note.is_empty() {
                outln!("  note: {}", r.note);
            }
            if let Some(e) = &r.error {
                outln!("  error: {e}");
            }
            for s in &r.results {
                let excess = if s.passed() {
                    String::new()
                } else {
                    format!("  (excess {})", format_g(s.max_excess, 3))
                };
                outln!("  {s}{excess}");
            }
        }
        for (name, why) in NOT_REPRODUCED {
            outln!("{name}: not reproduced: {why}");
        }
        outln!(
            "{} of {} examples passed; {} of {signals} signals outside the tube",
            reports.len() - failed.len(),
            reports.len(),
            failed_signals
        );
    }
    if failed.is_empty() {
        Ok(())
    } else {
        Err(CliError::Failed(format!(
            "outside the tube or not run: {}",
            failed.join(", ")
        )))
    }
}
