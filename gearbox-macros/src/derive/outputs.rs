//! Outputs in the states. Speeds are combinations of the block coordinates; a combination of
//! angles is determined iff its row over the block coordinates lies in the row space of the
//! springs' deflections (see `springs.rs`), and is then that combination of the deflection
//! states (reduced against the springs' basis: linear in a chain's length).

use super::springs::Springs;
use super::{ForceRef, OutputExpr, Problem, SpringRole, Variant};
use crate::linalg::{Coef, Row, axpy};
use crate::model::{Target, Train};
use crate::sym::Sym;

/// Symbol of state `i` (code `__x{i}`, text `q{i+1}`).
pub fn state_sym(i: usize) -> Sym {
    Sym::name(format!("__x{i}"), format!("q{}", i + 1))
}

pub(super) fn derive(
    train: &Train,
    envs: &[Vec<f64>],
    v: &Variant,
    springs: &Springs,
) -> Result<Vec<OutputExpr>, Vec<Problem>> {
    let mut outs = Vec::new();
    let mut problems = Vec::new();
    for o in &train.outputs {
        if let [(coef, Target::Torque(name, span))] = o.terms.as_slice() {
            let of = match v.elements.iter().position(|e| e.name == *name) {
                Some(i) => Some(ForceRef::Element(i)),
                None => train
                    .switches
                    .iter()
                    .position(|s| s.name == *name)
                    .map(ForceRef::Switch)
                    .or_else(|| {
                        train
                            .governors
                            .iter()
                            .position(|g| g.name == *name)
                            .map(ForceRef::Governor)
                    }),
            };
            match of {
                Some(of) => outs.push(OutputExpr::Torque {
                    coef: coef.clone(),
                    of,
                }),
                None if train.directions.iter().any(|d| d.name == *name)
                    || train.treated.iter().any(|t| t.name == name.as_str()) =>
                {
                    problems.push(Problem::NoTorque {
                        variant: v.name.clone(),
                        name: name.clone(),
                        span: *span,
                    })
                }
                None => problems.push(Problem::UnknownElement {
                    name: name.clone(),
                    span: *span,
                }),
            }
            continue;
        }
        // The output over the states (speeds and deflections), and its angles over the
        // block coordinates (the speed-state columns), still to be reduced.
        let mut lin = Row::new();
        let mut angles = Row::new();
        for (coef, target) in &o.terms {
            let k = Coef::of(coef.clone(), envs);
            match target {
                Target::Speed(b) => {
                    let w = [(*b, coef.clone())];
                    // Speed columns to speed states.
                    let row: Row = v
                        .in_states_coef(train, envs, &w)
                        .into_iter()
                        .map(|(c, k)| {
                            let (block, coord) = v.speeds[c];
                            (v.speed_state(block, coord), k)
                        })
                        .collect();
                    axpy(&mut lin, &Coef::one(), &row);
                }
                Target::Angle(b) => {
                    let w = [(*b, coef.clone())];
                    axpy(
                        &mut angles,
                        &Coef::one(),
                        &v.in_states_coef(train, envs, &w),
                    );
                }
                Target::Torque(..) => {}
                Target::Deflection(name, span) => {
                    match v.elements.iter().position(|e| e.name == *name) {
                        Some(i) if v.elements[i].is_spring() => match &v.roles[i] {
                            Some(SpringRole::State(s)) => {
                                axpy(&mut lin, &k, &Row::from([(*s, Coef::one())]));
                            }
                            Some(SpringRole::Dependent(terms)) => {
                                let r: Row = terms.iter().cloned().collect();
                                axpy(&mut lin, &k, &r);
                            }
                            None => {}
                        },
                        _ => match train.directions.iter().find(|d| d.name == *name) {
                            // Not a state here (a damper, a rigid mesh): its angles.
                            Some(d) => {
                                let w: Vec<(usize, Sym)> =
                                    d.w.iter()
                                        .map(|(b, c)| (*b, Sym::mul2(coef.clone(), c.clone())))
                                        .collect();
                                axpy(
                                    &mut angles,
                                    &Coef::one(),
                                    &v.in_states_coef(train, envs, &w),
                                );
                            }
                            None => {
                                problems.push(Problem::UnknownElement {
                                    name: name.clone(),
                                    span: *span,
                                });
                                continue;
                            }
                        },
                    }
                }
            }
        }
        if !angles.is_empty() {
            let red = springs.basis.reduce(&angles);
            if !red.rest.is_empty() {
                problems.push(Problem::Undetermined {
                    variant: v.name.clone(),
                    output: o.name.to_string(),
                    span: o.span,
                });
                continue;
            }
            for (m, c) in red.combo {
                if let Some(SpringRole::State(s)) = &v.roles[m] {
                    axpy(&mut lin, &c, &Row::from([(*s, Coef::one())]));
                }
            }
        }
        let terms: Vec<Sym> = lin
            .into_iter()
            .filter(|(_, k)| !k.is_zero())
            .map(|(s, k)| Sym::mul2(k.sym, state_sym(s)))
            .collect();
        outs.push(OutputExpr::Linear(Sym::sum(terms)));
    }
    if problems.is_empty() {
        Ok(outs)
    } else {
        Err(problems)
    }
}
