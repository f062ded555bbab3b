//! Name resolution: the syntax of `ast.rs` into the resolved train of `model.rs`. Every name
//! is looked up once here; local mistakes (an unknown name, a missing or unknown property, a
//! duplicate) are reported while resolving each item, every error goes to the `Ctxt`.
//!
//! * `mod.rs`: parameters, inputs, values, bodies, torques, variant blocks;
//! * `elements.rs`: shafts, dampers, friction laws, and the dispatch of the element items;
//! * `properties.rs`: looking up an element's properties and treatments by name;
//! * `springs.rs`: a spring's properties (stiffness or law, damping, play);
//! * `meshes.rs`: gear meshes and the treatments of a gear contact;
//! * `sets/`: planetary sets and differentials;
//! * `switches.rs`: clutches, brakes, freewheels;
//! * `governors.rs`: speed governors;
//! * `teeth.rs`: tooth counts of meshes and planetary sets;
//! * `outputs.rs`: output expressions as linear combinations.

mod elements;
mod governors;
mod meshes;
mod outputs;
mod properties;
mod sets;
mod springs;
mod switches;
pub(crate) mod teeth;

pub(crate) use properties::{fields, treatment_name};

use std::cell::RefCell;
use std::collections::{HashMap, HashSet};

use quote::ToTokens;
use syn::{Expr, Ident};

use crate::ast::{self, Item};
use crate::ctxt::Ctxt;
use crate::expr;
use crate::model::{
    self, Body, Input, Param, ParamKind, SAMPLES, Torque, Train, Value, VariantDecl,
};

/// The names of the elements, gear sets and switching elements resolved so far: a new
/// element's name must differ from them.
fn declared_names(train: &Train) -> HashSet<String> {
    train
        .elements
        .iter()
        .map(|e| e.name.clone())
        .chain(train.treated.iter().map(|t| t.name.to_string()))
        .chain(train.switches.iter().map(|s| s.name.clone()))
        .collect()
}

fn split_doc(docs: &[String]) -> (String, String) {
    let doc = docs.join(" ").trim().to_string();
    if let (Some(open), Some(close)) = (doc.rfind('['), doc.rfind(']'))
        && open < close
    {
        let unit = doc[open + 1..close].trim().to_string();
        let rest = format!("{}{}", doc[..open].trim_end(), &doc[close + 1..]);
        return (rest.trim().to_string(), unit);
    }
    (doc, String::new())
}

/// Deterministic perturbation factors in [0.5, 2] for sample `s` and parameter `i`.
fn sample_factor(s: usize, i: usize) -> f64 {
    if s == 0 {
        return 1.0;
    }
    let mut z = (s as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (i as u64).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z ^= z >> 31;
    z = z.wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 29;
    let u = (z >> 11) as f64 / (1u64 << 53) as f64;
    0.5 * 4f64.powf(u)
}

/// The names declared so far, for lookups.
pub(crate) struct Names<'a> {
    params: HashMap<String, usize>,
    inputs: HashMap<String, usize>,
    bodies: HashMap<String, usize>,
    /// Bodies in declaration order, for messages.
    body_order: Vec<String>,
    train: &'a ast::Train,
    /// Value of each shared field ([`ast::Shared`]) seen so far.
    shared: RefCell<HashMap<usize, usize>>,
}

/// Resolve the whole declaration. Returns the train even when errors were reported, so
/// that the fallback can emit its types.
pub fn resolve(input: &ast::Input, cx: &Ctxt) -> Train {
    let t = &input.train;
    for e in &t.errors {
        cx.push(e.clone());
    }
    let mut train = Train {
        krate: input.krate.clone(),
        vis: t.vis.clone(),
        name: t.name.clone(),
        doc: t.docs.join(" ").trim().to_string(),
        params: Vec::new(),
        inputs: Vec::new(),
        values: Vec::new(),
        bodies: Vec::new(),
        elements: Vec::new(),
        treated: Vec::new(),
        torques: Vec::new(),
        switches: Vec::new(),
        governors: Vec::new(),
        outputs: Vec::new(),
        decls: Vec::new(),
        directions: Vec::new(),
        toothed: Vec::new(),
    };
    let mut names = Names {
        params: HashMap::new(),
        inputs: HashMap::new(),
        bodies: HashMap::new(),
        body_order: Vec::new(),
        train: t,
        shared: RefCell::new(HashMap::new()),
    };
    params(&mut train, &mut names, cx);
    bodies(&mut train, &mut names, cx);
    elements::resolve(&mut train, &mut names, cx);
    switches::resolve(&mut train, &names, cx);
    governors::resolve(&mut train, &names, cx);
    torques(&mut train, &names, cx);
    outputs::resolve(&mut train, &names, cx);
    variant_decls(&mut train, t, cx);
    // Strictest use decides what validation requires of a parameter.
    for v in &train.values {
        if let Some(p) = v.param {
            let param = &mut train.params[p];
            if v.need > param.need {
                param.need = v.need;
                param.role = v.role.clone();
            }
        }
    }
    train
}

