//! Tables of sampled signals in the MSL reference-result CSV format: comma separated, a
//! header of double-quoted names (`"time","J1.phi",…`), one row per sample, the first column
//! the time, non-decreasing (a time stamp repeats at every event and at the stop time).

use std::borrow::Cow;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// What is wrong with a CSV file or with the columns given to [`Table::new`].
///
/// The variants about a file name it and, where there is one, the line (1-based, as an
/// editor shows it).
#[derive(Debug, thiserror::Error)]
pub enum TubeError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A line is not CSV: a quoted field is not closed, or text follows its closing quote.
    #[error("{}:{line}: malformed CSV: {what}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// The line.
        line: usize,
        /// What is wrong.
        what: &'static str,
    },
    /// The file has no header line, so no time column (it is empty or blank).
    #[error("{}: no header line, so no time column", path.display())]
    NoTimeColumn {
        /// The file.
        path: PathBuf,
    },
    /// A data row has a different number of fields than the header has names.
    #[error(
        "{}:{line}: ragged row: {found} fields, but the header names {expected} columns",
        path.display()
    )]
    RaggedRow {
        /// The file.
        path: PathBuf,
        /// The row's line.
        line: usize,
        /// Number of names in the header.
        expected: usize,
        /// Number of fields in this row.
        found: usize,
    },
    /// A field does not parse as a number.
    #[error("{}:{line}: column `{column}`: `{text}` is not a number", path.display())]
    NotANumber {
        /// The file.
        path: PathBuf,
        /// The row's line.
        line: usize,
        /// The column's header name.
        column: String,
        /// The field as written (trimmed).
        text: String,
    },
    /// A time stamp is NaN or infinite.
    #[error("{}:{line}: time {time:?} is not finite", path.display())]
    TimeNotFinite {
        /// The file.
        path: PathBuf,
        /// The row's line.
        line: usize,
        /// The time stamp.
        time: f64,
    },
    /// The time decreases from one row to the next (repeated time stamps are allowed).
    #[error("{}:{line}: time decreases from {previous:?} to {time:?}", path.display())]
    TimeDecreasing {
        /// The file.
        path: PathBuf,
        /// The line of the later row.
        line: usize,
        /// The time of the row before.
        previous: f64,
        /// The time of this row.
        time: f64,
    },
    /// [`Table::new`] was given no columns: a table needs at least its time column.
    #[error("a table needs at least a time column, but no columns were given")]
    NoColumns,
    /// [`Table::new`] was given a different number of names and columns.
    #[error("{names} column names but {columns} columns")]
    ColumnCount {
        /// Number of names.
        names: usize,
        /// Number of columns.
        columns: usize,
    },
    /// [`Table::new`] was given a column whose length differs from the time column's.
    #[error("column `{name}` has {len} rows, but the time column `{time}` has {expected}")]
    ColumnLength {
        /// The column's name.
        name: String,
        /// Its length.
        len: usize,
        /// The time column's name.
        time: String,
        /// The time column's length.
        expected: usize,
    },
    /// [`Table::new`] was given a time column that is not finite and non-decreasing.
    #[error(
        "time column, row {row} (0-based): {time:?} after {previous:?} is not a finite, non-decreasing time"
    )]
    TimeOrder {
        /// Index of the offending row.
        row: usize,
        /// The time of the row before (NaN for row 0).
        previous: f64,
        /// The time of this row.
        time: f64,
    },
}

