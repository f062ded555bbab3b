//! The parser of `gear_train!`: tokens into the typed view of `ast.rs`, spans kept.

use proc_macro2::{TokenStream, TokenTree};
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{
    Attribute, Expr, ExprClosure, Ident, Token, Visibility, braced, bracketed, parenthesized,
};

use crate::ast::*;

fn docs_of(attrs: &[Attribute]) -> syn::Result<Vec<String>> {
    let mut docs = Vec::new();
    for a in attrs {
        if a.path().is_ident("doc")
            && let syn::Meta::NameValue(nv) = &a.meta
            && let Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) = &nv.value
        {
            docs.push(s.value().trim().to_string());
            continue;
        }
        return Err(syn::Error::new_spanned(
            a,
            "only doc comments are allowed here",
        ));
    }
    Ok(docs)
}

impl Parse for Input {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut krate = TokenStream::new();
        while !input.peek(Token![;]) {
            let tt: TokenTree = input.parse()?;
            krate.extend([tt]);
        }
        input.parse::<Token![;]>()?;
        let train = input.parse()?;
        Ok(Input { krate, train })
    }
}

impl Parse for Train {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = input.call(Attribute::parse_outer)?;
        let docs = docs_of(&attrs)?;
        let vis: Visibility = input.parse()?;
        let lookahead = input.lookahead1();
        if !lookahead.peek(kw::train) {
            return Err(lookahead.error());
        }
        input.parse::<kw::train>()?;
        let name: Ident = input.parse()?;
        let content;
        braced!(content in input);
        let mut items = Vec::new();
        let mut errors = Vec::new();
        while !content.is_empty() {
            match content.parse::<Item>() {
                Ok(item) => items.push(item),
                Err(e) => {
                    errors.push(e);
                    skip_statement(&content);
                }
            }
        }
        if !input.is_empty() {
            return Err(input.error("unexpected tokens after the train's `{ … }`"));
        }
        Ok(Train {
            docs,
            vis,
            name,
            items,
            errors,
        })
    }
}

/// Error recovery: skip to just after the next top-level `;` or brace group.
fn skip_statement(input: ParseStream) {
    let _ = input.step(|cursor| {
        let mut rest = *cursor;
        while let Some((tt, next)) = rest.token_tree() {
            rest = next;
            match &tt {
                TokenTree::Punct(p) if p.as_char() == ';' => return Ok(((), rest)),
                TokenTree::Group(g) if g.delimiter() == proc_macro2::Delimiter::Brace => {
                    // A braced group ends a statement unless a `;` follows.
                    if let Some((TokenTree::Punct(p), after)) = rest.token_tree()
                        && p.as_char() == ';'
                    {
                        return Ok(((), after));
                    }
                    return Ok(((), rest));
                }
                _ => {}
            }
        }
        Ok(((), rest))
    });
}

impl Parse for Fields {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let content;
        let brace = braced!(content in input);
        let mut fields = Vec::new();
        while !content.is_empty() {
            // `static` (a clutch's capacity) is a Rust keyword: keys are any identifier.
            let key: Ident = content.call(syn::ext::IdentExt::parse_any)?;
            content.parse::<Token![:]>()?;
            let value: Expr = content.parse()?;
            fields.push(Field {
                key,
                value,
                shared: None,
            });
            if content.is_empty() {
                break;
            }
            content.parse::<Token![,]>()?;
        }
        Ok(Fields {
            brace: brace.span.join(),
            fields,
        })
    }
}

fn opt_semi(input: ParseStream) -> syn::Result<()> {
    if input.peek(Token![;]) {
        input.parse::<Token![;]>()?;
    }
    Ok(())
}

/// `[NAME:] a -> b`, where the name is present when a `:` follows the first ident.
fn parse_ends(input: ParseStream) -> syn::Result<(Option<Ident>, Ident, Option<Ident>)> {
    let first: Ident = input.call(syn::ext::IdentExt::parse_any)?;
    let (name, a) = if input.peek(Token![:]) && !input.peek(Token![::]) {
        input.parse::<Token![:]>()?;
        (Some(first), input.call(syn::ext::IdentExt::parse_any)?)
    } else {
        (None, first)
    };
    let b = if input.peek(Token![->]) {
        input.parse::<Token![->]>()?;
        Some(input.call(syn::ext::IdentExt::parse_any)?)
    } else {
        None
    };
    Ok((name, a, b))
}

