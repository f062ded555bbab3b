//! Usage errors that help: the missing argument named, valid values listed, a "did you mean"
//! for mistyped commands, options and names, negative numbers taken as values; one line on
//! stderr, exit 2.

use crate::common::fails;

/// The message of a failing run, without the `gearbox: ` prefix.
fn message(args: &[&str]) -> String {
    let err = fails(args, 2);
    err.trim_end()
        .strip_prefix("gearbox: ")
        .unwrap_or(&err)
        .to_string()
}

#[test]
fn a_missing_argument_is_named_with_the_usage() {
    assert_eq!(
        message(&["simulate"]),
        "the following required arguments were not provided: <MODEL> (usage: gearbox simulate <MODEL>)"
    );
    let m = message(&[
        "sweep",
        "tiltrotor",
        "--param",
        "k1",
        "--from",
        "1",
        "--to",
        "2",
    ]);
    assert!(m.contains("not provided: --points <POINTS>"), "{m}");
    assert!(m.contains("(usage: gearbox sweep "), "{m}");
    let m = message(&["simulate", "tiltrotor", "--torque"]);
    assert_eq!(
        m,
        "a value is required for '--torque <TORQUE>' but none was supplied"
    );
}

#[test]
fn an_invalid_value_lists_the_valid_ones() {
    assert_eq!(
        message(&["simulate", "tiltrotor", "--solver", "ode15s"]),
        "invalid value 'ode15s' for '--solver <SOLVER>' (possible values: ode45, dopri5, stiff); did you mean 'ode45'?"
    );
    let m = message(&["simulate", "tiltrotor", "--solver", "implicit"]);
    assert!(
        m.ends_with("(possible values: ode45, dopri5, stiff)"),
        "{m}"
    );
}

#[test]
fn mistyped_commands_options_and_names_get_a_suggestion() {
    assert_eq!(
        message(&["simulat", "tiltrotor"]),
        "unrecognized subcommand 'simulat'; did you mean 'simulate'? (usage: gearbox <COMMAND>)"
    );
    let m = message(&["simulate", "tiltrotor", "--torqe", "1"]);
    assert!(
        m.starts_with("unexpected argument '--torqe' found; did you mean '--torque'?"),
        "{m}"
    );
    let m = message(&["simulate", "tiltrotr"]);
    assert!(
        m.starts_with("unknown model `tiltrotr`; did you mean `tiltrotor`? (models: tiltrotor, "),
        "{m}"
    );
    assert_eq!(
        message(&["simulate", "tiltrotor", "--variant", "rigd"]),
        "model `tiltrotor` has no variant `rigd`; did you mean `rigid`? (variants: rigid, compliant, slip)"
    );
    assert_eq!(
        message(&["linearize", "tiltrotor", "--at", "1", "--set", "k2=4"]),
        "unknown parameter `k2`; did you mean `k1`? (known: j1, j2, j3, k1, b1, r2, r3, c3, beta, k_mesh, c_mesh)"
    );
    assert_eq!(
        message(&["bode", "tiltrotor", "--at", "1", "--output", "twst"]),
        "model `tiltrotor` has no output `twst`; did you mean `twist`? (outputs: twist, output_speed)"
    );
    assert_eq!(
        message(&["simulate", "tiltrotor", "--input", "tn=3"]),
        "model `tiltrotor` has no input `tn`; did you mean `tm`? (inputs: tm)"
    );
    let m = message(&["simulate", "tiltrotor", "--initial", "speed(inptu)=1"]);
    assert!(m.contains("did you mean `speed(input)`?"), "{m}");
    // Nothing close: no guess, the list alone.
    let m = message(&["simulate", "gearbox"]);
    assert!(!m.contains("did you mean"), "{m}");
}

#[test]
fn negative_numbers_are_values_the_command_then_judges() {
    assert_eq!(
        message(&["simulate", "tiltrotor", "--t-end", "-1"]),
        "--t-end -1 must be a positive finite time"
    );
    assert_eq!(
        message(&["simulate", "tiltrotor", "--rtol", "-1e-6"]),
        "--rtol -0.000001 must be a positive finite number"
    );
    let m = message(&["bode", "tiltrotor", "--at", "1", "--from", "-2"]);
    assert_eq!(m, "--from -2: frequencies must be positive (rad/s)");
    let m = message(&["simulate", "tiltrotor", "--times", "-1,2"]);
    assert!(m.contains("--times") && m.contains("-1"), "{m}");
}
