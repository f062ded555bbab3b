//! What `gearbox spectrum` draws and writes: the spectrum's SVG (peaks marked, orders on a
//! second scale), the run-up waterfall's SVG with the order lines, and the CSV.

use gearbox::plot::{
    LINE_CHART_SIZE, LineChart, Marker, Series, Trace, WATERFALL_SIZE, Waterfall, line_chart,
    waterfall_chart,
};
use std::f64::consts::TAU;

use gearbox::spectrum::{self as sp, Spectrum};
use gearbox::{Model, Signal};

use super::waterfall::WaterfallRun;
use super::{Args, Checked, Reference};
use crate::cli::CliError;

/// The highest frequency worth plotting: a quarter beyond the last bin above `threshold`
/// of the largest, at least 10 bins, at most Nyquist.
pub(super) fn auto_x_max(s: &Spectrum, threshold: f64) -> f64 {
    let top = s.amplitude.iter().copied().fold(0.0_f64, f64::max);
    let last = s
        .amplitude
        .iter()
        .rposition(|a| *a > threshold.max(1e-6) * top)
        .unwrap_or(0);
    ((last as f64 * 1.25).max(10.0) * s.df).min(s.nyquist())
}

/// The run's description for titles: `tiltrotor / rigid: tm = sine(…)`.
pub(super) fn title<M: Model<N>, const N: usize>(signals: &[Signal]) -> String {
    let inputs = M::INPUTS
        .iter()
        .zip(signals)
        .map(|(n, s)| format!("{n} = {s}"))
        .collect::<Vec<_>>()
        .join(", ");
    format!("{} / {}: {inputs}", M::TRAIN, M::VARIANT)
}

/// An output's name with its unit in parentheses.
pub(super) fn with_unit<M: Model<N>, const N: usize>(k: usize) -> String {
    match M::OUTPUT_UNITS.get(k).copied().unwrap_or("") {
        "" => M::OUTPUTS[k].to_string(),
        u => format!("{} ({u})", M::OUTPUTS[k]),
    }
}

pub(super) fn svg_text<M: Model<N>, const N: usize>(
    s: &Spectrum,
    peaks: &[sp::Peak],
    reference: Option<&Reference>,
    (a, c): (&Args, &Checked),
    title: String,
    k: usize,
) -> Result<String, CliError> {
    let per_order = reference.map(|r| r.mean_speed.abs() / TAU);
    let scale = per_order.unwrap_or(1.0);
    let x_max = a.x_max.unwrap_or(auto_x_max(s, a.threshold) / scale);
    let top = s.amplitude.iter().copied().fold(0.0_f64, f64::max);
    let floor = if top > 0.0 { top * 1e-9 } else { 1e-300 };
    let (mut x, mut y) = (Vec::new(), Vec::new());
    for (f, v) in s.freq_hz.iter().zip(&s.amplitude) {
        let xi = f / scale;
        if xi > x_max {
            break;
        }
        if a.log_y && *f == 0.0 {
            continue;
        }
        x.push(xi);
        y.push(if a.log_y { v.max(floor) } else { *v });
    }
    if x.len() < 2 {
        return Err(CliError::Usage(format!(
            "--x-max {x_max} leaves fewer than two bins to plot (resolution {} {})",
            s.df / scale,
            if per_order.is_some() { "orders" } else { "Hz" }
        )));
    }
    let markers = peaks
        .iter()
        .filter(|p| p.freq_hz / scale <= x_max)
        .map(|p| Marker {
            x: p.freq_hz / scale,
            y: if a.log_y {
                p.amplitude.max(floor)
            } else {
                p.amplitude
            },
            label: match per_order {
                Some(r) => format!("{:.3} ({:.4} Hz)", p.freq_hz / r, p.freq_hz),
                None => format!("{:.4} Hz", p.freq_hz),
            },
        })
        .collect();
    let x_label = match reference {
        Some(r) => format!(
            "Order of {} ({:.4} rad/s mean = {:.4} Hz)",
            r.body,
            r.mean_speed,
            r.mean_speed.abs() / TAU
        ),
        None => "Frequency (Hz)".to_string(),
    };
    let chart = LineChart {
        title,
        x_label,
        y_label: format!("Amplitude of {}", with_unit::<M, N>(k)),
        series: vec![Series::new(
            format!(
                "{} window, {} points over [{:.4}, {:.4}] s",
                s.window, s.points, c.from, a.t_end
            ),
            x,
            y,
        )],
        log_x: false,
        log_y: a.log_y,
        markers,
    };
    line_chart(&chart, LINE_CHART_SIZE.0, LINE_CHART_SIZE.1)
        .map_err(|e| CliError::Failed(format!("plot: {e}")))
}

