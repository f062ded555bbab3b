//! A bevel differential: the case and two side gears, `open` (the case at the mean of the
//! side gears) or `locked`.

use super::{distinct_members, member, required};
use crate::ast;
use crate::ctxt::Ctxt;
use crate::model::{Contribution, InertiaTerm, ParamKind, Train, Treated, TreatedKind, Treatment};
use crate::resolve::elements::{Claims, add_term};
use crate::resolve::{Names, field_value, fields, treatment_name};
use crate::sym::Sym;

pub(in crate::resolve) fn differential(
    train: &mut Train,
    names: &mut Names,
    cx: &Ctxt,
    claims: &mut Claims,
    s: &ast::GearSet,
) {
    if !claims.claim(cx, &s.name) {
        return;
    }
    let name = s.name.to_string();
    let f = fields(
        cx,
        &s.fields,
        &["case", "left", "right", "spider_inertia"],
        "a differential",
    );
    let case = required(cx, &f, s, "case", "BODY").and_then(|f| member(names, cx, f));
    let left = required(cx, &f, s, "left", "BODY").and_then(|f| member(names, cx, f));
    let right = required(cx, &f, s, "right", "BODY").and_then(|f| member(names, cx, f));
    let spider = f.get("spider_inertia").map(|e| {
        field_value(
            train,
            names,
            cx,
            e,
            ParamKind::NonNegative,
            format!("spider inertia of `{name}`"),
        )
    });
    let mut treatments: Vec<(String, bool)> = Vec::new();
    for t in &s.treatments {
        let Some(k) = treatment_name(
            cx,
            t,
            &["open", "locked"],
            "differential",
            "`open` or `locked`",
        ) else {
            continue;
        };
        if treatments.iter().any(|(n, _)| *n == k) {
            cx.error_spanned_by(&t.kind, format!("treatment `{k}` is given twice"));
            continue;
        }
        if let Some(fl) = &t.fields {
            cx.error_at(
                fl.brace,
                format!("treatment `{k}` of a differential takes no properties"),
            );
        }
        treatments.push((k, true));
    }
    if s.treatments.is_empty() {
        treatments.push(("open".into(), false));
    }
    let (Some((bc, idc)), Some((bl, idl)), Some((br, idr))) = (case, left, right) else {
        return;
    };
    if !distinct_members(cx, &s.name, &[(bc, &idc), (bl, &idl), (br, &idr)]) {
        return;
    }
    let term = |w: &mut Vec<(usize, Sym)>, b: Option<usize>, c: f64| add_term(w, b, Sym::Num(c));
    let mut out = Vec::new();
    for (tname, explicit) in treatments {
        let contribution = if tname == "open" {
            // Ω_case = (Ω_left + Ω_right)/2; the spiders spin at (Ω_left − Ω_right)/2.
            let mut row = Vec::new();
            term(&mut row, bc, 2.0);
            term(&mut row, bl, -1.0);
            term(&mut row, br, -1.0);
            let mut speed = Vec::new();
            term(&mut speed, bl, 0.5);
            term(&mut speed, br, -0.5);
            Contribution {
                rows: vec![row],
                lossy: None,
                elements: Vec::new(),
                inertia_terms: spider
                    .map(|j| InertiaTerm {
                        inertia: train.value_sym(j),
                        speed,
                    })
                    .into_iter()
                    .collect(),
            }
        } else {
            let mut l = Vec::new();
            term(&mut l, bl, 1.0);
            term(&mut l, bc, -1.0);
            let mut r = Vec::new();
            term(&mut r, br, 1.0);
            term(&mut r, bc, -1.0);
            Contribution {
                rows: vec![l, r],
                ..Default::default()
            }
        };
        out.push(Treatment {
            name: tname,
            explicit,
            contribution,
        });
    }
    train.treated.push(Treated {
        name: s.name.clone(),
        kind: TreatedKind::Differential,
        span: s.kw,
        treatments: out,
    });
}
