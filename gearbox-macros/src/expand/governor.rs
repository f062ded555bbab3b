//! Speed governors in generated code. For governor `g` on body `b` measuring the speed `ω`
//! of its sensor body, with integral torque `I` (a state) and, with a derivative, the
//! filtered speed `y` (a state):
//!
//! ```text
//! e   = r − ω − D·I                        speed error (r the reference, D the droop)
//! ḋ   = (ω − y)/T_f                        the measured speed's filtered rate (= ẏ)
//! c   = kp·e + I − kd·ḋ                    command (derivative on the measurement)
//! s   = min(max(c, lo), hi)                limited command
//! τ   = a·s                                applied torque (a the availability)
//! İ   = ki·e + (τ − c)/T_t                 back-calculation anti-windup
//! ```
//!
//! `T_t` is the tracking time constant, `kp/ki` by default (Åström & Hägglund, *Advanced PID
//! Control*, 2006, §3.5: the integral is driven back by the difference between what the
//! actuator delivers and what the controller commands, so it does not wind up while the
//! output is limited, nor while the actuator is unavailable). Unlimited and available,
//! `τ = c` and the law is the textbook PI(D): `τ = kp·e + ki∫e − kd·ω̇_f`.
//!
//! With a droop D the steady speed is `r − D·τ`: governors on one drive then share its
//! load equally (two isochronous ones, D = 0, leave the split undetermined).
//!
//! The torque enters the generalized forces like an input's, and its power `τ·Ω_b` counts
//! as input power, so the energy balance holds with the controller as an external source.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::code::body_speed;
use crate::derive::{State, Variant, outputs::state_sym};
use crate::expr;
use crate::model::{Train, UserLaw};
use crate::sym::Sym;

/// The applied torque of governor `g` (`tau_NAME` in the equations).
pub fn torque_sym(train: &Train, g: usize) -> Sym {
    Sym::name(
        format!("__gov_t{g}"),
        format!("tau_{}", train.governors[g].name),
    )
}

fn state_of(v: &Variant, s: State) -> Option<Sym> {
    v.states.iter().position(|x| *x == s).map(state_sym)
}

