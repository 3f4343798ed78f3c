//! Presentation of Figure 4 against the mesh (issue 9): `figure4_meshes.csv`, the overlay
//! figure of the ratio curves, and the report's section with its table and the changes
//! between the two finest meshes, all computed from the study's sweeps.

use std::fmt::Write as _;
use std::path::Path;

use super::words::{figure4_point, ratio_series, refinement_words, tip_setting};
use crate::error::Result;
use crate::report::csv_text::csv_string;
use crate::report::files::write_atomic;
use crate::report::plot::{range_with_room, write_figure, Chart};
use crate::report::sweep::{sweep_header, sweep_rows};
use crate::study::claims::{ratios, HOLDS_FRACTION};
use crate::study::paper::{Figure4Mesh, PaperStudy};
use crate::study::sweep::{Outcome, PointResult, Summary};

pub use super::words::TABLE_ASPECT_RATIOS;

/// Writes `figure4_meshes.csv` (an `elements` column, then the sweep columns) and
/// `figure4_meshes.svg` / `.png`.
pub(crate) fn write_convergence(study: &PaperStudy, dir: &Path) -> Result<()> {
    let Some(first) = study.figure4_meshes.first() else {
        return Ok(());
    };
    let mut header = vec!["elements".to_string()];
    header.extend(sweep_header(&first.sweep));
    write_atomic(
        &dir.join("figure4_meshes.csv"),
        csv_string(&header, &mesh_rows(&study.figure4_meshes))?.as_bytes(),
    )?;
    write_figure(&charts(study), &dir.join("figure4_meshes"))
}

/// The sweep rows of every mesh, each led by its `elements` (the rows of
/// `figure4_meshes.csv`, and of `figure4_regularised.csv` after the regularisation).
pub(super) fn mesh_rows(meshes: &[Figure4Mesh]) -> Vec<Vec<String>> {
    meshes
        .iter()
        .flat_map(|mesh| {
            sweep_rows(&mesh.sweep).into_iter().map(|mut row| {
                row.insert(0, mesh.elements.to_string());
                row
            })
        })
        .collect()
}

fn charts(study: &PaperStudy) -> Vec<Chart> {
    [false, true]
        .into_iter()
        .map(|tip| Chart {
            title: format!(
                "Figure 4 against the mesh, {} tip mass",
                if tip { "with" } else { "without" }
            ),
            x_label: "aspect ratio L/h".into(),
            y_label: "t_EB / t_T (2 % settling)".into(),
            series: ratio_series(
                study.figure4_meshes.iter().map(|m| (m.elements, &m.sweep)),
                tip,
                false,
            ),
            references: vec![(1.0, "ratio 1".into())],
            y_range: headroom(study, tip),
            ..Chart::default()
        })
        .collect()
}

/// A y range with room above the curves for the legend (one entry per mesh).
fn headroom(study: &PaperStudy, tip: bool) -> Option<(f64, f64)> {
    let values = study
        .figure4_meshes
        .iter()
        .flat_map(|m| ratios(&m.sweep, tip).into_iter().map(|(_, r)| r))
        .chain([1.0]);
    Some(range_with_room(values, 0.6))
}

fn compared(row: &PointResult) -> Option<(&Summary, &Summary)> {
    match &row.outcome {
        Outcome::Compared {
            euler_bernoulli,
            timoshenko,
        } => Some((euler_bernoulli, timoshenko)),
        _ => None,
    }
}

/// The paper's claims on every mesh, and whether each survives refinement: it holds on the
/// paper's mesh and on the two finest meshes.
fn claims_against_mesh(study: &PaperStudy) -> String {
    let mut md = String::new();
    let w = &mut md;
    let meshes = &study.figure4_meshes;
    let _ = write!(w, "| the paper says | tip mass |");
    for m in meshes {
        let _ = write!(w, " {} elements |", m.elements);
    }
    let _ = writeln!(w, " under refinement |");
    let _ = writeln!(w, "|---|---|{}---|", "---|".repeat(meshes.len()));
    for (i, (base, under)) in study
        .claims
        .iter()
        .zip(&study.claims_under_refinement)
        .enumerate()
    {
        let _ = write!(
            w,
            "| {} | {} |",
            base.claim.text(),
            tip_setting(base.tip_mass)
        );
        for m in meshes {
            match m.claims.get(i) {
                Some(c) => {
                    let _ = write!(w, " {}/{} |", c.holding, c.points);
                }
                None => {
                    let _ = write!(w, " – |");
                }
            }
        }
        let _ = writeln!(w, " {} |", refinement_words(*under));
    }
    let _ = writeln!(
        w,
        "\nPoints of each claim's range where it holds, per mesh (the ranges as in the \
         Figure 4 table above); a claim survives refinement when it holds (at {:.0} % of its \
         points) on the paper's {}-element mesh and on the two finest meshes.\n",
        HOLDS_FRACTION * 100.0,
        study.elements
    );
    md
}

