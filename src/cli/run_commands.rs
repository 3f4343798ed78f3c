//! The commands on one case: `section`, `static`, `modal`, `simulate`, `stability`,
//! `export`, and `init`, which writes a starting case.

use std::io::Write;
use std::path::Path;

use super::args::{ExportFormat, Preset};
use super::io::{print_json, Io};
use crate::analysis::response::{HistoryChannels, HistorySink};
use crate::analysis::state_space::{Coordinates, LoopKind};
use crate::analysis::statics::StaticLoad;
use crate::case::{keyed, Case};
use crate::case::{CaseSummary, PAPER_CASE_TEXT};
use crate::report::plot::write_figure;
use crate::report::response::{response_charts, ResponseWriter};
use crate::report::runs as runs_report;
use crate::report::write_atomic;
use crate::text::six_significant_fixed;
use crate::{Error, Quantity, Result};

/// The title of the response figure.
fn response_title(case: &CaseSummary) -> String {
    format!(
        "{} beam, L/h = {}, {}",
        case.theory,
        six_significant_fixed(case.aspect_ratio),
        if case.tip_mass.is_some() {
            "tip mass"
        } else {
            "no tip mass"
        }
    )
}

pub(super) fn section(io: &mut Io, case: &Case) -> Result<u8> {
    let run = case.section_properties();
    if io.json {
        print_json(io, &run);
    } else {
        out!(io, "{}", runs_report::section_text(&run));
    }
    Ok(0)
}

pub(super) fn statics(io: &mut Io, case: &Case, load: StaticLoad) -> Result<u8> {
    // The load's errors name it by the case's words (`voltage[2]`, `load.x`): here, the flags.
    let run = case.statics(load).map_err(|e| match keyed(e) {
        Error::Invalid {
            quantity: Quantity::Key(key),
            rule,
        } if key.starts_with("voltage") => {
            Error::invalid_key(key.replacen("voltage", "--voltage", 1), rule)
        }
        Error::Invalid {
            quantity: Quantity::Key(key),
            rule,
        } if key == "tip_load" => Error::invalid_key("--tip-load", rule),
        Error::Invalid {
            quantity: Quantity::Key(key),
            rule,
        } if key.starts_with("load.") => Error::invalid_key(format!("--load {}", &key[5..]), rule),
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
pub(super) fn voltage_load(case: &Case, spec: &str) -> Result<StaticLoad> {
    let number = |text: &str, key: &str| -> Result<f64> {
        text.trim()
            .parse::<f64>()
            .map_err(|_| Error::invalid_key(key, format!("`{text}` is not a number of volts")))
    };
    if !spec.contains('=') {
        return Ok(StaticLoad::Voltage(number(spec, "--voltage")?));
    }
    let mut pairs = Vec::new();
    for item in spec.split(',') {
        let Some((channel, value)) = item.split_once('=') else {
            return Err(Error::invalid_key(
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
pub(super) fn point_load(case: &Case, spec: &str) -> Result<StaticLoad> {
    let (mut x, mut force) = (None, None);
    for item in spec.split(',') {
        let (key, value) = item.split_once('=').unwrap_or((item, ""));
        let value: f64 = value.trim().parse().map_err(|_| {
            Error::invalid_key(
                "--load",
                format!("`{item}` is not KEY=NUMBER (keys x, position, P)"),
            )
        })?;
        let twice = |what: &str| {
            Error::invalid_key(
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
                return Err(Error::invalid_key(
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
        _ => Err(Error::invalid_key(
            "--load",
            "needs a position (x=X in m or position=S as a fraction of L) and a force P=F (N)",
        )),
    }
}

pub(super) fn modal_command(
    io: &mut Io,
    case: &Case,
    modes: usize,
    out: Option<&Path>,
) -> Result<u8> {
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

pub(super) fn init(io: &mut Io, preset: Preset, force: bool, file: Option<&Path>) -> Result<u8> {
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

pub(super) fn simulate_command(io: &mut Io, case: &Case, out: Option<&Path>) -> Result<u8> {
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

pub(super) fn stability_command(io: &mut Io, case: &Case) -> Result<u8> {
    let run = case.stability()?;
    if io.json {
        print_json(io, &run);
    } else {
        out!(io, "{}", runs_report::stability_text(&run));
    }
    Ok(0)
}

pub(super) fn export_command(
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
            return Err(Error::invalid_key(
                "--format mat",
                "MATLAB .mat files are not written: no maintained Rust crate writes them \
                 (matfile only reads). Use --format json (MATLAB: jsondecode(fileread(F))) \
                 or --format npz (Python: numpy.load; MATLAB: readNPY per array after \
                 unzipping)",
            ))
        }
    };
    let run = case
        .state_space(kind, coordinates)
        .map_err(|e| match keyed(e) {
            Error::Invalid {
                quantity: Quantity::Key(key),
                rule,
            } if key == "coordinates" => Error::invalid_key("--coordinates physical", rule),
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
