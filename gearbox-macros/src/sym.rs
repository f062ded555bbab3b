//! Small symbolic expressions: what the derivation produces, and what both the generated
//! code and the readable equations are printed from, so the two cannot disagree.

use proc_macro2::{Span, TokenStream};
use quote::quote;

/// A named quantity: a parameter, input, state or an intermediate `let` of the generated code.
#[derive(Clone, Debug)]
pub struct Name {
    /// Identifier in the generated code.
    pub code: String,
    /// How the readable equations print it.
    pub text: String,
    /// Slot of its value in the evaluation environment, for numeric checks (radii).
    pub value: Option<usize>,
    /// What the readable equations print in its place (a force written out in full).
    pub inline: Option<Sym>,
    /// Span of the identifier in the generated code: the user's, for a parameter, so it
    /// resolves to the binding user expressions see.
    pub span: Span,
}

#[derive(Clone, Debug)]
pub enum Sym {
    Num(f64),
    Name(Box<Name>),
    /// Sum of signed terms.
    Add(Vec<(bool, Sym)>),
    Mul(Vec<Sym>),
    Div(Box<Sym>, Box<Sym>),
    /// Text and code given verbatim (a user expression, already made generic).
    Raw(String, TokenStream),
}

impl Sym {
    pub fn zero() -> Sym {
        Sym::Num(0.0)
    }
    pub fn one() -> Sym {
        Sym::Num(1.0)
    }
    pub fn name(code: impl Into<String>, text: impl Into<String>) -> Sym {
        Sym::Name(Box::new(Name {
            code: code.into(),
            text: text.into(),
            value: None,
            inline: None,
            span: Span::call_site(),
        }))
    }
    /// A name whose numeric value at check time is `slot` of the evaluation environment.
    pub fn valued(code: impl Into<String>, text: impl Into<String>, slot: usize) -> Sym {
        Sym::Name(Box::new(Name {
            code: code.into(),
            text: text.into(),
            value: Some(slot),
            inline: None,
            span: Span::call_site(),
        }))
    }
    /// A name the equations print as `inline` (code still uses the name).
    pub fn inlined(code: impl Into<String>, inline: Sym) -> Sym {
        let code = code.into();
        Sym::Name(Box::new(Name {
            text: code.clone(),
            code,
            value: None,
            inline: Some(inline),
            span: Span::call_site(),
        }))
    }
    /// The same name with the identifier spanned at `span`.
    pub fn with_span(mut self, span: Span) -> Sym {
        if let Sym::Name(n) = &mut self {
            n.span = span;
        }
        self
    }
    pub fn is_zero(&self) -> bool {
        matches!(self, Sym::Num(v) if *v == 0.0)
    }

    pub fn add(terms: Vec<(bool, Sym)>) -> Sym {
        let mut out: Vec<(bool, Sym)> = Vec::new();
        let mut constant = 0.0;
        for (neg, t) in terms {
            match t {
                Sym::Num(v) => constant += if neg { -v } else { v },
                Sym::Add(inner) => {
                    for (n2, t2) in inner {
                        out.push((neg != n2, t2));
                    }
                }
                t => {
                    // A product with a leading -1 becomes a subtraction.
                    let (n2, t) = t.split_sign();
                    out.push((neg != n2, t));
                }
            }
        }
        if constant != 0.0 {
            out.push((constant < 0.0, Sym::Num(constant.abs())));
        }
        match out.len() {
            0 => Sym::zero(),
            1 if !out[0].0 => out.pop().map(|t| t.1).unwrap_or_else(Sym::zero),
            _ => Sym::Add(out),
        }
    }

    pub fn sum(terms: Vec<Sym>) -> Sym {
        Sym::add(terms.into_iter().map(|t| (false, t)).collect())
    }

    pub fn sub(a: Sym, b: Sym) -> Sym {
        Sym::add(vec![(false, a), (true, b)])
    }

    pub fn neg(a: Sym) -> Sym {
        Sym::add(vec![(true, a)])
    }

