//! The `smartbeam` command line, as a library function: [`run_cli`] parses the arguments,
//! runs the command and returns the exit code, writing to the given stdout and stderr. The
//! binary (`src/main.rs`) only installs the Ctrl-C handler and calls it; tests call it
//! in-process.
//!
//! Exit codes: 0 success; 1 internal (numerical) failure, or a sweep with failed points;
//! 2 bad input (case file, key, value, command line); 130 interrupted. A closed stdout
//! (`smartbeam modal case.toml --json | head -c 100`) ends the output quietly: the
//! command finishes and keeps its exit code, and nothing more is printed.

use std::ffi::OsString;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use clap::{Args, Parser, Subcommand, ValueEnum};
use serde_json::json;

use crate::analysis::response::{HistoryChannels, HistorySink};
use crate::analysis::state_space::{Coordinates, LoopKind};
use crate::analysis::statics::StaticLoad;
use crate::budget::Limits;
use crate::case::{self, Case};
use crate::report::plot::write_figure;
use crate::report::response::{response_charts, ResponseWriter};
use crate::report::runs as runs_report;
use crate::report::table::num;
use crate::report::write_atomic;
use crate::runs::{CaseSummary, PAPER_CASE_NAME, PAPER_CASE_TEXT};
use crate::{Error, Result};

/// `paper --aspect-ratios` by default (Figure 4's grid).
const DEFAULT_PAPER_ASPECT_RATIOS: &str = "5:50:0.5";
#[derive(Parser)]
#[command(
    name = "smartbeam",
    version,
    about = "Laminated piezoelectric beams: Timoshenko vs Euler–Bernoulli models, statics, modes and vibration control",
    long_about = None
)]
struct Cli {
    /// Print one JSON object on stdout instead of tables.
    #[arg(long, global = true)]
    json: bool,
    /// Refuse a run whose estimated memory exceeds SIZE (e.g. 512M, 64G; default: half the
    /// physical memory).
    #[arg(long, global = true, value_name = "SIZE", value_parser = crate::budget::parse_size)]
    memory_limit: Option<u64>,
    /// Refuse a run whose estimated time exceeds SECONDS (default: 3600).
    #[arg(long, global = true, value_name = "SECONDS", value_parser = crate::budget::parse_seconds)]
    time_limit: Option<f64>,
    /// Refuse to write an output file (response.csv) larger than SIZE (default: 100M).
    #[arg(long, global = true, value_name = "SIZE", value_parser = crate::budget::parse_size)]
    output_limit: Option<u64>,
    #[command(subcommand)]
    command: Command,
}

