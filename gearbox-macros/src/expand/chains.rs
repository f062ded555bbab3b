//! The right-hand side of a variant with long uniform chains, as loops: a 1000-lump `chain`
//! is 1001 springs and 1000 lumps of the same form, and straight-line code for them (one
//! `let` per rate, force and acceleration, 300 kB at 200 lumps) outgrows the instruction
//! cache and the compiler's patience. Here such a chain is found in the derived variant, not
//! taken from the `chain` declaration, so a chain written out by hand loops too, and a chain
//! whose lumps a variant couples to something else (a torque, a clutch, a mesh) does not.
//!
//! A **run** is a sequence of consecutive elements, at least [`MIN_RUN`] long, each a linear
//! spring of the same stiffness (and the same damping, or none) without a law, play or
//! excitation, whose deflection is a state, with direction `Ω_a − Ω_b` over two speed states,
//! `b` of one element the `a` of the next, and the speed states and the deflection states
//! each in arithmetic progression along the run. A **lump** of a run is the speed state
//! between two of its elements that nothing else acts on (no input, no other element), of a
//! one-degree-of-freedom block; consecutive lumps of one mass make a loop.
//!
//! The loops do the operations of the straight-line code in the same order, so the results
//! are identical to the last bit (for `f64` and for dual numbers): for spring `k` of a run
//! `r_k = Ω_a − Ω_b`, `δ̇_k = r_k`, `f_k = K·δ_k + C·r_k`; for lump `j` between springs `k`
//! and `k + 1`, `Ω̇_j = (f_k − f_{k+1})/J`. Everything else stays straight-line, reading the
//! run's end forces from its array. Variants with switching elements (`rhs_in`) are not
//! looped.

use std::collections::BTreeSet;

use proc_macro2::{TokenStream, TokenTree};
use quote::{format_ident, quote};

use super::code::{Forces, Prelude, block_masses, mass_sym};
use crate::derive::{SpringRole, State, Variant};
use crate::model::Train;
use crate::sym::Sym;

/// Fewest elements a run is looped with: shorter chains keep their straight-line code,
/// which is faster while it fits the instruction cache (`cargo bench --bench scaling`, side
/// by side: the loops took 20–30 % longer at 10 and 50 lumps, half the time at 200).
pub const MIN_RUN: usize = 64;

/// One element of a possible run: speed states `a`, `b` of `Ω_a − Ω_b`, deflection state
/// `d`, and its stiffness and damping as code (compared as text).
struct Segment {
    a: usize,
    b: usize,
    d: usize,
    k: String,
    c: Option<String>,
}

fn segment(train: &Train, v: &Variant, i: usize) -> Option<Segment> {
    let e = &v.elements[i];
    if e.law.is_some() || e.spring_law.is_some() || e.play.is_some() || e.excitation.is_some() {
        return None;
    }
    let k = e.stiffness?;
    let Some(Some(SpringRole::State(d))) = v.roles.get(i) else {
        return None;
    };
    let w = v.in_states(train, &e.w);
    let [(a, ka), (b, kb)] = w.as_slice() else {
        return None;
    };
    // A numeric coefficient (`-1` is a negated `1`), exactly ±1.
    if ka.eval(&[]) != Some(1.0) || kb.eval(&[]) != Some(-1.0) {
        return None;
    }
    Some(Segment {
        a: *a,
        b: *b,
        d: *d,
        k: train.value_sym(k).code().to_string(),
        c: e.damping.map(|c| train.value_sym(c).code().to_string()),
    })
}

/// A run: elements `first .. first + len`; element `first + j` has speed states
/// `a0 + j·sa`, `a0 + (j + 1)·sa` and deflection state `d0 + j·sd`.
struct Run {
    first: usize,
    len: usize,
    a0: usize,
    sa: isize,
    d0: usize,
    sd: isize,
    /// The force of element `k` as code, from its deflection `x[d]` and rate `__rate`.
    force: TokenStream,
    /// Loops over lumps: positions `j0 .. j0 + n` (the lump at position `j` is between
    /// elements `j − 1` and `j` of the run), and their common mass as code.
    lumps: Vec<(usize, usize, TokenStream)>,
}

impl Run {
    fn speed(&self, j: usize) -> usize {
        at(self.a0, self.sa, j)
    }
}

fn at(base: usize, stride: isize, j: usize) -> usize {
    (base as isize + stride * j as isize) as usize
}

