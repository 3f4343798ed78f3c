//! Presentation of the regularisation study (issue 9): `figure4_regularised.csv`, one
//! overlay figure per regularisation (`figure4_<name>.png`), and the report's section on
//! which regularisation makes Figure 4 converge, the converged ratios and claims, and the
//! Figure 5 question under damping and bandwidth. Every number comes from the study.

use std::fmt::Write as _;
use std::path::Path;

use super::convergence::mesh_rows;
use super::words::{
    figure4_point, ratio_series, refinement_words, tip_setting, verdict, TABLE_ASPECT_RATIOS,
};
use crate::analysis::closed_loop::Verdict;
use crate::error::Result;
use crate::report::csv_text::csv_string;
use crate::report::files::write_atomic;
use crate::report::plot::{range_with_room, write_figure, Chart};
use crate::report::sweep::sweep_header;
use crate::study::claims::{RatioChange, HOLDS_FRACTION};
use crate::study::paper::PaperStudy;
use crate::study::regularisations::{RegularisedStudy, CONVERGED_CHANGE};
use crate::study::sweep::SweepResult;
use crate::text::four_significant;

/// Writes `figure4_regularised.csv` and `figure4_<name>.svg/.png` per regularisation.
pub(crate) fn write_regularised(study: &PaperStudy, dir: &Path) -> Result<()> {
    let Some(first) = study.regularised.first().and_then(|r| r.meshes.first()) else {
        return Ok(());
    };
    let mut header = vec!["regularisation".to_string(), "elements".to_string()];
    header.extend(sweep_header(&first.sweep));
    let mut rows = Vec::new();
    for r in &study.regularised {
        for mut row in mesh_rows(&r.meshes) {
            row.insert(0, r.regularisation.name.clone());
            rows.push(row);
        }
    }
    write_atomic(
        &dir.join("figure4_regularised.csv"),
        csv_string(&header, &rows)?.as_bytes(),
    )?;
    for r in &study.regularised {
        write_figure(
            &charts(r),
            &dir.join(format!("figure4_{}", r.regularisation.name)),
        )?;
    }
    Ok(())
}

fn charts(r: &RegularisedStudy) -> Vec<Chart> {
    [false, true]
        .into_iter()
        .map(|tip| {
            let series = ratio_series(r.meshes.iter().map(|m| (m.elements, &m.sweep)), tip, true);
            let values: Vec<f64> = series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .chain([1.0])
                .collect();
            Chart {
                title: format!(
                    "Figure 4, {}, {} tip mass",
                    r.setting,
                    if tip { "with" } else { "without" }
                ),
                x_label: "aspect ratio L/h".into(),
                y_label: "t_EB / t_T (2 % settling)".into(),
                series,
                references: vec![(1.0, "ratio 1".into())],
                y_range: Some(range_with_room(values, 1.0)),
                ..Chart::default()
            }
        })
        .collect()
}

fn change_cell(change: &Option<RatioChange>) -> String {
    change.as_ref().map_or("–".into(), |c| {
        format!("{:.4} (L/h = {})", c.largest, c.at)
    })
}

/// The meshes of the regularisation study: their element counts, the two finest, the
/// aspect ratios swept (the first regularisation's; all share them).
struct Meshes {
    elements: Vec<String>,
    coarse: usize,
    fine: usize,
    aspects: Vec<String>,
}

impl Meshes {
    fn of(first: &RegularisedStudy) -> Option<Meshes> {
        let elements: Vec<String> = first
            .meshes
            .iter()
            .map(|m| m.elements.to_string())
            .collect();
        let (coarse, fine) = match first.meshes.as_slice() {
            [.., c, f] => (c.elements, f.elements),
            _ => return None,
        };
        let aspects: Vec<String> = first
            .meshes
            .first()
            .and_then(|m| m.sweep.spec.axes.first())
            .map(|a| {
                a.values
                    .iter()
                    .filter_map(|v| v.number())
                    .map(|x| x.to_string())
                    .collect()
            })
            .unwrap_or_default();
        Some(Meshes {
            elements,
            coarse,
            fine,
            aspects,
        })
    }
}

/// The report's section on the regularisations.
pub(crate) fn regularised_markdown(study: &PaperStudy) -> String {
    let Some(first) = study.regularised.first() else {
        return String::new();
    };
    let Some(meshes) = Meshes::of(first) else {
        return String::new();
    };
    [
        introduction(study, &meshes),
        convergence_table(study, &meshes),
        finest_mesh_table(study, &meshes),
        claims_table(study, first, &meshes),
        figure5_question(study),
    ]
    .concat()
}

