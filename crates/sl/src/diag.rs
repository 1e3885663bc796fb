//! Compiler diagnostics: typed errors with labelled source ranges, rendered with
//! `codespan-reporting`.
//!
//! Every stage pushes [`Diagnostic`]s into a [`Diagnostics`] list instead of stopping at the
//! first problem, so one run reports several errors. Labels point into the *original* files
//! (resolved through the [`SourceMap`]), so rendered messages name the file, line and column
//! the user wrote, also inside `#include`d files and macro expansions.
//!
//! Invariant: a `Diagnostics` always carries the source map its labels refer to, so rendering
//! never fails; the rendered text is plain (no colour) and deterministic, fit for snapshots.

use std::ops::Range;
use std::sync::Arc;

use codespan_reporting::diagnostic as cs;
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term;

use crate::source::{FileId, SourceMap, Span};

/// How bad a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// Compilation fails.
    Error,
    /// Reported, compilation continues.
    Warning,
}

/// A source range a diagnostic points at.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Label {
    /// File of the range.
    pub file: FileId,
    /// Byte range in the original file text.
    pub range: Range<usize>,
    /// Text shown at the range.
    pub message: String,
}

/// One problem found in a shader.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// One-line summary.
    pub message: String,
    /// Primary label first, then secondary ones.
    pub labels: Vec<Label>,
    /// Extra lines printed after the snippet.
    pub notes: Vec<String>,
}

impl Diagnostic {
    /// An error with a primary label.
    pub fn error(message: impl Into<String>, file: FileId, range: Range<usize>) -> Self {
        Self {
            severity: Severity::Error,
            message: message.into(),
            labels: vec![Label {
                file,
                range,
                message: String::new(),
            }],
            notes: Vec::new(),
        }
    }

    /// An error at a preprocessed span.
    pub fn error_at(message: impl Into<String>, map: &SourceMap, span: Span) -> Self {
        let (file, range) = map.resolve(span);
        Self::error(message, file, range)
    }

    /// Same diagnostic as a warning.
    pub fn warning(mut self) -> Self {
        self.severity = Severity::Warning;
        self
    }

    /// Sets the primary label's text.
    pub fn with_label_message(mut self, message: impl Into<String>) -> Self {
        if let Some(l) = self.labels.first_mut() {
            l.message = message.into();
        }
        self
    }

    /// Adds a secondary label at a preprocessed span.
    pub fn with_secondary(
        mut self,
        map: &SourceMap,
        span: Span,
        message: impl Into<String>,
    ) -> Self {
        let (file, range) = map.resolve(span);
        self.labels.push(Label {
            file,
            range,
            message: message.into(),
        });
        self
    }

    /// Adds a note.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }
}

/// The diagnostics of one compilation, with the sources they refer to.
#[derive(Clone, Debug)]
pub struct Diagnostics {
    map: Arc<SourceMap>,
    list: Vec<Diagnostic>,
}

impl Diagnostics {
    /// Wraps a list of diagnostics with its source map.
    pub fn new(map: Arc<SourceMap>, list: Vec<Diagnostic>) -> Self {
        Self { map, list }
    }

    /// The diagnostics in report order.
    pub fn list(&self) -> &[Diagnostic] {
        &self.list
    }

    /// Number of errors (warnings excluded).
    pub fn error_count(&self) -> usize {
        self.list
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count()
    }

    /// Whether any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.error_count() > 0
    }

    /// The source map the labels refer to.
    pub fn source_map(&self) -> &SourceMap {
        &self.map
    }

    /// All diagnostics rendered as plain text (what `shadermaps sl check` prints).
    pub fn render_to_string(&self) -> String {
        let mut files = SimpleFiles::new();
        for f in self.map.files() {
            files.add(f.name.clone(), f.text.clone());
        }
        let config = term::Config::default();
        let mut out = term::termcolor::NoColor::new(Vec::<u8>::new());
        for d in &self.list {
            let sev = match d.severity {
                Severity::Error => cs::Severity::Error,
                Severity::Warning => cs::Severity::Warning,
            };
            let labels = d
                .labels
                .iter()
                .enumerate()
                .map(|(i, l)| {
                    let style = if i == 0 {
                        cs::LabelStyle::Primary
                    } else {
                        cs::LabelStyle::Secondary
                    };
                    cs::Label::new(style, l.file.0 as usize, l.range.clone())
                        .with_message(l.message.clone())
                })
                .collect();
            let diag = cs::Diagnostic::new(sev)
                .with_message(d.message.clone())
                .with_labels(labels)
                .with_notes(d.notes.clone());
            if term::emit(&mut out, &config, &files, &diag).is_err() {
                // A label outside its file (should not happen): fall back to the bare message.
                let _ = std::io::Write::write_all(
                    out.get_mut(),
                    format!("error: {}\n", d.message).as_bytes(),
                );
            }
        }
        String::from_utf8_lossy(&out.into_inner()).into_owned()
    }
}

impl std::fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render_to_string())
    }
}

impl std::error::Error for Diagnostics {}
