//! The C-style preprocessor RSL sources go through before lexing.
//!
//! Supports `#include "f"` / `#include <f>` (quoted names search the including file's folder
//! first, then the include path in order; angle names only the include path), object-like and
//! function-like `#define`, `#undef`, `#if`/`#ifdef`/`#ifndef`/`#elif`/`#else`/`#endif` with
//! integer expressions (C operators, `defined X`, `defined(X)`, unknown names are 0), `#error`,
//! and ignores `#pragma` and `#line`. Comments are removed first (replaced by spaces so byte
//! offsets are kept); directive lines may continue with a trailing backslash. Stringizing (`#`)
//! and pasting (`##`) are not supported, and a function-like macro call must close its
//! argument list on the line where it starts.
//!
//! Output keeps the line structure of each file (a directive line becomes an empty line) and
//! records every byte's origin in the [`SourceMap`], so diagnostics point at the original
//! file, line and column; macro expansions point at the invocation.
//!
//! Invariants: never panics on any input; expansion is bounded (nesting depth
//! [`MAX_EXPANSION_DEPTH`], [`MAX_EXPANSION_BYTES`] per expansion, [`MAX_INCLUDE_DEPTH`]
//! includes), so pathological macros end with a diagnostic, not a hang.

use std::collections::HashMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

use crate::diag::Diagnostic;
use crate::source::{FileId, SourceMap};

/// Deepest macro-in-macro expansion before an error.
pub const MAX_EXPANSION_DEPTH: usize = 64;
/// Largest text one macro invocation may expand to.
pub const MAX_EXPANSION_BYTES: usize = 1 << 20;
/// Deepest `#include` nesting before an error.
pub const MAX_INCLUDE_DEPTH: usize = 32;

/// Where the preprocessor reads `#include`d files from.
pub trait SourceLoader {
    /// The text of the file at `path`, or `None` if there is none.
    fn load(&self, path: &Path) -> Option<String>;
}

/// Reads files from the file system.
#[derive(Clone, Copy, Debug, Default)]
pub struct FsLoader;

impl SourceLoader for FsLoader {
    fn load(&self, path: &Path) -> Option<String> {
        std::fs::read_to_string(path).ok()
    }
}

/// In-memory files, for tests and embedded shaders.
#[derive(Clone, Debug, Default)]
pub struct MemoryLoader {
    files: HashMap<PathBuf, String>,
}

impl MemoryLoader {
    /// Adds (or replaces) a file.
    pub fn with(mut self, path: impl Into<PathBuf>, text: impl Into<String>) -> Self {
        self.files.insert(path.into(), text.into());
        self
    }
}

impl SourceLoader for MemoryLoader {
    fn load(&self, path: &Path) -> Option<String> {
        self.files.get(path).cloned()
    }
}

/// Result of preprocessing: the text for the lexer and where it came from.
#[derive(Debug)]
pub struct Preprocessed {
    /// Flat preprocessed text.
    pub text: String,
    /// Original files and the offset mapping.
    pub map: SourceMap,
    /// Problems found (errors mean the text is not trustworthy).
    pub diagnostics: Vec<Diagnostic>,
}

#[derive(Clone, Debug)]
struct Macro {
    params: Option<Vec<String>>,
    body: String,
}

#[derive(Clone, Copy, Debug)]
struct Cond {
    /// Lines in this branch are emitted (parent active and this branch taken).
    active: bool,
    /// Parent region was active.
    parent_active: bool,
    /// Some branch of this `#if` has been taken.
    taken: bool,
    /// `#else` seen.
    in_else: bool,
    /// Where the `#if` was, for "unterminated" errors.
    file: FileId,
    at: usize,
}

enum Piece {
    Text(Range<usize>),
    Expanded { text: String, src: Range<usize> },
}

/// Preprocesses `text` (the file `name`) with the given include path.
pub fn preprocess(
    name: &str,
    text: &str,
    include_paths: &[PathBuf],
    loader: &dyn SourceLoader,
) -> Preprocessed {
    let mut pp = Pp {
        loader,
        include_paths,
        macros: HashMap::new(),
        map: SourceMap::default(),
        out: String::new(),
        diags: Vec::new(),
    };
    let file = pp.map.add_file(name.to_owned(), text.to_owned());
    pp.run_file(file, Path::new(name).parent().map(Path::to_path_buf), 0);
    Preprocessed {
        text: pp.out,
        map: pp.map,
        diagnostics: pp.diags,
    }
}

