//! [`line_chart`]: curves over one x axis. Its input ([`LineChart`] of [`Series`] and
//! [`Marker`]s) is checked here and turned into a one-panel [`FigureSpec`] for the renderer.

use super::check;
use super::error::PlotError;
use super::render;
use super::spec::{Curve, FigureSpec, Note, Panel, XKind, YKind};
use super::text::{self, INK};

/// Default size (width, height) in pixels of a [`line_chart`].
pub const LINE_CHART_SIZE: (u32, u32) = (900, 560);

/// One curve of a [`LineChart`]: points `(x[i], y[i])` joined in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend text; an empty label leaves the series out of the legend.
    pub label: String,
    /// Abscissae (positive on a logarithmic axis).
    pub x: Vec<f64>,
    /// Ordinates, as many as `x`.
    pub y: Vec<f64>,
    /// Colour and dash pattern.
    pub style: SeriesStyle,
}

impl Series {
    /// A solid series in the colour of its position in the chart.
    pub fn new(label: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            style: SeriesStyle::default(),
        }
    }

    /// The same series drawn dashed (for a linearised overlay, say).
    pub fn dashed(mut self) -> Self {
        self.style.dashed = true;
        self
    }

    /// The same series in palette colour `index` (0 blue, 1 red, 2 green, 3 orange, 4 purple,
    /// 5 brown, 6 pink, 7 grey, 8 cyan, 9 olive, 10 navy, 11 maroon, 12 light green, 13 gold;
    /// further indices wrap around).
    pub fn colour(mut self, index: usize) -> Self {
        self.style.colour = Some(index);
        self
    }
}

/// How a [`Series`] is drawn. The default is solid, in the colour of the series' position.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SeriesStyle {
    /// Palette index (see [`Series::colour`]); `None` takes the series' position in
    /// [`LineChart::series`].
    pub colour: Option<usize>,
    /// Draw the line dashed (an SVG `stroke-dasharray`, so still one `<polyline>`).
    pub dashed: bool,
}

/// A labelled point: a dot at `(x, y)` with a short text beside it (a resonance peak, a
/// sweep point).
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Abscissa (positive on a logarithmic axis).
    pub x: f64,
    /// Ordinate.
    pub y: f64,
    /// Text shown next to the dot in a box; keep it short. Empty: the dot alone.
    pub label: String,
}

/// A chart of curves over one x axis: see [`line_chart`].
#[derive(Clone, Debug, PartialEq)]
pub struct LineChart {
    /// Title above the plot; may be empty.
    pub title: String,
    /// X axis description, with its unit: `"Time (s)"`.
    pub x_label: String,
    /// Y axis description, with its unit: `"θ1 − θ2 (rad)"`.
    pub y_label: String,
    /// The curves, drawn in order (later ones on top); at least one.
    pub series: Vec<Series>,
    /// Logarithmic x axis (decades, minor grid at 2…9); every x must then be positive.
    pub log_x: bool,
    /// Logarithmic y axis in whole decades (every ordinate must be positive).
    pub log_y: bool,
    /// Labelled points drawn over the curves.
    pub markers: Vec<Marker>,
}

/// Draws `c` as an SVG document of `width × height` pixels ([`LINE_CHART_SIZE`] is a
/// good default).
///
/// Each series is one `<polyline>` with one vertex per data point, in the palette colour of
/// its position (or its [`SeriesStyle`]); later series are drawn on top. The x axis
/// spans exactly the data (or whole decades when [`LineChart::log_x`]); the y axis is the
/// data range rounded out to ticks. Series with a label are listed in the legend; markers are
/// drawn as dots with their label in a box beside them.
///
/// # Errors
///
/// [`PlotError::NoData`] without series, [`PlotError::EmptySeries`],
/// [`PlotError::LengthMismatch`] (x and y of a series), [`PlotError::NonFinite`],
/// [`PlotError::NonPositiveLog`] (an x of a series or a marker on a logarithmic axis), and
/// [`PlotError::TooSmall`] when the size leaves no room for the plot.
pub fn line_chart(c: &LineChart, width: u32, height: u32) -> Result<String, PlotError> {
    if c.series.is_empty() {
        return Err(PlotError::NoData {
            what: "the chart has no series".into(),
        });
    }
    let curves = c
        .series
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let name = check::name("series", i, &s.label);
            Ok(Curve {
                label: s.label.clone(),
                pts: check::points(&name, ("x", &s.x), ("y", &s.y), c.log_x)?,
                // (log_y positivity is checked just below)
                colour: text::palette(s.style.colour.unwrap_or(i)),
                dashed: s.style.dashed,
                dots: false,
            })
        })
        .collect::<Result<Vec<_>, PlotError>>()?;
    if c.log_y {
        for (i, s) in c.series.iter().enumerate() {
            check::positive(&check::name("series", i, &s.label), "y", &s.y)?;
        }
    }
    let notes = c
        .markers
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let name = check::name("marker", i, &m.label);
            let (x, y) = check::point(&name, m.x, m.y, c.log_x)?;
            if c.log_y {
                check::positive(&name, "y", &[y])?;
            }
            Ok(Note {
                x,
                y,
                text: m.label.clone(),
                colour: INK,
            })
        })
        .collect::<Result<Vec<_>, PlotError>>()?;
    let spec = FigureSpec {
        title: c.title.clone(),
        x_kind: if c.log_x { XKind::Log } else { XKind::Linear },
        x_desc: c.x_label.clone(),
        panels: vec![Panel {
            y_kind: if c.log_y { YKind::Log } else { YKind::Linear },
            y_desc: c.y_label.clone(),
            curves,
            notes,
            zero_line: false,
            legend: true,
        }],
    };
    render::render(&spec, width, height)
}
