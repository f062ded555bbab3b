//! The report's figures (4, 5, 6) as it drew them, the corrected figures beside them, and
//! `report.md`: a document a reader can hold against the report page by page.

use crate::plot::{self, BodeCurve, LineChart, Marker, PlotError, Series};
use crate::study::{self, Study};
use gearbox_core::{Model, Normalization, ParamSet, undamped_modes};
use gearbox_models::tiltrotor::{Compliant, Params};

/// One figure of the report as a generated file: its name in the output folder, its caption
/// and its SVG text (not to be confused with the plot module's internal figure spec).
pub struct ReportFigure {
    /// File name, e.g. `figure4.svg`.
    pub file: &'static str,
    /// What it shows (the caption in `report.md`).
    pub caption: String,
    /// The SVG text.
    pub svg: String,
}

fn torque_label(tm: f64) -> String {
    format!("T_m = {tm} N-m")
}

/// Every figure of the report and of the corrected analysis.
pub fn report_figures(s: &Study, params: &Params) -> Result<Vec<ReportFigure>, PlotError> {
    let f = &s.figures;
    let (lw, lh) = plot::LINE_CHART_SIZE;
    let (bw, bh) = plot::BODE_CHART_SIZE;
    let mut out = Vec::new();

    /* Figure 4: the nonlinear step responses, ode45 output as the report plotted it */
    let series = |traces: &[study::Trace; 2]| -> Vec<Series> {
        traces
            .iter()
            .zip(study::TORQUES)
            .map(|(t, tm)| Series::new(torque_label(tm), t.t.clone(), t.y.clone()))
            .collect()
    };
    out.push(ReportFigure {
        file: "figure4.svg",
        caption: "Figure 4 (as in the report): step response of the nonlinear model, ode45 with MATLAB's defaults.".into(),
        svg: plot::line_chart(
            &LineChart {
                title: "Step Response of Non-linear Model".into(),
                x_label: "Time (s)".into(),
                y_label: "θ1 − θ2 (rad)".into(),
                series: series(&f.nonlinear),
                log_x: false,
                log_y: false,
                markers: Vec::new(),
            },
            lw,
            lh,
        )?,
    });

    /* Figure 5: the report's linear step, with its output matrix (a twist *rate*) */
    out.push(ReportFigure {
        file: "figure5.svg",
        caption: "Figure 5 (as in the report): step(T·sys, 5) of the linearised model with the report's C = [1 0 −R3/R2]; the axis says θ1 − θ2 as the report's does, but the curve is the twist rate dq2/dt in rad/s.".into(),
        svg: plot::line_chart(
            &LineChart {
                title: "Step Response of Linearized Model".into(),
                x_label: "Time (s)".into(),
                y_label: "θ1 − θ2 (rad) [as labelled in the report]".into(),
                series: series(&f.report_linear),
                log_x: false,
                log_y: false,
                markers: Vec::new(),
            },
            lw,
            lh,
        )?,
    });

    /* Figure 6: Bode of the report's channel */
    let b_report =
        study::bode_of(&f.report_tf, 400).map_err(|e| PlotError::Backend(e.to_string()))?;
    let peaks =
        |b: &gearbox_core::Bode| b.peaks.iter().map(|p| (p.w, p.mag_db)).collect::<Vec<_>>();
    out.push(ReportFigure {
        file: "figure6.svg",
        caption: "Figure 6 (as in the report): Bode plot of the report's channel (input torque to twist rate).".into(),
        svg: plot::bode_chart("Bode Plot of the System", &b_report.w, &b_report.mag_db, &b_report.phase_deg, &peaks(&b_report), bw, bh)?,
    });

    /* Corrected: linearised twist against the nonlinear twist, one figure per torque */
    for (k, (file, tm)) in [
        ("corrected_twist_tm2.svg", study::TORQUES[0]),
        ("corrected_twist_tm30.svg", study::TORQUES[1]),
    ]
    .into_iter()
    .enumerate()
    {
        let nl = &f.nonlinear[k];
        let lin = &f.corrected_linear[k];
        let c = if k == 0 {
            &s.corrected.tm_2
        } else {
            &s.corrected.tm_30
        };
        out.push(ReportFigure {
            file,
            caption: format!(
                "Corrected: the twist of the linearised model (C = [0 1 0], step of Tm − 1 from the Tm_eq = 1 operating point, started at rest) against the nonlinear twist, Tm = {tm} N·m. Steady twist: linear {:.4e} rad, nonlinear {:.4e} rad.",
                c.linear_steady_state, c.nonlinear_steady_state
            ),
            svg: plot::line_chart(
                &LineChart {
                    title: format!("Twist at T_m = {tm} N-m: nonlinear model and its linearisation at T_m = 1"),
                    x_label: "Time (s)".into(),
                    y_label: "θ1 − θ2 (rad)".into(),
                    series: vec![
                        Series::new("nonlinear (ode45)", nl.t.clone(), nl.y.clone()),
                        Series::new("linearised at T_m = 1", lin.t.clone(), lin.y.clone()).dashed(),
                    ],
                    log_x: false,
                    log_y: false,
                    markers: vec![
                        Marker { x: 5.0, y: c.nonlinear_steady_state, label: format!("equilibrium {:.3e}", c.nonlinear_steady_state) },
                    ],
                },
                lw,
                lh,
            )?,
        });
    }

    /* Corrected: Bode of the twist channel, dominant resonance marked */
    let b_twist =
        study::bode_of(&f.twist_tf, 400).map_err(|e| PlotError::Backend(e.to_string()))?;
    out.push(ReportFigure {
        file: "corrected_bode.svg",
        caption: format!(
            "Corrected: Bode plot of the twist channel (C = [0 1 0]) beside the report's channel; the dominant pair ωn = {:.3} rad/s, ζ = {:.4} gives the resonance.",
            s.corrected.dominant.wn, s.corrected.dominant.zeta
        ),
        svg: plot::bode_chart_multi(
            "Bode plot: twist channel (corrected) and the report's channel",
            &[
                BodeCurve { label: "twist θ1 − θ2 (corrected)".into(), w: b_twist.w.clone(), mag_db: b_twist.mag_db.clone(), phase_deg: b_twist.phase_deg.clone(), peaks: peaks(&b_twist) },
                BodeCurve { label: "report's C (twist rate)".into(), w: b_report.w.clone(), mag_db: b_report.mag_db.clone(), phase_deg: b_report.phase_deg.clone(), peaks: Vec::new() },
            ],
            bw,
            bh,
        )?,
    });

    /* Corrected: undamped mode shapes of the compliant gearbox */
    let p = params.values();
    let modal = undamped_modes(&Compliant.structure(&p), Normalization::MaxAbs)
        .map_err(|e| PlotError::Backend(e.to_string()))?;
    let coords: Vec<String> = modal
        .speed_states
        .iter()
        .map(|&i| Compliant::STATES[i].to_string())
        .collect();
    let modes: Vec<(String, Vec<f64>)> = modal
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let label = if m.rigid {
                format!("mode {}: rigid body", i + 1)
            } else {
                format!("mode {}: {:.2} rad/s", i + 1, m.omega)
            };
            (label, m.shape.clone())
        })
        .collect();
    out.push(ReportFigure {
        file: "mode_shapes.svg",
        caption: "Corrected: undamped mode shapes of the compliant gearbox (k_mesh = 1e8 N/m), in the speed coordinates, scaled to a largest component of 1: the rigid-body rotation, the shaft mode, and the mesh mode.".into(),
        svg: plot::mode_shapes_chart("Undamped mode shapes (compliant mesh)", &coords, &modes, plot::MODE_SHAPES_SIZE.0, plot::MODE_SHAPES_SIZE.1)?,
    });
    Ok(out)
}

