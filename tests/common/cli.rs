//! Running the built `gearbox` binary as a user would, and reading what it prints.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A command for the `gearbox` binary, to add arguments, a folder, an environment and
/// redirections to.
pub fn command() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gearbox"))
}

/// The exit code, stdout and stderr of a finished run.
fn outcome(out: Output) -> (i32, String, String) {
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Run the `gearbox` binary: its exit code, stdout and stderr.
pub fn gearbox(args: &[&str]) -> (i32, String, String) {
    outcome(command().args(args).output().expect("run gearbox"))
}

/// A successful run's stdout.
#[track_caller]
pub fn succeeds(args: &[&str]) -> String {
    let (code, out, err) = gearbox(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    out
}

/// A successful run's stdout as JSON.
#[track_caller]
pub fn json(args: &[&str]) -> serde_json::Value {
    let out = succeeds(args);
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e}): {out}"))
}

/// A successful run's JSON; a successful run writes nothing on stderr (no progress bar when
/// stderr is not a terminal).
#[track_caller]
pub fn quiet_json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = gearbox(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    assert!(err.is_empty(), "{args:?}: stderr {err:?}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: not JSON ({e}): {out}"))
}

/// A failing run: the exit code, one line on stderr (returned), nothing on stdout.
#[track_caller]
pub fn fails(args: &[&str], code: i32) -> String {
    let (c, out, err) = gearbox(args);
    assert_eq!(c, code, "{args:?}: stdout {out:?}, stderr {err:?}");
    assert_eq!(err.lines().count(), 1, "{args:?}: stderr {err:?}");
    assert!(err.starts_with("gearbox: "), "{err:?}");
    assert!(out.is_empty(), "{args:?}: stdout {out:?}");
    err
}

/// An empty folder of its own for a test (`name` unique among the tests), in the system's
/// temporary folder, made afresh.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearbox-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A path as a command-line argument.
pub fn path_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A JSON number.
#[track_caller]
pub fn num(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// A JSON array of numbers.
#[track_caller]
pub fn nums(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(num).collect()
}