/// Parameters and inputs share one namespace: both are names a user expression may use.
fn params(train: &mut Train, names: &mut Names, cx: &Ctxt) {
    for item in &names.train.items {
        match item {
            Item::Param(p) => {
                let s = p.name.to_string();
                if names.params.contains_key(&s) || names.inputs.contains_key(&s) {
                    cx.error_spanned_by(&p.name, format!("`{s}` is declared twice"));
                    continue;
                }
                let default = match expr::number(&p.default) {
                    Some(v) if v.is_finite() => v,
                    _ => {
                        cx.error_spanned_by(
                            &p.default,
                            "a parameter's default must be a number, e.g. `param k1 = 1000.0;`",
                        );
                        0.0
                    }
                };
                let (doc, unit) = split_doc(&p.docs);
                names.params.insert(s, train.params.len());
                train.params.push(Param {
                    name: p.name.clone(),
                    default,
                    doc,
                    unit,
                    need: ParamKind::Free,
                    role: String::new(),
                });
            }
            Item::Input(i) => {
                let s = i.name.to_string();
                if names.params.contains_key(&s) || names.inputs.contains_key(&s) {
                    cx.error_spanned_by(&i.name, format!("`{s}` is declared twice"));
                    continue;
                }
                names.inputs.insert(s, train.inputs.len());
                train.inputs.push(Input {
                    name: i.name.clone(),
                });
            }
            _ => {}
        }
    }
}

impl Names<'_> {
    /// The names a user expression may read: the parameters (and, with `inputs`, the
    /// inputs), and the names of statements that did not parse, which are not reported
    /// again as unknown.
    pub(crate) fn known(&self, inputs: bool) -> HashSet<String> {
        let mut known: HashSet<String> = self.params.keys().cloned().collect();
        if inputs {
            known.extend(self.inputs.keys().cloned());
        }
        known.extend(self.train.broken.names.iter().cloned());
        known
    }

    fn param_hint(&self) -> String {
        let mut v: Vec<_> = self.params.iter().collect();
        v.sort_by_key(|(_, i)| **i);
        let list: Vec<&str> = v.iter().map(|(k, _)| k.as_str()).collect();
        if list.is_empty() {
            "no parameters are declared".into()
        } else {
            format!("parameters: {}", list.join(", "))
        }
    }
}

/// An element value: checked identifiers, generic code, text, numeric samples.
pub(crate) fn value(
    train: &mut Train,
    names: &Names,
    cx: &Ctxt,
    e: &Expr,
    need: ParamKind,
    role: String,
) -> usize {
    if let Expr::Closure(c) = e {
        cx.error_spanned_by(
            c,
            format!(
                "the {role} is a value, not a law: write an expression of the parameters; {LAWS}"
            ),
        );
        return placeholder(train, names, c.or1_token.span, role);
    }
    expr::check_idents(cx, e, &names.known(false), &role, &names.param_hint());
    derived_value(train, names, e, need, role, None)
}

/// The properties that take a law `|x| …`, for the message of a closure where a value
/// belongs.
pub(crate) const LAWS: &str = "a law `|x| …` is taken by a spring's `stiffness` and `energy` (a shaft, a compliant mesh), a compliant mesh's `variation` and `error`, a clutch's or brake's `kinetic`, and `friction NAME: A [-> B] = |w| …`";

/// A stand-in value (1.0) for one whose mistake is already reported, so the element it
/// belongs to is still declared and checked (a body without inertia is still a body).
pub(crate) fn placeholder(
    train: &mut Train,
    names: &Names,
    span: proc_macro2::Span,
    role: String,
) -> usize {
    let one: Expr = syn::parse_quote_spanned!(span=> 1.0);
    derived_value(train, names, &one, ParamKind::Free, role, None)
}

/// A value the macro builds from others (a planet radius): no identifier check, an optional
/// label for the equations.
pub(crate) fn derived_value(
    train: &mut Train,
    names: &Names,
    e: &Expr,
    need: ParamKind,
    role: String,
    label: Option<String>,
) -> usize {
    let param = match e {
        Expr::Path(p) if p.qself.is_none() && p.path.segments.len() == 1 => names
            .params
            .get(&p.path.segments[0].ident.to_string())
            .copied(),
        _ => None,
    };
    let code = if param.is_some() {
        e.to_token_stream()
    } else {
        expr::generic(e)
    };
    let samples: Option<Vec<f64>> = (0..SAMPLES)
        .map(|s| {
            expr::eval(e, &|n: &str| {
                names
                    .params
                    .get(n)
                    .map(|&i| train.params[i].default * sample_factor(s, i))
            })
        })
        .collect();
    let text = expr::expr_text(e);
    train.values.push(Value {
        code,
        text,
        param,
        need,
        role,
        samples,
        span: expr::span_of(e),
        label,
    });
    train.values.len() - 1
}

