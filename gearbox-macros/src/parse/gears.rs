//! Meshes and gear sets: a block of properties (`teeth: ZA -> ZB`, `sun: S(RS)`, …) and
//! treatments (`rigid`, `compliant { … }`), in any order, separated by commas.

use proc_macro2::Span;
use syn::ext::IdentExt;
use syn::parse::ParseStream;
use syn::punctuated::Punctuated;
use syn::{Expr, Ident, Token, braced, parenthesized};

use super::recover::{self, Slips};
use super::{Head, ITEM_KEYWORDS, closed, fields, name_colon, opt_semi};
use crate::ast::*;
use crate::suggest;

/// `mesh NAME: A(RA) -> B(RB) [external | internal] [on HOUSING] { … }` or `…;`.
pub(super) fn parse_mesh(head: &Head, input: ParseStream, slips: &Slips) -> syn::Result<Mesh> {
    let name: Ident = input.parse()?;
    name_colon(input, slips, "mesh", &name)?;
    let a: Ident = input.call(Ident::parse_any)?;
    let group;
    parenthesized!(group in input);
    let ra: Expr = group.parse()?;
    closed(&group, "the radius")?;
    let sep = recover::arrow(input)?;
    let b: Ident = input.call(Ident::parse_any)?;
    let group;
    parenthesized!(group in input);
    let rb: Expr = group.parse()?;
    closed(&group, "the radius")?;
    let gear = |g: &Ident, r: &Expr| recover::short(r).map(|r| format!("{g}({r})"));
    let (ga, gb) = (gear(&a, &ra), gear(&b, &rb));
    let write = ga
        .as_ref()
        .zip(gb)
        .map(|(ga, gb)| format!("mesh {name}: {ga} -> {gb}"));
    sep.report(slips, "->", ga.as_deref().unwrap_or(&a.to_string()), write);
    let sign = mesh_word(input, slips, &["external", "internal"])?;
    let carrier = if mesh_word(input, slips, &["on"])?.is_some() {
        Some(input.call(Ident::parse_any)?)
    } else {
        None
    };
    let mut treatments = Vec::new();
    let mut fields = Vec::new();
    if input.peek(syn::token::Brace) {
        let content;
        braced!(content in input);
        while !content.is_empty() {
            let start = content.cursor();
            if property_follows(&content) {
                fields.push(parse_property(&content, slips)?);
            } else {
                treatments.push(parse_treatment(&content, slips)?);
            }
            if !recover::comma(&content, slips, start, true)? {
                break;
            }
        }
        opt_semi(input)?;
    } else {
        recover::semi(input, slips, head.start)?;
    }
    Ok(Mesh {
        kw: head.span,
        name,
        a,
        ra,
        b,
        rb,
        sign,
        carrier,
        fields,
        treatments,
    })
}

/// One of the `words` that may follow a mesh's gears (`external`, `internal`, `on`), if
/// next; a near miss (`extrenal`) is a slip read as meant. Anything else but a block or
/// `;` is an error that lists what may follow.
fn mesh_word(input: ParseStream, slips: &Slips, words: &[&str]) -> syn::Result<Option<Ident>> {
    const FOLLOW: [&str; 3] = ["external", "internal", "on"];
    let Ok(word) = input.fork().call(Ident::parse_any) else {
        return Ok(None);
    };
    let s = word.to_string();
    let meant = if FOLLOW.contains(&s.as_str()) {
        s.as_str()
    } else if ITEM_KEYWORDS.contains(&s.as_str()) || suggest::closest(&s, &ITEM_KEYWORDS).is_some()
    {
        // The next item, after a missing `;` (reported by the caller).
        return Ok(None);
    } else if let Some(m) = suggest::closest(&s, &FOLLOW) {
        m
    } else {
        return Err(syn::Error::new(
            word.span(),
            "expected `external`, `internal`, `on HOUSING`, `{ … }` or `;` after the gears",
        ));
    };
    if !words.contains(&meant) {
        return Ok(None);
    }
    input.call(Ident::parse_any)?;
    if meant != s {
        slips.at(
            word.span(),
            format!("expected `external`, `internal` or `on HOUSING` after the gears; did you mean `{meant}`?"),
        );
    }
    Ok(Some(Ident::new(meant, word.span())))
}

