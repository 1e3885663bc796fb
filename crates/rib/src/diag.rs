//! Located errors and warnings: `file:line:col` and a codespan excerpt of the line.
//!
//! The reader streams, so it does not keep the text it has read: a [`Location`] holds the
//! source's name, byte range, line and column, and [`RibError::report`] /
//! [`Warning::report`] read the source again up to the end of the located line (at most
//! [`MAX_EXCERPT_PREFIX`] bytes) to render the excerpt with the shading language's
//! diagnostics (`sl::diag`: codespan layout, long lines cut, control characters escaped).
//! Where that text cannot be had, the report is the one-line `file:line:col: message`.

use std::fmt;
use std::io::Read;
use std::path::PathBuf;
use std::sync::Arc;

use sl::diag::{Diagnostic, Diagnostics};
use sl::source::SourceMap;

/// Most bytes re-read from a source to show an excerpt.
pub const MAX_EXCERPT_PREFIX: u64 = 64 << 20;

/// Where RIB text comes from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum SourceName {
    /// A file (the path as opened).
    File(PathBuf),
    /// Text given in memory, with its label.
    Memory {
        /// Display name.
        label: String,
        /// The text.
        text: Arc<str>,
    },
}

impl SourceName {
    /// The name shown in messages.
    pub fn display(&self) -> String {
        match self {
            SourceName::File(p) => p.display().to_string(),
            SourceName::Memory { label, .. } => label.clone(),
        }
    }

    /// The source's text up to byte `end` (or the end of its line after `end`), if readable.
    fn prefix(&self, end: u64) -> Option<String> {
        let bytes = match self {
            SourceName::Memory { text, .. } => text.as_bytes().to_vec(),
            SourceName::File(p) => {
                let mut buf = Vec::new();
                std::fs::File::open(p)
                    .ok()?
                    .take(MAX_EXCERPT_PREFIX)
                    .read_to_end(&mut buf)
                    .ok()?;
                buf
            }
        };
        let end = usize::try_from(end).ok()?;
        if end > bytes.len() && end as u64 > MAX_EXCERPT_PREFIX {
            return None;
        }
        let stop = bytes
            .iter()
            .skip(end.min(bytes.len()))
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |k| end + k);
        let cut = &bytes[..stop.min(bytes.len())];
        Some(String::from_utf8_lossy(cut).into_owned())
    }
}

/// A position in RIB text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The source.
    pub source: Arc<SourceName>,
    /// First byte.
    pub start: u64,
    /// One past the last byte.
    pub end: u64,
    /// 1-based line.
    pub line: u32,
    /// 1-based column (in bytes).
    pub col: u32,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.source.display(), self.line, self.col)
    }
}

impl Location {
    /// The location from this one's start to `other`'s end (same source).
    pub fn to(&self, other: &Location) -> Location {
        Location {
            end: other.end.max(self.start),
            ..self.clone()
        }
    }

    /// `message` rendered at this location, as codespan shows it (or one line).
    fn report(&self, diagnostic: fn(String, Range) -> Diagnostic, message: &str) -> String {
        let Some(text) = self.source.prefix(self.end) else {
            return format!("{self}: {message}\n");
        };
        let len = text.len();
        let range = (self.start as usize).min(len)..(self.end as usize).min(len);
        let mut map = SourceMap::default();
        let file = map.add_file(self.source.display(), text);
        let mut d = diagnostic(message.to_string(), range);
        for l in &mut d.labels {
            l.file = file;
        }
        Diagnostics::new(Arc::new(map), vec![d]).render_to_string()
    }
}

type Range = std::ops::Range<usize>;

fn error_at(message: String, range: Range) -> Diagnostic {
    Diagnostic::error(message, sl::source::FileId(0), range)
}

fn warning_at(message: String, range: Range) -> Diagnostic {
    error_at(message, range).warning()
}

/// Why a RIB could not be read.
#[derive(Debug, thiserror::Error)]
pub enum RibError {
    /// A malformed or unsupported construct, a limit, or a file that could not be read, at a
    /// place in the text.
    #[error("{at}: {message}")]
    At {
        /// Where.
        at: Location,
        /// What (one line).
        message: String,
    },
    /// The top-level file could not be opened.
    #[error("{path}: {source}")]
    Open {
        /// The path given.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

impl RibError {
    /// An error at `at`.
    pub fn at(at: &Location, message: impl Into<String>) -> Self {
        RibError::At {
            at: at.clone(),
            message: message.into(),
        }
    }

    /// The location, when the error has one.
    pub fn location(&self) -> Option<&Location> {
        match self {
            RibError::At { at, .. } => Some(at),
            RibError::Open { .. } => None,
        }
    }

    /// The error with its excerpt, as `shadermaps` prints it on stderr.
    pub fn report(&self) -> String {
        match self {
            RibError::At { at, message } => at.report(error_at, message),
            RibError::Open { .. } => format!("error: {self}\n"),
        }
    }
}

/// Something read but not used (an unsupported request, option or attribute), reported once
/// per name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// Where it was first met.
    pub at: Location,
    /// What (one line).
    pub message: String,
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: warning: {}", self.at, self.message)
    }
}

impl Warning {
    /// The warning with its excerpt.
    pub fn report(&self) -> String {
        self.at.report(warning_at, &self.message)
    }
}
