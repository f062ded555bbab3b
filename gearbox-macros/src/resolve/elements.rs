//! Force elements (shafts, dampers, friction laws) and elements with treatments (meshes,
//! planetary sets, differentials), resolved into what each contributes to a variant.

use std::collections::{HashMap, HashSet};

use syn::{Expr, Ident};

use super::{Names, end, field_value, fields, value};
use crate::ast::{self, Item, LinkKind, SetKind};
use crate::ctxt::Ctxt;
use crate::expr;
use crate::model::{
    Contribution, Direction, ElemKind, Element, Law, LossySpec, Need, Play, Train, Treated,
    TreatedKind, Treatment, UserLaw,
};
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
    let a = end(names, cx, &l.a, true, what);
    let b = end(names, cx, &l.b, true, what);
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
            Need::NonNegative,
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
    let a = end(names, cx, &fr.a, false, "friction");
    let b = match &fr.b {
        Some(b) => end(names, cx, b, true, "friction"),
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
        let mut known: HashSet<String> = names.params.keys().cloned().collect();
        known.insert(v.to_string());
        expr::check_idents(
            cx,
            &fr.law.body,
            &known,
            &format!("friction law `{name}`"),
            &format!(
                "the law may use its argument `{v}` and the {}",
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

/// A treatment of a gear contact: its name, its spring (compliant) and its damping, or its
/// efficiencies (lossy).
type ContactTreatment = (
    String,
    Option<SpringSpec>,
    Option<usize>,
    Option<(usize, usize)>,
);

/// The common treatments of a gear contact: `rigid`, `compliant { stiffness, damping,
/// backlash, … }`, `slip { damping }`.
fn contact_treatments(
    train: &mut Train,
    names: &Names,
    cx: &Ctxt,
    list: &[ast::Treatment],
    name: &str,
) -> Vec<ContactTreatment> {
    let mut out: Vec<ContactTreatment> = Vec::new();
    for t in list {
        let k = t.kind.to_string();
        if out.iter().any(|(n, _, _, _)| *n == k) {
            cx.error_spanned_by(&t.kind, format!("treatment `{k}` is given twice"));
            continue;
        }
        let mut eff = None;
        let (stiff, damp) = match k.as_str() {
            "rigid" => {
                if let Some(f) = &t.fields {
                    cx.error_at(f.brace, "a rigid mesh takes no properties");
                }
                (None, None)
            }
            "lossy" => {
                let Some(fl) = &t.fields else {
                    cx.error_spanned_by(
                        &t.kind,
                        "a lossy mesh needs its efficiencies: `lossy { forward: eta_f, backward: eta_b }`",
                    );
                    continue;
                };
                let f = fields(cx, &fl.fields, &["forward", "backward"], "a lossy mesh");
                let mut get = |key: &str, role: &str| {
                    f.get(key).map(|e| {
                        field_value(
                            train,
                            names,
                            cx,
                            e,
                            Need::Positive,
                            format!("{role} of mesh `{name}`"),
                        )
                    })
                };
                let fwd = get("forward", "efficiency when the first gear drives (forward)");
                let bwd = get(
                    "backward",
                    "efficiency when the second gear drives (backward)",
                );
                let (Some(fwd), Some(bwd)) = (fwd, bwd) else {
                    cx.error_at(
                        fl.brace,
                        format!("lossy mesh `{name}` needs `forward` and `backward` efficiencies"),
                    );
                    continue;
                };
                eff = Some((fwd, bwd));
                (None, None)
            }
            "compliant" | "slip" => {
                let allowed: &[&str] = if k == "compliant" {
                    SPRING_KEYS
                } else {
                    &["damping"]
                };
                let what = format!("a {k} mesh");
                let Some(fl) = &t.fields else {
                    cx.error_spanned_by(
                        &t.kind,
                        if k == "compliant" {
                            "a compliant mesh needs `{ stiffness: k, damping: c }`"
                        } else {
                            "a slipping mesh needs `{ damping: c }`"
                        },
                    );
                    continue;
                };
                let f = fields(cx, &fl.fields, allowed, &what);
                let stiff = if k == "compliant" {
                    if !f.contains_key("stiffness") {
                        cx.error_at(
                            fl.brace,
                            format!("compliant mesh `{name}` has no `stiffness`"),
                        );
                        continue;
                    }
                    Some(spring(train, names, cx, &f, &format!("mesh `{name}`"), "m"))
                } else {
                    None
                };
                let damp = match f.get("damping") {
                    Some(e) => Some(field_value(
                        train,
                        names,
                        cx,
                        e,
                        Need::NonNegative,
                        format!("contact damping of mesh `{name}`"),
                    )),
                    None if k == "slip" => {
                        cx.error_at(fl.brace, format!("slipping mesh `{name}` has no `damping`"));
                        continue;
                    }
                    None => None,
                };
                (stiff, damp)
            }
            _ => {
                cx.error_spanned_by(&t.kind, format!("unknown mesh treatment `{k}` (expected `rigid`, `compliant {{ stiffness, damping }}`, `slip {{ damping }}` or `lossy {{ forward, backward }}`)"));
                continue;
            }
        };
        out.push((k, stiff, damp, eff));
    }
    out
}

/// The properties of a spring: a shaft's, or a compliant mesh's contact.
const SPRING_KEYS: &[&str] = &["stiffness", "damping", "backlash", "contact", "energy"];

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
        let mut known: HashSet<String> = names.params.keys().cloned().collect();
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
                Need::Positive,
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
            Need::NonNegative,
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

const MESH_GROUND: &str = "a gear mesh (a gear meshed with the fixed frame could not turn)";

fn mesh(train: &mut Train, names: &Names, cx: &Ctxt, claims: &mut Claims, m: &ast::Mesh) {
    if !claims.claim(cx, &m.name) {
        return;
    }
    let name = m.name.to_string();
    let a = end(names, cx, &m.a, false, MESH_GROUND);
    let b = end(names, cx, &m.b, false, MESH_GROUND);
    let carrier = m
        .carrier
        .as_ref()
        .map(|c| end(names, cx, c, true, "the housing of a mesh"));
    let ra = value(
        train,
        names,
        cx,
        &m.ra,
        Need::Positive,
        format!("radius of `{}` in mesh `{name}`", m.a),
    );
    let rb = value(
        train,
        names,
        cx,
        &m.rb,
        Need::Positive,
        format!("radius of `{}` in mesh `{name}`", m.b),
    );
    for (r, e) in [(ra, &m.ra), (rb, &m.rb)] {
        if train.values[r].samples.is_none() {
            cx.error_spanned_by(e, "a radius must be an arithmetic expression of parameters and numbers (+ - * /, powi, sqrt): the macro evaluates it to check the train");
        }
    }
    let sigma = match &m.sign {
        Some(s) if s == "external" => -1.0,
        _ => 1.0,
    };
    let mut treatments = contact_treatments(train, names, cx, &m.treatments, &name);
    let explicit = !m.treatments.is_empty();
    if !explicit {
        treatments.push(("rigid".into(), None, None, None));
    }
    let (Some(Some(a)), Some(Some(b))) = (a, b) else {
        return;
    };
    let carrier = match carrier {
        None => None,
        Some(Some(c)) => c,
        Some(None) => return,
    };
    if a == b {
        cx.error_spanned_by(&m.b, format!("mesh `{name}` meshes `{}` with itself", m.a));
        return;
    }
    if let (Some(c), Some(id)) = (carrier, &m.carrier)
        && (c == a || c == b)
    {
        cx.error_spanned_by(
            id,
            format!("the housing `{id}` of mesh `{name}` is one of its gears"),
        );
        return;
    }
    if treatments.is_empty() {
        return;
    }
    // w = ra·(e_a − e_c) − σ·rb·(e_b − e_c): the mesh deflection along the line of action,
    // with the gear angles measured relative to the housing `c` (ground when absent).
    let (ras, rbs) = (train.value_sym(ra), train.value_sym(rb));
    let mut w = vec![
        (a, ras.clone()),
        (b, Sym::mul(vec![Sym::Num(-sigma), rbs.clone()])),
    ];
    if carrier.is_some() {
        add_term(
            &mut w,
            carrier,
            Sym::sub(Sym::mul(vec![Sym::Num(sigma), rbs]), ras),
        );
    }
    train.directions.push(Direction {
        name: name.clone(),
        w: w.clone(),
        unit: "m",
    });
    let treatments = treatments
        .into_iter()
        .map(|(tname, spring, damping, eff)| {
            let spring = spring.unwrap_or_default();
            let contribution = if let Some((forward, backward)) = eff {
                Contribution {
                    rows: vec![w.clone()],
                    lossy: Some(LossySpec {
                        a,
                        b,
                        forward,
                        backward,
                    }),
                    ..Default::default()
                }
            } else if tname == "rigid" {
                Contribution {
                    rows: vec![w.clone()],
                    ..Default::default()
                }
            } else {
                Contribution {
                    elements: vec![Element {
                        name: name.clone(),
                        kind: if tname == "compliant" {
                            ElemKind::CompliantMesh
                        } else {
                            ElemKind::SlipMesh
                        },
                        w: w.clone(),
                        stiffness: spring.stiffness,
                        spring_law: spring.law,
                        energy_law: spring.energy,
                        damping,
                        law: None,
                        play: spring.play,
                        span: m.kw,
                    }],
                    ..Default::default()
                }
            };
            Treatment {
                name: tname,
                explicit,
                contribution,
            }
        })
        .collect();
    train.treated.push(Treated {
        name: m.name.clone(),
        kind: TreatedKind::Mesh,
        span: m.kw,
        treatments,
    });
}
