//! `gearbox sweep MODEL --param NAME --from A --to B --points N`: a parameter study. At each
//! value of the parameter: the equilibrium at the operating point, the linearisation there,
//! the damped modes from its poles and the undamped natural frequencies of the structure.
//!
//! **Values.** `N ≥ 2` values from `A` to `B` inclusive (the ends exactly), equally spaced,
//! or logarithmically spaced with `--log` (then `A, B > 0`). `A > B` sweeps downwards.
//! Every value is validated against the model before anything is computed: a value the model
//! rejects (an inertia of 0, a negative damping) is exit 2 naming the parameter and the value.
//! The swept parameter must not also be given with `--set`.
//!
//! **Operating point.** The first input is `--at` (default 1.0, the report's operating torque
//! Tm_eq = 1 N·m), other inputs from `--input` (default 0). The sweep itself is
//! [`gearbox::parameter_sweep`]: the equilibrium of the first value starts Newton from rest
//! (all states 0); each later one starts from the previous value's equilibrium
//! (continuation), and only if that fails once more from rest.
//!
//! **Threads.** `--threads T` (default: all cores) cuts the values into T contiguous chunks,
//! one per thread ([`gearbox::parameter_sweep_parallel`]); each chunk is a sweep of its own,
//! its first value from rest, continuation within it. The points are those of the serial
//! sweep (`--threads 1`) up to Newton's tolerance (relative 1e-12 in the equilibria; the
//! `iterations` of a chunk's first point can differ); a model with several equilibria at a
//! value may land on another one at a chunk's start, where `--threads 1` is the reference.
//!
//! **Modes.** `modes[]` are the damped modes from the poles of the linearisation (eigenvalues
//! of A): one entry per conjugate pair (its `Im > 0` member) and per real pole, in increasing
//! ωn, with `wn = |p|`, `zeta = −Re p/|p|` (MATLAB's `damp`), `re`, `im` and `oscillatory`.
//! `undamped[]` are the non-rigid undamped natural frequencies (rad/s) of the model's
//! structure (`undamped_modes`), in increasing order: `undamped[i]` is the (i+1)-th lowest at
//! that value, not a mode tracked through crossings.
//!
//! **A point that fails.** If the equilibrium, the linearisation or the modal analysis fails
//! at some value, the whole command fails (exit 1) with one line naming the point and the
//! value, prints nothing on stdout and writes no file: a sweep's table and chart are only
//! meaningful complete, and continuation past a failed point has no starting guess.
//!
//! **Output.** Text: one row per value. `--json`: `model, variant, param, unit, input, at,
//! scale ("linear" | "log"), from, to, state_names, state_units, points[]{value, equilibrium
//! (the state vector), iterations, modes[]{re, im, wn, zeta, wd, period, oscillatory},
//! undamped[]}` (the points are [`gearbox::SweepPoint`] serialized).
//! `--csv FILE`: a header row with units (`k_mesh [N/m],speed(input) [rad/s],…,undamped_1
//! [rad/s],…,wn_1 [rad/s],zeta_1 [-],…`) and one row per value; a cell is empty where a
//! point has fewer modes than the most at any point. `--svg FILE`: the undamped frequencies
//! against the parameter (one solid series per index, logarithmic x with `--log`) and, dashed,
//! ωn of the oscillatory damped pairs (the i-th pair by increasing ωn, where it exists).
//! Files are written atomically after the sweep (their folders are checked first), so an
//! unwritable path is exit 1 with one line and leaves no partial file.
//!
//! **Progress.** When the sweep has run for a second, a bar `[#####     ] 12/41` is drawn on
//! stderr (and erased at the end), unless stderr is not a terminal or `--json` is given.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::{Duration, Instant};

use serde_json::json;

use super::common::{self, ModelArgs, check_writable, write_file};
use super::{CliError, print_json};
use gearbox::Catalog;
use gearbox::plot::{LINE_CHART_SIZE, LineChart, Series, line_chart};
use gearbox::{Model, ParamSet, SweepPoint, VariantVisitor};

