//! Gear meshes and the treatments of a gear contact (`rigid`, `compliant { … }`,
//! `slip { … }`, `lossy { … }`), each resolved into what it contributes to a variant.

use super::elements::{Claims, add_term};
use super::springs::{SPRING_KEYS, SpringSpec, spring};
use super::{Names, body_or_ground, field_value, fields, treatment_name, value};
use crate::ast;
use crate::ctxt::Ctxt;
use crate::model::{
    Contribution, Direction, ElemKind, Element, LossySpec, MeshExcitation, ParamKind, Toothed,
    Train, Treated, TreatedKind, Treatment, UserLaw,
};
use crate::sym::Sym;

/// A treatment of a gear contact: its name, its spring (compliant) and its damping, or its
/// efficiencies (lossy).
type ContactTreatment = (
    String,
    Option<SpringSpec>,
    Option<usize>,
    Option<(usize, usize)>,
    Option<Excited>,
);

/// The properties of a mesh excitation: laws of the mesh phase and how the phase runs.
struct Excited {
    variation: Option<UserLaw>,
    error: Option<UserLaw>,
    imposed: Option<usize>,
    /// The first excitation property, for errors.
    span: proc_macro2::Span,
}

/// The properties a compliant mesh adds to a spring's: the excitation by its mesh phase.
const EXCITATION_KEYS: &[&str] = &["variation", "error", "phase"];

/// A law of the mesh phase `|phi| …` (a closure of one argument over the parameters).
fn phase_law(names: &Names, cx: &Ctxt, e: &syn::Expr, role: &str, mesh: &str) -> Option<UserLaw> {
    let syn::Expr::Closure(c) = e else {
        cx.error_spanned_by(
            e,
            format!("the {role} is a law of the mesh phase: `{role}: |phi| …` (e.g. `variation: |phi| 1.0 + eps * phi.cos()`)"),
        );
        return None;
    };
    let var = match c.inputs.iter().collect::<Vec<_>>().as_slice() {
        [syn::Pat::Ident(p)] if p.by_ref.is_none() && p.subpat.is_none() => p.ident.clone(),
        _ => {
            cx.error_spanned_by(
                &c.inputs,
                format!("the {role} law takes one argument, the mesh phase: `|phi| …`"),
            );
            return None;
        }
    };
    let mut known = names.known(false);
    known.insert(var.to_string());
    crate::expr::check_idents(
        cx,
        &c.body,
        &known,
        &format!("{role} law of mesh `{mesh}`"),
        &format!(
            "the law may use the phase `{var}` and the {}",
            names.param_hint()
        ),
    );
    Some(UserLaw {
        var: Some(var),
        body: (*c.body).clone(),
    })
}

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
        let Some(k) = treatment_name(
            cx,
            t,
            &["rigid", "compliant", "slip", "lossy"],
            "mesh",
            "`rigid`, `compliant { stiffness, damping }`, `slip { damping }` or `lossy { forward, backward }`",
        ) else {
            continue;
        };
        if out.iter().any(|(n, _, _, _, _)| *n == k) {
            cx.error_spanned_by(&t.kind, format!("treatment `{k}` is given twice"));
            continue;
        }
        let mut eff = None;
        let mut excited = None;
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
                            ParamKind::Positive,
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
                let compliant_keys: Vec<&str> =
                    SPRING_KEYS.iter().chain(EXCITATION_KEYS).copied().collect();
                let allowed: &[&str] = if k == "compliant" {
                    &compliant_keys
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
                        ParamKind::NonNegative,
                        format!("contact damping of mesh `{name}`"),
                    )),
                    None if k == "slip" => {
                        cx.error_at(fl.brace, format!("slipping mesh `{name}` has no `damping`"));
                        continue;
                    }
                    None => None,
                };
                if k == "compliant"
                    && let Some(first) = fl
                        .fields
                        .iter()
                        .find(|f| EXCITATION_KEYS.contains(&f.key.to_string().as_str()))
                {
                    let variation = f
                        .get("variation")
                        .and_then(|e| phase_law(names, cx, &e.value, "variation", name));
                    let error = f
                        .get("error")
                        .and_then(|e| phase_law(names, cx, &e.value, "error", name));
                    let imposed = match f.get("phase").map(|e| &e.value) {
                        None => None,
                        Some(syn::Expr::Path(p)) if p.path.is_ident("angle") => None,
                        Some(syn::Expr::Call(c))
                            if matches!(&*c.func, syn::Expr::Path(p) if p.path.is_ident("speed"))
                                && c.args.len() == 1 =>
                        {
                            Some(value(
                                train,
                                names,
                                cx,
                                &c.args[0],
                                ParamKind::Free,
                                format!("imposed mean speed of mesh `{name}`"),
                            ))
                        }
                        Some(other) => {
                            cx.error_spanned_by(
                                other,
                                "the mesh phase is `angle` (z × the first gear's angle, a state) or `speed(OMEGA)` (z·OMEGA·t at an imposed mean speed OMEGA, rad/s)",
                            );
                            None
                        }
                    };
                    excited = Some(Excited {
                        variation,
                        error,
                        imposed,
                        span: first.key.span(),
                    });
                }
                (stiff, damp)
            }
            // Not a treatment name: `treatment_name` reported it.
            _ => continue,
        };
        out.push((k, stiff, damp, eff, excited));
    }
    out
}

