//! The `gearbox` command: reproduces the report and runs the analyses on any built-in model.

mod cli;

use std::process::ExitCode;

use clap::Parser;

/// The stack of the thread the command runs on. Every analysis is monomorphised per model,
/// and an unoptimised build keeps a large model's state vectors and Jacobian blocks on the
/// stack (the 403-state `shaft200` needs more than the main thread's 8 MB there); an
/// optimised build needs a fraction of it. Only the pages touched are committed.
const STACK: usize = 512 << 20;

fn main() -> ExitCode {
    let args = match cli::Cli::try_parse() {
        Ok(a) => a,
        Err(e) => return cli::clap_error(e),
    };
    let run = std::thread::Builder::new()
        .name("gearbox".into())
        .stack_size(STACK)
        .spawn(move || cli::run(args));
    let result = match run.map(|h| h.join()) {
        Ok(Ok(r)) => r,
        Ok(Err(_)) => Err(cli::CliError::Failed("internal error (a panic)".into())),
        Err(e) => Err(cli::CliError::Failed(format!("cannot start: {e}"))),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gearbox: {}", e.one_line());
            ExitCode::from(e.exit_code())
        }
    }
}