fn f5(v: f64) -> String {
    format!("{v:.5}")
}

/// `report.md`: the tables (report-compatible and corrected, with the reasons) and the figures.
pub fn report_markdown(s: &Study, figures: &[ReportFigure]) -> String {
    let mut m = String::new();
    let t2 = &s.table2;
    let t3 = &s.table3;
    let t4 = &s.table4;
    let c = &s.corrected;
    m.push_str("# Analysis of the tiltrotor gearbox, reproduced and corrected\n\n");
    m.push_str("Generated by `gearbox report`. The first part reproduces the report's Tables 2–4 and Figures 4–6 with the report's own methods (ode45 with MATLAB's defaults, its `compute_metrics`, its linearisation and output matrix); the second part is the corrected analysis.\n\n");
    m.push_str("## Table 2: System response for different step input torques\n\n");
    m.push_str("| Parameter | Tm = 2 N·m | Tm = 30 N·m |\n|---|---|---|\n");
    m.push_str(&format!(
        "| Steady-State Value (rad) | {} | {} |\n",
        f5(t2.tm_2.steady_state),
        f5(t2.tm_30.steady_state)
    ));
    m.push_str(&format!(
        "| Maximum Overshoot (rad) | {} | {} |\n",
        f5(t2.tm_2.overshoot),
        f5(t2.tm_30.overshoot)
    ));
    m.push_str(&format!(
        "| Oscillation Period (s) | {} | {} |\n\n",
        f5(t2.tm_2.period),
        f5(t2.tm_30.period)
    ));
    let [a, b] = s.ode45_stats;
    m.push_str(&format!("ode45 took {} steps ({} rejected, {} output points) at Tm = 2 and {} steps ({} rejected, {} points) at Tm = 30.\n\n", a.steps, a.failed, a.points, b.steps, b.failed, b.points));
    m.push_str("## Table 3: Comparison of Nonlinear and Linear Model Results\n\n");
    m.push_str("| Parameter | Tm = 2, nonlinear | Tm = 2, linear | Tm = 30, nonlinear | Tm = 30, linear |\n|---|---|---|---|---|\n");
    for (name, g) in [
        ("Steady-State Value (rad)", 0),
        ("Maximum Overshoot (rad)", 1),
        ("Oscillation Period (s)", 2),
    ] {
        let v = |x: &study::Metrics| f5([x.steady_state, x.overshoot, x.period][g]);
        m.push_str(&format!(
            "| {name} | {} | {} | {} | {} |\n",
            v(&t3.tm_2.nonlinear),
            v(&t3.tm_2.linear),
            v(&t3.tm_30.nonlinear),
            v(&t3.tm_30.linear)
        ));
    }
    m.push_str("\n## Table 4: Transfer Function Properties of the System\n\n| Parameter | Value |\n|---|---|\n");
    m.push_str(&format!(
        "| Transfer Function | ({}) / ({}) |\n",
        poly(&t4.tf.num),
        poly(&t4.tf.den)
    ));
    m.push_str(&format!("| System Poles | {} |\n", complex_list(&t4.poles)));
    m.push_str(&format!("| System Zeros | {} |\n", complex_list(&t4.zeros)));
    m.push_str(&format!(
        "| Natural Frequency (ωn) | {:.4} rad/s |\n",
        t4.natural_frequency
    ));
    m.push_str(&format!(
        "| Damping Ratio (ζ) | {} |\n\n",
        if t4.damping_ratio == 1.0 {
            "1".to_string()
        } else {
            format!("{:.4}", t4.damping_ratio)
        }
    ));
    m.push_str("## Corrected analysis\n\n| Quantity | Tm = 2 N·m | Tm = 30 N·m |\n|---|---|---|\n");
    m.push_str(&format!(
        "| Linear steady twist (rad) | {:.4e} | {:.4e} |\n",
        c.tm_2.linear_steady_state, c.tm_30.linear_steady_state
    ));
    m.push_str(&format!(
        "| Nonlinear steady twist (rad) | {:.5e} | {:.5e} |\n",
        c.tm_2.nonlinear_steady_state, c.tm_30.nonlinear_steady_state
    ));
    m.push_str(&format!(
        "| Accurate period (s) | {:.4} | {:.4} |\n",
        c.tm_2.accurate_period, c.tm_30.accurate_period
    ));
    m.push_str(&format!(
        "| Accurate overshoot (rad) | {:.5} | {:.5} |\n\n",
        c.tm_2.accurate_overshoot, c.tm_30.accurate_overshoot
    ));
    m.push_str(&format!(
        "Dominant pole pair {:.4} ± {:.4}i: ωn = {:.3} rad/s, ζ = {:.4}, damped period {:.4} s. Twist DC gain {:.4e} rad/(N·m).\n\n",
        c.dominant.re,
        c.dominant.im.abs(),
        c.dominant.wn,
        c.dominant.zeta,
        c.dominant_period,
        c.twist_dc_gain
    ));
    m.push_str("### Why the corrections\n\n");
    for (i, n) in c.notes.iter().enumerate() {
        m.push_str(&format!("{}. {}\n", i + 1, n));
    }
    m.push_str("\n## Figures\n\n");
    for f in figures {
        m.push_str(&format!("![{}]({})\n\n{}\n\n", f.file, f.file, f.caption));
    }
    m
}

