//! Source files and the source map from preprocessed text back to original files.
//!
//! The preprocessor produces one flat text; every later stage (lexer, parser, checks) reports
//! positions as [`Span`]s in that text. The [`SourceMap`] owns the original files and a sorted
//! list of segments saying where each byte of the preprocessed text came from: *verbatim*
//! segments map byte for byte, *expansion* segments (macro expansions) map every byte to the
//! macro invocation that produced it.
//!
//! Invariants: segments are sorted by `out_start`, do not overlap, and every segment's source
//! range lies inside its file; lookups outside any segment resolve to the nearest preceding
//! segment (or the start of the first file), so resolving a span never fails.
//!
//! Reading sources ([`read_source`]): only regular files of at most [`MAX_SOURCE_BYTES`] are
//! read (the metadata is checked before opening, and at most one byte more than the limit is
//! read, so a device, a FIFO or a growing file cannot hang or exhaust memory); text that is not
//! UTF-8 is decoded as Latin-1, as other RSL compilers accept it ([`decode_source`]); a file with
//! NUL bytes is not a shader and is refused without showing its content.

use std::io::Read;
use std::ops::Range;
use std::path::Path;

/// Largest shader or include file read.
pub const MAX_SOURCE_BYTES: u64 = 1 << 20;

/// Why a source file cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// No such file.
    #[error("no such file")]
    NotFound,
    /// A directory, device, FIFO or socket.
    #[error("not a regular file")]
    NotRegular,
    /// Over [`MAX_SOURCE_BYTES`].
    #[error("larger than {MAX_SOURCE_BYTES} bytes")]
    TooLarge,
    /// Contains NUL bytes.
    #[error("not a text file")]
    Binary,
    /// The operating system refused (permissions, I/O).
    #[error("{0}")]
    Io(std::io::Error),
}

/// Reads a shader source file (see the module docs for the rules).
pub fn read_source(path: &Path) -> Result<String, ReadError> {
    let io = |e: std::io::Error| match e.kind() {
        std::io::ErrorKind::NotFound => ReadError::NotFound,
        _ => ReadError::Io(e),
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular);
    }
    if meta.len() > MAX_SOURCE_BYTES {
        return Err(ReadError::TooLarge);
    }
    let file = std::fs::File::open(path).map_err(io)?;
    // The file may have been swapped or may grow between the check and the read.
    let open_meta = file.metadata().map_err(io)?;
    if !open_meta.is_file() {
        return Err(ReadError::NotRegular);
    }
    let mut bytes = Vec::new();
    file.take(MAX_SOURCE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_SOURCE_BYTES {
        return Err(ReadError::TooLarge);
    }
    decode_source(bytes)
}

/// Source bytes as text: UTF-8 when valid, Latin-1 otherwise (every byte one character);
/// NUL bytes mean the file is not a shader.
pub fn decode_source(bytes: Vec<u8>) -> Result<String, ReadError> {
    if bytes.contains(&0) {
        return Err(ReadError::Binary);
    }
    Ok(String::from_utf8(bytes)
        .unwrap_or_else(|e| e.into_bytes().iter().map(|&b| char::from(b)).collect()))
}

/// A byte range in the preprocessed text.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Span {
    /// First byte.
    pub start: u32,
    /// One past the last byte.
    pub end: u32,
}

impl Span {
    /// A span from byte offsets (saturating at `u32::MAX`).
    pub fn new(start: usize, end: usize) -> Self {
        let clip = |x: usize| u32::try_from(x).unwrap_or(u32::MAX);
        Self {
            start: clip(start),
            end: clip(end.max(start)),
        }
    }

    /// The smallest span covering both.
    pub fn to(self, other: Span) -> Span {
        Span {
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }
}

/// Index of an original source file in a [`SourceMap`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FileId(pub u32);

/// One original source file.
#[derive(Clone, Debug)]
pub struct SourceFile {
    /// Display name (the path as given, or a label like `<input>`).
    pub name: String,
    /// Full original text.
    pub text: String,
}

#[derive(Clone, Copy, Debug)]
struct Segment {
    out_start: usize,
    out_len: usize,
    file: FileId,
    src_start: usize,
    /// For expansions: length of the invocation in the source. `None`: verbatim.
    expansion_len: Option<usize>,
}

/// Original files plus the mapping from preprocessed offsets to them.
#[derive(Clone, Debug, Default)]
pub struct SourceMap {
    files: Vec<SourceFile>,
    segments: Vec<Segment>,
}

impl SourceMap {
    /// Adds a file and returns its id.
    pub fn add_file(&mut self, name: String, text: String) -> FileId {
        self.files.push(SourceFile { name, text });
        FileId(u32::try_from(self.files.len() - 1).unwrap_or(u32::MAX))
    }

