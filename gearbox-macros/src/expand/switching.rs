//! The code of a variant with switching elements (clutches, brakes, freewheels, lossy meshes,
//! backlash contacts): the dynamics in a given mode, with the stuck elements' torques solved
//! together as the multipliers of their constraints (`gearbox_core::hybrid::constrained`),
//! and what the mode logic of gearbox-core reads (`switch_values`), the power balance and
//! the outputs in a mode.
//!
//! In a mode, a sliding clutch transmits `±kinetic(|slip|)`, a free one nothing, a backlash
//! its contact force by its phase; the generalized forces then give the accelerations. A
//! stuck clutch or freewheel adds its row `w` of the slip: `M a = F − Hᵀλ`, `G a = 0`, solved
//! by `gearbox_core::constrained` (generic over the dual type like the rest).
//!
//! A lossy mesh (efficiency η by the direction of power flow) is cut: the tooth force is
//! what its side `A` (gear `a`'s) passes on, `T = F_A − M_A ν̇`, and the mesh dissipates
//! `L = (1 − η)·T` while rolling, so its one-DOF block moves by
//! `(M − (1 − η) M_A) ν̇ = F − (1 − η) F_A` (and a clutch acting on side `A` enters with
//! `H = W − (1 − η) W_A`). Stuck (self-locked), the block is held by a row of its own, whose
//! multiplier is the loss torque the mesh must supply; it holds while that torque is inside
//! the band the efficiencies allow for the torque `T` gear `a` receives (Modelica's LossyGear
//! quadrants).

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::code::{self, Forces, mass_name, speed_states};
use crate::derive::outputs::state_sym;
use crate::derive::{ForceRef, OutputExpr, State, SwitchRef, Variant};
use crate::expr;
use crate::model::{SwitchKind, Train, UserLaw};
use crate::sym::Sym;

