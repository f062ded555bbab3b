//! `gearbox study MODEL [--out DIR] [--json]`: a system-level study of a built-in model, in
//! the spirit of `gearbox report`. One study exists, `tiltrotor_drive` (see
//! `gearbox::drive_study`): hover trim, an asymmetric rotor load, one engine out, the modes
//! and the Campbell diagram, as tables, SVG figures and `study.md` in DIR (default `out/`).
//!
//! The modes and the Campbell diagram are those of the powered trim in its consistent mode
//! (both freewheels engaged); `--mode ELEMENT=PHASE` lists the undamped modes of another
//! mode beside them (`--mode fw_l=backward --mode fw_r=backward`: the engines detached).
//! The JSON's `campbell` has the diagram's mode, its points (the damped frequencies at each
//! trimmed speed) and the speeds that failed.

use super::{CliError, print_json, set};
use gearbox::drive_study::{self, DriveStudy, Setup};
use gearbox::plot::{LINE_CHART_SIZE, LineChart, Series, line_chart};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// The model studied (`tiltrotor_drive`).
    pub model: String,
    /// Parameter overrides, `NAME=VALUE` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Folder for the figures (SVG) and study.md.
    #[arg(long, default_value = "out")]
    pub out: std::path::PathBuf,
    /// A further mode whose undamped modes are listed beside the trim's: a switching
    /// element's phase `ELEMENT=PHASE` (repeatable; the others keep the trim's phase), e.g.
    /// `fw_l=backward` for the left engine detached.
    #[arg(long = "mode", value_name = "ELEMENT=PHASE")]
    pub mode: Vec<String>,
    /// Print the tables only; write no files.
    #[arg(long)]
    pub no_figures: bool,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
}

/// The models that have a study.
pub const STUDIES: [&str; 1] = ["tiltrotor_drive"];

pub fn run(a: Args) -> Result<(), CliError> {
    if a.model != "tiltrotor_drive" {
        return Err(CliError::Usage(format!(
            "no study for model `{}` (studies: {})",
            a.model,
            STUDIES.join(", ")
        )));
    }
    let mut params = gearbox::models::tiltrotor_drive::Params::default();
    set::apply(&mut params, &a.set)?;
    let setup = Setup {
        mode: a.mode.clone(),
        ..Setup::default()
    };
    let s = drive_study::run(&params, &setup).map_err(|e| match e {
        drive_study::DriveError::Param(p) => CliError::Usage(p.to_string()),
        e @ drive_study::DriveError::Mode(_) => CliError::Usage(e.to_string()),
        e => CliError::Failed(e.to_string()),
    })?;
    let written = if a.no_figures {
        Vec::new()
    } else {
        write_files(&s, &a.out)?
    };
    if a.json {
        let mut v = serde_json::to_value(&s)
            .map_err(|e| CliError::Failed(format!("cannot write JSON: {e}")))?;
        let c = &s.campbell;
        v["campbell"] = serde_json::json!({
            "mode": drive_study::compliant_mode(&c.mode).0,
            "undamped_hz": c.undamped_hz,
            "excitations": c.excitations.iter().map(|e| serde_json::json!({
                "name": e.name, "order": e.order,
            })).collect::<Vec<_>>(),
            "points": c.points.iter().map(|p| serde_json::json!({
                "rpm": p.rpm, "drive": p.drive, "damped_hz": p.damped_hz, "zeta": p.zeta,
            })).collect::<Vec<_>>(),
            "failed": c.failed.iter().map(|(r, e)| serde_json::json!({"rpm": r, "error": e})).collect::<Vec<_>>(),
            "crossings": c.crossings,
            "damped_crossings": c.damped_crossings,
        });
        v["files"] = serde_json::json!(written);
        return print_json(&v);
    }
    for line in markdown(&s, &[]).lines() {
        outln!("{line}");
    }
    if !written.is_empty() {
        outln!();
        outln!(
            "Wrote {} files to {}: {}",
            written.len(),
            a.out.display(),
            written.join(", ")
        );
    }
    Ok(())
}

fn fail(e: impl std::fmt::Display) -> CliError {
    CliError::Failed(e.to_string())
}

