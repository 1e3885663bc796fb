//! The request stream of a RIB file: tokens grouped into requests, `Declare` applied, and
//! `ReadArchive` expanded in place.
//!
//! An archive name resolves against the directory of the file that reads it, then the
//! `Option "searchpath" "archive"` entries (`:`-separated, `&` the previous value). Archives
//! nest at most [`MAX_ARCHIVE_DEPTH`] deep; an archive that is already open further up (a
//! cycle, found by canonical path) is an error naming the chain. Files are regular files of
//! at most [`MAX_FILE_BYTES`], checked before reading.

use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::diag::{Location, RibError, SourceName};
use crate::lexer::{Lexer, Token, TokenKind};
use crate::param::{Arg, Declarations, Values};
use crate::request::{RawRequest, Request};
use crate::{MAX_ARCHIVE_DEPTH, MAX_ARGUMENTS, MAX_ARRAY_VALUES, MAX_DECLARATIONS, MAX_FILE_BYTES};

/// One open source: its lexer, the token read ahead, where it lives.
struct Open {
    lexer: Lexer,
    ahead: Option<Token>,
    /// Canonical path (files only), for cycle detection.
    canonical: Option<PathBuf>,
    /// Directory relative names resolve in.
    dir: PathBuf,
}

/// Reads requests from a RIB file and the archives it reads.
pub struct RibReader {
    stack: Vec<Open>,
    declarations: Declarations,
    archive_path: Vec<PathBuf>,
    /// Numbers and strings read so far (all requests).
    values: u64,
}

impl RibReader {
    /// Opens a RIB file.
    pub fn open(path: &Path) -> Result<Self, RibError> {
        let open = open_file(path, None)?;
        Ok(Self::with(open))
    }

    /// Reads RIB text held in memory, named `label` in messages (archives resolve from the
    /// current directory).
    pub fn from_text(label: &str, text: &str) -> Self {
        let text: Arc<str> = text.into();
        let source = Arc::new(SourceName::Memory {
            label: label.to_string(),
            text: text.clone(),
        });
        let bytes = text.as_bytes().to_vec();
        Self::with(Open {
            lexer: Lexer::new(Box::new(std::io::Cursor::new(bytes)), source),
            ahead: None,
            canonical: None,
            dir: PathBuf::from("."),
        })
    }

    fn with(open: Open) -> Self {
        RibReader {
            stack: vec![open],
            declarations: Declarations::default(),
            archive_path: Vec::new(),
            values: 0,
        }
    }

    /// Numbers and strings read so far.
    pub fn values_read(&self) -> u64 {
        self.values
    }

    /// Directory of the top-level source (where relative names in it resolve).
    pub fn base_dir(&self) -> &Path {
        self.stack
            .first()
            .map_or(Path::new("."), |o| o.dir.as_path())
    }

    fn token(&mut self) -> Result<Token, RibError> {
        let top = self.stack.last_mut().expect("callers check the stack");
        match top.ahead.take() {
            Some(t) => Ok(t),
            None => top.lexer.next_token(),
        }
    }

    fn put_back(&mut self, t: Token) {
        if let Some(top) = self.stack.last_mut() {
            top.ahead = Some(t);
        }
    }

    /// The next request with the location of its name, or `None` at the end of the file.
    pub fn next_request(&mut self) -> Result<Option<(Request, Location)>, RibError> {
        loop {
            if self.stack.is_empty() {
                return Ok(None);
            }
            let t = self.token()?;
            let name = match t.kind {
                TokenKind::Eof => {
                    self.stack.pop();
                    continue;
                }
                TokenKind::Name(name) => name,
                other => {
                    return Err(RibError::at(
                        &t.at,
                        format!("expected a request name, found {}", describe(&other)),
                    ))
                }
            };
            let (args, locs) = self.arguments(&t.at)?;
            if name == "ReadArchive" {
                self.read_archive(&t.at, args, &locs)?;
                continue;
            }
            let raw = RawRequest {
                name: &name,
                at: &t.at,
                args,
                locs,
            };
            let request = raw.check(&self.declarations)?;
            match &request {
                Request::Declare(n, d) if !self.declarations.declare(n, *d) => {
                    return Err(RibError::at(
                        &t.at,
                        format!("Declare: more than {MAX_DECLARATIONS} names declared"),
                    ));
                }
                Request::Option(o, params) if o == "searchpath" => {
                    if let Some(Values::Strings(v)) = params.get("archive").map(|p| &p.values) {
                        let previous = std::mem::take(&mut self.archive_path);
                        self.archive_path = search_path(v.first().map_or("", |s| s), &previous);
                    }
                }
                _ => {}
            }
            return Ok(Some((request, t.at)));
        }
    }

    /// The arguments after a request name, up to the next name or the end of the source.
    fn arguments(&mut self, at: &Location) -> Result<(Vec<Arg>, Vec<Location>), RibError> {
        let (mut args, mut locs) = (Vec::new(), Vec::new());
        loop {
            let t = self.token()?;
            let arg = match t.kind {
                TokenKind::Name(_) | TokenKind::Eof => {
                    self.put_back(t);
                    return Ok((args, locs));
                }
                TokenKind::Num(x) => Arg::Num(x),
                TokenKind::Str(s) => Arg::Str(s),
                TokenKind::Open => self.array(&t.at)?,
                TokenKind::Close => return Err(RibError::at(&t.at, "']' without '['")),
            };
            if args.len() >= MAX_ARGUMENTS {
                return Err(RibError::at(
                    at,
                    format!("request has more than {MAX_ARGUMENTS} arguments"),
                ));
            }
            self.values += arg.len().max(1) as u64;
            args.push(arg);
            locs.push(t.at);
        }
    }

