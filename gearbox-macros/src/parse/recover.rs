//! Error recovery of the parser, so that one mistake is one error.
//!
//! * A slip of punctuation (`=` where `:` belongs, a missing `:`, `->`, `,` or `;`) is
//!   reported at its token with what to write, and parsing goes on as if it were written
//!   right: the item is kept and declares its name.
//! * A statement that does not parse at all is skipped to its end ([`skip_statement`]), and
//!   what it would have declared is remembered ([`broken`]): resolution does not report
//!   later uses of those names, nor a missing torque when the broken statement may have
//!   been one.
//! * A statement reports its first error only: a later one may be a consequence of how the
//!   first was read.

use std::cell::RefCell;

use proc_macro2::{Delimiter, Span, TokenStream, TokenTree};
use quote::ToTokens;
use syn::buffer::Cursor;
use syn::ext::IdentExt;
use syn::parse::ParseStream;
use syn::{Attribute, Ident, Token};

use super::ITEM_KEYWORDS;
use crate::ast::Broken;
use crate::suggest;

/// The errors of a declaration's syntax in source order: slips the parser recovered from,
/// and the first error of each statement it skipped.
#[derive(Default)]
pub struct Slips(RefCell<Vec<syn::Error>>);

impl Slips {
    pub fn push(&self, e: syn::Error) {
        self.0.borrow_mut().push(e);
    }

    pub fn at(&self, span: Span, msg: String) {
        self.push(syn::Error::new(span, msg));
    }

    /// How many were recorded, to roll back a speculative parse ([`Slips::truncate`]).
    pub fn len(&self) -> usize {
        self.0.borrow().len()
    }

    pub fn truncate(&self, len: usize) {
        self.0.borrow_mut().truncate(len);
    }

    pub fn insert(&self, at: usize, e: syn::Error) {
        self.0.borrow_mut().insert(at, e);
    }

    pub fn into_inner(self) -> Vec<syn::Error> {
        self.0.into_inner()
    }
}

/// The span of the last token from `start` up to `end` (a group's closing delimiter), where
/// an error about what should follow it belongs: rustc points a missing `;` there too.
pub fn last_span(start: Cursor, end: Cursor) -> Option<Span> {
    let mut cursor = start;
    let mut last = None;
    while cursor != end {
        let Some((tt, next)) = cursor.token_tree() else {
            break;
        };
        last = Some(match &tt {
            TokenTree::Group(g) => g.span_close(),
            other => other.span(),
        });
        cursor = next;
    }
    last
}

/// The source text from `start` up to `end`, for a message's "write …", or `None` when it
/// is too long to quote.
pub fn text_between(start: Cursor, end: Cursor) -> Option<String> {
    let mut cursor = start;
    let mut tokens = TokenStream::new();
    while cursor != end {
        let Some((tt, next)) = cursor.token_tree() else {
            break;
        };
        tokens.extend([tt]);
        cursor = next;
    }
    short(&tokens)
}

/// Tidy text of `tokens` if it is short enough to quote in a message.
pub fn short<T: ToTokens>(tokens: &T) -> Option<String> {
    // A property's `:` is printed spaced like an operator: `stiffness: k` reads as written.
    let text = crate::expr::text(&tokens.to_token_stream()).replace(" : ", ": ");
    (text.chars().count() <= 48).then_some(text)
}

