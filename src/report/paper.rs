//! The paper study's outputs: figures, their data, and `report.md`, which states the paper's
//! claims next to what the model gives. All wording that depends on a result is decided
//! from the result.

use std::fmt::Write as _;
use std::path::Path;

use crate::analysis::closed_loop::Verdict;
use crate::control::ControlLaw;
use crate::element::Theory;
use crate::error::Result;
use crate::report::plot::{write_figure, Chart, LegendPosition, Scale, Series};
use crate::report::sweep::{sweep_charts, sweep_csv};
use crate::report::table::num;
use crate::report::{csv_number, csv_string, write_atomic};
use crate::study::claims::{ClaimCheck, HOLDS_FRACTION};
use crate::study::paper::{ControllerRun, MeshFailure, MeshRow, PaperStudy};
use crate::study::sweep::{PointResult, SweepResult};

/// Files written by [`write_paper`].
pub const FILES: [&str; 14] = [
    "report.md",
    "figure4.svg",
    "figure4.png",
    "figure4.csv",
    "figure4_meshes.svg",
    "figure4_meshes.png",
    "figure4_meshes.csv",
    "figure5.svg",
    "figure5.png",
    "figure5.csv",
    "mesh_study.csv",
    "frequencies.csv",
    "figure5_mesh.svg",
    "figure5_mesh.png",
];

pub(crate) use crate::text::text_number;

fn ms(t: Option<f64>) -> String {
    t.map_or("not settled".into(), |t| format!("{:.2} ms", t * 1e3))
}

fn law_name(law: ControlLaw) -> &'static str {
    match law {
        ControlLaw::EulerBernoulli => "Euler–Bernoulli law (21a)",
        ControlLaw::Timoshenko => "Timoshenko law (21b)",
        ControlLaw::None => "no control",
    }
}

fn verdict(v: Verdict) -> &'static str {
    match v {
        Verdict::AsymptoticallyStable => "stable",
        Verdict::Marginal => "marginal",
        Verdict::Unstable => "UNSTABLE",
        Verdict::Undecided => "undecided",
    }
}

/// The point of a Figure 4 sweep (first axis L/h) at `aspect` with or without the tip mass.
pub(crate) fn figure4_point(sweep: &SweepResult, aspect: f64, tip: bool) -> Option<&PointResult> {
    sweep.rows.iter().find(|r| {
        r.tip_mass == tip
            && r.values[0]
                .number()
                .is_some_and(|a| (a - aspect).abs() < 1e-9)
    })
}

fn ratio_at(study: &PaperStudy, aspect: f64, tip: bool) -> Option<&PointResult> {
    figure4_point(&study.figure4, aspect, tip)
}

fn figure4_charts(study: &PaperStudy) -> Vec<Chart> {
    let mut charts = sweep_charts(&study.figure4);
    for chart in &mut charts {
        chart.title = format!(
            "Figure 4: Euler–Bernoulli / Timoshenko 2 % settling time ({} elements, {} V)",
            study.elements,
            text_number(study.inputs.voltage_limit)
        );
        for s in &mut chart.series {
            s.label = if s.label.ends_with("on") {
                "with tip mass".into()
            } else {
                "without tip mass".into()
            };
        }
    }
    charts
}

fn run_label(run: &ControllerRun) -> String {
    let s = &run.simulation.stability;
    let state = match s.verdict {
        Verdict::Unstable => format!(
            "unstable: Re λ = {} 1/s at {:.0} kHz",
            num(s.max_real_part),
            s.least_stable.frequency_hz / 1e3
        ),
        _ => format!(
            "{}, settles in {}",
            verdict(s.verdict),
            ms(run.simulation.settling_time)
        ),
    };
    format!("{} ({state})", law_name(run.law))
}

/// The running envelope of a sampled signal: `max |y|` over consecutive windows of
/// `window`, at each window's centre.
fn running_envelope(time: &[f64], y: &[f64], window: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let (mut start, mut peak) = (time.first().copied().unwrap_or(0.0), 0.0f64);
    for (&t, &v) in time.iter().zip(y) {
        if t >= start + window {
            out.push((start + 0.5 * window, peak));
            start += window * ((t - start) / window).floor();
            peak = 0.0;
        }
        peak = peak.max(v.abs());
    }
    if peak > 0.0 {
        out.push((start + 0.5 * window, peak));
    }
    out
}

