//! [`waterfall_chart`]: short-time spectra stacked over time, a run-up's waterfall. Each
//! [`Trace`] (one segment's amplitude spectrum) is drawn as a curve lifted to its segment's
//! time, `y = t + s·amplitude`, with one scale `s` for all so that traces compare; curves
//! given in `(x, t)` (order lines `f = n·Ω(t)/2π`) are drawn over them. Checked here, then a
//! one-panel [`FigureSpec`] for the renderer.
//!
//! Why stacked lines and not a colour map: the renderer draws polylines, and a trace keeps
//! the amplitude readable as a height (a colour scale is hard to read back), while the order
//! lines cross the traces where an order's frequency is at each time.

use super::check;
use super::error::PlotError;
use super::line::Series;
use super::render;
use super::spec::{Curve, FigureSpec, Panel, XKind, YKind};
use super::text;

/// Default size (width, height) in pixels of a [`waterfall_chart`].
pub const WATERFALL_SIZE: (u32, u32) = (900, 720);

/// How many trace spacings the largest amplitude of the chart rises.
const RISE: f64 = 2.5;

/// One short-time spectrum of a [`Waterfall`].
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// The segment's time (its midpoint) \[s\]: the trace's baseline.
    pub t: f64,
    /// Abscissae (frequency or order).
    pub x: Vec<f64>,
    /// Amplitudes (non-negative), as many as `x`.
    pub amplitude: Vec<f64>,
}

/// A waterfall: see [`waterfall_chart`].
#[derive(Clone, Debug, PartialEq)]
pub struct Waterfall {
    /// Title above the plot; may be empty.
    pub title: String,
    /// X axis description with its unit: `"Frequency (Hz)"`.
    pub x_label: String,
    /// What the traces' heights are, with the unit: `"twist (rad)"`.
    pub amplitude_label: String,
    /// The spectra, in time order; at least one.
    pub traces: Vec<Trace>,
    /// Curves over the traces with `y` a time \[s\] (order lines), labelled in the legend.
    pub lines: Vec<Series>,
}

/// Draws `w` as an SVG document of `width × height` pixels ([`WATERFALL_SIZE`] is a good
/// default): every trace one `<polyline>` in the first palette colour, its baseline at its
/// time and its largest amplitude 2.5 trace spacings high for the chart's largest
/// amplitude; the lines over them dashed or solid as their style says, each in the legend.
///
/// # Errors
/// [`PlotError::NoData`] without traces, and those of [`super::line_chart`] for the
/// traces' and lines' data (a trace's amplitude is its `y`).
pub fn waterfall_chart(w: &Waterfall, width: u32, height: u32) -> Result<String, PlotError> {
    if w.traces.is_empty() {
        return Err(PlotError::NoData {
            what: "the waterfall has no traces".into(),
        });
    }
    for (i, tr) in w.traces.iter().enumerate() {
        let name = check::name("trace", i, "");
        check::finite(&name, "t", &[tr.t])?;
        check::points(&name, ("x", &tr.x), ("y", &tr.amplitude), false)?;
    }
    // Every value is finite from here on.
    let (t_first, t_last) = (w.traces[0].t, w.traces[w.traces.len() - 1].t);
    let spacing = if w.traces.len() > 1 {
        (t_last - t_first).abs() / (w.traces.len() - 1) as f64
    } else {
        1.0
    };
    let spacing = if spacing > 0.0 { spacing } else { 1.0 };
    let top = w
        .traces
        .iter()
        .flat_map(|t| t.amplitude.iter().map(|a| a.abs()))
        .fold(0.0_f64, f64::max);
    let scale = if top > 0.0 { RISE * spacing / top } else { 0.0 };
    let mut curves: Vec<Curve> = w
        .traces
        .iter()
        .enumerate()
        .map(|(i, tr)| Curve {
            label: if i == 0 {
                format!("spectra (largest {top:.3e})")
            } else {
                String::new()
            },
            pts: tr
                .x
                .iter()
                .zip(&tr.amplitude)
                .map(|(x, a)| (*x, tr.t + scale * a))
                .collect(),
            colour: text::palette(0),
            dashed: false,
            dots: false,
        })
        .collect();
    for (i, s) in w.lines.iter().enumerate() {
        let name = check::name("line", i, &s.label);
        curves.push(Curve {
            label: s.label.clone(),
            pts: check::points(&name, ("x", &s.x), ("y", &s.y), false)?,
            colour: text::palette(s.style.colour.unwrap_or(i + 1)),
            dashed: s.style.dashed,
            dots: false,
        });
    }
    let spec = FigureSpec {
        title: w.title.clone(),
        x_kind: XKind::Linear,
        x_desc: w.x_label.clone(),
        panels: vec![Panel {
            y_kind: YKind::Linear,
            y_desc: format!("Time (s); trace height ∝ {}", w.amplitude_label),
            curves,
            notes: Vec::new(),
            zero_line: false,
            legend: true,
        }],
    };
    render::render(&spec, width, height)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trace(t: f64) -> Trace {
        let x: Vec<f64> = (0..50).map(|k| k as f64 * 0.5).collect();
        let amplitude = x.iter().map(|f| (-(f - 5.0 - t).powi(2)).exp()).collect();
        Trace { t, x, amplitude }
    }

    #[test]
    fn one_polyline_per_trace_and_line() {
        let w = Waterfall {
            title: "run-up".into(),
            x_label: "Frequency (Hz)".into(),
            amplitude_label: "twist (rad)".into(),
            traces: (0..10).map(|i| trace(i as f64 * 0.5)).collect(),
            lines: vec![Series::new("order 1", vec![0.0, 10.0], vec![0.0, 4.5]).dashed()],
        };
        let (wd, ht) = WATERFALL_SIZE;
        let svg = waterfall_chart(&w, wd, ht).unwrap();
        // 11 curves, plus the legend's two samples.
        assert!(svg.matches("<polyline").count() >= 11, "{svg}");
        let mut bad = w.clone();
        bad.traces[3].amplitude[2] = f64::NAN;
        assert!(matches!(
            waterfall_chart(&bad, wd, ht),
            Err(PlotError::NonFinite { .. })
        ));
        bad.traces.clear();
        assert!(waterfall_chart(&bad, wd, ht).is_err());
    }
}
