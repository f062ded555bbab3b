//! The bodies of the generated functions, as symbols printed both as code and as text:
//! the bindings every function shares (parameters, values, inputs, states, ratios, block
//! masses), element rates and forces, the derivatives (energy and power: `energy.rs`).

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::excitation::{excitation_lets, phase_rate};
use crate::derive::{Block, SpringRole, State, Variant, outputs::state_sym};
use crate::expr;
use crate::model::Train;
use crate::sym::Sym;

/// Everything the generated functions share: parameter, input and state bindings, element
/// values, ratios and block masses.
pub struct Prelude {
    pub params: TokenStream,
    pub values: TokenStream,
    pub inputs: TokenStream,
    pub states: TokenStream,
    pub ratios: TokenStream,
    pub masses: TokenStream,
}

/// The symbols of a block's mass matrix entries `(i, j)`, `i ≤ j`.
pub fn mass_sym(train: &Train, v: &Variant, c: usize, i: usize, j: usize) -> Sym {
    let bl = &v.blocks[c];
    let mut terms: Vec<Sym> = Vec::new();
    for &b in &bl.members {
        if bl.t[&b][i].is_zero() || bl.t[&b][j].is_zero() {
            continue;
        }
        let jb = train.value_sym(train.bodies[b].inertia);
        terms.push(Sym::mul(vec![jb, v.rho(train, b, i), v.rho(train, b, j)]));
    }
    for term in &v.inertia_terms {
        if term.speed.iter().any(|(b, _)| v.block_of[*b] != c) {
            continue;
        }
        let s = |k: usize| {
            Sym::sum(
                term.speed
                    .iter()
                    .filter(|(b, _)| !bl.t[b][k].is_zero())
                    .map(|(b, coef)| Sym::mul2(coef.clone(), v.rho(train, *b, k)))
                    .collect(),
            )
        };
        let (si, sj) = (s(i), s(j));
        if si.is_zero() || sj.is_zero() {
            continue;
        }
        terms.push(Sym::mul(vec![term.inertia.clone(), si, sj]));
    }
    Sym::sum(terms)
}

/// Whether a block's mass is a single body's own inertia (printed inline).
fn bare(v: &Variant, c: usize) -> bool {
    let bl = &v.blocks[c];
    bl.members.len() == 1
        && !v
            .inertia_terms
            .iter()
            .any(|t| t.speed.iter().any(|(b, _)| v.block_of[*b] == c))
}

/// The name of mass entry `(i, j)` of block `c` (`i ≤ j`): `M_rep` for a one-DOF block,
/// `M_a_b` for the coordinates `a`, `b` of a larger one.
pub fn mass_name(train: &Train, v: &Variant, c: usize, i: usize, j: usize) -> Sym {
    let (i, j) = (i.min(j), i.max(j));
    let bl = &v.blocks[c];
    if bl.dof() == 1 {
        if bare(v, c) {
            return Sym::inlined(format!("__m{c}"), mass_sym(train, v, c, 0, 0));
        }
        return Sym::name(
            format!("__m{c}"),
            format!("M_{}", train.body_name(bl.coords[0])),
        );
    }
    Sym::name(
        format!("__m{c}_{i}_{j}"),
        format!(
            "M_{}_{}",
            train.body_name(bl.coords[i]),
            train.body_name(bl.coords[j])
        ),
    )
}