struct Pp<'a> {
    loader: &'a dyn SourceLoader,
    include_paths: &'a [PathBuf],
    macros: HashMap<String, Macro>,
    map: SourceMap,
    out: String,
    diags: Vec<Diagnostic>,
}

fn is_ident_start(c: u8) -> bool {
    c.is_ascii_alphabetic() || c == b'_'
}

fn is_ident_char(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// End of the string literal starting at `i` (a `"`): one past the closing quote, or the end of
/// the line.
fn skip_string(b: &[u8], mut i: usize) -> usize {
    i += 1;
    while i < b.len() {
        match b[i] {
            b'\\' => i += 2,
            b'"' => return i + 1,
            b'\n' => return i,
            _ => i += 1,
        }
    }
    b.len()
}

/// End of the number starting at `i`.
fn skip_number(b: &[u8], mut i: usize) -> usize {
    while i < b.len() {
        let c = b[i];
        let exp_sign = (c == b'+' || c == b'-') && i > 0 && (b[i - 1] == b'e' || b[i - 1] == b'E');
        if is_ident_char(c) || c == b'.' || exp_sign {
            i += 1;
        } else {
            break;
        }
    }
    i
}

fn skip_ident(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && is_ident_char(b[i]) {
        i += 1;
    }
    i
}

/// Replaces comments by spaces (newlines kept). Returns the text and, for an unterminated
/// block comment, where it started.
fn strip_comments(text: &str) -> (String, Option<usize>) {
    let b = text.as_bytes();
    let mut out = b.to_vec();
    let mut i = 0;
    let mut unterminated = None;
    while i < b.len() {
        match b[i] {
            b'"' => i = skip_string(b, i),
            b'/' if b.get(i + 1) == Some(&b'/') => {
                while i < b.len() && b[i] != b'\n' {
                    out[i] = b' ';
                    i += 1;
                }
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                let start = i;
                out[i] = b' ';
                out[i + 1] = b' ';
                i += 2;
                loop {
                    if i >= b.len() {
                        unterminated = Some(start);
                        break;
                    }
                    if b[i] == b'*' && b.get(i + 1) == Some(&b'/') {
                        out[i] = b' ';
                        out[i + 1] = b' ';
                        i += 2;
                        break;
                    }
                    if b[i] != b'\n' {
                        out[i] = b' ';
                    }
                    i += 1;
                }
            }
            _ => i += 1,
        }
    }
    // Only ASCII bytes were replaced by ASCII spaces, but a comment may contain multi-byte
    // characters whose bytes were all blanked; either way the result is valid UTF-8.
    (String::from_utf8_lossy(&out).into_owned(), unterminated)
}

impl Pp<'_> {
    fn error(&mut self, msg: impl Into<String>, file: FileId, range: Range<usize>) {
        self.diags.push(Diagnostic::error(msg, file, range));
    }

    fn run_file(&mut self, file: FileId, dir: Option<PathBuf>, depth: usize) {
        let text = self
            .map
            .file(file)
            .map(|f| f.text.clone())
            .unwrap_or_default();
        let (stripped, unterminated) = strip_comments(&text);
        if let Some(at) = unterminated {
            self.error("unterminated block comment", file, at..at + 2);
        }
        let mut lines = Vec::new();
        let mut start = 0;
        for line in stripped.split_inclusive('\n') {
            lines.push((start, line));
            start += line.len();
        }
        let mut conds: Vec<Cond> = Vec::new();
        let mut i = 0;
        while i < lines.len() {
            let (start, line) = lines[i];
            let active = conds.iter().all(|c| c.active);
            let trimmed = line.trim_start();
            if trimmed.starts_with('#') {
                let hash = start + (line.len() - trimmed.len());
                let mut logical = String::new();
                let mut j = i;
                loop {
                    let content = lines[j].1.trim_end_matches(['\n', '\r']);
                    if let Some(c) = content.strip_suffix('\\') {
                        logical.push_str(c);
                        logical.push(' ');
                        if j + 1 < lines.len() {
                            j += 1;
                            continue;
                        }
                    } else {
                        logical.push_str(content);
                    }
                    break;
                }
                let first_line_end = start + line.trim_end().len();
                let at = hash..first_line_end.max(hash + 1);
                let body = logical.trim_start().get(1..).unwrap_or("");
                self.directive(file, at, body, &mut conds, active, dir.as_deref(), depth);
                for &(s, l) in &lines[i..=j] {
                    if l.ends_with('\n') {
                        self.emit_verbatim("\n", file, s + l.len() - 1);
                    }
                }
                i = j + 1;
            } else {
                if active {
                    self.emit_line(file, start, line);
                } else if line.ends_with('\n') {
                    self.emit_verbatim("\n", file, start + line.len() - 1);
                }
                i += 1;
            }
        }
        for c in conds {
            self.error("unterminated conditional directive", c.file, c.at..c.at + 1);
        }
    }

    fn emit_verbatim(&mut self, text: &str, file: FileId, src: usize) {
        self.map
            .push_verbatim(self.out.len(), text.len(), file, src);
        self.out.push_str(text);
    }

    fn emit_line(&mut self, file: FileId, start: usize, line: &str) {
        match self.scan_pieces(line, &mut Vec::new(), 0) {
            Ok(pieces) => {
                for p in pieces {
                    match p {
                        Piece::Text(r) => {
                            let t = &line[r.clone()];
                            self.emit_verbatim(t, file, start + r.start);
                        }
                        Piece::Expanded { text, src } => {
                            let src = start + src.start..start + src.end;
                            // Keep the expansion on one line so later lines keep their numbers.
                            let text = text.replace('\n', " ");
                            self.map
                                .push_expansion(self.out.len(), text.len(), file, src);
                            self.out.push_str(&text);
                        }
                    }
                }
            }
            Err((msg, r)) => {
                self.error(msg, file, start + r.start..start + r.end);
                if line.ends_with('\n') {
                    self.emit_verbatim("\n", file, start + line.len() - 1);
                }
            }
        }
    }

    /// Splits `s` into verbatim text and macro expansions.
    fn scan_pieces(
        &self,
        s: &str,
        disabled: &mut Vec<String>,
        depth: usize,
    ) -> Result<Vec<Piece>, (String, Range<usize>)> {
        if depth > MAX_EXPANSION_DEPTH {
            return Err(("macro expansion nested too deeply".into(), 0..s.len()));
        }
        let b = s.as_bytes();
        let mut pieces = Vec::new();
        let mut text_start = 0;
        let mut i = 0;
        while i < b.len() {
            let c = b[i];
            if c == b'"' {
                i = skip_string(b, i);
            } else if c.is_ascii_digit()
                || (c == b'.' && b.get(i + 1).is_some_and(u8::is_ascii_digit))
            {
                i = skip_number(b, i);
            } else if is_ident_start(c) {
                let j = skip_ident(b, i);
                let name = &s[i..j];
                let Some(m) = self
                    .macros
                    .get(name)
                    .filter(|_| !disabled.iter().any(|d| d == name))
                else {
                    i = j;
                    continue;
                };
                let (body, end) = match &m.params {
                    None => (m.body.clone(), j),
                    Some(params) => {
                        let mut k = j;
                        while k < b.len() && (b[k] == b' ' || b[k] == b'\t') {
                            k += 1;
                        }
                        if b.get(k) != Some(&b'(') {
                            i = j;
                            continue;
                        }
                        let (args, end) = split_args(s, k).ok_or_else(|| {
                            (format!("unterminated call of macro `{name}`"), i..j)
                        })?;
                        let args =
                            if params.is_empty() && args.len() == 1 && args[0].trim().is_empty() {
                                Vec::new()
                            } else {
                                args
                            };
                        if args.len() != params.len() {
                            return Err((
                                format!(
                                    "macro `{name}` takes {} argument(s), {} given",
                                    params.len(),
                                    args.len()
                                ),
                                i..end,
                            ));
                        }
                        let mut expanded = Vec::with_capacity(args.len());
                        for a in &args {
                            expanded.push(
                                self.expand_str(a.trim(), disabled, depth + 1)
                                    .map_err(|(m, _)| (m, i..end))?,
                            );
                        }
                        (substitute(&m.body, params, &expanded), end)
                    }
                };
                disabled.push(name.to_owned());
                let text = self.expand_str(&body, disabled, depth + 1);
                disabled.pop();
                let text = text.map_err(|(m, _)| (m, i..end))?;
                if text.len() > MAX_EXPANSION_BYTES {
                    return Err((format!("expansion of macro `{name}` is too large"), i..end));
                }
                pieces.push(Piece::Text(text_start..i));
                pieces.push(Piece::Expanded { text, src: i..end });
                text_start = end;
                i = end;
            } else {
                i += 1;
            }
        }
        pieces.push(Piece::Text(text_start..b.len()));
        Ok(pieces)
    }

    fn expand_str(
        &self,
        s: &str,
        disabled: &mut Vec<String>,
        depth: usize,
    ) -> Result<String, (String, Range<usize>)> {
        let mut out = String::new();
        for p in self.scan_pieces(s, disabled, depth)? {
            match p {
                Piece::Text(r) => out.push_str(&s[r]),
                Piece::Expanded { text, .. } => out.push_str(&text),
            }
            if out.len() > MAX_EXPANSION_BYTES {
                return Err(("macro expansion is too large".into(), 0..s.len()));
            }
        }
        Ok(out)
    }

    #[allow(clippy::too_many_arguments)]
    fn directive(
        &mut self,
        file: FileId,
        at: Range<usize>,
        body: &str,
        conds: &mut Vec<Cond>,
        active: bool,
        dir: Option<&Path>,
        depth: usize,
    ) {
        let body = body.trim();
        let b = body.as_bytes();
        let name_end = skip_ident(b, 0);
        let name = &body[..name_end];
        let rest = body[name_end..].trim();
        match name {
            "ifdef" | "ifndef" => {
                let defined = self.macros.contains_key(first_ident(rest));
                let take = defined == (name == "ifdef");
                if first_ident(rest).is_empty() {
                    self.error(format!("#{name} needs a macro name"), file, at.clone());
                }
                conds.push(Cond {
                    active: active && take,
                    parent_active: active,
                    taken: take,
                    in_else: false,
                    file,
                    at: at.start,
                });
            }
            "if" => {
                let take = active && self.eval_condition(rest, file, &at);
                conds.push(Cond {
                    active: take,
                    parent_active: active,
                    taken: take,
                    in_else: false,
                    file,
                    at: at.start,
                });
            }
            "elif" => {
                let Some(top) = conds.last().copied() else {
                    self.error("#elif without #if", file, at);
                    return;
                };
                if top.in_else {
                    self.error("#elif after #else", file, at.clone());
                }
                let take = top.parent_active && !top.taken && self.eval_condition(rest, file, &at);
                if let Some(c) = conds.last_mut() {
                    c.active = take;
                    c.taken |= take;
                }
            }
            "else" => {
                let Some(c) = conds.last_mut() else {
                    self.error("#else without #if", file, at);
                    return;
                };
                let dup = c.in_else;
                c.in_else = true;
                c.active = c.parent_active && !c.taken;
                c.taken = true;
                if dup {
                    self.error("second #else for one #if", file, at);
                }
            }
            "endif" => {
                if conds.pop().is_none() {
                    self.error("#endif without #if", file, at);
                }
            }
            _ if !active => {}
            "define" => self.define(rest, file, at),
            "undef" => {
                let n = first_ident(rest);
                if n.is_empty() {
                    self.error("#undef needs a macro name", file, at);
                } else {
                    self.macros.remove(n);
                }
            }
            "include" => self.include(rest, file, at, dir, depth),
            "error" => self.error(format!("#error {rest}"), file, at),
            "pragma" | "line" | "" => {}
            other => self.error(format!("unknown directive `#{other}`"), file, at),
        }
    }

    fn define(&mut self, rest: &str, file: FileId, at: Range<usize>) {
        let b = rest.as_bytes();
        if !b.first().copied().is_some_and(is_ident_start) {
            self.error("#define needs a macro name", file, at);
            return;
        }
        let name_end = skip_ident(b, 0);
        let name = rest[..name_end].to_owned();
        let (params, body) = if b.get(name_end) == Some(&b'(') {
            let Some(close) = rest[name_end..].find(')').map(|c| c + name_end) else {
                self.error(
                    format!("unterminated parameter list of macro `{name}`"),
                    file,
                    at,
                );
                return;
            };
            let list = rest[name_end + 1..close].trim();
            let mut params = Vec::new();
            if !list.is_empty() {
                for p in list.split(',') {
                    let p = p.trim();
                    if p.is_empty()
                        || !p.bytes().all(is_ident_char)
                        || !is_ident_start(p.as_bytes()[0])
                    {
                        self.error(format!("bad parameter `{p}` in macro `{name}`"), file, at);
                        return;
                    }
                    params.push(p.to_owned());
                }
            }
            (Some(params), rest[close + 1..].trim().to_owned())
        } else {
            (None, rest[name_end..].trim().to_owned())
        };
        self.macros.insert(name, Macro { params, body });
    }

    fn include(
        &mut self,
        rest: &str,
        file: FileId,
        at: Range<usize>,
        dir: Option<&Path>,
        depth: usize,
    ) {
        let (name, quoted) = if let Some(r) = rest.strip_prefix('"') {
            (r.split('"').next().filter(|_| r.contains('"')), true)
        } else if let Some(r) = rest.strip_prefix('<') {
            (r.split('>').next().filter(|_| r.contains('>')), false)
        } else {
            (None, false)
        };
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            self.error("#include expects \"file\" or <file>", file, at);
            return;
        };
        if depth >= MAX_INCLUDE_DEPTH {
            self.error(
                format!("#include nested more than {MAX_INCLUDE_DEPTH} deep (recursive include?)"),
                file,
                at,
            );
            return;
        }
        let mut candidates = Vec::new();
        if quoted {
            candidates.push(dir.map_or_else(|| PathBuf::from(name), |d| d.join(name)));
        }
        candidates.extend(self.include_paths.iter().map(|p| p.join(name)));
        for path in candidates {
            if let Some(text) = self.loader.load(&path) {
                let id = self.map.add_file(path.display().to_string(), text);
                let sub_dir = path.parent().map(Path::to_path_buf);
                self.run_file(id, sub_dir, depth + 1);
                return;
            }
        }
        self.error(format!("cannot find include file `{name}`"), file, at);
    }

    fn eval_condition(&mut self, expr: &str, file: FileId, at: &Range<usize>) -> bool {
        let replaced = replace_defined(expr, |n| self.macros.contains_key(n));
        let expanded = match self.expand_str(&replaced, &mut Vec::new(), 0) {
            Ok(e) => e,
            Err((m, _)) => {
                self.error(m, file, at.clone());
                return false;
            }
        };
        let mut p = CondParser {
            b: expanded.as_bytes(),
            i: 0,
        };
        match p.ternary(0).and_then(|v| {
            p.skip_ws();
            if p.i < p.b.len() {
                Err(format!(
                    "unexpected `{}` in #if expression",
                    &expanded[p.i..]
                ))
            } else {
                Ok(v)
            }
        }) {
            Ok(v) => v != 0,
            Err(m) => {
                self.error(m, file, at.clone());
                false
            }
        }
    }
}