/// The figures: (file, title, SVG).
pub fn figures(s: &DriveStudy) -> Result<Vec<(&'static str, String, String)>, CliError> {
    let o = &s.engine_out;
    // Every fourth sample (1,500 intervals over the run) is a smooth curve at this size.
    let col = |k: usize| {
        o.samples
            .iter()
            .step_by(4)
            .map(|r| r[k])
            .collect::<Vec<f64>>()
    };
    let t = col(0);
    let (w, h) = LINE_CHART_SIZE;
    let mut out = Vec::new();
    let mut chart = |file: &'static str, title: &str, y_label: &str, series: Vec<Series>| {
        let c = LineChart {
            title: title.into(),
            x_label: "Time (s)".into(),
            y_label: y_label.into(),
            series,
            log_x: false,
            log_y: false,
            markers: Vec::new(),
        };
        out.push((file, c.title.clone(), line_chart(&c, w, h).map_err(fail)?));
        Ok::<(), CliError>(())
    };
    chart(
        "engine_out_speeds.svg",
        "One engine out: rotor speeds",
        "Rotor speed (rpm)",
        vec![
            Series::new("left rotor (failed engine's side)", t.clone(), col(1)).colour(0),
            Series::new("right rotor", t.clone(), col(2))
                .colour(1)
                .dashed(),
        ],
    )?;
    chart(
        "engine_out_torques.svg",
        "One engine out: engine and interconnect torques",
        "Torque (N·m)",
        vec![
            Series::new("left engine (failing)", t.clone(), col(5)).colour(0),
            Series::new("right engine", t.clone(), col(6)).colour(1),
            Series::new("interconnect, left to right", t.clone(), col(7))
                .colour(2)
                .dashed(),
        ],
    )?;
    chart(
        "engine_out_freewheel.svg",
        "One engine out: the left freewheel overruns",
        "Speed (rad/s)",
        vec![
            Series::new("left engine", t.clone(), col(3)).colour(0),
            Series::new("left gearbox input (driven side)", t.clone(), col(8))
                .colour(1)
                .dashed(),
        ],
    )?;
    let (lo, hi) = s.setup.campbell_range;
    let title = "tiltrotor_drive (compliant): Campbell diagram, left rotor speed";
    let c = super::campbell::chart(&s.campbell, title, (lo, hi), 1);
    // Taller than the time histories: five decades of modes and eleven order lines.
    out.push((
        "campbell.svg",
        title.to_string(),
        line_chart(&c, w, h * 3 / 2).map_err(fail)?,
    ));
    Ok(out)
}

fn write_files(s: &DriveStudy, dir: &std::path::Path) -> Result<Vec<String>, CliError> {
    let figs = figures(s)?;
    gearbox::output::create_dir(dir).map_err(fail)?;
    let mut names = Vec::new();
    for (file, _, svg) in &figs {
        gearbox::output::write_atomic(&dir.join(file), svg.as_bytes()).map_err(fail)?;
        names.push(file.to_string());
    }
    let list: Vec<(&str, &str)> = figs.iter().map(|(f, t, _)| (*f, t.as_str())).collect();
    let md = markdown(s, &list);
    gearbox::output::write_atomic(&dir.join("study.md"), md.as_bytes()).map_err(fail)?;
    names.push("study.md".into());
    Ok(names)
}

/// The undamped modes of the mode `--mode` asks for, when it asks.
fn requested_modes(s: &DriveStudy, w: &mut impl FnMut(String)) {
    let Some(first) = s.requested_modes.first() else {
        return;
    };
    w(format!(
        "### Undamped modes in the mode {}",
        first.mode_text
    ));
    w(String::new());
    w("The structure with the phases --mode gives (the trim is not an operating point of this mode, so no damped modes).".into());
    w(String::new());
    for md in &s.requested_modes {
        let und: Vec<String> = md.undamped_hz.iter().map(|f| format!("{f:.2}")).collect();
        w(format!(
            "**{}**. Undamped elastic modes (Hz): {}.",
            md.variant,
            und.join(", ")
        ));
        w(String::new());
    }
}

/// The Campbell speeds without a trim in the diagram's mode, for its paragraph.
fn failed_text(s: &DriveStudy) -> String {
    match s.campbell.failed.first() {
        None => String::new(),
        Some((rpm, why)) => format!(
            " No trim at {} of the speeds (first: {rpm} rpm, {why}).",
            s.campbell.failed.len()
        ),
    }
}

fn n0(v: f64) -> String {
    fixed(v, 0)
}

