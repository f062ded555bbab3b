//! The properties of a spring, a shaft's or a compliant mesh's contact: a linear stiffness or
//! a law of the deflection (with its energy), its damping, its play.

use std::collections::HashMap;

use syn::Expr;

use super::{Names, field_value};
use crate::ast;
use crate::ctxt::Ctxt;
use crate::expr;
use crate::model::{ParamKind, Play, Train, UserLaw};

/// The properties of a spring: a shaft's, or a compliant mesh's contact.
pub(super) const SPRING_KEYS: &[&str] = &["stiffness", "damping", "backlash", "contact", "energy"];

/// What a spring declares: a linear stiffness or a law of the deflection (with its energy),
/// and its play.
#[derive(Clone, Default)]
pub(super) struct SpringSpec {
    pub stiffness: Option<usize>,
    pub law: Option<UserLaw>,
    pub energy: Option<UserLaw>,
    pub play: Option<Play>,
}

/// The spring of `what` (`shaft `s``, `mesh `m``) from its properties; `unit` is its
/// deflection's (`rad` or `m`).
pub(super) fn spring(
    train: &mut Train,
    names: &Names,
    cx: &Ctxt,
    f: &HashMap<String, &ast::Field>,
    what: &str,
    unit: &str,
) -> SpringSpec {
    let mut out = SpringSpec::default();
    let law_of = |e: &Expr, role: &str| -> Option<UserLaw> {
        let Expr::Closure(c) = e else { return None };
        let var = match c.inputs.iter().collect::<Vec<_>>().as_slice() {
            [syn::Pat::Ident(p)] if p.by_ref.is_none() && p.subpat.is_none() => p.ident.clone(),
            _ => {
                cx.error_spanned_by(
                    &c.inputs,
                    format!("the {role} law takes one argument, the deflection: `|d| k * d + k3 * d.powi(3)`"),
                );
                return None;
            }
        };
        let mut known = names.known(false);
        known.insert(var.to_string());
        expr::check_idents(
            cx,
            &c.body,
            &known,
            &format!("{role} law of {what}"),
            &format!(
                "the law may use its argument `{var}` and the {}",
                names.param_hint()
            ),
        );
        Some(UserLaw {
            var: Some(var),
            body: (*c.body).clone(),
        })
    };
    if let Some(e) = f.get("stiffness") {
        if matches!(e.value, Expr::Closure(_)) {
            out.law = law_of(&e.value, "stiffness");
        } else {
            out.stiffness = Some(field_value(
                train,
                names,
                cx,
                e,
                ParamKind::Positive,
                format!("stiffness of {what}"),
            ));
        }
    }
    if let Some(e) = f.get("energy") {
        if out.law.is_none() {
            cx.error_spanned_by(
                &e.key,
                "`energy` belongs to a spring whose stiffness is a law `|d| …`; a linear spring's energy is ½·k·d²".to_string(),
            );
        } else if matches!(e.value, Expr::Closure(_)) {
            out.energy = law_of(&e.value, "energy");
        } else {
            cx.error_spanned_by(
                &e.value,
                "the energy is a law of the deflection: `energy: |d| 0.5 * k * d * d`",
            );
        }
    }
    if let Some(e) = f.get("backlash") {
        let b = field_value(
            train,
            names,
            cx,
            e,
            ParamKind::NonNegative,
            format!("backlash (total play, {unit}) of {what}"),
        );
        out.play = Some(Play {
            backlash: b,
            limited: false,
        });
    }
    if let Some(e) = f.get("contact") {
        let mode = match &e.value {
            Expr::Path(p) => p.path.get_ident().map(|i| i.to_string()),
            _ => None,
        };
        match (mode.as_deref(), out.play.as_mut()) {
            (Some("clipped"), Some(_)) => {}
            (Some("limited"), Some(p)) => p.limited = true,
            (_, None) => cx.error_spanned_by(&e.key, "`contact` describes a backlash: give `backlash: b` too"),
            _ => cx.error_spanned_by(
                &e.value,
                "`contact` is `clipped` (the contact force never pulls: spring plus damper, clipped at zero) or `limited` (the damping torque limited by the spring torque, continuous at contact)",
            ),
        }
    }
    out
}