#[derive(Args)]
struct CaseArgs {
    /// The case file (TOML).
    case: PathBuf,
    /// Override one case value, e.g. --set beam.aspect_ratio=5 (repeatable; `none` removes
    /// a key: --set tip_mass=none).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

#[derive(Subcommand)]
enum Command {
    /// Section properties of the laminate: I1, I3, EI, kGA, J1, sensor constants.
    Section(CaseArgs),
    /// Static response to a tip load, a force anywhere or actuator voltages: deflections,
    /// rotations, sensor charges.
    #[command(group(
        clap::ArgGroup::new("static_load")
            .required(true)
            .args(["tip_load", "voltage", "load"])
    ))]
    Static {
        #[command(flatten)]
        case: CaseArgs,
        /// Transverse tip force P (N), +z.
        #[arg(
            long,
            value_name = "P",
            conflicts_with_all = ["voltage", "load"],
            allow_hyphen_values = true
        )]
        tip_load: Option<f64>,
        /// Actuator voltage (V): one number for every channel, or per channel by number
        /// (from 1 along the beam) or name, e.g. 1=100,2=-50 (channels not named get 0 V).
        #[arg(
            long,
            value_name = "V",
            allow_hyphen_values = true,
            conflicts_with = "load"
        )]
        voltage: Option<String>,
        /// A transverse force at a point: x=X (m) or position=S (fraction of L), and P=F
        /// (N), e.g. position=0.5,P=1.
        #[arg(long, value_name = "x=X,P=F", allow_hyphen_values = true)]
        load: Option<String>,
    },
    /// Natural frequencies and mass-normalised mode shapes.
    Modal {
        #[command(flatten)]
        case: CaseArgs,
        /// How many modes to report.
        #[arg(long, default_value_t = 6)]
        modes: usize,
        /// Write mode shapes and frequencies as CSV into this directory.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Closed-loop response from the paper's initial condition: gain, peak voltage, 2 %
    /// settling time, stability.
    Simulate {
        #[command(flatten)]
        case: CaseArgs,
        /// Write response.csv, response.svg and response.png into this directory.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
    },
    /// Closed-loop eigenvalues and the stability verdict (gain calibrated as in the case).
    Stability(CaseArgs),
    /// Sweep case keys over ranges or lists; one row per grid point (sweep.csv, sweep.json,
    /// sweep.svg/png in DIR).
    Sweep {
        #[command(flatten)]
        case: CaseArgs,
        /// An axis KEY=start:stop:step or KEY=a,b,c (repeatable: a grid, first axis slowest).
        /// `tip_mass=off,on` removes or keeps the case's tip mass.
        #[arg(long = "over", value_name = "KEY=VALUES", required = true)]
        over: Vec<String>,
        /// Run each point with both theories, each with its own calibrated law.
        #[arg(long, value_enum)]
        compare: Option<CompareWhat>,
        /// Run only shard K of N (1-based), for cluster array jobs; join with `merge`.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Output directory.
        #[arg(long, value_name = "DIR", default_value = "sweep")]
        out: PathBuf,
        #[command(flatten)]
        run: RunArgs,
    },
    /// Join the outputs of sharded sweeps into one sweep (identical to an unsharded run).
    Merge {
        /// Shard output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where to write the merged sweep.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// The paper's study: Figure 4, Figure 5, mesh study, frequency check, report.md.
    Paper {
        /// The base case (default: the paper's beam, cases/paper.toml built in).
        case: Option<PathBuf>,
        /// Override values of the base case (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        set: Vec<String>,
        /// Output directory.
        #[arg(long, value_name = "DIR", default_value = "results")]
        out: PathBuf,
        /// Figure 4's aspect ratios, start:stop:step or a list.
        #[arg(long, value_name = "RANGE", default_value = DEFAULT_PAPER_ASPECT_RATIOS)]
        aspect_ratios: String,
        /// Meshes of the Figure 4 convergence study and of the Figure 5 mesh study
        /// (comma-separated element counts).
        #[arg(
            long,
            value_name = "LIST",
            default_value = "10,20,40,80,160",
            value_delimiter = ','
        )]
        meshes: Vec<usize>,
        /// Skip the regularisation study (Figure 4 and the Figure 5 question under
        /// damping, amplifier bandwidth and modal truncation on every mesh): the paper's
        /// own study in about half the time.
        #[arg(long)]
        no_regularisations: bool,
        #[command(flatten)]
        run: RunArgs,
    },
    /// The linear state-space model (A, B, C, D, x0 and signal names) of the open or closed
    /// loop, for control toolboxes: npz (NumPy, SciPy) or json (MATLAB's jsondecode).
    Export {
        #[command(flatten)]
        case: CaseArgs,
        /// Which loop: the plant alone, or with the case's law at its gain.
        #[arg(long = "loop", value_enum, default_value_t = LoopArg::Closed)]
        loop_kind: LoopArg,
        /// State coordinates: the solvers' mass-normalised modal ones, or nodal W, phi.
        #[arg(long, value_enum, default_value_t = CoordinatesArg::Modal)]
        coordinates: CoordinatesArg,
        /// File format (mat is refused, with the reason).
        #[arg(long, value_enum, default_value_t = ExportFormat::Npz)]
        format: ExportFormat,
        /// The file to write; without it, a summary (or with --json the whole model) on
        /// stdout.
        #[arg(long, value_name = "FILE")]
        out: Option<PathBuf>,
    },
    /// Write a commented starting case file (to FILE, or to stdout).
    Init {
        /// Which case to start from.
        #[arg(long, value_enum, default_value_t = Preset::Paper)]
        preset: Preset,
        /// Overwrite FILE if it exists.
        #[arg(long)]
        force: bool,
        /// Where to write; stdout when omitted.
        file: Option<PathBuf>,
    },
}

#[derive(Args)]
struct RunArgs {
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(Clone, Copy, ValueEnum)]
enum CompareWhat {
    /// Euler–Bernoulli against Timoshenko, each with its own law.
    Theory,
}

