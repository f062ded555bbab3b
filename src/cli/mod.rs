//! The `gearbox` command as a library: every command over any [`Catalog`] of trains.
//!
//! The built-in `gearbox` binary is [`main`] over [`crate::models::Builtin`]; a crate that
//! declares its own trains gets the same commands for them with a `main` of three lines:
//!
//! ```no_run
//! use gearbox::{catalog, gear_train};
//!
//! gear_train! {
//!     /// One inertia on a spring to ground.
//!     pub train spring {
//!         param j = 0.2;
//!         param k = 500.0;
//!         input t;
//!         body rotor { inertia: j }
//!         shaft s: rotor -> ground { stiffness: k }
//!         torque t -> rotor;
//!         output angle = angle(rotor);
//!     }
//! }
//!
//! catalog! {
//!     /// This crate's trains (and, if wanted, built-in ones: `gearbox::models::tiltrotor`).
//!     pub struct Trains { spring }
//! }
//!
//! fn main() -> std::process::ExitCode {
//!     gearbox::cli::main(Trains)
//! }
//! ```
//!
//! The error contract: one line on stderr, exit code 2 for a user mistake (with the valid
//! values and a "did you mean" where one is close), 1 for a computation that fails.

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
mod campbell;
mod common;
mod conformance;
mod dte;
mod equations;
mod fit;
mod linearize;
mod models;
mod montecarlo;
mod periodic;
mod point;
mod report;
mod sensitivity;
mod set;
mod simulate;
mod spectrum;
mod study;
mod sweep;

use std::ffi::OsString;
use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

use crate::Catalog;

/// Torsional dynamics of gear trains: the report's tiltrotor gearbox and other trains.
#[derive(Parser, Debug)]
#[command(name = "gearbox", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// List the models with their variants, states and parameters.
    Models(models::Args),
    /// Print a variant's generated state equations.
    Equations(equations::Args),
    /// Simulate a step from rest and report the output's metrics.
    Simulate(simulate::Args),
    /// Linearise at an equilibrium: A B C D, transfer function, poles, zeros, modes.
    Linearize(linearize::Args),
    /// Exact sensitivities of the equilibrium and of the modes (ωn, ζ) to every parameter.
    Sensitivity(sensitivity::Args),
    /// Fit parameters to a measured output: estimates, standard errors, 95 % intervals, correlations.
    Fit(fit::Args),
    /// Frequency response of a channel at an operating point.
    Bode(bode::Args),
    /// Sweep a parameter: equilibrium, natural frequencies and damping at each value.
    Sweep(sweep::Args),
    /// Campbell diagram: natural frequencies against a body's speed, shaft and mesh orders, critical speeds.
    Campbell(campbell::Args),
    /// Periodic steady state by shooting: the orbit, its Floquet multipliers, an output's harmonics.
    Periodic(periodic::Args),
    /// Dynamic transmission error of an excited mesh against its mean speed (periodic orbits, Floquet stability).
    Dte(dte::Args),
    /// Amplitude spectrum of a simulated output: peaks, orders of a body, a waterfall.
    Spectrum(spectrum::Args),
    /// Reproduce the report's tables (report-compatible) beside the corrected analysis.
    Report(report::Args),
    /// Monte Carlo study of the parameters: step metrics, equilibrium and modes per sample, their statistics.
    Montecarlo(montecarlo::Args),
    /// A system-level study of a built-in model (tiltrotor_drive): trim, asymmetric load, one engine out, modes, Campbell diagram.
    Study(study::Args),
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

impl From<gearbox::LookupError> for CliError {
    fn from(e: gearbox::LookupError) -> Self {
        CliError::Usage(e.to_string())
    }
}

impl From<gearbox::ParamError> for CliError {
    fn from(e: gearbox::ParamError) -> Self {
        CliError::Usage(e.to_string())
    }
}

/// The stack of the thread [`main`] runs a command on. Every analysis is monomorphised per
/// model, and an unoptimised build keeps a large model's state vectors and Jacobian blocks
/// on the stack (the 403-state `shaft200` needs more than the main thread's 8 MB there); an
/// optimised build needs a fraction of it. Only the pages touched are committed.
const STACK: usize = 512 << 20;

/// The `gearbox` command over `catalog` with the process's arguments: parses them, runs
/// the command on a thread with a large stack, prints a failure as one line on stderr
/// (`NAME: message`, NAME the binary's) and returns the exit code (0, 1 for a computation
/// that failed, 2 for a usage error).
pub fn main<C: Catalog + Send + 'static>(catalog: C) -> ExitCode {
    let args: Vec<OsString> = std::env::args_os().collect();
    let name = args
        .first()
        .and_then(|a| std::path::Path::new(a).file_stem())
        .and_then(|s| s.to_str())
        .unwrap_or("gearbox")
        .to_string();
    let cli = match parse(&name, args) {
        Ok(c) => c,
        Err(e) => return clap_error(&name, e),
    };
    let run = std::thread::Builder::new()
        .name(name.clone())
        .stack_size(STACK)
        .spawn(move || run(cli, &catalog));
    let result = match run.map(|h| h.join()) {
        Ok(Ok(r)) => r,
        Ok(Err(_)) => Err(CliError::Failed("internal error (a panic)".into())),
        Err(e) => Err(CliError::Failed(format!("cannot start: {e}"))),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{name}: {}", e.one_line());
            ExitCode::from(e.exit_code())
        }
    }
}