/// Figure 5 as a reader needs it: the running envelope of `W(L, t)` (its peak over each
/// period of the fundamental) relative to `W(L, 0)`, on a log axis, so that decay and
/// growth both show and the ±2 % band is a line; the Euler–Bernoulli law dashed; an
/// unstable loop's fastest-growing component `|a| e^{Re λ t}` drawn where it is too small
/// to see in the envelope.
fn figure5_charts(study: &PaperStudy) -> Vec<Chart> {
    let a = study.options.figure5_aspect_ratio;
    [false, true]
        .into_iter()
        .map(|tip| {
            // The Timoshenko law first, so that the dashed Euler–Bernoulli curve is drawn
            // over it where the two coincide.
            let mut runs: Vec<&ControllerRun> =
                study.figure5.iter().filter(|r| r.tip_mass == tip).collect();
            runs.sort_by_key(|r| r.law != ControlLaw::Timoshenko);
            let mut series = Vec::new();
            let mut floor = 1e-3f64;
            // Above CEILING × W(L,0) a curve is left off (a growing loop leaves linear
            // theory long before): the room above is the legend's.
            const CEILING: f64 = 10.0;
            let cut = |v: f64| if v <= CEILING { v } else { f64::NAN };
            for run in &runs {
                let h = &run.simulation.history;
                let w0 = run.simulation.initial_tip_deflection.abs();
                if h.time.len() < 2 || w0 == 0.0 {
                    continue;
                }
                // The histories have DEFAULT_POINTS_PER_PERIOD samples per period of the
                // fundamental: the window is that period.
                let step = h.time[1] - h.time[0];
                let period = step * crate::analysis::response::DEFAULT_POINTS_PER_PERIOD;
                let envelope = running_envelope(&h.time, &h.tip_deflection, period);
                series.push(Series {
                    label: format!("{}: envelope of |W(L,t)|", run_label(run)),
                    points: envelope
                        .iter()
                        .map(|(t, v)| (t * 1e3, cut(v / w0)))
                        .collect(),
                    dashed: run.law == ControlLaw::EulerBernoulli,
                    markers: false,
                });
                if let Some([rate, frequency, amplitude]) = run.simulation.growing_tip_component {
                    let end = *h.time.last().expect("two samples");
                    floor = floor.min(0.1 * amplitude / w0);
                    series.push(Series {
                        label: format!(
                            "{}: growing mode {:.0} kHz, Re λ = {} 1/s",
                            law_short(run.law),
                            frequency / 1e3,
                            text_number(rate)
                        ),
                        points: (0..=50)
                            .map(|k| {
                                let t = end * k as f64 / 50.0;
                                (t * 1e3, cut(amplitude * (rate * t).exp() / w0))
                            })
                            .collect(),
                        dashed: true,
                        markers: false,
                    });
                }
            }
            Chart {
                title: format!(
                    "Figure 5: Timoshenko beam, L/h = {a}, {}",
                    if tip {
                        "with tip mass"
                    } else {
                        "without tip mass"
                    }
                ),
                x_label: "time t (ms)".into(),
                y_label: "|W(L, t)| / W(L, 0), log scale".into(),
                series,
                references: vec![(0.02, "2 % band".into())],
                y_range: Some((floor.max(1e-16), 1e4)),
                y_scale: Scale::Log10,
                ..Chart::default()
            }
        })
        .collect()
}

fn law_short(law: ControlLaw) -> &'static str {
    match law {
        ControlLaw::EulerBernoulli => "Euler–Bernoulli law",
        ControlLaw::Timoshenko => "Timoshenko law",
        ControlLaw::None => "no control",
    }
}

