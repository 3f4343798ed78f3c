//! Text tables and files of the one-call results ([`crate::case`]): what `section`,
//! `static`, `modal`, `simulate`, `stability` and `export` print and write.

use std::path::Path;

use crate::analysis::response::{Settling, Simulation};
use crate::analysis::state_space::{Coordinates, LoopKind, StateSpace};
use crate::analysis::statics::{StaticLoad, StaticResult};
use crate::case::{CaseSummary, Described, Modes, SectionProperties, StabilityRun};
use crate::control::Gain;
use crate::error::Result;
use crate::report::csv_text::{csv_number, csv_string};
use crate::report::files::write_atomic;
use crate::report::table::Table;
use crate::support::Support;
use crate::text::six_significant_fixed;

/// The case line above a table: file, theory, length, mesh, tip mass.
pub(crate) fn describe_case(case: &CaseSummary) -> String {
    let mut tip = match &case.tip_mass {
        Some(t) => format!("tip mass {} kg", six_significant_fixed(t.mass)),
        None => "no tip mass".into(),
    };
    let count = |n: usize, one: &str, many: &str| match n {
        0 => String::new(),
        1 => format!(", 1 {one}"),
        n => format!(", {n} {many}"),
    };
    tip.push_str(&count(
        case.attachments.masses.len(),
        "point mass",
        "point masses",
    ));
    tip.push_str(&count(case.attachments.springs.len(), "spring", "springs"));
    let segments = match case.segments.len() {
        1 => String::new(),
        k => format!(" in {k} segments"),
    };
    let supports = if (case.left, case.right) == (Support::Clamped, Support::Free) {
        String::new()
    } else {
        format!(", {}–{}", case.left, case.right)
    };
    format!(
        "{}: {} beam, L = {} m (L/h = {}), {} elements{segments}{supports}, {}",
        case.file,
        case.theory,
        six_significant_fixed(case.length),
        six_significant_fixed(case.aspect_ratio),
        case.elements,
        tip
    )
}

/// `G = …`, or every channel's `G_j` after a per-channel calibration.
fn gains_words(gain: f64, calibration: Option<&crate::analysis::response::Calibration>) -> String {
    match calibration {
        Some(c) if !c.channel_gain_ratios.is_empty() => {
            format!("G_j = {}", channel_gains(gain, &c.channel_gain_ratios))
        }
        _ => format!("G = {}", six_significant_fixed(gain)),
    }
}

