//! Force elements (shafts, dampers, friction laws) resolved into what each contributes to a
//! variant, and the dispatch of every element item (meshes in `meshes.rs`, planetary sets
//! and differentials in `sets/`, a spring's properties in `springs.rs`).

use std::collections::HashSet;

use syn::Ident;

use super::meshes::mesh;
use super::springs::{SPRING_KEYS, spring};
use super::{Names, body_or_ground, field_value, fields};
use crate::ast::{self, Item, LinkKind, SetKind};
use crate::ctxt::Ctxt;
use crate::expr;
use crate::model::{Direction, ElemKind, Element, Law, ParamKind, Train};
use crate::sym::Sym;

/// Element names in use (shafts, dampers, meshes, sets and what they generate).
pub(super) struct Claims(HashSet<String>);

impl Claims {
    pub(super) fn claim(&mut self, cx: &Ctxt, id: &Ident) -> bool {
        let s = id.to_string();
        if !self.0.insert(s.clone()) {
            cx.error_spanned_by(id, format!("element `{s}` is declared twice"));
            return false;
        }
        true
    }
}

pub(super) fn resolve(train: &mut Train, names: &mut Names, cx: &Ctxt) {
    let mut claims = Claims(HashSet::new());
    let (mut n_damper, mut n_friction) = (0, 0);
    let items = names.train.items.iter();
    for item in items {
        match item {
            Item::Link(l) => link(train, names, cx, &mut claims, l, &mut n_damper),
            Item::Friction(f) => friction(train, names, cx, &mut claims, f, &mut n_friction),
            Item::Mesh(m) => mesh(train, names, cx, &mut claims, m),
            Item::Set(s) if s.kind == SetKind::Planetary => {
                super::sets::planetary(train, names, cx, &mut claims, s)
            }
            Item::Set(s) => super::sets::differential(train, names, cx, &mut claims, s),
            _ => {}
        }
    }
}

fn link(
    train: &mut Train,
    names: &Names,
    cx: &Ctxt,
    claims: &mut Claims,
    l: &ast::Link,
    n_damper: &mut usize,
) {
    let what = if l.kind == LinkKind::Shaft {
        "a shaft"
    } else {
        "a damper"
    };
    let name = match (&l.name, l.kind) {
        (Some(n), _) => {
            if !claims.claim(cx, n) {
                return;
            }
            n.to_string()
        }
        (None, LinkKind::Shaft) => {
            cx.error_at(l.kw, "a shaft needs a name, its deflection is a state: `shaft NAME: a -> b { stiffness: k }`");
            return;
        }
        (None, LinkKind::Damper) => {
            *n_damper += 1;
            format!("damper{n_damper}")
        }
    };
    let a = body_or_ground(names, cx, &l.a, true, what);
    let b = body_or_ground(names, cx, &l.b, true, what);
    let f = match l.kind {
        LinkKind::Shaft => fields(cx, &l.fields.fields, SPRING_KEYS, what),
        LinkKind::Damper => fields(cx, &l.fields.fields, &["damping"], what),
    };
    let spring = match (l.kind, f.get("stiffness")) {
        (LinkKind::Shaft, Some(_)) => Some(spring(
            train,
            names,
            cx,
            &f,
            &format!("shaft `{name}`"),
            "rad",
        )),
        (LinkKind::Shaft, None) => {
            cx.error_at(l.fields.brace, format!("shaft `{name}` has no stiffness: write `{{ stiffness: k }}` (a shaft without a spring is a `damper`)"));
            None
        }
        _ => None,
    };
    let kind_word = if l.kind == LinkKind::Shaft {
        "shaft"
    } else {
        "damper"
    };
    let damping = match f.get("damping") {
        Some(e) => Some(field_value(
            train,
            names,
            cx,
            e,
            ParamKind::NonNegative,
            format!("damping of {kind_word} `{name}`"),
        )),
        None if l.kind == LinkKind::Damper => {
            cx.error_at(
                l.fields.brace,
                format!("damper `{name}` has no damping: write `{{ damping: c }}`"),
            );
            None
        }
        None => None,
    };
    let (Some(a), Some(b)) = (a, b) else { return };
    if a == b {
        let msg = if a.is_none() {
            format!("{what} from `ground` to `ground` does nothing")
        } else {
            format!("{what} from `{}` to itself", l.a)
        };
        cx.error_spanned_by(&l.b, msg);
        return;
    }
    if l.kind == LinkKind::Shaft && spring.is_none() {
        return;
    }
    let spring = spring.unwrap_or_default();
    let mut w = Vec::new();
    if let Some(a) = a {
        w.push((a, Sym::one()));
    }
    if let Some(b) = b {
        w.push((b, Sym::Num(-1.0)));
    }
    let kind = if l.kind == LinkKind::Shaft {
        ElemKind::Shaft
    } else {
        ElemKind::Damper
    };
    train.directions.push(Direction {
        name: name.clone(),
        w: w.clone(),
        unit: "rad",
    });
    train.elements.push(Element {
        name,
        kind,
        w,
        stiffness: spring.stiffness,
        spring_law: spring.law,
        energy_law: spring.energy,
        damping,
        law: None,
        play: spring.play,
        excitation: None,
        span: l.kw,
    });
}