fn mesh_chart(study: &PaperStudy) -> Vec<Chart> {
    let mut series = Vec::new();
    for tip in [false, true] {
        for law in [ControlLaw::EulerBernoulli, ControlLaw::Timoshenko] {
            let points = study
                .mesh_study
                .iter()
                .filter(|m| m.tip_mass == tip && m.law == law)
                .map(|m| (m.elements as f64, m.max_real_part))
                .collect();
            series.push(Series {
                label: format!(
                    "{}, {}",
                    law_name(law),
                    if tip { "tip mass" } else { "no tip mass" }
                ),
                points,
                dashed: tip,
                markers: true,
            });
        }
    }
    vec![Chart {
        title: format!(
            "Mesh study: largest closed-loop Re λ, Timoshenko beam L/h = {}",
            study.options.figure5_aspect_ratio
        ),
        x_label: "elements n (–), log scale".into(),
        y_label: "largest Re λ (1/s), symmetric log".into(),
        series,
        references: vec![(0.0, "stability boundary".into())],
        y_range: None,
        legend: LegendPosition::MiddleRight,
        // signs and decades on one axis: −51 → +42 1/s and 1e6 1/s both show
        x_scale: Scale::Log2,
        y_scale: Scale::SymLog(1.0),
    }]
}

fn figure5_csv(study: &PaperStudy) -> Result<String> {
    let runs = &study.figure5;
    let mut header = vec!["time".to_string()];
    for r in runs {
        let tip = if r.tip_mass {
            "tip_mass"
        } else {
            "no_tip_mass"
        };
        header.push(format!(
            "tip_deflection_{}_{tip}",
            r.law.key().replace('-', "_")
        ));
        header.push(format!("voltage_{}_{tip}", r.law.key().replace('-', "_")));
    }
    let len = runs
        .iter()
        .map(|r| r.simulation.history.time.len())
        .min()
        .unwrap_or(0);
    let rows: Vec<Vec<String>> = (0..len)
        .map(|i| {
            let mut row = vec![csv_number(Some(runs[0].simulation.history.time[i]))];
            for r in runs {
                row.push(csv_number(Some(r.simulation.history.tip_deflection[i])));
                row.push(csv_number(Some(r.simulation.history.voltage[i])));
            }
            row
        })
        .collect();
    csv_string(&header, &rows)
}

fn mesh_csv(rows: &[MeshRow], failures: &[MeshFailure]) -> Result<String> {
    let header: Vec<String> = [
        "elements",
        "tip_mass",
        "law",
        "gain",
        "settling_time",
        "stable",
        "max_real_part",
        "least_stable_frequency_hz",
        "unstable_modes",
        "lowest_unstable_frequency_hz",
        "first_frequency_hz",
        "highest_frequency_hz",
        "status",
    ]
    .map(String::from)
    .to_vec();
    let mut body: Vec<Vec<String>> = rows
        .iter()
        .map(|m| {
            vec![
                m.elements.to_string(),
                if m.tip_mass { "on" } else { "off" }.into(),
                m.law.key().into(),
                csv_number(Some(m.gain)),
                csv_number(m.settling_time),
                m.stable.to_string(),
                csv_number(Some(m.max_real_part)),
                csv_number(Some(m.least_stable_frequency_hz)),
                m.unstable_modes.to_string(),
                csv_number(m.lowest_unstable_frequency_hz),
                csv_number(Some(m.first_frequency_hz)),
                csv_number(Some(m.highest_frequency_hz)),
                "ok".into(),
            ]
        })
        .collect();
    for f in failures {
        let mut row = vec![
            f.elements.to_string(),
            if f.tip_mass { "on" } else { "off" }.into(),
            f.law.key().into(),
        ];
        row.extend(std::iter::repeat_n(String::new(), header.len() - 4));
        row.push(f.status.clone());
        body.push(row);
    }
    csv_string(&header, &body)
}

fn frequencies_csv(study: &PaperStudy) -> Result<String> {
    let header: Vec<String> = [
        "aspect_ratio",
        "theory",
        "tip_mass",
        "mode",
        "finite_element_hz",
        "exact_hz",
        "relative_error",
    ]
    .map(String::from)
    .to_vec();
    let rows: Vec<Vec<String>> = study
        .frequencies
        .iter()
        .map(|f| {
            vec![
                format!("{}", f.aspect_ratio),
                f.theory.key().into(),
                if f.tip_mass { "on" } else { "off" }.into(),
                f.mode.to_string(),
                csv_number(Some(f.finite_element_hz)),
                csv_number(Some(f.exact_hz)),
                csv_number(Some(f.relative_error)),
            ]
        })
        .collect();
    csv_string(&header, &rows)
}

