//! The `smartbeam` command line: the library's [`smartbeam::cli::run_cli`] on the process's
//! arguments and streams, plus the Ctrl-C handler.

use std::process::ExitCode;
use std::sync::atomic::Ordering;

fn main() -> ExitCode {
    // Ctrl-C only sets a flag: a file being written is finished (and renamed into place)
    // or not started, never left half-written.
    let _ = ctrlc::set_handler(|| smartbeam::cli::INTERRUPTED.store(true, Ordering::SeqCst));
    let code = smartbeam::cli::run_cli(
        std::env::args_os(),
        &mut std::io::stdout().lock(),
        &mut std::io::stderr(),
    );
    ExitCode::from(code)
}
