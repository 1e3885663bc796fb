//! Bytes to tokens: ASCII RIB's numbers, strings, `[`, `]` and request names, each with its
//! location; comments (`#` to the end of the line) and white space are skipped.
//!
//! The lexer reads a `BufRead` one byte at a time and keeps nothing it has passed, so memory
//! does not grow with the input. Invariant: every token is bounded (names and strings by
//! [`MAX_TOKEN_BYTES`], numbers by 64 characters), every number is finite and within `f32`,
//! and any byte sequence ends in tokens and `Eof` or a located error — binary RIB (bytes
//! 0x80–0xff outside strings) is refused at its first byte.

use std::io::BufRead;
use std::sync::Arc;

use crate::diag::{Location, RibError, SourceName};
use crate::MAX_TOKEN_BYTES;

/// Longest number token, in characters.
const MAX_NUMBER_CHARS: usize = 64;

/// What a token is.
#[derive(Debug, Clone, PartialEq)]
pub enum TokenKind {
    /// A request name (`Sphere`, `WorldBegin`).
    Name(String),
    /// A quoted string, escapes resolved.
    Str(String),
    /// A number.
    Num(f32),
    /// `[`.
    Open,
    /// `]`.
    Close,
    /// End of input.
    Eof,
}

/// A token and where it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Token {
    /// What.
    pub kind: TokenKind,
    /// Where.
    pub at: Location,
}

/// A streaming tokenizer over one source.
pub struct Lexer {
    input: Box<dyn BufRead + Send>,
    source: Arc<SourceName>,
    offset: u64,
    line: u32,
    col: u32,
}

impl Lexer {
    /// A lexer over `input`, named `source` in locations.
    pub fn new(input: Box<dyn BufRead + Send>, source: Arc<SourceName>) -> Self {
        Lexer {
            input,
            source,
            offset: 0,
            line: 1,
            col: 1,
        }
    }

    /// The source being read.
    pub fn source(&self) -> &Arc<SourceName> {
        &self.source
    }

    /// The zero-width location of the next byte.
    pub fn here(&self) -> Location {
        Location {
            source: self.source.clone(),
            start: self.offset,
            end: self.offset,
            line: self.line,
            col: self.col,
        }
    }

    fn peek(&mut self) -> Result<Option<u8>, RibError> {
        match self.input.fill_buf() {
            Ok(buf) => Ok(buf.first().copied()),
            Err(e) => Err(RibError::at(&self.here(), format!("cannot read: {e}"))),
        }
    }

    fn bump(&mut self, b: u8) {
        self.input.consume(1);
        self.offset += 1;
        if b == b'\n' {
            self.line = self.line.saturating_add(1);
            self.col = 1;
        } else {
            self.col = self.col.saturating_add(1);
        }
    }

    fn next_byte(&mut self) -> Result<Option<u8>, RibError> {
        let b = self.peek()?;
        if let Some(b) = b {
            self.bump(b);
        }
        Ok(b)
    }

    /// The next token.
    pub fn next_token(&mut self) -> Result<Token, RibError> {
        // White space and comments.
        let b = loop {
            match self.peek()? {
                Some(b @ (b' ' | b'\t' | b'\r' | b'\n' | b'\x0c')) => self.bump(b),
                Some(b'#') => {
                    while let Some(b) = self.next_byte()? {
                        if b == b'\n' {
                            break;
                        }
                    }
                }
                other => break other,
            }
        };
        let mut at = self.here();
        let kind = match b {
            None => TokenKind::Eof,
            Some(b'[') => {
                self.bump(b'[');
                TokenKind::Open
            }
            Some(b']') => {
                self.bump(b']');
                TokenKind::Close
            }
            Some(b'"') => TokenKind::Str(self.string(&at)?),
            Some(b'0'..=b'9' | b'+' | b'-' | b'.') => TokenKind::Num(self.number(&at)?),
            Some(b'A'..=b'Z' | b'a'..=b'z' | b'_') => TokenKind::Name(self.name(&at)?),
            Some(b) => {
                at.end = at.start + 1;
                let what = if b >= 0x80 {
                    format!("unexpected byte 0x{b:02x} (binary RIB is not supported)")
                } else {
                    format!("unexpected character {:?}", b as char)
                };
                return Err(RibError::at(&at, what));
            }
        };
        at.end = self.offset;
        Ok(Token { kind, at })
    }