/// Largest sweep accepted.
const MAX_POINTS: usize = 100_000;
/// Most threads accepted.
const MAX_THREADS: usize = 1024;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Each point: equilibrium at --at (Newton from the previous point's equilibrium), \
linearisation, damped modes from the poles (one per pair or real pole, by increasing wn) and the undamped \
natural frequencies of the non-rigid modes.\n\
Exit codes: 2 for a usage error (unknown parameter, --points < 2, --log with a bound <= 0, a value the model \
rejects); 1 when a point's equilibrium or linearisation fails (the value is named; nothing is printed or \
written) or a --csv/--svg file cannot be written (no partial file is left)."
)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Parameter to sweep (see `gearbox models`).
    #[arg(long)]
    pub param: String,
    /// First value.
    #[arg(long, allow_hyphen_values = true)]
    pub from: f64,
    /// Last value.
    #[arg(long, allow_hyphen_values = true)]
    pub to: f64,
    /// Number of values, at least 2 (the ends included).
    #[arg(long)]
    pub points: usize,
    /// Logarithmic spacing (needs positive ends).
    #[arg(long)]
    pub log: bool,
    /// Operating value of the first input (N·m for a torque; the report's Tm_eq = 1).
    #[arg(long, allow_hyphen_values = true, default_value_t = 1.0)]
    pub at: f64,
    /// A switching element's phase at every point, `ELEMENT=PHASE` (repeatable; the others
    /// in the phase each equilibrium is in).
    #[arg(long = "mode", value_name = "ELEMENT=PHASE")]
    pub mode: Vec<String>,
    /// Write the table to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the frequencies-against-parameter chart to this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Threads (default: all cores): the values in contiguous chunks, one per thread, with
    /// continuation inside each chunk.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Machine-readable output (and no progress bar).
    #[arg(long)]
    pub json: bool,
}

/// The swept values (validated range).
fn sweep_values(a: &Args) -> Result<Vec<f64>, CliError> {
    for (flag, v) in [("--from", a.from), ("--to", a.to), ("--at", a.at)] {
        if !v.is_finite() {
            return Err(CliError::Usage(format!(
                "{flag} {} is not a finite number",
                short(v)
            )));
        }
    }
    let n = a.points;
    if !(2..=MAX_POINTS).contains(&n) {
        return Err(CliError::Usage(format!(
            "--points {n}: a sweep needs 2 to {MAX_POINTS} values"
        )));
    }
    if a.from == a.to {
        return Err(CliError::Usage(format!(
            "--from and --to are both {}: the range is empty",
            short(a.from)
        )));
    }
    if a.log && (a.from <= 0.0 || a.to <= 0.0) {
        let (flag, v) = if a.from <= 0.0 {
            ("--from", a.from)
        } else {
            ("--to", a.to)
        };
        return Err(CliError::Usage(format!(
            "--log needs positive ends, but {flag} is {}",
            short(v)
        )));
    }
    Ok(gearbox::sweep_values(a.from, a.to, n, a.log))
}

/// The `[#####     ] 12/41` text of the progress bar.
fn bar(done: usize, total: usize, width: usize) -> String {
    let filled = (done * width)
        .checked_div(total)
        .unwrap_or(width)
        .min(width);
    format!(
        "[{}{}] {done}/{total}",
        "#".repeat(filled),
        " ".repeat(width - filled)
    )
}

/// A progress bar on stderr, drawn only once the sweep has run for a second.
struct Progress {
    enabled: bool,
    start: Instant,
    last: Option<Instant>,
    total: usize,
}

impl Progress {
    fn new(total: usize, enabled: bool) -> Self {
        Self {
            enabled,
            start: Instant::now(),
            last: None,
            total,
        }
    }