/// Every channel's gain `G · ratio_j`, from `x = 0`: `a, b, …`.
fn channel_gains(gain: f64, ratios: &[f64]) -> String {
    ratios
        .iter()
        .map(|r| six_significant_fixed(gain * r))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The controller line: law, gain or its calibration, clip, loop dynamics.
pub(crate) fn describe_controller(case: &CaseSummary) -> String {
    let gain = match case.gain {
        Gain::Fixed(g) if !case.channel_gain_ratios.is_empty() => format!(
            "G = {} (channels from x = 0)",
            channel_gains(g, &case.channel_gain_ratios)
        ),
        Gain::Fixed(g) => format!("G = {}", six_significant_fixed(g)),
        Gain::Calibrated { voltage_limit } => {
            format!(
                "G calibrated to {} V peak",
                six_significant_fixed(voltage_limit)
            )
        }
        Gain::CalibratedPerChannel { voltage_limit } => {
            format!(
                "G_j calibrated to {} V peak on every channel",
                six_significant_fixed(voltage_limit)
            )
        }
    };
    let clip = match case.saturation {
        Some(limit) => format!(", clipped at ±{} V", six_significant_fixed(limit)),
        None => String::new(),
    };
    let loop_line = if case.dynamics.is_ideal() {
        String::new()
    } else {
        format!("\nloop: {}", case.dynamics.describe())
    };
    format!("control law: {}, {gain}{clip}{loop_line}", case.law)
}

/// `smartbeam section`.
pub(crate) fn section_text(run: &Described<SectionProperties>) -> String {
    if !run.laminates.is_empty() {
        return laminates_text(run);
    }
    let s = &run.section;
    let mut t = Table::new(describe_case(&run.case), &["property", "value", "unit"]);
    let mut add = |name: &str, value: f64, unit: &str| {
        t.row(vec![name.into(), six_significant_fixed(value), unit.into()]);
    };
    add("thickness h", s.thickness, "m");
    add("width b", s.width, "m");
    add("I1 (mass per length)", s.mass_per_length, "kg/m");
    add("I3 (rotary inertia)", s.rotary_inertia, "kg m");
    add("EI (bending stiffness)", s.bending_stiffness, "N m^2");
    add("kGA (shear stiffness)", s.shear_stiffness, "N");
    add("k (shear correction)", s.shear_correction, "-");
    add(
        "J1 (actuation moment per volt)",
        s.actuation_coefficient,
        "N m/V",
    );
    let mut text = t.render();
    if !s.sensors.is_empty() {
        let mut t = Table::new(
            "\nsensor layers",
            &["layer", "material", "z (m)", "b d31 Y z (C/rad)", "C_s (F)"],
        );
        for (k, c) in s.sensors.iter().zip(&run.sensor_capacitances) {
            t.row(vec![
                k.layer.to_string(),
                k.material.clone(),
                six_significant_fixed(k.centroid),
                six_significant_fixed(k.charge_coefficient),
                six_significant_fixed(*c),
            ]);
        }
        text.push_str(&t.render());
    }
    text
}

/// `smartbeam section` of a segmented beam: one column per laminate.
fn laminates_text(run: &Described<SectionProperties>) -> String {
    let mut header = vec!["property".to_string()];
    header.extend(run.laminates.iter().map(|l| l.name.clone()));
    header.push("unit".into());
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut t = Table::new(describe_case(&run.case), &header);
    type Property = fn(&crate::laminate::Section) -> f64;
    let rows: [(&str, Property, &str); 7] = [
        ("thickness h", |s| s.thickness, "m"),
        ("width b", |s| s.width, "m"),
        ("I1 (mass per length)", |s| s.mass_per_length, "kg/m"),
        ("I3 (rotary inertia)", |s| s.rotary_inertia, "kg m"),
        ("EI (bending stiffness)", |s| s.bending_stiffness, "N m^2"),
        ("kGA (shear stiffness)", |s| s.shear_stiffness, "N"),
        (
            "J1 (actuation moment per volt)",
            |s| s.actuation_coefficient,
            "N m/V",
        ),
    ];
    for (name, value, unit) in rows {
        let mut row = vec![name.to_string()];
        row.extend(
            run.laminates
                .iter()
                .map(|l| six_significant_fixed(value(&l.section))),
        );
        row.push(unit.into());
        t.row(row);
    }
    let mut row = vec!["sensor layers".to_string()];
    row.extend(
        run.laminates
            .iter()
            .map(|l| l.section.sensors.len().to_string()),
    );
    row.push(String::new());
    t.row(row);
    t.render()
}

/// `smartbeam static`.
pub(crate) fn static_text(run: &Described<StaticResult>) -> String {
    let what = match &run.load {
        StaticLoad::TipLoad(p) => format!("tip load P = {} N", six_significant_fixed(*p)),
        StaticLoad::Voltage(v) if run.channels.len() > 1 => {
            format!(
                "actuator voltage V = {} V on every channel",
                six_significant_fixed(*v)
            )
        }
        StaticLoad::Voltage(v) => format!("actuator voltage V = {} V", six_significant_fixed(*v)),
        StaticLoad::ChannelVoltages(v) => format!(
            "actuator voltages {}",
            run.channels
                .iter()
                .zip(v)
                .map(|(c, v)| format!("{} = {} V", c.name, six_significant_fixed(*v)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        StaticLoad::PointLoad { x, force } => {
            format!(
                "transverse force P = {} N at x = {} m",
                six_significant_fixed(*force),
                six_significant_fixed(*x)
            )
        }
    };
    let mut t = Table::new(
        format!("{}\n{what}", describe_case(&run.case)),
        &["quantity", "value", "unit"],
    );
    let mut add = |name: String, value: f64, unit: &str| {
        t.row(vec![name, six_significant_fixed(value), unit.into()]);
    };
    add("tip deflection W(L)".into(), run.tip_deflection, "m");
    add("tip rotation phi(L)".into(), run.tip_rotation, "rad");
    add("tip slope W'(L)".into(), run.tip_slope, "rad");
    for (k, (q, v)) in run
        .sensor_charges
        .iter()
        .zip(&run.sensor_voltages)
        .enumerate()
    {
        if run.channels.len() <= 1 {
            add(format!("sensor {} charge", k + 1), *q, "C");
            add(format!("sensor {} voltage", k + 1), *v, "V");
        }
    }
    if run.channels.len() > 1 {
        for c in &run.channels {
            add(
                format!("{}: phi(x_e) - phi(x_s)", c.name),
                c.rotation_difference,
                "rad",
            );
            for (k, (q, v)) in c.sensor_charges.iter().zip(&c.sensor_voltages).enumerate() {
                add(format!("{}: sensor {} charge", c.name, k + 1), *q, "C");
                add(format!("{}: sensor {} voltage", c.name, k + 1), *v, "V");
            }
        }
    }
    let mut text = t.render();
    let mut shape = Table::new("\ndeflected shape", &["x (m)", "W (m)", "phi (rad)"]);
    for p in &run.shape {
        shape.row(vec![
            six_significant_fixed(p.x),
            six_significant_fixed(p.deflection),
            six_significant_fixed(p.rotation),
        ]);
    }
    text.push_str(&shape.render());
    text
}

/// `smartbeam modal`.
pub(crate) fn modal_text(run: &Described<Modes>) -> String {
    let mut t = Table::new(
        describe_case(&run.case),
        &["mode", "f (Hz)", "omega (rad/s)"],
    );
    for (k, (f, w)) in run
        .frequencies_hz
        .iter()
        .zip(&run.angular_frequencies)
        .enumerate()
    {
        t.row(vec![
            (k + 1).to_string(),
            six_significant_fixed(*f),
            six_significant_fixed(*w),
        ]);
    }
    t.render()
}

/// Writes `mode_shapes.csv` (x, then W and φ of every mode at the nodes) and
/// `frequencies.csv` into `dir`.
pub(crate) fn write_modes(modes: &Modes, dir: &Path) -> Result<()> {
    let mut header = vec!["x".to_string()];
    for k in 1..=modes.mode_shapes.len() {
        header.push(format!("mode{k}_deflection"));
        header.push(format!("mode{k}_rotation"));
    }
    let nodes = modes.mode_shapes.first().map_or(0, |s| s.x.len());
    let rows: Vec<Vec<String>> = (0..nodes)
        .map(|i| {
            let mut row = vec![csv_number(Some(modes.mode_shapes[0].x[i]))];
            for shape in &modes.mode_shapes {
                row.push(csv_number(Some(shape.deflection[i])));
                row.push(csv_number(Some(shape.rotation[i])));
            }
            row
        })
        .collect();
    write_atomic(
        &dir.join("mode_shapes.csv"),
        csv_string(&header, &rows)?.as_bytes(),
    )?;
    let rows: Vec<Vec<String>> = modes
        .frequencies_hz
        .iter()
        .zip(&modes.angular_frequencies)
        .enumerate()
        .map(|(k, (f, w))| {
            vec![
                (k + 1).to_string(),
                csv_number(Some(*f)),
                csv_number(Some(*w)),
            ]
        })
        .collect();
    let header = ["mode", "frequency_hz", "angular_frequency"].map(String::from);
    write_atomic(
        &dir.join("frequencies.csv"),
        csv_string(&header, &rows)?.as_bytes(),
    )
}

/// The settling cell of a simulation table.
fn settling_words(sim: &Simulation) -> String {
    match (sim.settling_time, sim.settling) {
        (Some(ts), _) => six_significant_fixed(ts),
        (None, Settling::Never) => "never (a mode grows)".into(),
        (None, Settling::Undecided) => "undecided (decay rates below their error bounds)".into(),
        (None, _) => format!(
            "not settled within {} s",
            six_significant_fixed(sim.horizon)
        ),
    }
}

/// `smartbeam simulate`.
pub(crate) fn simulation_text(run: &Described<Simulation>) -> String {
    let sim = &run.result;
    let s = &sim.stability;
    let mut t = Table::new(
        format!(
            "{}\n{}",
            describe_case(&run.case),
            describe_controller(&run.case)
        ),
        &["quantity", "value", "unit"],
    );
    let mut add = |name: &str, value: String, unit: &str| {
        t.row(vec![name.into(), value, unit.into()]);
    };
    add("gain G", six_significant_fixed(sim.gain), "V s/(N m rad)");
    add("peak |V(t)|", six_significant_fixed(sim.peak_voltage), "V");
    if let Some(channel) = sim.peak_voltage_channel {
        add("  on channel", channel.to_string(), "");
    }
    add("  at t", six_significant_fixed(sim.peak_voltage_time), "s");
    add(
        "  searched on [0, T], T",
        six_significant_fixed(sim.peak_window),
        "s",
    );
    for (j, (g, peak)) in sim
        .channel_gains
        .iter()
        .zip(&sim.channel_peak_voltages)
        .enumerate()
    {
        add(
            &format!("channel {}: G_j, peak |V_j|", j + 1),
            format!(
                "{}, {}",
                six_significant_fixed(*g),
                six_significant_fixed(*peak)
            ),
            "V s/(N m rad), V",
        );
    }
    let initial = match run.case.initial_position {
        Some(s) => format!("initial deflection W({} L, 0)", six_significant_fixed(s)),
        None => "initial tip deflection W(L,0)".into(),
    };
    add(
        &initial,
        six_significant_fixed(sim.initial_tip_deflection),
        "m",
    );
    add(
        "2 % settling time",
        settling_words(sim),
        if sim.settling_time.is_some() { "s" } else { "" },
    );
    add("closed loop", s.describe(), "");
    add(
        "largest Re(lambda)",
        format!(
            "{} ± {}",
            six_significant_fixed(s.max_real_part),
            six_significant_fixed(s.max_real_part_error)
        ),
        "1/s",
    );
    add(
        "least damped mode",
        format!(
            "{} Hz, zeta = {}",
            six_significant_fixed(s.least_damped.frequency_hz),
            six_significant_fixed(s.least_damped.damping_ratio)
        ),
        "",
    );
    add("method", format!("{:?}", sim.method).to_lowercase(), "");
    t.render()
}

/// `smartbeam stability`: the verdict and the eigenvalues with `Im λ ≥ 0`, each with its
/// frequency and damping ratio `ζ = −Re λ/|λ|`.
pub(crate) fn stability_text(run: &Described<StabilityRun>) -> String {
    let s = &run.stability;
    let mut t = Table::new(
        format!(
            "{}\n{}{}\nclosed loop: {}, largest Re(lambda) = {} ± {} 1/s at {} Hz",
            describe_case(&run.case),
            describe_controller(&run.case),
            match run.case.gain {
                Gain::Fixed(_) => String::new(),
                Gain::Calibrated { .. } | Gain::CalibratedPerChannel { .. } => {
                    format!(
                        ", {}",
                        gains_words(run.gain.gain, run.gain.calibration.as_ref())
                    )
                }
            },
            s.describe(),
            six_significant_fixed(s.max_real_part),
            six_significant_fixed(s.max_real_part_error),
            six_significant_fixed(s.least_stable.frequency_hz)
        ),
        &["Re(lambda) (1/s)", "Im(lambda) (rad/s)", "f (Hz)", "zeta"],
    );
    for [re, im] in s.eigenvalues.iter().filter(|l| l[1] >= 0.0) {
        let norm = re.hypot(*im);
        t.row(vec![
            six_significant_fixed(*re),
            six_significant_fixed(*im),
            six_significant_fixed(im / (2.0 * std::f64::consts::PI)),
            six_significant_fixed(-re / norm),
        ]);
    }
    t.render()
}

/// `smartbeam export` without `--out`: the model's size and signals.
pub(crate) fn state_space_text(run: &Described<StateSpace>) -> String {
    let ss = &run.result;
    let gain = match ss.gain {
        Some(g) => format!(", G = {}", six_significant_fixed(g)),
        None => String::new(),
    };
    let kind = match ss.kind {
        LoopKind::Open => "open",
        LoopKind::Closed => "closed",
    };
    let coordinates = match ss.coordinates {
        Coordinates::Modal => "modal",
        Coordinates::Physical => "physical",
    };
    let states = if ss.states.len() <= 6 {
        ss.states.join(", ")
    } else {
        format!(
            "{}, …, {}",
            ss.states[..3].join(", "),
            ss.states[ss.states.len() - 2..].join(", ")
        )
    };
    // Several channels: which patch each number is, and the closed loop's gain of each.
    let channels = if ss.channels.is_empty() {
        String::new()
    } else {
        let names: Vec<String> = ss
            .channels
            .iter()
            .enumerate()
            .map(|(j, name)| match ss.channel_gains.get(j) {
                Some(g) => format!("{} = {name} (G = {})", j + 1, six_significant_fixed(*g)),
                None => format!("{} = {name}", j + 1),
            })
            .collect();
        format!("  channels: {}\n", names.join(", "))
    };
    format!(
        "{}\n{kind} loop in {coordinates} coordinates{gain}: {} states, {} inputs, {} \
         outputs\n{channels}  inputs:  {}\n  outputs: {}\n  states:  {states}\n",
        describe_case(&run.case),
        ss.states.len(),
        ss.inputs.len(),
        ss.outputs.len(),
        ss.inputs.join(", "),
        ss.outputs.join(", "),
    )
}

/// File formats of `smartbeam export`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExportFormat {
    /// NumPy `.npz`: float64 arrays `A, B, C, D, x0` and unicode arrays `states, inputs,
    /// outputs`, plus 0-d arrays `gain` (NaN for the open loop) and `case` (the case
    /// summary as JSON text); with several channels also `channels` (their names) and,
    /// for the closed loop, `channel_gains` (`G_j`).
    Npz,
    /// One JSON object: the serialised [`Described<StateSpace>`].
    Json,
}

/// Writes the state-space model to `path` (atomically), refusing a file larger than
/// `output_limit` bytes before it is encoded.
pub(crate) fn write_state_space(
    run: &Described<StateSpace>,
    format: ExportFormat,
    path: &Path,
    output_limit: u64,
) -> Result<()> {
    let ss = &run.result;
    let (n, i, o) = (ss.states.len(), ss.inputs.len(), ss.outputs.len());
    let numbers = (n * n + n * i + o * n + o * i + n) as f64;
    // 8 bytes a number in npz; up to 25 characters in JSON
    let per_number = match format {
        ExportFormat::Npz => 8.0,
        ExportFormat::Json => 25.0,
    };
    let estimate = numbers * per_number;
    if estimate > output_limit as f64 {
        return Err(crate::Error::invalid_key(
            "--output-limit",
            format!(
                "the {n}-state model needs about {} in {} and the limit is {}: raise \
                 --output-limit, use --format npz, or fewer elements",
                crate::budget::bytes_text(estimate),
                if format == ExportFormat::Npz {
                    "npz"
                } else {
                    "JSON"
                },
                crate::budget::bytes_text(output_limit as f64)
            ),
        ));
    }
    let bytes = match format {
        ExportFormat::Json => run.to_json().into_bytes(),
        ExportFormat::Npz => npz_bytes(run).map_err(|e| crate::Error::Io {
            path: path.to_path_buf(),
            message: format!("cannot encode the npz file: {e}"),
        })?,
    };
    write_atomic(path, &bytes)
}

/// The `.npy` bytes of a float64 array of `shape` (C order).
fn npy_f64(shape: &[u64], data: &[f64]) -> std::io::Result<Vec<u8>> {
    use npyz::WriterBuilder;
    let mut bytes = Vec::new();
    let mut writer = npyz::WriteOptions::new()
        .default_dtype()
        .shape(shape)
        .writer(&mut bytes)
        .begin_nd()?;
    writer.extend(data.iter().copied())?;
    writer.finish()?;
    Ok(bytes)
}

/// The `.npy` bytes of a unicode array (`<U{longest}`) of `shape` holding `texts` (a 1-D
/// array of names, or a 0-d one for a single text: `str(z["case"])`).
fn npy_unicode(shape: &[u64], texts: &[&str]) -> std::io::Result<Vec<u8>> {
    use npyz::WriterBuilder;
    let longest = texts
        .iter()
        .map(|t| t.chars().count())
        .max()
        .unwrap_or(1)
        .max(1);
    let dtype = npyz::DType::Plain(
        format!("<U{longest}")
            .parse::<npyz::TypeStr>()
            .map_err(|e| std::io::Error::other(e.to_string()))?,
    );
    let mut bytes = Vec::new();
    let mut writer = npyz::WriteOptions::<str>::new()
        .dtype(dtype)
        .shape(shape)
        .writer(&mut bytes)
        .begin_nd()?;
    for text in texts {
        writer.push(text)?;
    }
    writer.finish()?;
    Ok(bytes)
}

fn npz_bytes(run: &Described<StateSpace>) -> std::io::Result<Vec<u8>> {
    let ss = &run.result;
    let matrix = |m: &Vec<Vec<f64>>, cols: usize| -> std::io::Result<Vec<u8>> {
        let data: Vec<f64> = m.iter().flatten().copied().collect();
        npy_f64(&[m.len() as u64, cols as u64], &data)
    };
    let (n, inputs) = (ss.states.len(), ss.inputs.len());
    let mut arrays: Vec<(&str, Vec<u8>)> = vec![
        ("A", matrix(&ss.a, n)?),
        ("B", matrix(&ss.b, inputs)?),
        ("C", matrix(&ss.c, n)?),
        ("D", matrix(&ss.d, inputs)?),
        ("x0", npy_f64(&[n as u64], &ss.x0)?),
        ("gain", npy_f64(&[], &[ss.gain.unwrap_or(f64::NAN)])?),
    ];
    let names = |names: &[String]| {
        let texts: Vec<&str> = names.iter().map(String::as_str).collect();
        npy_unicode(&[names.len() as u64], &texts)
    };
    arrays.push(("states", names(&ss.states)?));
    arrays.push(("inputs", names(&ss.inputs)?));
    arrays.push(("outputs", names(&ss.outputs)?));
    if !ss.channels.is_empty() {
        arrays.push(("channels", names(&ss.channels)?));
    }
    if !ss.channel_gains.is_empty() {
        let gains = &ss.channel_gains;
        arrays.push(("channel_gains", npy_f64(&[gains.len() as u64], gains)?));
    }
    let case = serde_json::to_string(&run.case).map_err(std::io::Error::other)?;
    arrays.push(("case", npy_unicode(&[], &[&case])?));
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Stored)
        .large_file(true);
    for (name, bytes) in arrays {
        zip.start_file(format!("{name}.npy"), options)
            .map_err(std::io::Error::other)?;
        std::io::Write::write_all(&mut zip, &bytes)?;
    }
    Ok(zip.finish().map_err(std::io::Error::other)?.into_inner())
}
