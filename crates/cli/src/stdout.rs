//! Standard output whose write errors are handled instead of panicking (`println!` panics).
//!
//! Every line the binary prints on stdout goes through [`out!`](crate::out), which returns a
//! [`StdoutError`] on failure. `main` ends quietly with status 0 when the reader went away
//! (EPIPE: `shadermaps scenes | head -1`, as ripgrep does) and reports any other failure
//! (`> /dev/full`) as one line with exit code 2.

use std::io::Write;

/// A failed write to standard output.
#[derive(Debug, thiserror::Error)]
#[error("cannot write to standard output")]
pub struct StdoutError(#[source] std::io::Error);

impl StdoutError {
    /// Whether the reader closed the pipe (not an error for a command-line tool).
    pub fn is_broken_pipe(&self) -> bool {
        self.0.kind() == std::io::ErrorKind::BrokenPipe
    }
}

/// Write `args` to standard output and flush.
pub fn write(args: std::fmt::Arguments<'_>) -> Result<(), StdoutError> {
    let mut out = std::io::stdout().lock();
    out.write_fmt(args)
        .and_then(|()| out.flush())
        .map_err(StdoutError)
}

/// `print!` returning `Result<(), StdoutError>`.
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::stdout::write(format_args!($($arg)*))
    };
}