fn runs(train: &Train, v: &Variant) -> Vec<Run> {
    let segs: Vec<Option<Segment>> = (0..v.elements.len())
        .map(|i| segment(train, v, i))
        .collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < segs.len() {
        let Some(s0) = &segs[i] else {
            i += 1;
            continue;
        };
        let (sa, sd) = (
            s0.b as isize - s0.a as isize,
            match segs.get(i + 1) {
                Some(Some(s1)) => s1.d as isize - s0.d as isize,
                _ => 0,
            },
        );
        let mut len = 1;
        while let Some(Some(s)) = segs.get(i + len) {
            let prev = segs[i + len - 1].as_ref().unwrap_or(s0);
            let fits = s.k == s0.k
                && s.c == s0.c
                && s.a == prev.b
                && s.b as isize - s.a as isize == sa
                && s.d as isize - prev.d as isize == sd;
            if !fits {
                break;
            }
            len += 1;
        }
        if len >= MIN_RUN && sa != 0 && sd != 0 {
            let e = &v.elements[i];
            let spring = e.stiffness.map(|k| train.value_sym(k).code());
            let force = match e.damping.map(|c| train.value_sym(c).code()) {
                Some(c) => quote!(((#spring * x[__d]) + (#c * __rate))),
                None => quote!((#spring * x[__d])),
            };
            let mut run = Run {
                first: i,
                len,
                a0: s0.a,
                sa,
                d0: s0.d,
                sd,
                force,
                lumps: Vec::new(),
            };
            run.lumps = lumps(train, v, &run);
            out.push(run);
            i += len;
        } else {
            // Its second element may start a run its first does not fit.
            i += 1;
        }
    }
    out
}

/// How many inputs and elements act on each state.
fn touches(train: &Train, v: &Variant) -> Vec<usize> {
    let mut n = vec![0; v.states.len()];
    for t in &train.torques {
        for (s, _) in v.in_states(train, &[(t.body, Sym::one())]) {
            n[s] += 1;
        }
    }
    for e in &v.elements {
        for (s, _) in v.in_states(train, &e.w) {
            n[s] += 1;
        }
    }
    n
}

/// The run's lumps in loops of at least two of one mass.
fn lumps(train: &Train, v: &Variant, run: &Run) -> Vec<(usize, usize, TokenStream)> {
    let touched = touches(train, v);
    let mass = |j: usize| -> Option<(String, TokenStream)> {
        let s = run.speed(j);
        let State::Speed { block, coord: 0 } = v.states[s] else {
            return None;
        };
        if touched[s] != 2 || v.blocks[block].dof() != 1 {
            return None;
        }
        let m = mass_sym(train, v, block, 0, 0).code();
        Some((m.to_string(), m))
    };
    let mut out: Vec<(usize, usize, TokenStream)> = Vec::new();
    let mut j = 1;
    while j < run.len {
        let Some((text, code)) = mass(j) else {
            j += 1;
            continue;
        };
        let mut n = 1;
        while j + n < run.len && mass(j + n).is_some_and(|(t, _)| t == text) {
            n += 1;
        }
        if n >= 2 {
            out.push((j, n, code));
        }
        j += n;
    }
    out
}

/// `base + k·stride` over the loop counter `__k`, as a `usize` index.
fn index(base: usize, stride: isize) -> TokenStream {
    let step = stride.unsigned_abs();
    match (stride < 0, step) {
        (false, 1) if base == 0 => quote!(__k),
        (false, 1) => quote!(#base + __k),
        (false, _) => quote!(#base + __k * #step),
        (true, _) => quote!(#base - __k * #step),
    }
}

/// The `__x{i}` state bindings the code names.
fn states_named(code: &TokenStream, out: &mut BTreeSet<usize>) {
    for t in code.clone() {
        match t {
            TokenTree::Ident(id) => {
                let s = id.to_string();
                if let Some(i) = s.strip_prefix("__x").and_then(|n| n.parse().ok()) {
                    out.insert(i);
                }
            }
            TokenTree::Group(g) => states_named(&g.stream(), out),
            _ => {}
        }
    }
}

/// The body of `rhs` with a loop per run, or `None` if the variant has no run.
pub fn rhs(
    train: &Train,
    v: &Variant,
    pre: &Prelude,
    f: &Forces,
    acode: &TokenStream,
    derivs: &[Sym],
) -> Option<TokenStream> {
    let runs = runs(train, v);
    if runs.is_empty() {
        return None;
    }
    let n = v.states.len();
    let zero = quote!(<D as ::core::convert::From<f64>>::from(0.0));
    // What the loops compute: the run's elements, its lumps' and deflections' derivatives.
    let mut in_run = vec![None; v.elements.len()];
    let mut looped = vec![false; n];
    let mut loops = TokenStream::new();
    for (r, run) in runs.iter().enumerate() {
        let fa = format_ident!("__fa{}", r);
        let len = run.len;
        for j in 0..len {
            in_run[run.first + j] = Some((r, j));
            looped[at(run.d0, run.sd, j)] = true;
        }
        let (a, b, d) = (
            index(run.a0, run.sa),
            index(run.speed(1), run.sa),
            index(run.d0, run.sd),
        );
        let force = &run.force;
        loops.extend(quote! {
            let mut #fa: [D; #len] = [#zero; #len];
            for __k in 0..#len {
                let __d: usize = #d;
                let __rate: D = (x[#a] - x[#b]);
                __dx[__d] = __rate;
                #fa[__k] = #force;
            }
        });
        for (j0, count, mass) in &run.lumps {
            for j in *j0..j0 + count {
                looped[run.speed(j)] = true;
            }
            let s = index(run.speed(*j0), run.sa);
            let (e0, e1) = (index(j0 - 1, 1), index(*j0, 1));
            loops.extend(quote! {
                for __k in 0..#count {
                    __dx[#s] = ((#fa[#e0] - #fa[#e1]) / #mass);
                }
            });
        }
    }
    // The rest, straight-line: other elements, the run forces that other states need.
    let mut rest = TokenStream::new();
    for (i, part) in f.parts.iter().enumerate() {
        match in_run[i] {
            None => rest.extend(part.clone()),
            Some((r, j)) => {
                let run = &runs[r];
                if looped[run.speed(j)] && looped[run.speed(j + 1)] {
                    continue;
                }
                let (fid, fa) = (format_ident!("__f{}", i), format_ident!("__fa{}", r));
                rest.extend(quote!(let #fid: D = #fa[#j];));
            }
        }
    }
    rest.extend(f.tail.clone());
    rest.extend(acode.clone());
    for (s, d) in derivs.iter().enumerate() {
        if !looped[s] {
            let c = d.code();
            rest.extend(quote!(__dx[#s] = #c;));
        }
    }
    let mut named = BTreeSet::new();
    states_named(&rest, &mut named);
    let states = named.iter().map(|i| {
        let id = format_ident!("__x{}", i);
        quote!(let #id: D = x[#i];)
    });
    let mut lump_block = vec![false; v.blocks.len()];
    for (s, st) in v.states.iter().enumerate() {
        if let (true, State::Speed { block, .. }) = (looped[s], st) {
            lump_block[*block] = true;
        }
    }
    let masses = (0..v.blocks.len())
        .filter(|c| !lump_block[*c])
        .map(|c| block_masses(train, v, c));
    let Prelude {
        params,
        values,
        inputs,
        ratios,
        ..
    } = pre;
    Some(quote! {
        #params #values #inputs #(#states)* #ratios #(#masses)*
        let mut __dx: [D; #n] = [#zero; #n];
        #loops
        #rest
        __dx
    })
}

#[cfg(test)]
mod tests {
    use proc_macro2::TokenStream;

    /// A motor driving a rotor through `n` lumps, with `extra` items; the `rhs` of its
    /// expansion, as text.
    fn rhs_of(n: usize, extra: &str) -> String {
        let input: TokenStream = format!(
            "krate; train t {{
                param j = 0.5; param k = 2.0e5; param c = 2.0;
                input tq;
                body motor {{ inertia: j }}
                chain s[{n}]: motor -> rotor {{ inertia: j / 10.0, stiffness: k, damping: c }}
                body rotor {{ inertia: j }}
                torque tq -> motor;
                {extra}
            }}"
        )
        .parse()
        .unwrap();
        let out = crate::expand(input).to_string();
        assert!(!out.contains("compile_error"), "{out}");
        let start = out.find("fn rhs").unwrap();
        let end = start + out[start..].find("fn output").unwrap();
        out[start..end].to_string()
    }

    fn loops(rhs: &str) -> Vec<String> {
        rhs.match_indices("for __k in 0 ..")
            .map(|(i, _)| rhs[i..].split('{').next().unwrap_or("").trim().to_string())
            .collect()
    }

    #[test]
    fn a_long_chain_loops_over_its_segments_and_lumps() {
        let rhs = rhs_of(70, "");
        // 71 segments (motor to lump 1, …, lump 70 to rotor), lumps 1..=70.
        assert_eq!(
            loops(&rhs),
            ["for __k in 0 .. 71usize", "for __k in 0 .. 70usize"],
            "{rhs}"
        );
        // The end bodies read the end segments' forces; only their own states are bound.
        assert!(rhs.contains("let __f0 : D = __fa0 [0usize] ;"), "{rhs}");
        assert!(rhs.contains("let __f70 : D = __fa0 [70usize] ;"), "{rhs}");
        assert!(!rhs.contains("__x1 "), "{rhs}");
    }

    #[test]
    fn a_short_chain_stays_straight_line() {
        assert!(loops(&rhs_of(super::MIN_RUN - 2, "")).is_empty());
    }

    #[test]
    fn a_torque_on_a_lump_splits_the_lump_loop() {
        // Lump 5 is driven: lumps 1..=4 and 6..=70 loop, lump 5 is straight-line.
        let rhs = rhs_of(70, "input tm; torque tm -> s_5;");
        assert_eq!(
            loops(&rhs),
            [
                "for __k in 0 .. 71usize",
                "for __k in 0 .. 4usize",
                "for __k in 0 .. 65usize"
            ],
            "{rhs}"
        );
        assert!(rhs.contains("let __f4 : D = __fa0 [4usize] ;"), "{rhs}");
        assert!(rhs.contains("let __f5 : D = __fa0 [5usize] ;"), "{rhs}");
    }

    #[test]
    fn a_spring_to_a_lump_keeps_that_lump_straight_line() {
        // A second spring on lump 1 (to ground): lumps 2..=70 loop.
        let rhs = rhs_of(70, "shaft mount: s_1 -> ground { stiffness: k };");
        assert_eq!(
            loops(&rhs),
            ["for __k in 0 .. 71usize", "for __k in 0 .. 69usize"],
            "{rhs}"
        );
    }
}