/// The heading, what each regularisation is, the figures.
fn introduction(study: &PaperStudy, meshes: &Meshes) -> String {
    let mut md = String::new();
    let w = &mut md;
    let regs = &study.regularised;
    let _ = writeln!(
        w,
        "## Physical regularisations: what makes Figure 4 converge\n"
    );
    let _ = writeln!(
        w,
        "The paper's loop is ideal: an undamped structure, a voltage that follows the sensed \
         rate instantly, and every mode of the mesh. Its 500 V criterion is then decided by the \
         mesh's highest modes (see above). Each regularisation below is part of the exact \
         closed loop (eigenvalues, stability verdict, response): {}. Figure 4 again on {} \
         elements, at L/h = {}, every gain calibrated anew on each mesh. Data: \
         `figure4_regularised.csv`.\n",
        regs.iter()
            .map(|r| format!("**{}** ({})", r.regularisation.name, r.description()))
            .collect::<Vec<_>>()
            .join("; "),
        meshes.elements.join(", "),
        meshes.aspects.join(", ")
    );
    for r in regs {
        let _ = writeln!(
            w,
            "![Figure 4, {name}](figure4_{name}.png) ([SVG](figure4_{name}.svg))\n",
            name = r.regularisation.name
        );
    }
    md
}

/// How much the ratio changes between the meshes under each regularisation (the ideal
/// loop for comparison), and which converge.
fn convergence_table(study: &PaperStudy, meshes: &Meshes) -> String {
    let mut md = String::new();
    let w = &mut md;
    let regs = &study.regularised;
    let (coarse, fine) = (meshes.coarse, meshes.fine);
    let _ = writeln!(
        w,
        "Largest change of the ratio t_EB/t_T between the two finest meshes ({coarse} → {fine} \
         elements) and from the first to the finest; a Figure 4 counts as converged when the \
         former is at most {CONVERGED_CHANGE} with and without the tip mass. The ideal loop \
         (the section above, on its own grid) for comparison.\n"
    );
    let _ = writeln!(
        w,
        "| loop | tip mass | {coarse} → {fine} elements | first → {fine} elements | converged |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|");
    for (tip, (finest, overall)) in [false, true].into_iter().zip(&study.ratio_changes) {
        let _ = writeln!(
            w,
            "| ideal | {} | {} | {} | {} |",
            tip_setting(Some(tip)),
            change_cell(finest),
            change_cell(overall),
            match finest {
                Some(c) if c.largest <= CONVERGED_CHANGE => "yes",
                Some(_) => "no",
                None => "–",
            }
        );
    }
    for r in regs {
        for (tip, (finest, overall)) in [false, true].into_iter().zip(&r.ratio_changes) {
            let _ = writeln!(
                w,
                "| {} | {} | {} | {} | {} |",
                r.regularisation.name,
                tip_setting(Some(tip)),
                change_cell(finest),
                change_cell(overall),
                if r.converged() { "yes" } else { "no" }
            );
        }
    }
    let converged: Vec<&RegularisedStudy> = regs.iter().filter(|r| r.converged()).collect();
    let _ = writeln!(w);
    if converged.is_empty() {
        let _ = writeln!(
            w,
            "None of the regularisations makes Figure 4 converge to {CONVERGED_CHANGE} between \
             {coarse} and {fine} elements.\n"
        );
    } else {
        let _ = writeln!(
            w,
            "Figure 4 converges under refinement with: {}.\n",
            converged
                .iter()
                .map(|r| format!("{} ({})", r.regularisation.name, r.description()))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    md
}

/// The ratio on the finest mesh at the paper's aspect ratios, per regularisation.
fn finest_mesh_table(study: &PaperStudy, meshes: &Meshes) -> String {
    let mut md = String::new();
    let w = &mut md;
    let regs = &study.regularised;
    let fine = meshes.fine;
    // Converged ratios at the paper's aspect ratios, on the finest mesh.
    let _ = writeln!(
        w,
        "### Figure 4 on the finest mesh ({fine} elements)\n\nRatio t_EB/t_T at the paper's \
         aspect ratios; the ideal loop's value on the same mesh for comparison (a converged \
         regularisation's column is the converged Figure 4).\n"
    );
    let ideal_fine = study.figure4_meshes.last();
    let _ = write!(w, "| L/h | tip mass | ideal |");
    for r in regs {
        let _ = write!(w, " {} |", r.regularisation.name);
    }
    let _ = writeln!(w, "\n|---|---|---|{}", "---|".repeat(regs.len()));
    let ratio = |sweep: &SweepResult, a: f64, tip: bool| {
        figure4_point(sweep, a, tip)
            .and_then(|p| p.settling_ratio())
            .map_or("–".into(), |r| format!("{r:.4}"))
    };
    for tip in [false, true] {
        for a in TABLE_ASPECT_RATIOS {
            let _ = write!(
                w,
                "| {a} | {} | {} |",
                tip_setting(Some(tip)),
                ideal_fine.map_or("–".into(), |m| ratio(&m.sweep, a, tip))
            );
            for r in regs {
                let cell = r
                    .meshes
                    .last()
                    .map_or("–".into(), |m| ratio(&m.sweep, a, tip));
                let _ = write!(w, " {cell} |");
            }
            let _ = writeln!(w);
        }
    }
    md
}

/// The paper's claims on the finest mesh and under refinement, per regularisation.
fn claims_table(study: &PaperStudy, first: &RegularisedStudy, meshes: &Meshes) -> String {
    let mut md = String::new();
    let w = &mut md;
    let regs = &study.regularised;
    let fine = meshes.fine;
    // Claims.
    let _ = writeln!(
        w,
        "\n### The paper's claims under each regularisation\n\nPoints of each claim's range \
         where it holds on the finest mesh, and whether it survives refinement (holds at \
         {:.0} % of its points on the first mesh and on the two finest).\n",
        HOLDS_FRACTION * 100.0
    );
    let _ = write!(w, "| the paper says | tip mass |");
    for r in regs {
        let _ = write!(
            w,
            " {} ({fine} el.) | {} under refinement |",
            r.regularisation.name, r.regularisation.name
        );
    }
    let _ = writeln!(w, "\n|---|---|{}", "---|---|".repeat(regs.len()));
    let claims = first
        .meshes
        .last()
        .map(|m| m.claims.clone())
        .unwrap_or_default();
    for (i, c) in claims.iter().enumerate() {
        let _ = write!(w, "| {} | {} |", c.claim.text(), tip_setting(c.tip_mass));
        for r in regs {
            let on_fine = r.meshes.last().and_then(|m| m.claims.get(i));
            let _ = write!(
                w,
                " {} | {} |",
                on_fine.map_or("–".into(), |c| format!("{}/{}", c.holding, c.points)),
                r.claims_under_refinement
                    .get(i)
                    .map_or("–", |x| refinement_words(*x))
            );
        }
        let _ = writeln!(w);
    }
    md
}

/// The Figure 5 question (the Euler–Bernoulli law on the Timoshenko beam) under each
/// regularisation on every mesh: the table and a line per regularisation.
fn figure5_question(study: &PaperStudy) -> String {
    let mut md = String::new();
    let w = &mut md;
    let regs = &study.regularised;
    // Figure 5 question.
    let a = study.options.figure5_aspect_ratio;
    let _ = writeln!(
        w,
        "\n### The Figure 5 question with regularisations\n\nThe Euler–Bernoulli law on the \
         Timoshenko beam at L/h = {a}, gain calibrated to {} V under each regularisation, on \
         every mesh. Without them it is unstable on the fine meshes (the mesh study above).\n",
        four_significant(study.inputs.voltage_limit)
    );
    let _ = writeln!(
        w,
        "| loop | elements | tip mass | gain G | closed loop | largest Re λ (1/s) | at (kHz) | 2 % settling (ms) |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|---|---|");
    for r in regs {
        for c in &r.figure5 {
            let cells = match (c.gain, c.verdict, c.max_real_part) {
                (Some(g), Some(v), Some((re, err))) => format!(
                    "{g:.1} | {} | {re:.4e} ± {err:.1e} | {:.1} | {}",
                    verdict(v),
                    c.least_stable_frequency_hz.unwrap_or(f64::NAN) / 1e3,
                    c.settling_time
                        .map_or("not settled".into(), |t| format!("{:.3}", t * 1e3))
                ),
                _ => format!("{} | | | | |", c.status),
            };
            let _ = writeln!(
                w,
                "| {} | {} | {} | {cells} |",
                r.regularisation.name,
                c.elements,
                tip_setting(Some(c.tip_mass))
            );
        }
    }
    let _ = writeln!(w);
    for r in regs {
        let unstable: Vec<String> = r
            .figure5
            .iter()
            .filter(|c| c.verdict == Some(Verdict::Unstable))
            .map(|c| {
                format!(
                    "{} el. {} tip mass",
                    c.elements,
                    tip_setting(Some(c.tip_mass))
                )
            })
            .collect();
        let results = r.figure5.iter().filter(|c| c.verdict.is_some()).count();
        let _ = writeln!(
            w,
            "- {} ({}): {}",
            r.regularisation.name,
            r.description(),
            if unstable.is_empty() {
                format!("stable in all {results} runs with a result")
            } else {
                format!(
                    "unstable in {} of {results} runs ({})",
                    unstable.len(),
                    unstable.join(", ")
                )
            }
        );
    }
    let _ = writeln!(w);
    md
}