/// The `let` binding of a symbol named `name`.
pub fn bind(name: &str, s: &Sym) -> TokenStream {
    let id = format_ident!("{}", name);
    let code = s.code();
    quote!(let #id: D = #code;)
}

pub fn prelude(train: &Train, v: &Variant) -> Prelude {
    // One length check for the whole slice (`p[..NP]`), so that the reads below, at
    // constant indices under its length, need none: the rhs would otherwise test the length
    // before every read, each test a branch to its own panic.
    let np = train.params.len();
    let params = train.params.iter().enumerate().map(|(i, p)| {
        let n = &p.name;
        quote!(let #n: D = p[#i];)
    });
    let params = (np > 0)
        .then(|| quote!(let p = &p[..#np];))
        .into_iter()
        .chain(params);
    let values = train
        .values
        .iter()
        .enumerate()
        .filter(|(_, val)| val.param.is_none())
        .map(|(i, val)| {
            let id = format_ident!("__v{}", i);
            let code = &val.code;
            let span = val.span;
            quote::quote_spanned!(span=> let #id: D = #code;)
        });
    let nu = train.inputs.len();
    let inputs = train.inputs.iter().enumerate().map(|(i, _)| {
        let id = format_ident!("__u{}", i);
        quote!(let #id: D = u[#i];)
    });
    let inputs = (nu > 0)
        .then(|| quote!(let u = &u[..#nu];))
        .into_iter()
        .chain(inputs);
    // By name too, those a friction law reads (a coefficient as a signal).
    let law_inputs = super::governor::inputs_of_laws(train);
    let inputs = inputs.chain(law_inputs.into_iter().map(|i| {
        let (id, name) = (format_ident!("__u{}", i), &train.inputs[i].name);
        quote!(let #name: D = #id;)
    }));
    let states = (0..v.states.len()).map(|i| {
        let id = format_ident!("__x{}", i);
        quote!(let #id: D = x[#i];)
    });
    let mut ratios = TokenStream::new();
    for bl in &v.blocks {
        for &b in &bl.members {
            for k in 0..bl.dof() {
                let c = &bl.t[&b][k];
                if let Sym::Name(n) = v.rho(train, b, k) {
                    ratios.extend(bind(&n.code, &c.sym));
                }
            }
        }
    }
    let masses = (0..v.blocks.len())
        .map(|c| block_masses(train, v, c))
        .collect();
    Prelude {
        params: quote!(#(#params)*),
        values: quote!(#(#values)*),
        inputs: quote!(#(#inputs)*),
        states: quote!(#(#states)*),
        ratios,
        masses,
    }
}

/// The `let`s of block `c`'s mass matrix entries.
pub fn block_masses(train: &Train, v: &Variant, c: usize) -> TokenStream {
    let bl = &v.blocks[c];
    let mut masses = TokenStream::new();
    for i in 0..bl.dof() {
        for j in i..bl.dof() {
            let name = if bl.dof() == 1 {
                format!("__m{c}")
            } else {
                format!("__m{c}_{i}_{j}")
            };
            masses.extend(bind(&name, &mass_sym(train, v, c, i, j)));
        }
    }
    masses
}

pub fn input_sym(train: &Train, i: usize) -> Sym {
    Sym::name(format!("__u{i}"), train.inputs[i].name.to_string())
}

/// The deflection of element `e`: its state, or the combination a loop makes it.
pub fn deflection_sym(v: &Variant, e: usize) -> Option<Sym> {
    match v.roles.get(e)?.as_ref()? {
        SpringRole::State(s) => Some(state_sym(*s)),
        SpringRole::Dependent(terms) => Some(Sym::sum(
            terms
                .iter()
                .map(|(s, c)| Sym::mul2(c.sym.clone(), state_sym(*s)))
                .collect(),
        )),
    }
}

/// A law of the deflection applied to `d` (code and text).
pub fn law_sym(law: &crate::model::UserLaw, d: &Sym) -> Sym {
    let body = expr::generic(&law.body);
    let dc = d.code();
    let text_d = d.text();
    let (code, text) = match &law.var {
        Some(var) => (
            quote!({ let #var: D = #dc; #body }),
            expr::text_substituted(&law.body, &var.to_string(), &text_d),
        ),
        None => (body, expr::expr_text(&law.body)),
    };
    Sym::Raw(text, code)
}

/// Rate and force of every active element, as `let`s, with their symbols.
pub struct Forces {
    pub code: TokenStream,
    /// The `let`s of each element alone (`code` is their concatenation), for a right-hand
    /// side that computes some elements in a loop (`chains.rs`).
    pub parts: Vec<TokenStream>,
    /// The `let`s after the elements' (the governors' torques), also in `code`.
    pub tail: TokenStream,
    pub rate: Vec<Sym>,
    pub force: Vec<Sym>,
}

pub fn forces(train: &Train, v: &Variant) -> Forces {
    let mut f = Forces {
        code: TokenStream::new(),
        parts: Vec::new(),
        tail: super::governor::lets(train, v),
        rate: Vec::new(),
        force: Vec::new(),
    };
    for i in 0..v.elements.len() {
        let mut part = TokenStream::new();
        let (rate, force) = element_force(train, v, i, &mut part);
        f.code.extend(part.clone());
        f.parts.push(part);
        f.rate.push(rate);
        f.force.push(force);
    }
    f.code.extend(f.tail.clone());
    f
}

/// Rate and force of active element `i` (their symbols), its `let`s appended to `code`.
fn element_force(train: &Train, v: &Variant, i: usize, code: &mut TokenStream) -> (Sym, Sym) {
    let e = &v.elements[i];
    let w = v.in_states(train, &e.w);
    let r = Sym::sum(
        w.iter()
            .map(|(s, k)| Sym::mul2(k.clone(), state_sym(*s)))
            .collect(),
    );
    code.extend(bind(&format!("__rate{i}"), &r));
    let rname = Sym::inlined(format!("__rate{i}"), r);
    let d = match &v.roles.get(i) {
        Some(Some(SpringRole::Dependent(_))) => {
            let expr = deflection_sym(v, i).unwrap_or_else(Sym::zero);
            code.extend(bind(&format!("__d{i}"), &expr));
            Some(Sym::inlined(format!("__d{i}"), expr))
        }
        _ => deflection_sym(v, i),
    };
    // A mesh excitation: the elastic deflection δ + e(φ), its rate δ̇ + e'(φ)·φ̇, the
    // stiffness scaled by v(φ).
    let (d, damp_rate, scale) = match (&e.excitation, d) {
        (Some(x), Some(d)) => {
            let ex = excitation_lets(train, v, i, x);
            code.extend(ex.code);
            let dd = Sym::add(vec![(false, d), (false, ex.error.clone())]);
            code.extend(bind(&format!("__de{i}"), &dd));
            let re = Sym::add(vec![
                (false, rname.clone()),
                (
                    false,
                    Sym::mul2(ex.error_rate.clone(), ex.phase_rate.clone()),
                ),
            ]);
            code.extend(bind(&format!("__re{i}"), &re));
            (
                Some(Sym::inlined(format!("__de{i}"), dd)),
                Sym::inlined(format!("__re{i}"), re),
                Some(ex.variation),
            )
        }
        (_, d) => (d, rname.clone(), None),
    };
    let spring = match (e.stiffness, &e.spring_law, &d) {
        (Some(k), _, Some(d)) => Some(Sym::mul2(train.value_sym(k), d.clone())),
        (None, Some(law), Some(d)) => Some(law_sym(law, d)),
        _ => None,
    };
    let spring = match (spring, scale) {
        (Some(sp), Some(sc)) => Some(Sym::mul2(sc, sp)),
        (sp, _) => sp,
    };
    let damper = e.damping.map(|c| Sym::mul2(train.value_sym(c), damp_rate));
    if let (Some(play), Some(d), Some(c)) = (e.play, &d, v.backlash_switch(i)) {
        // Backlash: the spring and damper act outside the gap, as the phase says.
        let krate = &train.krate;
        let half = Sym::mul2(Sym::Num(0.5), train.value_sym(play.backlash));
        let spring_at = |dd: Sym| match (e.stiffness, &e.spring_law) {
            (Some(k), _) => Sym::mul2(train.value_sym(k), dd),
            (None, Some(law)) => law_sym(law, &dd),
            _ => Sym::zero(),
        };
        let fwd = spring_at(Sym::name("__dl", "")).code();
        let damp = damper.clone().unwrap_or_else(Sym::zero).code();
        let (dc, hc) = (d.code(), half.code());
        let zero = quote!(<D as ::core::convert::From<f64>>::from(0.0));
        // The piece of the contact law is the mode's branch: spring plus damper, clipped
        // at zero (0, 1), or with `limited` the damper part limited by the spring part
        // (0: s + d, 1: 2s, 2: 0); the mode logic keeps each piece's conditions.
        let piece = if play.limited {
            quote!(match mode.branch(#c) { 0 => __s + __c, 1 => __s + __s, _ => #zero })
        } else {
            quote!(match mode.branch(#c) { 0 => __s + __c, _ => #zero })
        };
        let (fid, sid, did) = (
            format_ident!("__f{}", i),
            format_ident!("__sp{}", i),
            format_ident!("__dp{}", i),
        );
        code.extend(quote! {
            let (#fid, #sid, #did): (D, D, D) = {
                let __h: D = #hc;
                let __c: D = #damp;
                match mode.phase(#c) {
                    #krate::__private::Phase::Forward => {
                        let __dl: D = #dc - __h;
                        let __s: D = #fwd;
                        (#piece, __s, __c)
                    }
                    #krate::__private::Phase::Backward => {
                        let __dl: D = #dc + __h;
                        let __s: D = #fwd;
                        (#piece, __s, __c)
                    }
                    _ => (#zero, #zero, __c),
                }
            };
        });
        let b = train.values[play.backlash].text.clone();
        let text = format!(
            "contact({}, {}, {b})",
            spring.clone().unwrap_or_else(Sym::zero).text(),
            damper.clone().unwrap_or_else(Sym::zero).text()
        );
        return (
            rname,
            Sym::inlined(format!("__f{i}"), Sym::Raw(text, TokenStream::new())),
        );
    }
    let fid = format_ident!("__f{}", i);
    let f = if let Some(law) = &e.law {
        let var = &law.var;
        let body = expr::generic(&law.body);
        let span = expr::span_of(&law.body);
        let rid = format_ident!("__rate{}", i);
        code.extend(quote::quote_spanned! {span=>
            let #fid: D = { let #var: D = #rid; #body };
        });
        let rt = rname.text();
        Sym::Raw(
            expr::text_substituted(&law.body, &var.to_string(), &rt),
            TokenStream::new(),
        )
    } else {
        let f = Sym::sum(spring.into_iter().chain(damper).collect());
        code.extend(bind(&format!("__f{i}"), &f));
        f
    };
    (rname, Sym::inlined(format!("__f{i}"), f))
}

/// The generalized force on every speed state: inputs first, then elements in order, so a
/// long chain costs time linear in its length.
pub fn generalized_forces(train: &Train, v: &Variant, f: &Forces) -> Vec<Vec<(bool, Sym)>> {
    let mut torque: Vec<Vec<(bool, Sym)>> = vec![Vec::new(); v.states.len()];
    for t in &train.torques {
        for (s, k) in v.in_states(train, &[(t.body, Sym::one())]) {
            torque[s].push((false, Sym::mul2(k, input_sym(train, t.input))));
        }
    }
    for (i, e) in v.elements.iter().enumerate() {
        for (s, wk) in v.in_states(train, &e.w) {
            torque[s].push((true, Sym::mul2(wk, f.force[i].clone())));
        }
    }
    for (g, gov) in train.governors.iter().enumerate() {
        for (s, k) in v.in_states(train, &[(gov.body, Sym::one())]) {
            torque[s].push((false, Sym::mul2(k, super::governor::torque_sym(train, g))));
        }
    }
    torque
}

/// The derivatives (one symbol per state), the `let`s that blocks of several degrees of
/// freedom need (their generalized forces and accelerations), and the definitions of those
/// generalized forces for the equations.
pub fn derivatives(train: &Train, v: &Variant, f: &Forces) -> (TokenStream, Vec<Sym>, Vec<String>) {
    derivatives_with(train, v, f, generalized_forces(train, v, f))
}

/// [`derivatives`] with the generalized force on each state given (a switching variant adds
/// its clutches' torques).
pub fn derivatives_with(
    train: &Train,
    v: &Variant,
    f: &Forces,
    forces: Vec<Vec<(bool, Sym)>>,
) -> (TokenStream, Vec<Sym>, Vec<String>) {
    let krate = &train.krate;
    let mut torque = forces.into_iter().map(Some).collect::<Vec<_>>();
    let mut code = TokenStream::new();
    let mut defs = Vec::new();
    let mut acc: Vec<Option<Sym>> = vec![None; v.states.len()];
    for (c, bl) in v.blocks.iter().enumerate() {
        let k = bl.dof();
        if k == 1 {
            let s = v.speed_state(c, 0);
            let terms = torque[s].take().unwrap_or_default();
            acc[s] = Some(Sym::div(Sym::add(terms), mass_name(train, v, c, 0, 0)));
            continue;
        }
        // M ν̇ = F: the generalized forces, then the solve.
        let coord = |j: usize| train.body_name(bl.coords[j]);
        let forces: Vec<Sym> = (0..k)
            .map(|j| {
                let s = v.speed_state(c, j);
                let fj = Sym::add(torque[s].take().unwrap_or_default());
                let name = format!("__F{c}_{j}");
                code.extend(bind(&name, &fj));
                defs.push(format!(
                    "F_{} = {}   (generalized force on speed({}))",
                    coord(j),
                    fj.text(),
                    coord(j)
                ));
                Sym::name(name, format!("F_{}", coord(j)))
            })
            .collect();
        let m = |i: usize, j: usize| mass_name(train, v, c, i, j);
        let solved: Vec<Sym> = match k {
            2 => {
                let det = Sym::sub(Sym::mul2(m(0, 0), m(1, 1)), Sym::mul2(m(0, 1), m(0, 1)));
                vec![
                    Sym::div(
                        Sym::sub(
                            Sym::mul2(m(1, 1), forces[0].clone()),
                            Sym::mul2(m(0, 1), forces[1].clone()),
                        ),
                        det.clone(),
                    ),
                    Sym::div(
                        Sym::sub(
                            Sym::mul2(m(0, 0), forces[1].clone()),
                            Sym::mul2(m(0, 1), forces[0].clone()),
                        ),
                        det,
                    ),
                ]
            }
            3 => {
                let cof =
                    |a: (usize, usize), b: (usize, usize), x: (usize, usize), y: (usize, usize)| {
                        Sym::sub(
                            Sym::mul2(m(a.0, a.1), m(b.0, b.1)),
                            Sym::mul2(m(x.0, x.1), m(y.0, y.1)),
                        )
                    };
                let c00 = cof((1, 1), (2, 2), (1, 2), (1, 2));
                let c01 = cof((0, 2), (1, 2), (0, 1), (2, 2));
                let c02 = cof((0, 1), (1, 2), (0, 2), (1, 1));
                let c11 = cof((0, 0), (2, 2), (0, 2), (0, 2));
                let c12 = cof((0, 1), (0, 2), (0, 0), (1, 2));
                let c22 = cof((0, 0), (1, 1), (0, 1), (0, 1));
                let names = ["00", "01", "02", "11", "12", "22"];
                let cofs = [c00, c01, c02, c11, c12, c22];
                for (n, cf) in names.iter().zip(&cofs) {
                    code.extend(bind(&format!("__c{c}_{n}"), cf));
                }
                let cc = |i: usize, j: usize| {
                    let (i, j) = (i.min(j), i.max(j));
                    Sym::name(format!("__c{c}_{i}{j}"), format!("C_{i}{j}"))
                };
                let det = Sym::sum(vec![
                    Sym::mul2(m(0, 0), cc(0, 0)),
                    Sym::mul2(m(0, 1), cc(0, 1)),
                    Sym::mul2(m(0, 2), cc(0, 2)),
                ]);
                let detn = format!("__det{c}");
                code.extend(bind(&detn, &det));
                let det = Sym::name(detn, format!("det(M_{})", coord(0)));
                (0..3)
                    .map(|i| {
                        Sym::div(
                            Sym::sum(
                                (0..3)
                                    .map(|j| Sym::mul2(cc(i, j), forces[j].clone()))
                                    .collect(),
                            ),
                            det.clone(),
                        )
                    })
                    .collect()
            }
            _ => {
                // A larger block: a symmetric positive definite solve in gearbox-core.
                let entries = (0..k).map(|i| {
                    let row = (0..k).map(|j| m(i, j).code());
                    quote!([#(#row),*])
                });
                let fs = forces.iter().map(Sym::code);
                let id = format_ident!("__a{}", c);
                code.extend(quote! {
                    let #id: [D; #k] = #krate::__private::solve_spd([#(#entries),*], [#(#fs),*]);
                });
                (0..k)
                    .map(|j| {
                        let text = format!("(M_{}^-1 F)_{}", coord(0), j + 1);
                        Sym::Raw(text, quote!(#id[#j]))
                    })
                    .collect()
            }
        };
        for (j, a) in solved.into_iter().enumerate() {
            let s = v.speed_state(c, j);
            let name = format!("__acc{c}_{j}");
            if let Sym::Raw(..) = a {
                acc[s] = Some(a);
                continue;
            }
            code.extend(bind(&name, &a));
            acc[s] = Some(Sym::inlined(name, a));
        }
    }
    let derivs = v
        .states
        .iter()
        .enumerate()
        .map(|(s, st)| match *st {
            State::Speed { .. } => acc[s].clone().unwrap_or_else(Sym::zero),
            State::Deflection(i) => f.rate[i].clone(),
            State::Phase(i) => phase_rate(train, v, i),
            State::Integral(_) | State::Filter(_) => super::governor::rate(train, v, *st),
        })
        .collect();
    (code, derivs, defs)
}

/// Body `b`'s speed in the states.
pub fn body_speed(train: &Train, v: &Variant, b: usize) -> Sym {
    Sym::sum(
        v.in_states(train, &[(b, Sym::one())])
            .into_iter()
            .map(|(s, k)| Sym::mul2(k, state_sym(s)))
            .collect(),
    )
}

/// The speed states in state order, with (block, coordinate).
pub fn speed_states(v: &Variant) -> Vec<(usize, usize, usize)> {
    let mut out: Vec<(usize, usize, usize)> = v
        .states
        .iter()
        .enumerate()
        .filter_map(|(s, st)| match *st {
            State::Speed { block, coord } => Some((s, block, coord)),
            _ => None,
        })
        .collect();
    out.sort();
    out
}

/// A block's member list for messages.
pub fn members_text(train: &Train, bl: &Block) -> String {
    bl.members
        .iter()
        .map(|&b| train.body_name(b))
        .collect::<Vec<_>>()
        .join(", ")
}