impl Parse for Item {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = input.call(Attribute::parse_outer)?;
        let docs = docs_of(&attrs)?;
        let lookahead = input.lookahead1();
        if lookahead.peek(kw::chain) {
            let _ = docs;
            return parse_chain(input).map(Item::Chain);
        }
        if lookahead.peek(kw::planetary) || lookahead.peek(kw::differential) {
            return parse_set(input).map(Item::Set);
        }
        if lookahead.peek(kw::clutch) || lookahead.peek(kw::brake) || lookahead.peek(kw::freewheel)
        {
            return parse_switch(input).map(Item::Switch);
        }
        if lookahead.peek(kw::param) {
            input.parse::<kw::param>()?;
            let name: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            let default: Expr = input.parse()?;
            input.parse::<Token![;]>()?;
            Ok(Item::Param(Param {
                docs,
                name,
                default,
            }))
        } else if lookahead.peek(kw::input) {
            input.parse::<kw::input>()?;
            let name: Ident = input.parse()?;
            input.parse::<Token![;]>()?;
            let _ = docs;
            Ok(Item::Input(InputDecl { name }))
        } else if lookahead.peek(kw::body) {
            input.parse::<kw::body>()?;
            let name: Ident = input.parse()?;
            let fields: Fields = input.parse()?;
            opt_semi(input)?;
            let _ = docs;
            Ok(Item::Body(Body { name, fields }))
        } else if lookahead.peek(kw::shaft) || lookahead.peek(kw::damper) {
            let (kind, kw) = if input.peek(kw::shaft) {
                (LinkKind::Shaft, input.parse::<kw::shaft>()?.span)
            } else {
                (LinkKind::Damper, input.parse::<kw::damper>()?.span)
            };
            let (name, a, b) = parse_ends(input)?;
            let Some(b) = b else {
                return Err(input.error("expected `-> BODY` (or `-> ground`)"));
            };
            let fields: Fields = input.parse()?;
            opt_semi(input)?;
            Ok(Item::Link(Link {
                kind,
                kw,
                name,
                a,
                b,
                fields,
            }))
        } else if lookahead.peek(kw::mesh) {
            let kw = input.parse::<kw::mesh>()?.span;
            let name: Ident = input.parse()?;
            input.parse::<Token![:]>()?;
            let a: Ident = input.call(syn::ext::IdentExt::parse_any)?;
            let ra;
            parenthesized!(ra in input);
            let ra: Expr = ra.parse()?;
            input.parse::<Token![->]>()?;
            let b: Ident = input.call(syn::ext::IdentExt::parse_any)?;
            let rb;
            parenthesized!(rb in input);
            let rb: Expr = rb.parse()?;
            let sign = if input.peek(kw::external) || input.peek(kw::internal) {
                Some(input.parse::<Ident>()?)
            } else {
                None
            };
            let carrier = if input.peek(kw::on) {
                input.parse::<kw::on>()?;
                Some(input.call(syn::ext::IdentExt::parse_any)?)
            } else {
                None
            };
            let mut treatments = Vec::new();
            let mut fields = Vec::new();
            if input.peek(syn::token::Brace) {
                let content;
                braced!(content in input);
                while !content.is_empty() {
                    if content.peek(Ident) && content.peek2(Token![:]) && !content.peek2(Token![::])
                    {
                        fields.push(parse_property(&content)?);
                    } else {
                        treatments.push(parse_treatment(&content)?);
                    }
                    if content.is_empty() {
                        break;
                    }
                    content.parse::<Token![,]>()?;
                }
                opt_semi(input)?;
            } else {
                input.parse::<Token![;]>()?;
            }
            Ok(Item::Mesh(Mesh {
                kw,
                name,
                a,
                ra,
                b,
                rb,
                sign,
                carrier,
                fields,
                treatments,
            }))
        } else if lookahead.peek(kw::friction) {
            let kw = input.parse::<kw::friction>()?.span;
            let (name, a, b) = parse_ends(input)?;
            input.parse::<Token![=]>()?;
            let law: ExprClosure = input.parse()?;
            input.parse::<Token![;]>()?;
            Ok(Item::Friction(Friction {
                kw,
                name,
                a,
                b,
                law,
            }))
        } else if lookahead.peek(kw::torque) {
            input.parse::<kw::torque>()?;
            let inp: Ident = input.parse()?;
            input.parse::<Token![->]>()?;
            let body: Ident = input.call(syn::ext::IdentExt::parse_any)?;
            input.parse::<Token![;]>()?;
            Ok(Item::Torque(Torque { input: inp, body }))
        } else if lookahead.peek(kw::output) {
            input.parse::<kw::output>()?;
            let name: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            let expr: Expr = input.parse()?;
            input.parse::<Token![;]>()?;
            let _ = docs;
            Ok(Item::Output(Output { name, expr }))
        } else if lookahead.peek(kw::variant) {
            input.parse::<kw::variant>()?;
            let name: Ident = input.parse()?;
            let content;
            braced!(content in input);
            let mut states = None;
            while !content.is_empty() {
                let la = content.lookahead1();
                if la.peek(kw::states) {
                    let kw = content.parse::<kw::states>()?.span;
                    let list;
                    bracketed!(list in content);
                    let refs: Punctuated<StateRef, Token![,]> =
                        list.parse_terminated(StateRef::parse, Token![,])?;
                    if states.is_some() {
                        return Err(syn::Error::new(kw, "`states` is given twice"));
                    }
                    states = Some((kw, refs.into_iter().collect()));
                    opt_semi(&content)?;
                } else {
                    return Err(la.error());
                }
            }
            opt_semi(input)?;
            Ok(Item::Variant(VariantDecl { docs, name, states }))
        } else {
            Err(lookahead.error())
        }
    }
}