fn friction(
    train: &mut Train,
    names: &Names,
    cx: &Ctxt,
    claims: &mut Claims,
    fr: &ast::Friction,
    n_friction: &mut usize,
) {
    let name = match &fr.name {
        Some(n) => {
            if !claims.claim(cx, n) {
                return;
            }
            n.to_string()
        }
        None => {
            *n_friction += 1;
            format!("friction{n_friction}")
        }
    };
    let a = body_or_ground(names, cx, &fr.a, false, "friction");
    let b = match &fr.b {
        Some(b) => body_or_ground(names, cx, b, true, "friction"),
        None => Some(None),
    };
    let var = match fr.law.inputs.iter().collect::<Vec<_>>().as_slice() {
        [syn::Pat::Ident(p)] if p.by_ref.is_none() && p.subpat.is_none() => Some(p.ident.clone()),
        _ => {
            cx.error_spanned_by(
                &fr.law.inputs,
                "a friction law takes one argument, the sliding speed: `|w| c * w`",
            );
            None
        }
    };
    if let Some(v) = &var {
        let mut known = names.known(true);
        known.insert(v.to_string());
        expr::check_idents(
            cx,
            &fr.law.body,
            &known,
            &format!("friction law `{name}`"),
            &format!(
                "the law may use its argument `{v}`, the inputs and the {}",
                names.param_hint()
            ),
        );
    }
    let (Some(Some(a)), Some(b), Some(var)) = (a, b, var) else {
        return;
    };
    if b == Some(a) {
        cx.error_spanned_by(
            fr.b.as_ref().unwrap_or(&fr.a),
            format!("friction from `{}` to itself", fr.a),
        );
        return;
    }
    let mut w = vec![(a, Sym::one())];
    if let Some(b) = b {
        w.push((b, Sym::Num(-1.0)));
    }
    train.elements.push(Element {
        name,
        kind: ElemKind::Friction,
        w,
        stiffness: None,
        spring_law: None,
        energy_law: None,
        play: None,
        excitation: None,
        damping: None,
        law: Some(Law {
            var,
            body: (*fr.law.body).clone(),
        }),
        span: fr.kw,
    });
}

/// Add `coef` to body `b`'s entry of a direction (ground, `None`, is left out).
pub(super) fn add_term(w: &mut Vec<(usize, Sym)>, b: Option<usize>, coef: Sym) {
    let Some(b) = b else { return };
    match w.iter_mut().find(|(k, _)| *k == b) {
        Some((_, c)) => *c = Sym::sum(vec![c.clone(), coef]),
        None => w.push((b, coef)),
    }
}