    fn tick(&mut self, done: usize) {
        if !self.enabled {
            return;
        }
        let now = Instant::now();
        if now - self.start < Duration::from_secs(1) {
            return;
        }
        if let Some(t) = self.last
            && now - t < Duration::from_millis(100)
            && done < self.total
        {
            return;
        }
        self.last = Some(now);
        let mut e = std::io::stderr().lock();
        let _ = write!(e, "\r{}", bar(done, self.total, 30));
        let _ = e.flush();
    }

    /// Erase the bar, if drawn.
    fn finish(&mut self) {
        if self.last.take().is_some() {
            let mut e = std::io::stderr().lock();
            let _ = write!(
                e,
                "\r{}\r",
                " ".repeat(34 + 2 * self.total.to_string().len())
            );
            let _ = e.flush();
        }
    }
}

/// `v` for CSV cells and messages: the shortest representation that reads back exactly, in
/// scientific notation when very small or very large.
fn short(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn unit_or_dash(u: &str) -> &str {
    if u.is_empty() { "-" } else { u }
}

/// Consecutive runs of present values: `(x, y)` segments.
fn segments(xs: &[f64], ys: &[Option<f64>]) -> Vec<(Vec<f64>, Vec<f64>)> {
    let mut out: Vec<(Vec<f64>, Vec<f64>)> = vec![];
    let mut open = false;
    for (&x, y) in xs.iter().zip(ys) {
        match y {
            Some(y) => {
                if !open {
                    out.push((vec![], vec![]));
                    open = true;
                }
                let s = out.last_mut().expect("a segment is open");
                s.0.push(x);
                s.1.push(*y);
            }
            None => open = false,
        }
    }
    out
}

struct Visit<'a>(&'a Args);

impl Visit<'_> {
    fn csv<M: Model<N>, const N: usize>(
        &self,
        unit: &str,
        pts: &[SweepPoint<N>],
    ) -> Result<Vec<u8>, CliError> {
        let a = self.0;
        let nu = pts.iter().map(|p| p.undamped.len()).max().unwrap_or(0);
        let nm = pts.iter().map(|p| p.modes.len()).max().unwrap_or(0);
        let mut header = vec![format!("{} [{}]", a.param, unit_or_dash(unit))];
        header.extend(
            M::STATES
                .iter()
                .zip(M::STATE_UNITS.iter())
                .map(|(s, u)| format!("{s} [{}]", unit_or_dash(u))),
        );
        header.extend((1..=nu).map(|i| format!("undamped_{i} [rad/s]")));
        for i in 1..=nm {
            header.push(format!("wn_{i} [rad/s]"));
            header.push(format!("zeta_{i} [-]"));
        }
        let bad = |e: csv::Error| CliError::Failed(format!("cannot format the CSV table: {e}"));
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&header).map_err(bad)?;
        for p in pts {
            let mut row = vec![short(p.value)];
            row.extend(p.x.iter().map(|&v| short(v)));
            row.extend((0..nu).map(|i| p.undamped.get(i).map_or(String::new(), |&v| short(v))));
            for i in 0..nm {
                match p.modes.get(i) {
                    Some(m) => {
                        row.push(short(m.wn));
                        row.push(short(m.zeta));
                    }
                    None => row.extend([String::new(), String::new()]),
                }
            }
            w.write_record(&row).map_err(bad)?;
        }
        w.into_inner()
            .map_err(|e| CliError::Failed(format!("cannot format the CSV table: {e}")))
    }

    fn svg<M: Model<N>, const N: usize>(
        &self,
        unit: &str,
        pts: &[SweepPoint<N>],
    ) -> Result<String, CliError> {
        let a = self.0;
        let xs: Vec<f64> = pts.iter().map(|p| p.value).collect();
        let mut series = vec![];
        let nu = pts.iter().map(|p| p.undamped.len()).max().unwrap_or(0);
        for i in 0..nu {
            let ys: Vec<Option<f64>> = pts.iter().map(|p| p.undamped.get(i).copied()).collect();
            for (k, (x, y)) in segments(&xs, &ys).into_iter().enumerate() {
                let label = if k == 0 {
                    format!("undamped mode {}", i + 1)
                } else {
                    String::new()
                };
                series.push(Series::new(label, x, y).colour(i));
            }
        }
        let pairs = |p: &SweepPoint<N>| -> Vec<f64> {
            p.modes
                .iter()
                .filter(|m| m.oscillatory)
                .map(|m| m.wn)
                .collect()
        };
        let np = pts.iter().map(|p| pairs(p).len()).max().unwrap_or(0);
        for i in 0..np {
            let ys: Vec<Option<f64>> = pts.iter().map(|p| pairs(p).get(i).copied()).collect();
            for (k, (x, y)) in segments(&xs, &ys).into_iter().enumerate() {
                let label = if k == 0 {
                    format!("damped ωn, pair {}", i + 1)
                } else {
                    String::new()
                };
                series.push(Series::new(label, x, y).dashed().colour(nu + i));
            }
        }
        if series.is_empty() {
            return Err(CliError::Failed(format!(
                "{} / {}: no natural frequency to plot",
                M::TRAIN,
                M::VARIANT
            )));
        }
        let input = M::INPUTS.first().copied().unwrap_or("input");
        // Frequencies spanning decades (a mesh mode rising as √k over slow rigid modes) read
        // on a logarithmic axis, where √k is a straight line and the slow modes stay visible.
        let log_y = series.iter().all(|s| s.y.iter().all(|v| *v > 0.0));
        let chart = LineChart {
            title: format!(
                "{} ({}): natural frequencies against {}, {input} = {}",
                M::TRAIN,
                M::VARIANT,
                a.param,
                a.at
            ),
            x_label: if unit.is_empty() {
                a.param.clone()
            } else {
                format!("{} ({unit})", a.param)
            },
            y_label: "Natural frequency (rad/s)".into(),
            series,
            log_x: a.log,
            log_y,
            markers: vec![],
        };
        let (w, h) = LINE_CHART_SIZE;
        line_chart(&chart, w, h)
            .map_err(|e| CliError::Failed(format!("cannot draw the sweep chart: {e}")))
    }
}

