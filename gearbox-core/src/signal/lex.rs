//! The tokens of a signal's text: numbers, names, `table:` paths and operators, each with
//! its byte range for error messages.

use super::SignalError;

/// What a token is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Kind<'a> {
    Number(f64),
    Name(&'a str),
    Table(&'a str),
    Plus,
    Minus,
    Star,
    Slash,
    Open,
    Close,
    Comma,
    End,
}

/// A token and its byte range in the text.
#[derive(Clone, Copy, Debug)]
pub(super) struct Token<'a> {
    pub(super) kind: Kind<'a>,
    pub(super) start: usize,
    pub(super) end: usize,
}

/// 1-based column, in characters, of byte `at` of `text`.
pub(super) fn column(text: &str, at: usize) -> usize {
    text.get(..at).map_or(0, |s| s.chars().count()) + 1
}

/// The tokens of `text`, ending with [`Kind::End`].
pub(super) fn lex(text: &str) -> Result<Vec<Token<'_>>, SignalError> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    while let Some(c) = text[i..].chars().next() {
        let start = i;
        let single = match c {
            '+' => Some(Kind::Plus),
            '-' => Some(Kind::Minus),
            '*' => Some(Kind::Star),
            '/' => Some(Kind::Slash),
            '(' => Some(Kind::Open),
            ')' => Some(Kind::Close),
            ',' => Some(Kind::Comma),
            _ => None,
        };
        let kind = if let Some(kind) = single {
            i += 1;
            kind
        } else if c.is_whitespace() {
            i += c.len_utf8();
            continue;
        } else if c.is_ascii_digit()
            || (c == '.' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            let (value, end) = number(text, i)?;
            i = end;
            Kind::Number(value)
        } else if c.is_ascii_alphabetic() || c == '_' {
            i = word_end(bytes, i);
            let name = &text[start..i];
            if name == "table" && bytes.get(i) == Some(&b':') {
                let (path, end) = table_path(text, start, i + 1)?;
                i = end;
                Kind::Table(path)
            } else {
                Kind::Name(name)
            }
        } else {
            return Err(SignalError::UnexpectedCharacter {
                column: column(text, i),
                character: c,
            });
        };
        tokens.push(Token {
            kind,
            start,
            end: i,
        });
    }
    tokens.push(Token {
        kind: Kind::End,
        start: text.len(),
        end: text.len(),
    });
    Ok(tokens)
}

fn word_end(bytes: &[u8], mut i: usize) -> usize {
    while bytes
        .get(i)
        .is_some_and(|b| b.is_ascii_alphanumeric() || *b == b'_')
    {
        i += 1;
    }
    i
}

/// Scans a number at `start`: digits and `_`, an optional fraction, an optional exponent and
/// an optional `f64` suffix. Text glued to it (`1.2.3`, `3x`) makes it a bad number.
fn number(text: &str, start: usize) -> Result<(f64, usize), SignalError> {
    let bytes = text.as_bytes();
    let digits = |mut i: usize| {
        while bytes
            .get(i)
            .is_some_and(|b| b.is_ascii_digit() || *b == b'_')
        {
            i += 1;
        }
        i
    };
    let mut i = digits(start);
    if bytes.get(i) == Some(&b'.') {
        i = digits(i + 1);
    }
    if matches!(bytes.get(i), Some(b'e' | b'E')) {
        let sign = usize::from(matches!(bytes.get(i + 1), Some(b'+' | b'-')));
        if bytes.get(i + 1 + sign).is_some_and(u8::is_ascii_digit) {
            i = digits(i + 1 + sign);
        }
    }
    let literal_end = i;
    if text[i..].starts_with("f64") {
        i += 3;
    }
    let bad = |end: usize| SignalError::BadNumber {
        column: column(text, start),
        text: text[start..end].to_string(),
    };
    if bytes
        .get(i)
        .is_some_and(|b| b.is_ascii_alphanumeric() || *b == b'_' || *b == b'.')
    {
        let mut end = i;
        while bytes
            .get(end)
            .is_some_and(|b| b.is_ascii_alphanumeric() || *b == b'_' || *b == b'.')
        {
            end += 1;
        }
        return Err(bad(end));
    }
    let cleaned: String = text[start..literal_end]
        .chars()
        .filter(|&c| c != '_')
        .collect();
    let value: f64 = cleaned.parse().map_err(|_| bad(i))?;
    if !value.is_finite() {
        return Err(SignalError::NotFinite {
            column: column(text, start),
            text: text[start..i].to_string(),
        });
    }
    Ok((value, i))
}

/// The path after `table:` (which starts at `start`; the path at `from`).
fn table_path(text: &str, start: usize, from: usize) -> Result<(&str, usize), SignalError> {
    let bad = |reason| SignalError::BadPath {
        column: column(text, start),
        reason,
    };
    let rest = &text[from..];
    let (path, end) = if let Some(quoted) = rest.strip_prefix('"') {
        let close = quoted
            .find('"')
            .ok_or_else(|| bad("the quoted path has no closing `\"`"))?;
        (&quoted[..close], from + close + 2)
    } else {
        let len = rest
            .find(|c: char| c.is_whitespace() || c == ')')
            .unwrap_or(rest.len());
        (&rest[..len], from + len)
    };
    if path.is_empty() {
        return Err(bad("`table:` needs a file path, e.g. `table:profile.csv`"));
    }
    Ok((path, end))
}