#[derive(Clone, Copy, ValueEnum)]
enum LoopArg {
    /// The plant (and amplifier): inputs voltage and tip load.
    Open,
    /// With the law at the case's gain.
    Closed,
}

#[derive(Clone, Copy, ValueEnum)]
enum CoordinatesArg {
    /// [Omega q; q'] of the mass-normalised plant modes.
    Modal,
    /// Nodal W, phi and their rates (every mode kept).
    Physical,
}

#[derive(Clone, Copy, ValueEnum)]
enum ExportFormat {
    /// NumPy .npz: arrays A, B, C, D, x0 and the names.
    Npz,
    /// One JSON object (MATLAB: jsondecode(fileread(FILE))).
    Json,
    /// MATLAB .mat (not written: see the message).
    Mat,
}

#[derive(Clone, Copy, ValueEnum)]
enum Preset {
    /// The paper's five-layer PVF2/PZT/Al beam, L/h = 10, aluminium tip sphere.
    Paper,
}

/// Set by Ctrl-C (the handler is installed by the binary): long runs stop between points
/// and write nothing.
pub static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// A writer that never fails: a closed pipe (`EPIPE`) silently swallows the rest of the
/// output; any other error is kept and reported once at the end.
struct Sink<'a> {
    inner: &'a mut dyn Write,
    closed: bool,
    error: Option<std::io::Error>,
}

