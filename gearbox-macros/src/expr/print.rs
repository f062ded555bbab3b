//! The readable text of a user expression, printed from its syntax tree with the
//! parentheses its precedence needs, so that the text evaluates as the code does
//! (`c - beta/(r1*r1/j1 + r2*r2/j2)` stays one value where it is multiplied).
//!
//! Precedence levels, lowest first: [`SUM`] (`a + b`, `a - b`), [`PRODUCT`] (`a*b`, `a/b`),
//! [`UNARY`] (`-a`), [`ATOM`] (a name, a number, a call `f(x)`, a method call `x.f(y)`, a
//! parenthesised expression). An operand is parenthesised when its level is below what its
//! place needs: the right operand of `-` or `/` always groups (`a - (b - c)`, `a/(b*c)`), a
//! receiver of a method call is an atom (`(a + b).sqrt()`), a negated operand is an atom.

use quote::ToTokens;
use syn::{BinOp, Expr, Lit, UnOp};

/// A sum or difference.
pub const SUM: u8 = 0;
/// A product or quotient (also `·` and a power `^`).
pub const PRODUCT: u8 = 1;
/// A negation `-a`.
pub const UNARY: u8 = 2;
/// A name, number, call, method call or parenthesised expression.
pub const ATOM: u8 = 3;

/// The text of `expr`, with every occurrence of the identifier `var` (if any) replaced by
/// the text `replacement` (parenthesised where its own precedence needs it).
pub fn expr_text(expr: &Expr, var: Option<(&str, &str)>) -> String {
    print(expr, var).0
}

/// `text` at least at level `min`: parenthesised if its own level is lower.
pub fn at_least(text: String, prec: u8, min: u8) -> String {
    if prec < min {
        format!("({text})")
    } else {
        text
    }
}

fn print(e: &Expr, var: Option<(&str, &str)>) -> (String, u8) {
    match e {
        Expr::Lit(l) => match &l.lit {
            Lit::Float(f) => (f.base10_digits().to_string(), ATOM),
            Lit::Int(i) => (i.base10_digits().to_string(), ATOM),
            _ => fallback(e, var),
        },
        Expr::Path(p) if p.qself.is_none() => {
            let s = p
                .path
                .segments
                .iter()
                .map(|s| s.ident.to_string())
                .collect::<Vec<_>>()
                .join("::");
            match var {
                Some((v, rep)) if s == v => (rep.to_string(), text_precedence(rep)),
                _ => (s, ATOM),
            }
        }
        Expr::Paren(p) => print(&p.expr, var),
        Expr::Group(g) => print(&g.expr, var),
        Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => {
            let (s, p) = print(&u.expr, var);
            (format!("-{}", at_least(s, p, ATOM)), UNARY)
        }
        Expr::Binary(b) => {
            let (op, prec) = match b.op {
                BinOp::Add(_) => (" + ", SUM),
                BinOp::Sub(_) => (" - ", SUM),
                BinOp::Mul(_) => ("*", PRODUCT),
                BinOp::Div(_) => ("/", PRODUCT),
                _ => return fallback(e, var),
            };
            let (l, lp) = print(&b.left, var);
            let (r, rp) = print(&b.right, var);
            // The left operand may be of the same level (left-associative) or a negation;
            // the right one must bind tighter, and a negation there is parenthesised.
            let r = if rp == UNARY || rp <= prec {
                format!("({r})")
            } else {
                r
            };
            (format!("{}{op}{r}", at_least(l, lp, prec)), prec)
        }
        Expr::MethodCall(m) if m.turbofish.is_none() => {
            let (recv, rp) = print(&m.receiver, var);
            let args: Vec<String> = m.args.iter().map(|a| print(a, var).0).collect();
            (
                format!(
                    "{}.{}({})",
                    at_least(recv, rp, ATOM),
                    m.method,
                    args.join(", ")
                ),
                ATOM,
            )
        }
        Expr::Call(c) if matches!(&*c.func, Expr::Path(_)) => {
            let (f, _) = print(&c.func, None);
            let args: Vec<String> = c.args.iter().map(|a| print(a, var).0).collect();
            (format!("{f}({})", args.join(", ")), ATOM)
        }
        _ => fallback(e, var),
    }
}

/// Anything else (a block, a cast, a conditional): its tokens, tidied, with `var` replaced.
fn fallback(e: &Expr, var: Option<(&str, &str)>) -> (String, u8) {
    let s = match var {
        Some((v, rep)) => super::tokens_substituted(e.to_token_stream(), v, &format!("({rep})")),
        None => super::text(&e.to_token_stream()),
    };
    let p = text_precedence(&s);
    (s, p)
}