/// An expression of the parameters and inputs, generic, the inputs bound by name.
fn signal(train: &Train, law: &UserLaw) -> TokenStream {
    let body = expr::generic(&law.body);
    let used = expr::idents(&law.body);
    let binds = train.inputs.iter().enumerate().filter_map(|(i, inp)| {
        let n = inp.name.to_string();
        if !used.contains(&n) {
            return None;
        }
        let id = &inp.name;
        let u = format_ident!("__u{}", i);
        Some(quote!(let #id: D = #u;))
    });
    quote!({ #(#binds)* #body })
}

fn law_text(law: &UserLaw) -> String {
    expr::expr_text(&law.body)
}

/// The `let`s of every governor (after the forces, before the generalized forces).
pub fn lets(train: &Train, v: &Variant) -> TokenStream {
    let mut code = TokenStream::new();
    let zero = quote!(<D as ::core::convert::From<f64>>::from(0.0));
    for (g, gov) in train.governors.iter().enumerate() {
        let w = body_speed(train, v, gov.sensor).code();
        let r = signal(train, &gov.reference);
        let i_state = state_of(v, State::Integral(g)).map_or(zero.clone(), |s| s.code());
        let (kp, ki) = (
            train.value_sym(gov.kp).code(),
            train.value_sym(gov.ki).code(),
        );
        let [wid, eid, did, cid, sid, aid, tid, iid] =
            ["w", "e", "d", "c", "s", "a", "t", "di"].map(|k| format_ident!("__gov_{}{}", k, g));
        let derivative = match (gov.derivative, state_of(v, State::Filter(g))) {
            (Some((kd, tf)), Some(y)) => {
                let (kd, tf, y) = (
                    train.value_sym(kd).code(),
                    train.value_sym(tf).code(),
                    y.code(),
                );
                quote! {
                    let #did: D = (#wid - #y) / #tf;
                    let #cid: D = #cid - #kd * #did;
                }
            }
            _ => TokenStream::new(),
        };
        let limit = |c: TokenStream| match (gov.min, gov.max) {
            (None, None) => c,
            (lo, hi) => {
                let hi = hi.map(|h| {
                    let h = train.value_sym(h).code();
                    quote!(if __c.re() > #h.re() { __l = #h; })
                });
                let lo = lo.map(|l| {
                    let l = train.value_sym(l).code();
                    quote!(if __c.re() < #l.re() { __l = #l; })
                });
                quote!({
                    let __c: D = #c;
                    let mut __l: D = __c;
                    #hi
                    #lo
                    __l
                })
            }
        };
        let s = limit(quote!(#cid));
        let a = gov
            .availability
            .as_ref()
            .map_or(quote!(<D as ::core::convert::From<f64>>::from(1.0)), |l| {
                signal(train, l)
            });
        let back = match gov.tracking {
            Some(tt) => {
                let tt = train.value_sym(tt).code();
                quote!((#tid - #cid) / #tt)
            }
            None => quote!((#tid - #cid) * #ki / #kp),
        };
        let droop = gov.droop.map(|d| {
            let d = train.value_sym(d).code();
            quote!(- #d * #i_state)
        });
        code.extend(quote! {
            let #wid: D = #w;
            let #eid: D = #r - #wid #droop;
            let #cid: D = #kp * #eid + #i_state;
            #derivative
            let #sid: D = #s;
            let #aid: D = #a;
            let #tid: D = #aid * #sid;
            let #iid: D = #ki * #eid + #back;
        });
    }
    code
}

/// The derivative of a governor's state.
pub fn rate(train: &Train, v: &Variant, s: State) -> Sym {
    match s {
        State::Integral(g) => {
            let gov = &train.governors[g];
            let back = match gov.tracking {
                Some(tt) => format!("/{}", train.value_sym(tt).text_in(2)),
                None => format!(
                    "*{}/{}",
                    train.value_sym(gov.ki).text_in(2),
                    train.value_sym(gov.kp).text_in(2)
                ),
            };
            let n = &gov.name;
            Sym::name(
                format!("__gov_di{g}"),
                format!(
                    "{}*e_{n} + (tau_{n} - c_{n}){back}",
                    train.value_sym(gov.ki).text_in(1)
                ),
            )
        }
        State::Filter(g) => {
            let gov = &train.governors[g];
            let tf = gov
                .derivative
                .map(|(_, tf)| train.value_sym(tf).text_in(2))
                .unwrap_or_default();
            let w = body_speed(train, v, gov.sensor).text();
            let y = state_of(v, s).map(|y| y.text_in(1)).unwrap_or_default();
            Sym::name(format!("__gov_d{g}"), format!("({w} - {y})/{tf}"))
        }
        _ => Sym::zero(),
    }
}

/// `integral(NAME)` or `filter(NAME)`.
pub fn state_name(train: &Train, s: State) -> String {
    match s {
        State::Integral(g) => format!("integral({})", train.governors[g].name),
        State::Filter(g) => format!("filter({})", train.governors[g].name),
        _ => String::new(),
    }
}

/// What a governor state is, for `gearbox equations`.
pub fn state_meaning(train: &Train, s: State) -> String {
    match s {
        State::Integral(g) => format!(
            "integral({}), the integral torque of governor {} [N·m]",
            train.governors[g].name, train.governors[g].name
        ),
        State::Filter(g) => format!(
            "filter({}), the speed of {} through the derivative filter of governor {} [rad/s]",
            train.governors[g].name,
            train.body_name(train.governors[g].sensor),
            train.governors[g].name
        ),
        _ => String::new(),
    }
}

/// The governors' definition lines for the equations.
pub fn definitions(train: &Train, v: &Variant) -> Vec<String> {
    let mut defs = Vec::new();
    for (g, gov) in train.governors.iter().enumerate() {
        let n = &gov.name;
        let w = body_speed(train, v, gov.sensor).text_in(1);
        let i = state_of(v, State::Integral(g))
            .map(|s| s.text())
            .unwrap_or_default();
        let droop = gov
            .droop
            .map(|d| format!(" - {}*{i}", train.value_sym(d).text_in(1)))
            .unwrap_or_default();
        defs.push(format!(
            "e_{n} = {} - {w}{droop}   (speed error of governor {n}, measuring speed({}))",
            law_text(&gov.reference),
            train.body_name(gov.sensor)
        ));
        let kp = train.value_sym(gov.kp).text_in(1);
        match (gov.derivative, state_of(v, State::Filter(g))) {
            (Some((kd, tf)), Some(y)) => defs.push(format!(
                "c_{n} = {kp}*e_{n} + {i} - {}*({w} - {})/{}   (command)",
                train.value_sym(kd).text_in(1),
                y.text_in(1),
                train.value_sym(tf).text_in(2)
            )),
            _ => defs.push(format!("c_{n} = {kp}*e_{n} + {i}   (command)")),
        }
        let text =
            |x: Option<usize>, inf: &str| x.map_or(inf.to_string(), |x| train.value_sym(x).text());
        let limited = if gov.min.is_some() || gov.max.is_some() {
            format!(
                "clamp(c_{n}, {}, {})",
                text(gov.min, "-inf"),
                text(gov.max, "inf")
            )
        } else {
            format!("c_{n}")
        };
        let avail = gov
            .availability
            .as_ref()
            .map(|a| {
                let t = law_text(a);
                let t = expr::print::at_least(t.clone(), expr::print::text_precedence(&t), 1);
                format!("{t}*")
            })
            .unwrap_or_default();
        defs.push(format!(
            "tau_{n} = {avail}{limited}   (torque of governor {n} on {})",
            train.body_name(gov.body)
        ));
    }
    defs
}

/// The inputs the friction laws read (bound by name where the forces are computed).
pub fn inputs_of_laws(train: &Train) -> Vec<usize> {
    let used: Vec<String> = train
        .elements
        .iter()
        .filter_map(|e| e.law.as_ref())
        .flat_map(|l| expr::idents(&l.body))
        .collect();
    (0..train.inputs.len())
        .filter(|&i| used.contains(&train.inputs[i].name.to_string()))
        .collect()
}