impl VariantVisitor for Visit<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let a = self.0;
        let pi =
            M::Params::index_of(&a.param).map_err(|e| CliError::Usage(format!("--param: {e}")))?;
        let info = M::Params::INFO[pi];
        let values = sweep_values(a)?;
        if a.model
            .set
            .iter()
            .any(|s| s.split_once('=').is_some_and(|(n, _)| n.trim() == a.param))
        {
            return Err(CliError::Usage(format!(
                "`{}` is swept by --param: do not also --set it",
                a.param
            )));
        }
        let base = common::params::<M, N>(&a.model)?;
        let u = common::inputs::<M, N>(&a.model, a.at, "--at")?;
        common::output(&m, None)?;
        // Every value is checked before anything is computed (by the sweep, first).
        for &v in &values {
            let mut p = base.clone();
            p.set(&a.param, v)
                .and_then(|()| p.validate())
                .map_err(|e| {
                    CliError::Usage(format!("sweep of `{}`: a value is rejected: {e}", a.param))
                })?;
        }
        for (flag, p) in [("--csv", &a.csv), ("--svg", &a.svg)] {
            if let Some(p) = p {
                check_writable(flag, p)?;
            }
        }

        let threads = match a.threads {
            Some(t) => common::bounded("--threads", t, (1, MAX_THREADS), "threads")?,
            None => gearbox::parallel::available_threads(),
        };
        let n = values.len();
        let progress = Mutex::new(Progress::new(n, !a.json && std::io::stderr().is_terminal()));
        let mode = gearbox::ModeRequest::parse::<M, N>(&a.mode)
            .map_err(|e| CliError::Usage(e.to_string()))?;
        let result = gearbox::parameter_sweep_parallel_in(
            &m,
            &base,
            &a.param,
            &values,
            &u,
            &mode,
            threads,
            |i| {
                if let Ok(mut p) = progress.lock() {
                    p.tick(i);
                }
            },
        );
        if let Ok(mut p) = progress.lock() {
            p.finish();
        }
        let pts: Vec<SweepPoint<N>> = result.map_err(|e| match e {
            gearbox::SweepError::Param(e) => {
                CliError::Usage(format!("sweep of `{}`: a value is rejected: {e}", a.param))
            }
            gearbox::SweepError::Point {
                index,
                total,
                param,
                value,
                source,
            } => CliError::Failed(format!(
                "{} / {}: sweep point {}/{total}, {param} = {}: {source}",
                M::TRAIN,
                M::VARIANT,
                index + 1,
                short(value)
            )),
        })?;

        if let Some(path) = &a.csv {
            let bytes = self.csv::<M, N>(info.unit, &pts)?;
            write_file(path, &bytes)?;
        }
        if let Some(path) = &a.svg {
            let svg = self.svg::<M, N>(info.unit, &pts)?;
            write_file(path, svg.as_bytes())?;
        }

        let input = M::INPUTS.first().copied().unwrap_or("");
        if a.json {
            return print_json(&json!({
                "model": M::TRAIN, "variant": M::VARIANT,
                "param": a.param, "unit": info.unit,
                "input": input, "at": a.at, "u": u,
                "scale": if a.log { "log" } else { "linear" },
                "from": a.from, "to": a.to,
                "state_names": M::STATES.as_slice(), "state_units": M::STATE_UNITS.as_slice(),
                "points": pts,
                "mode": pts.first().map(|p| &p.mode),
                "csv": a.csv.as_ref().map(|p| p.display().to_string()),
                "svg": a.svg.as_ref().map(|p| p.display().to_string()),
            }));
        }

        outln!(
            "{} / {}: sweep of {} [{}] from {} to {}, {n} values ({}), {input} = {}",
            M::TRAIN,
            M::VARIANT,
            a.param,
            unit_or_dash(info.unit),
            short(a.from),
            short(a.to),
            if a.log { "logarithmic" } else { "linear" },
            short(a.at)
        );
        outln!(
            "  {:>12}  {:<32}  damped modes: wn [rad/s] (zeta)",
            a.param,
            "undamped [rad/s]"
        );
        for p in &pts {
            let und = p
                .undamped
                .iter()
                .map(|w| format!("{w:.6}"))
                .collect::<Vec<_>>()
                .join(" ");
            let md = p
                .modes
                .iter()
                .map(|d| format!("{:.4} ({:.4})", d.wn, d.zeta))
                .collect::<Vec<_>>()
                .join("  ");
            outln!("  {:>12.5e}  {und:<32}  {md}", p.value);
        }
        common::print_written(&[("table", &a.csv), ("chart", &a.svg)]);
        Ok(())
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model.model, a.model.variant.as_deref(), Visit(&a))?
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn progress_bar_text() {
        assert_eq!(bar(0, 41, 10), "[          ] 0/41");
        assert_eq!(bar(12, 41, 10), "[##        ] 12/41");
        assert_eq!(bar(41, 41, 10), "[##########] 41/41");
    }

    #[test]
    fn csv_cells_read_back_exactly() {
        assert_eq!(short(100000.0), "100000");
        assert_eq!(short(7.730861855713796e-6), "7.730861855713796e-6");
        assert_eq!(short(1e20), "1e20");
        for v in [0.1 + 0.2, -3.3877610578515367, 1e-300, 6.02e23, 0.0] {
            assert_eq!(short(v).parse::<f64>().unwrap(), v);
        }
    }

    #[test]
    fn segments_split_at_gaps() {
        let s = segments(
            &[1.0, 2.0, 3.0, 4.0],
            &[Some(1.0), None, Some(3.0), Some(4.0)],
        );
        assert_eq!(
            s,
            vec![(vec![1.0], vec![1.0]), (vec![3.0, 4.0], vec![3.0, 4.0])]
        );
    }
}
