//! A parser and evaluator of the formulas `gearbox equations` prints, written for the test
//! only (independent of the macro's printer): what a user reading the text would compute.
//!
//! Grammar (Rust's precedence, which is also the usual mathematical one):
//!
//! ```text
//! sum     := product (("+" | "-") product)*
//! product := unary (("*" | "/" | "·") unary)*
//! unary   := "-" unary | power
//! power   := postfix ("^" "-"? NUMBER)?
//! postfix := primary ("." NAME "(" args ")")*          x.powi(3), q4.cos(), a.min(b)
//! primary := NUMBER | NAME | NAME "(" args ")" | "(" sum ")"
//!          | KIND "(" NAME ")"                           speed(engine), deflection(shaft)
//!          | "d/d" NAME "(" sum ")"                      the derivative by a state
//! ```
//!
//! A value carries its derivative along one chosen name (forward mode, for `d/dq4(…)`) and a
//! first-order bound of its magnitude (sums add the magnitudes of their terms), against
//! which the rounding of a cancelling sum is judged.

use std::collections::HashMap;

#[derive(Clone, Debug, PartialEq)]
pub enum Node {
    Num(f64),
    Name(String),
    Neg(Box<Node>),
    Bin(char, Box<Node>, Box<Node>),
    Pow(Box<Node>, i32),
    Call(String, Vec<Node>),
    Method(Box<Node>, String, Vec<Node>),
    Deriv(String, Box<Node>),
}

/// Names written as a call of one name: `speed(engine)` is a name, not a function.
const KINDS: &[&str] = &[
    "speed",
    "deflection",
    "angle",
    "phase",
    "torque",
    "integral",
    "filter",
];

#[derive(Clone, Debug, PartialEq)]
enum Tok {
    Num(f64),
    Name(String),
    Op(char),
}

fn tokenize(s: &str) -> Result<Vec<Tok>, String> {
    let c: Vec<char> = s.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        let ch = c[i];
        if ch.is_whitespace() {
            i += 1;
        } else if ch.is_ascii_digit()
            || (ch == '.' && c.get(i + 1).is_some_and(char::is_ascii_digit))
        {
            let start = i;
            while i < c.len() && (c[i].is_ascii_digit() || c[i] == '.') {
                // A method call on an integer literal is not printed; `2.` is a number.
                i += 1;
            }
            if i < c.len() && matches!(c[i], 'e' | 'E') {
                let mut j = i + 1;
                if j < c.len() && matches!(c[j], '+' | '-') {
                    j += 1;
                }
                if j < c.len() && c[j].is_ascii_digit() {
                    i = j;
                    while i < c.len() && c[i].is_ascii_digit() {
                        i += 1;
                    }
                }
            }
            let text: String = c[start..i].iter().collect();
            out.push(Tok::Num(
                text.parse().map_err(|e| format!("number `{text}`: {e}"))?,
            ));
        } else if ch.is_alphabetic() || ch == '_' {
            let start = i;
            while i < c.len() && (c[i].is_alphanumeric() || c[i] == '_') {
                i += 1;
            }
            out.push(Tok::Name(c[start..i].iter().collect()));
        } else if "+-*/·^(),.".contains(ch) {
            out.push(Tok::Op(ch));
            i += 1;
        } else {
            return Err(format!("unexpected `{ch}` at {i} in `{s}`"));
        }
    }
    Ok(out)
}

struct Parser {
    t: Vec<Tok>,
    i: usize,
}