pub(super) fn waterfall_svg<M: Model<N>, const N: usize>(
    w: &WaterfallRun,
    x_max: f64,
    reference: Option<&Reference>,
    c: &Checked,
    title: String,
    k: usize,
) -> Result<String, CliError> {
    let traces = w
        .slices
        .iter()
        .map(|sl| {
            let n = sl.spectrum.freq_hz.partition_point(|f| *f <= x_max).max(2);
            Trace {
                t: sl.t_mid,
                x: sl.spectrum.freq_hz[..n].to_vec(),
                amplitude: sl.spectrum.amplitude[..n].to_vec(),
            }
        })
        .collect();
    let mut lines = Vec::new();
    if let (Some(r), Some(speed)) = (reference, &w.speed) {
        // Order n is at f = n·|Ω(t)|/2π; each line is drawn while it is inside the plot.
        let t_first = w.slices.first().map_or(0.0, |s| s.t_mid);
        let t_last = w.slices.last().map_or(0.0, |s| s.t_mid);
        for (i, n) in c.order_lines.iter().enumerate() {
            let (mut x, mut y) = (Vec::new(), Vec::new());
            for (t, v) in speed.times().iter().zip(&speed.values) {
                let f = n * v.abs() / TAU;
                if *t >= t_first && *t <= t_last && f <= x_max {
                    x.push(f);
                    y.push(*t);
                }
            }
            if x.len() >= 2 {
                lines.push(
                    Series::new(format!("order {n} of {}", r.body), x, y)
                        .dashed()
                        .colour(i + 1),
                );
            }
        }
    }
    let df = w.slices.first().map_or(0.0, |s| s.spectrum.df);
    let chart = Waterfall {
        title: format!(
            "{title}; {} segments of {:.4} s ({} points, df = {:.4} Hz)",
            w.slices.len(),
            c.segment,
            w.segment_points,
            df
        ),
        x_label: "Frequency (Hz)".into(),
        amplitude_label: format!("amplitude of {}", with_unit::<M, N>(k)),
        traces,
        lines,
    };
    waterfall_chart(&chart, WATERFALL_SIZE.0, WATERFALL_SIZE.1)
        .map_err(|e| CliError::Failed(format!("plot: {e}")))
}

pub(super) fn csv_text(
    s: &Spectrum,
    unit: &str,
    reference: Option<&Reference>,
) -> Result<String, CliError> {
    let bad = |e: csv::Error| CliError::Failed(format!("CSV: {e}"));
    let mut w = csv::Writer::from_writer(Vec::new());
    let amp = if unit.is_empty() {
        "amplitude".to_string()
    } else {
        format!("amplitude [{unit}]")
    };
    let mut header = vec!["frequency [Hz]".to_string(), amp];
    if reference.is_some() {
        header.push("order".into());
    }
    w.write_record(&header).map_err(bad)?;
    for (f, v) in s.freq_hz.iter().zip(&s.amplitude) {
        let mut row = vec![format!("{f:e}"), format!("{v:e}")];
        if let Some(r) = reference {
            row.push(format!("{:e}", f / (r.mean_speed.abs() / TAU)));
        }
        w.write_record(&row).map_err(bad)?;
    }
    w.into_inner()
        .map_err(|e| CliError::Failed(format!("CSV: {e}")))
        .and_then(|b| String::from_utf8(b).map_err(|e| CliError::Failed(e.to_string())))
}
