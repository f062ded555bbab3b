//! Spring networks (grammar.md, *What the macro derives*, **States**): every spring's
//! deflection is `d = W·φ` over the block coordinates; the states hold a basis of
//! independent deflections, as many as the rank of `W` (the springs a variant's state list
//! names, else greedily in declaration order), and every other spring's deflection is a
//! combination of them. Springs that form a tree (a chain, a train tied to ground once) are
//! all states, as before.

use proc_macro2::Span;

use super::{Problem, Variant};
use crate::linalg::Basis;
use crate::model::{StateRef, Train};

/// The springs' basis (member ids are element indices; columns the speed columns), the
/// springs whose deflections are states in their order, and the others as combinations.
pub(super) struct Springs {
    pub basis: Basis,
    pub order: Vec<usize>,
    pub dependent: Vec<(usize, crate::linalg::Row)>,
}

pub(super) fn derive(
    train: &Train,
    envs: &[Vec<f64>],
    v: &Variant,
    states_decl: Option<&(Span, Vec<StateRef>)>,
    missing_speeds: &[(usize, usize)],
) -> Result<Springs, Vec<Problem>> {
    let vname = v.name.clone();
    let mut problems = Vec::new();
    let rows: Vec<Option<crate::linalg::Row>> = v
        .elements
        .iter()
        .map(|e| e.is_spring().then(|| v.in_states_coef(train, envs, &e.w)))
        .collect();
    for (e, r) in v.elements.iter().zip(&rows) {
        if r.as_ref().is_some_and(|r| r.is_empty()) {
            problems.push(Problem::RigidSpring {
                variant: vname.clone(),
                element: e.name.clone(),
                span: e.span,
            });
        }
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    let mut basis = Basis::new();
    let mut order: Vec<usize> = Vec::new();
    let mut listed_span = None;
    if let Some((kw, refs)) = states_decl {
        listed_span = Some(*kw);
        for r in refs {
            let StateRef::Deflection(id) = r else {
                continue;
            };
            let n = id.to_string();
            match v.elements.iter().position(|e| e.name == n) {
                Some(i) if v.elements[i].is_spring() => {
                    if order.contains(&i) {
                        problems.push(Problem::StateList {
                            span: id.span(),
                            message: format!("`deflection({n})` is listed twice"),
                        });
                        continue;
                    }
                    let row = rows[i].clone().unwrap_or_default();
                    if basis.insert(i, &row).is_err() {
                        problems.push(Problem::StateList {
                            span: id.span(),
                            message: format!(
                                "`deflection({n})` is determined by the deflections listed before it in variant `{vname}` (its spring closes a loop): list independent springs only"
                            ),
                        });
                        continue;
                    }
                    order.push(i);
                }
                Some(_) => problems.push(Problem::StateList {
                    span: id.span(),
                    message: format!("`{n}` has no spring, so no deflection state"),
                }),
                None if train.treated.iter().any(|t| t.name == n.as_str())
                    || train.directions.iter().any(|d| d.name == n) =>
                {
                    problems.push(Problem::StateList {
                        span: id.span(),
                        message: format!(
                            "mesh `{n}` is rigid in variant `{vname}`: it has no deflection state"
                        ),
                    })
                }
                None => problems.push(Problem::StateList {
                    span: id.span(),
                    message: format!("`{n}` is not a declared shaft or mesh"),
                }),
            }
        }
    }
    // The rest in declaration order: independent ones are states (missing from a list),
    // dependent ones combinations.
    let mut missing_deflections = Vec::new();
    let mut dependent = Vec::new();
    for (i, r) in rows.iter().enumerate() {
        let Some(r) = r else { continue };
        if order.contains(&i) {
            continue;
        }
        match basis.insert(i, r) {
            Ok(()) => {
                if listed_span.is_some() {
                    missing_deflections.push(i);
                }
                order.push(i);
            }
            Err(combo) => dependent.push((i, combo)),
        }
    }
    if let Some(kw) = listed_span
        && (!missing_speeds.is_empty() || !missing_deflections.is_empty())
    {
        let mut missing: Vec<String> = missing_speeds
            .iter()
            .map(|&(block, _)| {
                let names: Vec<String> = v.blocks[block]
                    .members
                    .iter()
                    .map(|&b| train.body_name(b))
                    .collect();
                if names.len() == 1 {
                    format!("a speed of `{}`", names[0])
                } else {
                    format!("a speed of the cluster {{{}}}", names.join(", "))
                }
            })
            .collect();
        missing.extend(
            missing_deflections
                .iter()
                .map(|&i| format!("deflection({})", v.elements[i].name)),
        );
        // An entry rejected above took the place of a missing state: one mistake, so the
        // missing states join its message rather than make a second error.
        match problems.first_mut() {
            Some(Problem::StateList { message, .. }) => {
                message.push_str(&format!("; missing from the list: {}", missing.join(", ")));
            }
            _ => problems.push(Problem::StateList {
                span: kw,
                message: format!(
                    "the states of variant `{vname}` must list every state once; missing: {}",
                    missing.join(", ")
                ),
            }),
        }
    }
    if !problems.is_empty() {
        return Err(problems);
    }
    Ok(Springs {
        basis,
        order,
        dependent,
    })
}
