//! [`bode_chart`] and [`bode_chart_multi`]: magnitude over phase on a logarithmic
//! frequency axis.

use super::check;
use super::error::PlotError;
use super::render;
use super::spec::{Curve, FigureSpec, Note, Panel, XKind, YKind};
use super::text;

/// Default size (width, height) in pixels of a [`bode_chart`] or [`bode_chart_multi`].
pub const BODE_CHART_SIZE: (u32, u32) = (900, 720);

/// One frequency response of a [`bode_chart_multi`].
#[derive(Clone, Debug, PartialEq)]
pub struct BodeCurve {
    /// Legend text; an empty label leaves the curve out of the legend.
    pub label: String,
    /// Frequencies in rad/s, positive.
    pub w: Vec<f64>,
    /// Magnitude in dB at each frequency.
    pub mag_db: Vec<f64>,
    /// Phase in degrees at each frequency (unwrapped, as the caller wants it shown).
    pub phase_deg: Vec<f64>,
    /// Resonance peaks `(w, mag_db)` to mark with a dot and a `"28.84 rad/s, -17.9 dB"` label.
    pub peaks: Vec<(f64, f64)>,
}

/// Draws one frequency response as a Bode plot of `width × height` pixels
/// ([`BODE_CHART_SIZE`] is a good default): magnitude in dB above phase in degrees,
/// over "Frequency (rad/s)" on a logarithmic axis of whole decades, with each resonance peak
/// `(w, mag_db)` marked by a dot and a label such as `"28.84 rad/s, -17.9 dB"`.
///
/// The curve is blue and has no legend; for several curves use [`bode_chart_multi`].
///
/// # Errors
///
/// As [`bode_chart_multi`].
pub fn bode_chart(
    title: &str,
    w: &[f64],
    mag_db: &[f64],
    phase_deg: &[f64],
    peaks: &[(f64, f64)],
    width: u32,
    height: u32,
) -> Result<String, PlotError> {
    let curve = BodeCurve {
        label: String::new(),
        w: w.to_vec(),
        mag_db: mag_db.to_vec(),
        phase_deg: phase_deg.to_vec(),
        peaks: peaks.to_vec(),
    };
    bode_chart_multi(title, std::slice::from_ref(&curve), width, height)
}

/// Draws several frequency responses on one Bode plot (see [`bode_chart`]), in palette
/// order (blue, red, …), with a legend on the magnitude panel listing the labelled curves.
/// The frequency grids of the curves need not be the same.
///
/// Each curve is one `<polyline>` per panel, with one vertex per frequency.
///
/// # Errors
///
/// [`PlotError::NoData`] without curves, [`PlotError::EmptySeries`],
/// [`PlotError::LengthMismatch`] (`w` against `mag_db` or `phase_deg`),
/// [`PlotError::NonFinite`], [`PlotError::NonPositiveLog`] (a frequency of a curve or a
/// peak that is not positive) and [`PlotError::TooSmall`].
pub fn bode_chart_multi(
    title: &str,
    curves: &[BodeCurve],
    width: u32,
    height: u32,
) -> Result<String, PlotError> {
    if curves.is_empty() {
        return Err(PlotError::NoData {
            what: "the Bode plot has no curve".into(),
        });
    }
    let mut mag = vec![];
    let mut phase = vec![];
    let mut notes = vec![];
    for (i, c) in curves.iter().enumerate() {
        let name = check::name("curve", i, &c.label);
        let colour = text::palette(i);
        let m = check::points(&name, ("w", &c.w), ("mag_db", &c.mag_db), true)?;
        let p = check::points(&name, ("w", &c.w), ("phase_deg", &c.phase_deg), true)?;
        for (k, &(pw, pm)) in c.peaks.iter().enumerate() {
            let peak = format!("{name}, peak {k}");
            check::finite(&peak, "w", &[pw])?;
            check::finite(&peak, "mag_db", &[pm])?;
            if pw <= 0.0 {
                return Err(PlotError::NonPositiveLog {
                    series: peak,
                    coordinate: "w",
                    index: k,
                    value: pw,
                });
            }
            notes.push(Note {
                x: pw,
                y: pm,
                text: peak_label(pw, pm),
                colour,
            });
        }
        let curve = |pts| Curve {
            label: c.label.clone(),
            pts,
            colour,
            dashed: false,
            dots: false,
        };
        mag.push(curve(m));
        phase.push(curve(p));
    }
    let spec = FigureSpec {
        title: title.to_string(),
        x_kind: XKind::Log,
        x_desc: "Frequency (rad/s)".into(),
        panels: vec![
            Panel {
                y_kind: YKind::Linear,
                y_desc: "Magnitude (dB)".into(),
                curves: mag,
                notes,
                zero_line: false,
                legend: true,
            },
            Panel {
                y_kind: YKind::Degrees,
                y_desc: "Phase (deg)".into(),
                curves: phase,
                notes: vec![],
                zero_line: false,
                legend: false,
            },
        ],
    };
    render::render(&spec, width, height)
}

/// `"28.84 rad/s, -17.9 dB"`: the frequency to four significant digits, the magnitude to a
/// tenth of a dB.
fn peak_label(w: f64, mag_db: f64) -> String {
    let decimals = (3 - w.abs().log10().floor() as i32).clamp(0, 6) as usize;
    let mag = format!("{mag_db:.1}");
    let mag = if mag == "-0.0" {
        "0.0".to_string()
    } else {
        mag
    };
    format!("{w:.decimals$} rad/s, {mag} dB")
}

#[cfg(test)]
mod tests {
    #[test]
    fn peak_labels_have_four_significant_digits() {
        assert_eq!(super::peak_label(28.8367, -17.93), "28.84 rad/s, -17.9 dB");
        assert_eq!(super::peak_label(3.38781, 2.0), "3.388 rad/s, 2.0 dB");
        assert_eq!(super::peak_label(1234.6, -0.01), "1235 rad/s, 0.0 dB");
    }
}
