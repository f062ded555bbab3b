//! An element's properties and treatments looked up by name: unknown and duplicate ones
//! reported, and a near miss (`stifness`, `complaint`) read as meant after its "did you
//! mean", so that the element is not also reported as missing it.

use std::collections::HashMap;

use crate::ast;
use crate::ctxt::Ctxt;
use crate::suggest;

/// Look up `key` among an element's fields; report unknown and duplicate keys.
pub(crate) fn fields<'f>(
    cx: &Ctxt,
    f: &'f [ast::Field],
    allowed: &[&str],
    what: &str,
) -> HashMap<String, &'f ast::Field> {
    let mut out = HashMap::new();
    for field in f {
        let k = field.key.to_string();
        if !allowed.contains(&k.as_str()) {
            let meant =
                suggest::closest(&k, allowed).filter(|m| !f.iter().any(|other| other.key == m));
            let hint = meant
                .map(|m| format!("; did you mean `{m}`?"))
                .unwrap_or_default();
            cx.error_spanned_by(
                &field.key,
                format!(
                    "`{k}` is not a property of {what} (expected {}){hint}",
                    allowed
                        .iter()
                        .map(|a| format!("`{a}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            );
            // Read as meant, so the element is not also reported as missing it.
            if let Some(m) = meant {
                out.entry(m.to_string()).or_insert(field);
            }
        } else if out.insert(k.clone(), field).is_some() {
            cx.error_spanned_by(&field.key, format!("`{k}` is given twice"));
        }
    }
    out
}

/// The name of a treatment of a mesh or gear set among the `known` ones; an unknown one is
/// reported, and a near miss (`complaint`) read as meant so that its variant still exists.
pub(crate) fn treatment_name(
    cx: &Ctxt,
    t: &ast::Treatment,
    known: &[&str],
    what: &str,
    expected: &str,
) -> Option<String> {
    let k = t.kind.to_string();
    if known.contains(&k.as_str()) {
        return Some(k);
    }
    let meant = suggest::closest(&k, known);
    let hint = meant
        .map(|m| format!("; did you mean `{m}`?"))
        .unwrap_or_default();
    cx.error_spanned_by(
        &t.kind,
        format!("unknown {what} treatment `{k}` (expected {expected}){hint}"),
    );
    meant.map(str::to_string)
}
