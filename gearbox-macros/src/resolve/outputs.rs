//! Outputs: a linear combination of `angle(BODY)`, `speed(BODY)` and `deflection(ELEMENT)`
//! with constant coefficients, decomposed into terms.

use std::collections::HashSet;

use syn::Expr;

use super::{Names, body_or_ground, value};
use crate::ast::Item;
use crate::ctxt::Ctxt;
use crate::expr;
use crate::model::{Output, ParamKind, Target, Train};
use crate::sym::Sym;

pub(super) fn resolve(train: &mut Train, names: &Names, cx: &Ctxt) {
    let mut seen = HashSet::new();
    for item in &names.train.items {
        if let Item::Output(o) = item {
            if !seen.insert(o.name.to_string()) {
                cx.error_spanned_by(&o.name, format!("output `{}` is declared twice", o.name));
                continue;
            }
            let mut terms = Vec::new();
            let ok = linear_terms(train, names, cx, &o.expr, Sym::one(), &mut terms);
            if !ok {
                continue;
            }
            if terms.len() > 1
                && let Some((_, Target::Torque(n, span))) =
                    terms.iter().find(|(_, t)| matches!(t, Target::Torque(..)))
            {
                cx.error_at(
                    *span,
                    format!("an output with `torque({n})` is that torque alone, times a constant: it is not a combination of the states"),
                );
                continue;
            }
            let unit = output_unit(train, &terms);
            train.outputs.push(Output {
                name: o.name.clone(),
                terms,
                span: expr::span_of(&o.expr),
                unit,
            });
        }
    }
}

/// The unit of an output whose terms share one unit with pure-number coefficients (angles
/// and shaft deflections in rad, speeds in rad/s, mesh deflections in m); "" otherwise.
fn output_unit(train: &Train, terms: &[(Sym, Target)]) -> String {
    let units: HashSet<&str> = terms
        .iter()
        .map(|(c, t)| {
            if c.eval(&[]).is_none() {
                return "";
            }
            match t {
                Target::Angle(_) => "rad",
                Target::Speed(_) => "rad/s",
                Target::Deflection(name, _) => train
                    .directions
                    .iter()
                    .find(|d| d.name == *name)
                    .map_or("rad", |d| d.unit),
                Target::Torque(name, _) => {
                    if train
                        .directions
                        .iter()
                        .any(|d| d.name == *name && d.unit == "m")
                    {
                        "N"
                    } else {
                        "N·m"
                    }
                }
            }
        })
        .collect();
    if units.len() == 1 {
        units.into_iter().next().unwrap_or("").to_string()
    } else {
        String::new()
    }
}

fn has_call(e: &Expr) -> bool {
    struct Find(bool);
    impl<'a> syn::visit::Visit<'a> for Find {
        fn visit_expr_call(&mut self, c: &'a syn::ExprCall) {
            if let Expr::Path(p) = &*c.func
                && ["angle", "speed", "deflection", "torque"]
                    .iter()
                    .any(|k| p.path.is_ident(k))
            {
                self.0 = true;
            }
            syn::visit::visit_expr_call(self, c);
        }
    }
    let mut f = Find(false);
    syn::visit::Visit::visit_expr(&mut f, e);
    f.0
}

const OUTPUT_HELP: &str = "an output is a linear combination of `angle(BODY)`, `speed(BODY)` and `deflection(ELEMENT)` with constant coefficients, or `torque(ELEMENT)`";

/// Decompose an output expression into coefficient × target terms.
fn linear_terms(
    train: &mut Train,
    names: &Names,
    cx: &Ctxt,
    e: &Expr,
    coef: Sym,
    out: &mut Vec<(Sym, Target)>,
) -> bool {
    match e {
        Expr::Paren(p) => linear_terms(train, names, cx, &p.expr, coef, out),
        Expr::Group(g) => linear_terms(train, names, cx, &g.expr, coef, out),
        Expr::Unary(u) if matches!(u.op, syn::UnOp::Neg(_)) => {
            linear_terms(train, names, cx, &u.expr, Sym::neg(coef), out)
        }
        Expr::Binary(b) => match b.op {
            syn::BinOp::Add(_) => {
                let l = linear_terms(train, names, cx, &b.left, coef.clone(), out);
                l & linear_terms(train, names, cx, &b.right, coef, out)
            }
            syn::BinOp::Sub(_) => {
                let l = linear_terms(train, names, cx, &b.left, coef.clone(), out);
                l & linear_terms(train, names, cx, &b.right, Sym::neg(coef), out)
            }
            syn::BinOp::Mul(_) => {
                let (lin, k) = match (has_call(&b.left), has_call(&b.right)) {
                    (true, false) => (&b.left, &b.right),
                    (false, true) => (&b.right, &b.left),
                    _ => {
                        cx.error_spanned_by(e, OUTPUT_HELP);
                        return false;
                    }
                };
                let Some(c) = coefficient(train, names, cx, k) else {
                    return false;
                };
                linear_terms(train, names, cx, lin, Sym::mul2(coef, c), out)
            }
            syn::BinOp::Div(_) if has_call(&b.left) && !has_call(&b.right) => {
                let Some(c) = coefficient(train, names, cx, &b.right) else {
                    return false;
                };
                linear_terms(train, names, cx, &b.left, Sym::div(coef, c), out)
            }
            _ => {
                cx.error_spanned_by(e, OUTPUT_HELP);
                false
            }
        },
        Expr::Call(c) => {
            let func = match &*c.func {
                Expr::Path(p) if p.path.segments.len() == 1 => p.path.segments[0].ident.to_string(),
                _ => String::new(),
            };
            let arg = match c.args.iter().collect::<Vec<_>>().as_slice() {
                [Expr::Path(p)] if p.path.segments.len() == 1 => {
                    Some(p.path.segments[0].ident.clone())
                }
                _ => None,
            };
            match (func.as_str(), arg) {
                ("angle" | "speed", Some(id)) => {
                    match body_or_ground(names, cx, &id, true, "an output") {
                        Some(Some(b)) => {
                            out.push((
                                coef,
                                if func == "angle" {
                                    Target::Angle(b)
                                } else {
                                    Target::Speed(b)
                                },
                            ));
                            true
                        }
                        Some(None) => {
                            cx.error_spanned_by(&id, format!("`{func}(ground)` is always zero"));
                            false
                        }
                        None => false,
                    }
                }
                ("deflection", Some(id)) => {
                    out.push((coef, Target::Deflection(id.to_string(), id.span())));
                    true
                }
                ("torque", Some(id)) => {
                    out.push((coef, Target::Torque(id.to_string(), id.span())));
                    true
                }
                ("angle" | "speed" | "deflection" | "torque", None) => {
                    cx.error_spanned_by(&c.args, format!("`{func}` takes one name"));
                    false
                }
                _ => {
                    cx.error_spanned_by(&c.func, OUTPUT_HELP);
                    false
                }
            }
        }
        _ => {
            cx.error_spanned_by(e, OUTPUT_HELP);
            false
        }
    }
}

fn coefficient(train: &mut Train, names: &Names, cx: &Ctxt, e: &Expr) -> Option<Sym> {
    if let Some(v) = expr::number(e) {
        return Some(Sym::Num(v));
    }
    let known = names.known(false);
    let before = cx.has_errors();
    expr::check_idents(cx, e, &known, "an output coefficient", &names.param_hint());
    if !before && cx.has_errors() {
        return None;
    }
    let v = value(
        train,
        names,
        cx,
        e,
        ParamKind::Free,
        "output coefficient".into(),
    );
    Some(train.value_sym(v))
}