/// Whether a property `key: value` of a mesh or gear set follows (else a treatment); `key =
/// value` counts, a slip the property reports.
fn property_follows(content: ParseStream) -> bool {
    content.peek(Ident)
        && ((content.peek2(Token![:]) && !content.peek2(Token![::]))
            || (content.peek2(Token![=])
                && !content.peek2(Token![==])
                && !content.peek2(Token![=>])))
}

/// A property `key: value` of a mesh or gear set; `teeth: ZA -> ZB` (the tooth counts of
/// the two gears, in the order the mesh or set names them) is kept as the tuple `(ZA, ZB)`.
fn parse_property(content: ParseStream, slips: &Slips) -> syn::Result<Field> {
    let key: Ident = content.parse()?;
    let sep = recover::colon(content, &key)?;
    let value: Expr = if key == "teeth" {
        // `ZA -> ZB`: the expression parser would read `ZA -` as a subtraction.
        let first: proc_macro2::TokenStream = content.step(|cursor| {
            let mut rest = *cursor;
            let mut out = proc_macro2::TokenStream::new();
            while let Some((tt, next)) = rest.token_tree() {
                if let proc_macro2::TokenTree::Punct(p) = &tt
                    && p.as_char() == '-'
                    && p.spacing() == proc_macro2::Spacing::Joint
                    && matches!(next.punct(), Some((q, _)) if q.as_char() == '>')
                {
                    return Ok((out, rest));
                }
                if let proc_macro2::TokenTree::Punct(p) = &tt
                    && p.as_char() == ','
                {
                    return Ok((out, rest));
                }
                out.extend([tt]);
                rest = next;
            }
            Ok((out, rest))
        })?;
        syn::parse2(first)?
    } else {
        content.parse()?
    };
    let value = if key == "teeth" && content.peek(Token![->]) {
        let arrow = content.parse::<Token![->]>()?;
        let second: Expr = content.parse()?;
        let mut elems = Punctuated::new();
        elems.push_value(value);
        elems.push_punct(Token![,](arrow.spans[0]));
        elems.push_value(second);
        Expr::Tuple(syn::ExprTuple {
            attrs: Vec::new(),
            paren_token: syn::token::Paren(arrow.spans[0]),
            elems,
        })
    } else {
        value
    };
    let write = match &value {
        Expr::Tuple(t) if key == "teeth" => {
            let z: Vec<Option<String>> = t.elems.iter().map(recover::short).collect();
            match z.as_slice() {
                [Some(za), Some(zb)] => Some(format!("teeth: {za} -> {zb}")),
                _ => None,
            }
        }
        v => recover::short(v).map(|v| format!("{key}: {v}")),
    };
    sep.report(slips, ":", &key.to_string(), write);
    Ok(Field {
        key,
        value,
        shared: None,
    })
}

/// A treatment: its name, then its properties in braces if it has any.
fn parse_treatment(input: ParseStream, slips: &Slips) -> syn::Result<Treatment> {
    let kind: Ident = input.parse()?;
    let fields = if input.peek(syn::token::Brace) {
        Some(fields(input, slips)?)
    } else {
        None
    };
    Ok(Treatment { kind, fields })
}

/// `planetary NAME { … }` / `differential NAME { … }`: entries separated by commas, each a
/// property `key: value` or a treatment `name [{ properties }]`.
pub(super) fn parse_set(
    kind: SetKind,
    kw: Span,
    input: ParseStream,
    slips: &Slips,
) -> syn::Result<GearSet> {
    let name: Ident = input.parse()?;
    let content;
    let brace = braced!(content in input).span.join();
    let mut fields = Vec::new();
    let mut treatments = Vec::new();
    while !content.is_empty() {
        let start = content.cursor();
        if property_follows(&content) {
            fields.push(parse_property(&content, slips)?);
        } else {
            treatments.push(parse_treatment(&content, slips)?);
        }
        if !recover::comma(&content, slips, start, true)? {
            break;
        }
    }
    opt_semi(input)?;
    Ok(GearSet {
        kind,
        kw,
        name,
        brace,
        fields,
        treatments,
    })
}