impl Parser {
    fn peek(&self) -> Option<&Tok> {
        self.t.get(self.i)
    }
    fn op(&mut self, o: char) -> bool {
        if self.peek() == Some(&Tok::Op(o)) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn expect(&mut self, o: char) -> Result<(), String> {
        if self.op(o) {
            Ok(())
        } else {
            Err(format!(
                "expected `{o}` at token {} ({:?})",
                self.i,
                self.peek()
            ))
        }
    }
    fn sum(&mut self) -> Result<Node, String> {
        let mut a = self.product()?;
        loop {
            let o = match self.peek() {
                Some(Tok::Op(o @ ('+' | '-'))) => *o,
                _ => return Ok(a),
            };
            self.i += 1;
            a = Node::Bin(o, Box::new(a), Box::new(self.product()?));
        }
    }
    fn product(&mut self) -> Result<Node, String> {
        let mut a = self.unary()?;
        loop {
            let o = match self.peek() {
                Some(Tok::Op('*' | '·')) => '*',
                Some(Tok::Op('/')) => '/',
                _ => return Ok(a),
            };
            self.i += 1;
            a = Node::Bin(o, Box::new(a), Box::new(self.unary()?));
        }
    }
    fn unary(&mut self) -> Result<Node, String> {
        if self.op('-') {
            return Ok(Node::Neg(Box::new(self.unary()?)));
        }
        let base = self.postfix()?;
        if !self.op('^') {
            return Ok(base);
        }
        let neg = self.op('-');
        match self.peek().cloned() {
            Some(Tok::Num(n)) if n.fract() == 0.0 => {
                self.i += 1;
                Ok(Node::Pow(
                    Box::new(base),
                    if neg { -(n as i32) } else { n as i32 },
                ))
            }
            t => Err(format!("an integer power expected, found {t:?}")),
        }
    }
    fn args(&mut self) -> Result<Vec<Node>, String> {
        self.expect('(')?;
        let mut v = Vec::new();
        if self.op(')') {
            return Ok(v);
        }
        loop {
            v.push(self.sum()?);
            if self.op(')') {
                return Ok(v);
            }
            self.expect(',')?;
        }
    }
    fn postfix(&mut self) -> Result<Node, String> {
        let mut a = self.primary()?;
        while self.op('.') {
            let Some(Tok::Name(m)) = self.peek().cloned() else {
                return Err(format!("a method name expected at token {}", self.i));
            };
            self.i += 1;
            a = Node::Method(Box::new(a), m, self.args()?);
        }
        Ok(a)
    }
    fn primary(&mut self) -> Result<Node, String> {
        match self.peek().cloned() {
            Some(Tok::Num(n)) => {
                self.i += 1;
                Ok(Node::Num(n))
            }
            Some(Tok::Op('(')) => {
                self.i += 1;
                let e = self.sum()?;
                self.expect(')')?;
                Ok(e)
            }
            Some(Tok::Name(n)) => {
                self.i += 1;
                if let Some(d) = self.derivative(&n)? {
                    return Ok(d);
                }
                if self.peek() != Some(&Tok::Op('(')) {
                    return Ok(Node::Name(n));
                }
                if KINDS.contains(&n.as_str())
                    && let (Some(Tok::Name(inner)), Some(Tok::Op(')'))) =
                        (self.t.get(self.i + 1).cloned(), self.t.get(self.i + 2))
                {
                    self.i += 3;
                    return Ok(Node::Name(format!("{n}({inner})")));
                }
                Ok(Node::Call(n, self.args()?))
            }
            t => Err(format!("unexpected {t:?} at token {}", self.i)),
        }
    }
    /// `d/dX(e)` after the name `d` (X a state symbol `q…`).
    fn derivative(&mut self, n: &str) -> Result<Option<Node>, String> {
        if n != "d" {
            return Ok(None);
        }
        let (Some(Tok::Op('/')), Some(Tok::Name(dx)), Some(Tok::Op('('))) = (
            self.t.get(self.i),
            self.t.get(self.i + 1),
            self.t.get(self.i + 2),
        ) else {
            return Ok(None);
        };
        let Some(x) = dx.strip_prefix('d').filter(|x| x.starts_with('q')) else {
            return Ok(None);
        };
        let x = x.to_string();
        self.i += 3;
        let e = self.sum()?;
        self.expect(')')?;
        Ok(Some(Node::Deriv(x, Box::new(e))))
    }
}

/// Parse a whole formula.
pub fn parse(s: &str) -> Result<Node, String> {
    let mut p = Parser {
        t: tokenize(s)?,
        i: 0,
    };
    let e = p.sum()?;
    if p.i != p.t.len() {
        return Err(format!("trailing tokens from {} in `{s}`", p.i));
    }
    Ok(e)
}

/// A value, its derivative along the seeded name, and a bound of its magnitude.
#[derive(Clone, Copy, Debug)]
pub struct V {
    pub v: f64,
    pub d: f64,
    pub m: f64,
}

impl V {
    fn c(v: f64) -> V {
        V {
            v,
            d: 0.0,
            m: v.abs(),
        }
    }
    /// `f(x)` given `f(x.v)` and `f'(x.v)`.
    fn chain(x: V, f: f64, df: f64) -> V {
        V {
            v: f,
            d: df * x.d,
            m: f.abs() + df.abs() * x.m,
        }
    }
}

/// Names and their values: numbers, or formulas evaluated when first read.
pub struct Env {
    pub values: HashMap<String, f64>,
    pub formulas: HashMap<String, Node>,
    memo: std::cell::RefCell<HashMap<String, V>>,
}

impl Env {
    pub fn new(values: HashMap<String, f64>, formulas: HashMap<String, Node>) -> Env {
        Env {
            values,
            formulas,
            memo: Default::default(),
        }
    }

