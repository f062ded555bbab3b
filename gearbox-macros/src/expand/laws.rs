//! `Model::laws`: every friction and spring law evaluated alone at a state, its slope by a
//! dual number, so an analysis that meets a NaN or ∞ can name the law.

use proc_macro2::TokenStream;
use quote::{ToTokens, quote};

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
    let text = expr::text(&body.to_token_stream());
    let (name, var_text) = (&e.name, var.to_string());
    let pbind = train.params.iter().enumerate().map(|(j, p)| {
        let n = &p.name;
        quote!(let #n: D = <D as ::core::convert::From<f64>>::from(p[#j]);)
    });
    let ubind = train.inputs.iter().enumerate().map(|(j, u)| {
        let n = &u.name;
        quote!(let #n: D = <D as ::core::convert::From<f64>>::from(u[#j]);)
    });
    Some(quote! {
        {
            let __at: f64 = #at;
            let __law: #krate::__private::Dual64 = {
                type D = #krate::__private::Dual64;
                #(#pbind)*
                #(#ubind)*
                let #var: D = #krate::__private::Dual64::new(__at, 1.0);
                #code
            };
            __laws.push(#krate::__private::LawValue {
                kind: #kind,
                name: #name,
                text: #text,
                var: #var_text,
                argument: #argument,
                at: __at,
                value: __law.re,
                slope: __law.eps,
            });
        }
    })
}