/// Parse a command line (the first item is the program) for the binary `name`.
pub fn parse<I, T>(name: &str, args: I) -> Result<Cli, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cmd = Cli::command()
        .bin_name(name.to_string())
        .mut_subcommands(negative_numbers);
    let args = join_negative_values(&cmd, args.into_iter().map(Into::into).collect());
    let mut m = cmd.try_get_matches_from(args)?;
    Cli::from_arg_matches_mut(&mut m)
}

/// Every option of `c` that takes a value accepts a negative number (`--t-end -1` is the
/// value −1, which the command then judges, not an unknown option `-1`).
fn negative_numbers(c: clap::Command) -> clap::Command {
    let ids: Vec<clap::Id> = c
        .get_arguments()
        .filter(|a| a.get_action().takes_values())
        .map(|a| a.get_id().clone())
        .collect();
    ids.into_iter()
        .fold(c, |c, id| c.mut_arg(id, |a| a.allow_negative_numbers(true)))
}

/// `--opt -1e-6` as `--opt=-1e-6` where `--opt` takes a value: clap's own test for a
/// negative number does not know exponents, and would read `-1e-6` as short options.
fn join_negative_values(cmd: &clap::Command, args: Vec<OsString>) -> Vec<OsString> {
    let sub = args
        .iter()
        .skip(1)
        .filter_map(|a| a.to_str())
        .find(|a| !a.starts_with('-'))
        .and_then(|name| cmd.find_subcommand(name));
    let takes_value = |long: &str| {
        sub.is_some_and(|c| {
            c.get_arguments()
                .any(|a| a.get_long() == Some(long) && a.get_action().takes_values())
        })
    };
    let mut out: Vec<OsString> = Vec::with_capacity(args.len());
    let mut it = args.into_iter().peekable();
    while let Some(a) = it.next() {
        let joined = match (a.to_str(), it.peek().and_then(|n| n.to_str())) {
            (Some(opt), Some(next))
                if opt.starts_with("--")
                    && !opt.contains('=')
                    && next.starts_with('-')
                    && next.parse::<f64>().is_ok()
                    && takes_value(&opt[2..]) =>
            {
                Some(format!("{opt}={next}"))
            }
            _ => None,
        };
        match joined {
            Some(j) => {
                it.next();
                out.push(j.into());
            }
            None => out.push(a),
        }
    }
    out
}

/// Run a parsed command over `catalog` on the current thread.
pub fn run<C: Catalog>(cli: Cli, catalog: &C) -> Result<(), CliError> {
    match cli.command {
        Command::Models(a) => models::run(a, catalog),
        Command::Equations(a) => equations::run(a, catalog),
        Command::Simulate(a) => simulate::run(a, catalog),
        Command::Linearize(a) => linearize::run(a, catalog),
        Command::Sensitivity(a) => sensitivity::run(a, catalog),
        Command::Fit(a) => fit::run(a, catalog),
        Command::Bode(a) => bode::run(a, catalog),
        Command::Sweep(a) => sweep::run(a, catalog),
        Command::Campbell(a) => campbell::run(a, catalog),
        Command::Dte(a) => dte::run(a, catalog),
        Command::Periodic(a) => periodic::run(a, catalog),
        Command::Spectrum(a) => spectrum::run(a, catalog),
        Command::Report(a) => report::run(a),
        Command::Montecarlo(a) => montecarlo::run(a, catalog),
        Command::Study(a) => study::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Conformance(a) => conformance::run(a),
    }
}

/// Clap's own errors as one line on stderr (help and version are printed as clap prints
/// them): the message, the missing arguments or valid values clap lists, its "did you mean"
/// tip, and the usage line.
pub fn clap_error(name: &str, e: clap::Error) -> ExitCode {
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
            eprintln!("{name}: {}", one_line(&e.render().to_string()));
            ExitCode::from(2)
        }
    }
}

/// Clap's rendered error in one line: `error: ` dropped, the indented lines (missing
/// arguments, possible values) joined to the message, `tip:` lines after `; `, the usage
/// line as `(usage: …)`, the "For more information" line dropped.
pub fn one_line(rendered: &str) -> String {
    let mut message = String::new();
    let mut tips = Vec::new();
    let mut usage = None;
    for line in rendered.lines() {
        let t = line.trim();
        if t.is_empty() || t.starts_with("For more information") {
            continue;
        }
        if let Some(u) = t.strip_prefix("Usage:") {
            usage = Some(u.trim().to_string());
        } else if let Some(tip) = t.strip_prefix("tip:") {
            tips.push(did_you_mean(tip.trim()));
        } else if message.is_empty() {
            message = t.trim_start_matches("error: ").to_string();
        } else if let Some(list) = t.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            message.push_str(&format!(" ({list})"));
        } else {
            if !message.ends_with(':') {
                message.push(',');
            }
            message.push(' ');
            message.push_str(t);
        }
    }
    if message.is_empty() {
        message = "invalid arguments".into();
    }
    for t in tips {
        message.push_str("; ");
        message.push_str(&t);
    }
    if let Some(u) = usage {
        message.push_str(&format!(" (usage: {u})"));
    }
    message
}

/// Clap's tip "a similar subcommand exists: 'simulate'" as "did you mean 'simulate'?";
/// other tips as they are.
fn did_you_mean(tip: &str) -> String {
    match tip.split_once(" exists: ") {
        Some((head, names))
            if head.starts_with("a similar") || head.starts_with("some similar") =>
        {
            format!("did you mean {names}?")
        }
        _ => tip.to_string(),
    }
}

/// Print JSON to stdout.
pub fn print_json(v: &serde_json::Value) -> Result<(), CliError> {
    let s = serde_json::to_string_pretty(v)
        .map_err(|e| CliError::Failed(format!("cannot write JSON: {e}")))?;
    outln!("{s}");
    Ok(())
}
