//! Compiler diagnostics: typed errors with labelled source ranges, rendered with
//! `codespan-reporting`.
//!
//! Every stage pushes [`Diagnostic`]s into a [`Diagnostics`] list instead of stopping at the
//! first problem, so one run reports several errors. Labels point into the *original* files
//! (resolved through the [`SourceMap`]), so rendered messages name the file, line and column
//! the user wrote, also inside `#include`d files and macro expansions.
//!
//! Output stays small whatever the input: at most [`MAX_REPORTED`] diagnostics are kept (the
//! rest are counted, "N more errors"), and each shows only its labels' lines, long lines cut
//! around the label and control characters escaped ([`excerpt`]).
//!
//! Invariant: a `Diagnostics` always carries the source map its labels refer to, so rendering
//! never fails; the rendered text is plain (no colour) and deterministic, fit for snapshots.

use std::ops::Range;
use std::sync::Arc;

use codespan_reporting::diagnostic as cs;
use codespan_reporting::term;

use crate::source::{FileId, SourceMap, Span};

pub mod excerpt;

/// Most diagnostics one compilation reports; the rest are only counted.
pub const MAX_REPORTED: usize = 50;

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
    /// Errors and warnings beyond [`MAX_REPORTED`].
    omitted: (usize, usize),
}

impl Diagnostics {
    /// Wraps a list of diagnostics with its source map, keeping the first [`MAX_REPORTED`].
    pub fn new(map: Arc<SourceMap>, mut list: Vec<Diagnostic>) -> Self {
        let rest = list.split_off(list.len().min(MAX_REPORTED));
        let errors = rest
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count();
        Self {
            map,
            list,
            omitted: (errors, rest.len() - errors),
        }
    }

    /// The diagnostics in report order.
    pub fn list(&self) -> &[Diagnostic] {
        &self.list
    }

    /// Number of errors (warnings excluded), also those not kept.
    pub fn error_count(&self) -> usize {
        self.list
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count()
            + self.omitted.0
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
        let line_starts: Vec<Vec<usize>> = self
            .map
            .files()
            .iter()
            .map(|f| {
                std::iter::once(0)
                    .chain(f.text.match_indices('\n').map(|(i, _)| i + 1))
                    .collect()
            })
            .collect();
        let config = term::Config::default();
        let mut out = term::termcolor::NoColor::new(Vec::<u8>::new());
        for d in &self.list {
            let mut files = excerpt::Excerpts::default();
            // One excerpt per file, showing all of that file's labels.
            let mut mapped: Vec<Option<(usize, Range<usize>)>> = vec![None; d.labels.len()];
            for (i, l) in d.labels.iter().enumerate() {
                let Some(file) = self.map.file(l.file).filter(|_| mapped[i].is_none()) else {
                    continue;
                };
                let same: Vec<usize> = (i..d.labels.len())
                    .filter(|&k| d.labels[k].file == l.file)
                    .collect();
                let ranges: Vec<_> = same.iter().map(|&k| d.labels[k].range.clone()).collect();
                let starts = &line_starts[l.file.0 as usize];
                let (id, ranges) = files.add(file, starts, &ranges);
                for (k, r) in same.into_iter().zip(ranges) {
                    mapped[k] = Some((id, r));
                }
            }
            let labels = d
                .labels
                .iter()
                .zip(mapped)
                .enumerate()
                .filter_map(|(i, (l, m))| {
                    let (id, range) = m?;
                    let style = if i == 0 {
                        cs::LabelStyle::Primary
                    } else {
                        cs::LabelStyle::Secondary
                    };
                    Some(
                        cs::Label::new(style, id, range)
                            .with_message(excerpt::shown_message(&l.message)),
                    )
                })
                .collect();
            let sev = match d.severity {
                Severity::Error => cs::Severity::Error,
                Severity::Warning => cs::Severity::Warning,
            };
            let diag = cs::Diagnostic::new(sev)
                .with_message(excerpt::shown_message(&d.message))
                .with_labels(labels)
                .with_notes(d.notes.iter().map(|n| excerpt::shown_message(n)).collect());
            if term::emit(&mut out, &config, &files, &diag).is_err() {
                // A label outside its file (should not happen): fall back to the bare message.
                let _ = std::io::Write::write_all(
                    out.get_mut(),
                    format!("error: {}\n", excerpt::shown_message(&d.message)).as_bytes(),
                );
            }
        }
        let mut text = String::from_utf8_lossy(&out.into_inner()).into_owned();
        let (errors, warnings) = self.omitted;
        if errors > 0 {
            text.push_str(&format!("error: {errors} more error(s) not shown\n"));
        }
        if warnings > 0 {
            text.push_str(&format!("warning: {warnings} more warning(s) not shown\n"));
        }
        text
    }
}

impl std::fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.render_to_string())
    }
}

impl std::error::Error for Diagnostics {}