    fn array(&mut self, open: &Location) -> Result<Arg, RibError> {
        let (mut nums, mut strs) = (Vec::new(), Vec::new());
        loop {
            let t = self.token()?;
            match t.kind {
                TokenKind::Close => break,
                TokenKind::Num(x) if strs.is_empty() => nums.push(x),
                TokenKind::Str(s) if nums.is_empty() => strs.push(s),
                TokenKind::Num(_) | TokenKind::Str(_) => {
                    return Err(RibError::at(&t.at, "array mixes numbers and strings"))
                }
                TokenKind::Open => return Err(RibError::at(&t.at, "arrays do not nest")),
                TokenKind::Name(_) | TokenKind::Eof => {
                    return Err(RibError::at(open, "'[' is never closed"))
                }
            }
            if nums.len() + strs.len() > MAX_ARRAY_VALUES {
                return Err(RibError::at(
                    open,
                    format!("array has more than {MAX_ARRAY_VALUES} values"),
                ));
            }
        }
        Ok(if strs.is_empty() {
            Arg::Nums(nums)
        } else {
            Arg::Strs(strs)
        })
    }

    fn read_archive(
        &mut self,
        at: &Location,
        args: Vec<Arg>,
        locs: &[Location],
    ) -> Result<(), RibError> {
        let name = match args.as_slice() {
            [Arg::Str(s)] => s.clone(),
            _ => return Err(RibError::at(at, "ReadArchive: expected one file name")),
        };
        let at = locs.first().map_or(at, |l| l);
        if self.stack.len() > MAX_ARCHIVE_DEPTH {
            return Err(RibError::at(
                at,
                format!("ReadArchive nests deeper than {MAX_ARCHIVE_DEPTH} archives"),
            ));
        }
        let dir = self.stack.last().map(|o| o.dir.clone()).unwrap_or_default();
        let mut candidates = std::iter::once(dir)
            .chain(self.archive_path.iter().cloned())
            .map(|d| d.join(&name));
        let path = candidates
            .find(|p| p.is_file())
            .ok_or_else(|| RibError::at(at, format!("ReadArchive: no archive {name:?} found")))?;
        let open = open_file(&path, Some(at))?;
        if let Some(c) = &open.canonical {
            if let Some(k) = self
                .stack
                .iter()
                .position(|o| o.canonical.as_ref() == Some(c))
            {
                let chain: Vec<String> = self.stack[k..]
                    .iter()
                    .map(|o| o.lexer.source().display())
                    .chain(std::iter::once(path.display().to_string()))
                    .collect();
                return Err(RibError::at(
                    at,
                    format!("ReadArchive cycle: {}", chain.join(" → ")),
                ));
            }
        }
        self.stack.push(open);
        Ok(())
    }
}

/// A search path's entries: `:`-separated, `&` the previous value, `@` (the default) nothing.
fn search_path(text: &str, previous: &[PathBuf]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in text.split(':').filter(|e| !e.is_empty()) {
        match entry {
            "&" => out.extend(previous.iter().cloned()),
            "@" => {}
            e => out.push(PathBuf::from(e)),
        }
    }
    out
}

fn describe(kind: &TokenKind) -> String {
    match kind {
        TokenKind::Num(x) => format!("the number {x}"),
        TokenKind::Str(s) => format!("the string {s:?}"),
        TokenKind::Open => "'['".into(),
        TokenKind::Close => "']'".into(),
        TokenKind::Name(n) => n.clone(),
        TokenKind::Eof => "the end of the file".into(),
    }
}

/// Opens a RIB file for reading (regular file, size limit), located at `at` when an archive.
fn open_file(path: &Path, at: Option<&Location>) -> Result<Open, RibError> {
    let fail = |message: String, source: std::io::Error| match at {
        Some(at) => RibError::at(at, format!("{}: {message}", path.display())),
        None => RibError::Open {
            path: path.to_path_buf(),
            source,
        },
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(e.to_string(), e))?;
    if !meta.is_file() {
        let e = std::io::Error::other("not a regular file");
        return Err(fail(e.to_string(), e));
    }
    if meta.len() > MAX_FILE_BYTES {
        let e = std::io::Error::other(format!(
            "{} bytes is more than the {MAX_FILE_BYTES} a RIB file may have",
            meta.len()
        ));
        return Err(fail(e.to_string(), e));
    }
    let file = std::fs::File::open(path).map_err(|e| fail(e.to_string(), e))?;
    let canonical = path.canonicalize().ok();
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    Ok(Open {
        lexer: Lexer::new(
            Box::new(BufReader::new(file)),
            Arc::new(SourceName::File(path.to_path_buf())),
        ),
        ahead: None,
        canonical,
        dir,
    })
}
