//! The C-style preprocessor RSL sources go through before lexing.
//!
//! Supports `#include "f"` / `#include <f>` (quoted names search the including file's folder
//! first, then the include path in order; angle names only the include path), object-like and
//! function-like `#define`, `#undef`, `#if`/`#ifdef`/`#ifndef`/`#elif`/`#else`/`#endif` with
//! integer expressions (C operators, `defined X`, `defined(X)`, unknown names are 0), `#error`,
//! `#pragma once`, and ignores other `#pragma`s and `#line`. Comments are removed first
//! (replaced by spaces so byte offsets are kept); directive lines may continue with a trailing
//! backslash; a function-like macro call may spread its arguments over up to
//! [`MAX_MACRO_CALL_LINES`] lines. Stringizing (`#`) and pasting (`##`) are not supported.
//!
//! The include sandbox (the rules of the renderer's `texture()`): a name resolves only inside
//! a *search directory* — the main file's folder or a directory of the include path. Absolute
//! names are refused; a quoted name is first tried relative to the including file's folder but
//! must stay inside the search directory that file was found in; every candidate is
//! canonicalised ([`SourceLoader::canonicalize`]), so neither `..` nor a symbolic link can
//! leave its search directory. Only regular text files of bounded size are read
//! ([`crate::source::read_source`]); a file refused for what it is (device, binary, too large,
//! outside the path) is named, never shown.
//!
//! Output keeps the line structure of each file (a directive line becomes an empty line) and
//! records every byte's origin in the [`SourceMap`], so diagnostics point at the original
//! file, line and column; macro expansions point at the invocation.
//!
//! Invariants: never panics on any input; expansion is bounded (nesting depth
//! [`MAX_EXPANSION_DEPTH`], [`MAX_EXPANSION_BYTES`] per expansion, [`MAX_INCLUDE_DEPTH`]
//! nested includes, [`MAX_INCLUDES`] includes and [`MAX_PREPROCESSED_BYTES`] of text in all), so
//! pathological macros and include bombs end with one diagnostic, not a hang.

use std::collections::{HashMap, HashSet};
use std::ops::Range;
use std::path::{Component, Path, PathBuf};

use crate::diag::Diagnostic;
use crate::source::{read_source, FileId, ReadError, SourceMap};

/// Deepest macro-in-macro expansion before an error.
pub const MAX_EXPANSION_DEPTH: usize = 64;
/// Largest text one macro invocation may expand to.
pub const MAX_EXPANSION_BYTES: usize = 1 << 20;
/// Deepest `#include` nesting before an error.
pub const MAX_INCLUDE_DEPTH: usize = 32;
/// Most `#include`s one compilation may perform.
pub const MAX_INCLUDES: usize = 1000;
/// Most text one compilation may read (all files) or produce (the preprocessed text).
pub const MAX_PREPROCESSED_BYTES: usize = 16 << 20;
/// Most lines the arguments of one function-like macro call may spread over.
pub const MAX_MACRO_CALL_LINES: usize = 64;

/// Where the preprocessor reads `#include`d files from.
pub trait SourceLoader {
    /// `path` with `.`, `..` and symbolic links resolved, or `None` if it does not exist.
    fn canonicalize(&self, path: &Path) -> Option<PathBuf>;
    /// The text of the file at `path` (a path [`SourceLoader::canonicalize`] returned).
    fn load(&self, path: &Path) -> Result<String, ReadError>;
}

/// Reads files from the file system ([`read_source`]).
#[derive(Clone, Copy, Debug, Default)]
pub struct FsLoader;

impl SourceLoader for FsLoader {
    fn canonicalize(&self, path: &Path) -> Option<PathBuf> {
        std::fs::canonicalize(path).ok()
    }

