//! The rules that look across a declaration, one function each, over what resolution and
//! the derivation recorded. Every error goes to the `Ctxt`, so all are reported at once.

use crate::ast::{self, Item};
use crate::ctxt::Ctxt;
use crate::derive::Problem;
use crate::model::{ParamKind, Train, TreatedKind};

/// Run every rule on the resolved train.
pub fn train(train: &Train, t: &ast::Train, cx: &Ctxt) {
    parameter_defaults(train, t, cx);
    expression_values(train, cx);
}

/// A parameter's default must satisfy what its strictest use needs: an inertia, radius or
/// stiffness positive, a damping non-negative.
///
/// `param j = -1.0; body a { inertia: j }` → "default of `j` must be positive: it is the
/// inertia of body `a`".
fn parameter_defaults(train: &Train, t: &ast::Train, cx: &Ctxt) {
    for p in &train.params {
        let bad = match p.need {
            ParamKind::Positive => p.default <= 0.0,
            ParamKind::NonNegative => p.default < 0.0,
            ParamKind::Free => false,
        };
        if !bad {
            continue;
        }
        let decl = t.items.iter().find_map(|it| match it {
            Item::Param(d) if d.name == p.name => Some(&d.default),
            _ => None,
        });
        let req = if p.need == ParamKind::Positive {
            "positive"
        } else {
            "non-negative"
        };
        if let Some(d) = decl {
            cx.error_spanned_by(
                d,
                format!(
                    "default of `{}` must be {req}: it is the {}",
                    p.name, p.role
                ),
            );
        }
    }
}

/// An element value written as an expression must satisfy its need at the defaults (a
/// planet radius `(r_r − r_s)/2` is positive only if the ring is larger than the sun).
fn expression_values(train: &Train, cx: &Ctxt) {
    for v in &train.values {
        if v.param.is_some() || v.need == ParamKind::Free {
            continue;
        }
        if let Some(s) = &v.samples {
            let bad = if v.need == ParamKind::Positive {
                s[0] <= 0.0
            } else {
                s[0] < 0.0
            };
            if bad {
                cx.error_at(
                    v.span,
                    format!("the {} is {} at the declared defaults", v.role, s[0]),
                );
            }
        }
    }
}

/// Report what the derivation found.
pub fn problems(problems: &[Problem], cx: &Ctxt) {
    for p in problems {
        match p {
            Problem::Locked { .. } => locked(p, cx),
            Problem::RigidSpring { .. } => rigid_spring(p, cx),
            Problem::StateList { span, message } => cx.error_at(*span, message),
            Problem::Undetermined { .. } => undetermined(p, cx),
            Problem::UnknownElement { name, span } => {
                cx.error_at(*span, format!("`{name}` is not a declared element"))
            }
            Problem::Lossy {
                variant,
                name,
                span,
                why,
            } => cx.error_at(
                *span,
                format!("lossy mesh `{name}` in variant `{variant}`: {why}"),
            ),
            Problem::NoTorque {
                variant,
                name,
                span,
            } => cx.error_at(
                *span,
                format!("`{name}` transmits no force of its own in variant `{variant}`: a rigid mesh is a constraint, eliminated with the block it joins (ask for the torque of a shaft, damper, friction law, compliant mesh, clutch, brake or freewheel)"),
            ),
        }
    }
}

/// A constraint that leaves a body unable to turn: a loop of rigid meshes whose ratio
/// product is not 1, or a gear set with two members held.
///
/// `mesh ab: a(r1) -> b(r2); mesh bc: b(r2) -> c(r3); mesh ca: c(r1) -> a(r3);` → "rigid
/// mesh `ca` closes a loop of rigid meshes whose ratio product is not 1".
fn locked(p: &Problem, cx: &Ctxt) {
    let Problem::Locked {
        variant,
        element,
        kind,
        span,
        body,
        loop_of_meshes,
    } = p
    else {
        return;
    };
    if *loop_of_meshes {
        cx.error_at(
            *span,
            format!("rigid mesh `{element}` closes a loop of rigid meshes whose ratio product is not 1: the train would be locked (variant `{variant}`)"),
        );
        return;
    }
    let what = if *kind == TreatedKind::Mesh {
        "rigid mesh"
    } else {
        kind.what()
    };
    cx.error_at(
        *span,
        format!("{what} `{element}` locks the train: with its constraints `{body}` cannot turn (variant `{variant}`); check which members are `ground` and the radii of any loop of gears"),
    );
}

/// A spring whose two ends move as one rigid block never deflects.
fn rigid_spring(p: &Problem, cx: &Ctxt) {
    let Problem::RigidSpring {
        variant,
        element,
        span,
    } = p
    else {
        return;
    };
    cx.error_at(
        *span,
        format!("in variant `{variant}`, both ends of `{element}` move as one rigid cluster, so its deflection is not a free coordinate"),
    );
}

/// An output that contains an angle the states do not determine.
///
/// `shaft s: a -> b { stiffness: k } output spin = angle(a);` → "output `spin` is not
/// determined by the states".
fn undetermined(p: &Problem, cx: &Ctxt) {
    let Problem::Undetermined {
        variant,
        output,
        span,
    } = p
    else {
        return;
    };
    cx.error_at(
        *span,
        format!("output `{output}` is not determined by the states of variant `{variant}`: it contains an absolute angle of a part of the train that no spring ties to ground (use differences of angles, i.e. deflections)"),
    );
}