    fn name(&self, n: &str, seed: Option<&str>, depth: usize) -> Result<V, String> {
        if let Some(&v) = self.values.get(n) {
            let d = if seed == Some(n) { 1.0 } else { 0.0 };
            return Ok(V { v, d, m: v.abs() });
        }
        if n == "inf" {
            return Ok(V::c(f64::INFINITY));
        }
        let f = self
            .formulas
            .get(n)
            .ok_or_else(|| format!("unknown name `{n}`"))?;
        if seed.is_none()
            && let Some(v) = self.memo.borrow().get(n)
        {
            return Ok(*v);
        }
        if depth > 50 {
            return Err(format!("definitions nest too deep at `{n}`"));
        }
        let v = self.eval_at(f, seed, depth + 1)?;
        if seed.is_none() {
            self.memo.borrow_mut().insert(n.to_string(), v);
        }
        Ok(v)
    }

    pub fn eval(&self, e: &Node) -> Result<V, String> {
        self.eval_at(e, None, 0)
    }

    fn eval_at(&self, e: &Node, seed: Option<&str>, depth: usize) -> Result<V, String> {
        let ev = |x: &Node| self.eval_at(x, seed, depth);
        Ok(match e {
            Node::Num(v) => V::c(*v),
            Node::Name(n) => self.name(n, seed, depth)?,
            Node::Neg(a) => {
                let a = ev(a)?;
                V {
                    v: -a.v,
                    d: -a.d,
                    m: a.m,
                }
            }
            Node::Bin(o, a, b) => binary(*o, ev(a)?, ev(b)?),
            Node::Pow(a, k) => {
                let a = ev(a)?;
                V::chain(a, a.v.powi(*k), *k as f64 * a.v.powi(k - 1))
            }
            Node::Deriv(x, a) => V::c(self.eval_at(a, Some(x), depth)?.d),
            Node::Call(f, args) => {
                let a: Vec<V> = args.iter().map(ev).collect::<Result<_, _>>()?;
                function(f, &a)?
            }
            Node::Method(r, f, args) => {
                let mut a = vec![ev(r)?];
                for x in args {
                    a.push(ev(x)?);
                }
                function(f, &a)?
            }
        })
    }
}

fn binary(o: char, a: V, b: V) -> V {
    match o {
        '+' => V {
            v: a.v + b.v,
            d: a.d + b.d,
            m: a.m + b.m,
        },
        '-' => V {
            v: a.v - b.v,
            d: a.d - b.d,
            m: a.m + b.m,
        },
        '*' => V {
            v: a.v * b.v,
            d: a.d * b.v + a.v * b.d,
            m: a.m * b.m,
        },
        _ => V {
            v: a.v / b.v,
            d: (a.d * b.v - a.v * b.d) / (b.v * b.v),
            m: a.m / b.v.abs(),
        },
    }
}

/// The functions the printer emits, as methods (`x.f(y)`) or calls (`f(x, y)`): the first
/// argument is the receiver.
fn function(f: &str, a: &[V]) -> Result<V, String> {
    let x = a[0];
    let v = x.v;
    let one = |fx: f64, dfx: f64| Ok(V::chain(x, fx, dfx));
    match (f, a.len()) {
        ("sin", 1) => one(v.sin(), v.cos()),
        ("cos", 1) => one(v.cos(), -v.sin()),
        ("tan", 1) => one(v.tan(), 1.0 / (v.cos() * v.cos())),
        ("exp", 1) => one(v.exp(), v.exp()),
        ("ln", 1) => one(v.ln(), 1.0 / v),
        ("sqrt", 1) => one(v.sqrt(), 0.5 / v.sqrt()),
        ("cbrt", 1) => one(v.cbrt(), v.cbrt() / (3.0 * v)),
        ("abs", 1) => one(v.abs(), if v < 0.0 { -1.0 } else { 1.0 }),
        ("signum", 1) => one(if v == 0.0 { 0.0 } else { v.signum() }, 0.0),
        ("recip", 1) => one(1.0 / v, -1.0 / (v * v)),
        ("atan", 1) => one(v.atan(), 1.0 / (1.0 + v * v)),
        ("sinh", 1) => one(v.sinh(), v.cosh()),
        ("cosh", 1) => one(v.cosh(), v.sinh()),
        ("tanh", 1) => one(v.tanh(), 1.0 - v.tanh() * v.tanh()),
        ("powi", 2) => {
            let k = a[1].v as i32;
            one(v.powi(k), k as f64 * v.powi(k - 1))
        }
        ("powf", 2) => {
            let y = a[1];
            let r = v.powf(y.v);
            let ln = if r == 0.0 { 0.0 } else { v.ln() };
            Ok(V {
                v: r,
                d: y.v * v.powf(y.v - 1.0) * x.d + r * ln * y.d,
                m: r.abs() + (y.v * v.powf(y.v - 1.0)).abs() * x.m + (r * ln).abs() * y.m,
            })
        }
        ("min", 2) => Ok(if a[1].v < v { a[1] } else { x }),
        ("max", 2) => Ok(if a[1].v > v { a[1] } else { x }),
        ("clamp", 3) => Ok(if v < a[1].v {
            a[1]
        } else if v > a[2].v {
            a[2]
        } else {
            x
        }),
        _ => Err(format!("unknown function `{f}` of {} arguments", a.len())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(s: &str, names: &[(&str, f64)]) -> f64 {
        let env = Env::new(
            names.iter().map(|(n, v)| (n.to_string(), *v)).collect(),
            HashMap::new(),
        );
        env.eval(&parse(s).unwrap()).unwrap().v
    }

    /// The grammar on hand-evaluated formulas.
    #[test]
    fn precedence_and_calls() {
        let n = [("a", 2.0), ("b", 3.0), ("q4", 0.5), ("speed(engine)", 7.0)];
        assert_eq!(value("a - b - a", &n), -3.0);
        assert_eq!(value("a - (b - a)", &n), 1.0);
        assert_eq!(value("a/b/a", &n), 2.0 / 3.0 / 2.0);
        assert_eq!(value("a/(b/a)", &n), 2.0 / 1.5);
        assert_eq!(value("-a^2", &n), -4.0);
        assert_eq!(value("a*-b + 1e-3", &n), -6.0 + 1e-3);
        assert_eq!(value("(a + b).powi(2)·2", &n), 50.0);
        assert_eq!(value("speed(engine)*clamp(a, 0.0, b/2)", &n), 7.0 * 1.5);
        assert_eq!(value("d/dq4(a*q4.sin())*b", &n), 2.0 * 0.5f64.cos() * 3.0);
        assert_eq!(value("a.min(b) + cos(0.0)", &n), 3.0);
        assert!(parse("a + ").is_err());
        assert!(parse("a b").is_err());
    }
}