/// Sampled signals: named columns of equal length, the first the time.
///
/// The invariant, checked by [`Table::new`], [`Table::read_csv`] and [`Table::parse_csv`]:
/// at least one column, as many names as columns, all columns as long as the first, and the
/// first (the time) finite and non-decreasing. Code that edits the public fields keeps it.
/// Names need not be unique; lookups by name take the first match.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names from the header, `names[0]` the time's (`"time"` in MSL files).
    pub names: Vec<String>,
    /// The samples, `columns[k]` the column named `names[k]`, `columns[0]` the time.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// A table from names and columns; fails unless the invariant of [`Table`] holds.
    pub fn new(names: Vec<String>, columns: Vec<Vec<f64>>) -> Result<Table, TubeError> {
        if names.len() != columns.len() {
            return Err(TubeError::ColumnCount {
                names: names.len(),
                columns: columns.len(),
            });
        }
        let Some(time) = columns.first() else {
            return Err(TubeError::NoColumns);
        };
        for (name, column) in names.iter().zip(&columns) {
            if column.len() != time.len() {
                return Err(TubeError::ColumnLength {
                    name: name.clone(),
                    len: column.len(),
                    time: names[0].clone(),
                    expected: time.len(),
                });
            }
        }
        let mut previous = f64::NAN;
        for (row, &t) in time.iter().enumerate() {
            if !t.is_finite() || t < previous {
                return Err(TubeError::TimeOrder {
                    row,
                    previous,
                    time: t,
                });
            }
            previous = t;
        }
        Ok(Table { names, columns })
    }

    /// Reads an MSL-format CSV file (see [`Table::parse_csv`] for what is accepted).
    pub fn read_csv(path: impl AsRef<Path>) -> Result<Table, TubeError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|source| TubeError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Table::parse_csv(&text, path)
    }

    /// Parses MSL-format CSV text; `path` only names the source in errors.
    ///
    /// One record per line (LF or CRLF; empty lines skipped), fields separated by commas,
    /// names and numbers bare or in double quotes, spaces around a field ignored, numbers as
    /// Rust's `f64::from_str` reads them (so `nan` and `inf` too, which Python's `float()`
    /// also takes; the time, though, must be finite and non-decreasing). Every MSL file
    /// reads as `tube_compare.py` reads it. A header without rows gives an empty table.
    pub fn parse_csv(text: &str, path: impl AsRef<Path>) -> Result<Table, TubeError> {
        let path = path.as_ref();
        let mut lines = (text.split('\n').enumerate())
            .map(|(i, l)| (i + 1, l.strip_suffix('\r').unwrap_or(l)))
            .filter(|(_, l)| !l.is_empty());
        let malformed = |line, what| TubeError::Malformed {
            path: path.to_path_buf(),
            line,
            what,
        };
        let Some((line, header)) = lines.next() else {
            return Err(TubeError::NoTimeColumn {
                path: path.to_path_buf(),
            });
        };
        let names: Vec<String> = fields(header)
            .map_err(|what| malformed(line, what))?
            .into_iter()
            .map(String::from)
            .collect();
        let mut columns = vec![Vec::new(); names.len()];
        for (line, row) in lines {
            let row = fields(row).map_err(|what| malformed(line, what))?;
            if row.len() != names.len() {
                return Err(TubeError::RaggedRow {
                    path: path.to_path_buf(),
                    line,
                    expected: names.len(),
                    found: row.len(),
                });
            }
            for ((field, name), column) in row.iter().zip(&names).zip(&mut columns) {
                let value: f64 = field.parse().map_err(|_| TubeError::NotANumber {
                    path: path.to_path_buf(),
                    line,
                    column: name.clone(),
                    text: field.to_string(),
                })?;
                column.push(value);
            }
            let time = &columns[0];
            let t = time[time.len() - 1];
            if !t.is_finite() {
                return Err(TubeError::TimeNotFinite {
                    path: path.to_path_buf(),
                    line,
                    time: t,
                });
            }
            if let [.., previous, _] = time[..]
                && t < previous
            {
                return Err(TubeError::TimeDecreasing {
                    path: path.to_path_buf(),
                    line,
                    previous,
                    time: t,
                });
            }
        }
        Ok(Table { names, columns })
    }

    /// The table as MSL-format CSV text: the header's names in double quotes (a `"` in a
    /// name doubled), the numbers in Rust's shortest round-trip form (`{:?}`: `0.0`,
    /// `0.0005`, `1e-7`), LF line ends. [`Table::parse_csv`] reads it back bit for bit.
    pub fn to_csv_string(&self) -> String {
        let mut out = String::new();
        for (k, name) in self.names.iter().enumerate() {
            let sep = if k == 0 { "" } else { "," };
            let _ = write!(out, "{sep}\"{}\"", name.replace('"', "\"\""));
        }
        out.push('\n');
        for row in 0..self.time().len() {
            for (k, column) in self.columns.iter().enumerate() {
                let sep = if k == 0 { "" } else { "," };
                let _ = write!(out, "{sep}{:?}", column[row]);
            }
            out.push('\n');
        }
        out
    }

    /// The first column named `name`, if any.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        let k = self.names.iter().position(|n| n == name)?;
        self.columns.get(k).map(Vec::as_slice)
    }

    /// The time column (the first; empty if the fields were emptied).
    pub fn time(&self) -> &[f64] {
        self.columns.first().map_or(&[], Vec::as_slice)
    }
}