fn first_ident(s: &str) -> &str {
    let s = s.trim_start();
    let b = s.as_bytes();
    if b.first().copied().is_some_and(is_ident_start) {
        &s[..skip_ident(b, 0)]
    } else {
        ""
    }
}

/// Splits the argument list starting at `open` (a `(`) at top-level commas. Returns the
/// arguments and one past the closing parenthesis.
fn split_args(s: &str, open: usize) -> Option<(Vec<String>, usize)> {
    let b = s.as_bytes();
    let mut depth = 0usize;
    let mut args = Vec::new();
    let mut arg_start = open + 1;
    let mut i = open;
    while i < b.len() {
        match b[i] {
            b'"' => {
                i = skip_string(b, i);
                continue;
            }
            b'(' => depth += 1,
            b')' => {
                depth -= 1;
                if depth == 0 {
                    args.push(s[arg_start..i].to_owned());
                    return Some((args, i + 1));
                }
            }
            b',' if depth == 1 => {
                args.push(s[arg_start..i].to_owned());
                arg_start = i + 1;
            }
            _ => {}
        }
        i += 1;
    }
    None
}

/// Replaces parameter names in a macro body by the (expanded) arguments.
fn substitute(body: &str, params: &[String], args: &[String]) -> String {
    let b = body.as_bytes();
    let mut out = String::with_capacity(body.len());
    let mut i = 0;
    let mut last = 0;
    while i < b.len() {
        if b[i] == b'"' {
            i = skip_string(b, i);
        } else if b[i].is_ascii_digit() {
            i = skip_number(b, i);
        } else if is_ident_start(b[i]) {
            let j = skip_ident(b, i);
            if let Some(k) = params.iter().position(|p| p == &body[i..j]) {
                out.push_str(&body[last..i]);
                out.push_str(&args[k]);
                last = j;
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out.push_str(&body[last..]);
    out
}

/// Replaces `defined NAME` and `defined(NAME)` by `1` or `0`.
fn replace_defined(s: &str, is_defined: impl Fn(&str) -> bool) -> String {
    let b = s.as_bytes();
    let mut out = String::new();
    let mut i = 0;
    let mut last = 0;
    while i < b.len() {
        if is_ident_start(b[i]) {
            let j = skip_ident(b, i);
            if &s[i..j] == "defined" {
                let rest = &s[j..];
                let trimmed = rest.trim_start();
                let (name, consumed) = if let Some(r) = trimmed.strip_prefix('(') {
                    let n = first_ident(r);
                    let after = r.trim_start()[n.len()..].trim_start();
                    match after.strip_prefix(')') {
                        Some(a) => (n, s.len() - a.len()),
                        None => (n, s.len() - after.len()),
                    }
                } else {
                    let n = first_ident(trimmed);
                    (n, s.len() - trimmed.len() + n.len())
                };
                out.push_str(&s[last..i]);
                out.push_str(if is_defined(name) { " 1 " } else { " 0 " });
                last = consumed;
                i = consumed;
                continue;
            }
            i = j;
        } else {
            i += 1;
        }
    }
    out.push_str(&s[last.min(s.len())..]);
    out
}

/// Integer expression evaluator for `#if` (C precedence, wrapping arithmetic).
struct CondParser<'a> {
    b: &'a [u8],
    i: usize,
}

impl CondParser<'_> {
    fn skip_ws(&mut self) {
        while self.i < self.b.len() && self.b[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }

    fn eat(&mut self, op: &str) -> bool {
        self.skip_ws();
        let ob = op.as_bytes();
        if self.b[self.i..].starts_with(ob) {
            // Do not take `<` from `<<` or `<=`, `&` from `&&`, etc.
            let next = self.b.get(self.i + ob.len()).copied();
            let longer = matches!(
                (op, next),
                ("<", Some(b'<' | b'='))
                    | (">", Some(b'>' | b'='))
                    | ("&", Some(b'&'))
                    | ("|", Some(b'|'))
                    | ("!", Some(b'='))
                    | ("=", Some(b'='))
            );
            if !longer {
                self.i += ob.len();
                return true;
            }
        }
        false
    }

    fn ternary(&mut self, depth: usize) -> Result<i64, String> {
        if depth > 200 {
            return Err("#if expression nested too deeply".into());
        }
        let c = self.binary(0, depth)?;
        if self.eat("?") {
            let a = self.ternary(depth + 1)?;
            if !self.eat(":") {
                return Err("expected `:` in #if expression".into());
            }
            let b = self.ternary(depth + 1)?;
            return Ok(if c != 0 { a } else { b });
        }
        Ok(c)
    }

    fn binary(&mut self, level: usize, depth: usize) -> Result<i64, String> {
        const LEVELS: &[&[&str]] = &[
            &["||"],
            &["&&"],
            &["|"],
            &["^"],
            &["&"],
            &["==", "!="],
            &["<=", ">=", "<", ">"],
            &["<<", ">>"],
            &["+", "-"],
            &["*", "/", "%"],
        ];
        if level == LEVELS.len() {
            return self.unary(depth);
        }
        let mut lhs = self.binary(level + 1, depth)?;
        'outer: loop {
            for op in LEVELS[level] {
                if self.eat(op) {
                    let rhs = self.binary(level + 1, depth)?;
                    lhs = match *op {
                        "||" => i64::from(lhs != 0 || rhs != 0),
                        "&&" => i64::from(lhs != 0 && rhs != 0),
                        "|" => lhs | rhs,
                        "^" => lhs ^ rhs,
                        "&" => lhs & rhs,
                        "==" => i64::from(lhs == rhs),
                        "!=" => i64::from(lhs != rhs),
                        "<=" => i64::from(lhs <= rhs),
                        ">=" => i64::from(lhs >= rhs),
                        "<" => i64::from(lhs < rhs),
                        ">" => i64::from(lhs > rhs),
                        "<<" => lhs.wrapping_shl((rhs & 63) as u32),
                        ">>" => lhs.wrapping_shr((rhs & 63) as u32),
                        "+" => lhs.wrapping_add(rhs),
                        "-" => lhs.wrapping_sub(rhs),
                        "*" => lhs.wrapping_mul(rhs),
                        _ => {
                            if rhs == 0 {
                                return Err("division by zero in #if expression".into());
                            }
                            if *op == "/" {
                                lhs.wrapping_div(rhs)
                            } else {
                                lhs.wrapping_rem(rhs)
                            }
                        }
                    };
                    continue 'outer;
                }
            }
            return Ok(lhs);
        }
    }

    fn unary(&mut self, depth: usize) -> Result<i64, String> {
        if depth > 200 {
            return Err("#if expression nested too deeply".into());
        }
        if self.eat("!") {
            return Ok(i64::from(self.unary(depth + 1)? == 0));
        }
        if self.eat("-") {
            return Ok(self.unary(depth + 1)?.wrapping_neg());
        }
        if self.eat("+") {
            return self.unary(depth + 1);
        }
        if self.eat("~") {
            return Ok(!self.unary(depth + 1)?);
        }
        if self.eat("(") {
            let v = self.ternary(depth + 1)?;
            if !self.eat(")") {
                return Err("expected `)` in #if expression".into());
            }
            return Ok(v);
        }
        self.skip_ws();
        let start = self.i;
        let c = self.b.get(self.i).copied();
        match c {
            Some(c) if c.is_ascii_digit() => {
                self.i = skip_number(self.b, self.i);
                let text = String::from_utf8_lossy(&self.b[start..self.i]).into_owned();
                let t = text.trim_end_matches(['u', 'U', 'l', 'L']);
                let parsed = if let Some(h) = t.strip_prefix("0x").or_else(|| t.strip_prefix("0X"))
                {
                    i64::from_str_radix(h, 16)
                } else if t.len() > 1 && t.starts_with('0') {
                    i64::from_str_radix(&t[1..], 8)
                } else {
                    t.parse()
                };
                parsed.map_err(|_| format!("bad integer `{text}` in #if expression"))
            }
            Some(c) if is_ident_start(c) => {
                self.i = skip_ident(self.b, self.i);
                Ok(0)
            }
            None => Err("#if expression ends early".into()),
            Some(_) => Err(format!(
                "unexpected `{}` in #if expression",
                String::from_utf8_lossy(&self.b[start..])
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(files: &[(&str, &str)]) -> Preprocessed {
        let mut loader = MemoryLoader::default();
        for (p, t) in files {
            loader = loader.with(*p, *t);
        }
        let main = files[0];
        preprocess(main.0, main.1, &[PathBuf::from("inc")], &loader)
    }

    fn ok(src: &str) -> String {
        let p = run(&[("main.sl", src)]);
        assert!(p.diagnostics.is_empty(), "{:?}", p.diagnostics);
        p.text
    }

    #[test]
    fn object_and_function_macros() {
        assert_eq!(ok("#define A 3\nx = A + A;\n"), "\nx = 3 + 3;\n");
        assert_eq!(
            ok("#define SQ(x) ((x)*(x))\ny = SQ(a+1);\n"),
            "\ny = ((a+1)*(a+1));\n"
        );
        assert_eq!(ok("#define F(a, b) a-b\nF(F(1,2), 3)\n"), "\n1-2-3\n");
        assert_eq!(ok("#define F(x) x\nF\n"), "\nF\n");
        // Self reference does not recurse.
        assert_eq!(ok("#define X X+1\nX\n"), "\nX+1\n");
        assert_eq!(
            ok("#define A B\n#define B 7\nA\n#undef B\nA\n"),
            "\n\n7\n\nB\n"
        );
        // Strings and comments are left alone.
        assert_eq!(
            ok("#define A 1\n\"A\" /* A */ // A\n"),
            format!("\n\"A\"{}\n", " ".repeat(13))
        );
    }

    #[test]
    fn conditionals() {
        let src = "#define ONE 1\n#if ONE && !defined(TWO)\na\n#elif 1\nb\n#else\nc\n#endif\n\
                   #ifdef ONE\nd\n#endif\n#ifndef ONE\ne\n#else\nf\n#endif\n\
                   #if (2 + 3) * 2 == 10 ? defined ONE : 0\ng\n#endif\n#if 0\n#error no\n#endif\n";
        let t = ok(src);
        let kept: Vec<&str> = t.lines().filter(|l| !l.is_empty()).collect();
        assert_eq!(kept, ["a", "d", "f", "g"]);
        assert_eq!(t.lines().count(), src.lines().count());
    }

    #[test]
    fn includes_and_source_map() {
        let p = run(&[
            ("dir/main.sl", "#include \"lib.h\"\nb\n"),
            ("dir/lib.h", "#define B 2\nlib\n"),
            ("inc/sys.h", "sys\n"),
        ]);
        assert!(p.diagnostics.is_empty(), "{:?}", p.diagnostics);
        assert_eq!(p.text, "\nlib\n\nb\n");
        let at = p.text.find("lib").unwrap();
        let (file, range) = p.map.resolve(crate::source::Span::new(at, at + 3));
        assert_eq!(p.map.file(file).unwrap().name, "dir/lib.h");
        assert_eq!(p.map.line_col(file, range.start), (2, 1));
        let p = run(&[("main.sl", "#include <sys.h>\n"), ("inc/sys.h", "sys\n")]);
        assert_eq!(p.text, "sys\n\n");
    }

    #[test]
    fn errors_are_reported_not_panics() {
        for src in [
            "#include \"missing.h\"\n",
            "#if 1/0\n#endif\n",
            "#endif\n",
            "#else\n",
            "#if 1\n",
            "#define F(x) x\nF(1\n",
            "#define F(x) x\nF(1,2)\n",
            "#bogus\n",
            "/* open",
            "#error stop here\n",
            "#define\n",
            "#if (1\n#endif\n",
        ] {
            let p = run(&[("main.sl", src)]);
            assert!(!p.diagnostics.is_empty(), "no error for {src:?}");
        }
        let p = run(&[("main.sl", "#include \"main.sl\"\n")]);
        assert!(p.diagnostics.iter().any(|d| d.message.contains("nested")));
        // Exponential macros are cut off.
        let mut src = String::from("#define A0 x\n");
        for i in 1..40 {
            src.push_str(&format!("#define A{i} A{} A{}\n", i - 1, i - 1));
        }
        src.push_str("A39\n");
        let p = run(&[("main.sl", &src)]);
        assert!(!p.diagnostics.is_empty());
    }

    #[test]
    fn macro_expansion_maps_to_invocation() {
        let p = run(&[("main.sl", "#define C color(1,0,0)\nCi = C;\n")]);
        let at = p.text.find("color").unwrap();
        let (file, range) = p.map.resolve(crate::source::Span::new(at, at + 5));
        assert_eq!(&p.map.file(file).unwrap().text[range], "C");
    }
}
