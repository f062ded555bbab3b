//! The command-line form of a signal: a recursive-descent parser over the grammar of
//! [`Signal::grammar`] (tokens from `lex.rs`), and the checks of each call's arguments.
//!
//! The tree the parser builds is the one [`Display`](std::fmt::Display) prints back: a
//! literal number (with its signs) times something is a [`Signal::Scale`], any other `a * b`
//! a [`Signal::Product`]; `a / c` is `Scale(1/c, a)`; `a + b − c` is one flat
//! [`Signal::Sum`] whose subtracted terms are negated literals or `Scale(-1, …)`;
//! parentheses group without adding a node.

use std::f64::consts::PI;
use std::path::Path;
use std::str::FromStr;

use super::lex::{Kind, Token, column, lex};
use super::{Signal, SignalError, Table};

/// Deepest nesting of parentheses, signs and products the parser accepts: it recurses, and
/// the signal it builds is evaluated and dropped recursively.
const MAX_DEPTH: usize = 100;

const GRAMMAR: &str = "\
expr   := term (('+' | '-') term)*
term   := factor (('*' | '/') factor)*        // '/' only by a number
factor := NUMBER | 'pi' | '-' factor | '(' expr ')' | CALL | 'table:' PATH
CALL   := step(time, before, after) | ramp(start, end, from, to)
        | sine(offset, amplitude, freq_hz [, phase_rad [, start]])
        | chirp(offset, amplitude, f0_hz, f1_hz, duration)
        | pulse(start, period, width, low, high) | const(v)
NUMBER := a decimal literal as Rust writes an f64: 30, 2.5, .5, 1e-3, 1_000.5, 2f64
PATH   := the text up to the next whitespace or ')', or \"a quoted path\"

Call arguments are numbers: NUMBER, pi, and + - * / ( ) on them; they must be finite.
Times in s, frequencies in Hz, phases in rad. ramp needs end > start, chirp duration > 0,
pulse period > 0 and 0 <= width <= period. step is `before` for t < time, `after` from it
on; sine and chirp hold `offset` before their start (chirp starts at t = 0 and holds f1
after `duration`); pulse is `high` for the first `width` s of each period from `start`.
A table file has two columns time,value (comma, semicolon or whitespace separated, `#`
comments, an optional header row); a relative PATH is read from the base directory.";

struct Call {
    name: &'static str,
    usage: &'static str,
    count: &'static str,
    min: usize,
    max: usize,
}

const CALLS: [Call; 6] = [
    Call {
        name: "step",
        usage: "time, before, after",
        count: "3 arguments",
        min: 3,
        max: 3,
    },
    Call {
        name: "ramp",
        usage: "start, end, from, to",
        count: "4 arguments",
        min: 4,
        max: 4,
    },
    Call {
        name: "sine",
        usage: "offset, amplitude, freq_hz [, phase_rad [, start]]",
        count: "3 to 5 arguments",
        min: 3,
        max: 5,
    },
    Call {
        name: "chirp",
        usage: "offset, amplitude, f0_hz, f1_hz, duration",
        count: "5 arguments",
        min: 5,
        max: 5,
    },
    Call {
        name: "pulse",
        usage: "start, period, width, low, high",
        count: "5 arguments",
        min: 5,
        max: 5,
    },
    Call {
        name: "const",
        usage: "value",
        count: "1 argument",
        min: 1,
        max: 1,
    },
];

impl Signal {
    /// Parses the command-line form of a signal (grammar: [`Signal::grammar`]); a relative
    /// `table:` path is read from `base_dir`.
    ///
    /// Fails with a [`SignalError`] whose message gives the column and the offending text,
    /// or, for a table, the file and line. Never panics.
    ///
    /// ```
    /// use std::path::Path;
    /// use gearbox_core::Signal;
    /// let s = Signal::parse("sine(0, 200, 15.915494309189533) * step(0.5, 1, 0)", Path::new("."))
    ///     .unwrap();
    /// assert!((s.value(0.25) - 200.0 * (100.0f64 * 0.25).sin()).abs() < 1e-9);
    /// assert_eq!(s.value(0.5), 0.0);
    /// let e = Signal::parse("ramp(0, 1, 30)", Path::new(".")).unwrap_err();
    /// assert_eq!(e.to_string(), "column 1: ramp takes 4 arguments (start, end, from, to), got 3");
    /// ```
    pub fn parse(text: &str, base_dir: &Path) -> Result<Signal, SignalError> {
        let tokens = lex(text)?;
        let mut parser = Parser {
            text,
            tokens,
            pos: 0,
            depth: 0,
            base_dir,
        };
        let node = parser.expr()?;
        let token = parser.next();
        if token.kind != Kind::End {
            return Err(parser.expected("an operator (+ - * /) or the end of the text", token));
        }
        Ok(node.signal)
    }

    /// The grammar of [`Signal::parse`], for `--help` and the README.
    pub fn grammar() -> &'static str {
        GRAMMAR
    }
}

/// Parses with the current directory as the base of relative table paths.
impl FromStr for Signal {
    type Err = SignalError;
    fn from_str(text: &str) -> Result<Signal, SignalError> {
        Signal::parse(text, Path::new("."))
    }
}

