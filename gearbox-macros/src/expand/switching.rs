//! The code of a variant with switching elements (clutches, brakes, freewheels): the
//! dynamics in a given mode, with the stuck elements' torques solved together as the
//! multipliers of their constraints (DESIGN §9.3), and what the mode logic of gearbox-core
//! reads (`switch_values`), the power balance and the outputs in a mode.
//!
//! In a mode, a sliding element transmits `±kinetic(|slip|)`, a free one nothing; the
//! generalized forces then give the accelerations of every block as in a smooth variant,
//! unless an element is stuck: then `M a = F − Wᵀλ`, `W a = 0` over the speed states, solved
//! by `gearbox_core::constrained` (generic over the dual type like the rest).

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::code::{self, Forces, mass_name, speed_states};
use crate::derive::outputs::state_sym;
use crate::derive::{ForceRef, OutputExpr, State, SwitchRef, Variant};
use crate::expr;
use crate::model::{SwitchKind, Train, UserLaw};
use crate::sym::Sym;

/// A capacity law evaluated at the slip `slip` (a closure is applied to `|slip|`), never
/// negative.
fn capacity(law: Option<&UserLaw>, slip: &TokenStream, at_zero: bool) -> TokenStream {
    let Some(law) = law else {
        return quote!(<D as ::core::convert::From<f64>>::from(0.0));
    };
    let body = expr::generic(&law.body);
    let value = match &law.var {
        Some(var) => {
            let arg = if at_zero {
                quote!(<D as ::core::convert::From<f64>>::from(0.0))
            } else {
                quote!(#slip.abs())
            };
            quote!({ let #var: D = #arg; #body })
        }
        None => body,
    };
    quote!({
        let __c: D = #value;
        if __c.re() < 0.0 { <D as ::core::convert::From<f64>>::from(0.0) } else { __c }
    })
}

/// The extra code of a switching variant: the inherent `__switched` method, and the trait
/// items that use it.
pub struct Switching {
    pub inherent: TokenStream,
    pub items: TokenStream,
    pub rhs: TokenStream,
}

pub fn switching(
    train: &Train,
    v: &Variant,
    ty: &syn::Ident,
    f: &Forces,
    prelude: &TokenStream,
) -> Switching {
    let krate = &train.krate;
    let n = v.states.len();
    let nw = v.switches.len();
    let nf = train.switches.len();
    let speeds = speed_states(v);
    let ns = speeds.len();
    let ordinal = |s: usize| speeds.iter().position(|(x, _, _)| *x == s).unwrap_or(0);
    let fcode = &f.code;
    let named_inputs = train.inputs.iter().enumerate().map(|(i, inp)| {
        let id = &inp.name;
        quote!(let #id: D = u[#i];)
    });

    // Per element: slip, capacities, the force of its phase.
    let mut swcode = TokenStream::new();
    let mut extra: Vec<(usize, Sym)> = Vec::new();
    let mut rows = Vec::new();
    for (c, sw) in train.switches.iter().enumerate() {
        let w = v.in_states(train, &sw.w);
        let slip = Sym::sum(
            w.iter()
                .map(|(s, k)| Sym::mul2(k.clone(), state_sym(*s)))
                .collect(),
        )
        .code();
        let (sid, kid, hid, fid) = (
            format_ident!("__sw_s{}", c),
            format_ident!("__sw_k{}", c),
            format_ident!("__sw_h{}", c),
            format_ident!("__sw_f{}", c),
        );
        let kin = capacity(sw.kinetic.as_ref(), &quote!(#sid), false);
        let hold = match &sw.holding {
            Some(h) => capacity(Some(h), &quote!(#sid), false),
            None => capacity(sw.kinetic.as_ref(), &quote!(#sid), true),
        };
        let forward = match sw.kind {
            SwitchKind::Clutch => quote!(#kid),
            // A freewheel never slips forward (it locks); treat as locked-free.
            SwitchKind::Freewheel => quote!(<D as ::core::convert::From<f64>>::from(0.0)),
        };
        swcode.extend(quote! {
            let #sid: D = #slip;
            let #kid: D = #kin;
            let #hid: D = #hold;
            let #fid: D = match mode.phase(#c) {
                #krate::__private::Phase::Forward => #forward,
                #krate::__private::Phase::Backward => -#kid,
                _ => <D as ::core::convert::From<f64>>::from(0.0),
            };
        });
        let fsym = Sym::name(format!("__sw_f{c}"), sw.name.clone());
        let mut row = vec![quote!(<D as ::core::convert::From<f64>>::from(0.0)); ns];
        for (s, k) in &w {
            extra.push((*s, Sym::mul2(k.clone(), fsym.clone())));
            row[ordinal(*s)] = k.code();
        }
        rows.push(quote!([#(#row),*]));
    }

    // Backlash contacts: their force is the element's (its phase chose the branch).
    for (c, sref) in v.switches.iter().enumerate().skip(nf) {
        let SwitchRef::Backlash(e) = *sref else {
            continue;
        };
        let el = &v.elements[e];
        let d = code::deflection_sym(v, e).unwrap_or_else(Sym::zero).code();
        let h = el
            .play
            .map(|p| Sym::mul2(Sym::Num(0.5), train.value_sym(p.backlash)).code())
            .unwrap_or_else(|| quote!(<D as ::core::convert::From<f64>>::from(0.0)));
        let (sid, kid, hid, fid, eid) = (
            format_ident!("__sw_s{}", c),
            format_ident!("__sw_k{}", c),
            format_ident!("__sw_h{}", c),
            format_ident!("__sw_f{}", c),
            format_ident!("__f{}", e),
        );
        swcode.extend(quote! {
            let #sid: D = #d;
            let #kid: D = <D as ::core::convert::From<f64>>::from(0.0);
            let #hid: D = #h;
            let #fid: D = #eid;
        });
        let zeros = vec![quote!(<D as ::core::convert::From<f64>>::from(0.0)); ns];
        rows.push(quote!([#(#zeros),*]));
    }

    // Generalized forces on every speed state, named, with the switching torques.
    let mut forces = code::generalized_forces(train, v, f);
    for (s, t) in &extra {
        forces[*s].push((true, t.clone()));
    }
    let mut fnamed = TokenStream::new();
    let mut named: Vec<Vec<(bool, Sym)>> = vec![Vec::new(); n];
    for &(s, _, _) in &speeds {
        let id = format!("__F{s}");
        let terms = std::mem::take(&mut forces[s]);
        let code = Sym::add(terms).code();
        let ident = format_ident!("{}", id);
        fnamed.extend(quote!(let #ident: D = #code;));
        named[s] = vec![(false, Sym::name(id, ""))];
    }
    let (acode, smooth, _) = code::derivatives_with(train, v, f, named);
    let smooth_acc = speeds.iter().map(|&(s, _, _)| smooth[s].code());
    let fvec = speeds.iter().map(|&(s, _, _)| {
        let id = format_ident!("__F{}", s);
        quote!(#id)
    });
    // The block-diagonal mass matrix over the speed states.
    let mass_rows = speeds.iter().map(|&(_, bi, ci)| {
        let row = speeds.iter().map(|&(_, bj, cj)| {
            if bi == bj {
                mass_name(train, v, bi, ci, cj).code()
            } else {
                quote!(<D as ::core::convert::From<f64>>::from(0.0))
            }
        });
        quote!([#(#row),*])
    });
    let active = (0..nw).map(|c| {
        if c < nf {
            quote!(mode.phase(#c) == #krate::__private::Phase::Stuck)
        } else {
            quote!(false)
        }
    });
    let derivs = v.states.iter().enumerate().map(|(s, st)| match *st {
        State::Speed { .. } => {
            let k = ordinal(s);
            quote!(__acc[#k])
        }
        State::Deflection(i) => f.rate[i].code(),
    });
    // Per element: [slip, slip rate, force, kinetic, holding].
    let values = v.switches.iter().enumerate().map(|(c, sref)| {
        let (sid, kid, hid, fid) = (
            format_ident!("__sw_s{}", c),
            format_ident!("__sw_k{}", c),
            format_ident!("__sw_h{}", c),
            format_ident!("__sw_f{}", c),
        );
        let rate: TokenStream = match *sref {
            SwitchRef::Friction(k) => {
                let terms = v
                    .in_states(train, &train.switches[k].w)
                    .into_iter()
                    .map(|(s, k)| {
                        let o = ordinal(s);
                        let kc = k.code();
                        quote!(+ #kc * __acc[#o])
                    });
                quote!(<D as ::core::convert::From<f64>>::from(0.0) #(#terms)*)
            }
            SwitchRef::Backlash(e) => {
                let r = f.rate[e].code();
                quote!(#r)
            }
        };
        quote!([#sid, #rate, if __active[#c] { __lam[#c] } else { #fid }, #kid, #hid])
    });
    let (_, p_in, p_diss) = code::energy_power(train, v);
    let (icode, dcode) = (p_in.code(), p_diss.code());
    let sw_diss = (0..nf).map(|c| quote!(+ __sw[#c][2] * __sw[#c][0]));
    let outs = v.outputs.iter().map(|o| match o {
        OutputExpr::Linear(s) => s.code(),
        OutputExpr::Torque { coef, of } => {
            let k = coef.code();
            match of {
                ForceRef::Element(i) => {
                    let id = format_ident!("__f{}", i);
                    quote!(#k * #id)
                }
                ForceRef::Switch(c) => quote!(#k * __sw[#c][2]),
            }
        }
    });
    let no = v.outputs.len();
    let zero = quote!(<D as ::core::convert::From<f64>>::from(0.0));
    let kinds: Vec<TokenStream> = v
        .switches
        .iter()
        .map(|s| match *s {
            SwitchRef::Friction(k) => match train.switches[k].kind {
                SwitchKind::Clutch => quote!(#krate::__private::SwitchKind::Clutch),
                SwitchKind::Freewheel => quote!(#krate::__private::SwitchKind::Freewheel),
            },
            SwitchRef::Backlash(_) => quote!(#krate::__private::SwitchKind::Backlash),
        })
        .collect();
    let inherent = quote! {
        #[allow(unused_variables, unused_parens, non_snake_case, clippy::all)]
        impl #ty {
            /// The dynamics in `mode`: derivatives, per switching element
            /// `[slip, slip rate, force, kinetic, holding]`, power, outputs.
            #[inline]
            fn __switched<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(
                &self, p: &[D], x: &[D; #n], u: &[D], mode: &#krate::__private::SwitchMode,
            ) -> ([D; #n], [[D; 5]; #nw], #krate::__private::Power<D>, [D; #no]) {
                #prelude
                #(#named_inputs)*
                #fcode
                #swcode
                #fnamed
                let __active: [bool; #nw] = [#(#active),*];
                let (__acc, __lam): ([D; #ns], [D; #nw]) = if __active.iter().any(|a| *a) {
                    #krate::__private::constrained([#(#mass_rows),*], [#(#fvec),*], [#(#rows),*], __active)
                } else {
                    #acode
                    ([#(#smooth_acc),*], [#zero; #nw])
                };
                let __sw: [[D; 5]; #nw] = [#(#values),*];
                let __power = #krate::__private::Power { input: #icode, dissipated: #dcode #(#sw_diss)* };
                ([#(#derivs),*], __sw, __power, [#(#outs),*])
            }

            /// The mode a state suggests: sliding by the sign of the slip, stuck at zero slip,
            /// free without capacity.
            fn __natural<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(
                &self, p: &[D], x: &[D; #n], u: &[D],
            ) -> #krate::__private::SwitchMode {
                let mut m = #krate::__private::SwitchMode::new(#nw);
                let (_, sw, _, _) = self.__switched(p, x, u, &m);
                for (c, kind) in [#(#kinds),*].into_iter().enumerate() {
                    m.set_phase(c, #krate::__private::natural_phase(kind, sw[c][0].re(), sw[c][3].re(), sw[c][4].re()));
                }
                m
            }
        }
    };
    let infos = v.switches.iter().zip(&kinds).map(|(s, k)| {
        let name = match *s {
            SwitchRef::Friction(i) => train.switches[i].name.clone(),
            SwitchRef::Backlash(e) => v.elements[e].name.clone(),
        };
        quote!(#krate::__private::SwitchInfo { name: #name, kind: #k })
    });
    let items = quote! {
        const SWITCHES: &'static [#krate::__private::SwitchInfo] = &[#(#infos),*];

        #[inline]
        fn rhs_in<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, p: &[D], x: &[D; #n], u: &[D], mode: &#krate::__private::SwitchMode) -> [D; #n] {
            self.__switched(p, x, u, mode).0
        }

        fn power_in<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, p: &[D], x: &[D; #n], u: &[D], mode: &#krate::__private::SwitchMode) -> #krate::__private::Power<D> {
            self.__switched(p, x, u, mode).2
        }

        fn output_in<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(&self, index: usize, p: &[D], x: &[D; #n], u: &[D], mode: &#krate::__private::SwitchMode) -> D {
            self.__switched(p, x, u, mode).3.get(index).copied().unwrap_or_else(|| <D as ::core::convert::From<f64>>::from(f64::NAN))
        }

        fn switch_values(&self, p: &[f64], x: &[f64; #n], u: &[f64], mode: &#krate::__private::SwitchMode, out: &mut [#krate::__private::SwitchValues]) {
            let (_, sw, _, _) = self.__switched(p, x, u, mode);
            for (c, kind) in [#(#kinds),*].into_iter().enumerate() {
                if let ::core::option::Option::Some(o) = out.get_mut(c) {
                    *o = #krate::__private::switch_values_of(kind, sw[c]);
                }
            }
        }
    };
    let rhs = quote! {
        let mode = self.__natural(p, x, u);
        self.__switched(p, x, u, &mode).0
    };
    Switching {
        inherent,
        items,
        rhs,
    }
}
