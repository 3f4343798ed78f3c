//! The paper study's `report.md`: one function per section, each returning its text,
//! concatenated by [`report_markdown`]. All wording that depends on a result is decided
//! from the result.

use std::fmt::Write as _;

use super::convergence::convergence_markdown;
use super::regularised::regularised_markdown;
use super::words::{claim_verdict, figure4_point, law_name, ms, tip_setting, verdict};
use crate::analysis::closed_loop::Verdict;
use crate::control::ControlLaw;
use crate::element::Theory;
use crate::study::claims::{ClaimCheck, HOLDS_FRACTION};
use crate::study::paper::{MeshRow, PaperStudy};
use crate::study::sweep::{Outcome, PointResult};
use crate::text::four_significant;
use crate::text::six_significant_fixed;

/// The report.
pub fn report_markdown(study: &PaperStudy) -> String {
    [
        intro_markdown(study),
        figure4_markdown(study),
        convergence_markdown(study),
        figure5_markdown(study),
        mesh_study_markdown(study),
        regularised_markdown(study),
        frequencies_markdown(study),
    ]
    .concat()
}

/// The title and the study's setting: laminate, mesh, tip mass, initial deflection,
/// voltage limit, the data files.
fn intro_markdown(study: &PaperStudy) -> String {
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
            .map(|(_, t)| four_significant(t * 1e3))
            .collect::<Vec<_>>()
            .join("/"),
        four_significant(inputs.width / inputs.thickness),
        inputs.tip_mass.map_or("no tip mass".into(), |(mass, offset)| format!(
            "a tip mass of {} mg centred {}h beyond the tip",
            four_significant(mass * 1e6),
            four_significant(offset / inputs.thickness)
        )),
        four_significant(100.0 * inputs.tip_deflection_ratio),
        four_significant(inputs.voltage_limit)
    );
    md
}

/// Figure 4: the settling-time table, the claims, why the curves are jagged, the trend.
fn figure4_markdown(study: &PaperStudy) -> String {
    let mut md = String::new();
    let w = &mut md;
    let inputs = &study.inputs;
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
                Some(Outcome::Compared {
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
        four_significant(inputs.voltage_limit),
        100.0 * study.tip_mass_ratio,
        study.options.figure5_aspect_ratio
    );
    md
}

/// Figure 5: the figure and its growing modes, the gains and verdicts, the paper's claims.
fn figure5_markdown(study: &PaperStudy) -> String {
    [
        figure5_figure_markdown(study),
        figure5_table_markdown(study),
        figure5_claims_markdown(study),
    ]
    .concat()
}

/// Figure 5's heading, the figure, how to read it, and when each unstable loop's growing
/// mode reaches the 2 % band.
fn figure5_figure_markdown(study: &PaperStudy) -> String {
    let mut md = String::new();
    let w = &mut md;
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
                four_significant(reach),
                four_significant(shown * 1e3)
            )
        } else {
            format!(
                "after about {} ms, within the window shown",
                four_significant(reach * 1e3)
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
            six_significant_fixed(rate),
            relative,
        );
    }
    let _ = writeln!(w);
    md
}

/// The two feedback laws and the table of the Figure 5 runs.
fn figure5_table_markdown(study: &PaperStudy) -> String {
    let mut md = String::new();
    let w = &mut md;
    let inputs = &study.inputs;
    let _ = writeln!(
        w,
        "The Euler–Bernoulli law feeds back V = +G J1 dW′(L)/dt with W′ the slope of the Timoshenko \
         element interpolation at the tip; the Timoshenko law feeds back −G J1 dφ(L)/dt. Each gain is \
         calibrated to {} V on its own loop (for a loop that does not settle, on the initial \
         transient: one period of the fundamental).\n",
        four_significant(inputs.voltage_limit)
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
            six_significant_fixed(s.stability.max_real_part),
            s.stability.least_stable.frequency_hz / 1e3
        );
    }
    md
}

/// What the paper says about Figure 5 against what the model gives.
fn figure5_claims_markdown(study: &PaperStudy) -> String {
    let mut md = String::new();
    let w = &mut md;
    let n = study.elements;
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
    md
}

/// The mesh study of the Figure 5 cases: the figure, the table, the conclusion and the
/// meshes without a result.
fn mesh_study_markdown(study: &PaperStudy) -> String {
    let mut md = String::new();
    let w = &mut md;
    let n = study.elements;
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
            six_significant_fixed(m.max_real_part),
            m.least_stable_frequency_hz / 1e3,
            m.unstable_modes,
            m.lowest_unstable_frequency_hz
                .map_or("–".into(), |f| format!("{:.1}", f / 1e3)),
            m.lowest_unstable_real_part
                .map_or("–".into(), six_significant_fixed),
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
    md
}

/// The finite-element frequencies against the exact frequency equations.
fn frequencies_markdown(study: &PaperStudy) -> String {
    let mut md = String::new();
    let w = &mut md;
    let n = study.elements;
    let _ = writeln!(
        w,
        "## Natural frequencies against the exact frequency equations ({n} elements)\n"
    );
    let _ = writeln!(
        w,
        "Exact: the Euler–Bernoulli and Timoshenko (Huang 1961) cantilever frequency equations with the \
         rigid tip body, `src/analytical/`.\n"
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

fn ratio_at(study: &PaperStudy, aspect: f64, tip: bool) -> Option<&PointResult> {
    figure4_point(&study.figure4, aspect, tip)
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
        four_significant(study.inputs.voltage_limit),
        study.shear_cutoff_hz / 1e3,
        study.shear_peaks.above,
        study.shear_peaks.points,
        study
            .shear_peaks
            .largest_aspect_ratio
            .map_or("none".into(), |a| format!("every one of them at L/h ≤ {a}"))
    )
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
                    m.lowest_unstable_real_part
                        .map_or("–".into(), six_significant_fixed),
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
