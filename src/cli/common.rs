//! Arguments shared by the model commands, and their resolution for a concrete variant.

use std::path::Path;

use super::{CliError, set};
use gearbox::{Model, Signal};

/// Which model and variant, with parameter overrides.
#[derive(clap::Args, Debug, Clone)]
pub struct ModelArgs {
    /// Model name (see `gearbox models`).
    pub model: String,
    /// Variant (default: the model's first).
    #[arg(long)]
    pub variant: Option<String>,
    /// Parameter override `NAME=VALUE` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// An input as a signal of time, `NAME=SIGNAL` (repeatable; a number is a constant; see
    /// the grammar below for `simulate`); inputs not given are 0.
    #[arg(long = "input", value_name = "NAME=SIGNAL")]
    pub input: Vec<String>,
}

/// Parse one `--input NAME=SIGNAL` into the input's index and signal.
fn input_signal<M: Model<N>, const N: usize>(s: &str) -> Result<(usize, Signal), CliError> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| CliError::Usage(format!("--input expects NAME=SIGNAL, got `{s}`")))?;
    let i = M::INPUTS
        .iter()
        .position(|n| *n == name.trim())
        .ok_or_else(|| {
            CliError::Usage(format!(
                "model `{}` has no input `{}`{} (inputs: {})",
                M::TRAIN,
                name.trim(),
                gearbox::catalog::hint(name.trim(), M::INPUTS),
                M::INPUTS.join(", ")
            ))
        })?;
    let sig = Signal::parse(value.trim(), Path::new("."))
        .map_err(|e| CliError::Usage(format!("--input {}: {e}", name.trim())))?;
    Ok((i, sig))
}

/// One signal per input: the first from `first` (`--torque`, a step at t = 0) if given,
/// every other from `--input`, the rest 0.
pub fn signals<M: Model<N>, const N: usize>(
    a: &ModelArgs,
    first: Option<f64>,
    first_flag: &str,
) -> Result<Vec<Signal>, CliError> {
    let mut out = vec![Signal::Constant(0.0); M::INPUTS.len()];
    if let Some(t) = first {
        if !t.is_finite() {
            return Err(CliError::Usage(format!(
                "{first_flag} {t} is not a finite number"
            )));
        }
        match out.first_mut() {
            Some(s) => *s = Signal::Constant(t),
            None => {
                return Err(CliError::Usage(format!(
                    "model `{}` has no input for {first_flag}",
                    M::TRAIN
                )));
            }
        }
    }
    let mut given = vec![false; M::INPUTS.len()];
    for s in &a.input {
        let (i, sig) = input_signal::<M, N>(s)?;
        if i == 0 && first.is_some() {
            return Err(CliError::Usage(format!(
                "input `{}` is set by {first_flag}; give one of them",
                M::INPUTS[0]
            )));
        }
        if given[i] {
            return Err(CliError::Usage(format!(
                "input `{}` is given twice",
                M::INPUTS[i]
            )));
        }
        given[i] = true;
        out[i] = sig;
    }
    Ok(out)
}

/// The validated parameters of `M` with the overrides applied.
pub fn params<M: Model<N>, const N: usize>(a: &ModelArgs) -> Result<M::Params, CliError> {
    let mut p = M::Params::default();
    set::apply(&mut p, &a.set)?;
    Ok(p)
}

/// The input vector of an operating point: the first input is `first` (`--at`), others from
/// `--input`, which must then be constant.
pub fn inputs<M: Model<N>, const N: usize>(
    a: &ModelArgs,
    first: f64,
    first_flag: &str,
) -> Result<Vec<f64>, CliError> {
    operating_point::<M, N>(a, Some(first), first_flag)
}