/// The fields of one CSV line, trimmed of spaces; a field in double quotes may hold commas
/// and doubled quotes (`""` for `"`). Records spanning lines are not supported: the MSL
/// files have none.
fn fields(line: &str) -> Result<Vec<Cow<'_, str>>, &'static str> {
    let mut out = Vec::new();
    let mut rest = line;
    loop {
        rest = rest.trim_start_matches([' ', '\t']);
        if let Some(quoted) = rest.strip_prefix('"') {
            let mut value = String::new();
            let mut chars = quoted.char_indices();
            let after = loop {
                match chars.next() {
                    None => return Err("a quoted field is not closed"),
                    Some((i, '"')) => {
                        if quoted[i + 1..].starts_with('"') {
                            value.push('"');
                            chars.next();
                        } else {
                            break &quoted[i + 1..];
                        }
                    }
                    Some((_, c)) => value.push(c),
                }
            };
            out.push(Cow::Owned(value));
            rest = after.trim_start_matches([' ', '\t']);
            if !(rest.is_empty() || rest.starts_with(',')) {
                return Err("text after a closing quote");
            }
        } else {
            let end = rest.find(',').unwrap_or(rest.len());
            out.push(Cow::Borrowed(rest[..end].trim_end_matches([' ', '\t'])));
            rest = &rest[end..];
        }
        match rest.strip_prefix(',') {
            Some(next) => rest = next,
            None => return Ok(out),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MSL_LIKE: &str = "\"time\",\"J1.phi\",\"clutch1.mode\"\n\
                            0,0,-1\n\
                            0.00050000000000000001,0.0049987578155930188,-1\n\
                            0.5,1.25e-3,-1\n\
                            0.5,1.25e-3,0\n\
                            1.5,-2.5,0\n\
                            1.5,-2.5,0\n";

    #[test]
    fn reads_the_msl_format_with_repeated_time_stamps() {
        let t = Table::parse_csv(MSL_LIKE, "mem.csv").unwrap();
        assert_eq!(t.names, ["time", "J1.phi", "clutch1.mode"]);
        assert_eq!(t.time(), [0.0, 0.0005, 0.5, 0.5, 1.5, 1.5]);
        assert_eq!(t.column("J1.phi").unwrap()[1], 0.004998757815593019);
        assert_eq!(
            t.column("clutch1.mode").unwrap(),
            [-1.0, -1.0, -1.0, 0.0, 0.0, 0.0]
        );
        assert_eq!(t.column("J1.w"), None);
    }

    #[test]
    fn accepts_crlf_blank_lines_spaces_and_a_header_alone() {
        let t = Table::parse_csv("\"time\", \"y\"\r\n\r\n0, 1\r\n1 ,2\r\n", "x").unwrap();
        assert_eq!(t.columns, [vec![0.0, 1.0], vec![1.0, 2.0]]);
        let t = Table::parse_csv("time,y\n", "x").unwrap();
        assert_eq!(t.columns, [Vec::<f64>::new(), Vec::new()]);
    }

    #[test]
    fn writes_what_it_reads_bit_for_bit() {
        let values = [
            0.0,
            -0.0,
            0.1 + 0.2,
            1e-300,
            5e-324,
            -1.7976931348623157e308,
            1e16,
        ];
        let t = Table::new(
            vec!["time".into(), "odd \"name\", with comma".into()],
            vec![
                (0..values.len()).map(|i| i as f64).collect(),
                values.to_vec(),
            ],
        )
        .unwrap();
        let text = t.to_csv_string();
        assert!(text.starts_with("\"time\",\"odd \"\"name\"\", with comma\"\n0.0,0.0\n1.0,-0.0\n"));
        let back = Table::parse_csv(&text, "x").unwrap();
        assert_eq!(back.names, t.names);
        for (a, b) in back.columns[1].iter().zip(&values) {
            assert_eq!(a.to_bits(), b.to_bits());
        }
        // And the MSL text itself survives a write and a read.
        let msl = Table::parse_csv(MSL_LIKE, "x").unwrap();
        assert_eq!(Table::parse_csv(&msl.to_csv_string(), "x").unwrap(), msl);
    }

    #[test]
    fn errors_name_the_file_the_line_and_the_fault() {
        let err = |text: &str| Table::parse_csv(text, "dir/r.csv").unwrap_err().to_string();
        assert_eq!(
            err("\"time\",\"y\"\n0,1\n1,2,3\n"),
            "dir/r.csv:3: ragged row: 3 fields, but the header names 2 columns"
        );
        assert_eq!(
            err("\"time\",\"y\"\n0,1\n\n1,one\n"),
            "dir/r.csv:4: column `y`: `one` is not a number"
        );
        assert_eq!(err(""), "dir/r.csv: no header line, so no time column");
        assert_eq!(
            err("\"time\",\"y\n"),
            "dir/r.csv:1: malformed CSV: a quoted field is not closed"
        );
        assert_eq!(
            err("time,y\n\n0,\"1\"2\n"),
            "dir/r.csv:3: malformed CSV: text after a closing quote"
        );
        assert_eq!(err("\n\n"), "dir/r.csv: no header line, so no time column");
        assert_eq!(
            err("time,y\n0,1\n1,1\n0.5,1\n"),
            "dir/r.csv:4: time decreases from 1.0 to 0.5"
        );
        assert_eq!(
            err("time,y\n0,1\nnan,1\n"),
            "dir/r.csv:3: time NaN is not finite"
        );
        let missing = Table::read_csv("/nonexistent/r.csv")
            .unwrap_err()
            .to_string();
        assert!(
            missing.starts_with("cannot read /nonexistent/r.csv: "),
            "{missing}"
        );
    }

    #[test]
    fn the_constructor_checks_the_invariant() {
        let names = |n: &[&str]| n.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert!(matches!(
            Table::new(vec![], vec![]),
            Err(TubeError::NoColumns)
        ));
        let e = Table::new(names(&["time", "y"]), vec![vec![0.0]]).unwrap_err();
        assert_eq!(e.to_string(), "2 column names but 1 columns");
        let e = Table::new(names(&["t", "y"]), vec![vec![0.0, 1.0], vec![0.0]]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "column `y` has 1 rows, but the time column `t` has 2"
        );
        let e = Table::new(names(&["t"]), vec![vec![0.0, 1.0, 1.0, 0.5]]).unwrap_err();
        assert!(matches!(e, TubeError::TimeOrder { row: 3, .. }), "{e}");
        let e = Table::new(names(&["t"]), vec![vec![f64::NAN]]).unwrap_err();
        assert!(matches!(e, TubeError::TimeOrder { row: 0, .. }), "{e}");
        let t = Table::new(names(&["t", "y"]), vec![vec![0.0, 1.0, 1.0], vec![3.0; 3]]).unwrap();
        assert_eq!(t.column("y"), Some(&[3.0; 3][..]));
    }
}
