//! The `gearbox` command: [`gearbox::cli::main`] over the built-in trains.

fn main() -> std::process::ExitCode {
    gearbox::cli::main(gearbox::models::Builtin)
}
