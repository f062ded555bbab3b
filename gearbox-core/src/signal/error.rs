//! Why a signal's text or table could not be read.

use std::path::PathBuf;

use thiserror::Error;

/// Why [`Signal::parse`](super::Signal::parse), [`Table::new`](super::Table::new) or
/// [`Table::from_csv`](super::Table::from_csv) failed. Each message is one line that says
/// what is wrong and where: the column (1-based, in characters) of the signal text, or the
/// file and line of a table.
#[derive(Debug, Error)]
pub enum SignalError {
    /// The text does not follow the grammar at `column`.
    #[error("column {column}: expected {expected}, found {found}")]
    Expected {
        /// Column of the offending token.
        column: usize,
        /// What the grammar allows there.
        expected: &'static str,
        /// The offending text, quoted, or "the end of the text".
        found: String,
    },

    /// A character that starts no token.
    #[error("column {column}: unexpected character `{character}`")]
    UnexpectedCharacter {
        /// Column of the character.
        column: usize,
        /// The character.
        character: char,
    },

    /// Text that starts like a number but is not one (`1.2.3`, `1e`, `3x`).
    #[error("column {column}: `{text}` is not a number")]
    BadNumber {
        /// Column where the text starts.
        column: usize,
        /// The text.
        text: String,
    },

    /// A number, or a number computed from the text, that is infinite or NaN (`1e999`, `inf`).
    #[error("column {column}: `{text}` is not a finite number")]
    NotFinite {
        /// Column where the text starts.
        column: usize,
        /// The text that gives it.
        text: String,
    },

    /// A name followed by `(` that is not one of the calls.
    #[error(
        "column {column}: unknown function `{name}`; the functions are step, ramp, sine, \
         chirp, pulse and const"
    )]
    UnknownFunction {
        /// Column of the name.
        column: usize,
        /// The name.
        name: String,
    },

    /// A name that is neither `pi`, a call nor `table:`.
    #[error(
        "column {column}: unknown name `{name}`; expected a number, `pi`, a call such as \
         `step(…)`, or `table:PATH`"
    )]
    UnknownName {
        /// Column of the name.
        column: usize,
        /// The name.
        name: String,
    },

    /// A call with the wrong number of arguments.
    #[error("column {column}: {function} takes {count} ({usage}), got {got}")]
    Arity {
        /// Column of the call's name.
        column: usize,
        /// The call, e.g. `"ramp"`.
        function: &'static str,
        /// How many arguments it takes, e.g. `"4 arguments"`.
        count: &'static str,
        /// Their names, e.g. `"start, end, from, to"`.
        usage: &'static str,
        /// How many it was given.
        got: usize,
    },

    /// A call argument that is not a number (arguments are numbers or arithmetic on them).
    #[error("column {column}: the arguments of {function} are numbers, not `{text}`")]
    ArgumentNotNumber {
        /// Column where the argument starts.
        column: usize,
        /// The call.
        function: &'static str,
        /// The argument's text.
        text: String,
    },

    /// Call arguments that are numbers but break the call's constraint.
    #[error("column {column}: {reason} in `{text}`")]
    InvalidArgument {
        /// Column of the call's name.
        column: usize,
        /// The whole call's text.
        text: String,
        /// The constraint, e.g. "end must be greater than start".
        reason: &'static str,
    },

    /// A `/` whose right operand is not a number.
    #[error("column {column}: `/` divides only by a number, not by `{text}`")]
    DivisorNotNumber {
        /// Column where the divisor starts.
        column: usize,
        /// The divisor's text.
        text: String,
    },

    /// A `/` by zero.
    #[error("column {column}: division by zero (`{text}`)")]
    DivisionByZero {
        /// Column where the divisor starts.
        column: usize,
        /// The divisor's text.
        text: String,
    },

    /// Parentheses, calls or signs nested deeper than the parser's limit.
    #[error("column {column}: nested deeper than {limit} levels")]
    TooDeep {
        /// Column where the limit was passed.
        column: usize,
        /// The limit.
        limit: usize,
    },

    /// `table:` without a path, or a quoted path without its closing quote.
    #[error("column {column}: {reason}")]
    BadPath {
        /// Column of `table:`.
        column: usize,
        /// What is wrong.
        reason: &'static str,
    },

    /// A table file that cannot be read.
    #[error("cannot read table file `{}`: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        #[source]
        error: std::io::Error,
    },

    /// A row of a table file that is not two finite numbers, or goes back in time.
    #[error("{}:{line}: {reason}, found `{text}`", path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// Line number, from 1.
        line: usize,
        /// The row's text (without its comment).
        text: String,
        /// What is wrong.
        reason: &'static str,
    },

    /// A table file without a single data row.
    #[error("{}: no `time,value` rows", path.display())]
    EmptyCsv {
        /// The file.
        path: PathBuf,
    },

    /// [`Table::new`](super::Table::new) without points.
    #[error("a table needs at least one (time, value) point")]
    EmptyTable,

    /// A point of [`Table::new`](super::Table::new) that is not finite or goes back in time.
    #[error("table point {index} ({time}, {value}): {reason}")]
    TablePoint {
        /// Position of the point, from 1.
        index: usize,
        /// Its time \[s\].
        time: f64,
        /// Its value.
        value: f64,
        /// What is wrong.
        reason: &'static str,
    },
}