/// Polynomial coefficients (highest power first) as `0.5 s^2 + 1.1505 s`.
pub fn poly(c: &[f64]) -> String {
    let n = c.len();
    let mut s = String::new();
    for (i, &a) in c.iter().enumerate() {
        if a == 0.0 {
            continue;
        }
        let pow = n - 1 - i;
        let mag = format!("{:.4}", a.abs());
        let mag = mag.trim_end_matches('0').trim_end_matches('.').to_string();
        let term = match (pow, mag.as_str()) {
            (0, _) => mag.clone(),
            (1, "1") => "s".into(),
            (1, _) => format!("{mag} s"),
            (_, "1") => format!("s^{pow}"),
            _ => format!("{mag} s^{pow}"),
        };
        if s.is_empty() {
            if a < 0.0 {
                s.push('-');
            }
        } else {
            s.push_str(if a < 0.0 { " - " } else { " + " });
        }
        s.push_str(&term);
    }
    if s.is_empty() { "0".into() } else { s }
}

/// Complex numbers as `-1.9567 + 28.7707i, -3.3878`.
pub fn complex_list(z: &[study::Complex]) -> String {
    z.iter()
        .map(|z| {
            if z.im == 0.0 {
                format!("{:.4}", z.re)
            } else {
                format!(
                    "{:.4} {} {:.4}i",
                    z.re,
                    if z.im < 0.0 { "-" } else { "+" },
                    z.im.abs()
                )
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}
