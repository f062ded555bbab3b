//! [`PlotError`]: why a figure could not be drawn. It depends on nothing else in the module,
//! so every stage (checking, layout, rendering) can return it.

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
