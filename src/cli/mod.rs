//! The `smartbeam` command line, as a library function: [`run_cli`] parses the arguments,
//! runs the command and returns the exit code, writing to the given stdout and stderr. The
//! binary (`src/main.rs`) only installs the Ctrl-C handler and calls it; tests call it
//! in-process.
//!
//! Exit codes: 0 success; 1 internal (numerical) failure, or a sweep with failed points;
//! 2 bad input (case file, key, value, command line); 130 interrupted. A closed stdout
//! (`smartbeam modal case.toml --json | head -c 100`) ends the output quietly: the
//! command finishes and keeps its exit code, and nothing more is printed.

#[macro_use]
mod io;
mod args;
mod run_commands;
mod study_commands;

use std::ffi::OsString;
use std::io::{IsTerminal, Write};

use clap::Parser;

use crate::analysis::state_space::{Coordinates, LoopKind};
use crate::analysis::statics::StaticLoad;
use crate::budget::Limits;
use crate::{Error, Result};
use args::{Cli, Command, CoordinatesArg, LoopArg};
use io::{interrupted, load, Io, Sink};
use run_commands::{
    export_command, init, modal_command, point_load, section, simulate_command, stability_command,
    statics, voltage_load,
};
use study_commands::{merge_command, paper_command, sweep_command};

pub use io::INTERRUPTED;

/// Runs the command line `args` (the first item is the program name), writing to `stdout`
/// and `stderr`; returns the exit code. Never panics on bad input or a closed pipe.
pub fn run_cli<I, T>(args: I, stdout: &mut dyn Write, stderr: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let mut io = Io {
        out: Sink::new(stdout),
        err: Sink::new(stderr),
        json: false,
        limits: Limits::default(),
    };
    let code = run_parsed(&mut io, args);
    let _ = io.out.flush();
    let _ = io.err.flush();
    match io.out.error.take() {
        Some(e) if code == 0 => {
            errln!(io, "error: cannot write to stdout: {e}");
            1
        }
        _ => code,
    }
}

fn run_parsed<I, T>(io: &mut Io, args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = match Cli::try_parse_from(args) {
        Ok(cli) => cli,
        Err(e) => {
            // --help and --version go to stdout with code 0; usage errors to stderr with 2.
            let text = e.render().to_string();
            if e.use_stderr() {
                let _ = write!(io.err, "{text}");
                return 2;
            }
            let _ = write!(io.out, "{text}");
            return 0;
        }
    };
    io.json = cli.json;
    let defaults = Limits::default();
    io.limits = Limits {
        memory_bytes: cli.memory_limit.unwrap_or(defaults.memory_bytes),
        time_seconds: cli.time_limit.unwrap_or(defaults.time_seconds),
        output_bytes: cli.output_limit.unwrap_or(defaults.output_bytes),
    };
    faer::set_global_parallelism(faer::Par::Seq);
    if interrupted() {
        return 130;
    }
    // A case user reads case keys: an error no case located still names its key.
    let outcome = run(io, &cli).map_err(crate::case::keyed);
    if interrupted() {
        errln!(io, "interrupted: nothing was written");
        return 130;
    }
    match outcome {
        Ok(code) => code,
        Err(error) => {
            report_error(io, &error);
            if error.is_input_error() {
                2
            } else {
                1
            }
        }
    }
}

fn report_error(io: &mut Io, error: &Error) {
    errln!(
        io,
        "{}",
        crate::report::diagnostic::error_text(error, std::io::stderr().is_terminal())
    );
}

fn run(io: &mut Io, cli: &Cli) -> Result<u8> {
    match &cli.command {
        Command::Section(args) => {
            let case = load(io, args)?;
            section(io, &case)
        }
        Command::Static {
            case,
            tip_load,
            voltage,
            load: point,
        } => {
            let case = load(io, case)?;
            let load_case = match (tip_load, voltage, point) {
                (Some(p), _, _) => StaticLoad::TipLoad(*p),
                (None, Some(v), _) => voltage_load(&case, v)?,
                (None, None, Some(spec)) => point_load(&case, spec)?,
                (None, None, None) => {
                    unreachable!("clap requires one of --tip-load, --voltage and --load")
                }
            };
            statics(io, &case, load_case)
        }
        Command::Modal { case, modes, out } => {
            if *modes == 0 {
                return Err(Error::invalid_key(
                    "--modes",
                    "must be at least 1 (the number of modes to report)",
                ));
            }
            let case = load(io, case)?;
            modal_command(io, &case, *modes, out.as_deref())
        }
        Command::Simulate { case, out } => {
            let case = load(io, case)?;
            simulate_command(io, &case, out.as_deref())
        }
        Command::Stability(args) => {
            let case = load(io, args)?;
            stability_command(io, &case)
        }
        Command::Sweep {
            case,
            over,
            compare,
            shard,
            out,
            run,
        } => {
            let case = load(io, case)?;
            sweep_command(io, &case, over, *compare, shard.as_deref(), out, run)
        }
        Command::Merge { dirs, out } => merge_command(io, dirs, out),
        Command::Export {
            case,
            loop_kind,
            coordinates,
            format,
            out,
        } => {
            let case = load(io, case)?;
            let kind = match loop_kind {
                LoopArg::Open => LoopKind::Open,
                LoopArg::Closed => LoopKind::Closed,
            };
            let coordinates = match coordinates {
                CoordinatesArg::Modal => Coordinates::Modal,
                CoordinatesArg::Physical => Coordinates::Physical,
            };
            export_command(io, &case, (kind, coordinates), *format, out.as_deref())
        }
        Command::Paper {
            case,
            set,
            out,
            aspect_ratios,
            meshes,
            no_regularisations,
            run,
        } => paper_command(
            io,
            case.as_deref(),
            set,
            out,
            aspect_ratios,
            (meshes, !no_regularisations),
            run,
        ),
        Command::Init {
            preset,
            force,
            file,
        } => init(io, *preset, *force, file.as_deref()),
    }
}
