//! `Model::laws`: every friction and spring law evaluated alone at a state, its slope by a
//! dual number, so an analysis that meets a NaN or ∞ can name the law.

use proc_macro2::TokenStream;
use quote::{ToTokens, format_ident, quote};

use super::code::{Prelude, deflection_sym};
use crate::derive::{Variant, outputs::state_sym};
use crate::expr;
use crate::model::Train;
use crate::sym::Sym;

/// The `fn laws` of the variant's `Model` impl (nothing for a variant without laws).
pub fn laws_fn(train: &Train, v: &Variant, pre: &Prelude) -> TokenStream {
    let krate = &train.krate;
    let n = v.states.len();
    let entries: Vec<TokenStream> = (0..v.elements.len())
        .filter_map(|i| law_entry(train, v, i))
        .collect();
    if entries.is_empty() {
        return TokenStream::new();
    }
    let count = entries.len();
    let Prelude {
        params,
        values,
        inputs,
        states,
        ratios,
        ..
    } = pre;
    quote! {
        fn laws(&self, p: &[f64], x: &[f64; #n], u: &[f64]) -> #krate::__private::Vec<#krate::__private::LawValue> {
            type D = f64;
            #params #values #inputs #states #ratios
            let mut __laws = #krate::__private::Vec::with_capacity(#count);
            let __pd: #krate::__private::Vec<#krate::__private::Dual64> =
                p.iter().map(|&v| #krate::__private::Dual64::from(v)).collect();
            let __ud: #krate::__private::Vec<#krate::__private::Dual64> =
                u.iter().map(|&v| #krate::__private::Dual64::from(v)).collect();
            #(#entries)*
            __laws
        }
    }
}

/// The push of element `i`'s law (friction or spring) at its argument, if it has one.
fn law_entry(train: &Train, v: &Variant, i: usize) -> Option<TokenStream> {
    let krate = &train.krate;
    let e = &v.elements[i];
    let (kind, var, body, at, argument) = if let Some(law) = &e.law {
        let terms = v.in_states(train, &e.w);
        let rate = Sym::sum(
            terms
                .iter()
                .map(|(s, k)| Sym::mul2(k.clone(), state_sym(*s)))
                .collect(),
        );
        let text = Sym::sum(
            e.w.iter()
                .map(|(b, k)| {
                    let speed = format!("speed({})", train.body_name(*b));
                    Sym::mul2(k.clone(), Sym::name("", speed))
                })
                .collect(),
        )
        .text();
        (
            "friction law",
            law.var.clone(),
            &law.body,
            rate.code(),
            text,
        )
    } else {
        let law = e.spring_law.as_ref()?;
        let d = deflection_sym(v, i)?;
        (
            "spring law",
            law.var.clone()?,
            &law.body,
            d.code(),
            format!("deflection({})", e.name),
        )
    };
    let code = expr::generic(body);
    // The statement the right-hand side binds the law with (`expand/code.rs`), spans and
    // all.
    let span = expr::span_of(body);
    let (arg, f) = (format_ident!("__arg"), format_ident!("__f"));
    let law = quote::quote_spanned! {span=> let #f: D = { let #var: D = #arg; #code }; };
    let text = expr::text(&body.to_token_stream());
    let (name, var_text) = (&e.name, var.to_string());
    let pbind = train.params.iter().enumerate().map(|(j, p)| {
        let n = &p.name;
        quote!(let #n: D = p[#j];)
    });
    let ubind = train.inputs.iter().enumerate().map(|(j, u)| {
        let n = &u.name;
        quote!(let #n: D = u[#j];)
    });
    // Generic over D and bound as in the right-hand side, so that a type error in the law
    // is the same error at the same place, reported once.
    Some(quote! {
        {
            #[allow(unused_variables, unused_parens, non_snake_case, clippy::all)]
            fn __law<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(p: &[D], u: &[D], #arg: D) -> D {
                #(#pbind)*
                #(#ubind)*
                #law
                #f
            }
            let __at: f64 = #at;
            let __lv: #krate::__private::Dual64 =
                __law(&__pd, &__ud, #krate::__private::Dual64::new(__at, 1.0));
            __laws.push(#krate::__private::LawValue {
                kind: #kind,
                name: #name,
                text: #text,
                var: #var_text,
                argument: #argument,
                at: __at,
                value: __lv.re,
                slope: __lv.eps,
            });
        }
    })
}
