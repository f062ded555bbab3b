//! Gear sets: a planetary set (sun, ring, carrier and N identical planets, `planetary.rs`)
//! and a bevel differential (case and two side gears, `differential.rs`), each with its
//! treatments; here, what both read of their members.

mod differential;
mod planetary;

pub(super) use differential::differential;
pub(super) use planetary::planetary;

use syn::{Expr, Ident};

use super::{Names, body_or_ground};
use crate::ast;
use crate::ctxt::Ctxt;

/// A gear-set member written `BODY(RADIUS)`: the body (or `ground`) and the radius expression.
fn member_with_radius<'e>(
    names: &Names,
    cx: &Ctxt,
    f: &'e ast::Field,
) -> Option<(Option<usize>, &'e Expr, Ident)> {
    let Expr::Call(c) = &f.value else {
        cx.error_spanned_by(
            &f.value,
            format!(
                "write `{}: BODY(RADIUS)`, the member and its pitch radius",
                f.key
            ),
        );
        return None;
    };
    let args: Vec<&'e Expr> = c.args.iter().collect();
    let (Expr::Path(p), [r]) = (&*c.func, args.as_slice()) else {
        cx.error_spanned_by(
            &f.value,
            format!(
                "write `{}: BODY(RADIUS)`, the member and its pitch radius",
                f.key
            ),
        );
        return None;
    };
    let id = p.path.get_ident()?.clone();
    let b = body_or_ground(names, cx, &id, true, "a gear set member")?;
    Some((b, *r, id))
}

/// A gear-set member written `BODY` (or `ground`).
fn member(names: &Names, cx: &Ctxt, f: &ast::Field) -> Option<(Option<usize>, Ident)> {
    let Expr::Path(p) = &f.value else {
        cx.error_spanned_by(
            &f.value,
            format!("write `{}: BODY` (a declared body or `ground`)", f.key),
        );
        return None;
    };
    let Some(id) = p.path.get_ident() else {
        cx.error_spanned_by(
            &f.value,
            format!("write `{}: BODY` (a declared body or `ground`)", f.key),
        );
        return None;
    };
    Some((
        body_or_ground(names, cx, id, true, "a gear set member")?,
        id.clone(),
    ))
}

/// Report a body used for two members of one set.
fn distinct_members(cx: &Ctxt, set: &Ident, members: &[(Option<usize>, &Ident)]) -> bool {
    let mut ok = true;
    for (i, (b, id)) in members.iter().enumerate() {
        if b.is_some() && members[..i].iter().any(|(c, _)| c == b) {
            cx.error_spanned_by(
                id,
                format!("`{id}` is used twice in `{set}`: each member of a gear set is its own body (only `ground` may appear more than once)"),
            );
            ok = false;
        }
    }
    ok
}

/// An integer literal field (`planets: 3`).
fn count(cx: &Ctxt, f: &ast::Field, max: usize) -> Option<usize> {
    let mut e = &f.value;
    while let Expr::Group(g) = e {
        e = &g.expr;
    }
    let n = match e {
        Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Int(i),
            ..
        }) => i.base10_parse::<usize>().ok(),
        _ => None,
    };
    match n {
        Some(n) if (1..=max).contains(&n) => Some(n),
        _ => {
            cx.error_spanned_by(
                &f.value,
                format!("the number of planets must be an integer literal from 1 to {max}: the macro generates one body per planet"),
            );
            None
        }
    }
}

/// A required field, or an error at the set's braces.
fn required<'f>(
    cx: &Ctxt,
    f: &std::collections::HashMap<String, &'f ast::Field>,
    s: &ast::GearSet,
    key: &str,
    how: &str,
) -> Option<&'f ast::Field> {
    let got = f.get(key).copied();
    if got.is_none() {
        cx.error_at(
            s.brace,
            format!(
                "{} `{}` has no `{key}`: write `{key}: {how}`",
                what(s),
                s.name
            ),
        );
    }
    got
}

fn what(s: &ast::GearSet) -> &'static str {
    match s.kind {
        ast::SetKind::Planetary => "planetary set",
        ast::SetKind::Differential => "differential",
    }
}
