//! `gearbox dte MODEL --mesh NAME --speeds A..B`: the dynamic transmission error of an
//! excited mesh against its mean speed, by shooting for the periodic orbit at each speed
//! with continuation ([`gearbox::dte_sweep`]).
//!
//! **The mesh.** It must be excited (a `variation` or `error` law of its phase) with its
//! phase at an imposed mean speed, `phase: speed(PARAM)`: the sweep sets PARAM to each
//! speed (`--speeds` in rpm of the mesh's first gear). Without `--variant`, the first
//! variant in which the mesh is excited is taken.
//!
//! **Load.** The inputs are constant: the first from `--at` (e.g. the pinion torque, N·m),
//! others from `--input NAME=VALUE`.
//!
//! **Per speed.** The mesh frequency z·Ω̄/2π, the DTE's mean, first-harmonic amplitude
//! (also harmonics 2 and 3) and peak-to-peak over one mesh period, the largest Floquet
//! multiplier and the verdict (unstable: inside a parametric instability band), and, where
//! the model has an output `torque(MESH)`, the smallest contact force (negative: the teeth
//! separate, which the linear mesh law does not model: flagged).
//!
//! **Output.** A table; `--json` with `model, variant, mesh, teeth, speed_param, at,
//! points[]{rpm, speed, mesh_hz, mean, amplitude, harmonics[3], peak_to_peak,
//! max_multiplier, multipliers[]{re, im, abs}, stability, stable, min_force, separation,
//! iterations}, failed[]{rpm, error}, unstable_bands[]{from_hz, to_hz}`; `--csv FILE`
//! (with the multipliers' moduli in its last column); `--svg FILE` the curves against the
//! mesh frequency (µm), unstable points marked.
//!
//! **Verdict.** `multipliers` are the orbit's nontrivial Floquet multipliers (the `N − 1` of
//! the Poincaré map on the mesh phase, the trivial 1 along the flow removed), largest
//! first; `stability` is `stable` when all lie inside the unit circle by more than the
//! verdict's tolerance (1e-6), `unstable` when one lies outside by more, else `marginal`
//! (a multiplier on the circle: a free rotation, a band's edge). `stable` is `true` exactly
//! when `stability` is `stable`, the same verdict as `gearbox periodic`'s.

use std::path::PathBuf;

use serde_json::json;

use super::common::{self, ModelArgs, check_writable, write_file};
use super::{CliError, print_json};
use gearbox::plot::{LINE_CHART_SIZE, LineChart, Marker, Series, line_chart};
use gearbox::{Catalog, DteOptions, DtePoint, Model, ParamSet, Stability, VariantVisitor};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Exit codes: 2 for a usage error (unknown mesh, a mesh without an imposed-speed phase, a bad range); \
1 when no speed has a periodic orbit or a file cannot be written."
)]
pub struct Args {
    #[command(flatten)]
    pub model: ModelArgs,
    /// The excited mesh.
    #[arg(long)]
    pub mesh: String,
    /// Mean speed range `A..B` of the mesh's first gear (rpm).
    #[arg(long, value_name = "A..B")]
    pub speeds: String,
    /// Number of speeds (equally spaced, ends included).
    #[arg(long, default_value_t = 81)]
    pub points: usize,
    /// Value of the first input (the load, e.g. the pinion torque in N·m).
    #[arg(long, allow_hyphen_values = true)]
    pub at: Option<f64>,
    /// Samples per mesh period for the harmonics and extrema.
    #[arg(long, default_value_t = 256)]
    pub samples: usize,
    /// Write the table to this CSV file.
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Write the DTE curves to this SVG file.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// Runs of consecutive unstable points as mesh-frequency bands (Hz).
fn bands(points: &[(f64, DtePoint)]) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut open: Option<(f64, f64)> = None;
    for (_, p) in points {
        if p.stability == Stability::Unstable {
            open = Some(match open {
                Some((a, _)) => (a, p.mesh_hz),
                None => (p.mesh_hz, p.mesh_hz),
            });
        } else if let Some(b) = open.take() {
            out.push(b);
        }
    }
    out.extend(open);
    out
}

struct Visit<'a>(&'a Args);

