//! User expressions (element values, friction laws, output coefficients): identifier
//! checks, rewriting to be generic over the scalar `D`, numeric evaluation for checks at
//! expansion time, and readable text.

use std::collections::HashSet;

use proc_macro2::{Span, TokenStream, TokenTree};
use quote::quote_spanned;
use syn::spanned::Spanned;
use syn::visit::Visit;
use syn::visit_mut::VisitMut;
use syn::{Expr, Lit};

use crate::ctxt::Ctxt;

pub mod print;

/// Report every single-segment identifier of `expr` that is neither in `known` nor bound
/// inside the expression itself (a `let` or closure parameter).
pub fn check_idents(cx: &Ctxt, expr: &Expr, known: &HashSet<String>, what: &str, hint: &str) {
    struct Bound(HashSet<String>);
    impl<'a> Visit<'a> for Bound {
        fn visit_pat_ident(&mut self, p: &'a syn::PatIdent) {
            self.0.insert(p.ident.to_string());
        }
    }
    let mut bound = Bound(HashSet::new());
    bound.visit_expr(expr);

    struct Check<'c> {
        cx: &'c Ctxt,
        known: &'c HashSet<String>,
        bound: HashSet<String>,
        what: &'c str,
        hint: &'c str,
    }
    impl<'a> Visit<'a> for Check<'_> {
        fn visit_expr_path(&mut self, p: &'a syn::ExprPath) {
            if p.qself.is_none() && p.path.segments.len() == 1 {
                let id = &p.path.segments[0].ident;
                let s = id.to_string();
                if !self.known.contains(&s) && !self.bound.contains(&s) {
                    self.cx.error_spanned_by(
                        id,
                        format!("unknown identifier `{s}` in {} ({})", self.what, self.hint),
                    );
                }
            }
        }
        fn visit_expr_method_call(&mut self, m: &'a syn::ExprMethodCall) {
            self.visit_expr(&m.receiver);
            for a in &m.args {
                self.visit_expr(a);
            }
        }
        fn visit_macro(&mut self, m: &'a syn::Macro) {
            self.cx
                .error_spanned_by(m, format!("macros are not supported in {}", self.what));
        }
    }
    Check {
        cx,
        known,
        bound: bound.0,
        what,
        hint,
    }
    .visit_expr(expr);
}

/// The single-segment identifiers an expression reads (variables, parameters, inputs).
pub fn idents(expr: &Expr) -> Vec<String> {
    struct Collect(Vec<String>);
    impl<'a> Visit<'a> for Collect {
        fn visit_expr_path(&mut self, p: &'a syn::ExprPath) {
            if p.qself.is_none() && p.path.segments.len() == 1 {
                self.0.push(p.path.segments[0].ident.to_string());
            }
        }
    }
    let mut c = Collect(Vec::new());
    c.visit_expr(expr);
    c.0
}

/// The module path the generated code imports the law functions under
/// (`gearbox_core::law_math`, see [`law_functions_import`]).
pub const LAW_MODULE: &str = "__gearbox_law";

/// The functions of `gearbox_core::law_math` a law calls as methods, with their argument
/// counts: `w.tanh()` becomes `tanh(w)`, `a.min(b)` `min(a, b)`, `y.atan2(x)` `atan2(y, x)`.
/// Finite with exact derivatives on f64 and every dual number where num-dual's own methods
/// are not (its `tanh` is `sinh/cosh`, NaN beyond |x| ≈ 356).
pub const LAW_FUNCTIONS: &[(&str, usize)] = &[
    ("abs", 0),
    ("signum", 0),
    ("sqrt", 0),
    ("cbrt", 0),
    ("exp", 0),
    ("ln", 0),
    ("recip", 0),
    ("sin", 0),
    ("cos", 0),
    ("tan", 0),
    ("atan", 0),
    ("sinh", 0),
    ("cosh", 0),
    ("tanh", 0),
    ("powi", 1),
    ("powf", 1),
    ("min", 1),
    ("max", 1),
    ("atan2", 1),
];