impl<'a> Sink<'a> {
    fn new(inner: &'a mut dyn Write) -> Self {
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
struct Io<'a> {
    out: Sink<'a>,
    err: Sink<'a>,
    json: bool,
    limits: Limits,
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
    let outcome = run(io, &cli);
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

/// Loads the case with the command line's limits; prints its warnings on stderr.
fn load(io: &mut Io, args: &CaseArgs) -> Result<Case> {
    let case = case::load(&args.case, &args.set)?;
    Ok(ready(io, case))
}

fn ready(io: &mut Io, mut case: Case) -> Case {
    case.set_limits(io.limits);
    for warning in &case.warnings {
        errln!(io, "warning: {warning}");
    }
    case
}

fn print_json(io: &mut Io, value: &impl serde::Serialize) {
    outln!(
        io,
        "{}",
        serde_json::to_string_pretty(value).expect("JSON of plain data")
    );
}

/// The title of the response figure.
fn response_title(case: &CaseSummary) -> String {
    format!(
        "{} beam, L/h = {}, {}",
        case.theory,
        num(case.aspect_ratio),
        if case.tip_mass.is_some() {
            "tip mass"
        } else {
            "no tip mass"
        }
    )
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
                return Err(Error::invalid(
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

fn section(io: &mut Io, case: &Case) -> Result<u8> {
    let run = case.section_properties();
    if io.json {
        print_json(io, &run);
    } else {
        out!(io, "{}", runs_report::section_text(&run));
    }
    Ok(0)
}

fn statics(io: &mut Io, case: &Case, load: StaticLoad) -> Result<u8> {
    let run = case.statics(load).map_err(|e| match e {
        Error::Invalid { key, rule } if key.starts_with("voltage") => {
            Error::invalid(key.replacen("voltage", "--voltage", 1), rule)
        }
        Error::Invalid { key, rule } if key == "tip_load" => Error::invalid("--tip-load", rule),
        Error::Invalid { key, rule } if key.starts_with("load.") => {
            Error::invalid(format!("--load {}", &key[5..]), rule)
        }
        other => other,
    })?;
    if io.json {
        print_json(io, &run);
    } else {
        out!(io, "{}", runs_report::static_text(&run));
    }
    Ok(0)
}

/// `--voltage V` (every channel) or `--voltage 1=100,patch=-50` (by number or name).
fn voltage_load(case: &Case, spec: &str) -> Result<StaticLoad> {
    let number = |text: &str, key: &str| -> Result<f64> {
        text.trim()
            .parse::<f64>()
            .map_err(|_| Error::invalid(key, format!("`{text}` is not a number of volts")))
    };
    if !spec.contains('=') {
        return Ok(StaticLoad::Voltage(number(spec, "--voltage")?));
    }
    let mut pairs = Vec::new();
    for item in spec.split(',') {
        let Some((channel, value)) = item.split_once('=') else {
            return Err(Error::invalid(
                "--voltage",
                format!("`{item}` is not CHANNEL=VOLTS (e.g. 1=100,2=-50)"),
            ));
        };
        let volts = number(value, &format!("--voltage {}", channel.trim()))?;
        pairs.push((channel.to_string(), volts));
    }
    let voltages = case.channel_voltages(&pairs, "--voltage")?;
    Ok(StaticLoad::ChannelVoltages(voltages))
}

/// `--load x=X,P=F` or `--load position=S,P=F`.
fn point_load(case: &Case, spec: &str) -> Result<StaticLoad> {
    let (mut x, mut force) = (None, None);
    for item in spec.split(',') {
        let (key, value) = item.split_once('=').unwrap_or((item, ""));
        let value: f64 = value.trim().parse().map_err(|_| {
            Error::invalid(
                "--load",
                format!("`{item}` is not KEY=NUMBER (keys x, position, P)"),
            )
        })?;
        let twice = |what: &str| {
            Error::invalid(
                "--load",
                format!("{what} is given twice (x=X or position=S, once, and P=F once)"),
            )
        };
        match key.trim() {
            "x" | "position" if x.is_some() => return Err(twice("the position")),
            "P" if force.is_some() => return Err(twice("the force")),
            "x" => x = Some(value),
            "position" => x = Some(value * case.beam.length),
            "P" => force = Some(value),
            other => {
                return Err(Error::invalid(
                    "--load",
                    format!(
                        "unknown key `{other}`: give x=X (m) or position=S (of L), and P=F (N)"
                    ),
                ))
            }
        }
    }
    match (x, force) {
        (Some(x), Some(force)) => Ok(StaticLoad::PointLoad { x, force }),
        _ => Err(Error::invalid(
            "--load",
            "needs a position (x=X in m or position=S as a fraction of L) and a force P=F (N)",
        )),
    }
}

fn modal_command(io: &mut Io, case: &Case, modes: usize, out: Option<&Path>) -> Result<u8> {
    let run = match out {
        Some(_) => case.modal(modes)?,
        None => case.frequencies(modes)?,
    };
    if let Some(dir) = out {
        runs_report::write_modes(&run, dir)?;
    }
    let found = run.result.frequencies_hz.len();
    if found < modes {
        errln!(
            io,
            "warning: --modes {modes}: the model has {found} degrees of freedom, so {found} \
             modes are reported (refine the mesh, beam.elements, for more)"
        );
    }
    if io.json {
        print_json(io, &run);
        return Ok(0);
    }
    out!(io, "{}", runs_report::modal_text(&run));
    if let Some(dir) = out {
        outln!(
            io,
            "mode shapes written to {}",
            dir.join("mode_shapes.csv").display()
        );
    }
    Ok(0)
}

fn init(io: &mut Io, preset: Preset, force: bool, file: Option<&Path>) -> Result<u8> {
    let text = match preset {
        Preset::Paper => PAPER_CASE_TEXT,
    };
    match file {
        None => out!(io, "{text}"),
        Some(path) => {
            if path.exists() && !force {
                return Err(Error::Io {
                    path: path.to_path_buf(),
                    message: "exists already; use --force to overwrite".into(),
                });
            }
            write_atomic(path, text.as_bytes())?;
            errln!(io, "wrote {}", path.display());
        }
    }
    Ok(0)
}

fn simulate_command(io: &mut Io, case: &Case, out: Option<&Path>) -> Result<u8> {
    // Without --out no history is kept at all; with it, response.csv is streamed (constant
    // memory) and the figure drawn from a decimated copy.
    let mut writer = match out {
        Some(dir) => {
            // Refuse a bad model or a run over budget before the directory is made.
            case.check(case.closed_loop_work())?;
            // One channel: its sensors; several: every channel's voltage and sensors.
            let channels = HistoryChannels::of(&case.model()?);
            Some(ResponseWriter::create_channels(
                dir,
                &channels,
                io.limits.output_bytes,
            )?)
        }
        None => None,
    };
    let sink = writer.as_mut().map(|w| w as &mut dyn HistorySink);
    let mut run = case.simulate_into(sink)?;
    if let (Some(dir), Some(writer)) = (out, writer) {
        run.result.history = writer.finish()?;
        write_figure(
            &response_charts(&run.result, &response_title(&run.case)),
            &dir.join("response"),
        )?;
    }
    if io.json {
        // the history went to response.csv (the copy kept is the figure's decimated one)
        run.result.history = Default::default();
        print_json(io, &run);
        return Ok(0);
    }
    out!(io, "{}", runs_report::simulation_text(&run));
    if let Some(dir) = out {
        outln!(io, "wrote {}", dir.join("response.{csv,svg,png}").display());
    }
    Ok(0)
}

fn stability_command(io: &mut Io, case: &Case) -> Result<u8> {
    let run = case.stability()?;
    if io.json {
        print_json(io, &run);
    } else {
        out!(io, "{}", runs_report::stability_text(&run));
    }
    Ok(0)
}

fn export_command(
    io: &mut Io,
    case: &Case,
    (kind, coordinates): (LoopKind, Coordinates),
    format: ExportFormat,
    out: Option<&Path>,
) -> Result<u8> {
    let format = match format {
        ExportFormat::Npz => runs_report::ExportFormat::Npz,
        ExportFormat::Json => runs_report::ExportFormat::Json,
        ExportFormat::Mat => {
            return Err(Error::invalid(
                "--format mat",
                "MATLAB .mat files are not written: no maintained Rust crate writes them \
                 (matfile only reads). Use --format json (MATLAB: jsondecode(fileread(F))) \
                 or --format npz (Python: numpy.load; MATLAB: readNPY per array after \
                 unzipping)",
            ))
        }
    };
    let run = case.state_space(kind, coordinates).map_err(|e| match e {
        Error::Invalid { key, rule } if key == "coordinates" => {
            Error::invalid("--coordinates physical", rule)
        }
        other => other,
    })?;
    if let Some(path) = out {
        runs_report::write_state_space(&run, format, path, io.limits.output_bytes)?;
    }
    if io.json {
        if out.is_none() {
            print_json(io, &run);
        } else {
            print_json(
                io,
                &serde_json::json!({ "out": out, "states": run.states.len() }),
            );
        }
        return Ok(0);
    }
    out!(io, "{}", runs_report::state_space_text(&run));
    if let Some(path) = out {
        outln!(io, "wrote {}", path.display());
    }
    Ok(0)
}

fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// A progress bar on stderr when it is a terminal and not `--quiet`; hidden otherwise.
fn progress(total: usize, quiet: bool, what: &str) -> indicatif::ProgressBar {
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

/// Runs `work` on a pool of `threads` workers (rayon's default: all cores).
fn with_threads<T: Send>(
    threads: Option<usize>,
    work: impl FnOnce() -> Result<T> + Send,
) -> Result<T> {
    match threads {
        None => work(),
        Some(n) => {
            if n == 0 {
                return Err(Error::invalid("--threads", "must be at least 1"));
            }
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Error::Numerical {
                    stage: "thread pool",
                    detail: e.to_string(),
                })?;
            pool.install(work)
        }
    }
}

fn sweep_command(
    io: &mut Io,
    case: &Case,
    over: &[String],
    compare: Option<CompareWhat>,
    shard: Option<&str>,
    out: &Path,
    run: &RunArgs,
) -> Result<u8> {
    use crate::study::sweep::{run_sweep, Axis, Compare, Shard, SweepSpec};
    let spec = SweepSpec {
        axes: over.iter().map(|o| Axis::parse(o)).collect::<Result<_>>()?,
        compare: match compare {
            Some(CompareWhat::Theory) => Compare::Theory,
            None => Compare::Nothing,
        },
    };
    spec.validate()?;
    let shard = shard.map(Shard::parse).transpose()?;
    let count = shard.map_or(spec.total_points(), |s| s.range(spec.total_points()).len());
    let bar = progress(count, run.quiet, "sweep");
    let result = with_threads(run.threads, || {
        run_sweep(case, &spec, shard, &|| bar.inc(1), &interrupted)
    })?;
    bar.finish_and_clear();
    if interrupted() {
        return Ok(0);
    }
    crate::report::sweep::write_sweep(&result, out)?;
    let failed = result.failed_points();
    if io.json {
        print_json(
            io,
            &json!({
                "points": result.rows.len(),
                "total_points": result.total_points,
                "failed": failed,
                "out": out,
            }),
        );
    } else {
        outln!(
            io,
            "{} of {} points ({} failed) written to {}",
            result.rows.len(),
            result.total_points,
            failed,
            out.join("sweep.csv").display()
        );
    }
    Ok(failed_points_code(io, failed, result.rows.len()))
}

/// Exit code 1 (with a count on stderr) when points of a sweep gave no result.
fn failed_points_code(io: &mut Io, failed: usize, total: usize) -> u8 {
    if failed == 0 {
        return 0;
    }
    errln!(
        io,
        "error: {failed} of {total} points gave no result (see their status cells)"
    );
    1
}

fn merge_command(io: &mut Io, dirs: &[PathBuf], out: &Path) -> Result<u8> {
    use crate::report::sweep::{read_sweep, write_sweep};
    let parts = dirs
        .iter()
        .map(|d| read_sweep(d))
        .collect::<Result<Vec<_>>>()?;
    // Name the shard that differs by its directory.
    if let Some(first) = parts.first() {
        for (dir, part) in dirs.iter().zip(&parts).skip(1) {
            if part.base_case != first.base_case {
                return Err(Error::invalid(
                    "merge",
                    format!(
                        "{} was made from a different base case or program version than {} \
                         (fingerprint {} against {}): run every shard with the same case \
                         file, the same --set overrides and the same smartbeam",
                        dir.join("sweep.json").display(),
                        dirs[0].join("sweep.json").display(),
                        or_none(&part.base_case),
                        or_none(&first.base_case)
                    ),
                ));
            }
        }
    }
    let merged = crate::study::sweep::merge(parts)?;
    write_sweep(&merged, out)?;
    if io.json {
        print_json(io, &json!({ "points": merged.rows.len(), "out": out }));
    } else {
        outln!(
            io,
            "{} points merged into {}",
            merged.rows.len(),
            out.join("sweep.csv").display()
        );
    }
    Ok(0)
}

fn or_none(fingerprint: &str) -> &str {
    if fingerprint.is_empty() {
        "none"
    } else {
        fingerprint
    }
}

fn paper_command(
    io: &mut Io,
    case: Option<&Path>,
    set: &[String],
    out: &Path,
    aspect_ratios: &str,
    (meshes, regularisations): (&[usize], bool),
    run: &RunArgs,
) -> Result<u8> {
    use crate::study::paper::{run_paper, work_units, PaperOptions};
    let base = match case {
        Some(path) => case::load(path, set)?,
        None => case::parse(PAPER_CASE_TEXT, Path::new(PAPER_CASE_NAME), set)?,
    };
    let base = ready(io, base);
    if meshes.is_empty() || meshes.contains(&0) {
        return Err(Error::invalid(
            "--meshes",
            "give element counts ≥ 1, e.g. 5,10,20,40",
        ));
    }
    let options = PaperOptions {
        aspect_ratios: crate::study::sweep::Axis::parse(&format!(
            "beam.aspect_ratio={aspect_ratios}"
        ))
        .map_err(|e| match e {
            Error::Invalid { rule, .. } => {
                Error::invalid(format!("--aspect-ratios {aspect_ratios}"), rule)
            }
            other => other,
        })?,
        meshes: meshes.to_vec(),
        regularisations,
        ..PaperOptions::default()
    };
    // Aspect ratios given: the regularisation study runs on them too (by default it runs on
    // its own coarser grid).
    let options = if aspect_ratios == DEFAULT_PAPER_ASPECT_RATIOS {
        options
    } else {
        PaperOptions {
            regularisation_aspect_ratios: options.aspect_ratios.clone(),
            ..options
        }
    };
    let bar = progress(work_units(&options, base.beam.elements), run.quiet, "paper");
    let study = with_threads(run.threads, || {
        run_paper(&base, &options, &|| bar.inc(1), &interrupted)
    })?;
    bar.finish_and_clear();
    if interrupted() {
        return Ok(0);
    }
    crate::report::paper::write_paper(&study, out)?;
    if io.json {
        print_json(
            io,
            &json!({
                "out": out,
                "files": crate::report::paper::FILES,
                "figure4_points": study.figure4.rows.len(),
            }),
        );
    } else {
        outln!(
            io,
            "wrote {} (figures, data and report.md)",
            out.join("report.md").display()
        );
    }
    Ok(failed_points_code(
        io,
        study.failed_points(),
        study.points(),
    ))
}
