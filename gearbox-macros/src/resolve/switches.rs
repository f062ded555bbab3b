//! Clutches, brakes and freewheels: a direction over the bodies (the slip `w·Ω`, first body
//! minus second) and torque capacities written as laws of the parameters, the inputs (a
//! clutch pressure signal) and, for the kinetic capacity, the slip speed's magnitude.

use syn::Expr;

use super::{Names, body_or_ground, fields};
use crate::ast::{Item, SwitchDeclKind};
use crate::ctxt::Ctxt;
use crate::expr;
use crate::model::{SwitchElem, SwitchKind, Train, UserLaw};
use crate::sym::Sym;

pub(super) fn resolve(train: &mut Train, names: &Names, cx: &Ctxt) {
    let mut seen = super::declared_names(train);
    for item in &names.train.items {
        let Item::Switch(s) = item else { continue };
        let name = s.name.to_string();
        if !seen.insert(name.clone()) {
            cx.error_spanned_by(&s.name, format!("element `{name}` is declared twice"));
            continue;
        }
        let what = match s.kind {
            SwitchDeclKind::Clutch => "a clutch",
            SwitchDeclKind::Brake => "a brake",
            SwitchDeclKind::Freewheel => "a freewheel",
        };
        let a = body_or_ground(names, cx, &s.a, false, what);
        let b = match (&s.b, s.kind) {
            (Some(b), SwitchDeclKind::Brake) if b != "ground" => {
                cx.error_spanned_by(b, "a brake acts against `ground`: write `brake NAME: BODY { … }` (a clutch joins two bodies)");
                None
            }
            (Some(b), _) => body_or_ground(names, cx, b, true, what),
            (None, SwitchDeclKind::Brake) => Some(None),
            (None, _) => {
                cx.error_spanned_by(
                    &s.a,
                    format!("{what} joins two bodies: write `{}: A -> B`", s.name),
                );
                None
            }
        };
        let empty = Vec::new();
        let list = s.fields.as_ref().map_or(&empty, |f| &f.fields);
        let f = fields(cx, list, &["kinetic", "static"], what);
        let law = |key: &str, closure_ok: bool| {
            f.get(key).and_then(|fl| {
                user_law(
                    names,
                    cx,
                    &fl.value,
                    closure_ok,
                    &format!("{key} capacity of `{name}`"),
                )
            })
        };
        let kinetic = law("kinetic", true);
        let holding = law("static", false);
        if s.kind != SwitchDeclKind::Freewheel && kinetic.is_none() && !f.contains_key("kinetic") {
            let at = s.fields.as_ref().map_or(s.name.span(), |f| f.brace);
            cx.error_at(
                at,
                format!("{what} `{name}` has no `kinetic` capacity: write `{{ kinetic: T, static: T }}` (torques, N·m; `static` defaults to `kinetic`)"),
            );
            continue;
        }
        let (Some(Some(a)), Some(b)) = (a, b) else {
            continue;
        };
        if b == Some(a) {
            cx.error_spanned_by(
                s.b.as_ref().unwrap_or(&s.a),
                format!("{what} from `{}` to itself", s.a),
            );
            continue;
        }
        let mut w = vec![(a, Sym::one())];
        if let Some(b) = b {
            w.push((b, Sym::Num(-1.0)));
        }
        train.switches.push(SwitchElem {
            name,
            kind: if s.kind == SwitchDeclKind::Freewheel {
                SwitchKind::Freewheel
            } else {
                SwitchKind::Clutch
            },
            w,
            kinetic,
            holding,
        });
    }
}

/// A capacity: an expression of the parameters and inputs, or (`closure_ok`) a closure of
/// the slip speed's magnitude.
fn user_law(names: &Names, cx: &Ctxt, e: &Expr, closure_ok: bool, what: &str) -> Option<UserLaw> {
    let mut known = names.known(true);
    let hint = "a capacity may use the parameters, the inputs and, in a closure `|w| …`, the slip speed's magnitude";
    match e {
        Expr::Closure(c) if closure_ok => {
            let var = match c.inputs.iter().collect::<Vec<_>>().as_slice() {
                [syn::Pat::Ident(p)] if p.by_ref.is_none() && p.subpat.is_none() => p.ident.clone(),
                _ => {
                    cx.error_spanned_by(&c.inputs, "a capacity law takes one argument, the slip speed's magnitude: `|w| mu * fn`");
                    return None;
                }
            };
            known.insert(var.to_string());
            expr::check_idents(cx, &c.body, &known, what, hint);
            Some(UserLaw {
                var: Some(var),
                body: (*c.body).clone(),
            })
        }
        Expr::Closure(c) => {
            cx.error_spanned_by(c, format!("the {what} is a value, not a law: write an expression of the parameters and inputs; {}", super::LAWS));
            None
        }
        _ => {
            expr::check_idents(cx, e, &known, what, hint);
            Some(UserLaw {
                var: None,
                body: e.clone(),
            })
        }
    }
}
