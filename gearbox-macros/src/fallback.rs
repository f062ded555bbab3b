//! What a declaration with errors still expands to: the errors, plus the train's module
//! with its parameter struct and variant types, so code that uses the model reports no
//! follow-on errors.

use proc_macro2::TokenStream;
use quote::quote;

use crate::expand::variant_ident;
use crate::model::Train;

pub fn stubs(train: &Train) -> TokenStream {
    let krate = &train.krate;
    let vis = &train.vis;
    let name = &train.name;
    let params: Vec<&syn::Ident> = train.params.iter().map(|p| &p.name).collect();
    let names: Vec<(String, usize)> = train.variant_names().into_iter().map(|v| (v, 1)).collect();
    let types = names.iter().map(|(v, n)| {
        let ty = variant_ident(v);
        quote! {
            #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
            pub struct #ty;
            #[allow(unused_variables)]
            impl #krate::__private::Model<#n> for #ty {
                type Params = Params;
                const TRAIN: &'static str = "";
                const VARIANT: &'static str = "";
                const STATES: [&'static str; #n] = [""; #n];
                const STATE_UNITS: [&'static str; #n] = [""; #n];
                const INPUTS: &'static [&'static str] = &[];
                const OUTPUTS: &'static [&'static str] = &[];
                const OUTPUT_UNITS: &'static [&'static str] = &[];
                fn rhs<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, p: &[D], x: &[D; #n], u: &[D]) -> [D; #n] { ::core::panic!("gear_train! declaration has errors") }
                fn output<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, index: usize, p: &[D], x: &[D; #n]) -> D { ::core::panic!("gear_train! declaration has errors") }
                fn energy<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, p: &[D], x: &[D; #n]) -> D { ::core::panic!("gear_train! declaration has errors") }
                fn power<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, p: &[D], x: &[D; #n], u: &[D]) -> #krate::__private::Power<D> { ::core::panic!("gear_train! declaration has errors") }
                fn equations(&self) -> #krate::__private::Equations { ::core::panic!("gear_train! declaration has errors") }
                fn structure(&self, p: &[f64]) -> #krate::__private::Structure { ::core::panic!("gear_train! declaration has errors") }
            }
        }
    });
    quote! {
        #vis mod #name {
            #[derive(Clone, Debug, Default, PartialEq)]
            pub struct Params { #(pub #params: f64,)* }
            #[allow(unused_variables)]
            impl #krate::__private::ParamSet for Params {
                const INFO: &'static [#krate::__private::ParamInfo] = &[];
                fn values(&self) -> #krate::__private::Vec<f64> { ::core::panic!("gear_train! declaration has errors") }
                fn from_values(values: &[f64]) -> ::core::result::Result<Self, #krate::__private::ParamError> { ::core::panic!("gear_train! declaration has errors") }
                fn validate(&self) -> ::core::result::Result<(), #krate::__private::ParamError> { ::core::panic!("gear_train! declaration has errors") }
            }
            #(#types)*
            pub const VARIANTS: &[&str] = &[];
            pub fn visit<V: #krate::__private::VariantVisitor>(variant: &str, visitor: V) -> ::core::option::Option<V::Output> { ::core::option::Option::None }
        }
    }
}