/// `v` to `digits` decimals, without the sign of a value that rounds to zero (a trim's
/// interconnect torque of −1e-12 N·m is "0.000", not "-0.000").
fn fixed(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// `study.md` (also the text output, without the figure links).
pub fn markdown(s: &DriveStudy, figures: &[(&str, &str)]) -> String {
    let mut m = String::new();
    let mut w = |line: String| {
        m.push_str(&line);
        m.push('\n');
    };
    let (t, a, o) = (&s.trim, &s.asymmetric, &s.engine_out);
    w("# tiltrotor_drive: drive-system study".into());
    w(String::new());
    w(format!(
        "Overall ratio engine : rotor {:.4}; interconnect at {:.2} × the engine speed. Hover: {} rpm, {:.0} kW per rotor (cq = {:.4} N·m·s²). Rigid variant unless said.",
        s.ratio,
        s.interconnect_ratio,
        s.setup.hover_rpm,
        s.setup.hover_power / 1e3,
        s.cq_hover
    ));
    w(String::new());
    w("## Hover trim and an asymmetric rotor load".into());
    w(String::new());
    w(format!(
        "| quantity | symmetric trim | left rotor +{:.0} % |",
        100.0 * s.setup.asymmetry
    ));
    w("|---|---:|---:|".into());
    let row = |name: &str, x: [f64; 2], y: [f64; 2]| {
        format!(
            "| {name} (left / right) | {} / {} | {} / {} |",
            n0(x[0]),
            n0(x[1]),
            n0(y[0]),
            n0(y[1])
        )
    };
    w(format!(
        "| rotor speed (rpm) | {:.2} / {:.2} | {:.2} / {:.2} |",
        t.rotor_rpm[0], t.rotor_rpm[1], a.rotor_rpm[0], a.rotor_rpm[1]
    ));
    w(row("engine torque (N·m)", t.engine_torque, a.engine_torque));
    w(row(
        "freewheel torque (N·m)",
        t.freewheel_torque,
        a.freewheel_torque,
    ));
    w(row("mast torque (N·m)", t.mast_torque, a.mast_torque));
    w(row(
        "rotor torque cq·Ω² (N·m)",
        t.rotor_torque,
        a.rotor_torque,
    ));
    w(format!(
        "| interconnect torque, left to right (N·m) | {} | {} |",
        fixed(t.interconnect_torque, 3),
        fixed(a.interconnect_torque, 1)
    ));
    w(String::new());
    w(format!(
        "The interconnect balances the asymmetry: half the load difference reflected to the shaft, (Q_r − Q_l)/(2·N·{:.2}) = {:.1} N·m. Each freewheel passes half the total rotor torque reflected, Σ Q/(2N) = {:.1} N·m; the engines add their drag.",
        s.interconnect_ratio,
        s.asymmetric_closed_form,
        (t.rotor_torque[0] + t.rotor_torque[1]) / (2.0 * s.ratio)
    ));
    w(String::new());
    w("## One engine out".into());
    w(String::new());
    w(format!(
        "The left engine's availability ramps from 1 to 0 between t = {} s and {} s; Rodas4 (rtol 1e-7) with the freewheels' switching located as events, {} steps.",
        s.setup.fail_at,
        s.setup.fail_at + s.setup.fail_time,
        o.steps
    ));
    w(String::new());
    w("| quantity | value |".into());
    w("|---|---:|".into());
    w(format!(
        "| rotor speed before (rpm) | {:.2} |",
        o.initial_rpm
    ));
    w(format!(
        "| minimum rotor speed (rpm) | {:.2} at t = {:.3} s |",
        o.min_rpm, o.t_min
    ));
    w(format!("| droop (%) | {:.2} |", o.droop_percent));
    w(format!(
        "| rotor speed at t = {} s (rpm) | {:.2} |",
        s.setup.t_end, o.final_rpm
    ));
    w(format!(
        "| recovery time, from the failure's start to within 10 % of the droop of the final speed (s) | {:.2} |",
        o.recovery_time
    ));
    w(format!(
        "| interconnect peak torque (N·m) | {:.1} at t = {:.3} s |",
        o.interconnect_peak, o.t_peak
    ));
    w(format!(
        "| surviving engine's peak torque / its limit (N·m) | {:.0} / {:.0} |",
        o.surviving_peak, o.torque_limit
    ));
    w(format!(
        "| surviving engine's final torque / the whole load reflected (N·m) | {:.1} / {:.1} |",
        o.surviving_torque, o.whole_load_reflected
    ));
    w(format!(
        "| energy: ΔE, ∫P_in, ∫P_diss (MJ) | {:.4}, {:.4}, {:.4} |",
        o.energy_change / 1e6,
        o.input_energy / 1e6,
        o.dissipated_energy / 1e6
    ));
    w(String::new());
    w("| event | t (s) | engine speed (rad/s) | driven side (rad/s) |".into());
    w("|---|---:|---:|---:|".into());
    for e in &o.events {
        w(format!(
            "| {} {} | {:.4} | {:.3} | {:.3} |",
            e.element, e.kind, e.t, e.engine_speed, e.input_speed
        ));
    }
    w(String::new());
    w("## Modes".into());
    w(String::new());
    if let Some(md) = s.modes.first() {
        w(format!(
            "At the symmetric hover trim, in its mode: {} (both freewheels engaged, so each engine turns with its gearbox input as one constraint block). Undamped: the elastic modes of the structure in that mode. Damped: the poles λ of the linearisation at the trim, as the damped frequency Im λ/2π (the quantity the Campbell diagram plots) and ζ = −Re λ/|λ|.",
            md.mode_text
        ));
        w(String::new());
    }
    for md in &s.modes {
        let und: Vec<String> = md.undamped_hz.iter().map(|f| format!("{f:.2}")).collect();
        w(format!(
            "**{}** ({} states). Undamped elastic modes (Hz): {}.",
            md.variant,
            md.states,
            und.join(", ")
        ));
        w(String::new());
        let osc: Vec<String> = md
            .damped
            .iter()
            .filter(|d| d.im > 0.0)
            .map(|d| format!("{:.2} Hz ζ {:.3}", d.hz, d.zeta))
            .collect();
        let real: Vec<String> = md
            .damped
            .iter()
            .filter(|d| d.im == 0.0)
            .map(|d| format!("{:.3}", d.re))
            .collect();
        w(format!(
            "Damped at the trim (Im λ/2π): {}; real poles (1/s): {}.",
            osc.join(", "),
            real.join(", ")
        ));
        w(String::new());
    }
    requested_modes(s, &mut w);
    w("## Campbell diagram".into());
    w(String::new());
    w(format!(
        "Compliant variant, trimmed at {} rotor speeds over {}–{} rpm (airplane mode {} rpm, helicopter mode {} rpm), the rotor torque coefficients held at the hover value (the load follows Ω², the power Ω³) and the governors' reference set for each speed; every trim in the mode {} (the engines engaged), whose structure gives the undamped modes and the critical speeds; the damped frequencies Im λ/2π of each trim's linearisation; orders per revolution of the left rotor.{}",
        s.setup.campbell_points,
        s.setup.campbell_range.0,
        s.setup.campbell_range.1,
        s.setup.airplane_rpm,
        s.setup.hover_rpm,
        drive_study::compliant_mode(&s.campbell.mode).1,
        failed_text(s)
    ));
    w(String::new());
    w("| excitation | order |".into());
    w("|---|---:|".into());
    for e in &s.campbell.excitations {
        w(format!("| {} | {:.4} |", e.name, e.order));
    }
    w(String::new());
    if s.campbell.crossings.is_empty() {
        w("No undamped mode meets an order (first harmonic) in the range.".into());
    } else {
        w("| critical speed (rpm) | mode (Hz) | excitation |".into());
        w("|---:|---:|---|".into());
        // Modes of one frequency (the two sides, the planets) cross an order once.
        let mut seen: Vec<String> = Vec::new();
        for c in &s.campbell.crossings {
            let row = format!(
                "| {:.1} | {:.2} | {} |",
                c.speed_rpm, c.mode_hz, c.excitation
            );
            if !seen.contains(&row) {
                w(row.clone());
                seen.push(row);
            }
        }
    }
    if !figures.is_empty() {
        w(String::new());
        w("## Figures".into());
        w(String::new());
        for (f, title) in figures {
            w(format!("![{title}]({f})"));
            w(String::new());
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::fixed;

    #[test]
    fn fixed_drops_the_sign_of_a_value_that_rounds_to_zero() {
        assert_eq!(fixed(-1e-12, 3), "0.000");
        assert_eq!(fixed(-0.4, 0), "0");
        assert_eq!(fixed(-127.06, 1), "-127.1");
        assert_eq!(fixed(-0.0005, 3), "-0.001");
        assert_eq!(fixed(2.5e-4, 3), "0.000");
    }
}