    /// A product in normal form: one numeric factor, numerator and denominator factors with
    /// identical factors cancelled (`(a/b)*(b/c)` is `a/c`: an idler's radius drops out).
    pub fn mul(factors: Vec<Sym>) -> Sym {
        let mut c = 1.0;
        let mut num: Vec<Sym> = Vec::new();
        let mut den: Vec<Sym> = Vec::new();
        fn collect(f: Sym, up: bool, c: &mut f64, num: &mut Vec<Sym>, den: &mut Vec<Sym>) {
            match f {
                Sym::Num(v) => {
                    if up {
                        *c *= v
                    } else {
                        *c /= v
                    }
                }
                Sym::Mul(inner) => {
                    for g in inner {
                        collect(g, up, c, num, den);
                    }
                }
                Sym::Div(a, b) => {
                    collect(*a, up, c, num, den);
                    collect(*b, !up, c, num, den);
                }
                Sym::Add(mut t) if t.len() == 1 && t[0].0 => {
                    *c = -*c;
                    collect(t.remove(0).1, up, c, num, den);
                }
                // A denominator `-a - b` is `-(a + b)`: the sign joins the numeric factor.
                Sym::Add(t) if !up && t.len() > 1 && t.iter().all(|(neg, _)| *neg) => {
                    *c = -*c;
                    den.push(Sym::Add(t.into_iter().map(|(_, x)| (false, x)).collect()));
                }
                f => {
                    if up {
                        num.push(f)
                    } else {
                        den.push(f)
                    }
                }
            }
        }
        for f in factors {
            collect(f, true, &mut c, &mut num, &mut den);
        }
        if c == 0.0 {
            return Sym::zero();
        }
        // Cancel identical factors.
        let mut i = 0;
        while i < den.len() {
            let t = den[i].text();
            if let Some(j) = num.iter().position(|n| n.text() == t) {
                num.remove(j);
                den.remove(i);
            } else {
                i += 1;
            }
        }
        let prod = |mut v: Vec<Sym>| match v.len() {
            0 => None,
            1 => v.pop(),
            _ => Some(Sym::Mul(v)),
        };
        let neg = c < 0.0;
        let c = c.abs();
        let mut top = num;
        if c != 1.0 {
            top.insert(0, Sym::Num(c));
        }
        let top = prod(top).unwrap_or_else(Sym::one);
        let out = match prod(den) {
            None => top,
            Some(d) => Sym::Div(Box::new(top), Box::new(d)),
        };
        if neg {
            Sym::Add(vec![(true, out)])
        } else {
            out
        }
    }

    pub fn mul2(a: Sym, b: Sym) -> Sym {
        Sym::mul(vec![a, b])
    }

    pub fn div(a: Sym, b: Sym) -> Sym {
        if a.is_zero() {
            return a;
        }
        Sym::mul(vec![a, Sym::Div(Box::new(Sym::one()), Box::new(b))])
    }

    /// Pull a sign out of a product `-c * …` or a negated single term.
    fn split_sign(self) -> (bool, Sym) {
        match self {
            Sym::Num(v) if v < 0.0 => (true, Sym::Num(-v)),
            Sym::Mul(mut f) => {
                if let Some(Sym::Num(v)) = f.first()
                    && *v < 0.0
                {
                    let v = -*v;
                    if v == 1.0 {
                        f.remove(0);
                    } else {
                        f[0] = Sym::Num(v);
                    }
                    let s = if f.len() == 1 {
                        f.remove(0)
                    } else {
                        Sym::Mul(f)
                    };
                    return (true, s);
                }
                (false, Sym::Mul(f))
            }
            Sym::Add(mut t) if t.len() == 1 && t[0].0 => (true, t.remove(0).1),
            s => (false, s),
        }
    }

    /// Numeric value, given values for the valued names.
    pub fn eval(&self, env: &[f64]) -> Option<f64> {
        Some(match self {
            Sym::Num(v) => *v,
            Sym::Name(n) => *env.get(n.value?)?,
            Sym::Add(t) => {
                let mut s = 0.0;
                for (neg, x) in t {
                    let v = x.eval(env)?;
                    s += if *neg { -v } else { v };
                }
                s
            }
            Sym::Mul(f) => {
                let mut p = 1.0;
                for x in f {
                    p *= x.eval(env)?;
                }
                p
            }
            Sym::Div(a, b) => a.eval(env)? / b.eval(env)?,
            Sym::Raw(..) => return None,
        })
    }

