//! What a rendered diagnostic shows of its source files: only the lines its labels touch, each
//! cut to a window around the label when long, with terminal control characters escaped.
//!
//! A shader may be one 130 KB line or carry ESC/BEL bytes; echoing either raw floods or hijacks
//! the terminal. [`Excerpts`] implements codespan's `Files` over the cut, escaped text while
//! reporting the *original* line and column numbers, so the rendered layout is codespan's own.
//!
//! Invariant: every label range maps into its excerpt, so rendering never fails on them.

use std::ops::Range;

use codespan_reporting::files::{Error, Files};

use crate::source::SourceFile;

/// Longest source line shown whole; longer ones are cut around the label.
pub const MAX_SHOWN_LINE: usize = 160;
/// Characters shown before the label on a cut line.
const LEAD: usize = 60;
/// Most lines of one label shown whole.
const MAX_LABEL_LINES: usize = 8;
/// Longest message text shown.
pub const MAX_SHOWN_MESSAGE: usize = 400;

/// Escapes characters that a terminal would interpret (C0/C1 controls but tab, bidi controls).
pub fn escape_controls(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        push_escaped(&mut out, c);
    }
    out
}

fn push_escaped(out: &mut String, c: char) {
    let bidi =
        matches!(c, '\u{200e}'..='\u{200f}' | '\u{202a}'..='\u{202e}' | '\u{2066}'..='\u{2069}');
    if (c.is_control() && c != '\t' && c != '\n') || bidi {
        if (c as u32) < 0x80 {
            out.push_str(&format!("\\x{:02x}", c as u32));
        } else {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        }
    } else {
        out.push(c);
    }
}

/// A message as shown: escaped, and cut to [`MAX_SHOWN_MESSAGE`] characters.
pub fn shown_message(s: &str) -> String {
    let cut: String = s.chars().take(MAX_SHOWN_MESSAGE).collect();
    let mut out = escape_controls(&cut);
    if cut.len() < s.len() {
        out.push_str("...");
    }
    out
}

/// One shown source line.
struct Line {
    /// Its range in the excerpt text (without the newline).
    view: Range<usize>,
    /// 1-based line number in the original file.
    number: usize,
    /// Original byte range of the shown window (absolute in the file).
    window: Range<usize>,
    /// Characters of the original line before the window.
    cut_chars: usize,
    /// (original byte, excerpt byte) of every character of the window, then of its end.
    marks: Vec<(usize, usize)>,
}

/// One file's excerpt.
struct Excerpt {
    name: String,
    text: String,
    lines: Vec<Line>,
}

/// The excerpts of one diagnostic's files, as codespan `Files` (ids are excerpt indices).
#[derive(Default)]
pub struct Excerpts {
    files: Vec<Excerpt>,
}

