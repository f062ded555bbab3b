//! Validation of the data before anything is drawn: every chart function turns its input
//! into checked `(x, y)` points here, so the drawing code never sees NaN, an empty series or
//! a non-positive value on a logarithmic axis.

use super::error::PlotError;

/// The name used in errors for series `index` with `label`.
pub(crate) fn name(kind: &str, index: usize, label: &str) -> String {
    if label.is_empty() {
        format!("{kind} {index}")
    } else {
        format!("{kind} {index} (`{label}`)")
    }
}

/// Checks one curve and returns its points.
///
/// `x_name` and `y_name` name the coordinates in errors (`"x"`/`"y"`, `"w"`/`"mag_db"`…);
/// `log_x`: the abscissae must be positive.
pub(crate) fn points(
    series: &str,
    (x_name, x): (&'static str, &[f64]),
    (y_name, y): (&'static str, &[f64]),
    log_x: bool,
) -> Result<Vec<(f64, f64)>, PlotError> {
    if x.len() != y.len() {
        return Err(PlotError::LengthMismatch {
            series: series.to_string(),
            what: y_name,
            x_len: x.len(),
            y_len: y.len(),
        });
    }
    if x.is_empty() {
        return Err(PlotError::EmptySeries {
            series: series.to_string(),
        });
    }
    finite(series, x_name, x)?;
    finite(series, y_name, y)?;
    if log_x {
        positive(series, x_name, x)?;
    }
    Ok(x.iter().copied().zip(y.iter().copied()).collect())
}

/// Checks one labelled point.
pub(crate) fn point(series: &str, x: f64, y: f64, log_x: bool) -> Result<(f64, f64), PlotError> {
    finite(series, "x", &[x])?;
    finite(series, "y", &[y])?;
    if log_x {
        positive(series, "x", &[x])?;
    }
    Ok((x, y))
}

/// The first non-finite value is an error.
pub(crate) fn finite(series: &str, coordinate: &'static str, v: &[f64]) -> Result<(), PlotError> {
    match v.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(PlotError::NonFinite {
            series: series.to_string(),
            coordinate,
            index,
            value: v[index],
        }),
        None => Ok(()),
    }
}

/// The first value that is zero or negative is an error (for a logarithmic axis).
pub(crate) fn positive(series: &str, coordinate: &'static str, v: &[f64]) -> Result<(), PlotError> {
    match v.iter().position(|&v| v <= 0.0) {
        Some(index) => Err(PlotError::NonPositiveLog {
            series: series.to_string(),
            coordinate,
            index,
            value: v[index],
        }),
        None => Ok(()),
    }
}