/// The value of an element's field. The copies a `chain` makes of one field are one value:
/// checked (and any mistake in it reported) at the first copy, reused by the others.
pub(crate) fn field_value(
    train: &mut Train,
    names: &Names,
    cx: &Ctxt,
    f: &ast::Field,
    need: ParamKind,
    role: String,
) -> usize {
    let Some(sh) = &f.shared else {
        return value(train, names, cx, &f.value, need, role);
    };
    if let Some(&v) = names.shared.borrow().get(&sh.id) {
        return v;
    }
    let v = value(train, names, cx, &f.value, need, sh.role.clone());
    names.shared.borrow_mut().insert(sh.id, v);
    v
}

fn bodies(train: &mut Train, names: &mut Names, cx: &Ctxt) {
    for item in &names.train.items {
        if let Item::Body(b) = item {
            let s = b.name.to_string();
            if s == "ground" {
                cx.error_spanned_by(
                    &b.name,
                    "`ground` is the fixed frame and cannot be declared as a body",
                );
                continue;
            }
            if names.bodies.contains_key(&s) {
                cx.error_spanned_by(&b.name, format!("body `{s}` is declared twice"));
                continue;
            }
            let f = fields(cx, &b.fields.fields, &["inertia"], "a body");
            let inertia = match f.get("inertia") {
                Some(e) => field_value(
                    train,
                    names,
                    cx,
                    e,
                    ParamKind::Positive,
                    format!("inertia of body `{s}`"),
                ),
                None => {
                    cx.error_at(
                        b.fields.brace,
                        format!("body `{s}` has no inertia: write `body {s} {{ inertia: J }}`"),
                    );
                    // Still a body, so its uses are not reported as undeclared.
                    placeholder(
                        train,
                        names,
                        b.fields.brace,
                        format!("inertia of body `{s}`"),
                    )
                }
            };
            add_body(train, names, b.name.clone(), inertia, false);
        }
    }
    if train.bodies.is_empty()
        && !names.train.items.iter().any(|i| matches!(i, Item::Body(_)))
        && !names.train.broken.may_be(&["body", "chain"])
    {
        cx.error_spanned_by(
            &names.train.name,
            format!("train `{}` declares no body", names.train.name),
        );
    }
}

/// Add a body to the train and to the names.
pub(crate) fn add_body(
    train: &mut Train,
    names: &mut Names,
    name: Ident,
    inertia: usize,
    generated: bool,
) -> usize {
    let s = name.to_string();
    names.bodies.insert(s.clone(), train.bodies.len());
    names.body_order.push(s);
    train.bodies.push(Body {
        name,
        inertia,
        generated,
    });
    train.bodies.len() - 1
}

/// Resolve the body an element ends at (or `ground`, where `ground_ok`): `Some(Some(i))` a
/// body, `Some(None)` ground, `None` an unknown name or a ground not allowed (reported).
pub(crate) fn body_or_ground(
    names: &Names,
    cx: &Ctxt,
    id: &Ident,
    ground_ok: bool,
    what: &str,
) -> Option<Option<usize>> {
    let s = id.to_string();
    if s == "ground" {
        if ground_ok {
            return Some(None);
        }
        cx.error_spanned_by(id, format!("{what} cannot end at `ground`"));
        return None;
    }
    match names.bodies.get(&s) {
        Some(&i) => Some(Some(i)),
        // Declared by a statement that did not parse: reported there.
        None if names.train.broken.declares(&s) => None,
        None => {
            let known: Vec<&str> = names.body_order.iter().map(String::as_str).collect();
            cx.error_spanned_by(
                id,
                format!(
                    "`{s}` is not a declared body (bodies: {})",
                    name_list(&known)
                ),
            );
            None
        }
    }
}

/// Names joined by `, `, with a run of numbered names (a chain's lumps `shaft_1`,
/// `shaft_2`, …) shown as `shaft_1 … shaft_200`.
fn name_list(names: &[&str]) -> String {
    fn split(n: &str) -> Option<(&str, usize)> {
        let stem = n.trim_end_matches(|c: char| c.is_ascii_digit());
        if stem.len() == n.len() || !stem.ends_with('_') {
            return None;
        }
        Some((stem, n[stem.len()..].parse().ok()?))
    }
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < names.len() {
        let mut j = i + 1;
        if let Some((stem, first)) = split(names[i]) {
            while j < names.len() && split(names[j]) == Some((stem, first + (j - i))) {
                j += 1;
            }
        }
        if j - i >= 3 {
            out.push(format!("{} … {}", names[i], names[j - 1]));
        } else {
            out.extend(names[i..j].iter().map(|n| n.to_string()));
        }
        i = j;
    }
    out.join(", ")
}

