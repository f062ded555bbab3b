//! One variant: its type and its `Model` impl.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::code::{self, Prelude, mass_name, speed_states};
use super::switching::switching;
use super::text::{definitions, state_meaning, state_name, state_unit};
use super::{treatment_doc, variant_ident};
use crate::derive::{ForceRef, OutputExpr, SpringRole, Variant};
use crate::model::Train;
use crate::sym::Sym;

/// The `Structure` of a variant for modal analysis: the speed states, the mass matrix over
/// them (block by block), and every linear spring's direction over them.
fn structure(train: &Train, v: &Variant) -> TokenStream {
    let krate = &train.krate;
    let speeds = speed_states(v);
    let ns = speeds.len();
    // Column of each speed state.
    let column = |s: usize| speeds.iter().position(|(x, _, _)| *x == s).unwrap_or(0);
    let speed_idx = speeds.iter().map(|(s, _, _)| *s);
    let diag = speeds.iter().map(|&(_, c, k)| {
        let id = format_ident!("{}", code_name(&mass_name(train, v, c, k, k)));
        quote!(#id)
    });
    let mut off = Vec::new();
    for (c, bl) in v.blocks.iter().enumerate() {
        for i in 0..bl.dof() {
            for j in i + 1..bl.dof() {
                let (ci, cj) = (column(v.speed_state(c, i)), column(v.speed_state(c, j)));
                let id = format_ident!("{}", code_name(&mass_name(train, v, c, i, j)));
                off.push(quote!((#ci, #cj, #id)));
            }
        }
    }
    let springs = v.elements.iter().enumerate().filter_map(|(i, e)| {
        let k = match (e.stiffness, &e.spring_law) {
            (Some(k), _) => train.value_sym(k).code(),
            (None, Some(law)) => {
                // A law's tangent stiffness at zero deflection, exact by a dual number.
                let body = crate::expr::generic(&law.body);
                let var = law.var.clone()?;
                let pbind = train.params.iter().enumerate().map(|(j, p)| {
                    let n = &p.name;
                    quote!(let #n: D = <D as ::core::convert::From<f64>>::from(p[#j]);)
                });
                quote!({
                    #[allow(unused_imports)]
                    use #krate::__private::DualNum as _;
                    type D = #krate::__private::Dual64;
                    #(#pbind)*
                    let #var: D = <D as ::core::convert::From<f64>>::from(0.0).derivative();
                    let __s: D = #body;
                    __s.eps
                })
            }
            _ => return None,
        };
        let state = match v.roles.get(i)? {
            Some(SpringRole::State(s)) => quote!(::core::option::Option::Some(#s)),
            Some(SpringRole::Dependent(_)) => quote!(::core::option::Option::None),
            None => return None,
        };
        // Sparse: a spring touches few speed states, so a long chain's rows stay O(1) code.
        let entries = v.in_states(train, &e.w).into_iter().map(|(s, sym)| {
            let j = column(s);
            let code = sym.code();
            quote!((#j, #code))
        });
        Some(quote!(__springs.push(#krate::__private::Spring::sparse(#state, #k, #ns, &[#(#entries),*]));))
    });
    let count = v.elements.len();
    // Pushed one by one, not an array literal of springs: each element of such a literal
    // that is built may have to be dropped if a later one panics, and for a 1000-lump chain
    // those thousands of distinct cleanup paths made LLVM's optimisation of this one
    // function take minutes. Pushing leaves one vector to clean up.
    quote! {
        let mut __springs = #krate::__private::Vec::with_capacity(#count);
        #(#springs)*
        #krate::__private::Structure::new(
            #krate::__private::Vec::from([#(#speed_idx),*]),
            #krate::__private::Vec::from([#(#diag),*]),
            &[#(#off),*],
            __springs,
        )
    }
}

/// `speed(BODY)` of every body and `deflection(ELEMENT)` of every spring as rows over the
/// states (f64 code).
fn quantities(train: &Train, v: &Variant) -> TokenStream {
    let krate = &train.krate;
    let mut rows = Vec::new();
    for b in 0..train.bodies.len() {
        let name = format!("speed({})", train.body_name(b));
        let entries = v
            .in_states(train, &[(b, Sym::one())])
            .into_iter()
            .map(|(s, k)| {
                let c = k.code();
                quote!((#s, #c))
            });
        rows.push(
            quote!(__rows.push((#name, #krate::__private::Vec::<(usize, f64)>::from(&[#(#entries),*][..])));),
        );
    }
    for (i, e) in v.elements.iter().enumerate() {
        let entries: Vec<TokenStream> = match v.roles.get(i) {
            Some(Some(SpringRole::State(s))) => vec![quote!((#s, 1.0))],
            Some(Some(SpringRole::Dependent(terms))) => terms
                .iter()
                .map(|(s, c)| {
                    let c = c.sym.code();
                    quote!((#s, #c))
                })
                .collect(),
            _ => continue,
        };
        let name = format!("deflection({})", e.name);
        rows.push(
            quote!(__rows.push((#name, #krate::__private::Vec::<(usize, f64)>::from(&[#(#entries),*][..])));),
        );
    }
    // Pushed one by one, as the springs in `structure` (one vector to clean up on a panic).
    let count = rows.len();
    quote! {
        let mut __rows = #krate::__private::Vec::with_capacity(#count);
        #(#rows)*
        __rows
    }
}

/// The toothed contacts at the parameters (f64 code).
fn toothed(train: &Train, v: &Variant) -> TokenStream {
    let krate = &train.krate;
    let body = |b: Option<usize>| match b {
        Some(b) => {
            let n = train.body_name(b);
            quote!(::core::option::Option::Some(#n))
        }
        None => quote!(::core::option::Option::None),
    };
    let rows = train.toothed.iter().map(|t| {
        let name = &t.name;
        let kind = match t.kind {
            crate::model::TreatedKind::Planetary => {
                quote!(#krate::__private::ToothedKind::Planetary)
            }
            _ => quote!(#krate::__private::ToothedKind::Mesh),
        };
        let (gear, other, housing) = (body(t.gear), body(t.other), body(t.housing));
        let excited = v
            .elements
            .iter()
            .position(|e| e.name == t.name && e.excitation.is_some());
        let phase_state = match excited.and_then(|e| {
            v.states
                .iter()
                .position(|s| *s == crate::derive::State::Phase(e))
        }) {
            Some(s) => quote!(::core::option::Option::Some(#s)),
            None => quote!(::core::option::Option::None),
        };
        let imposed = excited
            .and_then(|e| v.elements[e].excitation.as_ref())
            .and_then(|x| x.imposed)
            .and_then(|w| train.values[w].param)
            .map(|pi| train.params[pi].name.to_string());
        let imposed_speed = match imposed {
            Some(n) => quote!(::core::option::Option::Some(#n)),
            None => quote!(::core::option::Option::None),
        };
        let (za, zb) = (
            train.value_sym(t.teeth).code(),
            train.value_sym(t.other_teeth).code(),
        );
        quote!(#krate::__private::ToothedMesh {
            name: #name,
            kind: #kind,
            gear: #gear,
            teeth: #za,
            other: #other,
            other_teeth: #zb,
            housing: #housing,
            phase_state: #phase_state,
            imposed_speed: #imposed_speed,
        })
    });
    quote!(#krate::__private::Vec::from([#(#rows),*]))
}

/// `speed(g_in)` as `SPEED_G_IN`: upper case, every run of other characters one `_`.
fn constant_name(prefix: &str, name: &str) -> String {
    let mut out = String::from(prefix);
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_uppercase());
        } else if !out.is_empty() && !out.ends_with('_') {
            out.push('_');
        }
    }
    out.trim_end_matches('_').to_string()
}

/// An index constant per state (`SPEED_MOTOR`), input (`INPUT_T_M`) and output
/// (`OUTPUT_TWIST`); a name that two of them would share is left out rather than guessed.
fn index_constants(states: &[String], inputs: &[String], outputs: &[String]) -> TokenStream {
    let mut items: Vec<(String, usize, String)> = Vec::new();
    for (what, prefix, names) in [
        ("state", "", states),
        ("input", "INPUT_", inputs),
        ("output", "OUTPUT_", outputs),
    ] {
        for (i, n) in names.iter().enumerate() {
            items.push((
                constant_name(prefix, n),
                i,
                format!("Index of the {what} `{n}`."),
            ));
        }
    }
    let unique = |c: &str| items.iter().filter(|(d, _, _)| d == c).count() == 1;
    let valid = |c: &str| c.chars().next().is_some_and(|ch| ch.is_ascii_alphabetic());
    let code = items
        .iter()
        .filter(|(c, _, _)| unique(c) && valid(c))
        .map(|(c, i, doc)| {
            let id = format_ident!("{}", c);
            quote!(#[doc = #doc] pub const #id: usize = #i;)
        });
    quote!(#(#code)*)
}

/// The identifier a named symbol binds in the generated code.
fn code_name(s: &Sym) -> String {
    match s {
        Sym::Name(n) => n.code.clone(),
        _ => String::new(),
    }
}

pub fn variant(train: &Train, v: &Variant) -> TokenStream {
    let krate = &train.krate;
    let ty = variant_ident(&v.name);
    let n = v.states.len();
    let pre = code::prelude(train, v);
    let Prelude {
        params,
        values,
        inputs,
        states,
        ratios,
        masses,
    } = &pre;
    let f = code::forces(train, v);
    let fcode = &f.code;
    let (acode, derivs, force_defs) = code::derivatives(train, v, &f);
    let dcode = derivs.iter().map(Sym::code);
    let (energy, p_in, p_diss) = super::energy::energy_power(train, v);
    let (ecode, icode, dscode) = (energy.code(), p_in.code(), p_diss.code());
    let outputs = v.outputs.iter().enumerate().map(|(i, o)| {
        let c = match o {
            OutputExpr::Linear(s) => s.code(),
            // An element's torque needs the inputs and the mode: see `output_in`.
            OutputExpr::Torque { .. } => quote!(<D as ::core::convert::From<f64>>::from(f64::NAN)),
        };
        quote!(#i => #c,)
    });
    let train_name = train.name.to_string();
    let vname = &v.name;
    let state_names: Vec<String> = v.states.iter().map(|s| state_name(train, v, *s)).collect();
    let state_units: Vec<&str> = v.states.iter().map(|s| state_unit(v, *s)).collect();
    let inputs_n: Vec<String> = train.inputs.iter().map(|i| i.name.to_string()).collect();
    let outputs_n: Vec<String> = train.outputs.iter().map(|o| o.name.to_string()).collect();
    let outputs_u: Vec<&String> = train.outputs.iter().map(|o| &o.unit).collect();

    // Readable equations.
    let sym_pairs = v.states.iter().enumerate().map(|(i, s)| {
        let sym = format!("q{}", i + 1);
        let meaning = state_meaning(train, v, *s);
        quote!((#sym, #meaning))
    });
    let mut defs = definitions(train, v);
    defs.extend(force_defs);
    let deriv_text: Vec<String> = derivs
        .iter()
        .enumerate()
        .map(|(i, d)| format!("q{}' = {}", i + 1, d.text()))
        .collect();
    let out_text: Vec<String> = v
        .outputs
        .iter()
        .zip(&train.outputs)
        .map(|(o, d)| match o {
            OutputExpr::Linear(s) => format!("{} = {}", d.name, s.text()),
            OutputExpr::Torque { coef, of } => {
                let name = match of {
                    ForceRef::Element(i) => v.elements[*i].name.clone(),
                    ForceRef::Switch(c) => train.switches[*c].name.clone(),
                    ForceRef::Governor(g) => train.governors[*g].name.clone(),
                };
                let t = Sym::mul2(coef.clone(), Sym::name("", format!("torque({name})")));
                format!("{} = {}", d.name, t.text())
            }
        })
        .collect();
    let all = quote!(#params #values #inputs #states #ratios #masses);
    let switched = !v.switches.is_empty();
    let power_body = if switched {
        quote!(self.__switched(p, x, u, &self.__natural(p, x, u)).2)
    } else {
        quote!(#params #values #inputs #states #ratios #masses #fcode
            #krate::__private::Power { input: #icode, dissipated: #dscode })
    };
    let (inherent, extra_items, rhs_body) = if !switched {
        let torque_outputs = v
            .outputs
            .iter()
            .any(|o| matches!(o, OutputExpr::Torque { .. }));
        let named_inputs = train.inputs.iter().enumerate().map(|(i, inp)| {
            let id = &inp.name;
            quote!(let #id: D = u[#i];)
        });
        let outs = v.outputs.iter().enumerate().map(|(i, o)| {
            let c = match o {
                OutputExpr::Linear(s) => s.code(),
                OutputExpr::Torque {
                    coef,
                    of: ForceRef::Element(e),
                } => {
                    let k = coef.code();
                    let id = quote::format_ident!("__f{}", e);
                    quote!(#k * #id)
                }
                OutputExpr::Torque {
                    coef,
                    of: ForceRef::Governor(g),
                } => {
                    let k = coef.code();
                    let id = quote::format_ident!("__gov_t{}", g);
                    quote!(#k * #id)
                }
                OutputExpr::Torque { .. } => {
                    quote!(<D as ::core::convert::From<f64>>::from(f64::NAN))
                }
            };
            quote!(#i => #c,)
        });
        let items = torque_outputs.then(|| quote! {
            fn output_in<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, index: usize, p: &[D], x: &[D; #n], u: &[D], mode: &#krate::__private::SwitchMode) -> D {
                #all #(#named_inputs)* #fcode
                match index {
                    #(#outs)*
                    _ => <D as ::core::convert::From<f64>>::from(f64::NAN),
                }
            }
        });
        (
            TokenStream::new(),
            items.unwrap_or_default(),
            // A long uniform chain loops; anything else is straight-line.
            super::chains::rhs(train, v, &pre, &f, &acode, &derivs)
                .unwrap_or_else(|| quote!(#all #fcode #acode [#(#dcode),*])),
        )
    } else {
        let sw = switching(train, v, &ty, &f, &all);
        (sw.inherent, sw.items, sw.rhs)
    };
    let structure = structure(train, v);
    let quantities = quantities(train, v);
    let laws = super::laws::laws_fn(train, v, &pre);
    let meshes = if train.toothed.is_empty() {
        TokenStream::new()
    } else {
        let list = toothed(train, v);
        quote! {
            fn meshes(&self, p: &[f64]) -> #krate::__private::Vec<#krate::__private::ToothedMesh> {
                type D = f64;
                #params #values
                #list
            }
        }
    };
    let doc = if v.doc.is_empty() {
        format!(
            "Variant `{}` of `{}`: {}.",
            v.name,
            train.name,
            treatment_doc(&v.name)
        )
    } else {
        v.doc.clone()
    };
    let zeros = (0..n).map(|_| quote!(0.0));
    let zeros2 = (0..n).map(|_| quote!(0.0));

    let indices = index_constants(&state_names, &inputs_n, &outputs_n);
    let sparsity = super::sparsity::sparsity_const(train, v);

    quote! {
        #[doc = #doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        pub struct #ty;

        #inherent

        /// Indices by name, for hand derivations, initial states and guesses:
        /// `x[Self::SPEED_…]`, `u[Self::INPUT_…]`, `Self::OUTPUT_…`.
        impl #ty {
            #indices
        }

        #[allow(unused_variables, unused_parens, non_snake_case, clippy::all)]
        impl #krate::__private::Model<#n> for #ty {
            type Params = Params;
            const TRAIN: &'static str = #train_name;
            const VARIANT: &'static str = #vname;
            const STATES: [&'static str; #n] = [#(#state_names),*];
            const STATE_UNITS: [&'static str; #n] = [#(#state_units),*];
            const INPUTS: &'static [&'static str] = &[#(#inputs_n),*];
            const OUTPUTS: &'static [&'static str] = &[#(#outputs_n),*];
            const OUTPUT_UNITS: &'static [&'static str] = &[#(#outputs_u),*];
            #sparsity

            #[inline]
            fn rhs<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, p: &[D], x: &[D; #n], u: &[D]) -> [D; #n] {
                #rhs_body
            }

            #extra_items

            fn output<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, index: usize, p: &[D], x: &[D; #n]) -> D {
                #params #values #states #ratios
                match index {
                    #(#outputs)*
                    _ => <D as ::core::convert::From<f64>>::from(f64::NAN),
                }
            }

            fn energy<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, p: &[D], x: &[D; #n]) -> D {
                #params #values #states #ratios
                #ecode
            }

            fn power<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, p: &[D], x: &[D; #n], u: &[D]) -> #krate::__private::Power<D> {
                #power_body
            }

            fn equations(&self) -> #krate::__private::Equations {
                #krate::__private::Equations {
                    states: &[#(#sym_pairs),*],
                    definitions: &[#(#defs),*],
                    derivatives: &[#(#deriv_text),*],
                    outputs: &[#(#out_text),*],
                }
            }

            fn quantities(&self, p: &[f64]) -> #krate::__private::Vec<(&'static str, #krate::__private::Vec<(usize, f64)>)> {
                type D = f64;
                let x: [f64; #n] = [#(#zeros2),*];
                #params #values #states #ratios
                #quantities
            }

            #meshes

            #laws

            fn structure(&self, p: &[f64]) -> #krate::__private::Structure {
                type D = f64;
                let x: [f64; #n] = [#(#zeros),*];
                #params #values #states #ratios #masses
                #structure
            }
        }
    }
}