    /// The file with this id (ids come from [`SourceMap::add_file`]).
    pub fn file(&self, id: FileId) -> Option<&SourceFile> {
        self.files.get(id.0 as usize)
    }

    /// All files in id order.
    pub fn files(&self) -> &[SourceFile] {
        &self.files
    }

    /// Records that `out_len` bytes at `out_start` are a verbatim copy from `file` at `src_start`.
    pub(crate) fn push_verbatim(
        &mut self,
        out_start: usize,
        out_len: usize,
        file: FileId,
        src_start: usize,
    ) {
        self.push(Segment {
            out_start,
            out_len,
            file,
            src_start,
            expansion_len: None,
        });
    }

    /// Records that `out_len` bytes at `out_start` were produced by the invocation
    /// `src` in `file`.
    pub(crate) fn push_expansion(
        &mut self,
        out_start: usize,
        out_len: usize,
        file: FileId,
        src: Range<usize>,
    ) {
        self.push(Segment {
            out_start,
            out_len,
            file,
            src_start: src.start,
            expansion_len: Some(src.len()),
        });
    }

    fn push(&mut self, seg: Segment) {
        if seg.out_len == 0 {
            return;
        }
        // Merge contiguous verbatim runs to keep lookups short.
        if let Some(last) = self.segments.last_mut() {
            if last.expansion_len.is_none()
                && seg.expansion_len.is_none()
                && last.file == seg.file
                && last.out_start + last.out_len == seg.out_start
                && last.src_start + last.out_len == seg.src_start
            {
                last.out_len += seg.out_len;
                return;
            }
        }
        self.segments.push(seg);
    }

    /// The original (file, byte range) of one preprocessed offset.
    fn locate(&self, offset: usize) -> (FileId, Range<usize>) {
        let idx = self.segments.partition_point(|s| s.out_start <= offset);
        let Some(seg) = idx.checked_sub(1).and_then(|i| self.segments.get(i)) else {
            return (FileId(0), 0..0);
        };
        let file_len = self.file(seg.file).map_or(0, |f| f.text.len());
        let r = match seg.expansion_len {
            Some(len) => seg.src_start..seg.src_start + len,
            None => {
                let within = (offset - seg.out_start).min(seg.out_len);
                let p = seg.src_start + within;
                p..p + 1
            }
        };
        (seg.file, r.start.min(file_len)..r.end.min(file_len))
    }

    /// The original file and byte range of a preprocessed span. Spans whose ends fall into
    /// different files resolve to their start.
    pub fn resolve(&self, span: Span) -> (FileId, Range<usize>) {
        let (file, start) = self.locate(span.start as usize);
        if span.end <= span.start {
            return (file, start.start..start.start);
        }
        let (file_end, end) = self.locate(span.end as usize - 1);
        if file_end == file && end.end >= start.start {
            (file, start.start..end.end)
        } else {
            (file, start)
        }
    }

    /// 1-based (line, column) of a byte offset in a file.
    pub fn line_col(&self, file: FileId, offset: usize) -> (usize, usize) {
        let Some(f) = self.file(file) else {
            return (1, 1);
        };
        let offset = offset.min(f.text.len());
        let before = f.text.get(..offset).unwrap_or("");
        let line = before.matches('\n').count() + 1;
        let col = before.rsplit('\n').next().map_or(0, |s| s.chars().count()) + 1;
        (line, col)
    }

    /// `file:line:col` of a preprocessed span, for runtime errors.
    pub fn describe(&self, span: Span) -> String {
        let (file, range) = self.resolve(span);
        let (line, col) = self.line_col(file, range.start);
        let name = self.file(file).map_or("<unknown>", |f| f.name.as_str());
        format!("{name}:{line}:{col}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn verbatim_and_expansion_segments() {
        let mut map = SourceMap::default();
        let a = map.add_file("a.sl".into(), "hello\nworld X\n".into());
        map.push_verbatim(0, 12, a, 0);
        map.push_expansion(12, 5, a, 12..13);
        map.push_verbatim(17, 1, a, 13);
        assert_eq!(map.resolve(Span::new(6, 11)), (a, 6..11));
        assert_eq!(map.resolve(Span::new(13, 15)), (a, 12..13));
        assert_eq!(map.line_col(a, 6), (2, 1));
        assert_eq!(map.describe(Span::new(8, 9)), "a.sl:2:3");
        // Out of range never fails.
        let _ = map.resolve(Span::new(1000, 2000));
        assert_eq!(SourceMap::default().resolve(Span::new(3, 4)).0, FileId(0));
    }
}
