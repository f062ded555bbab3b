//! The text form of a signal: [`Display`], which [`Signal::parse`] reads back.
//!
//! Printing follows the three precedence levels of the grammar and adds parentheses only
//! where the parser would otherwise build a different tree, so `parse(s.to_string()) == s`
//! for every signal without a table or a closure (except sums of fewer than two terms, which
//! the grammar cannot write: they print as their one term, or `0`).

use std::fmt::{self, Display, Formatter};
use std::path::Path;

use super::{Signal, Table};

/// The shortest text that reads back as the same `f64`, in exponent form for very large or
/// small magnitudes.
fn number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// A table read from a file prints as `table:PATH`, quoted when the path holds whitespace,
/// `)` or `"` (which end an unquoted path).
fn table_path(path: &Path, f: &mut Formatter<'_>) -> fmt::Result {
    let path = path.display().to_string();
    if path.contains(|c: char| c.is_whitespace() || c == ')' || c == '"') {
        write!(f, "table:\"{path}\"")
    } else {
        write!(f, "table:{path}")
    }
}

/// A table built in code has no text form of its own; it prints as the same function
/// written as its first value, a ramp per segment and a step per jump.
fn table_as_sum(t: &Table) -> Signal {
    let (times, values) = (t.times(), t.values());
    let mut terms = vec![Signal::Constant(values[0])];
    for i in 1..times.len() {
        let (start, end, rise) = (times[i - 1], times[i], values[i] - values[i - 1]);
        terms.push(if end > start {
            Signal::Ramp {
                start,
                end,
                from: 0.0,
                to: rise,
            }
        } else {
            Signal::Step {
                time: start,
                before: 0.0,
                after: rise,
            }
        });
    }
    Signal::Sum(terms)
}

/// `expr := term (('+' | '-') term)*`: a sum's terms; a negative literal or `Scale(-1, s)`
/// after the first prints as a subtraction, which reads back the same.
fn expr(s: &Signal, f: &mut Formatter<'_>) -> fmt::Result {
    if let Signal::Table(t) = s
        && t.path().is_none()
    {
        return expr(&table_as_sum(t), f);
    }
    let Signal::Sum(terms) = s else {
        return term(s, f);
    };
    let [first, rest @ ..] = &terms[..] else {
        return factor(s, f);
    };
    if rest.is_empty() {
        return factor(s, f);
    }
    term(first, f)?;
    for t in rest {
        match t {
            Signal::Constant(c) if c.is_sign_negative() => write!(f, " - {}", number(-c))?,
            Signal::Scale(k, inner) if *k == -1.0 && !matches!(**inner, Signal::Constant(_)) => {
                f.write_str(" - ")?;
                term(inner, f)?;
            }
            _ => {
                f.write_str(" + ")?;
                term(t, f)?;
            }
        }
    }
    Ok(())
}

/// `term := factor (('*' | '/') factor)*`: a literal times `s` is a scaling, anything else
/// times `s` a product, so a product's constant left factor prints as `const(c)`.
fn term(s: &Signal, f: &mut Formatter<'_>) -> fmt::Result {
    match s {
        Signal::Product(a, b) => {
            match **a {
                Signal::Constant(c) => write!(f, "const({})", number(c))?,
                _ => term(a, f)?,
            }
            f.write_str(" * ")?;
            factor(b, f)
        }
        Signal::Scale(k, x) if *k == -1.0 && !matches!(**x, Signal::Constant(_)) => {
            f.write_str("-")?;
            factor(x, f)
        }
        Signal::Scale(k, x) => {
            write!(f, "{} * ", number(*k))?;
            factor(x, f)
        }
        _ => factor(s, f),
    }
}

/// `factor`: a number, a call, a table, or a parenthesised expression.
fn factor(s: &Signal, f: &mut Formatter<'_>) -> fmt::Result {
    let n = number;
    match s {
        Signal::Sum(terms) if terms.is_empty() => f.write_str("0"),
        Signal::Sum(terms) if terms.len() == 1 => factor(&terms[0], f),
        Signal::Sum(_) | Signal::Product(..) | Signal::Scale(..) => {
            f.write_str("(")?;
            expr(s, f)?;
            f.write_str(")")
        }
        Signal::Constant(c) => f.write_str(&n(*c)),
        Signal::Step {
            time,
            before,
            after,
        } => {
            write!(f, "step({}, {}, {})", n(*time), n(*before), n(*after))
        }
        Signal::Ramp {
            start,
            end,
            from,
            to,
        } => {
            write!(
                f,
                "ramp({}, {}, {}, {})",
                n(*start),
                n(*end),
                n(*from),
                n(*to)
            )
        }
        Signal::Sine {
            offset,
            amplitude,
            frequency,
            phase,
            start,
        } => {
            write!(
                f,
                "sine({}, {}, {}",
                n(*offset),
                n(*amplitude),
                n(*frequency)
            )?;
            if *start != 0.0 {
                write!(f, ", {}, {}", n(*phase), n(*start))?;
            } else if *phase != 0.0 {
                write!(f, ", {}", n(*phase))?;
            }
            f.write_str(")")
        }
        Signal::Chirp {
            offset,
            amplitude,
            f0,
            f1,
            duration,
        } => write!(
            f,
            "chirp({}, {}, {}, {}, {})",
            n(*offset),
            n(*amplitude),
            n(*f0),
            n(*f1),
            n(*duration)
        ),
        Signal::Pulse {
            start,
            period,
            width,
            low,
            high,
        } => write!(
            f,
            "pulse({}, {}, {}, {}, {})",
            n(*start),
            n(*period),
            n(*width),
            n(*low),
            n(*high)
        ),
        Signal::Table(t) => match t.path() {
            Some(path) => table_path(path, f),
            None => factor(&table_as_sum(t), f),
        },
        Signal::Closure(_) => f.write_str("<closure>"),
    }
}

/// The text [`Signal::parse`] reads back (a closure prints as `<closure>`, which it does not).
impl Display for Signal {
    fn fmt(&self, f: &mut Formatter<'_>) -> fmt::Result {
        expr(self, f)
    }
}