fn torques(train: &mut Train, names: &Names, cx: &Ctxt) {
    let mut any = false;
    for item in &names.train.items {
        if let Item::Torque(tq) = item {
            any = true;
            let input = match names.inputs.get(&tq.input.to_string()) {
                Some(&i) => Some(i),
                None if names.train.broken.declares(&tq.input.to_string()) => None,
                None => {
                    let what = if names.params.contains_key(&tq.input.to_string()) {
                        "is a parameter, not an input"
                    } else {
                        "is not a declared input"
                    };
                    cx.error_spanned_by(
                        &tq.input,
                        format!(
                            "`{}` {what}: declare it with `input {};`",
                            tq.input, tq.input
                        ),
                    );
                    None
                }
            };
            let body = body_or_ground(names, cx, &tq.body, false, "a torque");
            if let (Some(input), Some(Some(body))) = (input, body) {
                train.torques.push(Torque { input, body });
            }
        }
    }
    // A statement that did not parse may have been the torque (or an input's torque).
    let maybe_torque = names.train.broken.may_be(&["torque", "governor"]);
    let governed = names
        .train
        .items
        .iter()
        .any(|it| matches!(it, Item::Governor(_)));
    if !any && !governed && !maybe_torque {
        cx.error_spanned_by(
            &names.train.name,
            format!(
                "nothing drives train `{}`: apply an input with `torque INPUT -> BODY;`",
                names.train.name
            ),
        );
    }
    // What the laws read (a clutch's capacity, a governor's reference or availability, a
    // friction law): an input read there need not drive a body.
    let laws = train
        .switches
        .iter()
        .flat_map(|s| [&s.kinetic, &s.holding].into_iter().flatten())
        .chain(
            train
                .governors
                .iter()
                .flat_map(|g| std::iter::once(&g.reference).chain(&g.availability)),
        )
        .map(|law| &law.body)
        .chain(
            train
                .elements
                .iter()
                .filter_map(|e| e.law.as_ref().map(|l| &l.body)),
        );
    let in_laws: HashSet<String> = laws.flat_map(expr::idents).collect();
    for (i, inp) in train.inputs.iter().enumerate() {
        if (any || governed)
            && !maybe_torque
            && !in_laws.contains(&inp.name.to_string())
            && !train.torques.iter().any(|t| t.input == i)
            && !names
                .train
                .items
                .iter()
                .any(|it| matches!(it, Item::Torque(t) if t.input == inp.name))
        {
            cx.error_spanned_by(
                &inp.name,
                format!(
                    "input `{}` drives no body: add `torque {} -> BODY;`",
                    inp.name, inp.name
                ),
            );
        }
    }
}

fn variant_decls(train: &mut Train, t: &ast::Train, cx: &Ctxt) {
    for item in &t.items {
        if let Item::Variant(v) = item {
            if train.decls.iter().any(|o| o.name == v.name) {
                cx.error_spanned_by(&v.name, format!("variant `{}` is declared twice", v.name));
                continue;
            }
            train.decls.push(VariantDecl {
                name: v.name.clone(),
                doc: v.docs.join(" "),
                states: v.states.as_ref().map(|(s, refs)| {
                    let refs = refs
                        .iter()
                        .map(|r| match r {
                            ast::StateRef::Speed(id) => model::StateRef::Speed(id.clone()),
                            ast::StateRef::Deflection(id) => {
                                model::StateRef::Deflection(id.clone())
                            }
                        })
                        .collect();
                    (*s, refs)
                }),
            });
        }
    }
    let vnames = train.variant_names();
    let from = if train
        .treated
        .iter()
        .all(|t| t.kind == model::TreatedKind::Mesh)
    {
        "from its mesh treatments"
    } else {
        "from its treatments"
    };
    for d in &train.decls {
        if !vnames.iter().any(|v| d.name == v.as_str()) {
            cx.error_spanned_by(
                &d.name,
                format!(
                    "unknown variant `{}` (this train's variants, {from}: {})",
                    d.name,
                    vnames.join(", ")
                ),
            );
        }
    }
}

/// A body of the train by name (after resolution), for the derivation's state lists.
pub fn body_index(train: &Train, name: &str) -> Option<usize> {
    train.bodies.iter().position(|b| b.name == name)
}
