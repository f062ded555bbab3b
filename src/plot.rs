//! SVG figures: time responses, Bode plots and mode shapes.
//!
//! Pure functions from data to an SVG document in a `String`; the caller writes the file.
//! Drawing goes through [plotters] with only its SVG backend, so text is emitted as SVG
//! `<text>` elements and no font files are needed: the viewer (a browser, Inkscape) lays the
//! text out with its own fonts. Layout (label areas, legend size, annotation boxes) uses an
//! estimate of the text width for Arial-like fonts, which is what the figures ask for.
//!
//! Three kinds of figure:
//!
//! * [`line_chart`]: one or more curves over a linear or logarithmic x axis, with a legend
//!   and optional labelled points ([`Marker`]). The report's Figures 4 and 5 are line charts
//!   of the twist θ1 − θ2 against time.
//! * [`bode_chart`] and [`bode_chart_multi`]: magnitude (dB) over phase (deg), stacked, on a
//!   shared logarithmic frequency axis in rad/s, resonance peaks marked (the report's
//!   Figure 6).
//! * [`mode_shapes_chart`]: mode shapes as polylines over the model's coordinates.
//!
//! Every function validates its data first and returns a [`PlotError`] naming the series and
//! the index of the first bad value; none panics on bad data.
//!
//! Look: a fixed colour palette (blue, red, then green, orange, purple, …: a series takes the
//! colour of its position unless [`SeriesStyle::colour`] says otherwise), a light grid (with
//! minor lines at 2…9 on a logarithmic axis), a frame, tick labels with a common number of
//! decimals (and a `×10ⁿ` factor above the axis for very small or very large values), and a
//! legend on a translucent white box in the corner that covers the least data (upper right
//! first); when every corner would cover data, the y range is extended upwards to make room.
//!
//! ```
//! use gearbox::plot::{line_chart, LineChart, Series, LINE_CHART_SIZE};
//!
//! let t: Vec<f64> = (0..=500).map(|i| i as f64 * 0.01).collect();
//! let y: Vec<f64> = t.iter().map(|&t| 1.0 - (-t).exp() * (10.0 * t).cos()).collect();
//! let chart = LineChart {
//!     title: "Step response".into(),
//!     x_label: "Time (s)".into(),
//!     y_label: "Twist (rad)".into(),
//!     series: vec![Series::new("T_m = 2 N-m", t, y)],
//!     log_x: false,
//!     log_y: false,
//!     markers: vec![],
//! };
//! let (w, h) = LINE_CHART_SIZE;
//! let svg = line_chart(&chart, w, h).unwrap();
//! assert!(svg.starts_with("<svg"));
//! // Bad data is an error, not a panic.
//! let mut bad = chart.clone();
//! bad.series[0].y[7] = f64::NAN;
//! assert!(line_chart(&bad, w, h).is_err());
//! ```

mod axis;
mod bode;
mod check;
mod figure;
mod layout;
mod line;
mod modes;
mod text;

pub use bode::{bode_chart, bode_chart_multi};
pub use line::line_chart;
pub use modes::mode_shapes_chart;

/// Default size (width, height) in pixels of a [`line_chart`].
pub const LINE_CHART_SIZE: (u32, u32) = (900, 560);
/// Default size (width, height) in pixels of a [`bode_chart`] or [`bode_chart_multi`].
pub const BODE_CHART_SIZE: (u32, u32) = (900, 720);
/// Default size (width, height) in pixels of a [`mode_shapes_chart`].
pub const MODE_SHAPES_SIZE: (u32, u32) = (900, 560);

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
    /// 5 brown, 6 pink, 7 grey; further indices wrap around).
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

/// Why a figure could not be drawn.
///
/// Data errors name the series (its label, or a description such as `"series 2"` when the
/// label is empty), the coordinate (`"x"`, `"y"`, `"w"`, `"mag_db"`, `"phase_deg"`,
/// `"shape"`) and the index of the first offending value.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// There is nothing to draw: no series, no curve, no mode or no coordinate.
    #[error("nothing to plot: {what}")]
    NoData {
        /// What is missing.
        what: String,
    },
    /// A series has no points.
    #[error("{series} has no points")]
    EmptySeries {
        /// The series.
        series: String,
    },
    /// The abscissae and ordinates of a series have different lengths.
    #[error("{series}: {x_len} abscissae but {y_len} {what} values")]
    LengthMismatch {
        /// The series.
        series: String,
        /// Which ordinate (`"y"`, `"mag_db"`, `"phase_deg"`, `"shape"`).
        what: &'static str,
        /// Number of abscissae (x, w, or coordinates of a mode shape).
        x_len: usize,
        /// Number of ordinates.
        y_len: usize,
    },
    /// A value is NaN or infinite.
    #[error("{series}: {coordinate}[{index}] = {value} is not finite")]
    NonFinite {
        /// The series.
        series: String,
        /// Which coordinate.
        coordinate: &'static str,
        /// Index of the first non-finite value.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A value on a logarithmic axis is zero or negative.
    #[error("{series}: {coordinate}[{index}] = {value} is not positive, on a logarithmic axis")]
    NonPositiveLog {
        /// The series.
        series: String,
        /// Which coordinate.
        coordinate: &'static str,
        /// Index of the first offending value.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The requested size leaves no room for the plot once titles and labels are placed.
    #[error("a {width}×{height} px figure is too small for its labels")]
    TooSmall {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
    },
    /// The plotting library failed (its message).
    #[error("plotting backend: {0}")]
    Backend(String),
}