impl Excerpts {
    /// The excerpt of `file` showing the lines of `ranges` (`line_starts`: the byte offset of
    /// each of its lines); returns its codespan id and the ranges mapped into it.
    pub fn add(
        &mut self,
        file: &SourceFile,
        line_starts: &[usize],
        ranges: &[Range<usize>],
    ) -> (usize, Vec<Range<usize>>) {
        let text = &file.text;
        let line_of = |o: usize| line_starts.partition_point(|&s| s <= o).saturating_sub(1);
        // Lines to show, each with the first label start on it (the window's anchor).
        let mut shown: Vec<(usize, usize)> = Vec::new();
        for r in ranges {
            let (first, last) = (line_of(r.start), line_of(r.end));
            // A short multi-line label shows its inner lines too; a long one its ends only.
            let inner = if last - first <= MAX_LABEL_LINES {
                first + 1..last
            } else {
                0..0
            };
            let ends = [(first, r.start), (last, r.end)];
            for (line, at) in ends.into_iter().chain(inner.map(|l| (l, 0))) {
                match shown.iter_mut().find(|(l, _)| *l == line) {
                    Some(s) => s.1 = s.1.min(at),
                    None => shown.push((line, at)),
                }
            }
        }
        shown.sort_unstable();
        let mut ex = Excerpt {
            name: escape_controls(&file.name),
            text: String::new(),
            lines: Vec::new(),
        };
        for (line, anchor) in shown {
            let start = line_starts.get(line).copied().unwrap_or(0).min(text.len());
            let end = line_starts
                .get(line + 1)
                .map_or(text.len(), |&e| e.saturating_sub(1));
            let end = end.max(start).min(text.len());
            let raw = &text[start..end];
            let raw = raw.strip_suffix('\r').unwrap_or(raw);
            let end = start + raw.len();
            let (w0, w1) = if raw.len() <= MAX_SHOWN_LINE {
                (start, end)
            } else {
                let w0 = floor_boundary(
                    text,
                    anchor.clamp(start, end).saturating_sub(LEAD).max(start),
                );
                (w0, floor_boundary(text, (w0 + MAX_SHOWN_LINE).min(end)))
            };
            if !ex.text.is_empty() {
                ex.text.push('\n');
            }
            let view_start = ex.text.len();
            if w0 > start {
                ex.text.push_str("...");
            }
            let mut marks = Vec::new();
            for (k, c) in text[w0..w1].char_indices() {
                marks.push((w0 + k, ex.text.len()));
                push_escaped(&mut ex.text, c);
            }
            marks.push((w1, ex.text.len()));
            if w1 < end {
                ex.text.push_str("...");
            }
            ex.lines.push(Line {
                view: view_start..ex.text.len(),
                number: line + 1,
                window: w0..w1,
                cut_chars: text[start..w0].chars().count(),
                marks,
            });
        }
        let mapped = ranges
            .iter()
            .map(|r| {
                let a = ex.map(line_of(r.start) + 1, r.start);
                let b = ex.map(line_of(r.end) + 1, r.end);
                a..b.max(a)
            })
            .collect();
        self.files.push(ex);
        (self.files.len() - 1, mapped)
    }

    fn get(&self, id: usize) -> Result<&Excerpt, Error> {
        self.files.get(id).ok_or(Error::FileMissing)
    }
}

/// The largest char boundary at or before `i`.
fn floor_boundary(s: &str, mut i: usize) -> usize {
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

impl Excerpt {
    /// The excerpt offset of original offset `o` on original line `number`.
    fn map(&self, number: usize, o: usize) -> usize {
        let Some(line) = self.lines.iter().find(|l| l.number == number) else {
            return 0;
        };
        let o = o.clamp(line.window.start, line.window.end);
        let k = line
            .marks
            .partition_point(|&(b, _)| b <= o)
            .saturating_sub(1);
        line.marks.get(k).map_or(line.view.start, |&(_, v)| v)
    }
}

impl<'a> Files<'a> for Excerpts {
    type FileId = usize;
    type Name = &'a str;
    type Source = &'a str;

    fn name(&'a self, id: usize) -> Result<&'a str, Error> {
        Ok(&self.get(id)?.name)
    }

    fn source(&'a self, id: usize) -> Result<&'a str, Error> {
        Ok(&self.get(id)?.text)
    }

    fn line_index(&'a self, id: usize, byte_index: usize) -> Result<usize, Error> {
        let e = self.get(id)?;
        Ok(e.lines
            .partition_point(|l| l.view.start <= byte_index)
            .saturating_sub(1))
    }

    fn line_range(&'a self, id: usize, line_index: usize) -> Result<Range<usize>, Error> {
        let e = self.get(id)?;
        let l = e.lines.get(line_index).ok_or(Error::LineTooLarge {
            given: line_index,
            max: e.lines.len(),
        })?;
        let next = e
            .lines
            .get(line_index + 1)
            .map_or(e.text.len(), |n| n.view.start);
        Ok(l.view.start..next)
    }

    fn line_number(&'a self, id: usize, line_index: usize) -> Result<usize, Error> {
        Ok(self
            .get(id)?
            .lines
            .get(line_index)
            .map_or(line_index + 1, |l| l.number))
    }

    fn column_number(
        &'a self,
        id: usize,
        line_index: usize,
        byte_index: usize,
    ) -> Result<usize, Error> {
        let e = self.get(id)?;
        let Some(l) = e.lines.get(line_index) else {
            return Ok(1);
        };
        let k = l
            .marks
            .partition_point(|&(_, v)| v <= byte_index)
            .saturating_sub(1);
        Ok(l.cut_chars + k + 1)
    }
}
