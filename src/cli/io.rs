//! Where the command line writes: stdout and stderr that never fail (a closed pipe,
//! `EPIPE`, swallows the rest of the output), JSON or tables, the limits of the run; the
//! Ctrl-C flag and the progress bars.

use std::io::{IsTerminal, Write};
use std::sync::atomic::{AtomicBool, Ordering};

use crate::budget::Limits;
use crate::case::Case;

use super::args::CaseArgs;
use crate::Result;

/// Set by Ctrl-C (the handler is installed by the binary): long runs stop between points
/// and write nothing.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// A writer that never fails: a closed pipe (`EPIPE`) silently swallows the rest of the
/// output; any other error is kept and reported once at the end.
pub(super) struct Sink<'a> {
    inner: &'a mut dyn Write,
    closed: bool,
    pub(super) error: Option<std::io::Error>,
}

impl<'a> Sink<'a> {
    pub(super) fn new(inner: &'a mut dyn Write) -> Self {
        Sink {
            inner,
            closed: false,
            error: None,
        }
    }

    fn absorb(&mut self, result: std::io::Result<()>) {
        match result {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => self.closed = true,
            Err(e) => {
                if self.error.is_none() {
                    self.error = Some(e);
                }
            }
        }
    }
}

impl Write for Sink<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        if !self.closed && self.error.is_none() {
            let result = self.inner.write_all(buf);
            self.absorb(result);
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        if !self.closed && self.error.is_none() {
            let result = self.inner.flush();
            self.absorb(result);
        }
        Ok(())
    }
}

/// Where a command writes, and how.
pub(super) struct Io<'a> {
    pub(super) out: Sink<'a>,
    pub(super) err: Sink<'a>,
    pub(super) json: bool,
    pub(super) limits: Limits,
}

/// Writes to stdout (never fails: see [`Sink`]).
macro_rules! out {
    ($io:expr, $($arg:tt)*) => {{
        let _ = write!($io.out, $($arg)*);
    }};
}

/// Writes a line to stdout.
macro_rules! outln {
    ($io:expr, $($arg:tt)*) => {{
        let _ = writeln!($io.out, $($arg)*);
    }};
}

/// Writes a line to stderr.
macro_rules! errln {
    ($io:expr, $($arg:tt)*) => {{
        let _ = writeln!($io.err, $($arg)*);
    }};
}

/// Loads the case with the command line's limits; prints its warnings on stderr.
pub(super) fn load(io: &mut Io, args: &CaseArgs) -> Result<Case> {
    let case = Case::load_with_set(&args.case, &args.set)?;
    Ok(ready(io, case))
}

pub(super) fn ready(io: &mut Io, mut case: Case) -> Case {
    case.set_limits(io.limits);
    for warning in &case.warnings {
        errln!(io, "warning: {warning}");
    }
    case
}

pub(super) fn print_json(io: &mut Io, value: &impl serde::Serialize) {
    outln!(
        io,
        "{}",
        serde_json::to_string_pretty(value).expect("JSON of plain data")
    );
}

pub(super) fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// A progress bar on stderr when it is a terminal and not `--quiet`; hidden otherwise.
pub(super) fn progress(total: usize, quiet: bool, what: &str) -> indicatif::ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total as u64);
    if let Ok(style) =
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta} left)")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_string());
    bar
}
