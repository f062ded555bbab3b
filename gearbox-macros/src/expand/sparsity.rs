//! The structural sparsity of a variant's state Jacobian: which states each equation reads,
//! known from the derivation, emitted as `Model::SPARSITY` (compressed rows).
//!
//! The pattern is derived from the elements, not from the generated code, so it holds
//! whatever form that code takes (straight-line or loops) and in every mode of the switching
//! elements:
//!
//! * an element's force reads the states of its rate (its direction over the bodies, in the
//!   speed states), its deflection (a state, or the deflection states of the loop it closes)
//!   and, with a mesh excitation, its phase and the phase's rate;
//! * a speed coordinate reads what the forces acting on it read (the generalised force
//!   `Tᵀτ`), and every coordinate of a block of several degrees of freedom reads what the
//!   whole block reads (the mass-matrix solve couples them; the mass matrix is constant);
//! * a deflection state reads its element's rate; a mesh phase the gear's (and housing's)
//!   speed states, nothing when its speed is imposed;
//! * a governor's torque, and its integral's rate, read the measured body's speed states,
//!   the integral and (with a derivative) the filter state; the torque acts on the driven
//!   body's speed coordinates, and the filter's rate reads the measured speeds and itself;
//! * a switching variant: a stuck element's torque is solved from the free accelerations of
//!   every block a clutch, brake, freewheel or lossy mesh touches, together, so each speed
//!   coordinate of those blocks reads the union of what all of them read (a superset for any
//!   one mode, exact for the mode that couples the most).
//!
//! A pattern may only over-approximate: an entry outside it is structurally zero, an entry in
//! it may be zero at a given state.

use std::collections::BTreeSet;

use proc_macro2::TokenStream;
use quote::quote;

use crate::derive::{SpringRole, State, SwitchRef, Variant};
use crate::model::Train;

/// The states each state equation reads (row by row, sorted).
pub fn pattern(train: &Train, v: &Variant) -> Vec<BTreeSet<usize>> {
    let n = v.states.len();
    let speeds_of = |w: &[(usize, crate::sym::Sym)]| -> BTreeSet<usize> {
        v.in_states(train, w).into_iter().map(|(s, _)| s).collect()
    };
    let phase_state = |e: usize| v.states.iter().position(|s| *s == State::Phase(e));
    let phase_reads = |e: usize| -> BTreeSet<usize> {
        let Some(x) = &v.elements[e].excitation else {
            return BTreeSet::new();
        };
        if x.imposed.is_some() {
            return BTreeSet::new();
        }
        let mut w = vec![(x.gear, crate::sym::Sym::one())];
        if let Some(h) = x.housing {
            w.push((h, crate::sym::Sym::Num(-1.0)));
        }
        speeds_of(&w)
    };
    // What each element's force reads.
    let element_reads: Vec<BTreeSet<usize>> = (0..v.elements.len())
        .map(|e| {
            let mut r = speeds_of(&v.elements[e].w);
            match v.roles.get(e).and_then(|r| r.as_ref()) {
                Some(SpringRole::State(s)) => {
                    r.insert(*s);
                }
                Some(SpringRole::Dependent(terms)) => r.extend(terms.iter().map(|(s, _)| *s)),
                None => {}
            }
            if let Some(s) = phase_state(e) {
                r.insert(s);
                r.extend(phase_reads(e));
            }
            r
        })
        .collect();
    let mut rows: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); n];
    // Generalised forces on the speed coordinates.
    for (e, el) in v.elements.iter().enumerate() {
        for (s, _) in v.in_states(train, &el.w) {
            rows[s].extend(element_reads[e].iter().copied());
        }
    }
    // Governors: what the controller reads, on the driven body and on its own states.
    for g in 0..train.governors.len() {
        let gov = &train.governors[g];
        let sensor = speeds_of(&[(gov.sensor, crate::sym::Sym::one())]);
        let own = |k: State| v.states.iter().position(|s| *s == k);
        let mut reads = sensor.clone();
        reads.extend(own(State::Integral(g)));
        reads.extend(own(State::Filter(g)));
        for (s, _) in v.in_states(train, &[(gov.body, crate::sym::Sym::one())]) {
            rows[s].extend(reads.iter().copied());
        }
        if let Some(i) = own(State::Integral(g)) {
            rows[i] = reads.clone();
        }
        if let Some(y) = own(State::Filter(g)) {
            rows[y] = sensor.clone();
            rows[y].insert(y);
        }
    }
    for (s, st) in v.states.iter().enumerate() {
        match *st {
            State::Speed { .. } | State::Integral(_) | State::Filter(_) => {}
            State::Deflection(e) => rows[s] = speeds_of(&v.elements[e].w),
            State::Phase(e) => rows[s] = phase_reads(e),
        }
    }
    // Blocks coupled by their mass matrix, and the blocks the switching elements couple.
    let block_states = |c: usize| -> Vec<usize> {
        (0..v.blocks[c].dof())
            .map(|k| v.speed_state(c, k))
            .collect()
    };
    let mut groups: Vec<Vec<usize>> = (0..v.blocks.len()).map(block_states).collect();
    let mut switched: BTreeSet<usize> = BTreeSet::new();
    for sref in &v.switches {
        match *sref {
            SwitchRef::Friction(k) => {
                for (b, _) in &train.switches[k].w {
                    switched.insert(v.block_of[*b]);
                }
            }
            SwitchRef::Lossy(i) => {
                switched.insert(v.lossy[i].block);
            }
            // A backlash contact is a force element of its phase: its rows are above.
            SwitchRef::Backlash(_) => {}
        }
    }
    if !switched.is_empty() {
        groups.retain(|g| {
            !g.iter().any(|s| match v.states[*s] {
                State::Speed { block, .. } => switched.contains(&block),
                _ => false,
            })
        });
        let joint: Vec<usize> = switched.iter().flat_map(|&c| block_states(c)).collect();
        // The switching elements' own slips are read by every coordinate they touch.
        let mut extra: BTreeSet<usize> = joint.iter().copied().collect();
        for sref in &v.switches {
            if let SwitchRef::Friction(k) = *sref {
                extra.extend(speeds_of(&train.switches[k].w));
            }
        }
        for &s in &joint {
            rows[s].extend(extra.iter().copied());
        }
        groups.push(joint);
    }
    for g in groups {
        if g.len() < 2 {
            continue;
        }
        let union: BTreeSet<usize> = g.iter().flat_map(|s| rows[*s].clone()).collect();
        for s in g {
            rows[s] = union.clone();
        }
    }
    rows
}

/// `const SPARSITY` for the variant's `Model` impl.
pub fn sparsity_const(train: &Train, v: &Variant) -> TokenStream {
    let krate = &train.krate;
    let rows = pattern(train, v);
    let mut start: Vec<u32> = Vec::with_capacity(rows.len() + 1);
    let mut cols: Vec<u32> = Vec::new();
    start.push(0);
    for r in &rows {
        cols.extend(r.iter().map(|&c| c as u32));
        start.push(cols.len() as u32);
    }
    quote! {
        const SPARSITY: ::core::option::Option<#krate::__private::Sparsity> =
            ::core::option::Option::Some(#krate::__private::Sparsity {
                row_start: &[#(#start),*],
                cols: &[#(#cols),*],
            });
    }
}
