//! The mesh excitation in generated code: the rate of a mesh phase, a law of the phase with
//! its exact derivative by a nested dual number, and the `let`s of an excited element.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::code::bind;
use crate::derive::{State, Variant, outputs::state_sym};
use crate::expr;
use crate::model::Train;
use crate::sym::Sym;

/// The excitation of element `i` at its phase state, as `let`s: `__kv{i}`, `__dkv{i}` (the
/// stiffness factor v(φ) and v'(φ)), `__te{i}`, `__dte{i}` (the transmission error e(φ) and
/// e'(φ)), `__phr{i}` (φ̇).
pub struct ExcitationLets {
    pub code: TokenStream,
    pub variation: Sym,
    pub variation_rate: Sym,
    pub error: Sym,
    pub error_rate: Sym,
    pub phase_rate: Sym,
}

pub fn excitation_lets(
    train: &Train,
    v: &Variant,
    i: usize,
    x: &crate::model::MeshExcitation,
) -> ExcitationLets {
    let s = v
        .states
        .iter()
        .position(|st| *st == State::Phase(i))
        .unwrap_or(0);
    let phi = state_sym(s);
    let phi_code = phi.code();
    let phi_text = phi.text();
    let mut code = TokenStream::new();
    let pair = |law: &Option<crate::model::UserLaw>, re: &str, de: &str, default: f64| {
        let (a, b) = (format_ident!("{re}{i}"), format_ident!("{de}{i}"));
        match law {
            Some(l) => {
                let pc = phase_law_pair(train, l, &phi_code);
                let var = l.var.as_ref().map(|v| v.to_string()).unwrap_or_default();
                let text = expr::text_substituted(&l.body, &var, &phi_text);
                (
                    quote!(let (#a, #b): (D, D) = #pc;),
                    Sym::Raw(text.clone(), quote!(#a)),
                    Sym::Raw(format!("d/d{phi_text}({text})"), quote!(#b)),
                )
            }
            None => (TokenStream::new(), Sym::Num(default), Sym::zero()),
        }
    };
    let (c1, variation, variation_rate) = pair(&x.variation, "__kv", "__dkv", 1.0);
    let (c2, error, error_rate) = pair(&x.error, "__te", "__dte", 0.0);
    code.extend(c1);
    code.extend(c2);
    let rate = phase_rate(train, v, i);
    code.extend(bind(&format!("__phr{i}"), &rate));
    ExcitationLets {
        code,
        variation,
        variation_rate,
        error,
        error_rate,
        phase_rate: Sym::inlined(format!("__phr{i}"), rate),
    }
}

/// The rate of the mesh phase of element `e`: `z·(Ω_gear − Ω_housing)`, or `z·Ω̄` at an
/// imposed mean speed.
pub fn phase_rate(train: &Train, v: &Variant, e: usize) -> Sym {
    let Some(x) = &v.elements[e].excitation else {
        return Sym::zero();
    };
    let z = train.value_sym(x.teeth);
    let speed = match x.imposed {
        Some(w) => train.value_sym(w),
        None => {
            let mut w = vec![(x.gear, Sym::one())];
            if let Some(h) = x.housing {
                w.push((h, Sym::Num(-1.0)));
            }
            Sym::sum(
                v.in_states(train, &w)
                    .into_iter()
                    .map(|(s, k)| Sym::mul2(k, state_sym(s)))
                    .collect(),
            )
        }
    };
    Sym::mul2(z, speed)
}

/// A law of the mesh phase and its derivative at `phi`, exactly, by a nested dual number:
/// the law runs as a generic function of `Dual<D>` with the parameters lifted (code of a
/// `(D, D)` pair).
pub fn phase_law_pair(
    train: &Train,
    law: &crate::model::UserLaw,
    phi: &TokenStream,
) -> TokenStream {
    let krate = &train.krate;
    let body = expr::generic(&law.body);
    let var = law.var.clone().unwrap_or_else(|| format_ident!("phi"));
    let np = train.params.len();
    let binds = train.params.iter().enumerate().map(|(i, p)| {
        let n = &p.name;
        quote!(let #n: D = __p[#i];)
    });
    quote!({
        #[allow(unused_variables, unused_parens, non_snake_case, clippy::all)]
        #[inline(always)]
        fn __law<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(__p: &[D; #np], #var: D) -> D {
            #(#binds)*
            #body
        }
        let __pl: [#krate::__private::Dual<D>; #np] =
            ::core::array::from_fn(|__j| #krate::__private::Dual::from_re(p[__j]));
        let __r = __law(&__pl, #krate::__private::Dual::new(#phi, <D as ::core::convert::From<f64>>::from(1.0)));
        (__r.re, __r.eps)
    })
}