/// A parsed piece: its signal, whether it is a literal number (`2`, `-2.5`, `pi`: a literal
/// times something is a [`Signal::Scale`]), its byte range and its tree depth.
struct Node {
    signal: Signal,
    literal: bool,
    start: usize,
    end: usize,
    depth: usize,
}

struct Parser<'a> {
    text: &'a str,
    tokens: Vec<Token<'a>>,
    pos: usize,
    depth: usize,
    base_dir: &'a Path,
}

impl<'a> Parser<'a> {
    fn peek(&self) -> Token<'a> {
        self.tokens[self.pos.min(self.tokens.len() - 1)]
    }

    fn next(&mut self) -> Token<'a> {
        let token = self.peek();
        if token.kind != Kind::End {
            self.pos += 1;
        }
        token
    }

    fn expected(&self, expected: &'static str, token: Token<'_>) -> SignalError {
        let found = if token.kind == Kind::End {
            "the end of the text".to_string()
        } else {
            format!("`{}`", &self.text[token.start..token.end])
        };
        SignalError::Expected {
            column: column(self.text, token.start),
            expected,
            found,
        }
    }

    fn too_deep(&self, at: usize, depth: usize) -> Result<(), SignalError> {
        if depth > MAX_DEPTH {
            return Err(SignalError::TooDeep {
                column: column(self.text, at),
                limit: MAX_DEPTH,
            });
        }
        Ok(())
    }

    fn node(&self, signal: Signal, start: usize, end: usize, depth: usize) -> Node {
        Node {
            signal,
            literal: false,
            start,
            end,
            depth,
        }
    }

    /// `expr := term (('+' | '-') term)*`
    fn expr(&mut self) -> Result<Node, SignalError> {
        self.depth += 1;
        self.too_deep(self.peek().start, self.depth)?;
        let first = self.term()?;
        let (start, mut end, mut depth) = (first.start, first.end, first.depth);
        let mut terms = Vec::new();
        while let Kind::Plus | Kind::Minus = self.peek().kind {
            let minus = self.next().kind == Kind::Minus;
            let term = self.term()?;
            (end, depth) = (term.end, depth.max(term.depth));
            terms.push(if minus {
                negate(term).signal
            } else {
                term.signal
            });
        }
        self.depth -= 1;
        if terms.is_empty() {
            return Ok(first);
        }
        terms.insert(0, first.signal);
        Ok(self.node(Signal::Sum(terms), start, end, depth + 1))
    }

    /// `term := factor (('*' | '/') factor)*`
    fn term(&mut self) -> Result<Node, SignalError> {
        let mut left = self.factor()?;
        while let Kind::Star | Kind::Slash = self.peek().kind {
            let star = self.next().kind == Kind::Star;
            let right = self.factor()?;
            let depth = left.depth.max(right.depth) + 1;
            self.too_deep(right.start, depth)?;
            let signal = if !star {
                let c = self.divisor(&right)?;
                Signal::Scale(1.0 / c, Box::new(left.signal))
            } else if left.literal {
                Signal::Scale(left.signal.value(0.0), Box::new(right.signal))
            } else {
                Signal::Product(Box::new(left.signal), Box::new(right.signal))
            };
            left = self.node(signal, left.start, right.end, depth);
        }
        Ok(left)
    }

    /// The number a `/` divides by; nonzero, with a finite reciprocal.
    fn divisor(&self, node: &Node) -> Result<f64, SignalError> {
        let (column, text) = (column(self.text, node.start), self.slice(node));
        let Some(c) = number_value(&node.signal) else {
            return Err(SignalError::DivisorNotNumber { column, text });
        };
        if c == 0.0 {
            return Err(SignalError::DivisionByZero { column, text });
        }
        if !c.is_finite() || !(1.0 / c).is_finite() {
            return Err(SignalError::NotFinite { column, text });
        }
        Ok(c)
    }

    fn slice(&self, node: &Node) -> String {
        self.text[node.start..node.end].to_string()
    }

    /// `factor := NUMBER | 'pi' | '-' factor | '(' expr ')' | CALL | 'table:' PATH`
    fn factor(&mut self) -> Result<Node, SignalError> {
        let token = self.next();
        let (start, end) = (token.start, token.end);
        let literal = |value| Node {
            signal: Signal::Constant(value),
            literal: true,
            start,
            end,
            depth: 1,
        };
        match token.kind {
            Kind::Number(value) => Ok(literal(value)),
            Kind::Name("pi") => Ok(literal(PI)),
            Kind::Name(name)
                if ["inf", "infinity", "nan"].contains(&name.to_ascii_lowercase().as_str()) =>
            {
                Err(SignalError::NotFinite {
                    column: column(self.text, start),
                    text: name.to_string(),
                })
            }
            Kind::Name(name) if self.peek().kind == Kind::Open => self.call(name, start),
            Kind::Name(name) => Err(SignalError::UnknownName {
                column: column(self.text, start),
                name: name.to_string(),
            }),
            Kind::Minus => {
                self.depth += 1;
                self.too_deep(start, self.depth)?;
                let operand = self.factor()?;
                self.depth -= 1;
                let mut node = negate(operand);
                node.start = start;
                Ok(node)
            }
            Kind::Open => {
                let inner = self.expr()?;
                let close = self.next();
                if close.kind != Kind::Close {
                    return Err(self.expected("`+`, `-`, `*`, `/` or `)`", close));
                }
                // Parentheses keep the tree but end a literal: `(2) * s` is a product.
                Ok(Node {
                    literal: false,
                    start,
                    end: close.end,
                    ..inner
                })
            }
            Kind::Table(path) => {
                let path = Path::new(path);
                let resolved =
                    if self.base_dir == Path::new(".") || self.base_dir.as_os_str().is_empty() {
                        path.to_path_buf()
                    } else {
                        self.base_dir.join(path)
                    };
                Ok(self.node(Signal::Table(Table::from_csv(resolved)?), start, end, 1))
            }
            _ => Err(self.expected("a number, `pi`, a call, `table:PATH`, `-` or `(`", token)),
        }
    }

    /// `name(args)`, the `(` next; checks the count, that each argument is a finite number,
    /// and the call's own constraints.
    fn call(&mut self, name: &str, start: usize) -> Result<Node, SignalError> {
        let col = column(self.text, start);
        let Some(spec) = CALLS.iter().find(|c| c.name == name) else {
            return Err(SignalError::UnknownFunction {
                column: col,
                name: name.to_string(),
            });
        };
        self.next(); // `(`
        let mut args = Vec::new();
        if self.peek().kind == Kind::Close {
            self.next();
        } else {
            loop {
                args.push(self.expr()?);
                let token = self.next();
                match token.kind {
                    Kind::Comma => {}
                    Kind::Close => break,
                    _ => return Err(self.expected("`,` or `)` after an argument", token)),
                }
            }
        }
        let end = self.tokens[self.pos - 1].end;
        if args.len() < spec.min || args.len() > spec.max {
            let (function, count, usage) = (spec.name, spec.count, spec.usage);
            return Err(SignalError::Arity {
                column: col,
                function,
                count,
                usage,
                got: args.len(),
            });
        }
        let mut a = Vec::with_capacity(args.len());
        for arg in &args {
            let (column, text) = (column(self.text, arg.start), self.slice(arg));
            match number_value(&arg.signal) {
                None => {
                    return Err(SignalError::ArgumentNotNumber {
                        column,
                        function: spec.name,
                        text,
                    });
                }
                Some(v) if !v.is_finite() => return Err(SignalError::NotFinite { column, text }),
                Some(v) => a.push(v),
            }
        }
        let invalid = |reason| SignalError::InvalidArgument {
            column: col,
            text: self.text[start..end].to_string(),
            reason,
        };
        let signal = match spec.name {
            "step" => Signal::Step {
                time: a[0],
                before: a[1],
                after: a[2],
            },
            "ramp" if a[1] <= a[0] => return Err(invalid("end must be greater than start")),
            "ramp" => Signal::Ramp {
                start: a[0],
                end: a[1],
                from: a[2],
                to: a[3],
            },
            "sine" => Signal::Sine {
                offset: a[0],
                amplitude: a[1],
                frequency: a[2],
                phase: a.get(3).copied().unwrap_or(0.0),
                start: a.get(4).copied().unwrap_or(0.0),
            },
            "chirp" if a[4] <= 0.0 => return Err(invalid("duration must be positive")),
            "chirp" => Signal::Chirp {
                offset: a[0],
                amplitude: a[1],
                f0: a[2],
                f1: a[3],
                duration: a[4],
            },
            "pulse" if a[1] <= 0.0 => return Err(invalid("period must be positive")),
            "pulse" if !(0.0..=a[1]).contains(&a[2]) => {
                return Err(invalid("width must lie in [0, period]"));
            }
            "pulse" => Signal::Pulse {
                start: a[0],
                period: a[1],
                width: a[2],
                low: a[3],
                high: a[4],
            },
            _ => Signal::Constant(a[0]),
        };
        let depth = args.iter().map(|n| n.depth).max().unwrap_or(0) + 1;
        Ok(self.node(signal, start, end, depth))
    }
}

/// `−node`: a negated literal stays a literal number, anything else becomes `Scale(-1, …)`.
fn negate(node: Node) -> Node {
    let signal = match node.signal {
        Signal::Constant(v) if node.literal => Signal::Constant(-v),
        other => Signal::Scale(-1.0, Box::new(other)),
    };
    Node {
        signal,
        depth: node.depth + usize::from(!node.literal),
        ..node
    }
}

/// The value of a signal made only of numbers, sums, products and scalings; `None` for
/// anything that depends on time.
fn number_value(signal: &Signal) -> Option<f64> {
    fn numeric(s: &Signal) -> bool {
        match s {
            Signal::Constant(_) => true,
            Signal::Sum(terms) => terms.iter().all(numeric),
            Signal::Product(a, b) => numeric(a) && numeric(b),
            Signal::Scale(_, s) => numeric(s),
            _ => false,
        }
    }
    numeric(signal).then(|| signal.value(0.0))
}
