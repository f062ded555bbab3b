//! A planetary set: its planets generated as bodies, the rolling constraints of the `rigid`
//! treatment, the contact springs of the `compliant` one.
//!
//! All members' angles are in one fixed frame. A planetary set generates its planets as
//! bodies `NAME_p1 … NAME_pN` (each with `planet_inertia` about its own axis, its angle the
//! absolute one), and in the compliant treatment the contacts `NAME_sp1 …` (sun–planet) and
//! `NAME_rp1 …` (ring–planet). Rolling at a pitch point: sun–planet
//! `r_s Ω_s + r_p Ω_p − r_c Ω_c = 0`, ring–planet `r_r Ω_r − r_p Ω_p − r_c Ω_c = 0`, with
//! `r_p = (r_r − r_s)/2` and the carrier arm `r_c = r_s + r_p`; their sum, the same for every
//! planet, is `(r_s + r_r) Ω_c = r_s Ω_s + r_r Ω_r`.

use syn::{Expr, Ident, parse_quote_spanned};

use super::{count, distinct_members, member, member_with_radius, required};
use crate::ast;
use crate::ctxt::Ctxt;
use crate::expr;
use crate::model::{
    Contribution, Direction, ElemKind, Element, InertiaTerm, ParamKind, Train, Treated,
    TreatedKind, Treatment,
};
use crate::resolve::elements::{Claims, add_term};
use crate::resolve::{Names, add_body, derived_value, field_value, fields, treatment_name, value};
use crate::sym::Sym;

/// The most planets a planetary set may have.
const MAX_PLANETS: usize = 32;

/// The default pressure angle of a compliant planetary set, 20° (rad).
const DEFAULT_PRESSURE_ANGLE: f64 = 0.349_065_850_398_865_9;

