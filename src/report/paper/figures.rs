//! The paper study's figures: Figure 4 (the settling-time ratio against L/h), Figure 5
//! (the envelopes of the Figure 5 runs) and the mesh study's growth rates.

use super::words::{law_name, law_short, ms, verdict};
use crate::analysis::closed_loop::Verdict;
use crate::control::ControlLaw;
use crate::report::plot::{Chart, LegendPosition, Scale, Series};
use crate::report::sweep::sweep_charts;
use crate::study::paper::{ControllerRun, PaperStudy};
use crate::text::four_significant;
use crate::text::six_significant_fixed;

pub(super) fn figure4_charts(study: &PaperStudy) -> Vec<Chart> {
    let mut charts = sweep_charts(&study.figure4);
    for chart in &mut charts {
        chart.title = format!(
            "Figure 4: Euler–Bernoulli / Timoshenko 2 % settling time ({} elements, {} V)",
            study.elements,
            four_significant(study.inputs.voltage_limit)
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
            six_significant_fixed(s.max_real_part),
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
pub(super) fn figure5_charts(study: &PaperStudy) -> Vec<Chart> {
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
                            four_significant(rate)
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

pub(super) fn mesh_chart(study: &PaperStudy) -> Vec<Chart> {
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
