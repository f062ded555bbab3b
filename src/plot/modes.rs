//! [`mode_shapes_chart`]: mode shapes over the model's coordinates.

use super::check;
use super::error::PlotError;
use super::render;
use super::spec::{Curve, FigureSpec, Panel, XKind, YKind};
use super::text;

/// Default size (width, height) in pixels of a [`mode_shapes_chart`].
pub const MODE_SHAPES_SIZE: (u32, u32) = (900, 560);

/// Draws mode shapes as an SVG document of `width × height` pixels
/// ([`MODE_SHAPES_SIZE`] is a good default): each mode is a polyline with a dot at
/// every coordinate, x the coordinate's position (tick labels: `coords`), y its amplitude,
/// plotted as given (normalise before calling, for instance to a largest component of 1).
/// A line marks zero amplitude, so the nodes of each mode show; the legend lists the mode
/// labels (`"mode 2: 28.87 rad/s"`).
///
/// # Errors
///
/// [`PlotError::NoData`] without coordinates or modes, [`PlotError::LengthMismatch`] when a
/// shape does not have one value per coordinate, [`PlotError::NonFinite`], and
/// [`PlotError::TooSmall`].
pub fn mode_shapes_chart(
    title: &str,
    coords: &[String],
    modes: &[(String, Vec<f64>)],
    width: u32,
    height: u32,
) -> Result<String, PlotError> {
    if coords.is_empty() {
        return Err(PlotError::NoData {
            what: "no coordinates for the mode shapes".into(),
        });
    }
    if modes.is_empty() {
        return Err(PlotError::NoData {
            what: "no mode shapes".into(),
        });
    }
    let positions: Vec<f64> = (0..coords.len()).map(|i| i as f64).collect();
    let curves = modes
        .iter()
        .enumerate()
        .map(|(i, (label, shape))| {
            let name = check::name("mode", i, label);
            Ok(Curve {
                label: label.clone(),
                pts: check::points(&name, ("x", &positions), ("shape", shape), false)?,
                colour: text::palette(i),
                dashed: false,
                dots: true,
            })
        })
        .collect::<Result<Vec<_>, PlotError>>()?;
    let spec = FigureSpec {
        title: title.to_string(),
        x_kind: XKind::Category(coords.to_vec()),
        x_desc: "Coordinate".into(),
        panels: vec![Panel {
            y_kind: YKind::Linear,
            y_desc: "Normalised amplitude".into(),
            curves,
            notes: vec![],
            zero_line: true,
            legend: true,
        }],
    };
    render::render(&spec, width, height)
}
