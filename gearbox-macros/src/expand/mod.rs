//! Code generation from a derived train. Cannot fail: every rule was checked before.
//!
//! * `mod.rs`: the train's module, its parameter struct and listings;
//! * `code.rs`: the generated functions' bodies (bindings, forces, derivatives, energy);
//! * `chains.rs`: the right-hand side of a variant with long uniform chains, as loops;
//! * `text.rs`: state names and the readable equations;
//! * `variant.rs`: one variant's type and its `Model` impl.

mod chains;
mod code;
mod energy;
mod excitation;
mod governor;
mod laws;
mod sparsity;
mod switching;
mod text;
mod variant;

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use crate::derive::Variant;
use crate::model::{ParamKind, Train};

fn camel(s: &str) -> String {
    s.split('_')
        .filter(|p| !p.is_empty())
        .map(|p| {
            let mut c = p.chars();
            c.next()
                .map(|f| f.to_uppercase().collect::<String>() + c.as_str())
                .unwrap_or_default()
        })
        .collect()
}

pub fn variant_ident(name: &str) -> syn::Ident {
    format_ident!("{}", camel(name))
}

pub(crate) fn treatment_doc(name: &str) -> &'static str {
    match name {
        "rigid" => {
            "gear meshes as rigid constraints: meshed gears form clusters with reflected inertias"
        }
        "compliant" => {
            "compliant meshes: a contact spring and damper along the line of action, one deflection state each"
        }
        "slip" => "slipping meshes: a viscous contact force along the line of action, no spring",
        "open" => "open differentials: the case turns at the mean of the side gears",
        "locked" => "locked differentials: both side gears turn with the case",
        _ => "the train as declared",
    }
}

fn param_kind_tokens(krate: &TokenStream, n: ParamKind) -> TokenStream {
    match n {
        ParamKind::Positive => quote!(#krate::__private::ParamKind::Positive),
        ParamKind::NonNegative => quote!(#krate::__private::ParamKind::NonNegative),
        ParamKind::Free => quote!(#krate::__private::ParamKind::Free),
    }
}

pub fn params(train: &Train) -> TokenStream {
    let krate = &train.krate;
    let np = train.params.len();
    let fields = train.params.iter().map(|p| {
        let n = &p.name;
        let doc = if p.unit.is_empty() {
            p.doc.clone()
        } else {
            format!("{} [{}]", p.doc, p.unit)
        };
        quote!(#[doc = #doc] pub #n: f64,)
    });
    let defaults = train.params.iter().map(|p| {
        let n = &p.name;
        let d = p.default;
        quote!(#n: #d,)
    });
    let info = train.params.iter().map(|p| {
        let name = p.name.to_string();
        let (d, unit, doc, role) = (p.default, &p.unit, &p.doc, &p.role);
        let kind = param_kind_tokens(krate, p.need);
        quote!(#krate::__private::ParamInfo { name: #name, default: #d, unit: #unit, doc: #doc, kind: #kind, role: #role })
    });
    let names: Vec<_> = train.params.iter().map(|p| &p.name).collect();
    let idx = 0..np;
    let checked = train.values.iter();
    let exprs = checked.filter(|v| v.param.is_none() && v.need != ParamKind::Free).map(|v| {
        let code = &v.code;
        let (role, text) = (&v.role, &v.text);
        let positive = v.need == ParamKind::Positive;
        quote! {
            #krate::__private::check_expression(#role, #text, { let __value: D = #code; __value }, #positive)?;
        }
    });
    let pnames = train.params.iter().map(|p| &p.name);
    quote! {
        /// The train's parameters, with the declared defaults.
        #[derive(Clone, Debug, PartialEq)]
        pub struct Params { #(#fields)* }

        impl ::core::default::Default for Params {
            fn default() -> Self { Params { #(#defaults)* } }
        }

        impl #krate::__private::ParamSet for Params {
            const INFO: &'static [#krate::__private::ParamInfo] = &[#(#info),*];
            fn values(&self) -> #krate::__private::Vec<f64> {
                #krate::__private::Vec::from([#(self.#names),*])
            }
            fn from_values(values: &[f64]) -> ::core::result::Result<Self, #krate::__private::ParamError> {
                if values.len() != #np {
                    return ::core::result::Result::Err(#krate::__private::ParamError::Length { expected: #np, got: values.len() });
                }
                ::core::result::Result::Ok(Params { #(#pnames: values[#idx],)* })
            }
            #[allow(unused_variables, unused_parens, clippy::all)]
            fn validate(&self) -> ::core::result::Result<(), #krate::__private::ParamError> {
                for (info, value) in <Self as #krate::__private::ParamSet>::INFO.iter().zip(self.values()) {
                    #krate::__private::check_param(info, value)?;
                }
                type D = f64;
                #(let #names: f64 = self.#names;)*
                #(#exprs)*
                ::core::result::Result::Ok(())
            }
        }
    }
}

pub fn train(train: &Train, variants: &[Variant]) -> TokenStream {
    let krate = &train.krate;
    let vis = &train.vis;
    let name = &train.name;
    let doc = if train.doc.is_empty() {
        format!("Gear train `{name}`.")
    } else {
        train.doc.clone()
    };
    let params = params(train);
    let law_import = crate::expr::law_functions_import(krate);
    let types = variants.iter().map(|v| variant::variant(train, v));
    let info = variants.iter().map(|v| {
        let vname = &v.name;
        let states: Vec<String> = v
            .states
            .iter()
            .map(|s| text::state_name(train, v, *s))
            .collect();
        let vdoc = if v.doc.is_empty() {
            treatment_doc(&v.name).to_string()
        } else {
            v.doc.clone()
        };
        quote!(#krate::__private::VariantInfo { name: #vname, states: &[#(#states),*], doc: #vdoc })
    });
    let arms = variants.iter().map(|v| {
        let vname = &v.name;
        let ty = variant_ident(&v.name);
        quote!(#vname => ::core::option::Option::Some(visitor.visit(#ty)),)
    });
    let vnames: Vec<&String> = variants.iter().map(|v| &v.name).collect();
    let train_name = name.to_string();
    let inputs_n: Vec<String> = train.inputs.iter().map(|i| i.name.to_string()).collect();
    let outputs_n: Vec<String> = train.outputs.iter().map(|o| o.name.to_string()).collect();
    quote! {
        #[doc = #doc]
        #vis mod #name {
            #law_import
            #params
            #(#types)*

            /// Names of the variants, the first being the default.
            pub const VARIANTS: &[&str] = &[#(#vnames),*];

            /// Description of the train for listings.
            pub const INFO: #krate::__private::TrainInfo = #krate::__private::TrainInfo {
                name: #train_name,
                doc: #doc,
                variants: &[#(#info),*],
                params: <Params as #krate::__private::ParamSet>::INFO,
                inputs: &[#(#inputs_n),*],
                outputs: &[#(#outputs_n),*],
            };

            /// Call `visitor` with the variant of this name (`None` if there is none).
            pub fn visit<V: #krate::__private::VariantVisitor>(variant: &str, visitor: V) -> ::core::option::Option<V::Output> {
                match variant {
                    #(#arms)*
                    _ => ::core::option::Option::None,
                }
            }
        }
    }
}