/// What stood where a punctuation mark belongs (`:` after a property's key, `=` after a
/// parameter's name, `->` between two ends).
pub enum Sep {
    Right,
    /// Another mark in its place (`=` for `:`): its span and spelling.
    Wrong(Span, &'static str),
    /// Nothing, before the token at the span.
    Missing(Span),
}

impl Sep {
    /// Report a slip, once the rest of the construct is parsed and `write` can quote it:
    /// "expected `:` after `inertia`, found `=`: write `inertia: j1`".
    pub fn report(self, slips: &Slips, want: &str, after: &str, write: Option<String>) {
        let fix = write.map(|w| format!(": write `{w}`")).unwrap_or_default();
        match self {
            Sep::Right => {}
            Sep::Wrong(span, found) => slips.at(
                span,
                format!("expected `{want}` after `{after}`, found `{found}`{fix}"),
            ),
            Sep::Missing(span) => slips.at(span, format!("expected `{want}` after `{after}`{fix}")),
        }
    }
}

/// Whether a value can start here (not the end of the block, a `,` or a `;`).
fn value_follows(input: ParseStream) -> bool {
    !input.is_empty() && !input.peek(Token![,]) && !input.peek(Token![;])
}

/// The `:` between a property's key and its value; `=` in its place, or nothing before a
/// value, is a slip. An error when no value follows.
pub fn colon(input: ParseStream, key: &Ident) -> syn::Result<Sep> {
    if input.peek(Token![:]) && !input.peek(Token![::]) {
        input.parse::<Token![:]>()?;
        return Ok(Sep::Right);
    }
    if input.peek(Token![=]) && !input.peek(Token![==]) && !input.peek(Token![=>]) {
        return Ok(Sep::Wrong(input.parse::<Token![=]>()?.span, "="));
    }
    if value_follows(input) && !input.peek(Token![::]) {
        return Ok(Sep::Missing(input.span()));
    }
    Err(input.error(format!(
        "expected `:` and a value after `{key}`: write `{key}: VALUE`"
    )))
}

/// The `=` after a parameter's, output's or friction law's name; `:` in its place, or
/// nothing before a value, is a slip.
pub fn equals(input: ParseStream) -> syn::Result<Sep> {
    if input.peek(Token![=]) && !input.peek(Token![==]) && !input.peek(Token![=>]) {
        input.parse::<Token![=]>()?;
        return Ok(Sep::Right);
    }
    if input.peek(Token![:]) && !input.peek(Token![::]) {
        return Ok(Sep::Wrong(input.parse::<Token![:]>()?.span, ":"));
    }
    if value_follows(input) && !input.peek(syn::token::Brace) {
        return Ok(Sep::Missing(input.span()));
    }
    Err(input.error("expected `=`"))
}

/// The `->` between two ends; `=>` in its place, or nothing before the second end (an
/// identifier), is a slip.
pub fn arrow(input: ParseStream) -> syn::Result<Sep> {
    if input.peek(Token![->]) {
        input.parse::<Token![->]>()?;
        return Ok(Sep::Right);
    }
    if input.peek(Token![=>]) {
        return Ok(Sep::Wrong(input.parse::<Token![=>]>()?.spans[0], "=>"));
    }
    if input.peek(Ident::peek_any) {
        return Ok(Sep::Missing(input.span()));
    }
    Err(input.error("expected `->`"))
}

/// After an entry of a `{ … }` block (a property, or in a mesh or gear set a treatment):
/// whether another entry follows. A `,` separates them; a missing one before something that
/// reads as the next entry is a slip, reported after the entry (which began at `start`).
pub fn comma(
    content: ParseStream,
    slips: &Slips,
    start: Cursor,
    treatments: bool,
) -> syn::Result<bool> {
    if content.is_empty() {
        return Ok(false);
    }
    if content.peek(Token![,]) {
        content.parse::<Token![,]>()?;
        return Ok(true);
    }
    let next = content.fork();
    let Ok(key) = next.call(Ident::parse_any) else {
        return Err(content.error("expected `,`"));
    };
    let is_property = next.peek(Token![:]) || next.peek(Token![=]);
    if !is_property && !treatments {
        return Err(content.error("expected `,`"));
    }
    let end = content.cursor();
    let at = last_span(start, end).unwrap_or_else(|| content.span());
    let rest = if is_property { ": …" } else { "" };
    let msg = match text_between(start, end) {
        Some(entry) => format!("expected `,` after `{entry}`: write `{entry}, {key}{rest}`"),
        None => {
            format!("expected `,` before `{key}`: the entries of a block are separated by commas")
        }
    };
    slips.at(at, msg);
    Ok(true)
}

/// Whether an item starts here: a doc comment, or an item keyword (or a near miss of one).
fn item_follows(input: ParseStream) -> bool {
    if input.peek(Token![#]) {
        return true;
    }
    let fork = input.fork();
    match fork.call(Ident::parse_any) {
        Ok(id) => {
            let s = id.to_string();
            ITEM_KEYWORDS.contains(&s.as_str()) || suggest::closest(&s, &ITEM_KEYWORDS).is_some()
        }
        Err(_) => false,
    }
}

/// The `;` that ends the item begun at `start`. Missing before the next item or the end of
/// the train, it is a slip reported at the item's last token.
pub fn semi(input: ParseStream, slips: &Slips, start: Cursor) -> syn::Result<()> {
    if input.peek(Token![;]) {
        input.parse::<Token![;]>()?;
        return Ok(());
    }
    if !input.is_empty() && !item_follows(input) {
        return Err(input.error("expected `;`"));
    }
    let end = input.cursor();
    let at = last_span(start, end).unwrap_or_else(|| input.span());
    let msg = match text_between(start, end) {
        Some(item) => format!("expected `;` at the end of the item: write `{item};`"),
        None => "expected `;` at the end of the item".to_string(),
    };
    slips.at(at, msg);
    Ok(())
}

/// Error recovery: skip to just after the next top-level `;` or brace group.
pub fn skip_statement(input: ParseStream) {
    let _ = input.step(|cursor| {
        let mut rest = *cursor;
        while let Some((tt, next)) = rest.token_tree() {
            rest = next;
            match &tt {
                TokenTree::Punct(p) if p.as_char() == ';' => return Ok(((), rest)),
                TokenTree::Group(g) if g.delimiter() == Delimiter::Brace => {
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

/// Record what the statement at `start`, which did not parse, would have declared: its
/// keyword (or the one its misspelled keyword is closest to, `"?"` if none) and the name
/// after it (for `torque INPUT -> …`, the input it applies).
pub fn broken(start: ParseStream, broken: &mut Broken) {
    let _ = start.call(Attribute::parse_outer);
    let Ok(kw) = start.call(Ident::parse_any) else {
        broken.kinds.insert("?");
        return;
    };
    let kw = kw.to_string();
    let kind = ITEM_KEYWORDS
        .iter()
        .find(|k| **k == kw)
        .copied()
        .or_else(|| suggest::closest(&kw, &ITEM_KEYWORDS))
        .unwrap_or("?");
    broken.kinds.insert(kind);
    if let Ok(name) = start.call(Ident::parse_any) {
        let name = name.to_string();
        if matches!(kind, "chain" | "planetary" | "differential" | "?") {
            broken.prefixes.push(format!("{name}_"));
        }
        broken.names.insert(name);
    }
}
