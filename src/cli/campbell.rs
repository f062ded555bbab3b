//! `gearbox campbell MODEL --speed-of BODY --range A..B`: the Campbell diagram, natural
//! frequencies against the speed of a body (rpm), with the excitation lines of every shaft
//! order and every mesh order (harmonics 1–3) and their crossings, the critical speeds.
//!
//! **Frequencies.** The undamped natural frequencies of the structure (constant in speed)
//! and, at each of `--points` speeds, the damped frequencies `Im p/2π` of the linearisation
//! at the operating point: the equilibrium with BODY at that speed, solved for the drive
//! input (`--drive`, default the first input; the others from `--input NAME=VALUE`, default
//! 0). A model with no steady operating point at some speed (one with mesh-phase states,
//! whose phase never stands still) has no damped frequencies there; the undamped ones and the
//! crossings are still given. The range may start at 0 rpm: the operating point there is the
//! rest state, its modes still exist, and the order lines start at the origin.
//!
//! **Mode.** A train with clutches, brakes or freewheels is analysed in one mode: each
//! operating point's mode is found by the mode logic, with the phases `--mode
//! ELEMENT=PHASE` fixes; the diagram's mode is the first point's, and its undamped
//! frequencies, orders and damped frequencies all come from it (a stuck clutch joins its
//! bodies into one constraint block, as a rigid mesh does). A speed whose point is in
//! another mode is listed among the failed ones. `--guess NAME=VALUE` starts Newton at the
//! first speed from a state (scaled to the speed).
//!
//! **Orders.** Per revolution of BODY: every shaft speed ratio (bodies turning at the same
//! ratio are one order, `shaft(a, b)`), and for every mesh or planetary set with `teeth` the
//! tooth-passing order `z·|Ω_gear − Ω_housing|/Ω_BODY` (`mesh(NAME)`).
//!
//! **Crossings.** `crossings[]{excitation, harmonic, mode_hz, speed_rpm, mode, order}`: the
//! undamped mode of frequency f meets harmonic h of order o at `n = 60·f/(h·o)` rpm exactly
//! (kept within the range); `damped_crossings[]` the same for the damped frequencies,
//! interpolated between grid points.
//!
//! **Output.** Text tables; `--json` with `model, variant, speed_of, range, mode{ELEMENT:
//! PHASE}, mode_text, rpm[], undamped_hz[], excitations[]{name, kind, order},
//! points[]{rpm, drive, damped_hz[], zeta[]}, failed[]{rpm, error}, crossings[],
//! damped_crossings[]`; `--csv FILE` one row per speed (rpm, drive, damped frequencies);
//! `--svg FILE` the diagram.

use std::path::PathBuf;

use serde_json::json;

use super::common::{self, ModelArgs, check_writable, write_file};
use super::point::{self, PointArgs};
use super::{CliError, print_json};
use gearbox::plot::{LINE_CHART_SIZE, LineChart, Marker, Series, line_chart};
use gearbox::{
    Campbell, CampbellOptions, Catalog, ExcitationKind, ModeRequest, Model, ParamSet,
    VariantVisitor,
};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Exit codes: 2 for a usage error (unknown body or input, a bad range, --points < 2); \
1 when the structure has no elastic mode or the orders cannot be found."
)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The body whose speed is the abscissa (see `gearbox equations MODEL`).
    #[arg(long = "speed-of", value_name = "BODY")]
    pub speed_of: String,
    /// Speed range `A..B` in rpm, `0 ≤ A < B`.
    #[arg(long, value_name = "A..B")]
    pub range: String,
    /// Number of operating points over the range (linearised for the damped frequencies).
    #[arg(long, default_value_t = 61)]
    pub points: usize,
    /// Harmonics of each order (1 ..= H).
    #[arg(long, default_value_t = 3)]
    pub harmonics: usize,
    /// The input solved for at each operating point (default: the first input).
    #[arg(long, value_name = "INPUT")]
    pub drive: Option<String>,
    /// Write the operating points to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the Campbell diagram to this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    #[command(flatten)]
    pub point: PointArgs,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// A speed range `A..B` in rpm (see [`common::range`]) with `A ≥ 0`: a Campbell diagram
/// may start at rest.
fn speed_range(flag: &str, s: &str) -> Result<(f64, f64), CliError> {
    let (lo, hi) = common::range(flag, s)?;
    if lo < 0.0 {
        return Err(CliError::Usage(format!(
            "{flag} {s}: speeds must be ≥ 0 (rpm)"
        )));
    }
    Ok((lo, hi))
}