/// The precedence level of a readable text: [`SUM`] if it has a `+` or binary `-` outside
/// parentheses (or words side by side, prose), [`PRODUCT`] for `*`, `/`, `·` or `^`,
/// [`UNARY`] for a leading `-`, else [`ATOM`].
pub fn text_precedence(text: &str) -> u8 {
    let t = text.trim();
    let chars: Vec<char> = t.chars().collect();
    let mut depth = 0i32;
    let mut product = false;
    // The last non-space character outside parentheses, and whether a space followed it.
    let mut prev: Option<char> = None;
    let mut spaced = false;
    for (i, &c) in chars.iter().enumerate() {
        match c {
            '(' | '[' | '{' => {
                if depth == 0 && spaced && prev.is_some_and(is_operand_end) {
                    return SUM;
                }
                depth += 1;
            }
            ')' | ']' | '}' => depth -= 1,
            _ if depth > 0 => {}
            ' ' => {
                spaced = true;
                continue;
            }
            '+' => return SUM,
            '-' if prev.is_some_and(is_operand_end) && !exponent(&chars, i) => return SUM,
            '*' | '/' | '·' | '^' | '%' => product = true,
            _ => {
                if spaced && prev.is_some_and(is_operand_end) {
                    return SUM;
                }
            }
        }
        if depth == 0 || matches!(c, '(' | '[' | '{') {
            prev = Some(c);
            spaced = false;
        }
    }
    if product {
        PRODUCT
    } else if t.starts_with('-') {
        UNARY
    } else {
        ATOM
    }
}

fn is_operand_end(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | ')' | ']' | '}' | '.' | '\'')
}

/// Whether the `-` at `i` is a number's exponent sign (`1e-3`, `2.5E-7`).
fn exponent(chars: &[char], i: usize) -> bool {
    if i < 2 || !matches!(chars[i - 1], 'e' | 'E') {
        return false;
    }
    let mut j = i - 1;
    while j > 0 && (chars[j - 1].is_alphanumeric() || chars[j - 1] == '_' || chars[j - 1] == '.') {
        j -= 1;
    }
    chars[j].is_ascii_digit()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(s: &str) -> String {
        expr_text(&syn::parse_str(s).unwrap(), None)
    }

    #[test]
    fn parentheses_follow_the_tree() {
        assert_eq!(text("c3 * w + beta * w.powi(3)"), "c3*w + beta*w.powi(3)");
        assert_eq!(
            text("c - beta / (r1 * r1 / j1 + r2 * r2 / j2)"),
            "c - beta/(r1*r1/j1 + r2*r2/j2)"
        );
        assert_eq!(text("a - (b - c)"), "a - (b - c)");
        assert_eq!(text("(a - b) - c"), "a - b - c");
        assert_eq!(text("a / (b * c)"), "a/(b*c)");
        assert_eq!(text("(a * b) / c"), "a*b/c");
        assert_eq!(text("(a + b).sqrt() * -x"), "(a + b).sqrt()*(-x)");
        assert_eq!(text("-(a * b)"), "-(a*b)");
        assert_eq!(text("((1.0 + eps * phi.cos()))"), "1.0 + eps*phi.cos()");
        assert_eq!(text("2.5e-3_f64 * x"), "2.5e-3*x");
        assert_eq!(text("f64::max(a, b + 1)"), "f64::max(a, b + 1)");
    }

    #[test]
    fn substitution_keeps_the_replacement_whole() {
        let e: Expr = syn::parse_str("c3 * w + beta * w.powi(3)").unwrap();
        assert_eq!(
            expr_text(&e, Some(("w", "r2*q2 - r3*q3"))),
            "c3*(r2*q2 - r3*q3) + beta*(r2*q2 - r3*q3).powi(3)"
        );
        assert_eq!(expr_text(&e, Some(("w", "q3"))), "c3*q3 + beta*q3.powi(3)");
    }

    #[test]
    fn precedence_of_texts() {
        assert_eq!(text_precedence("a + b"), SUM);
        assert_eq!(text_precedence("a - b"), SUM);
        assert_eq!(text_precedence("1e-3*x"), PRODUCT);
        assert_eq!(text_precedence("-x"), UNARY);
        assert_eq!(text_precedence("-x*y"), PRODUCT);
        assert_eq!(text_precedence("speed(engine)"), ATOM);
        assert_eq!(text_precedence("(a - b)"), ATOM);
        assert_eq!(text_precedence("x.powi(-3)"), ATOM);
        assert_eq!(text_precedence("(M_a^-1 F)_1"), ATOM);
        assert_eq!(text_precedence("x as f64"), SUM);
        assert_eq!(text_precedence("rho^2"), PRODUCT);
    }
}
