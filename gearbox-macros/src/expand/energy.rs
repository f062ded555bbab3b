//! Stored energy, input power and dissipated power of a variant, as symbols: kinetic
//! energy block by block, each spring's stored energy (½·k·d², a user's `energy` law, or
//! the Gauss–Legendre integral of its force law), the inputs' power and every dissipative
//! element's share.

use proc_macro2::TokenStream;
use quote::quote;

use super::code::{body_speed, deflection_sym, input_sym, law_sym};
use crate::derive::Variant;
use crate::model::{ElemKind, Train};
use crate::sym::Sym;

/// Stored energy, input power and dissipated power.
pub fn energy_power(train: &Train, v: &Variant) -> (Sym, Sym, Sym) {
    let mut kinetic = Vec::new();
    for bl in &v.blocks {
        for &b in &bl.members {
            let speed = body_speed(train, v, b);
            kinetic.push(Sym::mul(vec![
                train.value_sym(train.bodies[b].inertia),
                speed.clone(),
                speed,
            ]));
        }
    }
    for t in &v.inertia_terms {
        let speed = Sym::sum(
            t.speed
                .iter()
                .map(|(b, c)| Sym::mul2(c.clone(), body_speed(train, v, *b)))
                .collect(),
        );
        kinetic.push(Sym::mul(vec![t.inertia.clone(), speed.clone(), speed]));
    }
    let mut potential = Vec::new();
    let mut dissipated = Vec::new();
    let mut excitation_power = Vec::new();
    for (i, e) in v.elements.iter().enumerate() {
        let Some(d) = deflection_sym(v, i) else {
            continue_dissipation(train, e, i, &mut dissipated);
            continue;
        };
        if let Some(x) = &e.excitation {
            // U = v(φ)·E(δ + e(φ)), the excitation's lets recomputed where the forces are not
            // in scope (the energy function).
            let ex = super::excitation::excitation_lets(train, v, i, x);
            let exc = ex.code;
            let de = Sym::add(vec![(false, d.clone()), (false, ex.error.clone())]).code();
            let en = stored_energy(train, e, &Sym::Raw(String::new(), quote!(__dd))).code();
            let kv = ex.variation.code();
            potential.push(Sym::mul2(
                Sym::Num(2.0),
                Sym::Raw(String::new(), quote!({ #exc let __dd: D = #de; #kv * #en })),
            ));
            // The excitation's power (an external source): (v'(φ)·E(δ_e) + f·e'(φ))·φ̇,
            // from the forces' lets.
            let en_de = stored_energy(train, e, &Sym::name(format!("__de{i}"), "")).code();
            let (dkv, dte) = (ex.variation_rate.code(), ex.error_rate.code());
            let (fi, phr) = (
                quote::format_ident!("__f{}", i),
                quote::format_ident!("__phr{}", i),
            );
            excitation_power.push(Sym::Raw(
                String::new(),
                quote!(((#dkv * #en_de + #fi * #dte) * #phr)),
            ));
            continue_dissipation(train, e, i, &mut dissipated);
            continue;
        }
        match (e.stiffness, e.play) {
            (Some(k), None) => potential.push(Sym::mul(vec![train.value_sym(k), d.clone(), d])),
            _ if e.is_spring() => {
                // Twice the stored energy (the sum is halved): ∫ s(δ) dδ outside the gap.
                let v = stored_energy(train, e, &d);
                potential.push(Sym::mul2(Sym::Num(2.0), v));
            }
            _ => {}
        }
        continue_dissipation(train, e, i, &mut dissipated);
    }
    let energy = Sym::mul2(
        Sym::Num(0.5),
        Sym::sum(kinetic.into_iter().chain(potential).collect()),
    );
    let input = Sym::sum(
        train
            .torques
            .iter()
            .map(|t| Sym::mul2(input_sym(train, t.input), body_speed(train, v, t.body)))
            .chain(train.governors.iter().enumerate().map(|(g, gov)| {
                Sym::mul2(
                    super::governor::torque_sym(train, g),
                    body_speed(train, v, gov.body),
                )
            }))
            .chain(excitation_power)
            .collect(),
    );
    (energy, input, Sym::sum(dissipated))
}

/// The power element `i` dissipates: its damper's `c·ḋ²`, a friction law's `f·ḋ`, a
/// backlash contact's `(f − s)·ḋ` (all of its force but the spring's).
fn continue_dissipation(
    train: &Train,
    e: &crate::model::Element,
    i: usize,
    dissipated: &mut Vec<Sym>,
) {
    let rate = if e.excitation.is_some() {
        Sym::name(format!("__re{i}"), "")
    } else {
        Sym::name(format!("__rate{i}"), "")
    };
    if e.play.is_some() {
        let f = Sym::sub(
            Sym::name(format!("__f{i}"), ""),
            Sym::name(format!("__sp{i}"), ""),
        );
        dissipated.push(Sym::mul2(f, rate));
        return;
    }
    if let Some(c) = e.damping {
        dissipated.push(Sym::mul(vec![
            train.value_sym(c),
            rate.clone(),
            rate.clone(),
        ]));
    }
    if e.kind == ElemKind::Friction {
        dissipated.push(Sym::mul2(Sym::name(format!("__f{i}"), ""), rate));
    }
}

/// Gauss–Legendre nodes and weights of 8 points on `[0, 1]` (exact for polynomials of
/// degree 15).
const GL8: [(f64, f64); 8] = [
    (0.019_855_071_751_231_856, 0.050_614_268_145_188_13),
    (0.101_666_761_293_186_63, 0.111_190_517_226_687_24),
    (0.237_233_795_041_835_5, 0.156_853_322_938_943_64),
    (0.408_282_678_752_175_1, 0.181_341_891_689_181),
    (0.591_717_321_247_825, 0.181_341_891_689_181),
    (0.762_766_204_958_164_5, 0.156_853_322_938_943_64),
    (0.898_333_238_706_813_4, 0.111_190_517_226_687_24),
    (0.980_144_928_248_768_1, 0.050_614_268_145_188_13),
];

/// The energy a spring stores at deflection `d`: `½k·δ²` or its energy law or, without
/// one, its law integrated by 8-point Gauss–Legendre; `δ` is the deflection beyond the gap
/// of a backlash (and zero inside it).
fn stored_energy(train: &Train, e: &crate::model::Element, d: &Sym) -> Sym {
    let at = |dl: TokenStream| -> TokenStream {
        match (e.stiffness, &e.spring_law, &e.energy_law) {
            (Some(k), _, _) => {
                let k = train.value_sym(k).code();
                quote!((#k * #dl * #dl * 0.5))
            }
            (None, _, Some(en)) => law_sym(en, &Sym::Raw(String::new(), dl)).code(),
            (None, Some(law), None) => {
                let s = law_sym(law, &Sym::Raw(String::new(), quote!((__dl * __t)))).code();
                let nodes = GL8.iter().map(|(t, w)| quote!((#t, #w)));
                quote!({
                    let __dl: D = #dl;
                    let mut __v: D = <D as ::core::convert::From<f64>>::from(0.0);
                    for (__t, __w) in [#(#nodes),*] {
                        __v += #s * __w;
                    }
                    __v * __dl
                })
            }
            _ => quote!(<D as ::core::convert::From<f64>>::from(0.0)),
        }
    };
    let dc = d.code();
    let code = match e.play {
        None => at(dc),
        Some(play) => {
            let h = Sym::mul2(Sym::Num(0.5), train.value_sym(play.backlash)).code();
            let fwd = at(quote!((__d - __h)));
            let bwd = at(quote!((__d + __h)));
            quote!({
                let __h: D = #h;
                let __d: D = #dc;
                if __d.re() > __h.re() { #fwd } else if __d.re() < -__h.re() { #bwd } else { <D as ::core::convert::From<f64>>::from(0.0) }
            })
        }
    };
    Sym::Raw(String::new(), code)
}
