//! The parser of `gear_train!`: tokens into the typed view of `ast.rs`, spans kept.
//! Items are dispatched on their keyword; `recover.rs` reads slips of punctuation as meant
//! and skips a statement that does not parse, so that each mistake is reported once.

mod gears;
mod recover;

use proc_macro2::{Span, TokenStream, TokenTree};
use syn::buffer::Cursor;
use syn::ext::IdentExt;
use syn::parse::discouraged::Speculative;
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{
    Attribute, Expr, ExprClosure, Ident, Token, Visibility, braced, bracketed, parenthesized,
};

use crate::ast::*;
use crate::suggest;
use recover::Slips;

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

/// The item keywords, in the order the "expected one of" message lists them.
pub(crate) const ITEM_KEYWORDS: [&str; 17] = [
    "chain",
    "planetary",
    "differential",
    "clutch",
    "brake",
    "freewheel",
    "governor",
    "param",
    "input",
    "body",
    "shaft",
    "damper",
    "mesh",
    "friction",
    "torque",
    "output",
    "variant",
];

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
        let slips = Slips::default();
        let mut items = Vec::new();
        let mut broken = Broken::default();
        while !content.is_empty() {
            // Each statement is parsed on a fork, which has its own record of tokens left
            // unparsed in a group: a statement that fails inside its braces must not turn
            // the whole declaration into syn's single "unexpected token".
            let statement = content.fork();
            let before = slips.len();
            match item(&statement, &slips) {
                Ok(item) => {
                    content.advance_to(&statement);
                    items.push(item);
                }
                Err(e) => {
                    // The statement's first error only: a slip recorded before the failure
                    // is that error, and the failure may follow from how the slip was read.
                    if slips.len() == before {
                        slips.push(e);
                    } else {
                        slips.truncate(before + 1);
                    }
                    recover::broken(&content.fork(), &mut broken);
                    let skip = content.fork();
                    recover::skip_statement(&skip);
                    content.advance_to(&skip);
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
            errors: slips.into_inner(),
            broken,
        })
    }
}

/// A `{ key: value, … }` block of properties.
fn fields(input: ParseStream, slips: &Slips) -> syn::Result<Fields> {
    let content;
    let brace = braced!(content in input);
    let mut fields = Vec::new();
    while !content.is_empty() {
        let start = content.cursor();
        // `static` (a clutch's capacity) is a Rust keyword: keys are any identifier.
        let key: Ident = content.call(Ident::parse_any)?;
        let sep = recover::colon(&content, &key)?;
        let value: Expr = content.parse()?;
        let write = recover::short(&value).map(|v| format!("{key}: {v}"));
        sep.report(slips, ":", &key.to_string(), write);
        fields.push(Field {
            key,
            value,
            shared: None,
        });
        if !recover::comma(&content, slips, start, false)? {
            break;
        }
    }
    Ok(Fields {
        brace: brace.span.join(),
        fields,
    })
}

fn opt_semi(input: ParseStream) -> syn::Result<()> {
    if input.peek(Token![;]) {
        input.parse::<Token![;]>()?;
    }
    Ok(())
}

/// The keyword, its span, and where the item starts (for the message of a missing `;`).
struct Head<'c> {
    kw: &'static str,
    span: Span,
    start: Cursor<'c>,
}

/// One item. A misspelled keyword close to one (`bdy`) is reported with a suggestion, and
/// the item read as that one if it has its shape, so that it still declares its name.
fn item(input: ParseStream, slips: &Slips) -> syn::Result<Item> {
    let attrs = input.call(Attribute::parse_outer)?;
    let docs = docs_of(&attrs)?;
    let start = input.cursor();
    let expected = || {
        let list: Vec<String> = ITEM_KEYWORDS.iter().map(|k| format!("`{k}`")).collect();
        format!("expected one of: {}", list.join(", "))
    };
    let Ok(word) = input.fork().call(Ident::parse_any) else {
        return Err(input.error(expected()));
    };
    let s = word.to_string();
    if let Some(kw) = ITEM_KEYWORDS.iter().find(|k| **k == s) {
        input.call(Ident::parse_any)?;
        let head = Head {
            kw,
            span: word.span(),
            start,
        };
        return item_after(&head, docs, input, slips);
    }
    let Some(kw) = suggest::closest(&s, &ITEM_KEYWORDS) else {
        return Err(syn::Error::new(word.span(), expected()));
    };
    let error = syn::Error::new(word.span(), format!("{}; did you mean `{kw}`?", expected()));
    let fork = input.fork();
    fork.call(Ident::parse_any)?;
    let before = slips.len();
    let head = Head {
        kw,
        span: word.span(),
        start,
    };
    match item_after(&head, docs, &fork, slips) {
        Ok(item) => {
            input.advance_to(&fork);
            // Before the item's own slips, in source order.
            slips.insert(before, error);
            Ok(item)
        }
        Err(_) => {
            slips.truncate(before);
            Err(error)
        }
    }
}