pub(in crate::resolve) fn planetary(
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
        &[
            "sun",
            "ring",
            "carrier",
            "planets",
            "planet_inertia",
            "planet_mass",
            "teeth",
        ],
        "a planetary set",
    );
    let sun =
        required(cx, &f, s, "sun", "BODY(RADIUS)").and_then(|f| member_with_radius(names, cx, f));
    let ring =
        required(cx, &f, s, "ring", "BODY(RADIUS)").and_then(|f| member_with_radius(names, cx, f));
    let carrier = required(cx, &f, s, "carrier", "BODY").and_then(|f| member(names, cx, f));
    let n = required(cx, &f, s, "planets", "N").and_then(|f| count(cx, f, MAX_PLANETS));
    let compliant = s.treatments.iter().any(|t| t.kind == "compliant");
    let jp = required(cx, &f, s, "planet_inertia", "J").map(|e| {
        // Rigid, the planets only add kinetic energy (zero is a massless set); compliant,
        // each planet is a body of its own and needs an inertia.
        let need = if compliant {
            ParamKind::Positive
        } else {
            ParamKind::NonNegative
        };
        field_value(
            train,
            names,
            cx,
            e,
            need,
            format!("inertia of each planet of `{name}`"),
        )
    });
    let mp = required(cx, &f, s, "planet_mass", "m").map(|e| {
        field_value(
            train,
            names,
            cx,
            e,
            ParamKind::NonNegative,
            format!("mass of each planet of `{name}`"),
        )
    });
    let radii = match (&sun, &ring) {
        (Some((_, rs, _)), Some((_, rr, _))) => {
            let vs = value(
                train,
                names,
                cx,
                rs,
                ParamKind::Positive,
                format!("sun radius of `{name}`"),
            );
            let vr = value(
                train,
                names,
                cx,
                rr,
                ParamKind::Positive,
                format!("ring radius of `{name}`"),
            );
            Some((vs, vr, (*rs).clone(), (*rr).clone()))
        }
        _ => None,
    };
    let teeth = match (f.get("teeth"), &radii) {
        (Some(t), Some((vs, vr, _, _))) => crate::resolve::teeth::teeth(
            train,
            names,
            cx,
            &t.value,
            &format!("planetary set `{name}`"),
            ("sun", "ring"),
            (*vs, *vr),
        ),
        _ => None,
    };
    let treatments = planetary_treatments(train, names, cx, s, &name);
    let (Some((bs, _, ids)), Some((br, _, idr)), Some((bc, idc)), Some(n), Some(jp), Some(mp)) =
        (sun, ring, carrier, n, jp, mp)
    else {
        return;
    };
    let Some((vs, vr, rs, rr)) = radii else {
        return;
    };
    if !distinct_members(cx, &s.name, &[(bs, &ids), (br, &idr), (bc, &idc)]) {
        return;
    }
    if let Some((zs, zr)) = teeth {
        crate::resolve::teeth::record(
            train,
            crate::model::Toothed {
                name: name.clone(),
                kind: crate::model::TreatedKind::Planetary,
                gear: bs,
                teeth: zs,
                other: br,
                other_teeth: zr,
                housing: bc,
            },
        );
    }
    let span = s.name.span();
    let rp_expr: Expr = parse_quote_spanned!(span=> ((#rr) - (#rs)) / 2.0);
    let rp = derived_value(
        train,
        names,
        &rp_expr,
        ParamKind::Positive,
        format!("planet radius (r_ring − r_sun)/2 of `{name}`"),
        Some(format!("rp_{name}")),
    );
    // A planet radius that is not positive is the ring's fault: point there.
    train.values[rp].span = expr::span_of(&rr);
    let (sym_s, sym_r) = (train.value_sym(vs), train.value_sym(vr));
    train.values[rp].text = Sym::div(Sym::sub(sym_r.clone(), sym_s.clone()), Sym::Num(2.0)).text();
    let rc_expr: Expr = parse_quote_spanned!(span=> ((#rs) + (#rr)) / 2.0);
    let rc = derived_value(
        train,
        names,
        &rc_expr,
        ParamKind::Positive,
        format!("carrier arm r_sun + r_planet of `{name}`"),
        Some(format!("rc_{name}")),
    );
    train.values[rc].text =
        Sym::div(Sym::sum(vec![sym_s.clone(), sym_r.clone()]), Sym::Num(2.0)).text();
    // The planets: generated bodies after every declared one.
    let mut planets = Vec::new();
    for k in 1..=n {
        let pname = Ident::new(&format!("{name}_p{k}"), span);
        if names.bodies.contains_key(&pname.to_string()) {
            cx.error_spanned_by(
                &s.name,
                format!("planetary set `{name}` makes a planet body `{pname}`, which is also declared: rename the set or the body"),
            );
            return;
        }
        planets.push(add_body(train, names, pname, jp, true));
    }
    let (sym_p, sym_c) = (train.value_sym(rp), train.value_sym(rc));
    // Orbital kinetic energy of the planets, ½·N·m_p·r_c²·Ω_c², on the carrier's speed.
    let orbital: Vec<InertiaTerm> = bc
        .map(|c| InertiaTerm {
            inertia: Sym::mul(vec![
                Sym::Num(n as f64),
                train.value_sym(mp),
                sym_c.clone(),
                sym_c.clone(),
            ]),
            speed: vec![(c, Sym::one())],
        })
        .into_iter()
        .collect();
    // Directions of the two contacts of planet p, along the line of action (scaled by
    // cos α in the compliant treatment).
    let sun_dir = |p: usize, scale: &Sym| {
        let mut w = Vec::new();
        add_term(&mut w, bs, Sym::mul2(scale.clone(), sym_s.clone()));
        add_term(&mut w, Some(p), Sym::mul2(scale.clone(), sym_p.clone()));
        add_term(
            &mut w,
            bc,
            Sym::neg(Sym::mul2(scale.clone(), sym_c.clone())),
        );
        w
    };
    let ring_dir = |p: usize, scale: &Sym| {
        let mut w = Vec::new();
        add_term(&mut w, br, Sym::mul2(scale.clone(), sym_r.clone()));
        add_term(
            &mut w,
            Some(p),
            Sym::neg(Sym::mul2(scale.clone(), sym_p.clone())),
        );
        add_term(
            &mut w,
            bc,
            Sym::neg(Sym::mul2(scale.clone(), sym_c.clone())),
        );
        w
    };
    let mut out = Vec::new();
    for (tname, explicit, props) in treatments {
        let contribution = match props {
            None => {
                // (r_s + r_r)·Ω_c − r_s·Ω_s − r_r·Ω_r = 0.
                let mut carrier_row = Vec::new();
                add_term(
                    &mut carrier_row,
                    bc,
                    Sym::sum(vec![sym_s.clone(), sym_r.clone()]),
                );
                add_term(&mut carrier_row, bs, Sym::neg(sym_s.clone()));
                add_term(&mut carrier_row, br, Sym::neg(sym_r.clone()));
                let mut rows = vec![carrier_row];
                rows.extend(planets.iter().map(|&p| sun_dir(p, &Sym::one())));
                Contribution {
                    rows,
                    inertia_terms: orbital.clone(),
                    ..Default::default()
                }
            }
            Some(c) => {
                let a: Expr = c
                    .alpha
                    .clone()
                    .unwrap_or_else(|| parse_quote_spanned!(span=> #DEFAULT_PRESSURE_ANGLE));
                let cos_expr: Expr = parse_quote_spanned!(span=> (#a).cos());
                let ca = derived_value(
                    train,
                    names,
                    &cos_expr,
                    ParamKind::Positive,
                    format!("cosine of the pressure angle of `{name}`"),
                    Some(format!("cos_alpha_{name}")),
                );
                train.values[ca].text = format!("cos({})", expr::expr_text(&a));
                let ca = train.value_sym(ca);
                let mut elements = Vec::new();
                for (k, &p) in planets.iter().enumerate() {
                    for (prefix, w, kk, cc) in [
                        ("sp", sun_dir(p, &ca), c.k_sun, c.c_sun),
                        ("rp", ring_dir(p, &ca), c.k_ring, c.c_ring),
                    ] {
                        let ename = format!("{name}_{prefix}{}", k + 1);
                        train.directions.push(Direction {
                            name: ename.clone(),
                            w: w.clone(),
                            unit: "m",
                        });
                        elements.push(Element {
                            name: ename,
                            kind: ElemKind::CompliantMesh,
                            w,
                            stiffness: Some(kk),
                            spring_law: None,
                            energy_law: None,
                            damping: cc,
                            law: None,
                            play: None,
                            excitation: None,
                            span: s.kw,
                        });
                    }
                }
                Contribution {
                    elements,
                    inertia_terms: orbital.clone(),
                    ..Default::default()
                }
            }
        };
        out.push(Treatment {
            name: tname,
            explicit,
            contribution,
        });
    }
    if out.is_empty() {
        return;
    }
    train.treated.push(Treated {
        name: s.name.clone(),
        kind: TreatedKind::Planetary,
        span: s.kw,
        treatments: out,
    });
}

/// The values of a compliant planetary treatment.
struct CompliantSet {
    k_sun: usize,
    c_sun: Option<usize>,
    k_ring: usize,
    c_ring: Option<usize>,
    /// The pressure angle as written (its value is checked and registered like any other).
    alpha: Option<Expr>,
}

/// `rigid` and `compliant { sun_stiffness, ring_stiffness, sun_damping, ring_damping,
/// pressure_angle }` (an implicit `rigid` when none is listed).
fn planetary_treatments(
    train: &mut Train,
    names: &Names,
    cx: &Ctxt,
    s: &ast::GearSet,
    name: &str,
) -> Vec<(String, bool, Option<CompliantSet>)> {
    let mut out: Vec<(String, bool, Option<CompliantSet>)> = Vec::new();
    for t in &s.treatments {
        let Some(k) = treatment_name(
            cx,
            t,
            &["rigid", "compliant"],
            "planetary",
            "`rigid` or `compliant { sun_stiffness, ring_stiffness, … }`",
        ) else {
            continue;
        };
        if out.iter().any(|(n, _, _)| *n == k) {
            cx.error_spanned_by(&t.kind, format!("treatment `{k}` is given twice"));
            continue;
        }
        match k.as_str() {
            "rigid" => {
                if let Some(f) = &t.fields {
                    cx.error_at(f.brace, "a rigid planetary set takes no properties");
                }
                out.push((k, true, None));
            }
            "compliant" => {
                const KEYS: [&str; 5] = [
                    "sun_stiffness",
                    "ring_stiffness",
                    "sun_damping",
                    "ring_damping",
                    "pressure_angle",
                ];
                let Some(fl) = &t.fields else {
                    cx.error_spanned_by(
                        &t.kind,
                        "a compliant planetary set needs `{ sun_stiffness: k, ring_stiffness: k }` (dampings and `pressure_angle` optional)",
                    );
                    continue;
                };
                let f = fields(cx, &fl.fields, &KEYS, "a compliant planetary set");
                let mut get = |key: &str, need: ParamKind, role: &str| {
                    f.get(key).map(|e| {
                        field_value(train, names, cx, e, need, format!("{role} of `{name}`"))
                    })
                };
                let k_sun = get(
                    "sun_stiffness",
                    ParamKind::Positive,
                    "sun–planet contact stiffness",
                );
                let k_ring = get(
                    "ring_stiffness",
                    ParamKind::Positive,
                    "ring–planet contact stiffness",
                );
                let c_sun = get(
                    "sun_damping",
                    ParamKind::NonNegative,
                    "sun–planet contact damping",
                );
                let c_ring = get(
                    "ring_damping",
                    ParamKind::NonNegative,
                    "ring–planet contact damping",
                );
                let alpha = f.get("pressure_angle").map(|e| e.value.clone());
                get("pressure_angle", ParamKind::NonNegative, "pressure angle");
                let (Some(k_sun), Some(k_ring)) = (k_sun, k_ring) else {
                    cx.error_at(
                        fl.brace,
                        format!("compliant planetary set `{name}` needs `sun_stiffness` and `ring_stiffness`"),
                    );
                    continue;
                };
                out.push((
                    k,
                    true,
                    Some(CompliantSet {
                        k_sun,
                        c_sun,
                        k_ring,
                        c_ring,
                        alpha,
                    }),
                ));
            }
            // Not a treatment name: `treatment_name` reported it.
            _ => {}
        }
    }
    if s.treatments.is_empty() {
        out.push(("rigid".into(), false, None));
    }
    out
}