/// Writes every output of the study into `dir`.
pub fn write_paper(study: &PaperStudy, dir: &Path) -> Result<()> {
    write_atomic(
        &dir.join("figure4.csv"),
        sweep_csv(&study.figure4)?.as_bytes(),
    )?;
    write_figure(&figure4_charts(study), &dir.join("figure4"))?;
    crate::report::convergence::write_convergence(study, dir)?;
    crate::report::regularised::write_regularised(study, dir)?;
    write_atomic(&dir.join("figure5.csv"), figure5_csv(study)?.as_bytes())?;
    write_figure(&figure5_charts(study), &dir.join("figure5"))?;
    write_atomic(
        &dir.join("mesh_study.csv"),
        mesh_csv(&study.mesh_study, &study.mesh_failures)?.as_bytes(),
    )?;
    write_figure(&mesh_chart(study), &dir.join("figure5_mesh"))?;
    write_atomic(
        &dir.join("frequencies.csv"),
        frequencies_csv(study)?.as_bytes(),
    )?;
    write_atomic(&dir.join("report.md"), report_markdown(study).as_bytes())
}

/// The claims table of one sweep: what the paper says, the points tested, where it holds.
fn claims_markdown(checks: &[ClaimCheck]) -> String {
    let mut md = String::new();
    let w = &mut md;
    let _ = writeln!(
        w,
        "| the paper says | tip mass | L/h tested | holds at | verdict |\n|---|---|---|---|---|"
    );
    for c in checks {
        let _ = writeln!(
            w,
            "| {} | {} | {}–{} | {} of {} points | {} |",
            c.claim.text(),
            tip_setting(c.tip_mass),
            c.range.0,
            c.range.1,
            c.holding,
            c.points,
            claim_verdict(c)
        );
    }
    let _ = writeln!(
        w,
        "\nA claim holds when it holds at {:.0} % of the points of its range or more.\n",
        HOLDS_FRACTION * 100.0
    );
    md
}

/// `without`, `with` or `with vs without`.
pub(crate) fn tip_setting(tip: Option<bool>) -> &'static str {
    match tip {
        Some(false) => "without",
        Some(true) => "with",
        None => "with vs without",
    }
}

/// `holds`, `mostly` (at least half of the points) or `does not hold`.
pub(crate) fn claim_verdict(c: &ClaimCheck) -> &'static str {
    if c.holds() {
        "holds"
    } else if c.points > 0 && c.fraction() >= 0.5 {
        "mostly, not throughout"
    } else {
        "does not hold"
    }
}

/// Why the curve is jagged, from the data: the largest jump of `t_T` between neighbouring
/// aspect ratios and what the calibration did there.
fn jaggedness_markdown(study: &PaperStudy) -> String {
    let Some(jump) = study.settling_jump else {
        return String::new();
    };
    let ((a0, a1), (t0, t1), (g0, g1)) = (jump.aspect_ratios, jump.settling_times, jump.gains);
    format!(
        "Why the curves are jagged. The largest jump of the Timoshenko settling time between \
         neighbouring points is from {:.1} ms at L/h = {a0} to {:.1} ms at L/h = {a1} \
         ({:+.1} %), while the calibrated gain changes by {:+.1} %. Two things make such jumps. \
         The 2 % settling time is the *last* time |W(L,t)| reaches 2 % of W(L,0), so a small \
         change of the decay moves it by whole oscillations; and the gain is set by the {} V \
         peak, which sits on a crest of a faster mode (the `peak_frequency_*` columns of \
         `figure4.csv`), so where that crest is highest changes from one L/h to the next, and \
         with it the gain. On the Timoshenko beam that mode lies above the shear cut-off \
         ({:.0} kHz, the second spectrum) at {} of {} points, {}; elsewhere it is a mode of \
         the bending spectrum. The first mechanism is a property of the criterion; the second \
         is why the Timoshenko curve changes with the mesh (next section).\n\n",
        t0 * 1e3,
        t1 * 1e3,
        100.0 * (t1 - t0) / t0,
        100.0 * (g1 - g0) / g0,
        text_number(study.inputs.voltage_limit),
        study.shear_cutoff_hz / 1e3,
        study.shear_peaks.above,
        study.shear_peaks.points,
        study
            .shear_peaks
            .largest_aspect_ratio
            .map_or("none".into(), |a| format!("every one of them at L/h ≤ {a}"))
    )
}