impl VariantVisitor for Visit<'_> {
    type Output = Result<(), CliError>;
    fn visit<M: Model<N>, const N: usize>(self, m: M) -> Self::Output {
        let a = self.0;
        let (lo, hi) = common::rpm_range("--speeds", &a.speeds)?;
        common::bounded("--points", a.points, (2, 10_000), "speeds")?;
        common::bounded("--samples", a.samples, (16, 65_536), "samples per period")?;
        let p = common::params::<M, N>(&a.model)?;
        let pv = p.values();
        let meshes = m.meshes(&pv);
        let names: Vec<&str> = meshes.iter().map(|t| t.name).collect();
        let Some(mesh) = meshes.iter().find(|t| t.name == a.mesh) else {
            return Err(CliError::Usage(format!(
                "--mesh {}: {} has no toothed mesh `{}`{} (toothed meshes: {})",
                a.mesh,
                M::TRAIN,
                a.mesh,
                gearbox::catalog::hint(&a.mesh, &names),
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            )));
        };
        let Some(phase_state) = mesh.phase_state else {
            return Err(CliError::Usage(format!(
                "--mesh {}: the mesh is not excited in variant `{}` (declare a `variation` or `error` law of its phase)",
                a.mesh,
                M::VARIANT
            )));
        };
        let Some(speed_name) = mesh.imposed_speed else {
            return Err(CliError::Usage(format!(
                "--mesh {}: its phase follows the gear's angle; `dte` sweeps an imposed mean speed, declared `phase: speed(PARAM)`",
                a.mesh
            )));
        };
        let speed_param = <M::Params as ParamSet>::INFO
            .iter()
            .position(|i| i.name == speed_name)
            .ok_or_else(|| CliError::Failed(format!("no parameter `{speed_name}`")))?;
        if a.model
            .set
            .iter()
            .any(|s| s.split('=').next().map(str::trim) == Some(speed_name))
        {
            return Err(CliError::Usage(format!(
                "--set {speed_name}: the imposed mean speed is what `dte` sweeps"
            )));
        }
        let u = common::operating_point::<M, N>(&a.model, a.at, "--at")?;
        let deflection_name = format!("deflection({})", a.mesh);
        let q = m.quantities(&pv);
        let deflection = q
            .iter()
            .find(|(n, _)| *n == deflection_name)
            .map(|(_, r)| r.clone())
            .ok_or_else(|| CliError::Failed(format!("{} has no {deflection_name}", M::VARIANT)))?;
        let force_line = format!("= torque({})", a.mesh);
        let force_output = m
            .equations()
            .outputs
            .iter()
            .position(|l| l.ends_with(&force_line) && l.split(" = ").count() == 2);
        let rpm = gearbox::sweep_values(lo, hi, a.points, false);
        let speeds: Vec<f64> = rpm
            .iter()
            .map(|r| r * std::f64::consts::TAU / 60.0)
            .collect();
        let opts = DteOptions {
            samples: a.samples,
            ..DteOptions::default()
        };
        let res = gearbox::dte_sweep(
            &m,
            &pv,
            &u,
            mesh.teeth,
            phase_state,
            speed_param,
            &deflection,
            force_output,
            &speeds,
            &opts,
        );
        let mut good: Vec<(f64, DtePoint)> = Vec::new();
        let mut failed: Vec<(f64, String)> = Vec::new();
        for ((_, r), n) in res.into_iter().zip(&rpm) {
            match r {
                Ok(pt) => good.push((*n, pt)),
                Err(e) => failed.push((*n, e)),
            }
        }
        if good.is_empty() {
            return Err(CliError::Failed(format!(
                "{} / {}: no periodic orbit at any speed (first: {})",
                M::TRAIN,
                M::VARIANT,
                failed.first().map_or(String::new(), |f| f.1.clone())
            )));
        }
        let bands = bands(&good);
        for f in [&a.csv, &a.svg].into_iter().flatten() {
            check_writable("--csv/--svg", f)?;
        }
        let separation = |p: &DtePoint| p.min_force.is_some_and(|f| f < 0.0);
        if let Some(path) = &a.svg {
            let x: Vec<f64> = good.iter().map(|(_, p)| p.mesh_hz).collect();
            let um = |f: &dyn Fn(&DtePoint) -> f64| -> Vec<f64> {
                good.iter().map(|(_, p)| f(p) * 1e6).collect()
            };
            let series = vec![
                Series::new("peak-to-peak", x.clone(), um(&|p| p.peak_to_peak)).colour(0),
                Series::new("1st mesh harmonic", x.clone(), um(&|p| p.amplitude)).colour(1),
                Series::new("mean", x.clone(), um(&|p| p.mean))
                    .colour(2)
                    .dashed(),
            ];
            let mut series = series;
            // Each unstable band as a bracket over the curves: its edges and a bar across,
            // at a third of the largest peak-to-peak, in the legend.
            let high = good
                .iter()
                .map(|(_, p)| p.peak_to_peak * 1e6)
                .fold(0.0f64, f64::max)
                / 3.0;
            for (i, (from, to)) in bands.iter().enumerate() {
                series.push(
                    Series::new(
                        if i == 0 {
                            format!("unstable (Floquet): {from:.0}–{to:.0} Hz")
                        } else {
                            String::new()
                        },
                        vec![*from, *from, *to, *to],
                        vec![0.0, high, high, 0.0],
                    )
                    .colour(3),
                );
            }
            let mut markers: Vec<Marker> = Vec::new();
            if let Some((_, p)) = good.iter().find(|(_, p)| separation(p)) {
                markers.push(Marker {
                    x: p.mesh_hz,
                    y: p.peak_to_peak * 1e6,
                    label: "teeth separate".into(),
                });
            }
            let chart = LineChart {
                title: format!(
                    "{} ({}): dynamic transmission error of {} against mesh frequency",
                    M::TRAIN,
                    M::VARIANT,
                    a.mesh
                ),
                x_label: "Mesh frequency (Hz)".into(),
                y_label: "DTE (µm)".into(),
                series,
                log_x: false,
                log_y: false,
                markers,
            };
            let (w, h) = LINE_CHART_SIZE;
            let svg = line_chart(&chart, w, h)
                .map_err(|e| CliError::Failed(format!("cannot draw the DTE chart: {e}")))?;
            write_file(path, svg.as_bytes())?;
        }
        if let Some(path) = &a.csv {
            let mut w = csv::Writer::from_writer(Vec::new());
            let err = |e: csv::Error| CliError::Failed(format!("cannot write CSV: {e}"));
            w.write_record([
                "speed [rpm]",
                "mesh frequency [Hz]",
                "mean [m]",
                "amplitude [m]",
                "peak_to_peak [m]",
                "max_multiplier [-]",
                "stability",
                "min_force [N]",
                "multipliers |μ| [-]",
            ])
            .map_err(err)?;
            for (n, p) in &good {
                w.write_record([
                    n.to_string(),
                    p.mesh_hz.to_string(),
                    p.mean.to_string(),
                    p.amplitude.to_string(),
                    p.peak_to_peak.to_string(),
                    p.max_multiplier.to_string(),
                    p.stability.as_str().to_string(),
                    p.min_force.map_or(String::new(), |f| f.to_string()),
                    p.multipliers
                        .iter()
                        .map(|z| z.norm().to_string())
                        .collect::<Vec<_>>()
                        .join(" "),
                ])
                .map_err(err)?;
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
                "mesh": a.mesh,
                "teeth": mesh.teeth,
                "speed_param": speed_name,
                "at": u,
                "points": good.iter().map(|(n, p)| json!({
                    "rpm": n, "speed": p.speed, "mesh_hz": p.mesh_hz, "mean": p.mean,
                    "amplitude": p.amplitude, "harmonics": p.harmonics,
                    "peak_to_peak": p.peak_to_peak, "max_multiplier": p.max_multiplier,
                    "multipliers": p.multipliers.iter().map(|z| json!({
                        "re": z.re, "im": z.im, "abs": z.norm(),
                    })).collect::<Vec<_>>(),
                    "stability": p.stability.as_str(),
                    "stable": p.stability == Stability::Stable,
                    "min_force": p.min_force, "separation": separation(p),
                    "iterations": p.iterations,
                })).collect::<Vec<_>>(),
                "failed": failed.iter().map(|(n, e)| json!({"rpm": n, "error": e})).collect::<Vec<_>>(),
                "unstable_bands": bands.iter().map(|(f, t)| json!({"from_hz": f, "to_hz": t})).collect::<Vec<_>>(),
            }));
        }
        let inputs = M::INPUTS
            .iter()
            .zip(&u)
            .map(|(n, v)| format!("{n} = {v}"))
            .collect::<Vec<_>>()
            .join(", ");
        outln!(
            "{} / {}: DTE of mesh {} ({} teeth) against its mean speed{}{inputs}",
            M::TRAIN,
            M::VARIANT,
            a.mesh,
            mesh.teeth,
            if inputs.is_empty() { "" } else { ", " },
        );
        outln!(
            "  {:>10} {:>10} {:>12} {:>12} {:>12} {:>9}  flags",
            "rpm",
            "mesh Hz",
            "mean µm",
            "1st µm",
            "p-p µm",
            "max |μ|"
        );
        for (n, p) in &good {
            let mut flags = Vec::new();
            if p.stability == Stability::Unstable {
                flags.push("unstable");
            }
            if separation(p) {
                flags.push("teeth separate");
            }
            outln!(
                "  {n:>10.1} {:>10.2} {:>12.5} {:>12.5} {:>12.5} {:>9.5}  {}",
                p.mesh_hz,
                p.mean * 1e6,
                p.amplitude * 1e6,
                p.peak_to_peak * 1e6,
                p.max_multiplier,
                flags.join(", ")
            );
        }
        for (n, e) in &failed {
            outln!("  {n:>10.1}  no orbit: {e}");
        }
        for (f, t) in &bands {
            outln!("unstable band: {f:.2} – {t:.2} Hz (mesh frequency)");
        }
        common::print_written(&[("table", &a.csv), ("chart", &a.svg)]);
        Ok(())
    }
}

pub fn run<C: Catalog>(a: Args, catalog: &C) -> Result<(), CliError> {
    // Without --variant, the first variant in which the mesh is excited.
    let variant = match &a.model.variant {
        Some(v) => Some(v.clone()),
        None => {
            let info = catalog.train(&a.model.model)?;
            let phase = format!("phase({})", a.mesh);
            info.variants
                .iter()
                .find(|v| v.states.contains(&phase.as_str()))
                .map(|v| v.name.to_string())
        }
    };
    catalog.visit(&a.model.model, variant.as_deref(), Visit(&a))?
}