/// The rest of an item after its keyword.
fn item_after(
    head: &Head,
    docs: Vec<String>,
    input: ParseStream,
    slips: &Slips,
) -> syn::Result<Item> {
    match head.kw {
        "chain" => parse_chain(head.span, input, slips).map(Item::Chain),
        "planetary" => gears::parse_set(SetKind::Planetary, head.span, input, slips).map(Item::Set),
        "differential" => {
            gears::parse_set(SetKind::Differential, head.span, input, slips).map(Item::Set)
        }
        "clutch" => parse_switch(SwitchDeclKind::Clutch, input, slips).map(Item::Switch),
        "brake" => parse_switch(SwitchDeclKind::Brake, input, slips).map(Item::Switch),
        "freewheel" => parse_switch(SwitchDeclKind::Freewheel, input, slips).map(Item::Switch),
        "governor" => {
            let name: Ident = input.parse()?;
            name_colon(input, slips, "governor", &name)?;
            let body: Ident = input.call(Ident::parse_any)?;
            if !input.peek(syn::token::Brace) {
                return Err(input.error(format!(
                    "expected `{{ reference: R, kp: KP, ki: KI }}` after `governor {name}: {body}`"
                )));
            }
            let fields = fields(input, slips)?;
            opt_semi(input)?;
            Ok(Item::Governor(Governor { name, body, fields }))
        }
        "param" => {
            let name: Ident = input.parse()?;
            let sep = recover::equals(input)?;
            let default: Expr = input.parse()?;
            let write = recover::short(&default).map(|d| format!("param {name} = {d};"));
            sep.report(slips, "=", &name.to_string(), write);
            recover::semi(input, slips, head.start)?;
            Ok(Item::Param(Param {
                docs,
                name,
                default,
            }))
        }
        "input" => {
            let name: Ident = input.parse()?;
            recover::semi(input, slips, head.start)?;
            Ok(Item::Input(InputDecl { name }))
        }
        "body" => {
            let name: Ident = input.parse()?;
            if !input.peek(syn::token::Brace) {
                return Err(input.error(format!("expected `{{ inertia: J }}` after `body {name}`")));
            }
            let fields = fields(input, slips)?;
            opt_semi(input)?;
            Ok(Item::Body(Body { name, fields }))
        }
        "shaft" | "damper" => {
            let kind = if head.kw == "shaft" {
                LinkKind::Shaft
            } else {
                LinkKind::Damper
            };
            let (name, a, b) = parse_ends(head.kw, input, slips)?;
            let Some(b) = b else {
                return Err(input.error("expected `-> BODY` (or `-> ground`)"));
            };
            let fields = fields(input, slips)?;
            opt_semi(input)?;
            Ok(Item::Link(Link {
                kind,
                kw: head.span,
                name,
                a,
                b,
                fields,
            }))
        }
        "mesh" => gears::parse_mesh(head, input, slips).map(Item::Mesh),
        "friction" => {
            let (name, a, b) = parse_ends(head.kw, input, slips)?;
            let sep = recover::equals(input)?;
            let law: ExprClosure = input.parse()?;
            let after = b.as_ref().unwrap_or(&a).to_string();
            let write = recover::short(&law).map(|l| format!("{after} = {l}"));
            sep.report(slips, "=", &after, write);
            recover::semi(input, slips, head.start)?;
            Ok(Item::Friction(Friction {
                kw: head.span,
                name,
                a,
                b,
                law,
            }))
        }
        "torque" => {
            let inp: Ident = input.parse()?;
            let sep = recover::arrow(input)?;
            let body: Ident = input.call(Ident::parse_any)?;
            sep.report(
                slips,
                "->",
                &inp.to_string(),
                Some(format!("torque {inp} -> {body};")),
            );
            recover::semi(input, slips, head.start)?;
            Ok(Item::Torque(Torque { input: inp, body }))
        }
        "output" => {
            let name: Ident = input.parse()?;
            let sep = recover::equals(input)?;
            let expr: Expr = input.parse()?;
            let write = recover::short(&expr).map(|e| format!("output {name} = {e};"));
            sep.report(slips, "=", &name.to_string(), write);
            recover::semi(input, slips, head.start)?;
            Ok(Item::Output(Output { name, expr }))
        }
        _ => parse_variant(docs, input).map(Item::Variant),
    }
}