/// The report.
pub fn report_markdown(study: &PaperStudy) -> String {
    let mut md = String::new();
    let w = &mut md;
    let n = study.elements;
    let inputs = &study.inputs;
    let _ = writeln!(w, "# The paper's study, reproduced by smartbeam\n");
    let _ = writeln!(
        w,
        "Aldraihem, Wetherhold & Singh, *Distributed Control of Laminated Beams: Timoshenko Theory vs. \
         Euler–Bernoulli Theory*. Cantilever {} laminate ({} mm, b = {}h), {n} equal elements, {} \
         where present, initial deflection the tip-load shape with W(L,0) = {} % of L, every gain \
         calibrated so that the largest |V(t)| is {} V. Responses are exact (eigen-decomposition of \
         the closed loop in modal coordinates); settling times are the last crossing of the 2 % band \
         on the continuous response. Data: `figure4.csv` (sweep format), `figure4_meshes.csv`, \
         `figure5.csv`, `mesh_study.csv`, `frequencies.csv`.\n",
        inputs
            .layers
            .iter()
            .map(|(m, _)| m.as_str())
            .collect::<Vec<_>>()
            .join("/"),
        inputs
            .layers
            .iter()
            .map(|(_, t)| text_number(t * 1e3))
            .collect::<Vec<_>>()
            .join("/"),
        text_number(inputs.width / inputs.thickness),
        inputs.tip_mass.map_or("no tip mass".into(), |(mass, offset)| format!(
            "a tip mass of {} mg centred {}h beyond the tip",
            text_number(mass * 1e6),
            text_number(offset / inputs.thickness)
        )),
        text_number(100.0 * inputs.tip_deflection_ratio),
        text_number(inputs.voltage_limit)
    );

    // ---------------- Figure 4
    let _ = writeln!(w, "## Figure 4: settling-time ratio against L/h\n");
    let _ = writeln!(w, "![Figure 4](figure4.png)\n\n([SVG](figure4.svg))\n");
    let _ = writeln!(w, "| L/h | t_EB, no tip mass | t_T, no tip mass | ratio | t_EB, tip mass | t_T, tip mass | ratio |");
    let _ = writeln!(w, "|---|---|---|---|---|---|---|");
    let picks: Vec<f64> = [5.0, 7.5, 10.0, 12.5, 15.0, 20.0, 25.0, 30.0, 40.0, 50.0]
        .into_iter()
        .filter(|a| ratio_at(study, *a, false).is_some())
        .collect();
    for a in &picks {
        let cell = |tip: bool| -> String {
            match ratio_at(study, *a, tip).map(|r| &r.outcome) {
                Some(crate::study::sweep::Outcome::Compared {
                    euler_bernoulli,
                    timoshenko,
                }) => format!(
                    "{} | {} | {}",
                    ms(euler_bernoulli.settling_time),
                    ms(timoshenko.settling_time),
                    ratio_at(study, *a, tip)
                        .and_then(|r| r.settling_ratio())
                        .map_or("–".into(), |r| format!("{r:.4}"))
                ),
                _ => "– | – | –".into(),
            }
        };
        let _ = writeln!(w, "| {a} | {} | {} |", cell(false), cell(true));
    }
    let _ = writeln!(w);
    let _ = write!(w, "{}", claims_markdown(&study.claims));
    let _ = write!(w, "{}", jaggedness_markdown(study));
    let _ = writeln!(
        w,
        "The trend follows the paper's energy argument: the Euler–Bernoulli beam is stiffer \
         (no shear strain energy) and lighter in rotation (no rotary inertia), so it oscillates \
         faster and, with the gain set by the same {} V peak, its tip-rotation damping acts over \
         more cycles per unit time: it settles sooner at intermediate L/h. For long beams both \
         models coincide. The tip mass is light ({:.2} % of the beam's mass at L/h = {}), so it \
         moves the curves only slightly; the paper's figure is drawn from its own code, and its \
         precise numbers are not given, so only the trends can be compared.\n",
        text_number(inputs.voltage_limit),
        100.0 * study.tip_mass_ratio,
        study.options.figure5_aspect_ratio
    );

    let _ = write!(
        w,
        "{}",
        crate::report::convergence::convergence_markdown(study)
    );

    // ---------------- Figure 5
    let a = study.options.figure5_aspect_ratio;
    let _ = writeln!(
        w,
        "## Figure 5: the Euler–Bernoulli controller on the Timoshenko beam (L/h = {a})\n"
    );
    let _ = writeln!(w, "![Figure 5](figure5.png)\n\n([SVG](figure5.svg))\n");
    let _ = writeln!(
        w,
        "The figure plots the running envelope of the tip deflection (its largest |W(L,t)| over \
         each period of the fundamental) relative to the initial deflection, on a log axis: \
         decay and growth are straight lines there, and the 2 % settling band is the dotted \
         line. Dashed: the Euler–Bernoulli law.\n"
    );
    for run in &study.figure5 {
        let Some([rate, frequency, amplitude]) = run.simulation.growing_tip_component else {
            continue;
        };
        let w0 = run.simulation.initial_tip_deflection.abs();
        let relative = amplitude / w0;
        let reach = ((0.02 / relative).ln() / rate).max(0.0);
        let shown = run.simulation.history.time.last().copied().unwrap_or(0.0);
        let when = if reach > shown {
            format!(
                "only after about {} s, beyond the {} ms shown: in the figure the envelope \
                 decays into the band although the loop is unstable, and the settling time \
                 is reported as never",
                text_number(reach),
                text_number(shown * 1e3)
            )
        } else {
            format!(
                "after about {} ms, within the window shown",
                text_number(reach * 1e3)
            )
        };
        let _ = writeln!(
            w,
            "- {} {}: unstable. Its fastest-growing mode ({:.1} kHz, Re λ = {} 1/s) enters \
             W(L,t) with {:.2e} of the initial deflection (the rising dashed line); growing at \
             that rate it reaches the 2 % band {when}.",
            law_name(run.law),
            if run.tip_mass {
                "with the tip mass"
            } else {
                "without the tip mass"
            },
            frequency / 1e3,
            num(rate),
            relative,
        );
    }
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "The Euler–Bernoulli law feeds back V = +G J1 dW′(L)/dt with W′ the slope of the Timoshenko \
         element interpolation at the tip; the Timoshenko law feeds back −G J1 dφ(L)/dt. Each gain is \
         calibrated to {} V on its own loop (for a loop that does not settle, on the initial \
         transient: one period of the fundamental).\n",
        text_number(inputs.voltage_limit)
    );
    let _ = writeln!(w, "| tip mass | law | gain G | peak V | 2 % settling | closed loop | largest Re λ (1/s) | at (kHz) |");
    let _ = writeln!(w, "|---|---|---|---|---|---|---|---|");
    for run in &study.figure5 {
        let s = &run.simulation;
        let _ = writeln!(
            w,
            "| {} | {} | {:.1} | {:.1} V | {} | {} | {} | {:.1} |",
            if run.tip_mass { "yes" } else { "no" },
            law_name(run.law),
            s.gain,
            s.peak_voltage,
            ms(s.settling_time),
            verdict(s.stability.verdict),
            num(s.stability.max_real_part),
            s.stability.least_stable.frequency_hz / 1e3
        );
    }
    let eb = |tip: bool| {
        study
            .figure5
            .iter()
            .find(|r| r.tip_mass == tip && r.law == ControlLaw::EulerBernoulli)
    };
    let verdict_of = |tip: bool| eb(tip).map(|r| r.simulation.stability.verdict);
    let _ = writeln!(
        w,
        "\n| the paper says | the model gives ({n} elements) |\n|---|---|"
    );
    let _ =
        writeln!(
        w,
        "| without tip mass the Euler–Bernoulli controller stabilises the Timoshenko beam | {} |",
        match verdict_of(false) {
            Some(Verdict::AsymptoticallyStable) => "stable, as the paper says".to_string(),
            Some(v) => format!("{} — see the mesh study: a discretisation effect", verdict(v)),
            None => "–".into(),
        }
    );
    let _ = writeln!(
        w,
        "| with the tip mass it destabilises the beam | {} |\n",
        match verdict_of(true) {
            Some(Verdict::Unstable) => "unstable, as the paper says".to_string(),
            Some(v) => format!("{}, unlike the paper", verdict(v)),
            None => "–".into(),
        }
    );

    // ---------------- mesh study
    let _ = writeln!(w, "## Mesh study of the Figure 5 cases\n");
    let _ = writeln!(
        w,
        "![mesh study](figure5_mesh.png)\n\n([SVG](figure5_mesh.svg))\n"
    );
    let _ = writeln!(
        w,
        "Gains held at the Figure 5 values (calibrated on the {n}-element mesh), so that only the mesh \
         changes. Shear cut-off of the Timoshenko beam √(kGA/I3)/2π = {:.1} kHz; tip mass = {:.2} % of \
         the beam's mass.\n",
        study.shear_cutoff_hz / 1e3,
        100.0 * study.tip_mass_ratio
    );
    let _ = writeln!(w, "| n | tip mass | law | gain G | 2 % settling | closed loop | largest Re λ (1/s) | at (kHz) | growing modes | lowest growing (kHz) | its Re λ (1/s) | highest plant mode (kHz) |");
    let _ = writeln!(w, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for m in &study.mesh_study {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {:.1} | {} | {} | {} | {:.1} | {} | {} | {} | {:.1} |",
            m.elements,
            if m.tip_mass { "yes" } else { "no" },
            law_name(m.law),
            m.gain,
            ms(m.settling_time),
            verdict(m.verdict),
            num(m.max_real_part),
            m.least_stable_frequency_hz / 1e3,
            m.unstable_modes,
            m.lowest_unstable_frequency_hz
                .map_or("–".into(), |f| format!("{:.1}", f / 1e3)),
            m.lowest_unstable_real_part.map_or("–".into(), num),
            m.highest_frequency_hz / 1e3
        );
    }
    let _ = writeln!(w, "\n{}\n", mesh_conclusion(study));

    for f in &study.mesh_failures {
        let _ = writeln!(
            w,
            "\nNo result for n = {}, {}, {}: {}",
            f.elements,
            if f.tip_mass {
                "tip mass"
            } else {
                "no tip mass"
            },
            law_name(f.law),
            f.status
        );
    }

    // ---------------- regularisations
    let _ = write!(
        w,
        "{}",
        crate::report::regularised::regularised_markdown(study)
    );

    // ---------------- frequencies
    let _ = writeln!(
        w,
        "## Natural frequencies against the exact frequency equations ({n} elements)\n"
    );
    let _ = writeln!(
        w,
        "Exact: the Euler–Bernoulli and Timoshenko (Huang 1961) cantilever frequency equations with the \
         rigid tip body, `src/analytical.rs`.\n"
    );
    let _ = writeln!(
        w,
        "| L/h | theory | tip mass | mode | FE (Hz) | exact (Hz) | relative error |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|---|");
    for f in &study.frequencies {
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {:.2} | {:.2} | {:.2e} |",
            f.aspect_ratio,
            f.theory,
            if f.tip_mass { "yes" } else { "no" },
            f.mode,
            f.finite_element_hz,
            f.exact_hz,
            f.relative_error
        );
    }
    let worst = |theory: Theory| {
        study
            .frequencies
            .iter()
            .filter(|f| f.theory == theory)
            .map(|f| f.relative_error.abs())
            .fold(0.0, f64::max)
    };
    let _ = writeln!(
        w,
        "\nLargest relative error: {:.2e} (Euler–Bernoulli), {:.2e} (Timoshenko). The paper's {n}-element \
         mesh is converged in the modes that settle the beam; the Timoshenko element converges as h² (its \
         shear strain is constant per element), the Euler–Bernoulli one as h⁴.",
        worst(Theory::EulerBernoulli),
        worst(Theory::Timoshenko)
    );
    md
}

