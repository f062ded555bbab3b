//! Command-line parsing, dispatch and the error contract: one line on stderr, exit code 2
//! for a user mistake, 1 for a computation that fails.

/// `println!` that never panics: a closed pipe (`gearbox models | head`) just ends output.
macro_rules! outln {
    () => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock());
    }};
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout().lock(), $($arg)*);
    }};
}

mod bench;
mod bode;
mod common;
mod conformance;
mod equations;
mod linearize;
mod models;
mod report;
mod set;
mod simulate;
mod sweep;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Torsional dynamics of gear trains: the report's tiltrotor gearbox and other trains.
#[derive(Parser, Debug)]
#[command(name = "gearbox", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// List the built-in models with their variants, states and parameters.
    Models(models::Args),
    /// Print a variant's generated state equations.
    Equations(equations::Args),
    /// Simulate a step from rest and report the output's metrics.
    Simulate(simulate::Args),
    /// Linearise at an equilibrium: A B C D, transfer function, poles, zeros, modes.
    Linearize(linearize::Args),
    /// Frequency response of a channel at an operating point.
    Bode(bode::Args),
    /// Sweep a parameter: equilibrium, natural frequencies and damping at each value.
    Sweep(sweep::Args),
    /// Reproduce the report's tables (report-compatible) beside the corrected analysis.
    Report(report::Args),
    /// Measure the solvers and the report computation on this machine.
    Bench(bench::Args),
    /// Reproduce the Modelica Standard Library's Rotational examples within the MAP-LIB tube.
    Conformance(conformance::Args),
}

/// A failure of a command.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The user asked for something that does not exist or is not valid.
    #[error("{0}")]
    Usage(String),
    /// A computation failed (solver, Newton, I/O).
    #[error("{0}")]
    Failed(String),
}

impl CliError {
    pub fn one_line(&self) -> String {
        self.to_string().replace('\n', " ")
    }
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Usage(_) => 2,
            CliError::Failed(_) => 1,
        }
    }
}

impl From<gearbox::models::LookupError> for CliError {
    fn from(e: gearbox::models::LookupError) -> Self {
        CliError::Usage(e.to_string())
    }
}

impl From<gearbox::ParamError> for CliError {
    fn from(e: gearbox::ParamError) -> Self {
        CliError::Usage(e.to_string())
    }
}

pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Models(a) => models::run(a),
        Command::Equations(a) => equations::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Linearize(a) => linearize::run(a),
        Command::Bode(a) => bode::run(a),
        Command::Sweep(a) => sweep::run(a),
        Command::Report(a) => report::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Conformance(a) => conformance::run(a),
    }
}

/// Clap's own errors in one line (help and version are printed as clap prints them).
pub fn clap_error(e: clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    match e.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            let _ = e.print();
            if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            }
        }
        _ => {
            let text = e.render().to_string();
            let line = text
                .lines()
                .map(str::trim)
                .find(|l| !l.is_empty())
                .unwrap_or("invalid arguments")
                .trim_start_matches("error: ")
                .to_string();
            eprintln!("gearbox: {line}");
            ExitCode::from(2)
        }
    }
}

/// Print JSON to stdout.
pub fn print_json(v: &serde_json::Value) -> Result<(), CliError> {
    let s = serde_json::to_string_pretty(v)
        .map_err(|e| CliError::Failed(format!("cannot write JSON: {e}")))?;
    outln!("{s}");
    Ok(())
}