/// The mode request and the starting guess of `--mode` and `--guess`; the other
/// operating-point flags do not apply (every point is the equilibrium at its speed).
fn mode_and_guess<M: Model<N>, const N: usize>(
    m: &M,
    pv: &[f64],
    a: &PointArgs,
) -> Result<(ModeRequest, Option<nalgebra::SVector<f64, N>>), CliError> {
    let not_here = |flag: &str| {
        CliError::Usage(format!(
            "{flag}: a Campbell diagram's operating points are the equilibria at each speed (only --mode and --guess apply)"
        ))
    };
    if !a.at_state.is_empty() {
        return Err(not_here("--at-state"));
    }
    if a.at_time.is_some() {
        return Err(not_here("--at-time"));
    }
    if a.kind.is_some_and(|k| k != point::Kind::Equilibrium) {
        return Err(not_here("--operating-point"));
    }
    let mode = ModeRequest::parse::<M, N>(&a.mode).map_err(|e| CliError::Usage(e.to_string()))?;
    if a.guess.is_empty() {
        return Ok((mode, None));
    }
    let values = point::named_values("--guess", &a.guess)?;
    let x = gearbox::initial_state_from(m, pv, &nalgebra::SVector::zeros(), &values)
        .map_err(|e| CliError::Usage(format!("--guess: {e}")))?;
    Ok((mode, Some(x)))
}

fn kind(k: ExcitationKind) -> &'static str {
    match k {
        ExcitationKind::Shaft => "shaft",
        ExcitationKind::Mesh => "mesh",
    }
}

/// The palette colours of the order lines, one per distinct order: every colour but the
/// undamped modes' blue (0) and the damped frequencies' grey (7).
const ORDER_COLOURS: [usize; 12] = [1, 2, 3, 4, 5, 6, 8, 9, 10, 11, 12, 13];

/// The diagram as a line chart: undamped frequencies solid, damped ones dashed in grey,
/// each order in its own colour (harmonic 1 solid, 2 and 3 dashed) up to 1.25 × the highest
/// mode, crossings as dots. Frequencies spanning more than a factor 20 (a slow drive mode
/// beside mesh modes) go on a logarithmic axis, from a third of the lowest mode.
pub fn chart(c: &Campbell, title: &str, (lo, hi): (f64, f64), harmonics: usize) -> LineChart {
    let all = || {
        c.undamped_hz
            .iter()
            .chain(c.points.iter().flat_map(|p| p.damped_hz.iter()))
            .copied()
            .filter(|f| *f > 0.0)
    };
    let top = all().fold(0.0f64, f64::max) * 1.25;
    let lowest = all().fold(f64::INFINITY, f64::min);
    let log_y = lowest.is_finite() && top / lowest > 25.0;
    let bottom = if log_y { lowest / 3.0 } else { 0.0 };
    let mut series = Vec::new();
    for (i, f) in c.undamped_hz.iter().enumerate() {
        series.push(
            Series::new(
                if i == 0 { "undamped modes" } else { "" },
                vec![lo, hi],
                vec![*f, *f],
            )
            .colour(0),
        );
    }
    let nd = c
        .points
        .iter()
        .map(|p| p.damped_hz.len())
        .max()
        .unwrap_or(0);
    for k in 0..nd {
        let pts: Vec<(f64, f64)> = c
            .points
            .iter()
            .filter_map(|p| p.damped_hz.get(k).map(|f| (p.rpm, *f)))
            .filter(|p| p.1 > bottom)
            .collect();
        if pts.len() >= 2 {
            series.push(
                Series::new(
                    if k == 0 { "damped (linearised)" } else { "" },
                    pts.iter().map(|p| p.0).collect(),
                    pts.iter().map(|p| p.1).collect(),
                )
                .dashed()
                .colour(7),
            );
        }
    }
    for (k, (order, label)) in order_lines(c).into_iter().enumerate() {
        let colour = ORDER_COLOURS[k % ORDER_COLOURS.len()];
        for h in 1..=harmonics {
            let slope = h as f64 * order / 60.0;
            if slope * lo > top {
                continue;
            }
            // The line from where it enters the axis to where it leaves it, sampled so that it
            // is straight on a linear axis and correct on a logarithmic one.
            let start = lo.max(bottom / slope);
            let end = hi.min(top / slope);
            if start >= end {
                continue;
            }
            let n = if log_y { 48 } else { 2 };
            let xs: Vec<f64> = (0..n)
                .map(|i| start + (end - start) * i as f64 / (n - 1) as f64)
                .collect();
            let ys: Vec<f64> = xs.iter().map(|x| slope * x).collect();
            let label = if h == 1 { label.clone() } else { String::new() };
            let mut s = Series::new(label, xs, ys).colour(colour);
            if h > 1 {
                s = s.dashed();
            }
            series.push(s);
        }
    }
    let mut markers: Vec<Marker> = Vec::new();
    for x in c
        .crossings
        .iter()
        .filter(|x| x.mode_hz <= top && x.mode_hz > bottom)
    {
        let dup = markers.iter().any(|m| {
            (m.x - x.speed_rpm).abs() <= 1e-9 * x.speed_rpm
                && (m.y - x.mode_hz).abs() <= 1e-9 * x.mode_hz
        });
        if !dup {
            markers.push(Marker {
                x: x.speed_rpm,
                y: x.mode_hz,
                label: String::new(),
            });
        }
    }
    LineChart {
        title: if harmonics > 1 {
            format!("{title} (harmonics 2–{harmonics} dashed)")
        } else {
            title.to_string()
        },
        x_label: "Speed (rpm)".into(),
        y_label: "Frequency (Hz)".into(),
        series,
        log_x: false,
        log_y,
        markers,
    }
}

