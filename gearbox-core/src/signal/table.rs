//! Piecewise-linear tables of `(time, value)` points, and the CSV files they are read from.

use std::path::{Path, PathBuf};

use super::SignalError;

/// A piecewise-linear signal through `(time, value)` points.
///
/// Times never decrease. Between two points of different times the value is interpolated
/// linearly; a time given twice is a jump, the later point's value holding from that time on.
/// Before the first point the value is the first value, after the last the last.
#[derive(Clone, Debug)]
pub struct Table {
    times: Vec<f64>,
    values: Vec<f64>,
    path: Option<PathBuf>,
}

/// Tables are equal when their points are; the file they came from does not count.
impl PartialEq for Table {
    fn eq(&self, other: &Table) -> bool {
        self.times == other.times && self.values == other.values
    }
}

impl Table {
    /// A table through `points` `(time \[s\], value)`.
    ///
    /// Fails with [`SignalError::EmptyTable`] for no points and [`SignalError::TablePoint`]
    /// for a time or value that is not finite or a time before the previous point's.
    ///
    /// ```
    /// use gearbox_core::Table;
    /// let t = Table::new([(0.0, 0.0), (1.0, 10.0), (1.0, 20.0)]).unwrap();
    /// assert_eq!(t.value(0.5), 5.0);
    /// assert_eq!(t.value(1.0), 20.0); // the jump's later value holds from t = 1 on
    /// ```
    pub fn new(points: impl IntoIterator<Item = (f64, f64)>) -> Result<Table, SignalError> {
        let (times, values): (Vec<f64>, Vec<f64>) = points.into_iter().unzip();
        if times.is_empty() {
            return Err(SignalError::EmptyTable);
        }
        for (i, (&time, &value)) in times.iter().zip(&values).enumerate() {
            let reason = if !time.is_finite() {
                "the time is not finite"
            } else if !value.is_finite() {
                "the value is not finite"
            } else if i > 0 && time < times[i - 1] {
                "the time is before the previous point's"
            } else {
                continue;
            };
            return Err(SignalError::TablePoint {
                index: i + 1,
                time,
                value,
                reason,
            });
        }
        Ok(Table {
            times,
            values,
            path: None,
        })
    }

    /// Reads a table from a CSV file of two columns, time \[s\] and value.
    ///
    /// Columns are separated by a comma, a semicolon (when the line holds one) or else by
    /// whitespace; fields may be wrapped in double quotes; `#` starts a comment to the end of
    /// the line; blank lines are skipped; the first row is a header and skipped when none of
    /// its fields is a number. Errors name the file and the line: [`SignalError::Io`],
    /// [`SignalError::Csv`] (a row that is not two finite numbers, or a time before the
    /// previous row's), [`SignalError::EmptyCsv`].
    pub fn from_csv(path: impl AsRef<Path>) -> Result<Table, SignalError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|error| SignalError::Io {
            path: path.to_path_buf(),
            error,
        })?;
        let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
        let csv_error = |line: usize, text: &str, reason: &'static str| SignalError::Csv {
            path: path.to_path_buf(),
            line,
            text: text.trim().to_string(),
            reason,
        };
        let (mut times, mut values) = (Vec::new(), Vec::new());
        let mut first_row = true;
        for (index, raw) in text.lines().enumerate() {
            let line = index + 1;
            let row = raw.split('#').next().unwrap_or("").trim();
            if row.is_empty() {
                continue;
            }
            let fields: Vec<&str> = if row.contains(',') {
                row.split(',').collect()
            } else if row.contains(';') {
                row.split(';').collect()
            } else {
                row.split_whitespace().collect()
            };
            let numbers: Vec<Option<f64>> = fields
                .iter()
                .map(|f| f.trim().trim_matches('"').trim().parse::<f64>().ok())
                .collect();
            let header = first_row && numbers.iter().all(Option::is_none);
            first_row = false;
            if header {
                continue;
            }
            let [Some(time), Some(value)] = numbers[..] else {
                let reason = if fields.len() == 2 {
                    "expected two numbers `time,value`"
                } else {
                    "expected two columns `time,value`"
                };
                return Err(csv_error(line, row, reason));
            };
            if !time.is_finite() || !value.is_finite() {
                return Err(csv_error(
                    line,
                    row,
                    "the time and the value must be finite",
                ));
            }
            if times.last().is_some_and(|&last| time < last) {
                return Err(csv_error(
                    line,
                    row,
                    "the time is before the previous row's",
                ));
            }
            times.push(time);
            values.push(value);
        }
        if times.is_empty() {
            return Err(SignalError::EmptyCsv {
                path: path.to_path_buf(),
            });
        }
        Ok(Table {
            times,
            values,
            path: Some(path.to_path_buf()),
        })
    }

    /// The points' times \[s\], never decreasing.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The points' values, in the order of [`times`](Self::times).
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The file the table was read from, if it was.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// The value at `t` \[s\].
    pub fn value(&self, t: f64) -> f64 {
        self.value_and_derivative(t).0
    }

    /// The value at `t` \[s\] and the right-derivative (the slope of the segment that starts at
    /// or before `t`; 0 outside the points).
    pub fn value_and_derivative(&self, t: f64) -> (f64, f64) {
        // Points at or before t; the last of them starts the segment (the later one of a jump).
        let n = self.times.partition_point(|&ti| ti <= t);
        if n == 0 {
            return (self.values[0], 0.0);
        }
        if n == self.times.len() {
            return (self.values[n - 1], 0.0);
        }
        let (t0, t1) = (self.times[n - 1], self.times[n]);
        let (v0, v1) = (self.values[n - 1], self.values[n]);
        let slope = (v1 - v0) / (t1 - t0);
        (v0 + slope * (t - t0), slope)
    }
}
