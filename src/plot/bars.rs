//! [`bar_chart`]: signed values as horizontal bars, one labelled row each.
//!
//! Written as SVG text directly rather than through plotters: a bar chart is a handful of
//! rectangles and labels, and the category rows need none of the axis machinery.

use core::fmt::Write as _;

use super::error::PlotError;
use super::text;

/// Default size (width, height) in pixels of a [`bar_chart`]; the height grows with the
/// number of rows (see [`bar_chart`]).
pub const BAR_CHART_SIZE: (u32, u32) = (800, 420);

const ROW: f64 = 26.0;
const FONT: f64 = 13.0;

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn hex(c: plotters::style::RGBColor) -> String {
    format!("#{:02x}{:02x}{:02x}", c.0, c.1, c.2)
}

/// Draws `bars` (label, value) as horizontal bars from a zero line, in the order given
/// (top first), each with its label on the left and its value at the bar's end; positive
/// values in the first palette colour, negative in the second. The document is `width`
/// wide and `max(height, 90 + 26·rows)` high.
///
/// # Errors
///
/// [`PlotError::NoData`] without bars, [`PlotError::NonFinite`] for a NaN/∞ value,
/// [`PlotError::TooSmall`] when the labels leave no room for the bars.
pub fn bar_chart(
    title: &str,
    x_label: &str,
    bars: &[(String, f64)],
    width: u32,
    height: u32,
) -> Result<String, PlotError> {
    if bars.is_empty() {
        return Err(PlotError::NoData {
            what: "no bars".into(),
        });
    }
    if let Some(i) = bars.iter().position(|(_, v)| !v.is_finite()) {
        return Err(PlotError::NonFinite {
            series: format!("bar `{}`", bars[i].0),
            coordinate: "value",
            index: i,
            value: bars[i].1,
        });
    }
    let label_w = bars
        .iter()
        .map(|(l, _)| text::width(l, FONT, false))
        .fold(0.0_f64, f64::max);
    let value_w = 80.0;
    let (left, right) = (label_w + 24.0, width as f64 - value_w - 16.0);
    if right - left < 60.0 {
        return Err(PlotError::TooSmall { width, height });
    }
    let top = 48.0;
    let h = (height as f64).max(top + 42.0 + ROW * bars.len() as f64);
    let lo = bars.iter().map(|b| b.1).fold(0.0_f64, f64::min);
    let hi = bars.iter().map(|b| b.1).fold(0.0_f64, f64::max);
    let span = if hi > lo { hi - lo } else { 1.0 };
    let px = |v: f64| left + (v - lo) / span * (right - left);
    let (pos, neg) = (hex(text::palette(0)), hex(text::palette(1)));
    let mut s = String::new();
    let _ = write!(
        s,
        r#"<svg width="{width}" height="{h:.0}" viewBox="0 0 {width} {h:.0}" xmlns="http://www.w3.org/2000/svg" font-family="Arial, Helvetica, sans-serif">"#
    );
    let _ = write!(
        s,
        r#"<rect width="100%" height="100%" fill="white"/><text x="{:.1}" y="26" font-size="16" font-weight="bold" text-anchor="middle">{}</text>"#,
        width as f64 / 2.0,
        escape(title)
    );
    for (i, (label, v)) in bars.iter().enumerate() {
        let y = top + ROW * i as f64;
        let (x0, x1) = (px(0.0).min(px(*v)), px(0.0).max(px(*v)));
        let colour = if *v >= 0.0 { &pos } else { &neg };
        let _ = write!(
            s,
            r#"<text x="{:.1}" y="{:.1}" font-size="{FONT}" text-anchor="end">{}</text><rect x="{x0:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{colour}"/><text x="{:.1}" y="{:.1}" font-size="{FONT}">{v:.4}</text>"#,
            left - 8.0,
            y + ROW * 0.6,
            escape(label),
            y + 4.0,
            (x1 - x0).max(0.5),
            ROW - 8.0,
            x1.max(px(0.0)) + 6.0,
            y + ROW * 0.6,
        );
    }
    let bottom = top + ROW * bars.len() as f64;
    let _ = write!(
        s,
        r##"<line x1="{z:.1}" y1="{:.1}" x2="{z:.1}" y2="{bottom:.1}" stroke="#333" stroke-width="1"/><text x="{:.1}" y="{:.1}" font-size="{FONT}" text-anchor="middle">{}</text></svg>"##,
        top - 4.0,
        (left + right) / 2.0,
        bottom + 26.0,
        escape(x_label),
        z = px(0.0),
    );
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bars_are_drawn_and_bad_data_is_an_error() {
        let bars = vec![("k".to_string(), 0.5), ("j".to_string(), -0.5)];
        let svg = bar_chart("t", "x", &bars, 800, 420).unwrap();
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>"));
        assert_eq!(svg.matches("<rect").count(), 3);
        assert!(bar_chart("t", "x", &[], 800, 420).is_err());
        assert!(bar_chart("t", "x", &[("a".into(), f64::NAN)], 800, 420).is_err());
    }
}