/// The excitation lines of the chart: one per distinct order (excitations of equal order,
/// such as the same mesh on both sides of a symmetric train, draw the same line), labelled
/// `×ORDER` and the excitations' names, the bodies of a long shaft list shortened.
fn order_lines(c: &Campbell) -> Vec<(f64, String)> {
    let mut lines: Vec<(f64, Vec<String>)> = Vec::new();
    for e in &c.excitations {
        let name = short_name(&e.name);
        match lines
            .iter_mut()
            .find(|(o, _)| (o - e.order).abs() <= 1e-9 * e.order.abs())
        {
            Some((_, names)) => names.push(name),
            None => lines.push((e.order, vec![name])),
        }
    }
    lines
        .into_iter()
        .map(|(order, names)| {
            let names = if names.len() > 3 {
                format!("{}, … ({} in all)", names[..2].join(", "), names.len())
            } else {
                names.join(", ")
            };
            (order, format!("×{order:.4} {names}"))
        })
        .collect()
}

/// `shaft(a, b, c, d, e)` as `shaft(a, b, …+3)`: the legend names a shaft order by its
/// first bodies (the JSON and the tables keep every name).
fn short_name(name: &str) -> String {
    let Some(inner) = name
        .strip_prefix("shaft(")
        .and_then(|r| r.strip_suffix(')'))
    else {
        return name.to_string();
    };
    let bodies: Vec<&str> = inner.split(", ").collect();
    if bodies.len() <= 2 {
        return name.to_string();
    }
    format!(
        "shaft({}, {}, …+{})",
        bodies[0],
        bodies[1],
        bodies.len() - 2
    )
}

struct Visit<'a>(&'a Args);

