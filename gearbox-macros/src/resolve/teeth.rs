//! Tooth counts of a mesh or a planetary set (`teeth: ZA -> ZB`): two values, whole numbers
//! in the ratio of the pitch radii at the declared defaults, recorded as a [`Toothed`]
//! contact whose mesh frequency the analyses read.

use syn::Expr;

use super::{Names, value};
use crate::ctxt::Ctxt;
use crate::model::{ParamKind, Toothed, Train};

/// Relative tolerance of the ratio check: the pitch radii of standard gears are m·z/2
/// exactly; a larger difference is a mistake in one of the four numbers.
const RATIO_TOL: f64 = 1e-6;

/// The tooth counts written `teeth: ZA -> ZB`, checked against the radii values `ra`, `rb`
/// (`names`: what the two gears are called in messages). `None` after reporting a mistake.
pub(super) fn teeth(
    train: &mut Train,
    names: &Names,
    cx: &Ctxt,
    e: &Expr,
    owner: &str,
    gears: (&str, &str),
    radii: (usize, usize),
) -> Option<(usize, usize)> {
    let Expr::Tuple(t) = e else {
        cx.error_spanned_by(
            e,
            format!(
                "write `teeth: Z_{} -> Z_{}`, the tooth counts of both gears of {owner}",
                gears.0, gears.1
            ),
        );
        return None;
    };
    let parts: Vec<&Expr> = t.elems.iter().collect();
    let [za, zb] = parts.as_slice() else {
        cx.error_spanned_by(e, format!("write `teeth: Z_{} -> Z_{}`", gears.0, gears.1));
        return None;
    };
    let va = value(
        train,
        names,
        cx,
        za,
        ParamKind::Positive,
        format!("tooth count of `{}` in {owner}", gears.0),
    );
    let vb = value(
        train,
        names,
        cx,
        zb,
        ParamKind::Positive,
        format!("tooth count of `{}` in {owner}", gears.1),
    );
    let at_defaults = |v: usize| train.values[v].samples.as_ref().map(|s| s[0]);
    let mut ok = true;
    for (v, ex) in [(va, *za), (vb, *zb)] {
        match at_defaults(v) {
            None => {
                cx.error_spanned_by(ex, "a tooth count must be an arithmetic expression of parameters and numbers: the macro checks it against the radii");
                ok = false;
            }
            Some(z) if z > 0.0 && (z - z.round()).abs() > 1e-9 => {
                cx.error_spanned_by(
                    ex,
                    format!(
                        "a tooth count is a whole number; this one is {z} at the declared defaults"
                    ),
                );
                ok = false;
            }
            _ => {}
        }
    }
    if !ok {
        return None;
    }
    let (Some(a), Some(b), Some(ra), Some(rb)) = (
        at_defaults(va),
        at_defaults(vb),
        at_defaults(radii.0),
        at_defaults(radii.1),
    ) else {
        return None;
    };
    if a > 0.0 && b > 0.0 && ra > 0.0 && rb > 0.0 {
        let (zr, rr) = (a / b, ra / rb);
        if (zr - rr).abs() > RATIO_TOL * rr {
            cx.error_spanned_by(
                e,
                format!(
                    "the tooth counts of {owner} are in the ratio {a}/{b} = {zr}, its pitch radii in the ratio {rr} (at the declared defaults): gears that mesh have the same module, so z_{} / z_{} = r_{} / r_{}",
                    gears.0, gears.1, gears.0, gears.1
                ),
            );
            return None;
        }
    }
    Some((va, vb))
}

/// Record a toothed contact.
pub(super) fn record(train: &mut Train, t: Toothed) {
    train.toothed.push(t);
}