    /// Generated Rust, over a scalar type `D` (names are `let` bindings of type `D`).
    pub fn code(&self) -> TokenStream {
        match self {
            Sym::Num(v) => {
                let lit = proc_macro2::Literal::f64_suffixed(*v);
                quote!(<D as ::core::convert::From<f64>>::from(#lit))
            }
            Sym::Name(n) => {
                let id = proc_macro2::Ident::new(&n.code, n.span);
                quote!(#id)
            }
            Sym::Add(t) => {
                // Appended term by term: linear in the number of terms (a long chain's sums).
                // A sum of more than `SUM_GROUP` terms is summed in parenthesised groups of
                // that many, and the groups likewise: `a + b + c + …` nests one level per
                // term, and the energy of a 1000-lump chain (4000 terms) nested that deep
                // overflowed rustc's stack. Shorter sums keep their left-to-right order
                // exactly.
                let mut level: Vec<(bool, TokenStream)> =
                    t.iter().map(|(neg, x)| (*neg, x.code_atom())).collect();
                while level.len() > SUM_GROUP {
                    level = level
                        .chunks(SUM_GROUP)
                        .map(|group| (false, flat_sum(group)))
                        .collect();
                }
                flat_sum(&level)
            }
            Sym::Mul(f) => {
                // A numeric factor multiplies as f64 (DualNum: Mul<f64>), keeping it cheap.
                let mut out: Option<TokenStream> = None;
                let mut num: Option<f64> = None;
                for x in f {
                    if let Sym::Num(v) = x {
                        num = Some(num.unwrap_or(1.0) * v);
                        continue;
                    }
                    let c = x.code_atom();
                    out = Some(match out {
                        None => c,
                        Some(o) => quote!(#o * #c),
                    });
                }
                let body = out.unwrap_or_else(|| Sym::one().code());
                match num {
                    Some(v) => {
                        let lit = proc_macro2::Literal::f64_suffixed(v);
                        quote!((#body * #lit))
                    }
                    None => quote!((#body)),
                }
            }
            Sym::Div(a, b) => {
                let a = a.code_atom();
                let b = b.code_atom();
                quote!((#a / #b))
            }
            Sym::Raw(_, code) => quote!((#code)),
        }
    }

    fn code_atom(&self) -> TokenStream {
        self.code()
    }

    /// What the text printer shows: the inlined form of a name, if any.
    fn resolved(&self) -> &Sym {
        match self {
            Sym::Name(n) => n.inline.as_ref().map_or(self, Sym::resolved),
            s => s,
        }
    }

    /// Readable text, with `*`, `/`, `^` and minimal parentheses.
    pub fn text(&self) -> String {
        self.text_prec(0)
    }

    /// Readable text in a place that needs precedence `outer` (0 a term of a sum, 1 a
    /// factor of a quotient's numerator or a negated term, 2 a factor): parenthesised if
    /// its own is lower.
    pub fn text_in(&self, outer: u8) -> String {
        self.text_prec(outer)
    }

    /// Precedence: 0 sum, 1 product, 2 atom.
    fn text_prec(&self, outer: u8) -> String {
        let (s, prec) = match self {
            Sym::Num(v) => (fmt_num(*v), 2),
            Sym::Name(n) => match &n.inline {
                Some(s) => return s.text_prec(outer),
                None => (n.text.clone(), text_level(&n.text)),
            },
            Sym::Add(t) => {
                let mut s = String::new();
                for (i, (neg, x)) in t.iter().enumerate() {
                    // a + (b - c) = a + b - c, but a - (b - c) needs its parentheses.
                    let xs = x.text_prec(if *neg { 1 } else { 0 });
                    if i == 0 {
                        if *neg {
                            s.push('-');
                        }
                    } else {
                        s.push_str(if *neg { " - " } else { " + " });
                    }
                    s.push_str(&xs);
                }
                (s, 0)
            }
            Sym::Mul(f) => {
                // Collapse repeated factors into powers: j2*rho*rho → j2*rho^2.
                let mut parts: Vec<(String, u32)> = Vec::new();
                for (i, x) in f.iter().enumerate() {
                    // The first factor may be a product itself (left to right: `a/b*c`).
                    let xs = if i == 0 || matches!(x.resolved(), Sym::Mul(_)) {
                        x.text_prec(1)
                    } else {
                        x.text_prec(2)
                    };
                    match parts.last_mut() {
                        Some((p, n)) if *p == xs => *n += 1,
                        _ => parts.push((xs, 1)),
                    }
                }
                let s = parts
                    .into_iter()
                    .map(|(p, n)| if n == 1 { p } else { format!("{p}^{n}") })
                    .collect::<Vec<_>>()
                    .join("*");
                (s, 1)
            }
            Sym::Div(a, b) => (format!("{}/{}", a.text_prec(1), b.text_prec(2)), 1),
            Sym::Raw(t, _) => (t.clone(), text_level(t)),
        };
        if prec < outer { format!("({s})") } else { s }
    }
}

/// The level of a text that stands for a value (a compound user value, a law): what its
/// own operators make it, so that `c - beta/m` multiplied is parenthesised. A negation
/// counts as a product (`a*(-x)`).
fn text_level(t: &str) -> u8 {
    use crate::expr::print::{ATOM, SUM, text_precedence};
    match text_precedence(t) {
        SUM => 0,
        ATOM => 2,
        _ => 1,
    }
}

pub fn fmt_num(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v}")
    }
}

/// Most terms of a sum written flat (see [`Sym::code`]).
const SUM_GROUP: usize = 64;

/// `(t₀ ± t₁ ± …)`, left to right.
fn flat_sum(terms: &[(bool, TokenStream)]) -> TokenStream {
    let mut out = TokenStream::new();
    for (i, (neg, c)) in terms.iter().enumerate() {
        out.extend(match (i, neg) {
            (0, false) => c.clone(),
            (0, true) => quote!(-#c),
            (_, true) => quote!(- #c),
            (_, false) => quote!(+ #c),
        });
    }
    quote!((#out))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn n(s: &str) -> Sym {
        Sym::name(s, s)
    }

    #[test]
    fn simplifies_units_and_signs() {
        let s = Sym::sum(vec![
            Sym::mul(vec![Sym::one(), n("a")]),
            Sym::mul(vec![Sym::Num(-1.0), n("b")]),
        ]);
        assert_eq!(s.text(), "a - b");
        let p = Sym::mul(vec![n("j2"), n("rho"), n("rho")]);
        assert_eq!(p.text(), "j2*rho^2");
        let q = Sym::div(Sym::sub(n("tm"), n("f")), n("j1"));
        assert_eq!(q.text(), "(tm - f)/j1");
        assert!(Sym::mul(vec![Sym::zero(), n("x")]).is_zero());
    }

    /// A long sum nests logarithmically, not one level per term (rustc's stack), and a
    /// short one keeps its flat left-to-right form.
    #[test]
    fn long_sums_nest_in_groups() {
        let depth = |code: &str| {
            let mut d = 0i32;
            let mut most = 0;
            for c in code.chars() {
                match c {
                    '(' => d += 1,
                    ')' => d -= 1,
                    _ => {}
                }
                most = most.max(d);
            }
            most
        };
        let terms = |k: usize| Sym::sum((0..k).map(|i| n(&format!("x{i}"))).collect());
        assert_eq!(terms(3).code().to_string(), "(x0 + x1 + x2)");
        let long = terms(5000).code().to_string();
        assert!(depth(&long) <= 3, "depth {}", depth(&long));
        assert_eq!(long.matches('x').count(), 5000);
    }

    #[test]
    fn evaluates() {
        let s = Sym::div(Sym::valued("a", "a", 0), Sym::valued("b", "b", 1));
        assert_eq!(s.eval(&[3.0, 4.0]), Some(0.75));
    }
}