    fn name(&mut self, at: &Location) -> Result<String, RibError> {
        let mut s = String::new();
        while let Some(b @ (b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'_')) = self.peek()? {
            if s.len() >= MAX_TOKEN_BYTES {
                return Err(RibError::at(at, "request name too long"));
            }
            self.bump(b);
            s.push(b as char);
        }
        Ok(s)
    }

    fn number(&mut self, at: &Location) -> Result<f32, RibError> {
        let mut s = String::new();
        while let Some(b @ (b'0'..=b'9' | b'+' | b'-' | b'.' | b'e' | b'E')) = self.peek()? {
            if s.len() >= MAX_NUMBER_CHARS {
                return Err(RibError::at(at, "number too long"));
            }
            self.bump(b);
            s.push(b as char);
        }
        let mut at = at.clone();
        at.end = self.offset;
        let x: f64 = s
            .parse()
            .map_err(|_| RibError::at(&at, format!("malformed number {s:?}")))?;
        if !x.is_finite() || x.abs() > f32::MAX as f64 {
            return Err(RibError::at(
                &at,
                format!("number {s} is out of range (beyond single precision)"),
            ));
        }
        // Parsed as f32 directly (not through f64), so a number written from an f32 reads
        // back bit for bit.
        s.parse::<f32>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| RibError::at(&at, format!("number {s} is out of range")))
    }

    fn string(&mut self, at: &Location) -> Result<String, RibError> {
        self.bump(b'"');
        let mut bytes = Vec::new();
        loop {
            let Some(b) = self.next_byte()? else {
                return Err(RibError::at(at, "unterminated string"));
            };
            if bytes.len() >= MAX_TOKEN_BYTES {
                return Err(RibError::at(at, "string too long"));
            }
            match b {
                b'"' => break,
                b'\\' => {
                    let Some(e) = self.next_byte()? else {
                        return Err(RibError::at(at, "unterminated string"));
                    };
                    match e {
                        b'n' => bytes.push(b'\n'),
                        b'r' => bytes.push(b'\r'),
                        b't' => bytes.push(b'\t'),
                        b'b' => bytes.push(8),
                        b'f' => bytes.push(12),
                        b'\n' => {}
                        b'0'..=b'7' => {
                            let mut v = u32::from(e - b'0');
                            for _ in 0..2 {
                                match self.peek()? {
                                    Some(d @ b'0'..=b'7') => {
                                        self.bump(d);
                                        v = v * 8 + u32::from(d - b'0');
                                    }
                                    _ => break,
                                }
                            }
                            bytes.push((v & 0xff) as u8);
                        }
                        other => bytes.push(other),
                    }
                }
                other => bytes.push(other),
            }
        }
        Ok(String::from_utf8(bytes)
            .unwrap_or_else(|e| e.into_bytes().iter().map(|&b| char::from(b)).collect()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tokens(text: &str) -> Result<Vec<TokenKind>, RibError> {
        let source = Arc::new(SourceName::Memory {
            label: "t.rib".into(),
            text: text.into(),
        });
        let mut lexer = Lexer::new(Box::new(std::io::Cursor::new(text.to_owned())), source);
        let mut out = Vec::new();
        loop {
            let t = lexer.next_token()?;
            if t.kind == TokenKind::Eof {
                return Ok(out);
            }
            out.push(t.kind);
        }
    }

    #[test]
    fn tokens_of_a_request() {
        let t = tokens("Sphere 1 -1.5 .5e1 [ 360 ] # comment\n\"a\\\"b\\n\\101\"").unwrap();
        assert_eq!(
            t,
            vec![
                TokenKind::Name("Sphere".into()),
                TokenKind::Num(1.0),
                TokenKind::Num(-1.5),
                TokenKind::Num(5.0),
                TokenKind::Open,
                TokenKind::Num(360.0),
                TokenKind::Close,
                TokenKind::Str("a\"b\nA".into()),
            ]
        );
    }

    #[test]
    fn errors_are_located() {
        let e = tokens("Sphere\n  1 1e999").unwrap_err();
        let at = e.location().unwrap();
        assert_eq!((at.line, at.col), (2, 5), "{e}");
        assert!(e.to_string().contains("out of range"), "{e}");
        let e = tokens("Sphere \"abc").unwrap_err();
        assert!(e.to_string().starts_with("t.rib:1:8: unterminated"), "{e}");
        let e = tokens("\u{80}").unwrap_err();
        assert!(e.to_string().contains("binary RIB"), "{e}");
        assert!(tokens("1.2.3").is_err());
    }
}
