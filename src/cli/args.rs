//! The command line's arguments: clap's structs of the commands and their options.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// `paper --aspect-ratios` by default (Figure 4's grid).
pub(super) const DEFAULT_PAPER_ASPECT_RATIOS: &str = "5:50:0.5";
#[derive(Parser)]
#[command(
    name = "smartbeam",
    version,
    about = "Laminated piezoelectric beams: Timoshenko vs Euler–Bernoulli models, statics, modes and vibration control",
    long_about = None
)]
pub(super) struct Cli {
    /// Print one JSON object on stdout instead of tables.
    #[arg(long, global = true)]
    pub(super) json: bool,
    /// Refuse a run whose estimated memory exceeds SIZE (e.g. 512M, 64G; default: half the
    /// physical memory).
    #[arg(long, global = true, value_name = "SIZE", value_parser = crate::budget::parse_size)]
    pub(super) memory_limit: Option<u64>,
    /// Refuse a run whose estimated time exceeds SECONDS (default: 3600).
    #[arg(long, global = true, value_name = "SECONDS", value_parser = crate::budget::parse_seconds)]
    pub(super) time_limit: Option<f64>,
    /// Refuse to write an output file (response.csv) larger than SIZE (default: 100M).
    #[arg(long, global = true, value_name = "SIZE", value_parser = crate::budget::parse_size)]
    pub(super) output_limit: Option<u64>,
    #[command(subcommand)]
    pub(super) command: Command,
}

#[derive(Args)]
pub(super) struct CaseArgs {
    /// The case file (TOML).
    pub(super) case: PathBuf,
    /// Override one case value, e.g. --set beam.aspect_ratio=5 (repeatable; `none` removes
    /// a key: --set tip_mass=none).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub(super) set: Vec<String>,
}

#[derive(Subcommand)]
pub(super) enum Command {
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
pub(super) struct RunArgs {
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub(super) threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    pub(super) quiet: bool,
}

#[derive(Clone, Copy, ValueEnum)]
pub(super) enum CompareWhat {
    /// Euler–Bernoulli against Timoshenko, each with its own law.
    Theory,
}

#[derive(Clone, Copy, ValueEnum)]
pub(super) enum LoopArg {
    /// The plant (and amplifier): inputs voltage and tip load.
    Open,
    /// With the law at the case's gain.
    Closed,
}

#[derive(Clone, Copy, ValueEnum)]
pub(super) enum CoordinatesArg {
    /// [Omega q; q'] of the mass-normalised plant modes.
    Modal,
    /// Nodal W, phi and their rates (every mode kept).
    Physical,
}

#[derive(Clone, Copy, ValueEnum)]
pub(super) enum ExportFormat {
    /// NumPy .npz: arrays A, B, C, D, x0 and the names.
    Npz,
    /// One JSON object (MATLAB: jsondecode(fileread(FILE))).
    Json,
    /// MATLAB .mat (not written: see the message).
    Mat,
}

#[derive(Clone, Copy, ValueEnum)]
pub(super) enum Preset {
    /// The paper's five-layer PVF2/PZT/Al beam, L/h = 10, aluminium tip sphere.
    Paper,
}
