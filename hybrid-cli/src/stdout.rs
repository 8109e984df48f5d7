//! Standard output that never panics: `println!` panics when the reader has gone (`| head`)
//! or the disk is full (`> /dev/full`). Lines go through `say!`; the first failure stops
//! the printing, and [`finish`] reports it once the command is done.

use std::cell::Cell;
use std::io::{self, Write};

thread_local! {
    static FAILED: Cell<Option<io::ErrorKind>> = const { Cell::new(None) };
}

/// Writes one line to standard output, unless an earlier write failed.
pub fn line(args: std::fmt::Arguments) {
    if FAILED.with(Cell::get).is_some() {
        return;
    }
    let mut out = io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|()| out.write_all(b"\n")) {
        FAILED.with(|f| f.set(Some(e.kind())));
    }
}

/// Whether a write failed (the reader is gone, the disk is full): nothing more is printed.
pub fn failed() -> bool {
    FAILED.with(Cell::get).is_some()
}

/// How writing went: `Ok` when every line was written or the reader closed the pipe (it has
/// what it asked for, as `head` has), the error otherwise.
pub fn finish() -> Result<(), String> {
    let flushed = io::stdout().lock().flush().err().map(|e| e.kind());
    match FAILED.with(Cell::get).or(flushed) {
        None | Some(io::ErrorKind::BrokenPipe) => Ok(()),
        Some(kind) => Err(format!(
            "writing standard output: {}",
            io::Error::from(kind)
        )),
    }
}

/// `println!` through [`line()`].
macro_rules! say {
    () => {
        $crate::stdout::line(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::stdout::line(format_args!($($arg)*))
    };
}
pub(crate) use say;