impl VariantVisitor for Visit<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let a = self.0;
        let (lo, hi) = speed_range("--range", &a.range)?;
        common::bounded("--points", a.points, (2, 10_000), "operating points")?;
        common::bounded("--harmonics", a.harmonics, (1, 20), "harmonics")?;
        let p = common::params::<M, N>(&a.model)?;
        let pv = p.values();
        let q = m.quantities(&pv);
        let bodies: Vec<&str> = q
            .iter()
            .filter_map(|(n, _)| n.strip_prefix("speed(").and_then(|r| r.strip_suffix(')')))
            .collect();
        if !bodies.contains(&a.speed_of.as_str()) {
            return Err(CliError::Usage(format!(
                "--speed-of {}: `{}` is not a body of {}{} (bodies: {})",
                a.speed_of,
                a.speed_of,
                M::TRAIN,
                gearbox::catalog::hint(&a.speed_of, &bodies),
                bodies.join(", ")
            )));
        }
        let drive = common::input_index::<M, N>("--drive", a.drive.as_deref())?;
        let mut inputs = vec![0.0; M::INPUTS.len()];
        for s in &a.model.input {
            let (name, value) = s
                .split_once('=')
                .ok_or_else(|| CliError::Usage(format!("--input expects NAME=VALUE, got `{s}`")))?;
            let i = common::input_index::<M, N>("--input", Some(name.trim()))?;
            if i == drive {
                return Err(CliError::Usage(format!(
                    "--input {name}: this input is the drive, solved for at each speed"
                )));
            }
            inputs[i] = value.trim().parse().map_err(|_| {
                CliError::Usage(format!(
                    "--input {s}: a Campbell diagram needs a constant value"
                ))
            })?;
        }
        let (mode, guess) = mode_and_guess(&m, &pv, &a.point)?;
        let rpm = gearbox::sweep_values(lo, hi, a.points, false);
        let opts = CampbellOptions {
            rpm: rpm.clone(),
            harmonics: a.harmonics,
            drive,
            inputs,
            mode,
            guess: guess.map(|x| x.as_slice().to_vec()).unwrap_or_default(),
        };
        let c = gearbox::campbell(&m, &pv, &a.speed_of, &opts)
            .map_err(|e| CliError::Failed(format!("{} / {}: {e}", M::TRAIN, M::VARIANT)))?;
        let mode_text = (!M::SWITCHES.is_empty()).then(|| gearbox::describe_mode::<M, N>(&c.mode));
        for f in [&a.csv, &a.svg].into_iter().flatten() {
            check_writable("--csv/--svg", f)?;
        }
        if let Some(path) = &a.svg {
            let title = format!(
                "{} ({}): Campbell diagram, speed of {}",
                M::TRAIN,
                M::VARIANT,
                a.speed_of
            );
            let (w, h) = LINE_CHART_SIZE;
            let svg = line_chart(&chart(&c, &title, (lo, hi), a.harmonics), w, h)
                .map_err(|e| CliError::Failed(format!("cannot draw the Campbell diagram: {e}")))?;
            write_file(path, svg.as_bytes())?;
        }
        if let Some(path) = &a.csv {
            let nd = c
                .points
                .iter()
                .map(|p| p.damped_hz.len())
                .max()
                .unwrap_or(0);
            let mut w = csv::Writer::from_writer(Vec::new());
            let mut head = vec![
                "speed [rpm]".to_string(),
                format!("{} [-]", M::INPUTS[drive]),
            ];
            head.extend((1..=nd).map(|k| format!("damped_{k} [Hz]")));
            head.extend((1..=nd).map(|k| format!("zeta_{k} [-]")));
            let row_err = |e: csv::Error| CliError::Failed(format!("cannot write CSV: {e}"));
            w.write_record(&head).map_err(row_err)?;
            for pt in &c.points {
                let mut row = vec![pt.rpm.to_string(), pt.drive.to_string()];
                row.extend(
                    (0..nd).map(|k| pt.damped_hz.get(k).map_or(String::new(), |v| v.to_string())),
                );
                row.extend(
                    (0..nd).map(|k| pt.zeta.get(k).map_or(String::new(), |v| v.to_string())),
                );
                w.write_record(&row).map_err(row_err)?;
            }
            let bytes = w
                .into_inner()
                .map_err(|e| CliError::Failed(format!("cannot write CSV: {e}")))?;
            write_file(path, &bytes)?;
        }
        if a.json {
            return print_json(&json!({
                "model": M::TRAIN,
                "variant": M::VARIANT,
                "speed_of": a.speed_of,
                "range": [lo, hi],
                "mode": point::mode_json::<M, N>(&c.mode),
                "mode_text": mode_text,
                "drive": M::INPUTS[drive],
                "rpm": rpm,
                "undamped_hz": c.undamped_hz,
                "excitations": c.excitations.iter().map(|e| json!({
                    "name": e.name, "kind": kind(e.kind), "order": e.order,
                })).collect::<Vec<_>>(),
                "points": c.points.iter().map(|p| json!({
                    "rpm": p.rpm, "drive": p.drive, "damped_hz": p.damped_hz, "zeta": p.zeta,
                })).collect::<Vec<_>>(),
                "failed": c.failed.iter().map(|(r, e)| json!({"rpm": r, "error": e})).collect::<Vec<_>>(),
                "crossings": c.crossings,
                "damped_crossings": c.damped_crossings,
            }));
        }
        outln!(
            "{} / {}: Campbell diagram against the speed of {} ({lo}–{hi} rpm, {} points)",
            M::TRAIN,
            M::VARIANT,
            a.speed_of,
            a.points
        );
        if let Some(t) = &mode_text {
            outln!("mode: {t}");
        }
        outln!("undamped natural frequencies (Hz):");
        for (i, f) in c.undamped_hz.iter().enumerate() {
            outln!("  mode {:>2}  {f:>12.4}", i + 1);
        }
        outln!("orders per revolution of {}:", a.speed_of);
        for e in &c.excitations {
            outln!("  {:<5} {:<36} {:>12.6}", kind(e.kind), e.name, e.order);
        }
        if !c.failed.is_empty() {
            outln!(
                "no operating point at {} of {} speeds (first: {} rpm: {})",
                c.failed.len(),
                a.points,
                c.failed[0].0,
                c.failed[0].1
            );
        }
        outln!("critical speeds (undamped mode × harmonic of an order, within the range):");
        if c.crossings.is_empty() {
            outln!("  none");
        }
        for x in &c.crossings {
            outln!(
                "  {:>12.2} rpm  mode {:>2} ({:>10.4} Hz) × {} {}",
                x.speed_rpm,
                x.mode + 1,
                x.mode_hz,
                x.harmonic,
                x.excitation
            );
        }
        common::print_written(&[("table", &a.csv), ("diagram", &a.svg)]);
        Ok(())
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    catalog.visit(&a.model.model, a.model.variant.as_deref(), Visit(&a))?
}