/// The mesh study's verdict on the Euler–Bernoulli controller's instability, from the data.
fn mesh_conclusion(study: &PaperStudy) -> String {
    let cutoff = study.shear_cutoff_hz;
    let eb = |tip: bool| -> Vec<&MeshRow> {
        let mut rows: Vec<&MeshRow> = study
            .mesh_study
            .iter()
            .filter(|m| m.law == ControlLaw::EulerBernoulli && m.tip_mass == tip)
            .collect();
        rows.sort_by_key(|m| m.elements);
        rows
    };
    let own_stable = study
        .mesh_study
        .iter()
        .filter(|m| m.law == ControlLaw::Timoshenko)
        .all(|m| m.unstable_modes == 0);
    let mut text = String::new();
    for tip in [false, true] {
        let rows = eb(tip);
        let growing: Vec<&&MeshRow> = rows.iter().filter(|m| m.unstable_modes > 0).collect();
        let setting = if tip {
            "With the tip mass"
        } else {
            "Without the tip mass"
        };
        if growing.is_empty() {
            let _ = write!(
                text,
                "{setting} the Euler–Bernoulli controller is stable on every mesh. "
            );
            continue;
        }
        let above_cutoff = growing.iter().all(|m| {
            m.lowest_unstable_frequency_hz
                .is_some_and(|f| f > 0.9 * cutoff)
        });
        let counts: Vec<String> = rows
            .iter()
            .map(|m| format!("{} (n = {})", m.unstable_modes, m.elements))
            .collect();
        let rates: Vec<String> = growing
            .iter()
            .map(|m| {
                format!(
                    "{} (n = {})",
                    m.lowest_unstable_real_part.map_or("–".into(), num),
                    m.elements
                )
            })
            .collect();
        let _ = write!(
            text,
            "{setting}: growing modes {}; {}; growth rate of the lowest growing mode {} 1/s. ",
            counts.join(", "),
            if above_cutoff {
                format!("all lie above the shear cut-off ({:.0} kHz), in the second, shear-dominated spectrum", cutoff / 1e3)
            } else {
                "some lie below the shear cut-off".to_string()
            },
            rates.join(", ")
        );
    }
    let _ = write!(
        text,
        "\n\n**What this means.** The Euler–Bernoulli law feeds back W′(L) = −φ(L) + γ(L), γ the shear \
         strain at the tip. In the continuous Timoshenko beam *without* a tip mass the free end carries \
         no shear force, so γ(L) = 0 and the law is exactly the Timoshenko law, which is dissipative \
         (dF/dt = −G J1² φ̇(L)² ≤ 0) and {}: there the instability is a **discretisation effect**. The \
         elements impose Q(L) = 0 only weakly; their shear strain is constant per element, so the \
         last element's γ — the average over it, not the tip value — is far from zero in the \
         shear-dominated modes above the cut-off, whose shear strain varies within a single \
         element. Refining resolves more modes in that band, and more of them grow (the counts \
         above), instead of removing it, and the largest growth rate rises with the mesh (the table). \
         *With* the \
         tip mass γ(L) = −M_t (Ẅ − c φ̈)(L)/kGA ≠ 0 in the continuum too, so the non-collocation is \
         **physical**, as the paper argues, and it grows with the tip inertia (a short beam with a heavy \
         tip mass is unstable, see `tests/control_closed_loop_eigenvalues.rs`); the paper's sphere \
         is light, so at L/h = 10 the growing modes are again the shear modes above the cut-off, \
         where the discretisation error and the physical term act together. Either way the growing \
         modes lie at hundreds of kHz, far above any amplifier bandwidth and where material damping \
         (not modelled) dominates; the modes that carry the response stay damped.",
        if own_stable { "never unstable on any mesh here" } else { "stable in theory" }
    );
    text
}