const MESH_GROUND: &str = "a gear mesh (a gear meshed with the fixed frame could not turn)";

pub(super) fn mesh(
    train: &mut Train,
    names: &Names,
    cx: &Ctxt,
    claims: &mut Claims,
    m: &ast::Mesh,
) {
    if !claims.claim(cx, &m.name) {
        return;
    }
    let name = m.name.to_string();
    let a = body_or_ground(names, cx, &m.a, false, MESH_GROUND);
    let b = body_or_ground(names, cx, &m.b, false, MESH_GROUND);
    let carrier = m
        .carrier
        .as_ref()
        .map(|c| body_or_ground(names, cx, c, true, "the housing of a mesh"));
    let ra = value(
        train,
        names,
        cx,
        &m.ra,
        ParamKind::Positive,
        format!("radius of `{}` in mesh `{name}`", m.a),
    );
    let rb = value(
        train,
        names,
        cx,
        &m.rb,
        ParamKind::Positive,
        format!("radius of `{}` in mesh `{name}`", m.b),
    );
    for (r, e) in [(ra, &m.ra), (rb, &m.rb)] {
        if train.values[r].samples.is_none() {
            cx.error_spanned_by(e, "a radius must be an arithmetic expression of parameters and numbers (+ - * /, powi, sqrt): the macro evaluates it to check the train");
        }
    }
    let props = fields(cx, &m.fields, &["teeth"], "a mesh (its treatments follow)");
    let teeth = props.get("teeth").and_then(|f| {
        super::teeth::teeth(
            train,
            names,
            cx,
            &f.value,
            &format!("mesh `{name}`"),
            (&m.a.to_string(), &m.b.to_string()),
            (ra, rb),
        )
    });
    let sigma = match &m.sign {
        Some(s) if s == "external" => -1.0,
        _ => 1.0,
    };
    let mut treatments = contact_treatments(train, names, cx, &m.treatments, &name);
    let explicit = !m.treatments.is_empty();
    if !explicit {
        treatments.push(("rigid".into(), None, None, None, None));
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
    if let Some((za, zb)) = teeth {
        super::teeth::record(
            train,
            Toothed {
                name: name.clone(),
                kind: TreatedKind::Mesh,
                gear: Some(a),
                teeth: za,
                other: Some(b),
                other_teeth: zb,
                housing: carrier,
            },
        );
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
        .map(|(tname, spring, damping, eff, excited)| {
            let spring = spring.unwrap_or_default();
            let excitation = excited.and_then(|x| {
                let Some((za, _)) = teeth else {
                    cx.error_at(
                        x.span,
                        format!("the excitation of mesh `{name}` is a law of its mesh phase z·θ: declare the tooth counts, `teeth: Z_{} -> Z_{}`", m.a, m.b),
                    );
                    return None;
                };
                if spring.play.is_some() {
                    cx.error_at(
                        x.span,
                        format!("mesh `{name}`: a mesh excitation together with backlash is not supported (give one of them)"),
                    );
                    return None;
                }
                Some(MeshExcitation {
                    teeth: za,
                    gear: a,
                    housing: carrier,
                    variation: x.variation,
                    error: x.error,
                    imposed: x.imposed,
                })
            });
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
                        excitation,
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