/// The constant inputs of an operating point: the first from `first_flag` when given, each
/// other from `--input NAME=VALUE` (0 if not given). Without `first_flag` the first input
/// must come from `--input`, so that no operating point is taken at 0 by omission.
pub fn operating_point<M: Model<N>, const N: usize>(
    a: &ModelArgs,
    first: Option<f64>,
    first_flag: &str,
) -> Result<Vec<f64>, CliError> {
    if first.is_none()
        && let Some(name) = M::INPUTS.first()
        && !a
            .input
            .iter()
            .any(|s| s.split_once('=').is_some_and(|(n, _)| n.trim() == *name))
    {
        return Err(CliError::Usage(format!(
            "give the operating point: {first_flag} VALUE or --input {name}=VALUE"
        )));
    }
    let sig = signals::<M, N>(a, first, first_flag)?;
    sig.iter()
        .zip(M::INPUTS)
        .map(|(s, name)| {
            if s.is_constant() {
                Ok(s.value(0.0))
            } else {
                Err(CliError::Usage(format!(
                    "--input {name}: an operating point needs a constant value, not the signal `{s}`"
                )))
            }
        })
        .collect()
}

/// The output index: the named one, else `twist` if declared, else the first.
pub fn output<M: Model<N>, const N: usize>(m: &M, name: Option<&str>) -> Result<usize, CliError> {
    match name {
        Some(n) => m.output_index(n).ok_or_else(|| {
            CliError::Usage(format!(
                "model `{}` has no output `{n}`{} (outputs: {})",
                M::TRAIN,
                gearbox::catalog::hint(n, M::OUTPUTS),
                M::OUTPUTS.join(", ")
            ))
        }),
        None => gearbox::default_output(m)
            .ok_or_else(|| CliError::Usage(format!("model `{}` declares no output", M::TRAIN))),
    }
}

/// The outputs of a comma-separated and repeatable `--output a,b`: their indices in order,
/// duplicates dropped; none given is the default output alone (see [`output`]).
pub fn outputs<M: Model<N>, const N: usize>(
    m: &M,
    given: &[String],
) -> Result<Vec<usize>, CliError> {
    let mut out = Vec::new();
    for name in given.iter().flat_map(|g| g.split(',')).map(str::trim) {
        if name.is_empty() {
            continue;
        }
        let i = output::<M, N>(m, Some(name))?;
        if !out.contains(&i) {
            out.push(i);
        }
    }
    if out.is_empty() {
        out.push(output::<M, N>(m, None)?);
    }
    Ok(out)
}

/// The index of the input named by `--channel-input` (default the first input).
pub fn channel_input<M: Model<N>, const N: usize>(name: Option<&str>) -> Result<usize, CliError> {
    if M::INPUTS.is_empty() {
        return Err(CliError::Usage(format!(
            "model `{}` has no input",
            M::TRAIN
        )));
    }
    match name {
        None => Ok(0),
        Some(n) => M::INPUTS.iter().position(|i| *i == n).ok_or_else(|| {
            CliError::Usage(format!(
                "--channel-input: model `{}` has no input `{n}`{} (inputs: {})",
                M::TRAIN,
                gearbox::catalog::hint(n, M::INPUTS),
                M::INPUTS.join(", ")
            ))
        }),
    }
}

/// Parse a comma-separated list of times.
pub fn times(s: &str) -> Result<Vec<f64>, CliError> {
    s.split(',')
        .map(|t| {
            let v: f64 = t
                .trim()
                .parse()
                .map_err(|_| CliError::Usage(format!("--times: `{}` is not a number", t.trim())))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(CliError::Usage(format!("--times: {v} is not finite")))
            }
        })
        .collect()
}

/// An output file whose folder does not exist fails before any computation (exit 1).
pub fn check_writable(flag: &str, path: &Path) -> Result<(), CliError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if path.file_name().is_none() {
        return Err(CliError::Failed(format!(
            "cannot write {flag} {}: not a file name",
            path.display()
        )));
    }
    if path.is_dir() {
        return Err(CliError::Failed(format!(
            "cannot write {flag} {}: it is a folder",
            path.display()
        )));
    }
    if !dir.is_dir() {
        return Err(CliError::Failed(format!(
            "cannot write {flag} {}: folder {} does not exist",
            path.display(),
            dir.display()
        )));
    }
    Ok(())
}