    fn load(&self, path: &Path) -> Result<String, ReadError> {
        read_source(path)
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
    /// Lexical: `.` dropped, `..` removes the component before it (there are no links).
    fn canonicalize(&self, path: &Path) -> Option<PathBuf> {
        let mut out = PathBuf::new();
        for c in path.components() {
            match c {
                Component::CurDir => {}
                Component::ParentDir if out.file_name().is_some() => {
                    out.pop();
                }
                c => out.push(c),
            }
        }
        Some(out)
    }

    fn load(&self, path: &Path) -> Result<String, ReadError> {
        self.files.get(path).cloned().ok_or(ReadError::NotFound)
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

/// Where a file being preprocessed came from, for its `#include`s.
#[derive(Clone, Debug, Default)]
struct Origin {
    /// Its folder (as named), where quoted includes are looked up first.
    dir: PathBuf,
    /// The search directory it was found in, which its quoted includes may not leave.
    root: PathBuf,
    /// Its canonical path, for `#pragma once` (`None` for text without a file).
    canonical: Option<PathBuf>,
    /// `#include` nesting depth.
    depth: usize,
}

/// A macro expansion failure.
struct ExpandError {
    message: String,
    /// Where, relative to the scanned text.
    at: Range<usize>,
    /// A function-like macro call whose argument list is still open at the end of the text
    /// (more lines may close it).
    open_call: bool,
}

impl ExpandError {
    fn new(message: impl Into<String>, at: Range<usize>) -> Self {
        Self {
            message: message.into(),
            at,
            open_call: false,
        }
    }

    /// The same error at another range (an enclosing invocation).
    fn at(self, at: Range<usize>) -> Self {
        Self { at, ..self }
    }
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
        macros: HashMap::from([(
            "PI".to_owned(),
            Macro {
                params: None,
                body: "3.14159265358979323846".to_owned(),
            },
        )]),
        map: SourceMap::default(),
        out: String::new(),
        diags: Vec::new(),
        once: HashSet::new(),
        includes: 0,
        read_bytes: text.len(),
        stopped: false,
    };
    let file = pp.map.add_file(name.to_owned(), text.to_owned());
    let dir = Path::new(name)
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default();
    let origin = Origin {
        root: if dir.as_os_str().is_empty() {
            PathBuf::from(".")
        } else {
            dir.clone()
        },
        canonical: loader.canonicalize(Path::new(name)),
        dir,
        depth: 0,
    };
    pp.run_file(file, &origin);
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
    /// Canonical paths of files that said `#pragma once`.
    once: HashSet<PathBuf>,
    /// `#include`s performed.
    includes: usize,
    /// Bytes of all files read.
    read_bytes: usize,
    /// A limit of the whole compilation was hit (reported once): nothing more is processed.
    stopped: bool,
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

    /// Reports a limit of the whole compilation and stops preprocessing.
    fn stop(&mut self, msg: impl Into<String>, file: FileId, range: Range<usize>) {
        if !self.stopped {
            self.error(msg, file, range);
            self.stopped = true;
        }
    }

    fn run_file(&mut self, file: FileId, origin: &Origin) {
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
            if self.stopped {
                return;
            }
            let (start, line) = lines[i];
            if self.out.len() > MAX_PREPROCESSED_BYTES {
                let msg = format!("the preprocessed shader exceeds {MAX_PREPROCESSED_BYTES} bytes");
                self.stop(msg, file, start..start + line.trim_end().len());
                return;
            }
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
                self.directive(file, at, body, &mut conds, active, origin);
                for &(s, l) in &lines[i..=j] {
                    if l.ends_with('\n') {
                        self.emit_verbatim("\n", file, s + l.len() - 1);
                    }
                }
                i = j + 1;
            } else if active {
                i = self.emit_lines(file, &stripped, &lines, i);
            } else {
                if line.ends_with('\n') {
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

    /// Emits line `i` with its macros expanded, together with the following lines while a
    /// macro call's argument list is open (never past a directive line). Returns the index of
    /// the next line to process.
    fn emit_lines(
        &mut self,
        file: FileId,
        stripped: &str,
        lines: &[(usize, &str)],
        i: usize,
    ) -> usize {
        let start = lines[i].0;
        let mut j = i;
        loop {
            let end = lines[j].0 + lines[j].1.len();
            let chunk = &stripped[start..end];
            match self.scan_pieces(chunk, &mut Vec::new(), 0) {
                Err(e)
                    if e.open_call
                        && j + 1 < lines.len()
                        && j + 1 - i < MAX_MACRO_CALL_LINES
                        && !lines[j + 1].1.trim_start().starts_with('#') =>
                {
                    j += 1;
                }
                Ok(pieces) => {
                    self.emit_pieces(file, start, chunk, pieces);
                    return j + 1;
                }
                Err(e) => {
                    let line = lines[i].1;
                    self.error(e.message, file, start + e.at.start..start + e.at.end);
                    if line.ends_with('\n') {
                        self.emit_verbatim("\n", file, start + line.len() - 1);
                    }
                    return i + 1;
                }
            }
        }
    }

    /// Emits scanned text: verbatim pieces byte for byte; an expansion on one line, followed
    /// by the newlines of its invocation, so later lines keep their numbers.
    fn emit_pieces(&mut self, file: FileId, start: usize, line: &str, pieces: Vec<Piece>) {
        {
            {
                for p in pieces {
                    match p {
                        Piece::Text(r) => {
                            let t = &line[r.clone()];
                            self.emit_verbatim(t, file, start + r.start);
                        }
                        Piece::Expanded { text, src } => {
                            let text = text.replace('\n', " ");
                            let at = start + src.start..start + src.end;
                            self.map
                                .push_expansion(self.out.len(), text.len(), file, at);
                            self.out.push_str(&text);
                            for (k, _) in line[src.clone()].match_indices('\n') {
                                self.emit_verbatim("\n", file, start + src.start + k);
                            }
                        }
                    }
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
    ) -> Result<Vec<Piece>, ExpandError> {
        if depth > MAX_EXPANSION_DEPTH {
            return Err(ExpandError::new(
                "macro expansion nested too deeply",
                0..s.len(),
            ));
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
                        let (args, end) = split_args(s, k).ok_or_else(|| ExpandError {
                            open_call: true,
                            ..ExpandError::new(format!("unterminated call of macro `{name}`"), i..j)
                        })?;
                        let args =
                            if params.is_empty() && args.len() == 1 && args[0].trim().is_empty() {
                                Vec::new()
                            } else {
                                args
                            };
                        if args.len() != params.len() {
                            return Err(ExpandError::new(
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
                                    .map_err(|e| e.at(i..end))?,
                            );
                        }
                        (substitute(&m.body, params, &expanded), end)
                    }
                };
                disabled.push(name.to_owned());
                let text = self.expand_str(&body, disabled, depth + 1);
                disabled.pop();
                let text = text.map_err(|e| e.at(i..end))?;
                if text.len() > MAX_EXPANSION_BYTES {
                    return Err(ExpandError::new(
                        format!("expansion of macro `{name}` is too large"),
                        i..end,
                    ));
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
    ) -> Result<String, ExpandError> {
        let mut out = String::new();
        for p in self.scan_pieces(s, disabled, depth)? {
            match p {
                Piece::Text(r) => out.push_str(&s[r]),
                Piece::Expanded { text, .. } => out.push_str(&text),
            }
            if out.len() > MAX_EXPANSION_BYTES {
                return Err(ExpandError::new("macro expansion is too large", 0..s.len()));
            }
        }
        Ok(out)
    }

    fn directive(
        &mut self,
        file: FileId,
        at: Range<usize>,
        body: &str,
        conds: &mut Vec<Cond>,
        active: bool,
        origin: &Origin,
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
            "include" => self.include(rest, file, at, origin),
            "error" => self.error(format!("#error {rest}"), file, at),
            "pragma" if rest == "once" => {
                if let Some(c) = &origin.canonical {
                    self.once.insert(c.clone());
                }
            }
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

    fn include(&mut self, rest: &str, file: FileId, at: Range<usize>, origin: &Origin) {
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
        if origin.depth >= MAX_INCLUDE_DEPTH {
            self.stop(
                format!("#include nested more than {MAX_INCLUDE_DEPTH} deep (recursive include?)"),
                file,
                at,
            );
            return;
        }
        if self.includes >= MAX_INCLUDES {
            let msg =
                format!("more than {MAX_INCLUDES} #includes (an include loop without a guard?)");
            self.stop(msg, file, at);
            return;
        }
        self.includes += 1;
        let outside = || format!("include file `{name}` is outside the shader search path");
        if Path::new(name).has_root() {
            self.error(
                format!("{} (absolute names are not allowed)", outside()),
                file,
                at,
            );
            return;
        }
        // (search directory, candidate) pairs in search order.
        let mut candidates = Vec::new();
        if quoted {
            candidates.push((origin.root.clone(), origin.dir.join(name)));
        }
        candidates.extend(self.include_paths.iter().map(|p| (p.clone(), p.join(name))));
        let mut left_path = false;
        for (root, path) in candidates {
            let (Some(root_c), Some(canonical)) = (
                self.loader.canonicalize(&root),
                self.loader.canonicalize(&path),
            ) else {
                continue;
            };
            if !canonical.starts_with(&root_c) {
                left_path = true;
                continue;
            }
            if self.once.contains(&canonical) {
                return;
            }
            let text = match self.loader.load(&canonical) {
                Ok(t) => t,
                Err(ReadError::NotFound) => continue,
                Err(e) => {
                    self.error(format!("cannot read include file `{name}`: {e}"), file, at);
                    return;
                }
            };
            self.read_bytes += text.len();
            if self.read_bytes > MAX_PREPROCESSED_BYTES {
                let msg = format!("the included files exceed {MAX_PREPROCESSED_BYTES} bytes");
                self.stop(msg, file, at);
                return;
            }
            let id = self.map.add_file(path.display().to_string(), text);
            let sub = Origin {
                dir: path.parent().map(Path::to_path_buf).unwrap_or_default(),
                root,
                canonical: Some(canonical),
                depth: origin.depth + 1,
            };
            self.run_file(id, &sub);
            return;
        }
        let msg = if left_path {
            outside()
        } else {
            format!("cannot find include file `{name}` on the shader search path")
        };
        self.error(msg, file, at);
    }

    fn eval_condition(&mut self, expr: &str, file: FileId, at: &Range<usize>) -> bool {
        let replaced = replace_defined(expr, |n| self.macros.contains_key(n));
        let expanded = match self.expand_str(&replaced, &mut Vec::new(), 0) {
            Ok(e) => e,
            Err(e) => {
                self.error(e.message, file, at.clone());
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