/// An error if a group has tokens left after `what`: on the statement's own fork (see
/// `Train::parse`) syn would not report them.
fn closed(content: ParseStream, what: &str) -> syn::Result<()> {
    if content.is_empty() {
        return Ok(());
    }
    Err(content.error(format!("unexpected token after {what}")))
}

/// `variant NAME { states [ … ] }`.
fn parse_variant(docs: Vec<String>, input: ParseStream) -> syn::Result<VariantDecl> {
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
    Ok(VariantDecl { docs, name, states })
}

/// The `:` after an element's name (`mesh m: …`, `clutch c: …`); missing before the first
/// end, it is a slip.
fn name_colon(input: ParseStream, slips: &Slips, kw: &str, name: &Ident) -> syn::Result<()> {
    if input.peek(Token![:]) && !input.peek(Token![::]) {
        input.parse::<Token![:]>()?;
        return Ok(());
    }
    if input.peek(Ident::peek_any) {
        slips.at(
            input.span(),
            format!("expected `:` after the name `{name}`: write `{kw} {name}: …`"),
        );
        return Ok(());
    }
    Err(input.error("expected `:`"))
}

/// `[NAME:] a -> b`, where the name is present when a `:` follows the first ident (or, a
/// slip, when the first two idents are followed by `->`). A second end without its `->` is
/// a slip too.
fn parse_ends(
    kw: &str,
    input: ParseStream,
    slips: &Slips,
) -> syn::Result<(Option<Ident>, Ident, Option<Ident>)> {
    let first: Ident = input.call(Ident::parse_any)?;
    let (name, a) = if input.peek(Token![:]) && !input.peek(Token![::]) {
        input.parse::<Token![:]>()?;
        (Some(first), input.call(Ident::parse_any)?)
    } else if input.peek(Ident::peek_any)
        && (input.peek2(Token![->]) || input.peek2(Ident::peek_any))
    {
        name_colon(input, slips, kw, &first)?;
        (Some(first), input.call(Ident::parse_any)?)
    } else {
        (None, first)
    };
    let b = if input.peek(Token![->]) || input.peek(Token![=>]) || input.peek(Ident::peek_any) {
        let sep = recover::arrow(input)?;
        let b = input.call(Ident::parse_any)?;
        let head = name
            .as_ref()
            .map(|n| format!("{kw} {n}: "))
            .unwrap_or(format!("{kw} "));
        sep.report(
            slips,
            "->",
            &a.to_string(),
            Some(format!("{head}{a} -> {b}")),
        );
        Some(b)
    } else {
        None
    };
    Ok((name, a, b))
}

/// `clutch NAME: A -> B { … }`, `brake NAME: A [-> ground] { … }`, `freewheel NAME: A -> B
/// [{ … }]`.
fn parse_switch(kind: SwitchDeclKind, input: ParseStream, slips: &Slips) -> syn::Result<Switch> {
    let kw = match kind {
        SwitchDeclKind::Clutch => "clutch",
        SwitchDeclKind::Brake => "brake",
        SwitchDeclKind::Freewheel => "freewheel",
    };
    let name: Ident = input.parse()?;
    name_colon(input, slips, kw, &name)?;
    let a: Ident = input.call(Ident::parse_any)?;
    let b = if input.peek(Token![->]) || input.peek(Token![=>]) || input.peek(Ident) {
        let sep = recover::arrow(input)?;
        let b = input.call(Ident::parse_any)?;
        sep.report(
            slips,
            "->",
            &a.to_string(),
            Some(format!("{kw} {name}: {a} -> {b}")),
        );
        Some(b)
    } else {
        None
    };
    let fields = if input.peek(syn::token::Brace) {
        Some(fields(input, slips)?)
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

/// `chain NAME [ [BINDER =] COUNT ] : END -> END { fields }`.
fn parse_chain(kw: Span, input: ParseStream, slips: &Slips) -> syn::Result<Chain> {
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
    name_colon(input, slips, "chain", &name)?;
    let a: Ident = input.call(Ident::parse_any)?;
    let sep = recover::arrow(input)?;
    let b: Ident = input.call(Ident::parse_any)?;
    sep.report(slips, "->", &a.to_string(), Some(format!("{a} -> {b}")));
    let fields = fields(input, slips)?;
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
            let body = c.call(Ident::parse_any)?;
            closed(&c, "the body's name")?;
            Ok(StateRef::Speed(body))
        } else if la.peek(kw::deflection) {
            input.parse::<kw::deflection>()?;
            let c;
            parenthesized!(c in input);
            let element = c.call(Ident::parse_any)?;
            closed(&c, "the element's name")?;
            Ok(StateRef::Deflection(element))
        } else {
            Err(la.error())
        }
    }
}
