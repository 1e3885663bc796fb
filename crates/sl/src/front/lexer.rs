//! Lexer: preprocessed text to tokens with spans.
//!
//! Token classes follow RISpec 3.2 Appendix B: identifiers, keywords, float literals
//! (`1`, `.5`, `1.5e-3`; every number is a float), string literals with C escapes, and the
//! operators and punctuation of RSL. A `.` followed by a digit starts a number; otherwise it is
//! the dot-product operator.
//!
//! Invariants: never panics; an unknown character or malformed literal becomes a diagnostic and
//! an [`TokenKind::Error`] token, and the token list always ends with one [`TokenKind::Eof`].

use crate::diag::Diagnostic;
use crate::source::{SourceMap, Span};

/// Kinds of tokens.
#[derive(Clone, Debug, PartialEq)]
pub enum TokenKind {
    /// Identifier or keyword (keywords are recognised by the parser).
    Ident(String),
    /// Numeric literal.
    Number(f32),
    /// String literal, escapes processed.
    Str(String),
    /// Operator or punctuation, e.g. `"+="`.
    Punct(&'static str),
    /// Unlexable input (already reported).
    Error,
    /// End of input.
    Eof,
}

/// One token.
#[derive(Clone, Debug, PartialEq)]
pub struct Token {
    /// What it is.
    pub kind: TokenKind,
    /// Where it is in the preprocessed text.
    pub span: Span,
}

/// Operators, longest first so maximal munch works.
const PUNCTS: &[&str] = &[
    "+=", "-=", "*=", "/=", "==", "!=", "<=", ">=", "&&", "||", "+", "-", "*", "/", "^", ".", ":",
    "?", "!", "=", "<", ">", "(", ")", "{", "}", "[", "]", ",", ";",
];

/// Splits `text` into tokens, reporting problems into `diags`.
pub fn lex(text: &str, map: &SourceMap, diags: &mut Vec<Diagnostic>) -> Vec<Token> {
    let b = text.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let start = i;
        if c.is_ascii_whitespace() {
            i += 1;
            continue;
        }
        let kind = if c.is_ascii_alphabetic() || c == b'_' {
            while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            TokenKind::Ident(text[start..i].to_owned())
        } else if c.is_ascii_digit() || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit))
        {
            i = number_end(b, i);
            match text[start..i].parse::<f32>() {
                Ok(v) => TokenKind::Number(v),
                Err(_) => {
                    diags.push(Diagnostic::error_at(
                        format!("malformed number `{}`", &text[start..i]),
                        map,
                        Span::new(start, i),
                    ));
                    TokenKind::Error
                }
            }
        } else if c == b'"' {
            let (s, end, closed) = string_literal(text, i);
            i = end;
            if !closed {
                diags.push(Diagnostic::error_at(
                    "unterminated string literal",
                    map,
                    Span::new(start, i),
                ));
            }
            TokenKind::Str(s)
        } else if let Some(p) = PUNCTS.iter().find(|p| b[i..].starts_with(p.as_bytes())) {
            i += p.len();
            TokenKind::Punct(p)
        } else {
            let ch = text[i..].chars().next().unwrap_or('?');
            i += ch.len_utf8();
            diags.push(Diagnostic::error_at(
                format!("unexpected character `{}`", ch.escape_default()),
                map,
                Span::new(start, i),
            ));
            TokenKind::Error
        };
        tokens.push(Token {
            kind,
            span: Span::new(start, i),
        });
    }
    tokens.push(Token {
        kind: TokenKind::Eof,
        span: Span::new(b.len(), b.len()),
    });
    tokens
}

fn number_end(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && b[i].is_ascii_digit() {
        i += 1;
    }
    if i < b.len() && b[i] == b'.' {
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
    }
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    // A trailing identifier character (e.g. `1.5f`, `2x`) makes the whole run malformed.
    while i < b.len() && (b[i].is_ascii_alphanumeric() || b[i] == b'_') {
        i += 1;
    }
    i
}

/// Parses the string literal at `start`; returns (value, end, closed).
fn string_literal(text: &str, start: usize) -> (String, usize, bool) {
    let mut out = String::new();
    let mut chars = text[start + 1..].char_indices();
    while let Some((k, c)) = chars.next() {
        match c {
            '"' => return (out, start + 1 + k + 1, true),
            '\n' => return (out, start + 1 + k, false),
            '\\' => match chars.next() {
                Some((_, 'n')) => out.push('\n'),
                Some((_, 't')) => out.push('\t'),
                Some((_, c)) => out.push(c),
                None => break,
            },
            c => out.push(c),
        }
    }
    (out, text.len(), false)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(src: &str) -> Vec<TokenKind> {
        let mut d = Vec::new();
        let t = lex(src, &SourceMap::default(), &mut d);
        assert!(d.is_empty(), "{d:?}");
        t.into_iter().map(|t| t.kind).collect()
    }

    #[test]
    fn tokens() {
        use TokenKind::*;
        assert_eq!(
            kinds("Ci += .6*N.L \"a\\\"b\" 1e3"),
            vec![
                Ident("Ci".into()),
                Punct("+="),
                Number(0.6),
                Punct("*"),
                Ident("N".into()),
                Punct("."),
                Ident("L".into()),
                Str("a\"b".into()),
                Number(1000.0),
                Eof
            ]
        );
        assert_eq!(kinds("x.5")[1], Number(0.5));
    }

    #[test]
    fn errors() {
        let mut d = Vec::new();
        let t = lex("a @ 1.5q \"open", &SourceMap::default(), &mut d);
        assert_eq!(d.len(), 3);
        assert_eq!(t.last().map(|t| &t.kind), Some(&TokenKind::Eof));
    }
}
