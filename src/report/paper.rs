//! The paper study's outputs: figures, their data, and `report.md`, which states the paper's
//! claims next to what the model gives (written section by section in
//! `src/report/paper_markdown.rs`). All wording that depends on a result is decided from
//! the result.

use std::path::Path;

use crate::analysis::closed_loop::Verdict;
use crate::control::ControlLaw;
use crate::error::Result;
use crate::report::plot::{write_figure, Chart, LegendPosition, Scale, Series};
use crate::report::sweep::{sweep_charts, sweep_csv};
use crate::report::table::num;
use crate::report::{csv_number, csv_string, write_atomic};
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

pub use crate::report::paper_markdown::report_markdown;
pub(crate) use crate::report::paper_markdown::tip_setting;

pub(super) fn ms(t: Option<f64>) -> String {
    t.map_or("not settled".into(), |t| format!("{:.2} ms", t * 1e3))
}

pub(super) fn law_name(law: ControlLaw) -> &'static str {
    match law {
        ControlLaw::EulerBernoulli => "Euler–Bernoulli law (21a)",
        ControlLaw::Timoshenko => "Timoshenko law (21b)",
        ControlLaw::None => "no control",
    }
}

pub(super) fn verdict(v: Verdict) -> &'static str {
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