/// `clutch NAME: A -> B { … }`, `brake NAME: A [-> ground] { … }`, `freewheel NAME: A -> B
/// [{ … }]`.
fn parse_switch(input: ParseStream) -> syn::Result<Switch> {
    let kind = if input.peek(kw::clutch) {
        input.parse::<kw::clutch>()?;
        SwitchDeclKind::Clutch
    } else if input.peek(kw::brake) {
        input.parse::<kw::brake>()?;
        SwitchDeclKind::Brake
    } else {
        input.parse::<kw::freewheel>()?;
        SwitchDeclKind::Freewheel
    };
    let name: Ident = input.parse()?;
    input.parse::<Token![:]>()?;
    let a: Ident = input.call(syn::ext::IdentExt::parse_any)?;
    let b = if input.peek(Token![->]) {
        input.parse::<Token![->]>()?;
        Some(input.call(syn::ext::IdentExt::parse_any)?)
    } else {
        None
    };
    let fields = if input.peek(syn::token::Brace) {
        Some(input.parse::<Fields>()?)
    } else {
        None
    };
    opt_semi(input)?;
    Ok(Switch {
        kind,
        name,
        a,
        b,
        fields,
    })
}

/// A treatment: its name, then its properties in braces if it has any.
/// A property `key: value` of a mesh or gear set; `teeth: ZA -> ZB` (the tooth counts of
/// the two gears, in the order the mesh or set names them) is kept as the tuple `(ZA, ZB)`.
fn parse_property(content: ParseStream) -> syn::Result<Field> {
    let key: Ident = content.parse()?;
    content.parse::<Token![:]>()?;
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
    Ok(Field {
        key,
        value,
        shared: None,
    })
}

fn parse_treatment(input: ParseStream) -> syn::Result<Treatment> {
    let kind: Ident = input.parse()?;
    let fields = if input.peek(syn::token::Brace) {
        Some(input.parse::<Fields>()?)
    } else {
        None
    };
    Ok(Treatment { kind, fields })
}

/// `planetary NAME { … }` / `differential NAME { … }`: entries separated by commas, each a
/// property `key: value` or a treatment `name [{ properties }]`.
fn parse_set(input: ParseStream) -> syn::Result<GearSet> {
    let (kind, kw) = if input.peek(kw::planetary) {
        (SetKind::Planetary, input.parse::<kw::planetary>()?.span)
    } else {
        (
            SetKind::Differential,
            input.parse::<kw::differential>()?.span,
        )
    };
    let name: Ident = input.parse()?;
    let content;
    let brace = braced!(content in input).span.join();
    let mut fields = Vec::new();
    let mut treatments = Vec::new();
    while !content.is_empty() {
        if content.peek(Ident) && content.peek2(Token![:]) && !content.peek2(Token![::]) {
            fields.push(parse_property(&content)?);
        } else {
            treatments.push(parse_treatment(&content)?);
        }
        if content.is_empty() {
            break;
        }
        content.parse::<Token![,]>()?;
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

/// `chain NAME [ [BINDER =] COUNT ] : END -> END { fields }`.
fn parse_chain(input: ParseStream) -> syn::Result<Chain> {
    let kw = input.parse::<kw::chain>()?.span;
    let name: Ident = input.parse()?;
    let content;
    bracketed!(content in input);
    let binder = if content.peek(Ident) && content.peek2(Token![=]) && !content.peek2(Token![==]) {
        let b: Ident = content.parse()?;
        content.parse::<Token![=]>()?;
        Some(b)
    } else {
        None
    };
    if content.is_empty() {
        return Err(content.error("expected the number of lumps, e.g. `chain shaft[N = 50]: …`"));
    }
    let count: Expr = content.parse()?;
    if !content.is_empty() {
        return Err(content.error("expected `]` after the number of lumps"));
    }
    input.parse::<Token![:]>()?;
    let a: Ident = input.call(syn::ext::IdentExt::parse_any)?;
    input.parse::<Token![->]>()?;
    let b: Ident = input.call(syn::ext::IdentExt::parse_any)?;
    let fields: Fields = input.parse()?;
    opt_semi(input)?;
    Ok(Chain {
        kw,
        name,
        binder,
        count,
        a,
        b,
        fields,
    })
}

impl Parse for StateRef {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let la = input.lookahead1();
        if la.peek(kw::speed) {
            input.parse::<kw::speed>()?;
            let c;
            parenthesized!(c in input);
            Ok(StateRef::Speed(c.call(syn::ext::IdentExt::parse_any)?))
        } else if la.peek(kw::deflection) {
            input.parse::<kw::deflection>()?;
            let c;
            parenthesized!(c in input);
            Ok(StateRef::Deflection(c.call(syn::ext::IdentExt::parse_any)?))
        } else {
            Err(la.error())
        }
    }
}
