//! Speed governors: `governor NAME: BODY { reference: R, kp: KP, ki: KI [, speed: SENSOR]
//! [, kd: KD, filter: TF] [, min: LO] [, max: HI] [, tracking: TT] [, droop: D] [, availability: A] }`.
//! The gains, limits and time constants are values of the parameters; the reference and the
//! availability are expressions of the parameters and inputs (signals).

use syn::Expr;

use super::{Names, body_or_ground, field_value, fields};
use crate::ast::Item;
use crate::ctxt::Ctxt;
use crate::expr;
use crate::model::{Governor, ParamKind, Train, UserLaw};

const PROPERTIES: [&str; 11] = [
    "reference",
    "kp",
    "ki",
    "speed",
    "kd",
    "filter",
    "min",
    "max",
    "tracking",
    "droop",
    "availability",
];

pub(super) fn resolve(train: &mut Train, names: &Names, cx: &Ctxt) {
    let mut seen = super::declared_names(train);
    for item in &names.train.items {
        let Item::Governor(g) = item else { continue };
        let name = g.name.to_string();
        if !seen.insert(name.clone()) {
            cx.error_spanned_by(&g.name, format!("element `{name}` is declared twice"));
            continue;
        }
        let what = "a governor";
        let body = body_or_ground(names, cx, &g.body, false, what);
        let f = fields(cx, &g.fields.fields, &PROPERTIES, what);
        let sensor = match f.get("speed") {
            Some(fl) => match &fl.value {
                Expr::Path(p) if p.qself.is_none() && p.path.segments.len() == 1 => {
                    body_or_ground(names, cx, &p.path.segments[0].ident, false, what)
                }
                other => {
                    cx.error_spanned_by(
                        other,
                        format!("the `speed` of governor `{name}` is the body it measures: write `speed: BODY`"),
                    );
                    None
                }
            },
            None => body,
        };
        let mut missing = Vec::new();
        for key in ["reference", "kp", "ki"] {
            if !f.contains_key(key) {
                missing.push(format!("`{key}`"));
            }
        }
        if !missing.is_empty() {
            cx.error_at(
                g.fields.brace,
                format!(
                    "governor `{name}` has no {}: write `{{ reference: R, kp: KP, ki: KI }}` (a speed in rad/s, gains in N·m·s/rad and N·m/rad)",
                    missing.join(", ")
                ),
            );
        }
        let mut value = |key: &str, need: ParamKind, role: &str| {
            f.get(key).map(|fl| {
                field_value(
                    train,
                    names,
                    cx,
                    fl,
                    need,
                    format!("{role} of governor `{name}`"),
                )
            })
        };
        let kp = value("kp", ParamKind::Positive, "proportional gain");
        let ki = value("ki", ParamKind::NonNegative, "integral gain");
        let kd = value("kd", ParamKind::NonNegative, "derivative gain");
        let filter = value(
            "filter",
            ParamKind::Positive,
            "derivative filter time constant",
        );
        let min = value("min", ParamKind::Free, "lower torque limit");
        let max = value("max", ParamKind::Free, "upper torque limit");
        let tracking = value(
            "tracking",
            ParamKind::Positive,
            "anti-windup tracking time constant",
        );
        let droop = value("droop", ParamKind::NonNegative, "droop");
        match (kd, filter) {
            (Some(_), None) => cx.error_spanned_by(
                &f["kd"].key,
                format!("the derivative of governor `{name}` needs its filter: add `filter: TF` (a time constant, s)"),
            ),
            (None, Some(_)) => cx.error_spanned_by(
                &f["filter"].key,
                format!("governor `{name}` has a `filter` but no derivative: add `kd: KD` or remove the filter"),
            ),
            _ => {}
        }
        if let (Some(lo), Some(hi)) = (min, max)
            && let (Some(a), Some(b)) = (&train.values[lo].samples, &train.values[hi].samples)
            && a[0] >= b[0]
        {
            cx.error_at(
                train.values[hi].span,
                format!(
                    "the upper torque limit of governor `{name}` ({}) is not above its lower one ({}) at the declared defaults",
                    b[0], a[0]
                ),
            );
        }
        let law = |key: &str| {
            f.get(key).and_then(|fl| {
                signal_law(names, cx, &fl.value, &format!("{key} of governor `{name}`"))
            })
        };
        let reference = law("reference");
        let availability = law("availability");
        let (Some(Some(body)), Some(Some(sensor)), Some(reference), Some(kp), Some(ki)) =
            (body, sensor, reference, kp, ki)
        else {
            continue;
        };
        train.governors.push(Governor {
            name,
            body,
            sensor,
            reference,
            kp,
            ki,
            derivative: kd.zip(filter),
            min,
            max,
            tracking,
            droop,
            availability,
        });
    }
}

/// A reference or availability: an expression of the parameters and inputs (not a law).
fn signal_law(names: &Names, cx: &Ctxt, e: &Expr, what: &str) -> Option<UserLaw> {
    if let Expr::Closure(c) = e {
        cx.error_spanned_by(
            c,
            format!("the {what} is a value, not a law: write an expression of the parameters and inputs; {}", super::LAWS),
        );
        return None;
    }
    let hint = "a governor's reference and availability may use the parameters and the inputs";
    expr::check_idents(cx, e, &names.known(true), what, hint);
    Some(UserLaw {
        var: None,
        body: e.clone(),
    })
}