/// The `use` the train's module starts with, so that rewritten calls resolve.
pub fn law_functions_import(krate: &TokenStream) -> TokenStream {
    let m = proc_macro2::Ident::new(LAW_MODULE, Span::call_site());
    quote::quote! {
        #[allow(unused_imports)]
        use #krate::__private::law as #m;
    }
}

/// The expression rewritten so that it computes in `D`: numeric literals in value position
/// become `D::from(lit)`; the method calls of [`LAW_FUNCTIONS`] become calls of the safe law
/// functions (`w.tanh()` → `tanh(w)`; `powi`'s exponent stays as written, `powf`'s is an
/// f64 when it is a number and a `D` otherwise); other method calls keep their arguments
/// as written. The result carries the user's spans, so a type error lands on the user's
/// expression.
pub fn generic(expr: &Expr) -> TokenStream {
    struct Rewrite;
    impl VisitMut for Rewrite {
        fn visit_expr_mut(&mut self, e: &mut Expr) {
            match e {
                Expr::Lit(l) => {
                    if let Some(v) = lit_value(&l.lit) {
                        let span = l.lit.span();
                        let lit = proc_macro2::Literal::f64_suffixed(v);
                        let mut lit_tt = TokenTree::Literal(lit);
                        lit_tt.set_span(span);
                        *e = Expr::Verbatim(quote_spanned! {span=>
                            <D as ::core::convert::From<f64>>::from(#lit_tt)
                        });
                    }
                }
                Expr::MethodCall(m) => {
                    self.visit_expr_mut(&mut m.receiver);
                    if let Some(call) = law_call(m, self) {
                        *e = Expr::Verbatim(call);
                    }
                }
                Expr::Cast(_) | Expr::Index(_) | Expr::Range(_) | Expr::Macro(_) => {}
                _ => syn::visit_mut::visit_expr_mut(self, e),
            }
        }
    }
    /// `recv.f(args)` as a call of the law function `f`, the receiver already rewritten.
    fn law_call(m: &mut syn::ExprMethodCall, rw: &mut Rewrite) -> Option<TokenStream> {
        let name = m.method.to_string();
        if m.turbofish.is_some() || !LAW_FUNCTIONS.contains(&(name.as_str(), m.args.len())) {
            return None;
        }
        let span = m.method.span();
        let module = proc_macro2::Ident::new(LAW_MODULE, span);
        let recv = &m.receiver;
        let f = &m.method;
        Some(match (name.as_str(), m.args.first_mut()) {
            (_, None) => quote_spanned! {span=> #module::#f(#recv) },
            // A small literal power is num-dual's own `powi`, which multiplies out (0, 1, 2)
            // or takes `x^(n−3)` times the rest: finite with exact derivatives at 0, and the
            // code the hot right-hand sides (the tiltrotor's `w.powi(3)` drag) had.
            ("powi", Some(n)) if small_power(n) => quote_spanned! {span=> #recv.powi(#n) },
            ("powi", Some(n)) => quote_spanned! {span=> #module::powi(#recv, #n) },
            ("powf", Some(a)) => match number(a) {
                Some(v) => {
                    let lit = proc_macro2::Literal::f64_suffixed(v);
                    quote_spanned! {span=> #module::powf(#recv, #lit) }
                }
                None => {
                    rw.visit_expr_mut(a);
                    quote_spanned! {span=> #module::powd(#recv, #a) }
                }
            },
            (_, Some(b)) => {
                rw.visit_expr_mut(b);
                quote_spanned! {span=> #module::#f(#recv, #b) }
            }
        })
    }
    let mut e = expr.clone();
    Rewrite.visit_expr_mut(&mut e);
    let span = expr.span();
    quote_spanned! {span=> (#e) }
}

/// An integer literal exponent in `0..=16`.
fn small_power(e: &Expr) -> bool {
    match e {
        Expr::Lit(syn::ExprLit {
            lit: Lit::Int(i), ..
        }) => i.base10_parse::<u32>().is_ok_and(|n| n <= 16),
        _ => false,
    }
}

fn lit_value(l: &Lit) -> Option<f64> {
    match l {
        Lit::Float(f) => f.base10_parse::<f64>().ok(),
        Lit::Int(i) => i.base10_parse::<f64>().ok(),
        _ => None,
    }
}

/// A number literal, possibly negated (parameter defaults).
pub fn number(expr: &Expr) -> Option<f64> {
    match expr {
        Expr::Lit(l) => lit_value(&l.lit),
        Expr::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => number(&u.expr).map(|v| -v),
        Expr::Paren(p) => number(&p.expr),
        Expr::Group(g) => number(&g.expr),
        _ => None,
    }
}

/// Numeric value of an arithmetic expression of numbers and named values (`lookup`), or
/// `None` if it uses anything else (then it cannot be checked at expansion time).
pub fn eval(expr: &Expr, lookup: &dyn Fn(&str) -> Option<f64>) -> Option<f64> {
    match expr {
        Expr::Lit(l) => lit_value(&l.lit),
        Expr::Path(p) if p.qself.is_none() && p.path.segments.len() == 1 => {
            lookup(&p.path.segments[0].ident.to_string())
        }
        Expr::Paren(p) => eval(&p.expr, lookup),
        Expr::Group(g) => eval(&g.expr, lookup),
        Expr::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => eval(&u.expr, lookup).map(|v| -v),
        Expr::Binary(b) => {
            let l = eval(&b.left, lookup)?;
            let r = eval(&b.right, lookup)?;
            match b.op {
                syn::BinOp::Add(_) => Some(l + r),
                syn::BinOp::Sub(_) => Some(l - r),
                syn::BinOp::Mul(_) => Some(l * r),
                syn::BinOp::Div(_) => Some(l / r),
                _ => None,
            }
        }
        Expr::MethodCall(m) => {
            let x = eval(&m.receiver, lookup)?;
            let arg = |i: usize| m.args.iter().nth(i).and_then(number);
            match (m.method.to_string().as_str(), m.args.len()) {
                ("sqrt", 0) => Some(x.sqrt()),
                ("cos", 0) => Some(x.cos()),
                ("sin", 0) => Some(x.sin()),
                ("tan", 0) => Some(x.tan()),
                ("exp", 0) => Some(x.exp()),
                ("ln", 0) => Some(x.ln()),
                ("abs", 0) => Some(x.abs()),
                ("powi", 1) => Some(x.powi(arg(0)? as i32)),
                ("powf", 1) => Some(x.powf(arg(0)?)),
                ("recip", 0) => Some(1.0 / x),
                _ => None,
            }
        }
        _ => None,
    }
}

/// The expression's tokens as tidy text (`c3*w + beta*w.powi(3)`).
pub fn text(tokens: &TokenStream) -> String {
    tidy(&tokens.to_string())
}

/// The readable text of a user expression, printed from its syntax tree with the
/// parentheses its precedence needs (see [`print`]).
pub fn expr_text(expr: &Expr) -> String {
    print::expr_text(expr, None)
}

/// Text of `expr` with the identifier `var` replaced by `replacement`, printed from the
/// syntax tree: the replacement is parenthesised where its precedence needs it.
pub fn text_substituted(expr: &Expr, var: &str, replacement: &str) -> String {
    print::expr_text(expr, Some((var, replacement)))
}

/// The tokens as tidy text with the identifier `var` replaced by `replacement` (already
/// parenthesised): for what [`print`] does not print from the tree (a block, a cast).
fn tokens_substituted(ts: TokenStream, var: &str, replacement: &str) -> String {
    fn subst(ts: TokenStream, var: &str, rep: &str, out: &mut String) {
        for tt in ts {
            match tt {
                TokenTree::Ident(i) if i == var => {
                    out.push_str(rep);
                    out.push(' ');
                }
                TokenTree::Group(g) => {
                    let (o, c) = match g.delimiter() {
                        proc_macro2::Delimiter::Parenthesis => ("(", ")"),
                        proc_macro2::Delimiter::Brace => ("{ ", " }"),
                        proc_macro2::Delimiter::Bracket => ("[", "]"),
                        proc_macro2::Delimiter::None => ("", ""),
                    };
                    out.push_str(o);
                    subst(g.stream(), var, rep, out);
                    out.push_str(c);
                    out.push(' ');
                }
                tt => {
                    out.push_str(&tt.to_string());
                    if let TokenTree::Punct(p) = &tt
                        && p.spacing() == proc_macro2::Spacing::Joint
                    {
                        continue;
                    }
                    out.push(' ');
                }
            }
        }
    }
    let mut s = String::new();
    subst(ts, var, replacement, &mut s);
    tidy(&s)
}

fn tidy(s: &str) -> String {
    let mut t = s.split_whitespace().collect::<Vec<_>>().join(" ");
    for (a, b) in [
        (" . ", "."),
        (" .", "."),
        (". ", "."),
        (" (", "("),
        ("( ", "("),
        (" )", ")"),
        (" ,", ","),
        (" * ", "*"),
        (" / ", "/"),
        ("- (", "-("),
    ] {
        t = t.replace(a, b);
    }
    // A parenthesis after a sum's operator keeps its space: `a + (b)`.
    t.replace("+(", "+ (").replace("=(", "= (")
}

/// Span of the whole expression (for errors).
pub fn span_of(expr: &Expr) -> Span {
    expr.span()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evaluates_arithmetic() {
        let e: Expr = syn::parse_str("2.0 * a / (b - 1) + c.powi(2)").unwrap();
        let v = eval(&e, &|n| match n {
            "a" => Some(3.0),
            "b" => Some(4.0),
            "c" => Some(0.5),
            _ => None,
        });
        assert_eq!(v, Some(2.0 + 0.25));
        let e: Expr = syn::parse_str("a.tanh()").unwrap();
        assert_eq!(eval(&e, &|_| Some(1.0)), None);
    }

    #[test]
    fn law_methods_become_safe_functions() {
        let e: Expr =
            syn::parse_str("c * w.tanh() + d.powf(1.5) + a.min(b).powi(2) + x.exp_m1()").unwrap();
        let t = generic(&e).to_string().replace(' ', "");
        assert!(t.contains("__gearbox_law::tanh(w)"), "{t}");
        assert!(t.contains("__gearbox_law::powf(d,1.5f64)"), "{t}");
        // A small literal power is num-dual's own; a large or computed one the law's.
        assert!(
            t.contains("(__gearbox_law::min(a,b)).powi(2)")
                || t.contains("__gearbox_law::min(a,b).powi(2)"),
            "{t}"
        );
        // Not a law function: num-dual's method, as written.
        assert!(t.contains("x.exp_m1()"), "{t}");
        let e: Expr = syn::parse_str("w.powi(40) + w.powi(n)").unwrap();
        let t = generic(&e).to_string().replace(' ', "");
        assert!(t.contains("__gearbox_law::powi(w,40)"), "{t}");
        assert!(t.contains("__gearbox_law::powi(w,n)"), "{t}");
        // An exponent that is not a number is a value of D.
        let e: Expr = syn::parse_str("d.powf(n - 1.0)").unwrap();
        let t = generic(&e).to_string().replace(' ', "");
        assert!(t.contains("__gearbox_law::powd(d,n-<Das"), "{t}");
    }

    #[test]
    fn text_is_tidy() {
        let e: Expr = syn::parse_str("c3 * w + beta * w.powi(3)").unwrap();
        assert_eq!(text_substituted(&e, "w", "q3"), "c3*q3 + beta*q3.powi(3)");
    }
}