/// A capacity law evaluated at the slip `slip` (a closure is applied to `|slip|`), never
/// negative if `clip`. A clutch's static capacity is left as it is: it only feeds the mode
/// logic, whose guard sees it fall through zero when the clutch disengages (a value clipped
/// at zero would never change sign).
fn capacity(law: Option<&UserLaw>, slip: &TokenStream, at_zero: bool, clip: bool) -> TokenStream {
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
    if !clip {
        return quote!({ let __c: D = #value; __c });
    }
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

/// A direction restricted to some bodies (a lossy mesh's side `A`).
fn restricted(w: &[(usize, Sym)], bodies: &[usize]) -> Vec<(usize, Sym)> {
    w.iter()
        .filter(|(b, _)| bodies.contains(b))
        .cloned()
        .collect()
}

pub fn switching(
    train: &Train,
    v: &Variant,
    ty: &syn::Ident,
    f: &Forces,
    prelude: &TokenStream,
) -> Switching {
    let krate = &train.krate;
    let zero = quote!(<D as ::core::convert::From<f64>>::from(0.0));
    let one = quote!(<D as ::core::convert::From<f64>>::from(1.0));
    let n = v.states.len();
    let nw = v.switches.len();
    let speeds = speed_states(v);
    let ns = speeds.len();
    let ordinal = |s: usize| speeds.iter().position(|(x, _, _)| *x == s).unwrap_or(0);
    let fcode = &f.code;
    let named_inputs = train.inputs.iter().enumerate().map(|(i, inp)| {
        let id = &inp.name;
        quote!(let #id: D = u[#i];)
    });
    let stuck = quote!(#krate::__private::Phase::Stuck);

    // Clutches, brakes and freewheels: slip, capacities, the force of their phase; their
    // constraint rows over the speed states.
    let mut swcode = TokenStream::new();
    let mut extra: Vec<(usize, Sym)> = Vec::new();
    let mut g_rows: Vec<Vec<TokenStream>> = Vec::new();
    for (c, sref) in v.switches.iter().enumerate() {
        let SwitchRef::Friction(k) = *sref else {
            g_rows.push(vec![zero.clone(); ns]);
            continue;
        };
        let sw = &train.switches[k];
        let w = v.in_states(train, &sw.w);
        let slip = Sym::sum(
            w.iter()
                .map(|(s, k)| Sym::mul2(k.clone(), state_sym(*s)))
                .collect(),
        )
        .code();
        let (sid, kid, hid, fid) = ids(c);
        let kin = capacity(sw.kinetic.as_ref(), &quote!(#sid), false, true);
        let clip = sw.kind == SwitchKind::Freewheel;
        let hold = match (&sw.holding, &sw.kinetic) {
            // A clutch holds at least what it transmits sliding: a static capacity below the
            // kinetic one at zero slip is taken as the kinetic one (else a slip reaching zero
            // could neither stick nor slide on). Both unclipped, so a disengaging clutch's
            // holding capacity still falls through zero.
            (Some(h), Some(kl)) if sw.kind == SwitchKind::Clutch => {
                let h = capacity(Some(h), &quote!(#sid), false, false);
                let k0 = capacity(Some(kl), &quote!(#sid), true, false);
                quote!({
                    let __h: D = #h;
                    let __k0: D = #k0;
                    if __k0.re() > __h.re() { __k0 } else { __h }
                })
            }
            (Some(h), _) => capacity(Some(h), &quote!(#sid), false, clip),
            (None, _) => capacity(sw.kinetic.as_ref(), &quote!(#sid), true, clip),
        };
        let forward = match sw.kind {
            SwitchKind::Clutch => quote!(#kid),
            // A freewheel does not slip forward: it locks.
            SwitchKind::Freewheel => zero.clone(),
        };
        swcode.extend(quote! {
            let #sid: D = #slip;
            let #kid: D = #kin;
            let #hid: D = #hold;
            let #fid: D = match mode.phase(#c) {
                #krate::__private::Phase::Forward => #forward,
                #krate::__private::Phase::Backward => -#kid,
                _ => #zero,
            };
        });
        let fsym = Sym::name(format!("__sw_f{c}"), sw.name.clone());
        let mut row = vec![zero.clone(); ns];
        for (s, k) in &w {
            extra.push((*s, Sym::mul2(k.clone(), fsym.clone())));
            row[ordinal(*s)] = k.code();
        }
        g_rows.push(row);
    }
    // Backlash contacts: their force is the element's (its phase chose the branch).
    for (c, sref) in v.switches.iter().enumerate() {
        let SwitchRef::Backlash(e) = *sref else {
            continue;
        };
        let el = &v.elements[e];
        let d = code::deflection_sym(v, e).unwrap_or_else(Sym::zero).code();
        let h = el
            .play
            .map(|p| Sym::mul2(Sym::Num(0.5), train.value_sym(p.backlash)).code())
            .unwrap_or_else(|| zero.clone());
        let (sid, kid, hid, fid) = ids(c);
        let (eid, spid) = (format_ident!("__f{}", e), format_ident!("__sp{}", e));
        swcode.extend(quote! {
            let #sid: D = #d;
            let #kid: D = #spid;
            let #hid: D = #h;
            let #fid: D = #eid;
        });
    }

    // Generalized forces on every speed state, named, with the switching torques.
    let mut forces = code::generalized_forces(train, v, f);
    for (s, t) in &extra {
        forces[*s].push((true, t.clone()));
    }
    let mut fnamed = TokenStream::new();
    for &(s, _, _) in &speeds {
        let ident = format_ident!("__F{}", s);
        let code = Sym::add(std::mem::take(&mut forces[s])).code();
        fnamed.extend(quote!(let #ident: D = #code;));
    }
    let mut force_vec: Vec<TokenStream> = speeds
        .iter()
        .map(|&(s, _, _)| {
            let id = format_ident!("__F{}", s);
            quote!(#id)
        })
        .collect();
    let mut mass: Vec<Vec<TokenStream>> = speeds
        .iter()
        .map(|&(_, bi, ci)| {
            speeds
                .iter()
                .map(|&(_, bj, cj)| {
                    if bi == bj {
                        mass_name(train, v, bi, ci, cj).code()
                    } else {
                        zero.clone()
                    }
                })
                .collect()
        })
        .collect();
    let mut h_rows = g_rows.clone();

    // Lossy meshes: the loss fraction of their phase, their side A, the cut torque.
    let mut lossy_code = TokenStream::new();
    let mut lossy_after = TokenStream::new();
    let mut lossy_diss = TokenStream::new();
    for (c, sref) in v.switches.iter().enumerate() {
        let SwitchRef::Lossy(k) = *sref else { continue };
        let lm = &v.lossy[k];
        let s = v.speed_state(lm.block, 0);
        let o = ordinal(s);
        let xs = state_sym(s).code();
        let rho_a = v.rho(train, lm.a, 0).code();
        let (ef, eb) = (
            train.value_sym(lm.forward).code(),
            train.value_sym(lm.backward).code(),
        );
        // Side A: its inertia and the forces on it (inputs, elements, sliding clutches).
        let mut ma = Vec::new();
        for &b in &lm.side_a {
            let r = v.rho(train, b, 0);
            ma.push(Sym::mul(vec![
                train.value_sym(train.bodies[b].inertia),
                r.clone(),
                r,
            ]));
        }
        for term in &v.inertia_terms {
            if term.speed.iter().all(|(b, _)| lm.side_a.contains(b)) {
                let sp = Sym::sum(
                    term.speed
                        .iter()
                        .map(|(b, k)| Sym::mul2(k.clone(), v.rho(train, *b, 0)))
                        .collect(),
                );
                ma.push(Sym::mul(vec![term.inertia.clone(), sp.clone(), sp]));
            }
        }
        let mut fa: Vec<(bool, Sym)> = Vec::new();
        for t in &train.torques {
            if lm.side_a.contains(&t.body) {
                for (_, kk) in v.in_states(train, &[(t.body, Sym::one())]) {
                    fa.push((false, Sym::mul2(kk, code::input_sym(train, t.input))));
                }
            }
        }
        for (g, gov) in train.governors.iter().enumerate() {
            if lm.side_a.contains(&gov.body) {
                for (_, kk) in v.in_states(train, &[(gov.body, Sym::one())]) {
                    fa.push((false, Sym::mul2(kk, super::governor::torque_sym(train, g))));
                }
            }
        }
        for (i, e) in v.elements.iter().enumerate() {
            for (_, kk) in v.in_states(train, &restricted(&e.w, &lm.side_a)) {
                fa.push((true, Sym::mul2(kk, f.force[i].clone())));
            }
        }
        for (cc, sr) in v.switches.iter().enumerate() {
            if let SwitchRef::Friction(kf) = *sr {
                let w = restricted(&train.switches[kf].w, &lm.side_a);
                for (_, kk) in v.in_states(train, &w) {
                    fa.push((true, Sym::mul2(kk, Sym::name(format!("__sw_f{cc}"), ""))));
                }
            }
        }
        let (ma, fa) = (Sym::sum(ma).code(), Sym::add(fa).code());
        let (qid, maid, faid, tid, lid) = (
            format_ident!("__lq{}", c),
            format_ident!("__lma{}", c),
            format_ident!("__lfa{}", c),
            format_ident!("__lt{}", c),
            format_ident!("__ll{}", c),
        );
        lossy_code.extend(quote! {
            // Loss fraction 1 − η while rolling (η = η_f if gear a drives, else 1/η_b).
            let #qid: D = if mode.phase(#c) == #stuck {
                #zero
            } else if mode.a_drives(#c) {
                #one - #ef
            } else {
                #one - #one / #eb
            };
            let #maid: D = #ma;
            let #faid: D = #fa;
        });
        mass[o][o] = {
            let m = mass[o][o].clone();
            quote!(#m - #qid * #maid)
        };
        force_vec[o] = {
            let fv = force_vec[o].clone();
            quote!(#fv - #qid * #faid)
        };
        // A clutch acting on side A passes its torque through the mesh too.
        let mut side_lam = Vec::new();
        for (cc, sr) in v.switches.iter().enumerate() {
            if let SwitchRef::Friction(kf) = *sr {
                let w = restricted(&train.switches[kf].w, &lm.side_a);
                if let Some((_, kk)) = v.in_states(train, &w).into_iter().next() {
                    let kc = kk.code();
                    let gh = h_rows[cc][o].clone();
                    h_rows[cc][o] = quote!(#gh - #qid * #kc);
                    side_lam.push(quote!(- #kc * __lam[#cc]));
                }
            }
        }
        // The holding row of the stuck mesh: the block's speed.
        g_rows[c][o] = one.clone();
        h_rows[c][o] = one.clone();
        let lv = format_ident!("__lossy_values{}", c);
        lossy_after.extend(quote! {
            // The torque side A passes on, and the loss torque (both in the block's speed),
            // then [speed of gear a, its rate, loss and received torque at gear a, η_f, η_b].
            let #tid: D = #faid - #maid * __acc[#o] #(#side_lam)*;
            let #lid: D = if mode.phase(#c) == #stuck { __lam[#c] } else { #qid * #tid };
            let #lv: [D; 6] = [#rho_a * #xs, #rho_a * __acc[#o], #lid / #rho_a, #tid / #rho_a, #ef, #eb];
        });
        lossy_diss.extend(quote!(+ #lid * #xs));
    }

    let active = v.switches.iter().enumerate().map(|(c, sref)| match sref {
        SwitchRef::Friction(_) | SwitchRef::Lossy(_) => quote!(mode.phase(#c) == #stuck),
        SwitchRef::Backlash(_) => quote!(false),
    });
    let derivs = v.states.iter().enumerate().map(|(s, st)| match *st {
        State::Speed { .. } => {
            let k = ordinal(s);
            quote!(__acc[#k])
        }
        State::Deflection(i) => f.rate[i].code(),
        State::Phase(i) => super::excitation::phase_rate(train, v, i).code(),
        State::Integral(_) | State::Filter(_) => super::governor::rate(train, v, *st).code(),
    });
    // Per element: [slip, slip rate, force, kinetic, holding, extra].
    let values = v.switches.iter().enumerate().map(|(c, sref)| {
        let (sid, kid, hid, fid) = ids(c);
        match *sref {
            SwitchRef::Friction(k) => {
                let terms = v
                    .in_states(train, &train.switches[k].w)
                    .into_iter()
                    .map(|(s, k)| {
                        let o = ordinal(s);
                        let kc = k.code();
                        quote!(+ #kc * __acc[#o])
                    });
                quote!([#sid, #zero #(#terms)*, if __active[#c] { __lam[#c] } else { #fid }, #kid, #hid, #zero])
            }
            SwitchRef::Backlash(e) => {
                let r = f.rate[e].code();
                let dp = format_ident!("__dp{}", e);
                quote!([#sid, #r, #fid, #kid, #hid, #dp])
            }
            SwitchRef::Lossy(_) => {
                let lv = format_ident!("__lossy_values{}", c);
                quote!(#lv)
            }
        }
    });
    let (_, p_in, p_diss) = super::energy::energy_power(train, v);
    let (icode, dcode) = (p_in.code(), p_diss.code());
    let sw_diss = v
        .switches
        .iter()
        .enumerate()
        .filter(|(_, s)| matches!(s, SwitchRef::Friction(_)))
        .map(|(c, _)| quote!(+ __sw[#c][2] * __sw[#c][0]));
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
                ForceRef::Governor(g) => {
                    let t = super::governor::torque_sym(train, *g).code();
                    quote!(#k * #t)
                }
            }
        }
    });
    let no = v.outputs.len();
    let kinds: Vec<TokenStream> = v
        .switches
        .iter()
        .map(|s| match *s {
            SwitchRef::Friction(k) => match train.switches[k].kind {
                SwitchKind::Clutch => quote!(#krate::__private::SwitchKind::Clutch),
                SwitchKind::Freewheel => quote!(#krate::__private::SwitchKind::Freewheel),
            },
            SwitchRef::Lossy(_) => quote!(#krate::__private::SwitchKind::Lossy),
            SwitchRef::Backlash(_) => quote!(#krate::__private::SwitchKind::Backlash),
        })
        .collect();
    let mass_rows = mass.iter().map(|r| quote!([#(#r),*]));
    let g = g_rows.iter().map(|r| quote!([#(#r),*]));
    let h = h_rows.iter().map(|r| quote!([#(#r),*]));
    let inherent = quote! {
        #[allow(unused_variables, unused_parens, non_snake_case, clippy::all)]
        impl #ty {
            /// The dynamics in `mode`: derivatives, per switching element
            /// `[slip, slip rate, force, kinetic, holding, extra]`, power, outputs.
            #[inline]
            fn __switched<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(
                &self, p: &[D], x: &[D; #n], u: &[D], mode: &#krate::__private::SwitchMode,
            ) -> ([D; #n], [[D; 6]; #nw], #krate::__private::Power<D>, [D; #no]) {
                #prelude
                #(#named_inputs)*
                #fcode
                #swcode
                #fnamed
                #lossy_code
                let __active: [bool; #nw] = [#(#active),*];
                let (__acc, __lam): ([D; #ns], [D; #nw]) = #krate::__private::constrained(
                    [#(#mass_rows),*], [#(#force_vec),*], [#(#g),*], [#(#h),*], __active,
                );
                #lossy_after
                let __sw: [[D; 6]; #nw] = [#(#values),*];
                let __power = #krate::__private::Power {
                    input: #icode,
                    dissipated: #dcode #(#sw_diss)* #lossy_diss,
                };
                ([#(#derivs),*], __sw, __power, [#(#outs),*])
            }

            /// The mode a state suggests: sliding by the sign of the slip, stuck at zero slip,
            /// free without capacity, a backlash by its deflection.
            fn __natural<D: #krate::__private::DualNum<Primitive = f64> + ::core::marker::Copy>(
                &self, p: &[D], x: &[D; #n], u: &[D],
            ) -> #krate::__private::SwitchMode {
                let mut m = #krate::__private::SwitchMode::new(#nw);
                let (_, sw, _, _) = self.__switched(p, x, u, &m);
                for (c, kind) in [#(#kinds),*].into_iter().enumerate() {
                    m.set_phase(c, #krate::__private::natural_phase(kind, sw[c][0].re(), sw[c][3].re(), sw[c][4].re()));
                }
                // A backlash in contact: the piece of its law its state gives.
                let (_, sw, _, _) = self.__switched(p, x, u, &m);
                for (c, info) in <Self as #krate::__private::Model<#n>>::SWITCHES.iter().enumerate() {
                    let dir = match m.phase(c) {
                        #krate::__private::Phase::Forward => 1.0,
                        #krate::__private::Phase::Backward => -1.0,
                        _ => continue,
                    };
                    if info.kind == #krate::__private::SwitchKind::Backlash {
                        m.set_branch(c, #krate::__private::backlash_branch(info.limited, dir, sw[c][3].re(), sw[c][5].re()));
                    }
                }
                m
            }
        }
    };
    let infos = v.switches.iter().zip(&kinds).map(|(s, k)| {
        let (name, limited) = match *s {
            SwitchRef::Friction(i) => (train.switches[i].name.clone(), false),
            SwitchRef::Lossy(i) => (v.lossy[i].name.clone(), false),
            SwitchRef::Backlash(e) => (
                v.elements[e].name.clone(),
                v.elements[e].play.is_some_and(|p| p.limited),
            ),
        };
        quote!(#krate::__private::SwitchInfo { name: #name, kind: #k, limited: #limited })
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

/// The names of switching element `c`'s slip, kinetic and holding capacities, and force.
fn ids(c: usize) -> (syn::Ident, syn::Ident, syn::Ident, syn::Ident) {
    (
        format_ident!("__sw_s{}", c),
        format_ident!("__sw_k{}", c),
        format_ident!("__sw_h{}", c),
        format_ident!("__sw_f{}", c),
    )
}