/// The text report's last lines: each file written, `  WHAT: PATH`, those not asked for
/// left out.
pub fn print_written(files: &[(&str, &Option<std::path::PathBuf>)]) {
    for (what, p) in files {
        if let Some(p) = p {
            outln!("  {what}: {}", p.display());
        }
    }
}

/// Write an output file atomically (see [`gearbox::output`]); failure is exit 1.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<(), CliError> {
    gearbox::output::write_atomic(path, bytes).map_err(|e| CliError::Failed(e.to_string()))
}

/// A range `A..B` of a flag (`--range 100..3000`): two finite numbers, `A < B`.
pub fn range(flag: &str, s: &str) -> Result<(f64, f64), CliError> {
    let bad = || {
        CliError::Usage(format!(
            "{flag} expects A..B (two numbers, A < B), got `{s}`"
        ))
    };
    let (a, b) = s.split_once("..").ok_or_else(bad)?;
    let (a, b): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if !(a.is_finite() && b.is_finite() && a < b) {
        return Err(bad());
    }
    Ok((a, b))
}

/// The index of input `name` of `M`, or the first input when `None`.
pub fn input_index<M: Model<N>, const N: usize>(
    flag: &str,
    name: Option<&str>,
) -> Result<usize, CliError> {
    match name {
        None if M::INPUTS.is_empty() => Err(CliError::Usage(format!(
            "model `{}` has no input to drive it",
            M::TRAIN
        ))),
        None => Ok(0),
        Some(n) => M::INPUTS.iter().position(|i| *i == n).ok_or_else(|| {
            CliError::Usage(format!(
                "{flag} {n}: model `{}` has no input `{n}`{} (inputs: {})",
                M::TRAIN,
                gearbox::catalog::hint(n, M::INPUTS),
                M::INPUTS.join(", ")
            ))
        }),
    }
}

/// A speed range `A..B` in rpm (see [`range`]) with `A > 0`.
pub fn rpm_range(flag: &str, s: &str) -> Result<(f64, f64), CliError> {
    let (lo, hi) = range(flag, s)?;
    if lo <= 0.0 {
        return Err(CliError::Usage(format!(
            "{flag} {s}: speeds must be positive (rpm)"
        )));
    }
    Ok((lo, hi))
}

/// A count flag within `lo ..= hi`, else a usage error naming what it counts.
pub fn bounded(
    flag: &str,
    v: usize,
    (lo, hi): (usize, usize),
    what: &str,
) -> Result<usize, CliError> {
    if (lo..=hi).contains(&v) {
        Ok(v)
    } else {
        Err(CliError::Usage(format!(
            "{flag} {v}: give {lo} to {hi} {what}"
        )))
    }
}

/// A number for the JSON: `null` where it is not finite (an undetermined parameter's
/// standard error, a repeated mode's derivatives).
pub fn json_num(v: f64) -> serde_json::Value {
    if v.is_finite() {
        serde_json::json!(v)
    } else {
        serde_json::Value::Null
    }
}

/// The parameter indices of a list flag (`--params a,b`, `--sensitivity a,b`), each named
/// once.
pub fn param_indices<M: Model<N>, const N: usize>(
    flag: &str,
    names: &[String],
) -> Result<Vec<usize>, CliError> {
    use gearbox::ParamSet;
    let mut out = Vec::with_capacity(names.len());
    for n in names {
        let j =
            M::Params::index_of(n.trim()).map_err(|e| CliError::Usage(format!("{flag}: {e}")))?;
        if out.contains(&j) {
            return Err(CliError::Usage(format!(
                "{flag}: `{}` is given twice",
                n.trim()
            )));
        }
        out.push(j);
    }
    Ok(out)
}