/// The report's section on Figure 4 against the mesh.
pub(crate) fn convergence_markdown(study: &PaperStudy) -> String {
    let mut md = String::new();
    let w = &mut md;
    let meshes = &study.figure4_meshes;
    if meshes.len() < 2 {
        return md;
    }
    let list: Vec<String> = meshes.iter().map(|m| m.elements.to_string()).collect();
    let _ = writeln!(w, "## Figure 4 against the mesh\n");
    let _ = writeln!(
        w,
        "The whole Figure 4 sweep again on {} elements, every gain calibrated anew on each \
         mesh. Data: `figure4_meshes.csv` (the sweep columns with an `elements` column).\n",
        list.join(", ")
    );
    let _ = writeln!(
        w,
        "![Figure 4 against the mesh](figure4_meshes.png)\n\n([SVG](figure4_meshes.svg))\n"
    );
    let (coarse, fine) = (&meshes[meshes.len() - 2], &meshes[meshes.len() - 1]);
    for (tip, (finest, overall)) in [false, true].into_iter().zip(&study.ratio_changes) {
        let setting = if tip { "with" } else { "without" };
        match (finest, overall) {
            (Some(finest), Some(overall)) => {
                let _ = writeln!(
                    w,
                    "- {setting} the tip mass, from {} to {} elements the ratio changes by up \
                     to {:.4} (at L/h = {}); from {} to {} elements by up to {:.4} (at L/h = {}).",
                    coarse.elements,
                    fine.elements,
                    finest.largest,
                    finest.at,
                    meshes[0].elements,
                    fine.elements,
                    overall.largest,
                    overall.at
                );
            }
            _ => {
                let _ = writeln!(w, "- {setting} the tip mass: no common settled points.");
            }
        }
    }
    let _ = writeln!(w);
    let _ = write!(w, "{}", claims_against_mesh(study));
    let _ = writeln!(
        w,
        "Per mesh at selected L/h: gains, when the voltage peaks (and the frequency of the \
         mode whose crest the peak is), 2 % settling times and their ratio.\n"
    );
    let _ = writeln!(
        w,
        "| L/h | tip mass | elements | G_EB | G_T | peak t_EB (ms) | peak t_T (ms) | f_peak,T \
         (kHz) | t_EB (ms) | t_T (ms) | ratio |"
    );
    let _ = writeln!(w, "|---|---|---|---|---|---|---|---|---|---|---|");
    let ms = |t: Option<f64>| t.map_or("–".into(), |t| format!("{:.3}", t * 1e3));
    for a in TABLE_ASPECT_RATIOS {
        for tip in [false, true] {
            for mesh in meshes {
                let Some(row) = figure4_point(&mesh.sweep, a, tip) else {
                    continue;
                };
                let cells = match compared(row) {
                    Some((e, t)) => format!(
                        "{:.1} | {:.1} | {:.4} | {:.4} | {} | {} | {} | {}",
                        e.gain,
                        t.gain,
                        e.peak_time * 1e3,
                        t.peak_time * 1e3,
                        t.peak_frequency
                            .map_or("–".into(), |f| format!("{:.0}", f / 1e3)),
                        ms(e.settling_time),
                        ms(t.settling_time),
                        row.settling_ratio()
                            .map_or("–".into(), |r| format!("{r:.4}"))
                    ),
                    None => format!("{} | | | | | | |", row.outcome.status()),
                };
                let _ = writeln!(
                    w,
                    "| {a} | {} | {} | {cells} |",
                    if tip { "on" } else { "off" },
                    mesh.elements
                );
            }
        }
    }
    let _ = writeln!(w);
    md
}
